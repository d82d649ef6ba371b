"""Run a study: ask Optuna for a trial, fly it (training first when it tunes training keys), tell the result, and
keep every trial in trials.json so that an interrupted study resumes where it stopped.

Each trial is a run context (an MLflow child of the study's run) in trials/<its overrides>-<hash>/; its training
and evaluation go through the ablation cell's train_policy and evaluate_policy, so a trial interrupted mid-way is
finished, not redone, when the study resumes. The sampler's state is its seed and the answers it was given, so a
resumed study asks it again for every recorded trial and tells it the recorded outcome: it then samples on as the
uninterrupted study would, and the interrupted trial is the one it asks for again.
"""

from __future__ import annotations

import hashlib
import json
import math
import warnings
from pathlib import Path
from typing import Any

import yaml

from wavelander import atomic
from wavelander.ablation.cell import evaluate_policy, train_policy
from wavelander.config.compose import compose, quote_value
from wavelander.config.root import RootConfig
from wavelander.config.tune import METRICS
from wavelander.errors import ConfigError, WavelanderError
from wavelander.runtime.run_context import RunContext, run_context, safe_name
from wavelander.tuning.space import PLACEMENT, Space


class FailureBudget(WavelanderError):
    """tune.max_failures trials failed: the study stops (its trials so far are kept)."""

    exit_code = 1


TRIALS = "trials.json"
"""The study folder's record of every trial asked so far (state, parameters, value)."""
BEST = "best.yaml"
"""The best trial so far: its overrides on one line, its value and the study's tuning seeds and budget."""


def read_trials(study_dir: Path) -> list[dict[str, Any]]:
    """The trials recorded in study_dir (none for a new study)."""
    path = study_dir / TRIALS
    return json.loads(path.read_text())["trials"] if path.is_file() else []


def objective(summary: dict[str, Any], metric: str) -> float:
    """The metric averaged over the summary's cells (NaN when no cell has it, e.g. no landing at all)."""
    values = [c[metric] for c in summary["cells"] if c.get(metric) is not None]
    return float(sum(values) / len(values)) if values else math.nan


def check_seeds(config: RootConfig) -> None:
    """Tuning episodes must not be the report's: their master seeds differ."""
    if config.tune.master_seed == config.seed:
        raise ConfigError(
            f"tune.master_seed={config.seed} is the report's master seed: tuning would fly the report's episodes",
            fix="set tune.master_seed to another value than seed",
        )


def describe(config: RootConfig, space: Space, folder: Path) -> str:
    """What a study would run (--dry-run)."""
    tune = config.tune
    lines = [
        f"study folder: {folder}",
        f"{tune.trials} trials, {tune.seeds} tuning seeds per cell (master seed {tune.master_seed}), objective: "
        f"mean {tune.metric} ({METRICS[tune.metric]}) over {config.eval.strategies} x "
        f"{config.eval.vehicles or [config.vehicle.name]} x {config.eval.waves or [config.wave.name]}"
        + ("; every trial trains a policy" if space.trains else ""),
        *(f"  {parameter.describe()}" for parameter in space.parameters),
    ]
    return "\n".join(lines)


def study_dir(config: RootConfig, space: Space) -> Path:
    """The study's folder: a readable label and a hash of its space, fixed overrides and tuning settings (trials
    aside), so that the same command finds the same study (which is what makes a re-run resume it)."""
    settings = {k: v for k, v in vars(config.tune).items() if k not in ("trials", "max_failures")}
    digest = hashlib.sha256(json.dumps([space.identity(), settings], sort_keys=True).encode()).hexdigest()[:8]
    label = safe_name("_".join(p.key for p in space.parameters))[:80]
    return Path(config.output_dir) / "tune" / f"{label}-{digest}"


def _trial_dir(study_dir: Path, overrides: list[str]) -> Path:
    digest = hashlib.sha256(json.dumps(overrides).encode()).hexdigest()[:8]
    return study_dir / "trials" / f"{safe_name('_'.join(overrides))[:60]}-{digest}"


def run_trial(config: RootConfig, ctx: RunContext, space: Space, overrides: list[str], trial_dir: Path) -> float:
    """Fly one trial into trial_dir (train, export and evaluate when it tunes training keys); its objective."""
    tune = config.tune
    where = [f"output_dir={quote_value(str(trial_dir))}", f"tracking.uri={quote_value(ctx.tracker.uri)}"]
    base = [*ctx.overrides, *overrides, *where]
    trial_config = compose(base)
    evaluation = [f"seed={tune.master_seed}", f"eval.seeds={tune.seeds}"]
    with run_context(trial_config, "tune-trial", overrides, parent_run_id=ctx.mlflow_run_id, run_dir=trial_dir) as t:
        t.log_params({o.split("=", 1)[0]: o.split("=", 1)[1] for o in overrides})
        if space.trains:
            train_dir = train_policy(trial_dir / "train", [*base, f"seed={config.seed}"], t)
            policy = quote_value(str(train_dir / "exported" / "policy.pt"))
            evaluation += ["eval.strategies=[wavelander]", f"eval.policy={policy}"]
        eval_dir = evaluate_policy(trial_dir / "evaluate", [*base, *evaluation], t)
        value = objective(json.loads((eval_dir / "summary.json").read_text()), tune.metric)
        if not math.isnan(value):
            t.log_metrics({tune.metric: value})
    return value


