"""What a writer needs to lay out a run's file: sizes, per-grain constants, global attributes."""
import hashlib
import json
import math

import numpy as np
import yaml

from granflow._version import __version__


def output_layout(simulation):
    """A dict: ``grains`` (count), ``radius``/``mass``/``inertia`` arrays (``inertia`` None when the
    grains do not rotate), ``species_index`` (each grain's species index) and ``species_names``
    (and, for a bed of several species, ``species``: each grain's species name, as the viewer
    writers take it from ``granflow.io.export.run_frames``),
    ``replicas`` (count) and ``grain_replica`` (each grain's replica), ``periodic`` (whether the
    cell has periodic axes: frames then carry image counts) and ``moving_lid`` (whether a lid
    moves with the base: frames then carry its work), ``fields``, ``compression`` and
    ``grain_every`` (the config's ``output``: the per-grain fields a frame writes, the record's
    zlib level, the frames that write them),
    ``attributes`` (global:
    text, and the damping of each pair type with a calibrated species pair — per species pair, in
    the order of ``granflow.config.contacts.PairModels.table``, when the bed has several species;
    NaN for a species pair whose law has no damping)."""
    config = simulation.config
    calibrated = {f"calibrated_damping_{pair}": _calibrated_damping(config, pair)
                  for pair, models in config.pair_models.items()
                  if any(contact.calibrated for contact in models.contacts)}
    return {
        "grains": simulation.state.count,
        "radius": simulation.state.radius,
        "mass": simulation.state.mass,
        "inertia": simulation.state.inertia,
        "species_index": simulation.state.species,
        "species_names": config.grains.names,
        **({"species": np.array(config.grains.names)[simulation.state.species]} if len(config.grains.names) > 1 else {}),
        "replicas": simulation.replicas,
        "grain_replica": simulation.replica_of,
        "periodic": config.cell.periodic,
        "moving_lid": simulation.moving_lid,
        "fields": config.output.fields,
        "compression": config.output.compression,
        "grain_every": config.output.grain_every,
        "attributes": {
            "title": "granflow DEM run of a vibrated granular bed",
            "Conventions": "CF-1.8",
            "source": f"granflow {__version__}",
            "granflow_version": __version__,
            "history": f"granflow {__version__}: granflow run",  # no timestamp: one seed, one file
            "run_id": run_identity(simulation),
            "config": config_text(config),
            "time_step": simulation.dt,
            "backend": simulation.backend,
            "threads": int(getattr(simulation.stepper, "threads", 1)),  # the compiled kernel's (numpy: one)
            **getattr(simulation.stepper, "file_attributes", {}),  # a backend's own (lammps: its commands)
            **calibrated,
        },
    }


def _calibrated_damping(config, pair):
    """A pair type's calibrated damping: one value, or one per species pair (table order; NaN
    where the species pair's law has no damping, its own law type's unit elsewhere)."""
    values = [float(getattr(contact.law, contact.law.damping_parameter)) if contact.law.damping_parameter
              else math.nan for contact in config.pair_models[pair].contacts]
    return values[0] if len(config.grains.species) == 1 else values


def run_identity(simulation):
    """The identity of a run (16 hex digits), written to its file (attribute ``run_id``) and to
    each of its checkpoints: a digest of the resolved config, the granflow version, the backend
    and the time step (``identity_data``). Runs with one identity are the same computation, bit
    for bit (the same seed gives the same run), so a checkpoint may continue exactly the files of
    its identity."""
    text = json.dumps([identity_data(simulation.config), __version__, simulation.backend, float(simulation.dt).hex()],
                      default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def config_text(config):
    """The resolved config as the YAML text a run file stores in its ``config`` attribute."""
    return yaml.safe_dump(config.to_dict(), sort_keys=False)


THREAD_COUNT = (("run", "threads"),)
"""(section, key) of the thread count: the threaded kernel's results are the single-thread
kernel's, bit for bit."""
NEUTRAL_SETTINGS = (("output", "path"), *THREAD_COUNT)
"""The settings that do not change a run's results: where its file goes, and its thread count."""


def identity_data(config):
    """What a run's identity (``run_identity``) hashes of its config: the resolved config as plain
    data without the thread count (so a config that does not set it has the identity it had
    before ``run.threads`` existed)."""
    return without_neutral_settings(config.to_dict(), THREAD_COUNT)


def without_neutral_settings(config_dict, settings=NEUTRAL_SETTINGS):
    """A resolved config as plain data (``Config.to_dict``) without ``settings`` (default
    ``NEUTRAL_SETTINGS``: what two runs must share to be the same computation)."""
    kept = dict(config_dict)
    for section, key in settings:
        if isinstance(kept.get(section), dict):
            kept[section] = {k: v for k, v in kept[section].items() if k != key}
    return kept


def same_computation(config_text_a, config_text_b):
    """Whether two run files' ``config`` attributes (``config_text``) describe the same
    computation (they may differ in ``NEUTRAL_SETTINGS``)."""
    return without_neutral_settings(yaml.safe_load(config_text_a) or {}) == \
        without_neutral_settings(yaml.safe_load(config_text_b) or {})
