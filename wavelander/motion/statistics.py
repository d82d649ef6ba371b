"""What a wave preset really produces, as statistics and a figure, before trusting a result (stage `waves`)."""

from __future__ import annotations

import math

import numpy as np

from wavelander.config.root import RootConfig
from wavelander.motion.multisine import WaveTrajectory, episode_rngs
from wavelander.motion.platform import platform_motion


def wave_statistics(trajectory: WaveTrajectory, calm_tilt: float) -> dict[str, float]:
    """Realised statistics over all realisations and time steps of a trajectory batch; the pad is calm at or below
    calm_tilt (rad): the touchdown success threshold, eval.success_threshold."""
    roll, pitch, heave = trajectory.pose[..., 1], trajectory.pose[..., 2], trajectory.pose[..., 0]
    tilt = np.sqrt(roll**2 + pitch**2)
    return {
        "roll_max_deg": float(np.degrees(np.abs(roll).max())),
        "pitch_max_deg": float(np.degrees(np.abs(pitch).max())),
        "tilt_max_deg": float(np.degrees(tilt.max())),
        "tilt_p50_deg": float(np.degrees(np.percentile(tilt, 50))),
        "tilt_p95_deg": float(np.degrees(np.percentile(tilt, 95))),
        "calm_fraction": float((tilt <= calm_tilt).mean()),
        "heave_min_m": float(heave.min()),
        "heave_max_m": float(heave.max()),
    }


def sample_trajectories(config: RootConfig, seeds: int, duration_s: float) -> WaveTrajectory:
    """Seeds 0..N-1 of the composed wave preset, with the same per-episode streams as the evaluation."""
    rngs = episode_rngs(config.seed, range(seeds))
    return platform_motion(config.wave, rngs, math.ceil(duration_s / config.wave.dt))


def plot_trajectories(trajectory: WaveTrajectory, title: str, path: str, calm_tilt: float, shown: int = 4) -> None:
    """Heave, roll, pitch and tilt over time of the first few realisations, calm band shaded on the tilt."""
    from matplotlib.figure import Figure

    time = np.arange(trajectory.pose.shape[1]) * trajectory.dt
    tilt = np.sqrt(trajectory.pose[..., 1] ** 2 + trajectory.pose[..., 2] ** 2)
    series = [
        ("heave (m)", trajectory.pose[..., 0]),
        ("roll (deg)", np.degrees(trajectory.pose[..., 1])),
        ("pitch (deg)", np.degrees(trajectory.pose[..., 2])),
        ("tilt (deg)", np.degrees(tilt)),
    ]
    figure = Figure(figsize=(9, 8))
    axes = figure.subplots(4, 1, sharex=True)
    for axis, (label, values) in zip(axes, series, strict=True):
        for i in range(min(shown, values.shape[0])):
            axis.plot(time, values[i], linewidth=0.8, label=f"seed {i}")
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
    calm = f"calm: tilt <= {math.degrees(calm_tilt):.1f} deg ({calm_tilt:.2f} rad)"
    band = axes[3].axhspan(0.0, math.degrees(calm_tilt), color="teal", alpha=0.15, label=calm)
    axes[0].legend(loc="upper right", fontsize=7, ncol=min(shown, 4) + 1)
    axes[3].legend(handles=[band], loc="upper right", fontsize=7)  # the seeds are named once, on the heave
    axes[3].set_xlabel("time (s)")
    figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
