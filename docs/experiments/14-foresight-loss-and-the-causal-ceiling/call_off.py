"""A late call-off on top of the shipped policy: does the last tenth of a second hold the missing 60 deg landings?

In the 1-D env, flown as the validation flies a bound (512 episodes, seed 0), the shipped policy flies as it is,
except that below a height h_g above the pad, whenever its own (noisy) observation of the tilt extrapolated by
0.1 s of its rate exceeds c, the command is the full climb instead. Success and landed fractions per (h_g, c).

Run from the repository root: python docs/experiments/14-foresight-loss-and-the-causal-ceiling/call_off.py
"""

from __future__ import annotations

import warnings

import torch

from wavelander.config import compose
from wavelander.policies import shipped_policy
from wavelander.training.env import LandingEnv
from wavelander.training.validation import on_bound

EPISODES = 512
LEAD_S = 0.1
"""How far ahead the call-off extrapolates the tilt: the shipped policy's median commitment time (commitment.py)."""


def fly(wave: str, height: float, bound: float, seed: int = 0) -> tuple[float, float]:
    """Success and landed fractions of the shipped policy with the call-off (height < 0: none)."""
    config = on_bound(compose(["experiment=finetune"]), compose([f"wave={wave}"]).wave)
    env = LandingEnv(config, EPISODES, "cpu", seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        policy = torch.jit.load(shipped_policy(), map_location="cpu")
    hidden = torch.zeros(policy.rnn.num_layers, EPISODES, policy.rnn.hidden_size)
    obs = env.get_observations()["policy"]
    ended, landed, success = (torch.zeros(EPISODES, dtype=torch.bool) for _ in range(3))
    with torch.no_grad():
        for _ in range(int(config.eval.time_limit_s / config.control_dt) + 1):
            action, hidden = policy(obs, hidden)
            call_off = (obs[:, 0] < height) & (obs[:, 2] + LEAD_S * obs[:, 3] > bound)
            action = torch.where(call_off[:, None], torch.full_like(action, config.env.action_clip), action)
            out, _, done, extras = env.step(action)
            first = done.bool() & ~ended
            contact = extras["outcome"]["contact"]
            landed |= first & contact
            success |= first & contact & (extras["outcome"]["tilt"] <= config.eval.success_threshold)
            ended |= done.bool()
            obs = out["policy"]
            if ended.all():
                break
    return success.float().mean().item(), landed.float().mean().item()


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
