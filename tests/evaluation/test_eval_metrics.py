"""Pure statistics of the evaluation."""

from __future__ import annotations

import math

import pytest

from wavelander.evaluation.metrics import (
    BIN_LABELS,
    mcnemar_exact,
    paired_test,
    summarise_cell,
    theta_bins,
    wilson_interval,
)


def test_wilson_interval_matches_known_values() -> None:
    assert wilson_interval(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson_interval(33, 100) == pytest.approx((0.2456, 0.4269), abs=1e-4)
    low, high = wilson_interval(100, 100)
    assert high == 1.0 and low == pytest.approx(0.9630, abs=1e-4)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_exact_mcnemar_is_the_two_sided_binomial_test() -> None:
    assert mcnemar_exact(0, 5) == pytest.approx(0.0625)
    assert mcnemar_exact(5, 0) == mcnemar_exact(0, 5)
    assert mcnemar_exact(3, 3) == 1.0
    assert mcnemar_exact(0, 0) == 1.0
    assert mcnemar_exact(2, 12) == pytest.approx(2 * sum(math.comb(14, k) for k in range(3)) / 2**14)


def test_scipy_gives_the_closed_form_numbers() -> None:
    z = 1.959963984540054
    for trials in (1, 7, 100, 1200):
        for successes in range(0, trials + 1, max(1, trials // 40)):
            p = successes / trials
            denominator = 1 + z * z / trials
            centre = (p + z * z / (2 * trials)) / denominator
            half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
            closed = (max(0.0, centre - half), min(1.0, centre + half))
            assert wilson_interval(successes, trials) == pytest.approx(closed, rel=1e-12, abs=1e-15)
    for n in range(1, 120):
        for b in range(n + 1):
            tail = sum(math.comb(n, k) for k in range(min(b, n - b) + 1)) / 2**n
            assert mcnemar_exact(b, n - b) == pytest.approx(min(1.0, 2 * tail), rel=1e-12)


def test_theta_bins_follow_the_papers_edges() -> None:
    theta = [0.05, 0.10, 0.12, 0.15, 0.2, 0.3, math.nan]
    landed = [True] * 6 + [False]
    assert theta_bins(theta, landed) == [2, 2, 1, 1, 1]
    assert len(BIN_LABELS) == 5


def _row(seed: int, success: bool, landed: bool = True, theta: float = 0.05) -> dict:
    return {
        "seed": seed,
        "success": success,
        "landed": landed,
        "theta_td": theta if landed else math.nan,
        "impact_speed": 0.3,
        "touchdown_normal_speed": 0.3 + 0.01 * seed,
        "touchdown_tangential_speed": 0.02,
        "lateral_offset": 0.01,
        "time_to_touchdown": 5.0 + seed,
        "max_pad_tilt": 0.4,
        "retreats": 1,
        "command_change": 0.01,
        "contact": "gear" if landed else "none",
    }


def test_cell_summary_and_paired_test() -> None:
    ours = [_row(0, True), _row(1, True), _row(2, False, theta=0.3), _row(3, False, landed=False)]
    theirs = [_row(0, False, theta=0.2), _row(1, True), _row(2, False, theta=0.2), _row(3, True)]
    cell = summarise_cell(ours)
    assert cell["success_rate"] == 0.5 and cell["landed"] == 3
    assert cell["bins"]["no landing"] == 1 and cell["bins"]["> 0.25"] == 1
    assert cell["success_ci95"] == pytest.approx(wilson_interval(2, 4))
    assert cell["time_to_land_median"] == 6.0 and cell["time_to_land_p90"] == pytest.approx(6.8)
    assert cell["median_touchdown_normal_speed"] == pytest.approx(0.31)
    assert cell["median_touchdown_tangential_speed"] == 0.02 and cell["median_lateral_offset"] == 0.01
    test = paired_test(ours, theirs)
    assert (test["pairs"], test["only_this"], test["only_reference"]) == (4, 1, 1)
    assert test["p_value"] == 1.0
