"""The entry-point module (group ``granflow.plugins``): registers the replay driver."""
from granflow import hookimpl
from granflow.errors import ConfigError


@hookimpl
def granflow_drivers():
    from granflow_replay_driver.replay import Replay

    return (Replay,)


@hookimpl
def granflow_run_start(simulation):
    """Refuse, before the first step, a run that outlasts a non-periodic record."""
    from granflow_replay_driver.replay import Replay

    driver, run = simulation.driver, simulation.config.run
    if isinstance(driver, Replay) and not driver.periodic and run.settle + run.duration > driver.period:
        raise ConfigError("driver.periodic", f"false, but the run (run.settle + run.duration = "
                                             f"{run.settle + run.duration:g} s) outlasts the record "
                                             f"{driver.path!r} ({driver.period:g} s)")
