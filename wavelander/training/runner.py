"""rsl-rl's OnPolicyRunner, extended at its seams: per-iteration hook, atomic checkpoints, safe loading, torchrun.

The training loop and PPO are rsl-rl's own. Three seams are used: the Logger, whose log() runs once per iteration
after the update (there the hook advances the curriculum, validates and reports progress), save()/load(), which
write checkpoints atomically with wavelander's training state and read them with weights_only=True, and
_configure_multi_gpu(), rsl-rl's multi-GPU set-up, which demands NCCL on cuda:LOCAL_RANK: here the ranks join the
process group wavelander.runtime.distributed opened (gloo for CPU processes), and rsl-rl's PPO all-reduces over it.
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
from wavelander.runtime import distributed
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
                "steps_per_s": self.cfg["num_steps_per_env"]
                * self.num_envs
                * self.gpu_world_size
                / max(iteration_time, 1e-9),
                "collect_time": collect_time,
                "learn_time": learn_time,
            }
        )
        flush = getattr(self.writer, "flush", None)
        if flush is not None:
            flush()

    def _store_code_state(self) -> list[str]:
        """Nothing: the run's provenance.json records the git commit and dirty flag, so rsl-rl's git/ folder of
        per-repository diffs is not written (it stayed empty, the package being no repository it looks in)."""
        return []


class WavelanderRunner(OnPolicyRunner):
    """OnPolicyRunner whose checkpoints carry wavelander's training state (`state()`) and what a resume needs to
    go on as if uninterrupted (wavelander.training.resume), every rank's under torchrun, and survive interruption."""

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
        self.hook = hook
        self.peers: tuple[int, list[dict[str, Any]]] | None = None
        """The iteration and continuation states of ranks 1.. gathered for that iteration's checkpoint."""
        self.logger = IterationLogger(
            self.after_iteration,
            log_dir=log_dir,
            cfg=self.cfg,
            env_cfg=self.env.cfg,
            num_envs=self.env.num_envs,
            is_distributed=self.is_distributed,
            gpu_world_size=self.gpu_world_size,
            gpu_global_rank=self.gpu_global_rank,
            device=self.device,
        )
        self.continued = False
        """Whether the last full load restored a continuation state (a checkpoint from before it has none)."""

    def _configure_multi_gpu(self) -> None:
        """rsl-rl's ranks and multi_gpu config from torchrun's environment, without its demands (NCCL, a device
        named cuda:LOCAL_RANK) and without opening a process group: the run context joined one for the device."""
        ranks = distributed.launched()
        self.gpu_world_size, self.gpu_global_rank, self.gpu_local_rank = ranks.world_size, ranks.rank, ranks.local_rank
        self.is_distributed = ranks.distributed
        self.cfg["multi_gpu"] = None
        if ranks.distributed:
            self.cfg["multi_gpu"] = {
                "global_rank": ranks.rank,
                "local_rank": ranks.local_rank,
                "world_size": ranks.world_size,
            }

    def learn(self, num_learning_iterations: int, init_at_random_ep_len: bool = False) -> None:
        """rsl-rl's loop; what it prints (under torchrun, every rank's parameter synchronisation) stays off
        stdout, where the command names the run folder."""
        with contextlib.redirect_stdout(io.StringIO()):
            super().learn(num_learning_iterations, init_at_random_ep_len)

    def after_iteration(self, summary: dict[str, Any]) -> None:
        """The hook, then under torchrun, in an iteration that rank 0 checkpoints (every save_interval and the
        last), every rank's continuation state gathered there: each rank steps its own env."""
        self.hook(summary)
        it = summary["iteration"]
        if self.is_distributed and (it % self.cfg["save_interval"] == 0 or it == summary["total"] - 1):
            states = distributed.gather_at_lead(resume.on_cpu(resume.capture(self.env, self.alg, self.logger)))
            self.peers = (it, states[1:])

    def save(self, path: str, infos: dict | None = None) -> None:
        """Atomic checkpoint: rsl-rl's model and optimiser state, the iteration, the training state and the
        continuation state (under torchrun, the other ranks' too, when gathered for this iteration)."""
        payload = self.alg.save()
        payload["iter"] = self.current_learning_iteration
        payload["infos"] = {**self.state(), **(infos or {})}
        payload[resume.CONTINUATION] = resume.capture(self.env, self.alg, self.logger)
        if self.peers is not None and self.peers[0] == self.current_learning_iteration:
            payload[resume.PEERS] = self.peers[1]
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
        state = resume.own_state(payload, self.gpu_global_rank, self.gpu_world_size) if load_cfg is None else None
        self.continued = state is not None
        if state is not None:
            resume.restore(state, self.env, self.alg, self.logger)
        return payload["infos"]
