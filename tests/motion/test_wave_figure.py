"""`waves.png`: the calm band on the tilt panel is named in a legend of its own."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from wavelander.motion.multisine import WaveTrajectory
from wavelander.motion.statistics import plot_trajectories


def test_the_tilt_panel_labels_its_calm_band(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    drawn: list[Figure] = []
    monkeypatch.setattr(Figure, "savefig", lambda figure, *args, **kwargs: drawn.append(figure))
    pose = np.random.default_rng(0).normal(0.0, 0.1, (2, 51, 3))
    plot_trajectories(WaveTrajectory(0.02, pose, np.zeros_like(pose)), "40deg", str(tmp_path / "waves.png"), 0.1)
    tilt = drawn[0].axes[3]
    legend = tilt.get_legend()
    assert legend is not None and [t.get_text() for t in legend.get_texts()] == ["calm: tilt <= 5.7 deg (0.10 rad)"]
