"""rsl-rl PPO with a GRU actor-critic on the batched landing env, with validation (stage `train`).

Run folder layout: checkpoints/model_<it>.pt (every ppo.save_interval iterations and at the end),
checkpoints/best.pt (best validation success so far), validation.json and validation.csv (every round: success
under the training distribution, which picks best.pt as the paper does, and on each of ppo.validation_waves beside
constant descent and wait-for-calm on the same seeds), exported/ (the best checkpoint, or the last one when no round
ran), rsl_rl.json and model.txt (what rsl-rl built).

Under torchrun (wavelander.runtime.distributed) every rank trains on its share of ppo.num_envs, seeded seed + rank,
and advances the curriculum; rank 0 alone validates and writes, while the others wait for it in their next
collective.
"""

from __future__ import annotations

import contextlib
import csv
import math
import shutil
import time
from collections.abc import Mapping
from typing import Any

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from wavelander import atomic
from wavelander.config.root import RootConfig
from wavelander.config.wave import WaveConfig
from wavelander.runtime.progress_lines import Pace, clock, plain
from wavelander.runtime.run_context import RunContext
from wavelander.training.checkpoint import (
    BEST,
    CHECKPOINT_DIR,
    load_checkpoint,
    periodic_checkpoints,
    periodic_iteration,
    resolve_checkpoint,
)
from wavelander.training.curriculum import TiltCurriculum
from wavelander.training.env import LandingEnv
from wavelander.training.export import InferencePolicy, actor_kwargs, architecture
from wavelander.training.resume import HISTORY_FILE, kept_history
from wavelander.training.runner import WavelanderRunner
from wavelander.training.validation import (
    constant_descent,
    run_validation,
    validation_bounds,
    wait_calm,
    without_command_limit,
)
from wavelander.training.warm_start import exported_policy_file, load_exported_actor, widen_critic_input


def runner_config(config: RootConfig) -> dict[str, Any]:
    """rsl-rl's train_cfg from the ppo group: PPO, GRU actor and critic, the MLflow writer."""
    ppo = config.ppo
    arch = architecture(config)
    critic = {**actor_kwargs(arch), "hidden_dims": list(ppo.critic_hidden_dims), "distribution_cfg": None}
    return {
        "num_steps_per_env": ppo.num_steps_per_env,
        "save_interval": ppo.save_interval,
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "run_name": config.run_name,
        "logger": {"class_name": "wavelander.training.writer:MlflowLogWriter"},
        "torch_compile_mode": ppo.torch_compile_mode,
        "algorithm": {
            **_algorithm(config),
            "num_learning_epochs": ppo.num_learning_epochs,
            "num_mini_batches": ppo.num_mini_batches,
            "clip_param": ppo.clip_param,
            "gamma": ppo.gamma,
            "lam": ppo.lam,
            "value_loss_coef": ppo.value_loss_coef,
            "entropy_coef": ppo.entropy_coef,
            "learning_rate": ppo.learning_rate,
            "max_grad_norm": ppo.max_grad_norm,
            "use_clipped_value_loss": ppo.use_clipped_value_loss,
            "schedule": ppo.schedule,
            "desired_kl": ppo.desired_kl,
            "use_mixed_precision": ppo.mixed_precision,
        },
        "actor": {"class_name": "RNNModel", **actor_kwargs(arch)},
        "critic": {"class_name": "RNNModel", **critic},
    }


def _algorithm(config: RootConfig) -> dict[str, Any]:
    """rsl-rl's PPO, or with ppo.foresight_loss_coef PPO followed by the foresight phase (training.foresight_ppo)."""
    if config.ppo.foresight_loss_coef <= 0:
        return {"class_name": "PPO"}
    return {
        "class_name": "wavelander.training.foresight_ppo:ForesightPPO",
        "foresight_loss_coef": config.ppo.foresight_loss_coef,
        "foresight_size": config.env.critic_foresight_steps(),
    }


NO_REWARD = "- (no episode has ended yet)"
"""The mean reward shown before any training episode has ended (rsl-rl averages finished episodes only)."""


def reward_text(reward: float) -> str:
    """The mean reward as the progress shows it: one decimal, and 0.0 for a small negative one (-0.0 reads as a
    sign that means something)."""
    if math.isnan(reward):
        return NO_REWARD
    return f"{round(reward, 1) + 0.0:.1f}"  # adding 0.0 turns -0.0 into 0.0


