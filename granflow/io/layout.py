"""What a writer needs to lay out a run's file: sizes, per-grain constants, global attributes."""
import yaml

from granflow._version import __version__


def output_layout(simulation):
    """A dict: ``grains`` (count), ``radius``/``mass`` arrays, ``replicas`` (count) and
    ``grain_replica`` (each grain's replica), ``attributes`` (global, text)."""
    config = simulation.config
    calibrated = {f"calibrated_damping_{pair}": contact.law.parameters()[contact.law.parameter_names().index(
                  contact.law.damping_parameter)]
                  for pair, contact in config.contacts.items() if contact.calibrated}
    return {
        "grains": simulation.state.count,
        "radius": simulation.state.radius,
        "mass": simulation.state.mass,
        "replicas": simulation.replicas,
        "grain_replica": simulation.replica_of,
        "attributes": {
            "title": "granflow DEM run of a vibrated granular bed",
            "Conventions": "CF-1.8",
            "source": f"granflow {__version__}",
            "granflow_version": __version__,
            "config": config_text(config),
            "time_step": simulation.dt,
            "backend": simulation.backend,
            **calibrated,
        },
    }


def config_text(config):
    """The resolved config as the YAML text a run file stores in its ``config`` attribute."""
    return yaml.safe_dump(config.to_dict(), sort_keys=False)
