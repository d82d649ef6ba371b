"""Stage `export`: a training run's best checkpoint (else its latest) to TorchScript, ONNX and policy.json."""

from __future__ import annotations

from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError
from wavelander.runtime.run_context import RunContext
from wavelander.training.checkpoint import resolve_checkpoint
from wavelander.training.export import export_checkpoint


def run(config: RootConfig, ctx: RunContext) -> None:
    """`wavelander export <run or checkpoint>`: a run's best checkpoint (else its latest) to ctx.run_dir/exported."""
    if config.export.source is None:
        raise ConfigError("no export source given", fix="wavelander export <run folder, checkpoint or MLflow run id>")
    checkpoint = resolve_checkpoint(config.export.source, config, prefer_best=True)
    out_dir = export_checkpoint(config, checkpoint, ctx.run_dir / "exported")
    ctx.set_tags({"export.checkpoint": str(checkpoint.resolve())})
    ctx.log_artifact(out_dir, "exported")
    ctx.console.print(f"exported {checkpoint} -> {out_dir}")
