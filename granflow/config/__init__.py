"""Configuration: YAML -> validated frozen attrs objects."""
from granflow.config.loader import apply_override, load_config, parse_yaml, read_yaml
from granflow.config.schema import PAIR_TYPES, Config, config_from_dict

__all__ = ["load_config", "config_from_dict", "apply_override", "parse_yaml", "read_yaml", "Config", "PAIR_TYPES"]
