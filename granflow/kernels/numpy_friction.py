"""Friction and rolling resistance in the numpy reference: the contact histories and their use.

Each contact's history row (``granflow.contact.friction``) belongs to the contact: a pair's to
the pair (i < j), carried to the same pair when the pair list is rebuilt; a grain's contact
with the side wall and with the base to the grain. A contact that does not touch has a zero
row; the energy its springs still held when it stopped touching is counted as dissipated
(released), so the balance stays exact. The per-contact physics is the pair type's generated
``<tag>_CONTACT`` (``granflow.contact.friction``), which the compiled kernel compiles too.
"""
import copy

import numpy as np

from granflow.contact.friction import ENERGY_COLUMNS
from granflow.kernels.species_variants import (friction_key, grouped, history_columns, members_of, variant_members,
                                               variants)

MECHANISMS = ("normal", "tangential", "rolling")
"""How a contact dissipates: normal damping, tangential (damping and sliding), rolling."""


class BoundSliders:
    """One sub-model variant bound for numpy: its generated contact update on history rows of
    ``columns`` and its species pairs' parameters (``frictions``, table order)."""

    def __init__(self, frictions, columns):
        self.update = frictions[0].bind(columns=columns)
        self.parameters = tuple(tuple(values) for values in frictions[0].parameters())
        self.tables = tuple(np.array([friction.parameters()[k] for friction in frictions]) for k in (0, 1))
        """(tangential, rolling) parameters per species pair, (species pairs, parameters) each."""

    def __call__(self, history, rows, normal, motion, sizes, normal_force, dt, index):
        """The update of contacts of history ``rows`` of this variant's species pairs ``index``
        (rows of its tables): (F_t, τ_i, τ_j) as (P, 3) arrays, the (P, 2) tangential and
        rolling losses (W) and the stored energies (J)."""
        columns = tuple(normal.T)
        motion = tuple(tuple(vector.T) if np.ndim(vector) == 2 else vector for vector in motion)
        parameters = self.parameters if len(self.tables[0]) == 1 else tuple(tuple(table[index].T)
                                                                             for table in self.tables)
        force, torque_i, torque_j, losses, energy = self.update(parameters, history, rows, columns, motion,
                                                                sizes, normal_force, dt)
        return (np.column_stack(force), np.column_stack(torque_i), np.column_stack(torque_j),
                np.column_stack(losses), energy)


class SideHistory:
    """One pair type's sub-models bound for numpy (``frictions``: the ``ContactFriction`` of each
    species pair, in table order) and its contacts' history rows (the widest variant's columns):
    ``parts``, a ``BoundSliders`` per variant of sub-model types
    (``granflow.kernels.species_variants``); ``variant``, each species pair's variant, and
    ``row``, its row in that variant's tables."""

    def __init__(self, frictions, rows):
        representatives, self.variant = variants(frictions, friction_key)
        self.columns = history_columns(representatives)
        groups, self.row = variant_members(frictions, self.variant)
        self.parts = tuple(BoundSliders(group, self.columns) for group in groups)
        self.history = np.zeros((rows, self.columns))
        self.keys = np.empty(0, dtype=np.int64)
        """The contacts the rows belong to, for a pair list (i N + j, sorted)."""
        self.built = 0
        """The pair-list build the rows follow."""

    def copy(self):
        """A copy whose rows can be written without touching these (an evaluation that must not
        advance the history: an integrator's start)."""
        twin = copy.copy(self)
        twin.history = self.history.copy()
        return twin

    def state(self):
        """The rows and the contacts they belong to (for checkpoints)."""
        return self.history.copy(), self.keys.copy(), self.built

    def restore(self, state):
        """Reload a ``state()``."""
        history, keys, self.built = state
        self.history, self.keys = history.copy(), keys.copy()

    def follow(self, first, second, count, builds):
        """Rows for the pair list (first, second) of ``count`` grains after pair-list build
        ``builds``: each pair keeps its row across a rebuild."""
        if builds == self.built:
            return
        keys = first.astype(np.int64) * count + second
        self.carry(self.keys, keys)
        self.keys, self.built = keys, builds

    def release_untouched(self, touching):
        """Zero every row but ``touching``'s (indices); the (tangential, rolling) energy the
        others held (J) and their rows, where any was held."""
        untouched = np.ones(len(self.history), dtype=bool)
        untouched[touching] = False
        held = np.flatnonzero(untouched & self.history.any(axis=1))
        return held, self.release(held)

    def release(self, rows):
        """Zero the rows that no longer touch; (tangential, rolling) energy they held (J), per row."""
        held = self.history[rows, self.columns - ENERGY_COLUMNS:]
        self.history[rows] = 0.0
        return held[:, 0], held[:, 1]

    def carry(self, old_keys, keys):
        """Rows for a new list of contacts with sorted ``keys``, each taking the row its key had
        in the old list with sorted ``old_keys`` (zero for a new contact)."""
        rows = np.zeros((len(keys), self.columns))
        if len(old_keys) and len(keys):
            found = np.minimum(np.searchsorted(old_keys, keys), len(old_keys) - 1)
            same = old_keys[found] == keys
            rows[same] = self.history[found[same]]
        self.history = rows

    def evaluate(self, rows, normal, motion, sizes, normal_force, dt, index):
        """The contact update for the contacts of history ``rows`` (arrays of contacts, of
        species pairs ``index``): (F_t, τ_i, τ_j) as (P, 3) arrays, the (P, 2) tangential and
        rolling losses (W) and the stored energies (J); variant by variant where the species
        pairs have several."""
        if len(self.parts) == 1:
            return self.parts[0](self.history, rows, normal, motion, sizes, normal_force, dt, index)
        return grouped(self.variant[index], lambda kind, members: self.parts[kind](
            self.history, rows[members], normal[members], members_of(motion, members), members_of(sizes, members),
            normal_force[members], dt, self.row[index[members]]))
