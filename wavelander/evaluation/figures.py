"""The evaluation's figures: stacked theta_td bins, theta_td CDFs per cell, and the policy-behaviour traces.

Drawn on matplotlib Figure objects (no pyplot, no global backend switch): pyplot's state is not thread-safe, and
figures are drawn while evaluation threads run."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from wavelander.evaluation.metrics import BIN_LABELS
from wavelander.evaluation.strategies import DISPLAY_NAMES

BIN_COLOURS = ("#2a9d8f", "#8ecae6", "#f4a261", "#e76f51", "#9e9e9e")


def label(strategy: str, vehicle: str) -> str:
    """'WaveLander CF2'-style label of a (strategy, vehicle) pair."""
    return f"{DISPLAY_NAMES.get(strategy, strategy)} {vehicle.upper()}"


PANEL_COLUMNS = 4
"""Waves per row of small multiples: a grid of many waves wraps instead of growing one row wider and wider."""


def _panels(count: int, width: float, height: float) -> tuple[Figure, list[Any]]:
    """A figure of `count` panels, PANEL_COLUMNS to a row, each width x height inches; unused panels hidden."""
    columns = min(count, PANEL_COLUMNS)
    rows = -(-count // columns)
    figure = Figure(figsize=(width * columns, height * rows))
    axes = list(figure.subplots(rows, columns, squeeze=False, sharey=True).flat)
    for axis in axes[count:]:
        axis.set_visible(False)
    return figure, axes[:count]


def stacked_bins(cells: Sequence[Mapping[str, Any]], waves: Sequence[str], path: Path) -> None:
    """Paper's stacked-bar figure as small multiples: one panel per (vehicle, wave), one bar per strategy in
    each, stacked by theta_td bin (%), so that a grid of many strategies and waves stays readable at a glance."""
    vehicles = sorted({c["vehicle"] for c in cells})
    strategies = sorted({c["strategy"] for c in cells}, key=lambda s: (s != "constant", s))
    keys = [(v, w) for v in vehicles for w in waves]
    figure, axes = _panels(len(keys), max(1.0 + 0.45 * len(strategies), 2.0), 2.8)  # 2 in: room for the legend
    for index, (axis, (vehicle, wave)) in enumerate(zip(axes, keys, strict=True)):
        for x, strategy in enumerate(strategies):
            cell = next(
                (c for c in cells if (c["strategy"], c["vehicle"], c["wave"]) == (strategy, vehicle, wave)), None
            )
            if cell is None:
                continue
            bottom = 0.0
            for b, name in enumerate(BIN_LABELS):
                share = 100.0 * cell["bins"][name] / max(cell["episodes"], 1)
                axis.bar(
                    x,
                    share,
                    bottom=bottom,
                    color=BIN_COLOURS[b],
                    edgecolor="black",
                    linewidth=0.3,
                    label=(name if name == "no landing" else f"theta_td {name}") if (index, x) == (0, 0) else None,
                )
                bottom += share
        axis.set_xticks(range(len(strategies)), [DISPLAY_NAMES.get(s, s) for s in strategies], rotation=40,
                        ha="right", fontsize=7)  # fmt: skip
        axis.set_title(f"{vehicle.upper()} {wave}", fontsize=9)
        axis.set_ylim(0, 100)
        axis.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("episodes per theta_td bin (%)")
    figure.legend(fontsize=7, ncol=len(BIN_LABELS), loc="lower center")
    figure.tight_layout(rect=(0, 0.06, 1, 1))
    figure.savefig(path, dpi=110)


def cdf(rows: Sequence[Mapping[str, Any]], waves: Sequence[str], threshold: float, path: Path) -> None:
    """theta_td CDF per wave, one curve per (strategy, vehicle); no-landing episodes never enter (the curve
    tops out at the landed fraction)."""
    figure, axes = _panels(len(waves), 4.2, 3.6)
    pairs = sorted({(r["strategy"], r["vehicle"]) for r in rows})
    for axis, wave in zip(axes, waves, strict=True):
        for strategy, vehicle in pairs:
            cell = [r for r in rows if (r["strategy"], r["vehicle"], r["wave"]) == (strategy, vehicle, wave)]
            if not cell:
                continue
            theta = np.sort([r["theta_td"] for r in cell if r["landed"]])
            y = np.arange(1, theta.size + 1) / len(cell)
            axis.step(
                np.concatenate([[0.0], theta]),
                np.concatenate([[0.0], y]),
                where="post",
                linestyle="--" if strategy == "constant" else "-",
                label=label(strategy, vehicle),
            )
        axis.axvline(
            threshold, color="grey", linewidth=0.8, linestyle=":", label=f"success threshold {threshold:g} rad"
        )
        axis.set_title(f"max roll/pitch {wave}")
        axis.set_xlabel("theta_td (rad)")
        axis.set_xlim(0, max([0.6, *(1.02 * r["theta_td"] for r in rows if r["landed"])]))
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("fraction of episodes")
    axes[-1].legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def policy_behaviour(traces: Sequence[Any], threshold: float, path: Path) -> None:
    """Paper's policy-behaviour figure: h and v_ref over time per traced episode, safe-tilt intervals shaded."""
    figure = Figure(figsize=(8, 2.3 * len(traces)))
    axes = figure.subplots(len(traces), 1, squeeze=False, sharex=True)
    for axis, trace in zip(axes[:, 0], traces, strict=True):
        c = {k: np.asarray(v) for k, v in trace.columns.items()}
        safe = c["tilt"] <= threshold
        axis.fill_between(
            c["t"],
            0,
            1,
            where=safe,
            transform=axis.get_xaxis_transform(),
            color="#2a9d8f",
            alpha=0.15,
            step="post",
            linewidth=0,
            label="tilt <= theta_ok",
        )
        axis.plot(c["t"], c["h"], color="black", label="h (m)")
        axis.plot(c["t"], c["v_ref"], color="#e76f51", label="v_ref (m/s)")
        axis.axhline(0.0, color="grey", linewidth=0.6)
        s = trace.spec
        axis.set_title(f"{label(s.strategy, s.vehicle)}, {s.wave}, seed {s.seed}", fontsize=8)
        axis.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    figure.tight_layout()
    figure.savefig(path, dpi=150)


