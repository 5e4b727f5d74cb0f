"""Collision types per species: the ``collision_typing`` diagnostic's interactions grouped by
the species of their grain (a bed of several species; ``granflow.diagnostics.species_split``)."""
import numpy as np

from granflow.diagnostics.collision_types import COLLISION_TYPES
from granflow.diagnostics.species_split import grain_species, several, shares, species_names, species_variable

TYPE_DIM = "collision_type"
"""The dimension of per-type results: I, II, extended II (codes 1, 2, 3)."""
TYPE_ATTRIBUTES = {"collision_types": "type_I type_II extended_type_II"}
"""Names the entries along ``collision_type``."""


def typing_by_species(simulation, table):
    """The per-species results of the interaction ``table`` (``CollisionTyping.interactions()``)
    of a bed of several species, {} for one species: per species and type the interaction
    count, the fraction of the species' interactions of that type (1) and the share of the
    species' energy gain carried by that type (1); per species its share of the energy all
    interactions gained (1). Σ_s share_s × type share_{s,k} is the total type share
    ``heat_flux_share_type_<k>``; the counts sum over species to ``collisions_type_<k>``."""
    if not several(simulation):
        return {}
    names, count = species_names(simulation), len(COLLISION_TYPES)
    species = grain_species(simulation)[np.asarray(table["interaction_grain"], dtype=int)]
    codes, energy = np.asarray(table["interaction_type"], dtype=int) - 1, table["interaction_energy_gained"]
    own = [species == k for k in range(len(names))]
    dims = ("species", TYPE_DIM)
    return {
        "collisions_type_by_species": species_variable(
            np.array([np.bincount(codes[mask], minlength=count) for mask in own], dtype=np.int32), "1",
            "interactions of each type, per species", names, dims, TYPE_ATTRIBUTES),
        "fraction_type_by_species": species_variable(
            np.array([shares(codes[mask], np.ones(mask.sum()), count) for mask in own]), "1",
            "fraction of each species' interactions of each type", names, dims, TYPE_ATTRIBUTES),
        "heat_flux_share_type_by_species": species_variable(
            np.array([shares(codes[mask], energy[mask], count) for mask in own]), "1",
            "share of each species' energy input from the base carried by each type", names, dims,
            TYPE_ATTRIBUTES),
        "energy_share_by_species": species_variable(
            shares(species, energy, len(names)), "1", "share of the energy the base put into typed interactions "
                                                      "that went to each species", names),
    }
