"""The base heat flux: the power the vibrating base injects per unit base area, with its error."""
import math

import attrs
import numpy as np

from granflow.config.fields import number
from granflow.diagnostics.base import Diagnostic, TimingOption
from granflow.diagnostics.blocking import block_average
from granflow.diagnostics.species_split import (grain_species, group_totals, several, shares_of_totals, species_names,
                                                species_variable)
from granflow.variable import Column, Variable

MEAN = Column("mean_heat_flux", "f8", "W m-2", "mean heat flux injected by the base per unit base area")
STDERR = Column("mean_heat_flux_stderr", "f8", "W m-2",
                "standard error of mean_heat_flux (block-averaged dissipation plus the bounded energy term)")
CONVERGED = Column("heat_flux_stderr_converged", "i4", "1", "1 if the block means decorrelated, else 0")
COLLISIONS = Column("grain_base_collisions", "i4", "1", "grain-base contact episodes in the measurement")


@attrs.define
class HeatFlux(Diagnostic):
    """Mean heat flux q = <Σ_i F_z,i u_b> / (π R²) in W m⁻² over the measurement, from the exact
    work the base did in each output interval (summed inside the step), with its standard error;
    the number of grain–base contact episodes it rests on.

    The standard error. The per-interval work is anticorrelated over every block length a run
    reaches (the bed's energy E is bounded: a burst of input is followed by a lull), so block
    averaging of the work itself finds no plateau. By the energy balance W = D + ΔE, the mean
    flux is the mean dissipation rate plus the bounded term ΔE/(T A), and the per-interval
    dissipation has a clean block-averaging plateau (block length doubled until the block means
    decorrelate). The flux's standard error is that of the mean dissipation rate with the
    bounded term, √2 std(E)/(T A), added in quadrature.

    This single-run error is conservative. Replicas (``run.replicas``) measure the true error
    as their scatter: at 100 Hz, 12 replicas of 2 s scatter by 0.063 W m⁻² where each run's
    estimate is 0.21, because the flux series is anticorrelated over 30–130 ms (the bed's energy
    relaxes), beyond the block length at which the lag-1 test stops and beyond what one run's
    blocks can resolve. ``combine`` reports both estimates for replicated runs.

    ``target_stderr`` (relative, optional) stops the run once the standard error has fallen
    below it, after at least ``min_cycles`` base periods; ``run.duration`` stays the ceiling.
    A sweep's ``timing.measure`` rule sets ``min_cycles``; its summary tabulates the mean, its
    error, whether the error converged and the collision count.

    A bed of several species also gets each species' share of the base's work (1; from the
    work of the grain–base contact episodes that ended in the measurement, grouped by the
    species of their grain as ``collision_typing`` groups its energy by type), the mean flux
    carried by each species (that share of ``mean_heat_flux``, W m⁻²; they sum to it) and each
    species' episode count, along the ``species`` dimension (``granflow.diagnostics.species_split``).
    """

    name = "heat_flux"
    needs_base = True
    target_stderr: float = number(None, doc="stop when stderr/|mean| falls below this", minimum=0,
                                  exclusive_minimum=True, optional=True)
    min_cycles: float = number(0.0, doc="base periods measured before target_stderr may stop the run", minimum=0)
    _area: float = attrs.field(default=0.0, init=False)
    _period: float = attrs.field(default=math.inf, init=False)
    _flux: list = attrs.field(factory=list, init=False)
    _dissipation: list = attrs.field(factory=list, init=False)
    _energy: list = attrs.field(factory=list, init=False)
    _elapsed: float = attrs.field(default=0.0, init=False)
    _episodes: int = attrs.field(default=0, init=False)
    _names: tuple = attrs.field(default=(), init=False)
    _species: object = attrs.field(default=None, init=False)
    _species_work: object = attrs.field(default=None, init=False)
    _species_episodes: object = attrs.field(default=None, init=False)

    @classmethod
    def summary_columns(cls):
        return (MEAN, STDERR, CONVERGED, COLLISIONS)

    @classmethod
    def timing_options(cls):
        return (TimingOption("measure", "min_cycles"),)

    def begin(self, simulation):
        self._area = simulation.base_area
        self._period = simulation.driver.period
        if several(simulation):
            self._names, self._species = species_names(simulation), grain_species(simulation)
            self._species_work, self._species_episodes = np.zeros(len(self._names)), np.zeros(len(self._names), int)

    def record(self, interval):
        duration = interval.end - interval.start
        self._flux.append(interval.base_work / duration / self._area)
        self._dissipation.append(interval.dissipated / duration / self._area)
        self._energy.append(interval.energy)
        self._elapsed += duration
        self._episodes += len(interval.episodes["grain"])
        if self._names:
            species = self._species[np.asarray(interval.episodes["grain"], dtype=int)]
            self._species_work = self._species_work + group_totals(species, interval.episodes["work"], len(self._names))
            self._species_episodes = self._species_episodes + np.bincount(species, minlength=len(self._names))

    def estimate(self):
        """The BlockEstimate of the mean flux so far (W m⁻²; see the class docstring)."""
        dissipation = block_average(self._dissipation)
        bounded = math.sqrt(2.0) * np.std(self._energy) / (self._elapsed * self._area) if self._energy else math.nan
        return attrs.evolve(dissipation, mean=float(np.mean(self._flux)) if self._flux else math.nan,
                            stderr=math.hypot(dissipation.stderr, bounded))

    def should_stop(self):
        if self.target_stderr is None or self._elapsed < self.min_cycles * self._period:
            return False
        estimate = self.estimate()
        return estimate.converged and estimate.stderr <= self.target_stderr * abs(estimate.mean)

    def results(self):
        estimate = self.estimate()
        interval = self._elapsed / max(1, len(self._flux))
        return {
            MEAN.name: MEAN.variable(estimate.mean),
            STDERR.name: STDERR.variable(estimate.stderr),
            "heat_flux_block_length": Variable(estimate.block_length * interval, "s",
                                               "block length chosen for the standard error"),
            "heat_flux_blocks": Variable(estimate.blocks, "1", "number of blocks behind the standard error"),
            CONVERGED.name: CONVERGED.variable(int(estimate.converged)),
            COLLISIONS.name: COLLISIONS.variable(self._episodes),
            "heat_flux": Variable(np.array(self._flux), "W m-2", "heat flux per output interval", ("interval",)),
            **(self._by_species(estimate.mean) if self._names else {}),
        }

    def _by_species(self, mean):
        """The per-species results of a bed of several species (see the class docstring)."""
        share = shares_of_totals(self._species_work)
        return {
            "heat_flux_share_by_species": species_variable(
                share, "1", "share of the base's work (grain-base episodes) done on each species", self._names),
            "mean_heat_flux_by_species": species_variable(
                share * mean, "W m-2", "mean heat flux carried by each species (its share of mean_heat_flux)",
                self._names),
            "grain_base_collisions_by_species": species_variable(
                self._species_episodes.astype(np.int32), "1", "grain-base contact episodes of each species",
                self._names),
        }

    @classmethod
    def combine(cls, results):
        """As ``Diagnostic.combine``, with the error of the replica mean: ``mean_heat_flux_stderr``
        = √(Σ se_r²)/R from each replica's own error, and ``mean_heat_flux_replica_stderr`` =
        spread/√R from the scatter between replicas (an estimate independent of block averaging)."""
        combined = super().combine(results)
        errors = np.array([result["mean_heat_flux_stderr"].value for result in results])
        combined["mean_heat_flux_stderr"] = attrs.evolve(
            combined["mean_heat_flux_stderr"], value=float(np.sqrt(np.sum(errors**2)) / len(errors)),
            long_name="standard error of mean_heat_flux (the replicas' errors combined)")
        combined["mean_heat_flux_replica_stderr"] = Variable(
            float(combined["mean_heat_flux_spread"].value / np.sqrt(len(errors))), "W m-2",
            "standard error of mean_heat_flux from the scatter between replicas (spread / sqrt(R))")
        return combined
