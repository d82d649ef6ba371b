"""Stage `reproduce`: the paper's grid with the shipped policy, side by side with the paper's Table II
(wavelander.evaluation.reproduction)."""

from __future__ import annotations

import dataclasses
import json

from wavelander.config.root import RootConfig
from wavelander.evaluation.reproduction import comparison, extended_markdown, reproduction_markdown
from wavelander.policies import shipped_policy
from wavelander.runtime.run_context import RunContext
from wavelander.runtime.terminal import print_markdown
from wavelander.stages import evaluate


def run(config: RootConfig, ctx: RunContext) -> None:
    """Run the grid with the shipped policy (or --policy) and write reproduction.md (or extended.md) and json."""
    policy = config.eval.policy or str(shipped_policy())
    config = dataclasses.replace(config, eval=dataclasses.replace(config.eval, policy=policy))
    evaluate.run(config, ctx)
    summary = json.loads((ctx.run_dir / "summary.json").read_text())
    if config.eval.name == "extended":
        (ctx.run_dir / "extended.md").write_text(extended_markdown(summary))
        print_markdown(ctx.console, (ctx.run_dir / "extended.md").read_text())
        ctx.log_artifact(ctx.run_dir / "extended.md")
        return
    rows = comparison(summary)
    (ctx.run_dir / "reproduction.json").write_text(json.dumps(rows, indent=2))
    (ctx.run_dir / "reproduction.md").write_text(reproduction_markdown(rows, summary, policy))
    print_markdown(ctx.console, (ctx.run_dir / "reproduction.md").read_text())
    ctx.log_metrics({f"{r['vehicle']}.{r['wave']}.margin": r["margin"] for r in rows})
    ctx.log_artifact(ctx.run_dir / "reproduction.md")
    ctx.log_artifact(ctx.run_dir / "reproduction.json")
