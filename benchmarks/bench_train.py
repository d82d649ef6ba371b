"""Training throughput: env steps/s at 1024 / 4096 / 16384 envs, and PPO iteration time at a preset.

    python benchmarks/bench_train.py                       # ppo=cpu, the default on a machine without CUDA
    python benchmarks/bench_train.py ppo.num_mini_batches=8 ppo.torch_compile_mode=default
    python benchmarks/bench_train.py --iterations 3 ppo=paper device=cuda

The iteration is rsl-rl's own loop (OnPolicyRunner.learn) without logging; collection and update times are read
from its Logger, and the env's share is its stepping time over the same number of steps.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import time

import torch
from rsl_rl.runners import OnPolicyRunner

from wavelander.config import compose
from wavelander.runtime.registry import stage_overrides
from wavelander.runtime.run_context import resolve_device
from wavelander.training.env import LandingEnv
from wavelander.training.trainer import runner_config


def env_steps_per_s(config, num_envs: int, device: str, steps: int = 200) -> float:
    """Env-steps/s under a constant command (resets included), after a short warm-up."""
    env = LandingEnv(config, num_envs, device, seed=0)
    action = torch.full((num_envs, 1), -0.3, device=device)
    for _ in range(20):
        env.step(action)
    if device.startswith("cuda"):
        torch.cuda.synchronize()
    start = time.perf_counter()
    for _ in range(steps):
        env.step(action)
    if device.startswith("cuda"):
        torch.cuda.synchronize()
    return steps * num_envs / (time.perf_counter() - start)


class _Timing:
    """Collects rsl-rl's per-iteration collection and update times from Logger.log."""

    def __init__(self, runner: OnPolicyRunner) -> None:
        self.collect: list[float] = []
        self.learn: list[float] = []
        original = runner.logger.log

        def log(**kwargs) -> None:
            self.collect.append(kwargs["collect_time"])
            self.learn.append(kwargs["learn_time"])
            original(**kwargs)

        runner.logger.log = log


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--iterations", type=int, default=5, help="PPO iterations to time (after one warm-up)")
    parser.add_argument("--skip-env", action="store_true", help="time only the PPO iteration")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. ppo.num_mini_batches=8")
    args = parser.parse_args()
    config = compose(stage_overrides("train", list(args.overrides)))
    device = resolve_device(config.device)
    if config.ppo.torch_threads > 0:
        torch.set_num_threads(config.ppo.torch_threads)
    print(f"device {device}, torch threads {torch.get_num_threads()}, preset ppo={config.ppo.name}")

    if not args.skip_env:
        for num_envs in (1024, 4096, 16384):
            print(f"env {num_envs:>6} envs: {env_steps_per_s(config, num_envs, device) / 1e6:6.2f} M env-steps/s")

    ppo = config.ppo
    env = LandingEnv(config, ppo.num_envs, device, seed=config.seed)
    cfg = runner_config(config)
    with contextlib.redirect_stdout(io.StringIO()):
        runner = OnPolicyRunner(env, cfg, log_dir=None, device=device)
        runner.learn(1)
    timing = _Timing(runner)
    with contextlib.redirect_stdout(io.StringIO()):
        runner.learn(args.iterations)
    collect = sum(timing.collect) / len(timing.collect)
    learn = sum(timing.learn) / len(timing.learn)
    env_time = ppo.num_steps_per_env * ppo.num_envs / env_steps_per_s(config, ppo.num_envs, device, 100)
    total = collect + learn
    print(
        f"PPO iteration ({ppo.num_envs} envs x {ppo.num_steps_per_env} steps, {ppo.num_learning_epochs} epochs x "
        f"{ppo.num_mini_batches} mini-batches): {total:.2f} s = collection {collect:.2f} s + update {learn:.2f} s; "
        f"env stepping {env_time:.3f} s ({100 * env_time / total:.1f} % of the iteration)"
    )


if __name__ == "__main__":
    main()
