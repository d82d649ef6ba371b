"""Which run folder a command restores its config from (`resume=<run>`, `--config <run>/config.yaml`) and which
one a resume writes into, the policy file an eval run flew, read back from its config.yaml, the store a restored
run logs to, and how an interrupted run goes on."""

from __future__ import annotations

import os
import shlex
from pathlib import Path

import typer

TRACKING_URI = "tracking.uri"
"""The key of the store a run logged to; its credentials are never recorded (wavelander/runtime/redact.py)."""
CREDENTIAL_VARIABLES = ("MLFLOW_TRACKING_USERNAME", "MLFLOW_TRACKING_PASSWORD", "MLFLOW_TRACKING_TOKEN")
"""Environment variables MLflow authenticates an HTTP store with."""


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
    """Say on stderr which settings of a restored run now differ from its config.yaml though not given again, and
    whether that is an edit of its overrides.txt rather than a preset or default that changed since."""
    from wavelander.config.rerun import drift, edited

    changed = drift(folder, config, given)
    listed = f": {', '.join(changed[:5])}" if changed else ""
    if edited(folder):
        typer.echo(
            f"note: {folder}/overrides.txt was edited since the run wrote it: the run is restored from the edited "
            f"overrides ({len(changed)} setting(s) now differ from its config.yaml{listed})",
            err=True,
        )
    elif changed:
        typer.echo(
            f"note: {len(changed)} setting(s) now differ from {folder}/config.yaml though not given again "
            f"(a preset or default changed since){listed}",
            err=True,
        )


def resumed_folder(stage: str, config, overrides: list[str]) -> tuple[Path | None, str | None]:
    """The run folder a resume= writes into (eval's and train's go on in their own; None: a new one), and the
    line that says a resumed training run has nothing left to do (None: it has)."""
    if not config.resume or stage not in ("evaluate", "train"):
        return None, None
    if stage == "evaluate":
        from wavelander.stages.evaluate import resume_dir

        return resume_dir(config, overrides), None
    from wavelander.stages.train import finished_before
    from wavelander.stages.train import resume_dir as train_resume_dir

    folder = train_resume_dir(config)
    return folder, None if folder is None else finished_before(config, folder)


def restored_overrides(folder: Path, overrides: list[str], rerun: bool) -> list[str]:
    """The overrides that give folder's run back (its recorded ones, then `overrides`; `--config` keeps its
    init_from, a resume does not), with its store restored (restore_store)."""
    from wavelander.config.rerun import recorded_overrides

    recorded = recorded_overrides(folder, overrides, drop=("resume",) if rerun else ("resume", "init_from"))
    return restore_store(recorded, overrides)


def _key(override: str) -> str:
    return override.lstrip("+~").split("=", 1)[0]


def _hidden_store(override: str) -> str | None:
    """The URI of a recorded tracking.uri override whose credentials were cut, unquoted and unescaped (None for
    any other override)."""
    from wavelander.runtime.redact import HIDDEN

    if _key(override) != TRACKING_URI:
        return None
    value = _unquoted(override.split("=", 1)[1].strip()).replace("\\", "")
    return value if f"://{HIDDEN}@" in value else None


def restore_store(overrides: list[str], given: list[str]) -> list[str]:
    """A restored run's overrides with a recorded tracking.uri that lost its credentials replaced, saying so on
    stderr: by MLFLOW_TRACKING_URI where it names the same store (with the credentials it holds; the run's files
    record it without them again), else by the URI without user info, which MLflow authenticates with
    MLFLOW_TRACKING_USERNAME and MLFLOW_TRACKING_PASSWORD (or MLFLOW_TRACKING_TOKEN) from the environment. A
    tracking.uri given again wins."""
    from wavelander.config.compose import quote_value
    from wavelander.runtime.redact import strip_userinfo

    if any(_key(o) == TRACKING_URI for o in given):
        return overrides
    restored = []
    for override in overrides:
        recorded = _hidden_store(override)
        if recorded is None:
            restored.append(override)
            continue
        bare = strip_userinfo(recorded)
        environment = os.environ.get("MLFLOW_TRACKING_URI", "")
        note = f"note: the run's tracking.uri was recorded without its credentials ({recorded}): "
        if environment and strip_userinfo(environment) == bare:
            typer.echo(note + "logging there with the credentials of MLFLOW_TRACKING_URI", err=True)
            restored.append(f"{TRACKING_URI}={quote_value(environment)}")  # recorded without them again
            continue
        found = [name for name in CREDENTIAL_VARIABLES if os.environ.get(name)]
        how = f"with {' and '.join(found)} from the environment" if found else "with no credentials (set "
        how += "" if found else f"MLFLOW_TRACKING_URI to the store with them, or {', '.join(CREDENTIAL_VARIABLES)})"
        typer.echo(note + f"logging to {bare} {how}", err=True)
        restored.append(f"{TRACKING_URI}={quote_value(bare)}")
    return restored
