"""granflow plugin: the ``replay`` driver, a measured base trajectory replayed through a spline."""
from granflow_replay_driver.replay import Record, Replay, read_record

__all__ = ["Record", "Replay", "read_record"]