def _write_best(study_dir: Path, config: RootConfig, trials: list[dict[str, Any]], space: Space) -> dict | None:
    done = [t for t in trials if t["state"] == "COMPLETE"]
    if not done:
        return None
    sign = 1.0 if METRICS[config.tune.metric] == "maximize" else -1.0
    best = max(done, key=lambda t: (sign * t["value"], -t["number"]))
    tune = config.tune
    payload = {
        "overrides": best["overrides"],
        "line": " ".join(best["overrides"]),
        "metric": tune.metric,
        "direction": METRICS[tune.metric],
        "value": best["value"],
        "trial": best["number"],
        "fixed": [o for o in space.fixed if not o.startswith((*PLACEMENT, "tune."))],
        "tuning": {
            "master_seed": tune.master_seed,
            "seeds": tune.seeds,
            "vehicles": list(config.eval.vehicles or [config.vehicle.name]),
            "waves": list(config.eval.waves or [config.wave.name]),
            "strategies": list(config.eval.strategies),
            "trials_complete": len(done),
            "sampler_seed": tune.sampler_seed,
        },
    }
    atomic.write_text(study_dir / BEST, yaml.safe_dump(payload, sort_keys=False, width=10**6))
    return payload


def _replay(study: Any, space: Space, trials: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], Any]:
    """Ask the sampler again for every recorded trial, in order, and tell it the recorded outcome: its state is its
    seed and the answers it was given, so it then samples on as the uninterrupted study would. Returns the finished
    records and, for an interrupted one, its trial asked again with its overrides (to be flown: its folder keeps
    what it finished). A record the sampler does not give again (another Optuna version or sampler) is added as it
    was recorded instead, and the study samples on from the records, no longer as it would have."""
    from optuna.distributions import json_to_distribution
    from optuna.trial import TrialState, create_trial

    kept: list[dict[str, Any]] = []
    replaying = True
    for record in trials:
        if replaying:
            trial = study.ask()
            overrides = [parameter.suggest(trial) for parameter in space.parameters]
            if overrides == record["overrides"] and record["state"] == "RUNNING":
                return kept, (trial, overrides)
            if overrides == record["overrides"]:
                if record["state"] == "COMPLETE":
                    study.tell(trial, record["value"])
                else:
                    study.tell(trial, state=TrialState.FAIL)
                kept.append(record)
                continue
            study.tell(trial, state=TrialState.FAIL)
            replaying = False
        distributions = {k: json_to_distribution(v) for k, v in record["distributions"].items()}
        if record["state"] == "COMPLETE":
            study.add_trial(create_trial(params=record["params"], distributions=distributions, value=record["value"]))
        elif record["state"] == "RUNNING":
            study.enqueue_trial(record["params"])
        if record["state"] != "RUNNING":
            kept.append(record)
    return kept, None


def run_study(config: RootConfig, ctx: RunContext, space: Space) -> dict | None:
    """Run the study in ctx.run_dir until it holds tune.trials finished trials; returns best.yaml's content."""
    import optuna
    from optuna.distributions import distribution_to_json
    from optuna.trial import TrialState

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)  # add_trial, enqueue_trial in optuna 2
    tune = config.tune
    study_dir = Path(ctx.run_dir)
    sampler = optuna.samplers.TPESampler(seed=tune.sampler_seed)
    study = optuna.create_study(direction=METRICS[tune.metric], sampler=sampler)
    trials = read_trials(study_dir)
    kept, pending = _replay(study, space, trials)
    finished = sum(t["state"] == "COMPLETE" for t in kept)
    if trials:
        ctx.console.print(f"resuming {study_dir}: {finished} of {tune.trials} trials finished before")
    while finished < tune.trials:
        if pending is None:
            trial = study.ask()
            overrides = [parameter.suggest(trial) for parameter in space.parameters]
        else:
            (trial, overrides), pending = pending, None
        record = {
            "number": len(kept),
            "overrides": overrides,
            "params": dict(trial.params),
            "distributions": {k: distribution_to_json(v) for k, v in trial.distributions.items()},
            "state": "RUNNING",
            "value": None,
        }
        trial_dir = _trial_dir(study_dir, overrides)
        record["run_dir"] = str(trial_dir)
        atomic.write_json(study_dir / TRIALS, {"trials": [*kept, record]})
        ctx.console.print(f"trial {record['number']} ({finished + 1} of {tune.trials}): {space.shown(overrides)}")
        try:
            value = run_trial(config, ctx, space, overrides, trial_dir)
        except ConfigError as error:  # a sampled setting the config refuses: this trial fails, the study goes on
            value, record["error"] = math.nan, error.one_line()
        if math.isnan(value):
            study.tell(trial, state=TrialState.FAIL)
            record["state"] = "FAIL"
        else:
            study.tell(trial, value)
            record.update(state="COMPLETE", value=value)
            finished += 1
        kept.append(record)
        atomic.write_json(study_dir / TRIALS, {"trials": kept})
        best = _write_best(study_dir, config, kept, space)
        failed = record.get("error", "no value (no cell has the metric)")
        shown = failed if math.isnan(value) else f"{tune.metric} {value:.4f}"
        so_far = f"{best['value']:.4f}" if best else "-"
        ctx.console.print(f"trial {record['number']}: {shown}; best so far {so_far}")
        failures = sum(t["state"] == "FAIL" for t in kept)
        if math.isnan(value) and failures >= tune.max_failures:
            raise FailureBudget(
                f"{failures} trials of {study_dir} failed (the last: {failed}); the study stops at "
                f"tune.max_failures={tune.max_failures} with {finished} of {tune.trials} trials finished",
                fix=f"widen the search space or the time limit so that episodes give {tune.metric}, choose another "
                "tune.metric, or raise tune.max_failures and re-run the same command",
            )
    return _write_best(study_dir, config, kept, space)
