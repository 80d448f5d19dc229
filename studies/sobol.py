"""Sobol indices of the open quantities (``tailwalker study sensitivity --method sobol``).

Where Morris screening (studies/sensitivity.py) ranks the quantities by their elementary effects,
Sobol's variance decomposition says how much of an output's variance over the box of bounds each
quantity explains: S1 alone (its first-order index), ST with every interaction it takes part in (its
total index); ST - S1 is the share of its interactions, and 1 - sum(S1) the share no quantity
explains alone. SALib's Saltelli scheme on a scrambled Sobol' sequence: ``--samples`` N base points
(a power of 2), each with N's A and B matrices and one cross point per quantity, N (D + 2) robots
for D quantities (no second-order indices, which would double that). The sequence is a prefix
sequence: a larger N with the same seed keeps the first N's points, so a folder grows without
redoing anything. The estimators are Saltelli's first order and Jansen's total order (SALib's);
their 95 % confidence half-widths are SALib's bootstrap.

This module holds only what differs from Morris: the sample, the analysis, the table and the figure;
the study, its walks and claims and its resumable jobs are studies/sensitivity.py's, the outputs
and the tables' and figures' parts studies/sensitivity_outputs.py's.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from tailwalker.model.plotting import save

from .calibration import OpenQuantity
from .sensitivity_outputs import GROUP_COLOURS, Output, grid, group_legend, problem, quantity_table, short


def points_per_sample(quantities: Sequence[OpenQuantity]) -> int:
    """Robots per base point: A, B and one cross point per quantity."""
    return len(quantities) + 2


def sample(quantities: Sequence[OpenQuantity], n: int, seed: int) -> np.ndarray:
    """The Saltelli sample in unit coordinates, ``n`` (D + 2) points drawn from ``seed``; the first
    ``m`` (D + 2) of a sample of ``n`` > ``m`` are the sample of ``m``."""
    from SALib.sample import sobol

    return sobol.sample(problem(quantities), n, calc_second_order=False, scramble=True, seed=seed)


def analyse(quantities: Sequence[OpenQuantity], y: Sequence[float], seed: int) -> dict[str, np.ndarray]:
    """SALib's Sobol analysis of one output: S1, ST and their 95 % half-widths per quantity. An output
    that does not vary over the sample has no variance to share: every index is 0."""
    from SALib.analyze import sobol

    y = np.asarray(y, dtype=float)
    if np.ptp(y) == 0.0:
        zero = np.zeros(len(quantities))
        return {k: zero.copy() for k in ("S1", "S1_conf", "ST", "ST_conf")}
    r = sobol.analyze(problem(quantities), y, calc_second_order=False, num_resamples=1000, conf_level=0.95,
                      seed=seed)
    return {k: np.asarray(r[k], dtype=float) for k in ("S1", "S1_conf", "ST", "ST_conf")}


def ranking(quantities: Sequence[OpenQuantity], table: Mapping[str, Sequence[float]], outputs: Sequence[Output],
            seed: int) -> list[dict[str, Any]]:
    """sensitivity.csv's rows: per output, every quantity ranked by ST (largest first), with the
    output's standard deviation over the sample (the scale its variance shares apply to)."""
    rows = []
    for o in outputs:
        r = analyse(quantities, table[o.name], seed)
        sd = float(np.std(np.asarray(table[o.name], dtype=float)))
        for rank, i in enumerate(np.argsort(-r["ST"], kind="stable"), 1):
            q = quantities[i]
            rows.append({"output": o.name, "unit": o.unit, "rank": rank, "quantity": q.key, "low": q.low,
                         "high": q.high, "S1": float(r["S1"][i]), "S1_conf": float(r["S1_conf"][i]),
                         "ST": float(r["ST"][i]), "ST_conf": float(r["ST_conf"][i]), "output_sd": sd})
    return rows


