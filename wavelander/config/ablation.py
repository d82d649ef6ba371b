"""Schema of an ablation sweep: what each cell is evaluated on, how cells are launched, and limits."""

from __future__ import annotations

from dataclasses import dataclass, field

from wavelander.config.fields import bounded


@dataclass
class AblationConfig:
    """Settings of `wavelander ablate`; the swept keys themselves are the command's Hydra overrides."""

    seeds: int = bounded(20, ge=1)
    """Paired evaluation seeds per cell (the same seeds for every cell)."""
    train_seeds: int = bounded(1, ge=1)
    """Training seeds per cell (seed, seed + 1, ...), so that the spread between seeds is visible."""
    vehicles: list[str] = field(default_factory=lambda: ["cf2"])
    """Vehicle presets each cell is evaluated on."""
    waves: list[str] | None = None
    """Wave presets each cell is evaluated on; None: the wave given on the command line, else 30/40/60 deg."""
    launcher: str = "basic"
    """Hydra launcher of the cells: basic (in turn), joblib (parallel here), submitit_local, submitit_slurm."""
    n_jobs: int = bounded(2, ge=1)
    """Parallel cells for the joblib launcher; torch threads per cell are the cores divided by this."""
    max_cells: int = bounded(16, ge=1)
    """Largest sweep that runs without --yes."""
    cell: int | None = None
    """Set by the sweep for one launched job (its index in cells.json); not for users."""
    sweep_dir: str | None = None
    """Set by the sweep for launched jobs: the sweep folder; not for users."""
    parent_run_id: str | None = None
    """Set by the sweep for launched jobs: the parent MLflow run; not for users."""

    def check(self) -> tuple[list[str], str] | None:
        """The launcher must be one Hydra provides here."""
        if self.launcher not in LAUNCHERS:
            return ["launcher"], f"'{self.launcher}' is not one of {', '.join(LAUNCHERS)}"
        return None


LAUNCHERS = ("basic", "joblib", "submitit_local", "submitit_slurm")
"""Hydra launchers a sweep can use."""
