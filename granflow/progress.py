"""The run's progress bar: tqdm on a terminal, nothing elsewhere."""
import sys


def progress_bar(total, progress):
    """A tqdm bar on a terminal (``progress=None``: when stderr is a TTY), else a no-op."""
    enabled = sys.stderr.isatty() if progress is None else progress
    if not enabled:
        return _NoProgress()
    from tqdm import tqdm

    return tqdm(total=total, unit="step", unit_scale=True, smoothing=0.1, mininterval=0.5)


class _NoProgress:
    """The progress bar of a run that shows none (tqdm is not imported)."""

    def update(self, steps):
        pass

    def close(self):
        pass
