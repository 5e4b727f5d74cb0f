"""The numpy reference's contact laws: a pair type's law bound to its parameters per species pair.

``PairLaw`` is one law class with one parameter row per species pair; ``SpeciesPairLaws`` a
pair type whose species pairs have laws of several classes, evaluated class by class and
scattered back in contact order (``granflow.kernels.species_variants``), with the same interface.
"""
import attrs
import numpy as np

from granflow.contact.base import GEOMETRY_NAMES
from granflow.kernels.contact_geometry import damping_power
from granflow.kernels.species_variants import grouped, members_of, variant_members, variants


@attrs.frozen
class PairLaw:
    """A pair type's contact law bound to its parameter values, one row per species pair (what
    the kernel calls per contact)."""

    law: object
    table: np.ndarray
    """Parameter values, (species pairs, parameters), in ``granflow.config.contacts.PairModels.table`` order."""

    @classmethod
    def of(cls, law, species_laws=None):
        """``law`` bound to its parameters, or to those of ``species_laws`` (one law per species
        pair, in table order); a ``SpeciesPairLaws`` when those are of several classes."""
        laws = species_laws or (law,)
        classes, variant = variants(laws, type)
        if len(classes) > 1:
            return SpeciesPairLaws.of(laws, variant)
        return cls(law, np.array([item.parameters() for item in laws], dtype=float).reshape(len(laws), -1))

    def geometry_names(self):
        """The geometry names (``granflow.contact.base.GEOMETRY_NAMES``) the law declares."""
        return self.law.geometry_names()

    def arguments(self, index, geometry):
        """What follows (overlap, overlap_rate) for contacts of species pairs ``index`` ((P,)):
        the geometry the law declares (from ``geometry``, {name: (P,) array}), then the
        parameters (floats for a one-species bed, else one value per contact)."""
        values = tuple(float(value) for value in self.table[0]) if len(self.table) == 1 else tuple(self.table[index].T)
        return (*(geometry[name] for name in self.law.geometry_names()), *values)

    def force(self, overlap, rate, index=None, geometry=None):
        """Normal force (N) and damping power (W, ≥ 0 on average) for contacts δ > 0."""
        arguments = self.arguments(index, geometry)
        force = self.law.normal_force(overlap, rate, *arguments)
        elastic = self.law.normal_force(overlap, 0.0, *arguments)  # laws take scalars too (numba does)
        return force, damping_power(force, elastic, rate)

    def energy(self, overlap, index=None, geometry=None):
        return self.law.elastic_energy(overlap, *self.arguments(index, geometry))


@attrs.frozen
class SpeciesPairLaws:
    """A pair type whose species pairs have laws of several classes: one ``PairLaw`` per class
    (``parts``, bound to the rows of its species pairs), each species pair's class (``variant``)
    and its row in that part (``row``); contacts are evaluated class by class
    (``granflow.kernels.species_variants.grouped``), with ``PairLaw``'s interface."""

    parts: tuple
    variant: np.ndarray
    row: np.ndarray

    @classmethod
    def of(cls, laws, variant):
        """``laws`` (one per species pair, table order) bound by class; ``variant``: each one's class index."""
        groups, row = variant_members(laws, variant)
        return cls(tuple(PairLaw.of(group[0], group) for group in groups), variant, row)

    def geometry_names(self):
        """The geometry names any of the laws declares, in ``GEOMETRY_NAMES`` order."""
        declared = {name for part in self.parts for name in part.geometry_names()}
        return tuple(name for name in GEOMETRY_NAMES if name in declared)

    def force(self, overlap, rate, index, geometry=None):
        """Normal force (N) and damping power (W) of contacts δ > 0 of species pairs ``index``."""
        return grouped(self.variant[index], lambda kind, members: self.parts[kind].force(
            overlap[members], rate[members], self.row[index[members]], members_of(geometry, members)))

    def energy(self, overlap, index, geometry=None):
        """Elastic energy (J) of contacts of species pairs ``index``."""
        return grouped(self.variant[index], lambda kind, members: (self.parts[kind].energy(
            overlap[members], self.row[index[members]], members_of(geometry, members)),))[0]
