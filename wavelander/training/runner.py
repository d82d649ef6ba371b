"""rsl-rl's OnPolicyRunner, extended at its seams: per-iteration hook, atomic checkpoints, safe loading.

The training loop and PPO are rsl-rl's own. Two seams are used: the Logger, whose log() runs once per iteration
after the update (there the hook advances the curriculum, validates and reports progress), and save()/load(),
which write checkpoints atomically with wavelander's training state and read them with weights_only=True.
"""

from __future__ import annotations

import contextlib
import io
import statistics
from collections.abc import Callable
from typing import Any

from rsl_rl.runners import OnPolicyRunner
from rsl_rl.utils.logger import Logger

from wavelander.errors import CheckpointError
from wavelander.training import resume
from wavelander.training.checkpoint import load_checkpoint, save_atomic
from wavelander.training.env import LandingEnv

IterationHook = Callable[[dict[str, Any]], None]
"""Called after every iteration with its summary (iteration, total, reward, steps_per_s, times)."""


class IterationLogger(Logger):
    """rsl-rl's Logger with its console report replaced by a hook (the stage shows Rich progress instead)."""

    def __init__(self, hook: IterationHook, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.hook = hook

    def log(self, it: int, start_it: int, total_it: int, collect_time: float, learn_time: float, **kwargs: Any) -> None:
        """Write the iteration's metrics through the writer, run the hook, then flush the batch."""
        with contextlib.redirect_stdout(io.StringIO()):
            super().log(
                it=it, start_it=start_it, total_it=total_it, collect_time=collect_time, learn_time=learn_time, **kwargs
            )
        iteration_time = collect_time + learn_time
        self.hook(
            {
                "iteration": it,
                "total": total_it,
                "reward": statistics.mean(self.rewbuffer) if self.rewbuffer else float("nan"),
                "episode_length": statistics.mean(self.lenbuffer) if self.lenbuffer else float("nan"),
                "steps_per_s": self.cfg["num_steps_per_env"] * self.num_envs / max(iteration_time, 1e-9),
                "collect_time": collect_time,
                "learn_time": learn_time,
            }
        )
        flush = getattr(self.writer, "flush", None)
        if flush is not None:
            flush()


class WavelanderRunner(OnPolicyRunner):
    """OnPolicyRunner whose checkpoints carry wavelander's training state (`state()`) and what a resume needs to
    go on as if uninterrupted (wavelander.training.resume), and survive interruption."""

    env: LandingEnv

    def __init__(
        self,
        env: LandingEnv,
        train_cfg: dict,
        log_dir: str,
        device: str,
        hook: IterationHook,
        state: Callable[[], dict[str, Any]],
    ) -> None:
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        self.state = state
        self.logger = IterationLogger(
            hook,
            log_dir=log_dir,
            cfg=self.cfg,
            env_cfg=self.env.cfg,
            num_envs=self.env.num_envs,
            is_distributed=self.is_distributed,
            gpu_world_size=self.gpu_world_size,
            gpu_global_rank=self.gpu_global_rank,
            device=self.device,
        )
        self.logger.git_status_repos = []
        self.continued = False
        """Whether the last full load restored a continuation state (a checkpoint from before it has none)."""

    def save(self, path: str, infos: dict | None = None) -> None:
        """Atomic checkpoint: rsl-rl's model and optimiser state, the iteration, the training state and the
        continuation state."""
        payload = self.alg.save()
        payload["iter"] = self.current_learning_iteration
        payload["infos"] = {**self.state(), **(infos or {})}
        payload[resume.CONTINUATION] = resume.capture(self.env, self.alg, self.logger)
        save_atomic(payload, path)
        self.logger.save_model(path, self.current_learning_iteration)

    def load(
        self, path: str, load_cfg: dict | None = None, strict: bool = True, map_location: str | None = None
    ) -> dict:
        """Restore models, normalisers, optimiser and iteration from a checkpoint loaded with weights_only=True;
        a full load (no load_cfg) restores the continuation state too, where the checkpoint has one."""
        payload = load_checkpoint(path, map_location=map_location or self.device)
        try:
            self.alg.load(payload, load_cfg, strict)
        except (RuntimeError, KeyError, ValueError) as error:
            raise CheckpointError(
                f"checkpoint {path} does not fit this network ({str(error).splitlines()[0][:160]})",
                fix="resume with the ppo network settings (preset and hidden sizes) the run was trained with",
            ) from None
        self.current_learning_iteration = int(payload["iter"])
        self.continued = load_cfg is None and resume.CONTINUATION in payload
        if self.continued:
            resume.restore(payload[resume.CONTINUATION], self.env, self.alg, self.logger)
        return payload["infos"]
