"""``granflow single-particle CONFIG -o sp.nc``: the paper's single-grain study (section 2.3).

Reads a YAML study (see ``configs/single_particle.yaml``) into the frozen ``Study`` below with the
config layer (``read_yaml`` and ``structure``: every key is checked, an unknown, missing or
out-of-range one is a one-line error naming its dotted path; ``law`` is any registered contact
law), runs for each start convention the e_a(v/v_b) sweep (Fig. 4), the trajectories (Fig. 3)
and the (v/v_b, φ) phase map with its phase averages, and writes them to one netCDF file (CF
``units`` and ``long_name`` on every variable, the YAML text as the global attribute
``config``). Exit codes: 0 success, 2 bad input, 3 numerical failure.
"""
import math
import sys
import time
from pathlib import Path

import attrs
import numpy as np

from granflow._version import __version__
from granflow.analysis import single_particle as sp
from granflow.config.fields import boolean, build_component, component, join, number, parse_number, section, structure
from granflow.config.loader import read_yaml
from granflow.diagnostics.collision_types import FLAG_ATTRIBUTES
from granflow.drive.sine import Sine
from granflow.errors import ConfigError, InputError, NumericalError

DEFAULT_LAW = {"type": "hertz", "stiffness": sp.PAPER_STIFFNESS}
"""The paper's contact: elastic Hertz, K in N m^-3/2."""

TYPE_FLAGS = {**FLAG_ATTRIBUTES, "flag_values": np.array(FLAG_ATTRIBUTES["flag_values"], dtype=np.int8)}
"""CF flag attributes of the collision-type variables (codes of ``sp.COLLISION_TYPES``)."""


def _ratio_list(value, path):
    """A non-empty list of v/v_b values (> 0) as a tuple of floats."""
    if not isinstance(value, list) or not value:
        raise ConfigError(path, f"must be a non-empty list of numbers, got {value!r}")
    return tuple(parse_number(item, join(path, i), minimum=0, exclusive_minimum=True) for i, item in enumerate(value))


def _conventions(value, path):
    """A non-empty list of distinct names from ``sp.START_CONVENTIONS``, as a tuple."""
    if not isinstance(value, list) or not value:
        raise ConfigError(path, f"must be a non-empty list, got {value!r}")
    for i, name in enumerate(value):
        if name not in sp.START_CONVENTIONS:
            raise ConfigError(join(path, i), f"unknown start convention {name!r} "
                                             f"(known: {', '.join(sp.START_CONVENTIONS)})")
    if len(set(value)) != len(value):
        raise ConfigError(path, f"lists a convention twice: {value!r}")
    return tuple(value)


@attrs.frozen
class RangeSection:
    """``{start, stop, num}``: ``num`` v/v_b values from ``start`` to ``stop`` inclusive."""

    start: float = number(doc="first v/v_b", minimum=0, exclusive_minimum=True)
    stop: float = number(doc="last v/v_b", minimum=0, exclusive_minimum=True)
    num: int = number(doc="number of values", integer=True, minimum=1)

    def values(self):
        """The v/v_b values (np.linspace, endpoints included)."""
        return np.linspace(self.start, self.stop, self.num)


@attrs.frozen
class SweepSection:
    """``sweep``: e_a against v/v_b at one base phase (Fig. 4)."""

    velocity_ratio: RangeSection = section(RangeSection, doc="incoming speeds v/v_b", required=True)
    phase: float = number(0.0, doc="base phase at t = 0, rad")


@attrs.frozen
class TrajectorySection:
    """``trajectories``: z(t) and z_b(t) for a few incoming speeds (Fig. 3)."""

    velocity_ratios: tuple = attrs.field(metadata={"parse": _ratio_list, "doc": "incoming speeds v/v_b (a list)"})
    phase: float = number(0.0, doc="base phase at t = 0, rad")


@attrs.frozen
class PhaseMapSection:
    """``phase_map``: e_a and collision type over (v/v_b, φ), φ uniform in [0, 2π)."""

    velocity_ratio: RangeSection = section(RangeSection, doc="incoming speeds v/v_b", required=True)
    phases: int = number(doc="number of phases φ, uniform in [0, 2 pi)", integer=True, minimum=1)

    def phase_values(self):
        """The phases φ in rad (endpoint 2π excluded)."""
        return np.linspace(0.0, 2.0 * math.pi, self.phases, endpoint=False)


