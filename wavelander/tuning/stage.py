"""Stage `tune`: an Optuna study over config keys, its best trial in best.yaml and on one line (it trains and
evaluates through the ablation cell, so it sits above the sweep)."""

from __future__ import annotations

from wavelander.config.root import RootConfig
from wavelander.errors import WavelanderError
from wavelander.runtime.run_context import RunContext
from wavelander.tuning.space import Space
from wavelander.tuning.study import BEST, TRIALS, run_study


class NoTrialFinished(WavelanderError):
    """Every trial of the study failed to give a value."""

    exit_code = 1


def run(config: RootConfig, ctx: RunContext, space: Space) -> None:
    """Run the study in ctx.run_dir, log the best value to the study's MLflow run and print the best overrides."""
    best = run_study(config, ctx, space)
    for name in (TRIALS, BEST):
        if (ctx.run_dir / name).exists():
            ctx.log_artifact(ctx.run_dir / name)
    if best is None:
        raise NoTrialFinished(
            f"no trial of {ctx.run_dir} gave a {config.tune.metric} value (no cell had one)",
            fix="widen the search space or the time limit, so that some episodes land",
        )
    ctx.log_metrics({f"best_{config.tune.metric}": best["value"]})
    ctx.set_tags({"best_overrides": best["line"]})
    ctx.console.print(
        f"best {config.tune.metric} {best['value']:.4f} (trial {best['trial']}): {space.shown(best['overrides'])} "
        f"(every digit in {ctx.run_dir / BEST})"
    )
