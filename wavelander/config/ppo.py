"""Schema of rsl-rl's PPO and GRU actor-critic; defaults are the paper's settings (preset ppo/paper)."""

from __future__ import annotations

from dataclasses import dataclass, field

from wavelander.config.fields import bounded


@dataclass
class PPOConfig:
    """PPO runner, algorithm and network settings handed to rsl-rl-lib."""

    name: str = "paper"
    """Preset label."""
    num_envs: int = bounded(30000, ge=1)
    """Parallel training environments."""
    num_steps_per_env: int = bounded(64, ge=1)
    """Rollout length per environment and iteration."""
    max_iterations: int = bounded(1000, ge=1)
    """PPO iterations."""
    actor_hidden_dims: list[int] = bounded([128, 64], ge=1)
    """Actor MLP layers after the GRU."""
    critic_hidden_dims: list[int] = bounded([256, 128], ge=1)
    """Critic MLP layers after the GRU."""
    rnn_hidden_dim: int = bounded(64, ge=1)
    """GRU hidden size of actor and critic."""
    rnn_num_layers: int = bounded(1, ge=1)
    """GRU layers."""
    activation: str = "elu"
    """Activation of the MLP layers."""
    init_noise_std: float = bounded(1.5, gt=0.0)
    """Initial standard deviation of the Gaussian action noise."""
    obs_normalization: bool = True
    """Running mean-std normalisation of the observations (baked into the exported policy)."""
    learning_rate: float = bounded(1.0e-3, gt=0.0)
    """Initial learning rate."""
    schedule: str = "adaptive"
    """Learning-rate schedule: 'adaptive' (KL-driven) or 'fixed'."""
    desired_kl: float = bounded(0.01, gt=0.0)
    """Target KL divergence of the adaptive schedule."""
    num_learning_epochs: int = bounded(5, ge=1)
    """Epochs per update."""
    num_mini_batches: int = bounded(16, ge=1)
    """Mini-batches per epoch."""
    gamma: float = bounded(0.995, gt=0.0, le=1.0)
    """Discount factor."""
    lam: float = bounded(0.97, ge=0.0, le=1.0)
    """GAE lambda."""
    clip_param: float = bounded(0.2, gt=0.0)
    """PPO clip range."""
    foresight_loss_coef: float = bounded(0.0, ge=0.0)
    """Weight of an auxiliary loss, after each PPO update, that trains the actor's GRU to predict the pad's tilt at
    the critic's foresight horizons (env.critic_foresight_s > 0) through a linear head that is not deployed, with a
    KL term holding the policy's actions where the update left them (training.foresight_ppo). The GRU then carries
    the pad's near future the policy times its descent on; the exported policy is unchanged in shape. 0: none (PPO
    as rsl-rl has it)."""
    entropy_coef: float = bounded(0.008, ge=0.0)
    """Entropy bonus coefficient."""
    value_loss_coef: float = bounded(1.0, ge=0.0)
    """Value-loss coefficient."""
    use_clipped_value_loss: bool = True
    """Clip the value loss as PPO's policy loss."""
    max_grad_norm: float = bounded(1.0, gt=0.0)
    """Gradient-norm clip."""
    save_interval: int = bounded(50, ge=1)
    """Iterations between checkpoints."""
    validation_interval: int = bounded(25, ge=1)
    """Iterations between deterministic validation rounds."""
    validation_episodes: int = bounded(256, ge=1)
    """Seeded validation episodes per round."""
    validation_waves: list[str] = field(default_factory=lambda: ["30deg", "40deg", "60deg"])
    """Wave presets also flown in every validation round (the paper's bounds), next to the wait-for-calm rule and
    constant descent on the same seeds, so that a run shows when it passes them; [] flies none."""
    select_checkpoint: str = "training"
    """Which checkpoint the run exports. training: best.pt, the best validation round under the training
    distribution (the paper's choice). bounds: once training ends, every checkpoint saved after the tilt curriculum
    reached the full bound (and best.pt) flies select_episodes seeded episodes on each of validation_waves in the
    training env; the highest mean success is exported (selection.csv lists them all)."""
    select_episodes: int = bounded(1024, ge=1)
    """Seeded episodes per validation wave and checkpoint when select_checkpoint is bounds."""
    torch_threads: int = bounded(0, ge=0)
    """torch intra-op threads on the CPU (0 = torch's default)."""
    mixed_precision: bool = False
    """bfloat16 autocast of the PPO update (rsl-rl's use_mixed_precision); on a CPU its GRU is slower than float32."""
    torch_compile_mode: str | None = None
    """torch.compile mode of actor and critic handed to rsl-rl ('default' or None for eager)."""

    def check(self) -> tuple[list[str], str] | None:
        """Mini-batches cannot outnumber environments (the recurrent PPO splits them); a known selection rule."""
        if self.select_checkpoint not in ("training", "bounds"):
            return ["select_checkpoint"], f"'{self.select_checkpoint}' is not one of training, bounds"
        if self.select_checkpoint == "bounds" and not self.validation_waves:
            return ["select_checkpoint", "validation_waves"], "selecting on the bounds needs validation_waves"
        if self.num_mini_batches > self.num_envs:
            return (
                ["num_mini_batches", "num_envs"],
                f"{self.num_mini_batches} mini-batches of {self.num_envs} environments would leave some empty "
                "(the recurrent PPO splits environments into mini-batches)",
            )
        return None