@attrs.frozen
class Study:
    """A validated single-particle study (the whole YAML file; SI units)."""

    frequency: float = number(doc="base frequency, Hz", minimum=0, exclusive_minimum=True)
    rms_velocity: float = number(doc="RMS base velocity v_b, m s-1", minimum=0, exclusive_minimum=True)
    sweep: SweepSection = section(SweepSection, doc="the velocity sweep", required=True)
    trajectories: TrajectorySection = section(TrajectorySection, doc="the trajectories", required=True)
    phase_map: PhaseMapSection = section(PhaseMapSection, doc="the phase map", required=True)
    mass: float = number(sp.PAPER_MASS, doc="grain mass, kg", minimum=0, exclusive_minimum=True)
    gravity: bool = boolean(False, doc="whether g = 9.81 m s-2 acts downwards")
    law: object = component("contact_law", attrs.Factory(lambda: build_component("contact_law", DEFAULT_LAW, "law")),
                            doc="contact law (default: elastic Hertz with the paper's stiffness)")
    conventions: tuple = attrs.field(default=sp.START_CONVENTIONS, metadata={
        "parse": _conventions, "doc": f"start conventions to run ({', '.join(sp.START_CONVENTIONS)})"})

    def keywords(self):
        """The keyword arguments shared by ``single_particle`` and ``phase_map``."""
        return dict(frequency=self.frequency, rms_velocity=self.rms_velocity, gravity=self.gravity,
                    law=self.law, mass=self.mass)


def add_arguments(parser):
    """Add the subcommand's arguments to an argparse parser."""
    parser.add_argument("config", metavar="CONFIG", help="YAML study file (see configs/single_particle.yaml)")
    parser.add_argument("-o", "--output", metavar="OUT.nc", default=None,
                        help="netCDF file to write (default: CONFIG with the suffix .nc, in the current directory)")


def main(args):
    """Run the study named by ``args.config`` and write ``args.output``; returns the exit code."""
    study = load_study(args.config)
    config_text = Path(args.config).read_text(encoding="utf-8")  # readable: read_yaml just read it
    output = Path(args.output) if args.output else Path(Path(args.config).stem + ".nc")
    started = time.perf_counter()
    write_netcdf(output, study, run_study(study), config_text)
    print(f"wrote {output} ({time.perf_counter() - started:.1f} s)")
    return 0


def load_study(path):
    """The validated Study of a YAML file; InputError (ConfigError naming the key) otherwise."""
    return structure(Study, read_yaml(path))


def run_study(study):
    """{convention: (sweep results, trajectory results, PhaseMap)} for every start convention."""
    keywords = study.keywords()
    results = {}
    for convention in study.conventions:
        def run(ratio, phase):
            return sp.single_particle(ratio * study.rms_velocity, phase=phase, start_height=convention, **keywords)

        results[convention] = (
            [run(ratio, study.sweep.phase) for ratio in study.sweep.velocity_ratio.values()],
            [run(ratio, study.trajectories.phase) for ratio in study.trajectories.velocity_ratios],
            sp.phase_map(velocity_ratios=study.phase_map.velocity_ratio.values(),
                         phases=study.phase_map.phase_values(), start_height=convention, **keywords))
    return results


def write_netcdf(path, study, results, config_text):
    """Write the results of ``run_study`` to a CF-style netCDF file at ``path`` (``config_text``:
    the study's YAML, stored as the global attribute ``config``)."""
    import netCDF4

    conventions = list(results)
    sweeps = [results[name][0] for name in conventions]
    trajectories = [results[name][1] for name in conventions]
    maps = [results[name][2] for name in conventions]
    with netCDF4.Dataset(path, "w") as ds:
        _global_attributes(ds, config_text)
        for name, size in (("convention", len(conventions)), ("sweep", study.sweep.velocity_ratio.num),
                           ("trajectory", len(study.trajectories.velocity_ratios)),
                           ("sample", max(r.trajectory.time.size for group in trajectories for r in group)),
                           ("map_velocity", study.phase_map.velocity_ratio.num), ("map_phase", study.phase_map.phases)):
            ds.createDimension(name, size)
        _write_settings(ds, study, conventions)
        _write_interactions(ds, "sweep", ("convention", "sweep"), sweeps)
        _write_interactions(ds, "trajectory", ("convention", "trajectory"), trajectories)
        _write_trajectories(ds, trajectories)
        _write_maps(ds, maps)


def _global_attributes(ds, config_text):
    ds.Conventions = "CF-1.8"
    ds.title = "Single grain on a sinusoidally vibrated base (Sheikh, Manzoor & Ali 2015, section 2.3)"
    ds.source = f"granflow {__version__}"
    ds.granflow_version = __version__
    ds.config = config_text
    ds.collision_types = (f"I: 1 contact episode; II: {sp.TYPE_II_EPISODES} episodes; extended_II: "
                          f">= {sp.EXTENDED_MIN_EPISODES} episodes or total contact time > "
                          f"{sp.EXTENDED_CONTACT_TIME_FACTOR:g} x the Hertz contact time at the incoming speed, "
                          f"or captured (not released within {sp.MAX_BASE_PERIODS:g} base periods)")
    ds.start_conventions = "base: grain on the base surface at t = 0, z = a (1 - sin phi); stroke_top: z = 2a"
    ds.velocity_ratio_reference = "v_b is the RMS base velocity; the peak base speed is sqrt(2) v_b"


def _variable(ds, name, dims, data, units, long_name, dtype="f8", **attributes):
    """Create and fill one variable with its CF ``units`` and ``long_name``."""
    fill = {"fill_value": np.nan} if dtype == "f8" and dims else {}
    variable = ds.createVariable(name, dtype, dims, **fill)
    variable.units, variable.long_name = units, long_name
    for key, value in attributes.items():
        variable.setncattr(key, value)
    variable[...] = data
    return variable


