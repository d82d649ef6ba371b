"""Stronger vertical baselines than constant descent (issue 7): wait-for-calm, predictive timing, and the oracle.

- `wait_calm`: threshold switching on the observed tilt and tilt rate (what the paper's reward avoids).
- `predictive`: the model-based line of work (predict the quiet window, commit to it) with the observation alone:
  an autoregressive least-squares fit of the tilt^2 history (tilt^2 = roll^2 + pitch^2 of multisines is itself a
  multisine, at the sums and differences of the pad's frequencies, and a multisine obeys a linear recurrence),
  extrapolated to find the next calm window; the final descent is timed to arrive inside it.
- `oracle`: not deployable; it reads the pad's future motion (PadFuture) and plans the reachable touchdown instant
  with the lowest tilt for a hold-then-dive path under the same +-command limit, re-planning until the dive starts.
  It bounds what a vertical strategy on this interface can achieve (and measures how close the others come).

The predictor and the planner are pure functions of arrays; the strategy classes only keep per-row state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wavelander.config import RootConfig
from wavelander.config.baselines import PredictiveConfig, WaitCalmConfig
from wavelander.evaluation.strategies import Strategy, register


def wait_calm_command(obs: np.ndarray, cfg: WaitCalmConfig, limit: float) -> np.ndarray:
    """v_ref_z [m] from observations [m, 4]: descend while calm or high, hold (or climb) near a tilted pad."""
    h, tilt, rate = obs[:, 0], obs[:, 2], obs[:, 3]
    calm = (tilt <= cfg.tilt_max) & (np.abs(rate) <= cfg.tilt_rate_max)
    v = np.where(calm | (h > cfg.hold_height), -cfg.descent_speed, 0.0)
    v = np.where(~calm & (h < cfg.climb_height), cfg.climb_speed, v)
    return np.clip(v, -limit, limit)


@register
class WaitCalm(Strategy):
    """Threshold switching: descend while tilt and tilt rate are under thresholds, hold or climb otherwise."""

    name = "wait_calm"

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        return wait_calm_command(obs, self.config.eval.wait_calm, self.config.env.action_clip)


def fit_autoregression(y: np.ndarray, order: int) -> np.ndarray:
    """Forward-backward least-squares AR(order) coefficients with an intercept, [order + 1], of samples y [N].

    A sum of M sinusoids plus a constant obeys an exact linear recurrence of order 2M (plus the intercept), so the
    fit extrapolates a multisine from its own history; fitting forwards and backwards halves the variance
    (the modified covariance method).
    """
    lags = np.lib.stride_tricks.sliding_window_view(y, order + 1)
    ones = np.ones((len(lags), 1))
    forward = np.concatenate([lags[:, -2::-1], ones], axis=1)
    backward = np.concatenate([lags[:, 1:], ones], axis=1)
    design = np.concatenate([forward, backward])
    target = np.concatenate([lags[:, -1], lags[:, 0]])
    return np.linalg.lstsq(design, target, rcond=None)[0]


def extrapolate(y: np.ndarray, coef: np.ndarray, steps: int) -> np.ndarray:
    """The next `steps` samples [steps] of y under the AR recurrence coef (fit_autoregression's layout)."""
    order = len(coef) - 1
    series = np.concatenate([y[-order:], np.empty(steps)])
    for k in range(steps):
        series[order + k] = series[k : order + k][::-1] @ coef[:order] + coef[order]
    return series[order:]


def predict_tilt(history: np.ndarray, dt: float, cfg: PredictiveConfig) -> np.ndarray:
    """Predicted tilt [H] at dt, 2 dt, ..., horizon_s after the last sample of the tilt history [N] (spacing dt).

    tilt^2 = roll^2 + pitch^2 is a multisine when roll and pitch are (at the sums and differences of their
    frequencies), so the AR model is fitted to tilt^2, subsampled every `decimate` samples (ending at the newest)
    to keep the recurrence well conditioned (its order capped at a third of the samples, so that a short history
    still gives an over-determined fit); the prediction is interpolated back to dt and square-rooted.
    """
    coarse = (history[::-1][:: cfg.decimate][::-1]) ** 2
    step = cfg.decimate * dt
    steps = int(np.ceil(cfg.horizon_s / step))
    ahead = extrapolate(coarse, fit_autoregression(coarse, min(cfg.ar_order, len(coarse) // 3)), steps)
    t = dt * np.arange(1, round(cfg.horizon_s / dt) + 1)
    return np.sqrt(np.maximum(np.interp(t, step * np.arange(steps + 1), np.r_[coarse[-1], ahead]), 0.0))


def first_calm_window(
    tilt: np.ndarray, dt: float, calm_tilt: float, min_window_s: float, earliest_s: float = 0.0
) -> tuple[float, float] | None:
    """(start, end) in seconds from now of the first run of samples tilt[j] (at (j + 1) dt) <= calm_tilt lasting at
    least min_window_s and ending after earliest_s (its start clipped to earliest_s); None if there is none."""
    calm = np.concatenate([[False], tilt <= calm_tilt, [False]])
    edges = np.flatnonzero(np.diff(calm.astype(int)))
    for first, stop in zip(edges[::2], edges[1::2], strict=True):
        start, end = (first + 1) * dt, stop * dt
        start = max(start, earliest_s)
        if end - start >= min_window_s - 1e-9:
            return start, end
    return None


def descent_time(h: float, speed: float, tau: float) -> float:
    """Time (s) to descend h metres from rest at a commanded speed through a first-order lag tau."""
    return h / speed + tau


@register
class Predictive(Strategy):
    """Model-based timing from the observed tilt only: hold at an approach height, predict the next calm window,
    start the committed final descent so as to arrive inside it."""

    name = "predictive"

    def __init__(self, config: RootConfig, n: int, shared: Any = None) -> None:
        super().__init__(config, n)
        self.cfg = config.eval.predictive
        self.dt = config.control_dt
        self.keep_samples = round(self.cfg.history_s / self.dt)
        self.history = np.zeros((n, self.keep_samples))
        self.count = np.zeros(n, dtype=int)
        self.next_plan = np.zeros(n, dtype=int)
        self.go_at = np.full(n, -1, dtype=int)
        self.committed = np.zeros(n, dtype=bool)

    def engage(self, rows: np.ndarray) -> None:
        self.history[rows] = 0.0
        self.count[rows] = 0
        self.next_plan[rows] = round(self.cfg.min_history_s / self.dt)
        self.go_at[rows] = -1
        self.committed[rows] = False

    def keep(self, mask: np.ndarray) -> None:
        super().keep(mask)
        for name in ("history", "count", "next_plan", "go_at", "committed"):
            setattr(self, name, getattr(self, name)[mask])

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        c = self.cfg
        self.history[rows] = np.roll(self.history[rows], -1, axis=1)
        self.history[rows, -1] = obs[:, 2]
        self.count[rows] += 1
        for j, row in enumerate(rows):
            if self.committed[row] or self.count[row] < self.next_plan[row]:
                continue
            self.next_plan[row] = self.count[row] + max(1, round(c.replan_s / self.dt))
            samples = self.history[row, -min(self.count[row], self.keep_samples) :]
            lead = descent_time(max(obs[j, 0], 0.0), c.final_speed, c.response_tau_s)
            window = first_calm_window(predict_tilt(samples, self.dt, c), self.dt, c.calm_tilt, c.min_window_s, lead)
            if window is not None:  # otherwise the last plan stands: a prediction that flickers must not stall it
                arrive = window[0] + min(0.5 * (window[1] - window[0]), 0.5)
                self.go_at[row] = self.count[row] + round((arrive - lead) / self.dt)
        self.committed[rows] |= (self.go_at[rows] >= 0) & (self.count[rows] >= self.go_at[rows])
        hold = np.clip(2.0 * (c.approach_height - obs[:, 0]), -c.approach_speed, c.approach_speed)
        v = np.where(self.committed[rows], -c.final_speed, hold)
        limit = self.config.env.action_clip
        return np.clip(v, -limit, limit)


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


@dataclass
class PadFuture:
    """The oracle's hook into the protocol: its rows' pad motion and the current time.

    pose [n, T + 1, 3] (heave, roll, pitch at wave dt), rows in the oracle strategy's own row order; the protocol
    builds one per episode batch and sets `time` to the simulation time of each control tick before commanding.
    """

    dt: float
    pose: np.ndarray
    time: float = 0.0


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
            raise TypeError("the oracle needs the protocol's PadFuture hook (see wavelander.evaluation.baselines)")
        self.future = shared
        self.cfg = config.eval.oracle
        self.dt = config.control_dt
        self.stride = max(1, round(self.dt / shared.dt))
        self.plan = np.full((n, 4), np.nan)
        """Per row: target time, target height, hold height (world), dive start time; NaN without a plan."""
        self.next_plan = np.zeros(n)

    def engage(self, rows: np.ndarray) -> None:
        self.plan[rows] = np.nan
        self.next_plan[rows] = -np.inf

    def keep(self, mask: np.ndarray) -> None:
        super().keep(mask)
        self.future.pose = self.future.pose[mask]
        self.plan = self.plan[mask]
        self.next_plan = self.next_plan[mask]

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

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        c, now, limit = self.cfg, self.future.time, self.config.env.action_clip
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
            self.next_plan[row] = now + c.replan_s
            found = (now + plan.index * self.dt, plan.target_height, z[j], now + plan.dive_start)
            self.plan[row] = found if plan.index > 0 else np.nan
        target_time, target_height, hold, _ = self.plan[rows].T
        height, _ = dive_reference(now, target_time, target_height, hold, c.dive_speed)
        _, speed = dive_reference(now + c.response_tau_s, target_time, target_height, hold, c.dive_speed)
        out = np.where(np.isnan(target_time), 0.0, speed + c.track_gain * (height - z))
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