def markdown(rows: Sequence[Mapping[str, Any]], quantities: Sequence[OpenQuantity], outputs: Sequence[Output]) -> str:
    """sensitivity.md's tables: one row per quantity, one column per output, S1 / ST (each output's
    three largest ST in bold); then per output its three largest ST with their 95 % half-widths, the
    sum of the S1 and the output's standard deviation over the sample."""
    lines = quantity_table(rows, quantities, outputs, lambda o: f"{o.name}: S1 / ST",
                           lambda r: f"{float(r['S1']):.2f} / {float(r['ST']):.2f}")
    lines += ["", "| output | first: ST +- 95 % (S1 +- 95 %) | second | third | sum of S1 | sd over the sample |",
              "| --- | --- | --- | --- | --- | --- |"]
    named = {q.key: short(q) for q in quantities}
    for o in outputs:
        mine = sorted((r for r in rows if r["output"] == o.name), key=lambda r: int(r["rank"]))
        cells = [f"{named[r['quantity']]} {float(r['ST']):.2f} +- {float(r['ST_conf']):.2f} "
                 f"({float(r['S1']):.2f} +- {float(r['S1_conf']):.2f})" for r in mine[:3]]
        total = sum(float(r["S1"]) for r in mine)
        sd = float(mine[0]["output_sd"])
        lines.append(f"| {o.name} [{o.unit}] | " + " | ".join(cells) + f" | {total:.2f} | {sd:.3g} {o.unit} |")
    return "\n".join(lines) + "\n"


def ranking_figure(rows: list[dict[str, Any]], outputs: Sequence[Output], quantities: Sequence[OpenQuantity],
                   info: Mapping[str, Any], path: Path) -> None:
    """The quantities ranked by ST (wide bar) with S1 beside it (narrow bar), each with its 95 %
    confidence whisker, one panel per output."""
    by_key = {q.key: q for q in quantities}
    fig, axes = grid(len(outputs), 4 if len(outputs) > 9 else 3, 4.3, 0.24 * len(quantities) + 1.3)
    for ax, o in zip(axes, outputs):
        mine = [r for r in rows if r["output"] == o.name]
        y = np.arange(len(mine))
        colours = [GROUP_COLOURS[by_key[r["quantity"]].group] for r in mine]
        ax.barh(y - 0.17, [r["ST"] for r in mine], height=0.42, xerr=[r["ST_conf"] for r in mine], color=colours,
                error_kw={"lw": 0.7, "capsize": 1.5})
        ax.barh(y + 0.2, [r["S1"] for r in mine], height=0.3, xerr=[r["S1_conf"] for r in mine], color=colours,
                alpha=0.45, hatch="///", edgecolor="0.3", lw=0.3, error_kw={"lw": 0.7, "capsize": 1.5})
        ax.set_yticks(y, [short(by_key[r["quantity"]]) for r in mine], fontsize=7.5)
        ax.invert_yaxis()
        ax.axvline(0, color="0.4", lw=0.6)
        top = max([1e-3] + [r["ST"] + r["ST_conf"] for r in mine] + [r["S1"] + r["S1_conf"] for r in mine])
        low = min(0.0, min(r["S1"] - r["S1_conf"] for r in mine))
        ax.set_xlim(max(-0.4, low), min(1.3, top * 1.05))  # a whisker past -0.4 or 1.3 says: not resolved
        ax.set_xlabel("share of the output's variance", fontsize=8)
        ax.set_title(o.label, fontsize=9)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(alpha=0.3, axis="x")
    fall = "; a walk that falls counts as 0 m/s and 0 m" if info["outputs"] != "claims" else ""
    fig.suptitle("which open quantity moves which number: Sobol indices, ranked by ST\n"
                 f"Saltelli sample in {info['engine']}: N {info['samples']} x {info['points_per_sample']} points "
                 f"= {info['points']} robots, seed {info['seed']}{fall}\n"
                 "solid: ST (alone and with its interactions); hatched: S1 (alone); whiskers: 95 % confidence",
                 fontsize=10)
    group_legend(fig)
    save(fig, path)