def tilt_sweep(cells: Sequence[Mapping[str, Any]], bounds: Mapping[str, float], path: Path) -> None:
    """Success against the wave's per-axis tilt bound (deg), one panel per vehicle, one curve per strategy with its
    Wilson 95 % band: how each strategy degrades as the sea gets up."""
    vehicles = sorted({c["vehicle"] for c in cells})
    strategies = sorted({c["strategy"] for c in cells}, key=lambda s: (s != "constant", s))
    figure, axes = _panels(len(vehicles), 4.2, 3.2)
    for axis, vehicle in zip(axes, vehicles, strict=True):
        for strategy in strategies:
            mine = sorted(
                (bounds[c["wave"]], c)
                for c in cells
                if (c["vehicle"], c["strategy"]) == (vehicle, strategy) and c["wave"] in bounds
            )
            if not mine:
                continue
            x = np.array([b for b, _ in mine])
            rate = np.array([100 * c["success_rate"] for _, c in mine])
            low, high = (np.array([100 * c["success_ci95"][k] for _, c in mine]) for k in (0, 1))
            (line,) = axis.plot(x, rate, marker="o", markersize=3, label=DISPLAY_NAMES.get(strategy, strategy))
            axis.fill_between(x, low, high, color=line.get_color(), alpha=0.15, linewidth=0)
        axis.set_title(vehicle.upper(), fontsize=9)
        axis.set_xlabel("per-axis roll/pitch bound (deg)")
        axis.set_ylim(0, 100)
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("success, theta_td <= threshold (%)")
    axes[0].legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
