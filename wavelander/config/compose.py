"""Compose a RootConfig from conf/ and command-line overrides, turning Hydra's errors into one-line ones."""

from __future__ import annotations

import copy
import dataclasses
import difflib
import hashlib
import re
from importlib import resources
from pathlib import Path

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException, ValidationError

from wavelander.config.fields import validate
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError

GROUPS = (
    *("wave", "vehicle", "reward", "curriculum", "ppo", "eval", "disturbance", "experiment"),
    "eval/wait_calm",
)
"""Config groups with presets under conf/<group>/ (experiment: recipes that set keys of several groups;
eval/wait_calm: tuned wait_calm parameters, applied after the eval preset)."""


def config_dir() -> Path:
    """The conf/ folder: conf/ beside the package in a source checkout (so that each checkout, worktree included,
    uses its own presets), else the installed package's wavelander.conf."""
    beside = Path(__file__).resolve().parents[2] / "conf"
    if (beside / "config.yaml").is_file():
        return beside
    return Path(str(resources.files("wavelander.conf")))


def register_schemas() -> None:
    """Register the root schema so that conf/config.yaml's defaults list can extend it, once per process (storing
    converts the whole dataclass tree, about 0.2 s)."""
    store = ConfigStore.instance()
    if "wavelander_schema.yaml" not in store.repo:
        store.store(name="wavelander_schema", node=RootConfig)


def available_options(group: str) -> list[str]:
    """Preset names of a config group, from the YAML files in conf/<group>/."""
    return sorted(p.stem for p in (config_dir() / group).glob("*.yaml"))


def _missing_option(error: MissingConfigException, overrides: list[str]) -> ConfigError:
    for group in GROUPS:
        for item in overrides:
            key, _, value = item.lstrip("+~").partition("=")
            if key == group and value not in available_options(group):
                options = ", ".join(available_options(group))
                return ConfigError(
                    f"unknown {group} option '{value}'",
                    fix=f"choose one of {group}: {options}",
                )
    return ConfigError(str(error).splitlines()[0], fix="check the group names in your overrides")


def unknown_key(key: str) -> ConfigError:
    """'key is not a config option', naming the nearest valid key when one is close (a typo)."""
    from wavelander.config.completion import dotted_keys

    valid = [*GROUPS, *(k.rstrip("=") for k in dotted_keys())]
    nearest = difflib.get_close_matches(key, valid, n=1, cutoff=0.75)
    fix = f"did you mean {nearest[0]}?" if nearest else "see the keys a plain --dry-run prints"
    return ConfigError(f"'{key}' is not a config option", fix=fix)


def _omegaconf_error(error: OmegaConfBaseException) -> ConfigError:
    key = getattr(error, "full_key", None) or "?"
    if isinstance(error, (ConfigKeyError, ConfigAttributeError)):
        return unknown_key(str(key))
    if isinstance(error, ValidationError):
        message = str(error).splitlines()[0]
        if "is not a ListConfig" in message:
            value = f"[{error.value}]" if getattr(error, "value", None) is not None else "[a,b]"
            return ConfigError(f"{key} takes a list, not one value", fix=f"write {key}={value}")
        expected = re.search(r"converted to (\w+)", message)
        kind = expected.group(1).lower() if expected else "the declared type"
        return ConfigError(f"{key}: {message}", fix=f"give {key} a value of type {kind}")
    return ConfigError(str(error).splitlines()[0], fix="check your overrides")


