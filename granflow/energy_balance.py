"""A run's energy balance: the base's work, the dissipation and the energy change of a replica,
and the tolerance its residual is held to (a larger one draws a warning)."""
import math
import warnings

from granflow.run_summary import ENERGY_BALANCE_RESIDUAL
from granflow.variable import Variable

TOLERANCE = 0.05
"""A run whose energy balance residual (a share of the base work) exceeds this in magnitude
draws a warning: its step does not resolve the contacts (residuals are typically 1e-4 to 1e-3;
a grain–base damping of 1e6, which the step cannot resolve, gave −16)."""


def balance_variables(work, dissipated, change, duration, base_area, lid_work=None, has_base=True):
    """The summary variables of one replica's energy balance over a measurement of ``duration``
    s: the base's work ``work`` (J), the dissipation ``dissipated`` (J), the change ``change`` (J)
    of kinetic, potential and elastic energy, their residual (a share of the base work, NaN
    without base work; in a cell without a base — ``has_base`` False, e.g. a cooling gas — a
    share of the dissipated energy)
    and the base power per area (W m-2, ``base_area`` in m²; NaN without a base); with a lid
    that moves with the base, its work ``lid_work`` (J) too, which enters the balance."""
    imbalance = work - dissipated - change if lid_work is None else work + lid_work - dissipated - change
    scale = work if has_base else dissipated
    lid = {} if lid_work is None else {"total_lid_work": Variable(lid_work, "J", "work done by the lid on the grains")}
    return {**lid,
        "total_base_work": Variable(work, "J", "work done by the base on the grains"),
        "total_dissipated_energy": Variable(dissipated, "J", "energy dissipated in all contacts"),
        "energy_change": Variable(float(change), "J", "change of kinetic, potential and elastic energy"),
        ENERGY_BALANCE_RESIDUAL.name: ENERGY_BALANCE_RESIDUAL.variable(imbalance / scale if scale else float("nan")),
        "mean_base_power_per_area": Variable(
            work / duration / base_area if base_area else float("nan"), "W m-2",
            "mean power injected by the base per unit base area (exact work / time / area)"),
    }


def warn_if_unbalanced(residuals):
    """Warn (one line) if a replica's energy balance residual exceeds TOLERANCE in magnitude; a
    NaN residual (a run whose base did no work) is not checked."""
    finite = [residual for residual in residuals if math.isfinite(residual)]
    worst = max(finite, key=abs, default=0.0)
    if abs(worst) > TOLERANCE:
        warnings.warn(f"the energy balance misses by {worst:.3g} of the base work (tolerance {TOLERANCE:g}): "
                      f"the step does not resolve the contacts and the results are not trustworthy; reduce run.dt",
                      stacklevel=3)


def dissipation_variables(losses, mechanisms):
    """The summary variables of one replica's dissipation split: ``losses`` (J) per pair type
    (``granflow.config.schema.PAIR_TYPES``) and mechanism (``MECHANISMS``: normal damping,
    tangential damping and sliding, rolling), one variable each for ``mechanisms`` (pair type →
    the mechanisms it has), named ``dissipated_energy_<pair type>_<mechanism>``."""
    from granflow.config.schema import PAIR_TYPES
    from granflow.kernels.numpy_friction import MECHANISMS

    return {f"dissipated_energy_{pair}_{mechanism}": Variable(
                float(losses[PAIR_TYPES.index(pair), MECHANISMS.index(mechanism)]), "J",
                f"energy dissipated by {mechanism} {DESCRIPTIONS[mechanism]} in {pair.replace('_', '–')} contacts")
            for pair, present in mechanisms.items() for mechanism in present}


DESCRIPTIONS = {"normal": "damping", "tangential": "friction (damping and sliding)",
                "rolling": "resistance (damping and slipping)"}
