"""rsl-rl's PPO followed, after every update, by an auxiliary phase that teaches the actor's memory the pad's future.

The critic may see the pad's coming tilt (env.critic_foresight_s); the actor may not, since it is deployed. Its GRU
has to infer the coming calm windows from the tilt history, and PPO's advantage is a weak signal for that. Here a
linear head (training only, never exported) reads the actor's GRU output and is trained to predict the critic's
foresight, the multisine tilt every 0.1 s over the next env.critic_foresight_s, so that the prediction shapes the
GRU's state. The phase steps the GRU and the head only (not the actor's MLP or its noise), at ppo.learning_rate.
As in phasic policy gradient's auxiliary phase, its loss is ppo.foresight_loss_coef x the prediction's error plus
the KL divergence of the policy from where PPO's update left it (beta_clone = 1), so the memory learns the
prediction in the directions the actions do not read: without that term (and at PPO's adaptive rate) a fine-tune
from the shipped policy fell to a constant descent within 20 iterations, the GRU rewritten under the MLP that reads
it. Under Adam only that ratio matters, not the loss's scale.
"""

from __future__ import annotations

from typing import Any

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.utils import reduce_gradients_in_buckets, unpad_trajectories
from torch import nn

FORESIGHT_EPOCHS = 2
"""Passes of the phase over the rollouts: the KL term has no gradient on its first step (the policy is still where
the phase found it), so it takes a second pass to bring back what the first moved."""

FORESIGHT_SCALE_RAD = 0.1
"""The predicted tilts are in units of the paper's success bound (0.10 rad), so that the loss is of order one."""


class ForesightPPO(PPO):
    """PPO whose update ends with FORESIGHT_EPOCHS passes of the foresight loss over the same rollouts."""

    def __init__(self, *args: Any, foresight_loss_coef: float, foresight_size: int, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.foresight_loss_coef = foresight_loss_coef
        self.foresight_size = foresight_size
        self.foresight_head = nn.Linear(self._raw_actor.rnn.rnn.hidden_size, foresight_size).to(self.device)
        self.foresight_optimizer = torch.optim.Adam(
            [*self._raw_actor.rnn.parameters(), *self.foresight_head.parameters()], lr=self.learning_rate
        )

    def update(self) -> dict[str, float]:
        """PPO's update, then the foresight phase; its mean loss is logged beside PPO's as 'foresight'."""
        losses = super().update()
        losses["foresight"] = self._foresight_phase()
        return losses

    def _foresight_phase(self) -> float:
        batches = list(self.storage.recurrent_mini_batch_generator(self.num_mini_batches, 1))
        with torch.no_grad():
            before = [self._actions(batch)[1] for batch in batches]
        losses = []
        for _ in range(FORESIGHT_EPOCHS):
            for batch, kept in zip(batches, before, strict=True):
                latent, now = self._actions(batch, detach=False)
                target = unpad_trajectories(batch.observations["critic"], batch.masks)[..., -self.foresight_size :]
                mse = (self.foresight_head(latent) - target / FORESIGHT_SCALE_RAD).pow(2).mean()
                kl = self.actor.get_kl_divergence(kept, now).mean()
                self.foresight_optimizer.zero_grad()
                (self.foresight_loss_coef * mse + kl).backward()
                params = self.foresight_optimizer.param_groups[0]["params"]
                if self.is_multi_gpu:
                    reduce_gradients_in_buckets(params, self.gpu_world_size, self.grad_reduce_bucket_mb)
                nn.utils.clip_grad_norm_(params, self.max_grad_norm)
                self.foresight_optimizer.step()
                losses.append(mse.item())
        return sum(losses) / len(losses)

    def _actions(self, batch: Any, detach: bool = True) -> tuple[torch.Tensor, tuple[torch.Tensor, ...]]:
        """The actor's GRU output on a padded mini-batch and its action distribution's parameters (set without a
        sample, so the phase leaves torch's random stream as PPO's update left it)."""
        latent = self.actor.get_latent(batch.observations, batch.masks, batch.hidden_states[0])
        self.actor.distribution.update(self.actor.mlp(latent))
        params = tuple(self.actor.output_distribution_params)
        return latent, tuple(p.detach() for p in params) if detach else params

    def broadcast_parameters(self) -> None:
        """rsl-rl's broadcast of actor and critic, and the foresight head's from rank 0."""
        super().broadcast_parameters()
        for p in self.foresight_head.parameters():
            torch.distributed.broadcast(p.data, src=0)

    def save(self) -> dict:
        """rsl-rl's models and optimiser, and the foresight head with its optimiser."""
        saved = super().save()
        saved["foresight_head_state_dict"] = self.foresight_head.state_dict()
        saved["foresight_optimizer_state_dict"] = self.foresight_optimizer.state_dict()
        return saved

    def load(self, loaded_dict: dict, load_cfg: dict | None, strict: bool) -> bool:
        """rsl-rl's load; the head (with the actor) and its optimiser (with the optimiser) where the checkpoint has
        them, so a resume goes on exactly; a start from a run without the loss gets a fresh head."""
        load_iteration = super().load(loaded_dict, load_cfg, strict)
        if "foresight_head_state_dict" in loaded_dict:
            if load_cfg is None or load_cfg.get("actor"):
                self.foresight_head.load_state_dict(loaded_dict["foresight_head_state_dict"])
            if load_cfg is None or load_cfg.get("optimizer"):
                self.foresight_optimizer.load_state_dict(loaded_dict["foresight_optimizer_state_dict"])
        return load_iteration
