"""The Hydra application the sweep's cells are launched through (basic, joblib or submitit launchers).

The ablate stage starts `python -m wavelander.ablation.hydra_app --multirun ablation.cell=0,2,...` with the
launcher the user chose; each job runs one cell of the plan in ablation.sweep_dir.
"""

from __future__ import annotations

import os
from pathlib import Path

import hydra
from omegaconf import DictConfig

from wavelander.config.compose import config_dir, register_schemas

register_schemas()


@hydra.main(config_path=str(config_dir()), config_name="config", version_base=None)
def job(cfg: DictConfig) -> None:
    """Run one cell; its failure is recorded in its folder and never stops the other jobs."""
    from wavelander.ablation.cell import run_cell

    threads = max(1, (os.cpu_count() or 1) // cfg.ablation.n_jobs) if cfg.ablation.launcher != "basic" else None
    run_cell(Path(cfg.ablation.sweep_dir), int(cfg.ablation.cell), cfg.ablation.parent_run_id, threads)


if __name__ == "__main__":
    job()
