"""The paper's Table II and the comparison with it (stage `reproduce`: wavelander.stages.reproduce).

It runs the evaluation stage's grid (both vehicles x 30/40/60 deg x WaveLander and constant descent x paired
seeds) inside its own run context, then writes reproduction.md: measured success with Wilson intervals next to
the paper's numbers, each method's margin over constant descent next to the paper's margin, and the paired test.
With --extended it runs the extended grid, the oracle alone at each of FORESIGHT_HORIZONS on the paper's bounds
(subfolders oracle_horizon_<H>s/), each rule that ships per-vehicle tuned parameters flown with them (subfolders
<rule>_tuned_<vehicle>/), the grid again under each of EXTENDED_DISTURBANCES (subfolders disturbance_<name>/), the
paper's bounds on the realistic vehicles (vehicles_realistic/, with the tuned rules of their base vehicle) and
under each of MOVING_DECKS (deck_<name>/), and writes one extended.md with a table per run.
"""

from __future__ import annotations

from typing import Any

from wavelander.runtime.terminal import markdown_table

PAPER_TABLE: dict[tuple[str, str], dict[str, float]] = {
    ("constant", "cf2"): {"30deg": 0.33, "40deg": 0.14, "60deg": 0.08},
    ("constant", "x2"): {"30deg": 0.27, "40deg": 0.21, "60deg": 0.05},
    ("wavelander", "cf2"): {"30deg": 0.66, "40deg": 0.60, "60deg": 0.39},
    ("wavelander", "x2"): {"30deg": 0.76, "40deg": 0.54, "60deg": 0.30},
}
"""The paper's Table II: success (theta_td <= 0.10 rad) per (method, vehicle) and bound."""
EXTENDED_DISTURBANCES = ("mass_light", "mass_heavy")
"""Disturbance presets (conf/disturbance/) that `reproduce --extended` runs the grid under, after the undisturbed
run: a vehicle 0.6x and 1.45x its nominal mass."""
FORESIGHT_HORIZONS = (0.5, 1.0, 2.0, 4.0)
"""Oracle horizons (eval.oracle.horizon_s, s) that `reproduce --extended` runs beside the full-horizon oracle: the
ceiling of a perfect predictor of that horizon, the pad's noise to come included (issue 27)."""
PAPER_WAVES = ("30deg", "40deg", "60deg")
"""The paper's bounds: the grid's waves (those of them in it) on which the foresight horizons, the realistic
vehicles and the moving decks run."""
REALISTIC_VEHICLES = {"cf2": "cf2_realistic", "x2": "x2_realistic"}
"""The realistic variant (conf/vehicle/) of each paper vehicle that `reproduce --extended` flies beside it (rotor
lag, a thin thrust margin), into the subfolder vehicles_realistic/."""
MOVING_DECKS = ("drift_0.2", "usv_1ms", "ship_3ms")
"""Moving-deck disturbance presets that `reproduce --extended` runs the paper's bounds under (subfolders
deck_<name>/): the authors' 0.2 m/s per-axis drift, a USV at 1 m/s and a ship at 3 m/s, each with the still deck's
success beside it."""


def _cell(cells: list[dict[str, Any]], strategy: str, vehicle: str, wave: str) -> dict[str, Any] | None:
    return next((c for c in cells if (c["strategy"], c["vehicle"], c["wave"]) == (strategy, vehicle, wave)), None)