class Trainer:
    """The per-iteration work around rsl-rl's loop: curriculum, validation, best checkpoint, progress."""

    def __init__(
        self, config: RootConfig, ctx: RunContext, progress: Progress, validation_waves: dict[str, WaveConfig]
    ) -> None:
        self.config = config
        self.ctx = ctx
        self.progress = progress
        self.task = progress.add_task("train", total=config.ppo.max_iterations, reward="-", val="-", sps=0)
        self.curriculum = TiltCurriculum(config.curriculum, config.ppo.max_iterations)
        self.checkpoint_dir = ctx.run_dir / CHECKPOINT_DIR
        self.best_success = -1.0
        self.best_iteration = -1
        self.last_validation: dict[str, float] | None = None
        self.history: list[dict[str, float]] = []
        self.bounds = validation_bounds(config, validation_waves)
        self.baselines: dict[str, float] = {}
        self.started = time.monotonic()
        self.completed = 0
        self.pace = Pace()
        ranks = ctx.ranks
        self.env = LandingEnv(
            config,
            config.ppo.num_envs // ranks.world_size,
            ctx.device,
            seed=config.seed + ranks.rank,
            tilt_scale=self.curriculum.scale,
        )
        sink = _Sink()
        with contextlib.redirect_stdout(sink):
            self.runner = WavelanderRunner(
                self.env, runner_config(config), str(self.checkpoint_dir), ctx.device, self.on_iteration, self.state
            )
        if ranks.lead:
            (ctx.run_dir / "model.txt").write_text(sink.text)

    def state(self) -> dict[str, Any]:
        """Training state stored in every checkpoint (plain values: weights_only loading)."""
        return {
            "curriculum": self.curriculum.state_dict(),
            "best_success": self.best_success,
            "best_iteration": self.best_iteration,
            "validation_success": None if self.last_validation is None else self.last_validation["success"],
            "architecture": architecture(self.config),
            "action_clip": self.config.env.action_clip,
            "command_rate_max": self.config.env.command_rate_max,
            "control_dt": self.config.control_dt,
        }

    def resume(self, source: str) -> int:
        """Restore from the latest checkpoint of a run, with its validation rounds up to that checkpoint and the
        wall time they took; returns the first iteration still to do."""
        checkpoint = resolve_checkpoint(source, self.config, prefer_best=False)
        infos = self.runner.load(str(checkpoint))
        self.curriculum.load_state_dict(infos["curriculum"])
        self.env.set_tilt_scale(self.curriculum.scale)
        self.best_success = float(infos["best_success"])
        self.best_iteration = int(infos["best_iteration"])
        success = infos.get("validation_success")
        self.last_validation = None if success is None else {"success": float(success)}
        done = self.runner.current_learning_iteration
        self.history = kept_history(checkpoint.parent.parent, done)
        if self.history:
            self.started -= float(self.history[-1]["wall_time_s"])
        best = checkpoint.parent / BEST
        if self.ctx.ranks.lead and best.is_file() and best.resolve() != (self.checkpoint_dir / BEST).resolve():
            self.checkpoint_dir.mkdir(parents=True, exist_ok=True)
            shutil.copy2(best, self.checkpoint_dir / BEST)
        self.ctx.set_tags({"resumed_from": str(checkpoint.resolve())})
        if not self.runner.continued:
            self.ctx.console.print(
                f"[bold yellow]{checkpoint} holds no generator or env state for {self.ctx.ranks.world_size} "
                "process(es)[/] (an older wavelander, or a run of another number of processes, wrote it): the "
                "resumed run goes on from its weights, optimiser and curriculum, but not as the uninterrupted run would"
            )
        self.completed = done + 1
        self.runner.current_learning_iteration = done + 1
        return done + 1

    def redo_note(self) -> str:
        """What a resume of this run does again: the iterations finished after its latest checkpoint."""
        latest = periodic_checkpoints(self.ctx.run_dir)
        if not latest:
            return (
                f"no checkpoint was written yet ({self.completed} iteration(s) done), so there is nothing to resume "
                "from: run the command again"
            )
        redo = self.completed - (int(periodic_iteration(latest[-1]) or 0) + 1)
        if redo <= 0:
            return f"a resume goes on after {latest[-1].name}, the last iteration trained"
        return f"a resume goes on from {latest[-1].name}, training the {redo} iteration(s) done after it again"

    def start_from(self, source: str) -> None:
        """Start from another run's actor and critic weights (normaliser included), or from an exported policy's
        actor alone (wavelander.training.warm_start); the optimiser, the iteration count and the curriculum stay
        fresh. A missing, corrupt or misfitting checkpoint is a CheckpointError."""
        exported = exported_policy_file(source)
        if exported is not None:
            load_exported_actor(self.runner.alg.get_policy(), exported)
            self.runner.current_learning_iteration = 0
            self.ctx.set_tags({"initialised_from": str(exported.resolve())})
            return
        checkpoint = resolve_checkpoint(source, self.config, prefer_best=True)
        payload = load_checkpoint(checkpoint)
        critic = widen_critic_input(payload["critic_state_dict"], self.env.get_observations()["critic"])
        self.runner.alg.load({**payload, "critic_state_dict": critic}, {"actor": True, "critic": True}, strict=True)
        self.runner.current_learning_iteration = 0
        self.ctx.set_tags({"initialised_from": str(checkpoint.resolve())})

    def validate(self, iteration: int) -> dict[str, float]:
        """One deterministic round with the current actor; keeps best.pt when success improves."""
        policy = InferencePolicy(self.runner.alg.get_policy()).to(self.ctx.device)
        episodes, device = self.config.ppo.validation_episodes, self.ctx.device
        metrics = run_validation(policy, self.config, episodes, device)
        for name, bound in self.bounds.items():
            metrics[f"success_{name}"] = run_validation(policy, bound, episodes, device)["success"]
        self.last_validation = metrics
        if metrics["success"] > self.best_success:
            self.best_success, self.best_iteration = metrics["success"], iteration
            self.runner.save(str(self.checkpoint_dir / BEST))
        entry = {"iteration": iteration, "wall_time_s": time.monotonic() - self.started, **metrics, **self.baselines}
        self.history.append(entry)
        atomic.write_json(self.ctx.run_dir / HISTORY_FILE, self.history)
        with atomic.atomic_open(self.ctx.run_dir / "validation.csv", newline="") as handle:
            table = csv.DictWriter(handle, fieldnames=list(self.history[0]), lineterminator="\n")
            table.writeheader()
            table.writerows({key: round(value, 4) for key, value in row.items()} for row in self.history)
        return metrics

    def on_iteration(self, summary: dict[str, Any]) -> None:
        """After each PPO update: validate when due, widen the tilt, report. Lines name the iteration by its 0-based
        index, as checkpoints (model_<it>.pt), validation.csv and the summary do, beside the count done."""
        it, total = summary["iteration"], summary["total"]
        due = (it + 1) % self.config.ppo.validation_interval == 0 or it == total - 1
        due = due and self.ctx.ranks.lead  # the other ranks wait for rank 0's round in their next collective
        write = self.runner.logger.writer
        if due:
            for key, value in self.validate(it).items():
                write.add_scalar(f"Validation/{key}", value, it)
            write.add_scalar("Validation/best_success", self.best_success, it)
        self.env.set_tilt_scale(self.curriculum.advance(it + 1))
        val = "-" if self.last_validation is None else f"{self.last_validation['success']:.2f}"
        reward = reward_text(summary["reward"])
        sps = int(summary["steps_per_s"])
        self.completed = it + 1
        self.progress.update(self.task, completed=it + 1, reward=reward, val=val, sps=sps)
        if plain(self.ctx.console):
            left = self.pace.remaining_s(it + 1, total, summary["collect_time"] + summary["learn_time"])
            rounds = f", validation success {val}" if due else ""
            self.ctx.console.print(
                f"train iteration {it} ({it + 1}/{total} done): {sps} samples/s, mean reward {reward}{rounds}; "
                f"{clock(time.monotonic() - self.started)} elapsed, ETA {clock(left)}",
                markup=False,
                highlight=False,
            )

    def baseline(self) -> float:
        """The deployable baselines on the validation episodes, flown once: what timing must beat.

        Constant descent (eval.constant) under the training distribution and on every bound, wait-for-calm
        (eval.wait_calm) on every bound, without the policy's command limit; returns constant descent's success
        under the training distribution.
        """
        episodes, device = self.config.ppo.validation_episodes, self.ctx.device
        constant = constant_descent(self.config.eval.constant.descent_speed)
        success = run_validation(constant, without_command_limit(self.config), episodes, device)["success"]
        for name, limited in self.bounds.items():
            bound = without_command_limit(limited)
            self.baselines[f"constant_{name}"] = run_validation(constant, bound, episodes, device)["success"]
            self.baselines[f"wait_calm_{name}"] = run_validation(wait_calm(bound), bound, episodes, device)["success"]
        metrics = {"Validation/constant_descent_success": success}
        metrics.update({f"Validation/{key}": value for key, value in self.baselines.items()})
        self.ctx.log_metrics(metrics, step=0)
        return success


