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


def stacked_bins(cells: Sequence[Mapping[str, Any]], waves: Sequence[str], path: Path) -> None:
    """Paper's stacked-bar figure: per wave, one bar per (strategy, vehicle), stacked by theta_td bin (%)."""
    pairs = sorted({(c["strategy"], c["vehicle"]) for c in cells}, key=lambda p: (p[0] != "constant", p))
    figure = Figure(figsize=(max(6.0, 0.55 * len(pairs) * len(waves) + 2), 4.2))
    axis = figure.add_subplot()
    ticks, names = [], []
    for w, wave in enumerate(waves):
        for p, (strategy, vehicle) in enumerate(pairs):
            cell = next(
                (c for c in cells if (c["strategy"], c["vehicle"], c["wave"]) == (strategy, vehicle, wave)), None
            )
            if cell is None:
                continue
            x = w * (len(pairs) + 1) + p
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
                    label=(name if name == "no landing" else f"theta_td {name}") if (w, p) == (0, 0) else None,
                )
                bottom += share
            ticks.append(x)
            names.append(f"{label(strategy, vehicle)}\n{wave}")
    axis.set_xticks(ticks, names, rotation=35, ha="right", fontsize=7)
    axis.set_ylabel("touchdown attitude distribution (%)")
    axis.set_ylim(0, 100)
    axis.grid(axis="y", alpha=0.3)
    axis.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.35))
    figure.tight_layout()
    figure.savefig(path, dpi=150)


def cdf(rows: Sequence[Mapping[str, Any]], waves: Sequence[str], threshold: float, path: Path) -> None:
    """theta_td CDF per wave, one curve per (strategy, vehicle); no-landing episodes never enter (the curve
    tops out at the landed fraction)."""
    figure = Figure(figsize=(4.2 * len(waves), 3.6))
    axes = figure.subplots(1, len(waves), squeeze=False, sharey=True)
    pairs = sorted({(r["strategy"], r["vehicle"]) for r in rows})
    for axis, wave in zip(axes[0], waves, strict=True):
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
        axis.axvline(threshold, color="grey", linewidth=0.8)
        axis.set_title(f"max roll/pitch {wave}")
        axis.set_xlabel("theta_td (rad)")
        axis.set_xlim(0, max([0.6, *(1.02 * r["theta_td"] for r in rows if r["landed"])]))
        axis.grid(alpha=0.3)
    axes[0][0].set_ylabel("fraction of episodes")
    axes[0][-1].legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=150)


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