def comparison(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per (vehicle, wave): measured and paper success of both methods, margins, the paired p-value."""
    rows = []
    for vehicle in summary["vehicles"]:
        for wave in summary["waves"]:
            ours, base = (
                _cell(summary["cells"], "wavelander", vehicle, wave),
                _cell(summary["cells"], "constant", vehicle, wave),
            )
            if ours is None or base is None:
                continue
            paper_ours = PAPER_TABLE.get(("wavelander", vehicle), {}).get(wave)
            paper_base = PAPER_TABLE.get(("constant", vehicle), {}).get(wave)
            margin = ours["success_rate"] - base["success_rate"]
            paper_margin = None if paper_ours is None or paper_base is None else paper_ours - paper_base
            test = ours.get("mcnemar_vs_constant", {})
            rows.append(
                {
                    "vehicle": vehicle,
                    "wave": wave,
                    "wavelander": ours["success_rate"],
                    "wavelander_ci95": ours["success_ci95"],
                    "wavelander_upright": ours.get("upright_rate"),
                    "constant": base["success_rate"],
                    "constant_ci95": base["success_ci95"],
                    "paper_wavelander": paper_ours,
                    "paper_constant": paper_base,
                    "margin": margin,
                    "paper_margin": paper_margin,
                    "mcnemar_p": test.get("p_value"),
                    "beats_constant": margin > 0 and test.get("p_value", 1.0) < 0.05,
                    "margin_at_least_papers": paper_margin is not None and margin >= paper_margin,
                }
            )
    return rows


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.0f}%"


def reproduction_markdown(rows: list[dict[str, Any]], summary: dict[str, Any], policy: str) -> str:
    """The measured table against the paper's, with what each column means."""
    lines = [
        f"# Reproduction of the paper's Table II ({summary['seeds']} paired seeds per cell)",
        "",
        f"Policy: `{policy}`. Success: first gear-pad contact with theta_td <= {summary['success_threshold']:.2f} rad. "
        "Brackets: Wilson 95 % interval. Margin: WaveLander minus constant descent on the same seeds. "
        "p: exact paired McNemar test against constant descent. Upright: successes that neither tipped over nor "
        "bounced in the second after first contact (not part of the paper's metric).",
        "",
        "| vehicle | bound | constant (ours) | constant (paper) | WaveLander (ours) | WaveLander (paper) "
        "| margin (ours) | margin (paper) | p | WaveLander upright (ours) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        paper_margin = "-" if r["paper_margin"] is None else f"{100 * r['paper_margin']:+.0f} pts"
        p_value = "-" if r["mcnemar_p"] is None else f"{r['mcnemar_p']:.2g}"
        constant = f"{_pct(r['constant'])} [{_pct(r['constant_ci95'][0])}, {_pct(r['constant_ci95'][1])}]"
        ours = f"{_pct(r['wavelander'])} [{_pct(r['wavelander_ci95'][0])}, {_pct(r['wavelander_ci95'][1])}]"
        lines.append(
            f"| {r['vehicle'].upper()} | {r['wave']} | {constant} | {_pct(r['paper_constant'])} | {ours} "
            f"| {_pct(r['paper_wavelander'])} | {100 * r['margin']:+.0f} pts | {paper_margin} | {p_value} "
            f"| {_pct(r['wavelander_upright'])} |"
        )
    beats = sum(r["beats_constant"] for r in rows)
    at_least = sum(r["margin_at_least_papers"] for r in rows)
    lines += [
        "",
        f"WaveLander beats constant descent with p < 0.05 in {beats} of {len(rows)} cells; its margin is at least "
        f"the paper's in {at_least} of {len(rows)}. Grid: {summary['episodes']} episodes in {summary['wall_s']:.1f} s.",
    ]
    return "\n".join(lines) + "\n"


def extended_markdown(summary: dict[str, Any], title: str = "# Extended comparison") -> str:
    """Every strategy per (vehicle, wave): success with interval, fraction of the oracle, paired p vs constant."""
    strategies = [s for s in summary["strategies"] if s != "oracle"] + ["oracle"] * ("oracle" in summary["strategies"])
    lines = [
        f"{title} ({summary['seeds']} paired seeds per cell)",
        "",
        "Each entry: success [Wilson 95 % interval], fraction of the oracle's success in the same cell, the "
        "exact paired McNemar p against constant descent, smoothness: the mean |change of v_ref| per control "
        "step in m/s, and up: landed upright (a success that neither tipped over nor bounced in the second after "
        "first contact). The oracle knows the pad's future: an upper bound.",
        "",
    ]
    body = []
    for vehicle in summary["vehicles"]:
        for wave in summary["waves"]:
            entries = []
            for strategy in strategies:
                cell = _cell(summary["cells"], strategy, vehicle, wave)
                if cell is None:
                    entries.append("-")
                    continue
                low, high = cell["success_ci95"]
                text = f"{_pct(cell['success_rate'])} [{_pct(low)}, {_pct(high)}]"
                if cell.get("of_oracle") is not None and strategy != "oracle":
                    text += f" {cell['of_oracle']:.2f}x"
                if "mcnemar_vs_constant" in cell:
                    text += f" p={cell['mcnemar_vs_constant']['p_value']:.2g}"
                if cell.get("mean_command_change") is not None:
                    text += f" dv={cell['mean_command_change']:.3f}"
                if cell.get("upright_rate") is not None:
                    text += f" up={_pct(cell['upright_rate'])}"
                entries.append(text)
            body.append([vehicle.upper(), wave, *entries])
    return "\n".join(lines) + "\n" + markdown_table(["vehicle", "wave", *strategies], body)


def foresight_markdown(summary: dict[str, Any], horizons: dict[float, dict[str, Any]]) -> str:
    """The value of foresight: per (vehicle, wave), the policy's success beside the oracle's at each horizon
    (summaries of oracle-only grids by horizon) and at the full horizon (from summary)."""
    waves = [w for w in summary["waves"] if w in PAPER_WAVES]
    lines = [
        f"## The value of foresight ({summary['seeds']} paired seeds per cell)",
        "",
        "Success of the oracle that knows the pad's future only H s ahead (eval.oracle.horizon_s=H): the ceiling "
        "of a perfect predictor of that horizon (it foresees the pad's noise too, which no wave model can), beside "
        "the policy's, which sees none.",
        "",
    ]
    body = []
    for vehicle in summary["vehicles"]:
        for wave in waves:
            policy = _cell(summary["cells"], "wavelander", vehicle, wave)
            full = _cell(summary["cells"], "oracle", vehicle, wave)
            short = [_cell(h["cells"], "oracle", vehicle, wave) for h in horizons.values()]
            entries = [_pct(c["success_rate"]) if c else "-" for c in (policy, *short, full)]
            body.append([vehicle.upper(), wave, *entries])
    header = ["vehicle", "wave", "WaveLander", *(f"oracle {h:g} s" for h in horizons), "oracle (full)"]
    return "\n".join(lines) + "\n" + markdown_table(header, body)


def tuned_markdown(
    summary: dict[str, Any], tuned: dict[tuple[str, str], dict[str, Any]], title: str = "## Against the tuned rules"
) -> str:
    """The policy against each rule tuned per vehicle (summaries of one-strategy grids by (strategy, vehicle)):
    per (vehicle, wave), the rule's success with its defaults (from summary) and tuned, and the policy's margin over
    the tuned rule with the exact paired McNemar p."""
    lines = [
        f"{title} ({summary['seeds']} paired seeds per cell)",
        "",
        "Each rule flown with the parameters `wavelander tune` found for that vehicle on tuning seeds of their own "
        "(conf/eval/<rule>/tuned_<vehicle>.yaml), beside its defaults; margin: the policy's success minus the tuned "
        "rule's, with the exact paired McNemar p on the same seeds.",
        "",
    ]
    body = []
    for (strategy, vehicle), found in tuned.items():
        for wave in summary["waves"]:
            cell = _cell(found["cells"], strategy, vehicle, wave)
            if cell is None:
                continue
            policy = _cell(summary["cells"], "wavelander", vehicle, wave)
            default = _cell(summary["cells"], strategy, vehicle, wave)
            test = cell.get("mcnemar_policy_vs_tuned")
            margin = "-"
            if policy is not None:
                margin = f"{100 * (policy['success_rate'] - cell['success_rate']):+.0f} pts"
                if test is not None:
                    margin += f" p={test['p_value']:.2g}"
            entries = [_pct(c["success_rate"]) if c else "-" for c in (policy, default, cell)]
            body.append([vehicle.upper(), wave, strategy, *entries, margin])
    header = ["vehicle", "wave", "rule", "WaveLander", "rule (defaults)", "rule (tuned)", "margin over tuned"]
    return "\n".join(lines) + "\n" + markdown_table(header, body)


def beside_markdown(
    title: str, note: str, reference: dict[str, Any], other: dict[str, Any], vehicles: dict[str, str], label: str
) -> str:
    """Per strategy, (reference vehicle, other vehicle) pair of `vehicles` and wave of `other`: success in the
    reference grid beside the other grid's, and the change in points."""
    lines = [f"{title} ({other['seeds']} paired seeds per cell)", "", note, ""]
    body = []
    for strategy in other["strategies"]:
        for base, variant in vehicles.items():
            for wave in other["waves"]:
                theirs = _cell(other["cells"], strategy, variant, wave)
                ours = _cell(reference["cells"], strategy, base, wave)
                if theirs is None:
                    continue
                change = "-" if ours is None else f"{100 * (theirs['success_rate'] - ours['success_rate']):+.0f} pts"
                low, high = theirs["success_ci95"]
                text = f"{_pct(theirs['success_rate'])} [{_pct(low)}, {_pct(high)}]"
                body.append(
                    [strategy, variant.upper(), wave, _pct(ours["success_rate"]) if ours else "-", text, change]
                )
    header = ["strategy", "vehicle", "wave", "reference", label, "change"]
    return "\n".join(lines) + "\n" + markdown_table(header, body)
