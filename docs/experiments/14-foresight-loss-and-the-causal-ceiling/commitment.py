"""How late can a policy still call off its touchdown? The commitment time of the shipped policy's approach.

In the 1-D training env, flown as the validation flies a bound (the evaluation's start, pad motion and time limit;
stage 2's gear range and command slew limit), the shipped policy lands as it does. For every landing, and every
control step k in the second before it, the same vehicle is flown again from its state at k with the command turned
to the full climb (+action_clip, through the slew limit, the delay and the vertical loop) over the same pad motion:
the touchdown could still be called off at k if that climb keeps the gear off the pad until the landing's instant.
The commitment time is the time from the last such k to the touchdown: the D of ceiling.py for this approach.

Run from the repository root: python docs/experiments/14-foresight-loss-and-the-causal-ceiling/commitment.py
"""

from __future__ import annotations

import warnings

import numpy as np
import torch

from wavelander.config import compose
from wavelander.landing.attitude import gear_clearance
from wavelander.landing.command import limit_command
from wavelander.policies import shipped_policy
from wavelander.training.env import LandingEnv
from wavelander.training.validation import on_bound
from wavelander.training.vertical import vertical_step

EPISODES = 512
LOOKBACK = 50
"""Control steps before each touchdown that are tried (1 s); the touchdown's own step is tried too (a climb
commanded there may still lift the gear clear: a commitment time of 0)."""


def fly(wave: str, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Commitment times (s) of the shipped policy's landings on one bound, and whether each landing succeeded."""
    base = compose(["experiment=finetune"])
    config = on_bound(base, compose([f"wave={wave}"]).wave)
    env = LandingEnv(config, EPISODES, "cpu", seed=seed)
    env._reset = lambda ids: None  # keep every env in its first episode: only the steps up to its touchdown count
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        policy = torch.jit.load(shipped_policy(), map_location="cpu")
    hidden = torch.zeros(policy.rnn.num_layers, EPISODES, policy.rnn.hidden_size)
    obs = env.get_observations()["policy"]
    steps = int(config.eval.time_limit_s / config.control_dt)
    names = ("z", "v", "accel", "commands", "previous_command")
    history: dict[str, list[torch.Tensor]] = {name: [] for name in names}
    poses, landed_at = [], torch.full((EPISODES,), -1)
    with torch.no_grad():
        for step in range(steps):
            for name in names:
                history[name].append(getattr(env, name).clone())
            action, hidden = policy(obs, hidden)
            out, _, _, extras = env.step(action)
            poses.append(env.wave_state.pose.clone())
            contact = extras["outcome"]["contact"] & (landed_at < 0)
            landed_at[contact] = step
            obs = out["policy"]
            if (landed_at >= 0).all():
                break
    state = {name: torch.stack(values) for name, values in history.items()}
    pose = torch.stack(poses)
    rows = (landed_at >= LOOKBACK).nonzero().squeeze(1)  # landed, and not within the first second
    touchdown = landed_at[rows]
    tilt = pose[touchdown, rows, 1:].norm(dim=-1)
    last_free = torch.full((len(rows),), -1)
    for back in range(LOOKBACK + 1):
        start = touchdown - back
        free = _called_off(env, config, state, pose, rows, start, touchdown)
        last_free = torch.where(free & (last_free < 0), start, last_free)
    commitment = (touchdown - last_free).float() * config.control_dt
    commitment[last_free < 0] = float("nan")
    return commitment.numpy(), (tilt <= config.eval.success_threshold).numpy()


def _called_off(env, config, state, pose, rows, start, touchdown) -> torch.Tensor:
    """Whether a full climb commanded from step `start` keeps each row's gear off the pad through `touchdown`."""
    cfg = config.env
    z, v, accel = (state[name][start, rows] for name in ("z", "v", "accel"))
    commands = state["commands"][start, rows]
    previous = state["previous_command"][start, rows]
    clear = torch.ones(len(rows), dtype=torch.bool)
    for offset in range(int((touchdown - start).max()) + 1):
        step = start + offset
        active = step <= touchdown
        climb = torch.full_like(previous, cfg.action_clip)
        command = limit_command(climb, previous, cfg.command_rate_max)
        commands = torch.cat([command[:, None], commands[:, :-1]], dim=1)
        v_ref = commands.gather(1, env.delay[rows][:, None]).squeeze(1)
        z, v, accel = vertical_step(
            z,
            v,
            accel,
            v_ref,
            env.tau[rows],
            env.dt,
            env.accel_min[rows] if env.thrust_limited else None,
            env.accel_max[rows] if env.thrust_limited else None,
            env.rotor_tau[rows] if env.rotor_lagged else None,
            cfg.substeps,
        )
        previous = command
        here = pose[step.clamp(max=pose.shape[0] - 1), rows]
        contact = z - here[:, 0] <= gear_clearance(env.gear_half_span[rows], here[:, 1], here[:, 2])
        clear &= ~(contact & active)
    return clear


def main() -> None:
    """Print the commitment times' quartiles per bound, over all landings and over the successful ones."""
    print(f"| bound | landed (of {EPISODES}) | successful | commitment (s), all: 25 / 50 / 75 % | successful |")
    print("|---|---|---|---|---|")
    for wave in ("30deg", "40deg", "60deg"):
        commitment, success = fly(wave)
        quart = lambda x: " / ".join(f"{q:.2f}" for q in np.nanpercentile(x, [25, 50, 75]))  # noqa: E731
        counts = f"{len(commitment)} | {int(success.sum())}"
        print(f"| {wave} | {counts} | {quart(commitment)} | {quart(commitment[success])} |")


if __name__ == "__main__":
    main()
