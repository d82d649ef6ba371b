"""The search space of a study, read with Hydra's own override parser: interval(a, b) is a float (an int when both
ends are ints; tag(log, ...) samples it log-uniformly), choice(...) and comma lists are categorical, range(a, b, s)
is an int with step s (categorical for float ranges); every other override is fixed for all trials.

Optuna is used directly rather than through hydra-optuna-sweeper: the plugin runs only under @hydra.main's
multirun (this toolkit composes with the compose API), and its pin of optuna 2.10, whose SQL storage fails on the
SQLAlchemy 2 that MLflow 3 needs, leaves no resumable study.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass
from typing import Any

from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import ChoiceSweep, IntervalSweep, Override, RangeSweep
from hydra.errors import HydraException

from wavelander.config.compose import compose, config_dir
from wavelander.errors import ConfigError

NOT_TUNABLE = ("output_dir", "tracking", "ablation", "tune", "resume", "run_name", "device", "seed")
"""Keys (and key prefixes) that say where or how a study runs, not what a trial is."""
PLACEMENT = ("output_dir", "tracking", "run_name", "tune.trials", "eval.threads", "ppo.torch_threads")
"""Override keys left out of the study folder's identity: a re-run with more trials or another folder extends the
same study."""


INT_INTERVAL = re.compile(r"interval\(\s*[-+]?\d+\s*,\s*[-+]?\d+\s*\)")
"""interval(a, b) with both ends written as integers: an int parameter."""


@dataclass(frozen=True)
class Parameter:
    """One tuned key: its Optuna kind and what it is sampled from."""

    key: str
    kind: str
    """'float', 'int' or 'categorical'."""
    low: float = 0.0
    high: float = 0.0
    step: int | None = None
    log: bool = False
    choices: tuple[str, ...] = ()
    """Override values (as written) of a categorical parameter."""

    def suggest(self, trial: Any) -> str:
        """Sample this parameter in an Optuna trial; returns the override key=value."""
        if self.kind == "float":
            value: Any = trial.suggest_float(self.key, self.low, self.high, log=self.log)
        elif self.kind == "int":
            value = trial.suggest_int(self.key, int(self.low), int(self.high), step=self.step or 1, log=self.log)
        else:
            value = trial.suggest_categorical(self.key, list(self.choices))
        return f"{self.key}={value!r}" if self.kind == "float" else f"{self.key}={value}"

    def describe(self) -> str:
        """One line for --dry-run."""
        if self.kind == "categorical":
            return f"{self.key}: one of {', '.join(self.choices)}"
        spacing = "log-uniform" if self.log else "uniform"
        step = f", step {self.step}" if self.step else ""
        return f"{self.key}: {self.kind} in [{self.low}, {self.high}] ({spacing}{step})"


@dataclass(frozen=True)
class Space:
    """The fixed overrides and the tuned parameters of a study."""

    fixed: tuple[str, ...]
    parameters: tuple[Parameter, ...]

    @property
    def trains(self) -> bool:
        """Whether a trial trains a policy: some tuned key is not an evaluation key."""
        return any(not p.key.startswith("eval.") for p in self.parameters)

    def shown(self, overrides: list[str]) -> str:
        """A trial's overrides as tune prints them: sampled floats to 4 significant digits, which read at a glance
        (trials.json and best.yaml keep every digit)."""
        floats = {p.key for p in self.parameters if p.kind == "float"}
        pairs = [override.split("=", 1) for override in overrides]
        return " ".join(f"{key}={float(value):.4g}" if key in floats else f"{key}={value}" for key, value in pairs)

    def identity(self) -> str:
        """8 hex digits naming the study: its space and every fixed override that is not placement."""
        fixed = sorted(o for o in self.fixed if not o.startswith(PLACEMENT))
        text = json.dumps([fixed, [p.describe() for p in self.parameters]])
        return hashlib.sha256(text.encode()).hexdigest()[:8]


def _parameter(override: Override) -> Parameter:
    key = override.get_key_element()
    sweep = override.value()
    log = isinstance(sweep, IntervalSweep) and "log" in sweep.tags
    if isinstance(sweep, IntervalSweep):
        ints = INT_INTERVAL.search(override.input_line or "") is not None  # Hydra's parser makes both ends floats
        return Parameter(key, "int" if ints else "float", float(sweep.start or 0), float(sweep.end or 0), log=log)
    if isinstance(sweep, RangeSweep) and not sweep.step:
        raise ConfigError(f"{override.input_line}: a range with step 0 has no values", fix="give a non-zero step")
    if isinstance(sweep, RangeSweep) and all(isinstance(v, int) for v in (sweep.start, sweep.stop, sweep.step)):
        step = int(sweep.step or 1)
        last = int(sweep.start or 0) + step * ((int(sweep.stop or 0) - int(sweep.start or 0) - 1) // step)
        return Parameter(key, "int", float(sweep.start or 0), float(last), step=step)
    if isinstance(sweep, (ChoiceSweep, RangeSweep)):
        return Parameter(key, "categorical", choices=tuple(override.sweep_string_iterator()))
    raise ConfigError(f"{override.input_line}: cannot tune this sweep", fix="use interval(), choice() or range()")


def parse_space(arguments: list[str]) -> Space:
    """The study's space from the command's overrides, every key checked against the schema (ConfigError)."""
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(config_dir()), version_base=None):
            parser = OverridesParser.create(config_loader=GlobalHydra.instance().config_loader())
            parsed = parser.parse_overrides(list(arguments))
    except (HydraException, ValueError) as error:  # range(a, b, 0) is Python's ValueError
        raise ConfigError(f"cannot parse override: {str(error).splitlines()[0]}", fix="use Hydra's syntax") from None
    finally:
        GlobalHydra.instance().clear()
    fixed = tuple(f"{o.get_key_element()}={o.get_value_element_as_str()}" for o in parsed if not o.is_sweep_override())
    parameters = tuple(_parameter(o) for o in parsed if o.is_sweep_override())
    if not parameters:
        raise ConfigError(
            "nothing to tune: no override has a search space", fix="give a key one, e.g. 'a=interval(0.1,0.5)'"
        )
    for parameter in parameters:
        key = parameter.key
        if any(key == k or key.startswith(f"{k}.") for k in NOT_TUNABLE):
            raise ConfigError(f"'{key}' cannot be tuned: it says how the study runs", fix="give it a single value")
        if parameter.kind != "categorical" and not parameter.low < parameter.high:
            raise ConfigError(f"{key}: empty search space [{parameter.low}, {parameter.high}]", fix="give low < high")
        for probe in parameter.choices or (parameter.low, parameter.high):  # both ends, every choice
            text = probe if isinstance(probe, str) else repr(int(probe) if parameter.kind == "int" else probe)
            try:
                compose([*fixed, f"{key}={text}"])
            except ConfigError as error:
                raise ConfigError(f"tuned key {key}: {error.problem}", fix=error.fix) from None
    return Space(fixed=fixed, parameters=parameters)
