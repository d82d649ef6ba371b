"""Run-folder names a user reads: at most about 80 characters, never cut mid-word; the full overrides are in the
folder's overrides.txt."""

from __future__ import annotations

from pathlib import Path

from wavelander.ablation.plan import sweep_dir
from wavelander.ablation.sweep import expand
from wavelander.config import compose
from wavelander.runtime.run_context import LABEL_CHARS, run_label

MANY = [
    "vehicle=x2_realistic",
    "wave=60deg",
    "reward.sigma_theta=0.02",
    "init_from=outputs/train/20260101-000000-train_wave-40deg/checkpoints/model_175.pt",
    "ppo.max_iterations=300",
    "curriculum=none",
    "disturbance=latency_100ms",
]


def test_a_short_label_names_every_override_whole() -> None:
    assert run_label("train", ["wave=60deg", "output_dir=/tmp/x", "seed=1"]) == "train_wave-60deg_seed-1"


def test_a_long_label_keeps_whole_overrides_or_their_keys_and_counts_the_rest() -> None:
    label = run_label("train", MANY)
    assert label == "train_vehicle-x2_realistic_wave-60deg_reward.sigma_theta_4_more"
    assert len(label) <= LABEL_CHARS and len(f"20260101-000000-{label}") <= 80


def test_a_sweep_folder_name_stays_within_80_characters(tmp_path: Path) -> None:
    sweep = expand([f"output_dir={tmp_path}", "reward.sigma_theta=0.02,0.012,0.008", *MANY[:2], *MANY[3:]])
    name = sweep_dir(compose(list(sweep.fixed)), sweep).name
    assert len(name) <= 80 and name.startswith("sweep_reward.sigma_theta-0.008_0.012_0.02_"), name
