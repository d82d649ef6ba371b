"""A late call-off on top of the shipped policy: does the last tenth of a second hold the missing 60 deg landings?

In the 1-D env, on the validation's own episodes of a bound (training.validation.run_validation, 512 of them), the
shipped policy flies as it is, except that below a height h_g above the pad, whenever its own (noisy) observation of
the tilt extrapolated by 0.1 s of its rate exceeds c, the command is the full climb instead. Success and landed
fractions per (h_g, c).

Run from the repository root: python docs/experiments/14-foresight-loss-and-the-causal-ceiling/call_off.py
"""

from __future__ import annotations

import warnings

import torch

from wavelander.config import compose
from wavelander.policies import shipped_policy
from wavelander.training.validation import on_bound, run_validation

EPISODES = 512
LEAD_S = 0.1
"""How far ahead the call-off extrapolates the tilt: the shipped policy's median commitment time (commitment.py)."""


def fly(wave: str, height: float, bound: float) -> tuple[float, float]:
    """Success and landed fractions of the shipped policy with the call-off (height < 0: none), on the validation's
    own episodes of the bound."""
    config = on_bound(compose(["experiment=finetune"]), compose([f"wave={wave}"]).wave)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        shipped = torch.jit.load(shipped_policy(), map_location="cpu")

    def policy(obs: torch.Tensor, hidden: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor]:
        if hidden is None:
            hidden = torch.zeros(shipped.rnn.num_layers, obs.shape[0], shipped.rnn.hidden_size)
        action, hidden = shipped(obs, hidden)
        call_off = (obs[:, 0] < height) & (obs[:, 2] + LEAD_S * obs[:, 3] > bound)
        return torch.where(call_off[:, None], torch.full_like(action, config.env.action_clip), action), hidden

    result = run_validation(policy, config, EPISODES)
    return result["success"], result["touchdown"]


def main() -> None:
    """Print the README's table."""
    print("| bound | h_g (m) | c (rad) | success | landed |")
    print("|---|---|---|---|---|")
    for wave in ("30deg", "60deg"):
        print(f"| {wave} | none | | {' | '.join(f'{x:.3f}' for x in fly(wave, -1.0, 1.0))} |")
        for height in (0.05, 0.1, 0.2):
            for bound in (0.06, 0.08, 0.10):
                print(f"| {wave} | {height} | {bound} | {' | '.join(f'{x:.3f}' for x in fly(wave, height, bound))} |")


if __name__ == "__main__":
    main()
