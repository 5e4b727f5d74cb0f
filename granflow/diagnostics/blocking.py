"""Standard error of the mean of a correlated series by block averaging (Flyvbjerg & Petersen
1989): block means of 1, 2, 4, ... samples, the block length chosen where they decorrelate."""
import math

import attrs
import numpy as np

MIN_BLOCKS = 8
"""Fewest blocks a standard error is computed from."""


@attrs.frozen
class BlockEstimate:
    """Mean, its standard error, the block length chosen (in samples), the number of blocks,
    and whether the block means had decorrelated at that length (``converged``)."""

    mean: float
    stderr: float
    block_length: int
    blocks: int
    converged: bool


def block_average(samples):
    """BlockEstimate of the mean of ``samples`` (equally spaced, possibly correlated).

    The blocks double in length until the lag-1 autocorrelation of their means is within its
    noise (2/√blocks) of zero; with fewer than ``MIN_BLOCKS`` blocks left first, the longest
    length with ``MIN_BLOCKS`` blocks is used and ``converged`` is False.
    """
    x = np.asarray(samples, dtype=float)
    if x.size < 2:
        return BlockEstimate(float(x.mean()) if x.size else math.nan, math.nan, 1, int(x.size), False)
    mean = float(x.mean())
    length, last = 1, None
    while x.size >= MIN_BLOCKS:
        stderr = float(x.std(ddof=1) / math.sqrt(x.size))
        last = BlockEstimate(mean, stderr, length, int(x.size), False)
        d = x - x.mean()
        lag1 = float(np.dot(d[:-1], d[1:]) / np.dot(d, d)) if np.dot(d, d) > 0 else 0.0
        if abs(lag1) < 2.0 / math.sqrt(x.size):
            return attrs.evolve(last, converged=True)
        pairs = x.size // 2
        x = 0.5 * (x[: 2 * pairs : 2] + x[1 : 2 * pairs : 2])
        length *= 2
    if last is None:
        return BlockEstimate(mean, float(np.std(samples, ddof=1) / math.sqrt(len(samples))), 1, len(samples), False)
    return last