def _write_settings(ds, study, conventions):
    drive = Sine(frequency=study.frequency, rms_velocity=study.rms_velocity)
    ratio = "incoming speed over RMS base velocity v/v_b"
    _variable(ds, "convention", ("convention",), np.array(conventions, dtype=object), "1", "start convention",
              dtype=str)
    _variable(ds, "frequency", (), study.frequency, "Hz", "base vibration frequency")
    _variable(ds, "rms_velocity", (), study.rms_velocity, "m s-1", "RMS base velocity v_b")
    _variable(ds, "base_amplitude", (), drive.a, "m", "base amplitude a (eq. 3)")
    _variable(ds, "mass", (), study.mass, "kg", "grain mass")
    _variable(ds, "contact_time_at_rms_velocity", (), study.law.contact_time(study.mass, study.rms_velocity), "s",
              "estimated contact time of an impact at v_b on a fixed base")
    _variable(ds, "sweep_phase", (), study.sweep.phase, "rad", "base phase at t = 0 of the velocity sweep")
    _variable(ds, "trajectory_phase", (), study.trajectories.phase, "rad", "base phase at t = 0 of the trajectories")
    _variable(ds, "sweep_velocity_ratio", ("sweep",), study.sweep.velocity_ratio.values(), "1", ratio)
    _variable(ds, "trajectory_velocity_ratio", ("trajectory",), np.array(study.trajectories.velocity_ratios), "1",
              ratio)
    _variable(ds, "map_velocity_ratio", ("map_velocity",), study.phase_map.velocity_ratio.values(), "1", ratio)
    _variable(ds, "map_phase", ("map_phase",), study.phase_map.phase_values(), "rad", "base phase at t = 0")


def _write_interactions(ds, prefix, dims, groups):
    """Per-interaction summaries (groups of SingleParticleResults, one group per convention)."""
    def table(attribute):
        return np.array([[getattr(result, attribute) for result in group] for group in groups])

    _variable(ds, f"{prefix}_start_height", dims, table("start_height"), "m", "start height in eq. 3 coordinates")
    _variable(ds, f"{prefix}_apparent_restitution", dims, table("apparent_restitution"), "1",
              "apparent restitution e_a = v+/v- at the start height (NaN if captured)")
    _variable(ds, f"{prefix}_outgoing_velocity", dims, table("outgoing_velocity"), "m s-1",
              "upward speed v+ referred to the start height")
    _variable(ds, f"{prefix}_contact_time", dims, table("contact_time"), "s", "total contact time of the interaction")
    _variable(ds, f"{prefix}_episodes", dims, np.array([[len(r.episodes) for r in g] for g in groups]), "1",
              "number of contact episodes", dtype="i4")
    _variable(ds, f"{prefix}_collision_type", dims, table("type_code"), "1", "collision type", dtype="i1", **TYPE_FLAGS)
    _variable(ds, f"{prefix}_captured", dims, table("captured").astype(np.int8), "1",
              "grain not released within the time limit", dtype="i1",
              flag_values=np.array([0, 1], dtype=np.int8), flag_meanings="released captured")


def _write_trajectories(ds, groups):
    """Trajectories padded with NaN along ``sample``."""
    size = len(ds.dimensions["sample"])
    dims = ("convention", "trajectory", "sample")
    for field, name, units, long_name in (
            ("time", "trajectory_time", "s", "time since the start"),
            ("position", "trajectory_z", "m", "grain height z (eq. 5)"),
            ("velocity", "trajectory_velocity", "m s-1", "grain velocity dz/dt"),
            ("base_position", "trajectory_base_z", "m", "base height z_b (eq. 3)")):
        data = np.full((len(groups), len(groups[0]), size), np.nan)
        for i, group in enumerate(groups):
            for j, result in enumerate(group):
                values = getattr(result.trajectory, field)
                data[i, j, :values.size] = values
        _variable(ds, name, dims, data, units, long_name)


def _write_maps(ds, maps):
    dims = ("convention", "map_velocity", "map_phase")
    _variable(ds, "map_apparent_restitution", dims, np.array([m.apparent_restitution for m in maps]), "1",
              "apparent restitution e_a (NaN if captured)")
    _variable(ds, "map_collision_type", dims, np.array([m.type_code for m in maps]), "1", "collision type",
              dtype="i1", **TYPE_FLAGS)
    _variable(ds, "map_episodes", dims, np.array([m.episodes for m in maps]), "1", "number of contact episodes", dtype="i4")
    _variable(ds, "map_start_weight", dims, np.array([m.start_weights for m in maps]), "m s-1",
              "arrival rate weight of the start (approach speed to the start surface)")
    _variable(ds, "phase_averaged_restitution", ("convention", "map_velocity"),
              np.array([m.phase_averaged_restitution for m in maps]), "1", "e_a averaged uniformly over the phase")
    _variable(ds, "flux_weighted_restitution", ("convention", "map_velocity"),
              np.array([m.flux_weighted_restitution for m in maps]), "1",
              "e_a averaged over the phase weighted by the arrival rate")