class _Sink:
    """A stdout replacement that keeps what rsl-rl prints while building its models."""

    def __init__(self) -> None:
        self.text = ""

    def write(self, text: str) -> int:
        self.text += text
        return len(text)

    def flush(self) -> None:
        """Nothing buffered."""


def bounds_at(trainer: Trainer, iteration: int) -> dict[str, dict[str, float]]:
    """Validation success on each bound of the round at `iteration` (the exported one), beside the baselines."""
    row = next((r for r in trainer.history if r["iteration"] == iteration), None)
    return {} if row is None else bounds_of(trainer, row)


def bounds_of(trainer: Trainer, row: Mapping[str, float]) -> dict[str, dict[str, float]]:
    """Per bound: the policy's success_<bound> in row beside the baselines' wait_calm_<bound> and constant_<bound>."""
    return {
        name: {
            "policy": row[f"success_{name}"],
            "wait_calm": row[f"wait_calm_{name}"],
            "constant": row[f"constant_{name}"],
        }
        for name in trainer.bounds
    }


def progress_bar(ctx: RunContext) -> Progress:
    """The training progress bar on the run's console; none in a log, where its last frame would follow the plain
    lines (Trainer.on_iteration)."""
    return Progress(
        TextColumn("[bold]train"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("reward {task.fields[reward]}"),
        TextColumn("val success {task.fields[val]}"),
        TextColumn("{task.fields[sps]} steps/s"),
        TimeRemainingColumn(),
        console=ctx.console,
        disable=plain(ctx.console),
    )
