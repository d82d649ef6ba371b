"""The sweep report states the spread between training seeds, not only the pooled rate."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from wavelander.ablation.report import cell_rows


def _evaluation(folder: Path, successes: list[bool]) -> Path:
    folder.mkdir(parents=True)
    with open(folder / "episodes.csv", "w", newline="") as handle:
        table = csv.DictWriter(handle, fieldnames=["vehicle", "wave", "strategy", "seed", "success", "theta_td"])
        table.writeheader()
        for seed, success in enumerate(successes):
            table.writerow(
                {"vehicle": "cf2", "wave": "30deg", "strategy": "wavelander", "seed": seed, "success": success,
                 "theta_td": 0.05 if success else 0.2}
            )  # fmt: skip
    return folder


def test_each_cell_reports_its_worst_and_best_training_seed(tmp_path: Path) -> None:
    cell = tmp_path / "cells" / "a"
    runs = [
        {"train_seed": 0, "eval_dir": str(_evaluation(cell / "e0", [True, True, True, False]))},
        {"train_seed": 1, "eval_dir": str(_evaluation(cell / "e1", [True, False, False, False]))},
    ]
    (cell / "result.json").write_text(json.dumps({"status": "FINISHED", "overrides": ["x=1"], "runs": runs}))
    plan = {"cells": [{"index": 0, "overrides": ["x=1"], "slug": "a"}], "vehicles": ["cf2"], "waves": ["30deg"]}
    (row,) = cell_rows(plan, tmp_path)
    assert row["cf2/30deg success"] == 0.5
    assert (row["cf2/30deg seed_min"], row["cf2/30deg seed_max"]) == (0.25, 0.75)