def quote_value(value: object) -> str:
    """A value in Hydra's override grammar: strings single-quoted, with Hydra's escapes (a quote, and the
    backslashes before a quote or at the end, are escaped)."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (int, float)):
        return repr(value)
    text = re.sub(r"(\\*)'", lambda m: m.group(1) * 2 + "\\'", str(value))
    return "'" + re.sub(r"(\\+)$", lambda m: m.group(1) * 2, text) + "'"


def _refuse_group_lists(overrides: list[str]) -> None:
    """A list for a preset group (wave=[30deg,40deg]) makes Hydra merge the presets into one, the last winning."""
    for item in overrides:
        key, _, value = item.lstrip("+~").partition("=")
        if key in GROUPS and value.strip().startswith("["):
            plural = {"wave": "eval.waves", "vehicle": "eval.vehicles"}.get(key)
            raise ConfigError(
                f"{item} selects several {key} presets, which would be merged into one (the last wins)",
                fix=f"give one {key} preset" + (f", or list several with {plural}={value}" if plural else ""),
            )


PATH_KEYS = ("resume", "eval.policy", "deploy.policy", "export.source", "wave.replay.path", "output_dir")
"""Keys whose values are paths: an unquoted value is quoted, so that a folder name with '=' (as older run
folders have) or another Hydra special character is taken as it is."""


def quote_paths(overrides: list[str]) -> list[str]:
    """The overrides with every unquoted path value (not null) quoted for Hydra."""
    quoted = []
    for item in overrides:
        key, sign, value = item.partition("=")
        if sign and key in PATH_KEYS and value and value[0] not in "'\"" and value not in ("null", "None"):
            item = f"{key}={quote_value(value)}"
        quoted.append(item)
    return quoted


def compose_dict(overrides: list[str]) -> DictConfig:
    """Compose conf/config.yaml with the overrides into a typed DictConfig (no range checks yet)."""
    _refuse_group_lists(list(overrides))
    overrides = quote_paths(list(overrides))
    register_schemas()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(config_dir()), version_base=None):
            return hydra_compose(config_name="config", overrides=list(overrides))
    except MissingConfigException as error:
        raise _missing_option(error, overrides) from None
    except OverrideParseException as error:
        raise ConfigError(
            f"cannot parse override: {str(error).splitlines()[0]}", fix="write overrides as key=value"
        ) from None
    except ConfigCompositionException as error:
        cause = error.__cause__
        if isinstance(cause, OmegaConfBaseException):
            raise _omegaconf_error(cause) from None
        if isinstance(cause, MissingConfigException):
            raise _missing_option(cause, overrides) from None
        raise ConfigError(str(error).splitlines()[0], fix="check your overrides") from None
    except OmegaConfBaseException as error:
        raise _omegaconf_error(error) from None
    except (ValueError, TypeError) as error:  # Hydra raises these for overrides such as '=5'
        raise ConfigError(
            f"cannot use the overrides {' '.join(overrides)}: {str(error).splitlines()[0]}",
            fix="write overrides as key=value, with a config key before '='",
        ) from None
    finally:
        GlobalHydra.instance().clear()


def _unknown_key(cfg: DictConfig, schema: type, prefix: str = "") -> str | None:
    """First key of cfg that the schema does not declare (Hydra's '+key=value' can add one)."""
    declared = {f.name for f in dataclasses.fields(schema)}
    for key in cfg:
        if key not in declared:
            return prefix + str(key)
        value = cfg[key]
        node_type = OmegaConf.get_type(value) if isinstance(value, DictConfig) else None
        if node_type is not None and dataclasses.is_dataclass(node_type):
            found = _unknown_key(value, node_type, f"{prefix}{key!s}.")
            if found:
                return found
    return None


def to_config(cfg: DictConfig) -> RootConfig:
    """Turn a composed DictConfig into a validated RootConfig object."""
    unknown = _unknown_key(cfg, RootConfig)
    if unknown is not None:
        raise unknown_key(unknown)
    try:
        config = OmegaConf.to_object(cfg)
    except OmegaConfBaseException as error:
        raise _omegaconf_error(error) from None
    if not isinstance(config, RootConfig):
        raise ConfigError("the composed config is not a RootConfig", fix="extend wavelander_schema in conf/config.yaml")
    validate(config)
    return config


def _presets_state() -> tuple[str, str]:
    """conf/ and a digest of its YAML files' names and contents: what a composition reads besides its overrides."""
    root = config_dir()
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.yaml")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return str(root), digest.hexdigest()


_COMPOSED: dict[tuple[tuple[str, ...], tuple[str, str]], RootConfig] = {}
"""Configs composed in this process, by overrides and presets state (at most COMPOSED_KEPT)."""
COMPOSED_KEPT = 256
"""Compositions kept before the memo starts again (a tuning study composes one per trial)."""


def compose(overrides: list[str] | tuple[str, ...] = ()) -> RootConfig:
    """Compose and validate: the config every stage runs with.

    Composition is a pure function of the overrides and conf/'s files, and Hydra takes about half a second per
    call, so a process composes each distinct set once (an ablation plan composes the same presets for every
    cell) and hands out copies; editing a preset composes afresh.
    """
    key = (tuple(overrides), _presets_state())
    if key not in _COMPOSED:
        if len(_COMPOSED) >= COMPOSED_KEPT:
            _COMPOSED.clear()
        _COMPOSED[key] = to_config(compose_dict(list(overrides)))
    return copy.deepcopy(_COMPOSED[key])
