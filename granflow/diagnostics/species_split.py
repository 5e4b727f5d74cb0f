"""Per-species splits of per-grain summaries, shared by the diagnostics that report them.

A bed of several species (``grains`` as a list) gets, beside each diagnostic's totals, the same
quantity per species along a ``species`` dimension: entry k is species k of ``grains`` (the
file's ``grain_species`` flag value k), and every such variable names the species in order in
its ``species`` attribute (space-separated). A one-species bed gets none of them, so its file
is as it always was.
"""
import math

import numpy as np

from granflow.variable import Variable

SPECIES_DIM = "species"
"""The dimension of per-species results."""


def species_names(simulation):
    """The names of the bed's species, in config order."""
    return simulation.config.grains.names


def several(simulation):
    """Whether the bed has more than one species (only then are per-species results written);
    false for a stand-in simulation without a species list (one kind of grain)."""
    grains = getattr(getattr(simulation, "config", None), "grains", None)
    return len(getattr(grains, "names", ())) > 1


def grain_species(simulation):
    """The species index of each grain of one replica, (N,) ints (every replica has the same
    species order: ``config.grains.draw`` lays the species out one after another)."""
    return np.asarray(simulation.state.species[:simulation.config.grains.count])


def group_totals(groups, weights, count):
    """The sum of ``weights`` over the entries of each group 0..count−1 of ``groups`` (ints of
    the same length), (count,): the way every per-type and per-species total is formed."""
    groups, weights = np.asarray(groups), np.asarray(weights, dtype=float)
    return np.array([weights[groups == k].sum() for k in range(count)])


def shares(groups, weights, count):
    """Each group's share of the total of ``weights`` (see ``group_totals``), (count,); NaN
    where the total is zero (no entries, or nothing carried)."""
    total = np.asarray(weights, dtype=float).sum()
    return group_totals(groups, weights, count) / total if total else np.full(count, math.nan)


def shares_of_totals(totals):
    """Shares (1) of already formed group totals, e.g. a total per species summed interval by
    interval with ``group_totals``; NaN when they sum to zero."""
    totals = np.asarray(totals, dtype=float)
    total = totals.sum()
    return totals / total if total else np.full(totals.shape, math.nan)


def species_variable(value, units, long_name, names, dims=(SPECIES_DIM,), attributes=None):
    """A per-species Variable (``dims`` contains ``species``), naming the species in its
    ``species`` attribute (beside any further ``attributes``)."""
    return Variable(np.asarray(value), units, long_name, dims, {"species": " ".join(names), **(attributes or {})})
