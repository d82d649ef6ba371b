"""Which run folder a command restores its config from (`resume=<run>`, `--config <run>/config.yaml`), the
policy file an eval run flew, read back from its config.yaml, and how an interrupted run goes on."""

from __future__ import annotations

import shlex
from pathlib import Path

import typer


def _unquoted(value: str) -> str:
    return value[1:-1] if len(value) > 1 and value[0] == value[-1] and value[0] in "'\"" else value


def rerun_folder(stage: str, overrides: list[str], rerun: Path | None) -> Path | None:
    """The run folder whose own config this run restores: --config's, or resume='s (train and eval)."""
    from wavelander.config.rerun import run_folder_of

    if rerun is not None:
        return run_folder_of(rerun)
    resume = next((o.split("=", 1)[1] for o in overrides if o.split("=", 1)[0] == "resume"), None)
    if stage not in ("train", "evaluate") or resume in (None, "null", "None"):
        return None
    folder = Path(_unquoted(str(resume)))
    if not folder.is_dir() and stage == "train":  # a checkpoint file or an MLflow run id: its run folder
        from wavelander.config import compose
        from wavelander.training.checkpoint import resolve_checkpoint

        config = compose(overrides)
        folder = resolve_checkpoint(config.resume or "", config, prefer_best=False).parents[1]
    return folder if (folder / "overrides.txt").is_file() else None


def flown_policy(run_dir: Path) -> str | None:
    """The policy file an eval run flew, as its config.yaml records it (None when it flew none)."""
    from omegaconf import OmegaConf

    saved = run_dir / "config.yaml"
    return OmegaConf.select(OmegaConf.load(saved), "eval.policy", default=None) if saved.is_file() else None


def interrupt_message(error: KeyboardInterrupt) -> str:
    """The interrupt message: which run folder keeps what finished, and how to go on from it."""
    run_dir, stage = getattr(error, "run_dir", None), getattr(error, "stage", None)
    if run_dir is None:
        return "interrupted before a run folder was created; nothing was written"
    flew = flown_policy(Path(run_dir)) if stage == "evaluate" else None
    how = {
        "train": f"resume with: wavelander train resume={run_dir}",
        "evaluate": "the episodes finished so far are in its episodes.csv; fly only the others with: "
        + shlex.join(["wavelander", "eval", f"resume={run_dir}", *([f"eval.policy={flew}"] if flew else [])]),
        "ablate": "re-run the same command: finished cells are skipped, interrupted training resumes",
        "tune": "re-run the same command: finished trials are kept, the interrupted one resumes",
    }.get(str(stage), "re-run the command")
    detail = getattr(error, "detail", None)
    return f"interrupted; everything finished so far is kept in {run_dir}; {how}" + (f" ({detail})" if detail else "")


def note_drift(folder: Path, config, given: list[str]) -> None:
    """Say on stderr which settings of a restored run now differ from its config.yaml though not given again."""
    from wavelander.config.rerun import drift

    changed = drift(folder, config, given)
    if changed:
        typer.echo(
            f"note: {len(changed)} setting(s) now differ from {folder}/config.yaml though not given again "
            f"(a preset or default changed since): {', '.join(changed[:5])}",
            err=True,
        )
