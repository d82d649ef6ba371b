"""The oracle (issue 7): not deployable; it reads the pad's future motion (PadFuture) and plans the reachable
touchdown instant with the lowest tilt for a hold-then-dive path under the same +-command limit, re-planning until
the dive starts. It bounds what a vertical strategy on this interface can achieve (and measures how close the
others come). With eval.oracle.horizon_s shorter than the episode (issue 27) it knows the future only that far
ahead: it waits low and dives at the first calm-enough instant it sees, the ceiling of a perfect predictor of that
horizon, one that foresees the pad's noise too (no wave model can; section 14 of docs/experiments measures what a
deployable decision reaches). The planner is a pure function of arrays; the strategy class only keeps per-row state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wavelander.config import RootConfig
from wavelander.evaluation.strategies.registry import Strategy, register
from wavelander.sim.vehicle import Vehicle


@dataclass(frozen=True)
class TouchdownPlan:
    """The planner's choice: touch down k steps from now (k = -1: nothing reachable) by holding the current
    height, then diving at the dive speed so as to meet the pad at k dt."""

    index: int
    """k, the touchdown step (time k dt from now), or -1."""
    target_height: float
    """World height of the pad at the touchdown instant (m)."""
    dive_start: float
    """Seconds from now at which the dive begins."""
    score: float
    """Worst pad tilt (rad) within the slack around the touchdown instant."""


def plan_touchdown(
    tilt: np.ndarray,
    heave: np.ndarray,
    dt: float,
    h: float,
    dive_speed: float,
    lead: float = 0.0,
    slack_steps: int = 0,
    tie_tol: float = 0.0,
) -> TouchdownPlan:
    """The reachable touchdown instant with the lowest pad tilt.

    tilt, heave [K + 1]: the pad's future tilt (rad) and heave (m) at t = 0, dt, ..., K dt; h: gear height above
    the pad now. Candidate k's path holds the current height z0 = heave[0] + h, then dives at dive_speed to meet
    the pad (height heave[k]) at k dt. It is reachable when the dive starts no sooner than `lead` seconds from now
    (the vehicle's response time) and the path stays above the pad at every earlier instant. A dive at a firm
    speed rather than a slow glide keeps the contact instant insensitive to small height errors. Score: worst tilt
    within +-slack_steps of k; among scores within tie_tol of the best, the earliest wins.
    """
    none = TouchdownPlan(index=-1, target_height=float("nan"), dive_start=float("inf"), score=float("inf"))
    if len(tilt) < 2:
        return none
    k = np.arange(1, len(tilt))
    z0 = heave[0] + h
    drop = z0 - heave[1:]
    start = k * dt - drop / dive_speed
    hold_clear = np.maximum.accumulate(np.r_[-np.inf, heave[1:-1]]) < z0
    span = int(np.ceil(max(drop.max(), 0.0) / (dive_speed * dt))) + 1
    earlier = k[:, None] - np.arange(1, span + 1)[None, :]
    valid = earlier >= 1
    path = np.minimum(z0, heave[1:, None] + dive_speed * dt * (k[:, None] - earlier))
    below = valid & (path - heave[np.maximum(earlier, 0)] <= 0.0)
    reachable = (drop >= 0.0) & (start >= lead) & hold_clear & ~below.any(axis=1)
    if not reachable.any():
        return none
    padded = np.pad(tilt, slack_steps, mode="edge")
    worst = np.lib.stride_tricks.sliding_window_view(padded, 2 * slack_steps + 1).max(axis=1)[1:]
    score = np.where(reachable, worst, np.inf)
    best = int(np.flatnonzero(score <= score.min() + tie_tol)[0])
    return TouchdownPlan(
        index=best + 1, target_height=float(heave[best + 1]), dive_start=float(start[best]), score=float(score[best])
    )


def dive_reference(
    t: float, target_time: np.ndarray, target_height: np.ndarray, hold: np.ndarray, speed: float
) -> tuple[np.ndarray, np.ndarray]:
    """Reference heights and vertical speeds at time t of hold-then-dive paths to (target_time, target_height)."""
    diving = target_height + speed * (target_time - t)
    return np.minimum(diving, hold), np.where(diving < hold, -speed, 0.0)


def clearance_height(tilt: float, reach: np.ndarray, lift: np.ndarray) -> float:
    """Gear height (m) above the pad centre at which a level vehicle just clears a pad tilted by `tilt` (rad).

    reach [S]: horizontal distance of each contact sphere from the gear point; lift [S]: height of each sphere's
    lowest point above the gear point. A tilted pad rises reach * tan(tilt) under a sphere at the worst heading.
    """
    if reach.size == 0:
        return 0.0
    return max(float((reach * np.tan(min(tilt, 1.5)) - lift).max()), 0.0)


@dataclass
class PadFuture:
    """The oracle's hook into the protocol: its rows' pad motion, the vehicle's contact spheres, the current time.

    pose [n, T + 1, 3] (heave, roll, pitch at wave dt), rows in the oracle strategy's own row order; reach and lift
    [S] as clearance_height takes them (empty: a point vehicle). The protocol builds one per episode batch and sets
    `time` to the simulation time of each control tick before commanding.
    """

    dt: float
    pose: np.ndarray
    time: float = 0.0
    reach: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lift: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @classmethod
    def over(cls, vehicle: Vehicle, dt: float, pose: np.ndarray) -> PadFuture:
        """The hook for pads under `vehicle`, its contact spheres measured from its gear point."""
        offset = vehicle.sphere_pos - vehicle.gear_point
        return cls(
            dt=dt, pose=pose, reach=np.hypot(offset[:, 0], offset[:, 1]), lift=offset[:, 2] - vehicle.sphere_radius
        )


@register
class Oracle(Strategy):
    """Upper bound with knowledge of the pad's future: every replan_s it picks the lowest-tilt reachable touchdown
    instant (plan_touchdown) and tracks that hold-then-dive path with feed-forward plus height feedback, the
    feed-forward taken response_tau_s ahead to cancel the vertical loop's lag. Once the dive has begun the plan is
    kept (committed)."""

    name = "oracle"

    def __init__(self, config: RootConfig, n: int, shared: Any = None) -> None:
        super().__init__(config, n)
        if not isinstance(shared, PadFuture):
            raise TypeError("the oracle needs the protocol's PadFuture hook (PadFuture in this module)")
        self.future = shared
        self.cfg = config.eval.oracle
        self.dt = config.control_dt
        self.stride = max(1, round(self.dt / shared.dt))
        self.plan = np.full((n, 4), np.nan)
        """Per row: target time, target height, hold height (world), dive start time; NaN without a plan."""
        self.next_plan = np.zeros(n)
        self.wait = np.full(n, self._wait_floor())
        """Per row: the height (m) at which a short-sighted oracle waits, raised to clear the roughest pad in view."""

    def engage(self, rows: np.ndarray) -> None:
        """Drop the rows' plans so that they plan at once."""
        self.plan[rows] = np.nan
        self.next_plan[rows] = -np.inf

    def keep(self, mask: np.ndarray) -> None:
        """Drop the rows where mask is False, with their pad motion and plans."""
        super().keep(mask)
        self.future.pose = self.future.pose[mask]
        self.plan = self.plan[mask]
        self.next_plan = self.next_plan[mask]
        self.wait = self.wait[mask]

    def _series(self, row: int, now: float, steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Future tilt and heave [steps + 1] of a row's pad at the control rate from now."""
        pose = self.future.pose[row]
        k0 = round(now / self.future.dt)
        idx = np.minimum(k0 + self.stride * np.arange(steps + 1), pose.shape[0] - 1)
        return np.hypot(pose[idx, 1], pose[idx, 2]), pose[idx, 0]

    def _horizon(self, now: float) -> int:
        """Candidate steps ahead: horizon_s, but never past the episode's time limit or the known motion."""
        end = min(
            now + self.cfg.horizon_s, self.config.eval.time_limit_s, (self.future.pose.shape[1] - 1) * self.future.dt
        )
        return max(int((end - now) / self.dt + 1e-9), 0)

    def _sees_end(self, now: float) -> bool:
        """Whether the horizon reaches the episode's end (the time limit or the end of the known motion)."""
        end = min(self.config.eval.time_limit_s, (self.future.pose.shape[1] - 1) * self.future.dt)
        return now + self.cfg.horizon_s >= end

    def _wait_floor(self) -> float:
        """wait_height, or lower where a dive from it would not fit the horizon: at most three quarters of the
        deepest dive that does (the last quarter of the view then holds the candidates)."""
        c = self.cfg
        return min(c.wait_height, 0.75 * c.dive_speed * max(c.horizon_s - c.response_tau_s, 0.0))

    def _heave_rate(self, pose: np.ndarray, t: float) -> np.ndarray:
        """The pads' heave rates (m/s) at time t, from their known motion pose [m, T + 1, 3]."""
        last = pose.shape[1] - 1
        k = min(round(t / self.future.dt), last - 1)
        return (pose[:, k + 1, 0] - pose[:, k, 0]) / self.future.dt

    def _calm_bound(self, now: float) -> float:
        """The worst score a short-sighted plan may take: calm_tilt at the start, rising linearly to the success
        threshold at the time limit (the less time is left, the less likely a calmer instant still comes)."""
        e = self.config.eval
        return self.cfg.calm_tilt + (e.success_threshold - self.cfg.calm_tilt) * min(now / e.time_limit_s, 1.0)

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """Track each row's hold-then-dive plan, re-planning until the dive is committed.

        Seeing the episode's end, the best reachable instant is the best there is: re-plan every replan_s and keep
        the plan once its dive begins, holding altitude without one. With a shorter horizon a calmer instant may lie
        beyond it, so wait low (wait_height above the heaving pad, higher where a rough pad in view would reach the
        vehicle), look again every control tick, and take a plan (kept at once) only when the best instant in view
        is calm enough (_calm_bound).
        """
        c, now, limit = self.cfg, self.future.time, self.config.env.action_clip
        sees_end = self._sees_end(now)
        pose = self.future.pose[rows]
        z = pose[:, min(round(now / self.future.dt), pose.shape[1] - 1), 0] + obs[:, 0]
        target_time, _, _, dive_start = self.plan[rows].T
        committed = (now + c.response_tau_s >= dive_start) & (now <= target_time + c.slack_s + c.response_tau_s)
        for j in np.flatnonzero(~committed & (now >= self.next_plan[rows])):
            row = rows[j]
            tilt, heave = self._series(row, now, self._horizon(now))
            plan = plan_touchdown(
                tilt,
                heave,
                self.dt,
                float(obs[j, 0]),
                c.dive_speed,
                c.response_tau_s,
                round(c.slack_s / self.dt),
                c.tie_tol,
            )
            if sees_end:
                self.next_plan[row] = now + c.replan_s
                found = (now + plan.index * self.dt, plan.target_height, z[j], now + plan.dive_start)
                self.plan[row] = found if plan.index > 0 else np.nan
            else:
                calm = plan.index > 0 and plan.score <= self._calm_bound(now)
                clear = clearance_height(float(tilt.max()), self.future.reach, self.future.lift)
                self.wait[row] = max(self._wait_floor(), clear + c.wait_clearance)
                self.plan[row] = (now + plan.index * self.dt, plan.target_height, z[j], now) if calm else np.nan
        target_time, target_height, hold, _ = self.plan[rows].T
        height, _ = dive_reference(now, target_time, target_height, hold, c.dive_speed)
        _, speed = dive_reference(now + c.response_tau_s, target_time, target_height, hold, c.dive_speed)
        wait = (
            0.0
            if sees_end
            else self._heave_rate(pose, now + c.response_tau_s) + c.track_gain * (self.wait[rows] - obs[:, 0])
        )
        out = np.where(np.isnan(target_time), wait, speed + c.track_gain * (height - z))
        return np.clip(out, -limit, limit)


def add_oracle_fraction(cells: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Give every summary cell 'of_oracle': its success rate as a fraction of the oracle's in the same (vehicle,
    wave) cell, i.e. how close to the limit of this interface the strategy is (None without an oracle cell or when
    the oracle never succeeded there)."""
    oracle = {(c["vehicle"], c["wave"]): c["success_rate"] for c in cells if c["strategy"] == "oracle"}
    for cell in cells:
        rate = oracle.get((cell["vehicle"], cell["wave"]))
        cell["of_oracle"] = cell["success_rate"] / rate if rate else None
    return cells
