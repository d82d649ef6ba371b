"""Benchmark: the paper's full evaluation grid (CF2, X2 x 30/40/60 deg x wavelander, constant x 100 seeds).

    python benchmarks/bench_eval.py [--policy PATH/TO/policy.pt] [--seeds 100] [override ...]

Reports wall time, episodes and simulated seconds per wall second, and constant descent's success per cell.
Without --policy it uses the newest exported policy under outputs/, and without one a stand-in GRU policy of
the exported shape (64 hidden units, steady descent): episode lengths, and so timings, depend on the policy.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import torch


class StandIn(torch.nn.Module):
    """A GRU policy with the export contract's signature that descends at about 0.3 m/s."""

    def __init__(self) -> None:
        super().__init__()
        torch.manual_seed(0)
        self.gru = torch.nn.GRU(4, 64, 1)
        self.head = torch.nn.Linear(64, 1)
        with torch.no_grad():
            self.head.weight.mul_(0.1)
            self.head.bias.fill_(-0.3)

    def forward(self, obs: torch.Tensor, hidden: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """A constant descent at -0.3 m/s with the exported signature."""
        out, hidden = self.gru(obs.unsqueeze(0), hidden)
        return self.head(out[0]), hidden


def stand_in_policy(folder: Path) -> Path:
    """Script the stand-in policy into folder/exported with its policy.json; returns the policy.pt path."""
    torch.jit.script(StandIn()).save(str(folder / "policy.pt"))
    meta = {
        "observation": ["h", "hdot", "tilt", "tilt_rate"],
        "action_clip": 0.45,
        "control_dt": 0.02,
        "rnn_type": "gru",
        "rnn_hidden_dim": 64,
        "rnn_num_layers": 1,
        "obs_size": 4,
    }
    (folder / "policy.json").write_text(json.dumps(meta))
    return folder / "policy.pt"


def main() -> None:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy", default=None)
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()

    from wavelander.config import compose
    from wavelander.errors import CheckpointError
    from wavelander.evaluation.grid import cell_configs, run_grid, summarise
    from wavelander.landing.policy import find_policy

    with tempfile.TemporaryDirectory() as tmp:
        try:
            policy = str(find_policy(args.policy, "outputs"))
        except CheckpointError:
            if args.policy is not None:
                raise
            policy = str(stand_in_policy(Path(tmp)))
            print("no exported policy under outputs/: using a stand-in GRU policy (steady descent)")
        overrides = ["eval=paper", f"eval.seeds={args.seeds}", f"eval.policy='{policy}'", *args.overrides]
        config = compose(overrides)
        vehicles, waves = cell_configs(config, overrides)
        start = time.perf_counter()
        rows, _, wall = run_grid(config, vehicles, waves, Path(tmp))
        total = time.perf_counter() - start
    simulated = sum(r["time_to_touchdown"] if r["landed"] else config.eval.time_limit_s for r in rows)
    print(f"policy: {policy}")
    print(
        f"episodes: {len(rows)}  wall: {total:.1f} s (episode loop {wall:.1f} s)  "
        f"worker threads: {config.eval.threads or os.cpu_count()}"
    )
    print(f"simulated: {simulated:.0f} s  ->  {simulated / wall:.0f} sim-s per wall-s")
    for cell in summarise(rows, config):
        print(
            f"  {cell['vehicle']:4s} {cell['wave']:6s} {cell['strategy']:11s}"
            f" success {100 * cell['success_rate']:5.1f} %  landed {cell['landed']:3d}/{cell['episodes']}"
        )


if __name__ == "__main__":
    main()
