"""A study that cannot succeed ends: failed trials count against tune.max_failures, then one line (exit 1); a space
whose end or choice the config refuses is refused before the first trial, --dry-run included."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner
from wavelander.cli.main import app

SMALL = ["eval.strategies=[wait_calm]", "eval.vehicles=[cf2]", "eval.waves=[30deg]", "eval.threads=1", "--seeds", "1"]


@pytest.mark.slow
def test_a_metric_no_trial_can_give_stops_the_study_at_its_failure_budget(isolated: list[str], tmp_path: Path) -> None:
    never_lands = ["eval.time_limit_s=0.2", "tune.metric=mean_impact_speed", "tune.max_failures=2", "--trials", "5"]
    result = CliRunner().invoke(
        app, ["tune", *isolated, "eval.wait_calm.tilt_max=interval(0.03,0.12)", *SMALL, *never_lands]
    )
    assert result.exit_code == 1, result.output
    (line,) = [text for text in result.stderr.splitlines() if text.startswith("error:")]
    assert "2 trials of" in line and "tune.max_failures=2 with 0 of 5 trials finished" in line and "fix:" in line
    (study,) = (tmp_path / "tune").iterdir()
    trials = json.loads((study / "trials.json").read_text())["trials"]
    assert [t["state"] for t in trials] == ["FAIL", "FAIL"]


@pytest.mark.parametrize(
    "space, expected",
    [
        ("eval.init_height_min=interval(1.0,2.0)", "init_height_min must not exceed init_height_max"),
        ("eval.wait_calm.tilt_max=interval(0.05,-0.01)", "empty search space"),
        ("eval.wait_calm.tilt_max=interval(-0.05,0.1)", "tuned key eval.wait_calm.tilt_max"),
        ("vehicle=choice(cf2,nope)", "nope"),
        ("eval.wait_calm.tilt_max=range(1,5,0)", "a range with step 0 has no values; fix: give a non-zero step"),
    ],
)
def test_a_space_the_config_refuses_at_an_end_or_choice_fails_the_dry_run(
    isolated: list[str], space: str, expected: str
) -> None:
    result = CliRunner().invoke(app, ["tune", *isolated, space, *SMALL, "--dry-run"])
    assert result.exit_code == 2 and expected in result.output, result.output
    assert len(result.output.strip().splitlines()) == 1


def test_an_interval_of_integers_samples_integers(isolated: list[str]) -> None:
    result = CliRunner().invoke(
        app, ["tune", *isolated, "eval.predictive.ar_order=interval(10,40)", *SMALL, "--dry-run"]
    )
    assert result.exit_code == 0, result.output
    assert "eval.predictive.ar_order: int in [10.0, 40.0] (uniform)" in result.output


def _asked(study, space, count: int) -> list[dict]:
    """Ask, answer (the tuned value itself) and record `count` trials, as run_study records them."""
    from optuna.distributions import distribution_to_json

    records = []
    for _ in range(count):
        trial = study.ask()
        overrides = [parameter.suggest(trial) for parameter in space.parameters]
        value = float(overrides[0].split("=")[1])
        study.tell(trial, value)
        distributions = {k: distribution_to_json(v) for k, v in trial.distributions.items()}
        records.append(
            {
                "overrides": overrides,
                "params": dict(trial.params),
                "distributions": distributions,
                "state": "COMPLETE",
                "value": value,
            }
        )
    return records


def test_replaying_the_recorded_trials_puts_the_sampler_where_the_uninterrupted_study_was() -> None:
    import optuna

    from wavelander.tuning.space import parse_space
    from wavelander.tuning.study import _replay

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    space = parse_space(
        ["eval.wait_calm.tilt_max=interval(0.03,0.12)", "eval.wait_calm.hold_height=interval(0.05,0.3)"]
    )

    def new_study():
        return optuna.create_study(direction="maximize", sampler=optuna.samplers.TPESampler(seed=0))

    whole = _asked(new_study(), space, 12)  # past TPE's 10 random start-up trials
    resumed = new_study()
    running = {**whole[5], "state": "RUNNING", "value": None}
    kept, pending = _replay(resumed, space, [*whole[:5], running])
    assert kept == whole[:5] and pending is not None and pending[1] == whole[5]["overrides"]
    resumed.tell(pending[0], whole[5]["value"])
    assert _asked(resumed, space, 6) == whole[6:]


@pytest.mark.slow
def test_a_resumed_study_samples_as_the_uninterrupted_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    space = ["eval.wait_calm.tilt_max=interval(0.03,0.12)", *SMALL, "eval.time_limit_s=5"]

    def study(folder: Path, *trials: int) -> list[dict]:
        where = [f"output_dir={folder}", f"tracking.uri=sqlite:///{folder}/mlflow.db"]
        for count in trials:
            result = CliRunner().invoke(app, ["tune", *where, *space, "--trials", str(count)])
            assert result.exit_code == 0, result.output
        (found,) = (folder / "tune").iterdir()
        return json.loads((found / "trials.json").read_text())["trials"]

    whole = study(tmp_path / "whole", 2)
    resumed = study(tmp_path / "resumed", 1, 2)
    assert [t["overrides"] for t in resumed] == [t["overrides"] for t in whole]
    assert [t["value"] for t in resumed] == [t["value"] for t in whole]
    assert len({json.dumps(t["overrides"]) for t in resumed}) == 2, "no trial repeats an earlier one"
