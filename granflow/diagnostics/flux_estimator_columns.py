"""The names, long names, netCDF attributes and sweep columns of the heat-flux estimators
(``granflow.diagnostics.flux_estimators``, which defines them)."""
from granflow.config.schema import PAIR_TYPES
from granflow.energy_balance import DESCRIPTIONS
from granflow.kernels.numpy_friction import MECHANISMS
from granflow.variable import Column

_NO_LID = "a lid's work is not counted"
_TRANSLATIONAL = "translational kinetic"
ESTIMATORS = {
    # name: (the energy it counts, its long name: what it sums, the frame, whether a lid's work counts)
    "gross_heat_flux": ("base work", "gross heat flux: work of the base on the grains per base area and time "
                        f"(mean_heat_flux of heat_flux); lab frame; {_NO_LID}"),
    "net_heat_flux": ("base work less grain-base dissipation", "net heat flux: base work minus the energy dissipated "
                      f"in grain-base contacts (all mechanisms) per base area and time; lab frame; {_NO_LID}"),
    "boundary_heat_flux": ("base and lid work", "work of the base and of a lid moving with it per base area and time; "
                           "lab frame; the moving lid's work is counted"),
    "boundary_net_heat_flux": ("base and lid work less their contacts' dissipation", "work of the base and of a "
                               "moving lid minus the dissipation in their contacts with the grains per base area and "
                               "time; lab frame; the moving lid's work is counted"),
    "collision_heat_flux": (_TRANSLATIONAL, "collision-based heat flux: sum over grain-base interactions of 1/2 m "
                            "(|v_out|^2 - |v_in|^2), first contact to last separation, per base area and time; lab "
                            f"frame; translational kinetic energy; {_NO_LID}"),
    "collision_heat_flux_first_episode": (_TRANSLATIONAL, "collision-based heat flux over the first contact episode "
                                          "of each grain-base interaction only: 1/2 m (|v_out|^2 - |v_in|^2) per base "
                                          f"area and time; lab frame; translational kinetic energy; {_NO_LID}"),
    "collision_lift_flux": ("potential", "work done against gravity over grain-base interactions, m g (z_b(out) - "
                            f"z_b(in)), per base area and time; lab frame; potential energy; {_NO_LID}"),
    "collision_heat_flux_without_gravity": ("translational kinetic and potential", "collision-based heat flux with the "
                                            "work against gravity over the interaction left out: 1/2 m (|v_out|^2 - "
                                            "|v_in|^2) + m g (z_b(out) - z_b(in)) per base area and time; lab frame; "
                                            f"translational kinetic and potential energy; {_NO_LID}"),
    "collision_spin_flux": ("rotational kinetic", "rotational energy gained over grain-base interactions, 1/2 I "
                            f"(|w_out|^2 - |w_in|^2), per base area and time; lab frame; rotational kinetic energy; "
                            f"{_NO_LID}"),
    "collision_heat_flux_with_spin": ("translational and rotational kinetic", "collision-based heat flux with "
                                      "rotation: 1/2 m (|v_out|^2 - |v_in|^2) + 1/2 I (|w_out|^2 - |w_in|^2) per base "
                                      "area and time; lab frame; translational and rotational kinetic energy; "
                                      f"{_NO_LID}"),
}
"""The estimators (the module docstring defines them), each a W m⁻² result with ``_stderr``."""

COLLISION_ESTIMATORS = tuple(name for name in ESTIMATORS if name.startswith("collision_"))
DIFFERENCE = "collision_minus_net_heat_flux"
SUMMARY = ("gross_heat_flux", "net_heat_flux", "boundary_net_heat_flux", "collision_heat_flux",
           "collision_heat_flux_first_episode", "collision_heat_flux_without_gravity", "collision_heat_flux_with_spin",
           "collision_lift_flux", DIFFERENCE)
"""The estimators a sweep tabulates (with their errors)."""
PER_INTERVAL = ("net_heat_flux", "boundary_net_heat_flux", "collision_heat_flux", "collision_heat_flux_first_episode",
                "collision_lift_flux", "collision_spin_flux")
"""The estimators also written per output interval (``NAME_per_interval``; the others are sums of
these, and the gross flux per interval is ``heat_flux``'s)."""
EPISODE_COLUMNS = ("grain", "start", "end", "grain_velocity_in", "grain_velocity_out",
                   *(f"grain_{name}_{when}" for when in ("in", "out")
                     for name in ("velocity_x", "velocity_y", "spin_x", "spin_y", "spin_z")))
"""The episode log's columns the estimators (and the grouping) read."""
TERMS = ("kinetic", "first_episode", "lift", "spin")
"""The energies (J) of an interaction summed per output interval (see ``interaction_terms``)."""
CONVERGED, ESTIMATOR_DIM = "flux_estimators_converged", "flux_estimator"
"""Whether each estimator's block means decorrelated, along a dimension of the estimators (named,
in order, in its ``flux_estimator`` attribute)."""

LONG_NAMES = {**{name: long_name for name, (_, long_name) in ESTIMATORS.items()},
               DIFFERENCE: "collision_heat_flux minus net_heat_flux, interval by interval (gravity's work during "
                           "contact, other contacts' work, cut episodes); lab frame"}
ATTRIBUTES = {name: {"frame": "lab", "energy": ESTIMATORS.get(name, ("translational kinetic less net base work",))[0],
                     "lid_work_counted": int(name.startswith("boundary"))} for name in LONG_NAMES}
"""Each estimator's netCDF attributes: its frame, the energy it counts, whether a lid's work counts."""


def _column(name, suffix=""):
    what = {"": LONG_NAMES[name], "_stderr": f"standard error of {name}",
            "_replica_stderr": f"standard error of {name} from the scatter between replicas (spread / sqrt(R))"}
    return Column(f"{name}{suffix}", "f8", "W m-2", what[suffix])


DISSIPATION = {f"dissipation_rate_{pair}_{mechanism}": (pair, mechanism) for pair in PAIR_TYPES for mechanism in MECHANISMS}
"""The dissipation split per base area and time (W m⁻²), by pair type and mechanism (zero where a
pair type lacks the mechanism or the cell the surface), block averaged per output interval."""
LONG_NAMES.update({name: f"energy dissipated per base area and time by {mechanism} {DESCRIPTIONS[mechanism]} in "
                          f"{pair.replace('_', '-')} contacts" for name, (pair, mechanism) in DISSIPATION.items()})
COLUMNS = tuple(_column(name, suffix) for name in (*SUMMARY, *DISSIPATION)
                for suffix in ("", "_stderr", "_replica_stderr"))
INTERACTIONS = Column("flux_interactions", "i4", "1", "grain-base interactions behind the collision estimators")
