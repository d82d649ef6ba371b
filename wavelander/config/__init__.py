"""Typed configuration: dataclass schemas in Hydra's ConfigStore, YAML presets in conf/, compose and validate."""

from wavelander.config.compose import compose, config_dir, register_schemas
from wavelander.config.root import RootConfig

__all__ = ["RootConfig", "compose", "config_dir", "register_schemas"]
