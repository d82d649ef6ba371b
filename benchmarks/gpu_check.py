"""The measuring and reporting steps of benchmarks/gpu_check.sh (run that script, not this file).

    python benchmarks/gpu_check.py env --device cuda --envs 30000 --out env.json
    python benchmarks/gpu_check.py report --mode gpu --device cuda --train-log train.log --env env.json \
        --flown <eval run of training's export> <eval run of the CPU export> --command ... --out gpu.md

`env` times the 1-D training env alone (benchmarks/bench_train.py's env_steps_per_s). `report` reads training's
per-iteration samples/s from its plain progress lines, checks that the two exports flew the same episodes, and
writes the figures as markdown; it exits 1 when the episodes differ.
"""

from __future__ import annotations

import argparse
import datetime
import importlib.util
import json
import re
import statistics
import subprocess
import sys
from pathlib import Path

import torch

HERE = Path(__file__).resolve().parent


def _bench_train():
    """benchmarks/bench_train.py as a module (benchmarks/ is not a package)."""
    spec = importlib.util.spec_from_file_location("bench_train", HERE / "bench_train.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def measure_env(device: str, envs: int, out: Path) -> None:
    """Env-steps/s of the paper's training env at `envs` envs under a constant command."""
    rate = _bench_train().env_steps_per_s(["ppo=paper", f"device={device}"], envs, device)
    out.write_text(json.dumps({"envs": envs, "device": device, "env_steps_per_s": rate}))
    print(f"1-D training env, {envs} envs on {device}: {rate:,.0f} env-steps/s")


def train_rates(log: Path) -> list[int]:
    """samples/s of each iteration, from `train`'s plain progress lines."""
    return [
        int(m.group(1)) for m in re.finditer(r"train iteration \d+ \(\d+/\d+ done\): (\d+) samples/s", log.read_text())
    ]


def flew_the_same(runs: list[Path]) -> tuple[bool, int]:
    """Whether the runs' episodes.csv are equal, and how many episodes the first holds."""
    texts = [(run / "episodes.csv").read_text() for run in runs]
    return all(text == texts[0] for text in texts), len(texts[0].splitlines()) - 1


def _machine(device: str) -> str:
    if device.startswith("cuda"):
        return f"{torch.cuda.get_device_name(0)}, CUDA {torch.version.cuda}"
    return "no GPU: device=cpu"


def _commit() -> str:
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=HERE)
    return done.stdout.strip() or "unknown"


def report(args: argparse.Namespace) -> int:
    """Write the markdown report; 1 when the two exports flew differently."""
    rates = train_rates(Path(args.train_log))
    if not rates:
        print(f"error: no 'train iteration' lines in {args.train_log}; fix: see that log", file=sys.stderr)
        return 1
    timed = rates[1:] or rates  # the first iteration warms up
    env = json.loads(Path(args.env).read_text())
    same, episodes = flew_the_same([Path(run) for run in args.flown])
    title = "GPU check" if args.mode == "gpu" else "GPU check: DRY RUN (device=cpu, tiny budgets; not GPU figures)"
    lines = [
        f"# {title}",
        "",
        f"`{args.command}` on {datetime.date.today()}, commit {_commit()}, torch {torch.__version__}, "
        f"{_machine(args.device)}.",
        "",
        "| check | figure |",
        "|---|---|",
        f"| train ppo=paper device={args.device}: samples/s per iteration (median after the first) | "
        f"{statistics.median(timed):,.0f} ({len(rates)} iterations: {', '.join(f'{r:,}' for r in rates)}) |",
        f"| 1-D training env alone, {env['envs']:,} envs: env-steps/s | {env['env_steps_per_s']:,.0f} |",
        f"| training's export and a CPU-only re-export of the same run flown in MuJoCo ({episodes} episodes) | "
        f"{'the same episodes.csv' if same else 'DIFFERENT episodes.csv'} |",
        "",
    ]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines))
    print("\n".join(lines))
    print(f"report: {out}")
    if not same:
        print(f"error: the two exports flew differently; fix: compare {' and '.join(args.flown)}", file=sys.stderr)
        return 1
    return 0


def main() -> int:
    """Run one step."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    steps = parser.add_subparsers(dest="step", required=True)
    env = steps.add_parser("env", help="time the 1-D training env")
    env.add_argument("--device", required=True)
    env.add_argument("--envs", type=int, required=True)
    env.add_argument("--out", required=True)
    write = steps.add_parser("report", help="write the report")
    for name in ("--mode", "--device", "--train-log", "--env", "--command", "--out"):
        write.add_argument(name, required=True)
    write.add_argument("--flown", nargs=2, required=True)
    args = parser.parse_args()
    if args.step == "env":
        measure_env(args.device, args.envs, Path(args.out))
        return 0
    return report(args)


if __name__ == "__main__":
    sys.exit(main())
