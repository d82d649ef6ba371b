"""The ceiling of a deployable landing decision on the paper's pads: how often can any strategy that knows only the
past touch down within 0.10 rad, if it commits to a dive of fixed duration and knows the wave model exactly?

The pad's pose is a smoothed multisine plus Ornstein-Uhlenbeck noise (wavelander.motion.multisine):
p[k+1] = (1 - alpha) p[k] + alpha (d[k] + x[k]), x[k+1] = rho x[k] + sigma A eps[k]. A predictor that knows every
multisine parameter and the noise state now (more than any deployed policy can know) predicts the future pose by
the same recursion with the noise decaying, and the rest of the noise is unpredictable: over a dive of D seconds its
error is Gaussian with a variance the recursion gives. This script flies, on the evaluation's own paired pads
(the same master seeds, episodes and wave presets as `wavelander eval --grid paper`), three decision rules that
commit to touch down D seconds later, once per episode, between 1 s and the 30 s limit:

- true future: commit when the pad's actual tilt D seconds ahead is within 0.10 rad (what the oracle sees);
- perfect wave model: commit when the probability of a tilt within 0.10 rad at touchdown, under the predictor above,
  reaches p (the best p of a scan is reported, so the rule is tuned on the very episodes it is scored on);
- roll and pitch extrapolated: commit when the tilt of roll + D x roll rate and pitch + D x pitch rate (what the
  attitude observation holds, noise-free) is within c (the best c of a scan);
- the tilt extrapolated: the same with the scalar tilt and its rate (the paper's observation, noise-free);
- the tilt now: commit when the current tilt is within c (the best c of a scan).

There is no vehicle: the touchdown instant is exactly D after the commitment, which favours every rule alike.
Run from the repository root: python docs/experiments/14-foresight-loss-and-the-causal-ceiling/ceiling.py
"""

from __future__ import annotations

import numpy as np
from scipy.stats import ncx2

from wavelander.config import compose
from wavelander.motion.multisine import episode_rngs, multisine, rollout, sample_episode_params

BOUND_RAD = 0.10
EPISODES = 100
START_S = 1.0
CONTROL_EVERY = 2
"""Wave steps (0.01 s) per control tick (0.02 s)."""


def rollout_with_state(wave: str, seed: int, steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, object]:
    """Pose, OU noise and multisine drive [B, steps + 1, 3] of the evaluation's episodes, as multisine.rollout
    draws them (same generators, same order of draws)."""
    config = compose([f"wave={wave}"])
    rngs = episode_rngs(seed, range(EPISODES))
    params = sample_episode_params(config.wave, rngs)
    eps = np.stack([rng.standard_normal((steps, 3)) for rng in rngs], axis=1)
    t = np.zeros(EPISODES)
    pose, noise = multisine(params, t), np.zeros((EPISODES, 3))
    poses, noises, drives = [pose], [noise], [multisine(params, t)]
    for k in range(steps):
        drive = multisine(params, t) + noise
        pose = (1 - params.alpha) * pose + params.alpha * drive
        noise = params.rho * noise + params.ou_sigma[:, None] * params.bound * eps[k]
        t = t + params.dt
        poses.append(pose), noises.append(noise), drives.append(multisine(params, t))
    again = episode_rngs(seed, range(EPISODES))
    evaluated = rollout(sample_episode_params(config.wave, again), again, steps).pose
    assert np.array_equal(np.stack(poses, 1), evaluated), "not the evaluation's pads"
    return np.stack(poses, 1), np.stack(noises, 1), np.stack(drives, 1), params


def predicted(pose: np.ndarray, noise: np.ndarray, drive: np.ndarray, k: int, j: int, alpha: float, rho: float):
    """Expected roll and pitch [B, 2] j wave steps after step k, given the pose, noise and multisine then."""
    q, x = pose[:, k, 1:], noise[:, k, 1:]
    for i in range(j):
        q = (1 - alpha) * q + alpha * (drive[:, k + i, 1:] + x)
        x = rho * x
    return q


def error_std(j: int, alpha: float, rho: float, sigma_bound: np.ndarray) -> np.ndarray:
    """Per-axis standard deviation [B] of the pose's prediction error j wave steps ahead."""
    a = np.array([[1 - alpha, alpha], [0.0, rho]])
    cov = np.zeros((2, 2))
    for _ in range(j):
        cov = a @ cov @ a.T + np.diag([0.0, 1.0])
    return np.sqrt(cov[0, 0]) * sigma_bound


def fly(wave: str, seed: int, dive_s: float, limit_s: float = 30.0) -> dict[str, float]:
    """Success rate of each rule on one wave preset and master seed for a dive of dive_s."""
    j = round(dive_s / 0.01)
    steps = round(limit_s / 0.01) + 2
    pose, noise, drive, params = rollout_with_state(wave, seed, steps)
    tilt = np.hypot(pose[..., 1], pose[..., 2])
    ticks = range(round(START_S / 0.01), steps - j - 1, CONTROL_EVERY)
    truth = np.stack([tilt[:, k + j] for k in ticks], 1)
    std = error_std(j, params.alpha, params.rho, params.ou_sigma * params.bound[:, 1])
    mean = np.stack([np.hypot(*predicted(pose, noise, drive, k, j, params.alpha, params.rho).T) for k in ticks], 1)
    chance = ncx2.cdf((BOUND_RAD / std[:, None]) ** 2, df=2, nc=(mean / std[:, None]) ** 2)
    now = np.stack([tilt[:, k] for k in ticks], 1)
    rate = (pose[:, 1:] - pose[:, :-1]) / 0.01
    tilt_rate = (tilt[:, 1:] - tilt[:, :-1]) / 0.01
    attitude = np.stack([np.hypot(*(pose[:, k, 1:] + dive_s * rate[:, k - 1, 1:]).T) for k in ticks], 1)
    scalar = np.stack([tilt[:, k] + dive_s * tilt_rate[:, k - 1] for k in ticks], 1)

    def first(commit: np.ndarray) -> float:
        """Success of committing at each episode's first tick where commit holds (none: a failure)."""
        any_commit = commit.any(1)
        at = commit.argmax(1)
        landed = truth[np.arange(EPISODES), at] <= BOUND_RAD
        return float((any_commit & landed).mean())

    return {
        "true future": first(truth <= BOUND_RAD),
        "perfect wave model": max(first(chance >= p) for p in np.linspace(0.3, 0.99, 24)),
        "roll and pitch extrapolated": max(first(attitude <= c) for c in np.linspace(0.005, 0.10, 20)),
        "tilt extrapolated": max(first(scalar <= c) for c in np.linspace(0.005, 0.10, 20)),
        "tilt now": max(first(now <= c) for c in np.linspace(0.005, 0.10, 20)),
    }


RULES = ("true future", "perfect wave model", "roll and pitch extrapolated", "tilt extrapolated", "tilt now")


def main() -> None:
    """Print the table of the README: success % per rule, dive duration, wave preset and master seed."""
    print("| dive (s) | rule | " + " | ".join(f"{w}, master {s}" for s in (0, 1) for w in ("30deg", "40deg", "60deg")))
    print("|---" * 8 + "|")
    for dive_s in (0.1, 0.2, 0.3, 0.5):
        cells = {(w, s): fly(w, s, dive_s) for s in (0, 1) for w in ("30deg", "40deg", "60deg")}
        for rule in RULES:
            row = " | ".join(f"{100 * cells[w, s][rule]:.0f}" for s in (0, 1) for w in ("30deg", "40deg", "60deg"))
            print(f"| {dive_s} | {rule} | {row} |")


if __name__ == "__main__":
    main()
