"""What one run is given: each setting once (a flag and its override, `--seeds 7 eval.seeds=5`, or one key repeated,
is an error naming both values rather than a silent winner) and one value per key (`key=a,b` is a sweep, which
`ablate` runs)."""

from __future__ import annotations

from wavelander.errors import ConfigError


def check_given_once(overrides: list[str]) -> None:
    """Raise ConfigError for a key given two values, or a sweep given to a command that runs once; overrides Hydra
    cannot parse are left to composing, which reports them."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except HydraException:
        return
    seen: dict[str, str] = {}
    for override in parsed:
        if override.is_sweep_override():
            raise ConfigError(
                f"{override.input_line} is a sweep (several values), and this command runs once",
                fix=f"give one value, or sweep it with `wavelander ablate {override.input_line}`",
            )
        key, value = override.get_key_element(), override.get_value_element_as_str()
        if override.is_add() or override.is_delete() or seen.get(key, value) == value:
            seen[key] = value
            continue
        raise ConfigError(
            f"{key} is given twice, as {seen[key]} and as {value} (a flag and its override, or a repeated key)",
            fix=f"give {key} once, as its flag or as {key}=",
        )
