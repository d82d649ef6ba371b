"""rsl-rl's PPO followed, after every update, by an auxiliary phase that teaches the actor's memory the pad's future.

The critic may see the pad's coming tilt (env.critic_foresight_s); the actor may not, since it is deployed. Its GRU
has to infer the coming calm windows from the tilt history, and PPO's advantage is a weak signal for that. Here a
linear head (training only, never exported) reads the actor's GRU output and is trained to predict the critic's
foresight, the multisine tilt every 0.1 s over the next env.critic_foresight_s, so that the prediction shapes the
GRU's state. The phase steps the GRU and the head only (not the actor's MLP or its noise); the policy's actions move
with its memory, and the next PPO update's ratio is taken against the actions the changed policy drew.
"""

from __future__ import annotations

from typing import Any

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.utils import unpad_trajectories
from torch import nn

FORESIGHT_SCALE_RAD = 0.1
"""The predicted tilts are in units of the paper's success bound (0.10 rad), so that the loss is of order one."""


class ForesightPPO(PPO):
    """PPO whose update ends with one epoch of the foresight loss over the same rollouts, at the learning rate PPO's
    schedule has reached."""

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
        total = 0.0
        for group in self.foresight_optimizer.param_groups:
            group["lr"] = self.learning_rate
        batches = self.storage.recurrent_mini_batch_generator(self.num_mini_batches, 1)
        for batch in batches:
            latent = self.actor.get_latent(batch.observations, batch.masks, batch.hidden_states[0])
            target = unpad_trajectories(batch.observations["critic"], batch.masks)[..., -self.foresight_size :]
            mse = (self.foresight_head(latent) - target / FORESIGHT_SCALE_RAD).pow(2).mean()
            self.foresight_optimizer.zero_grad()
            (self.foresight_loss_coef * mse).backward()
            if self.is_multi_gpu:
                self._reduce_foresight_gradients()
            nn.utils.clip_grad_norm_(self.foresight_optimizer.param_groups[0]["params"], self.max_grad_norm)
            self.foresight_optimizer.step()
            total += mse.item()
        return total / self.num_mini_batches

    def _reduce_foresight_gradients(self) -> None:
        params = [p for p in self.foresight_optimizer.param_groups[0]["params"] if p.grad is not None]
        flat = torch.cat([p.grad.view(-1) for p in params])
        torch.distributed.all_reduce(flat, op=torch.distributed.ReduceOp.SUM)
        flat /= self.gpu_world_size
        offset = 0
        for p in params:
            n = p.numel()
            p.grad.copy_(flat[offset : offset + n].view_as(p.grad))
            offset += n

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
