"""What the sensitivity studies' two methods share: the outputs they rank the open quantities for,
SALib's problem over the quantities, the quantity-by-output markdown table and the figures' panel
grid and group legend. The Morris screening (studies/sensitivity.py) and the Sobol indices
(studies/sobol.py) both stand on this module, and sobol.py on nothing of sensitivity.py's, which
runs the study for both and calls sobol.py for ``--method sobol``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

from tailwalker.model.plotting import plt

from .calibration import OpenQuantity


@dataclass(frozen=True)
class Output:
    """One number the screening ranks the quantities for: its column, unit and what it is."""

    name: str
    unit: str
    label: str
    group: str  #: walks or claims


OUTPUTS: tuple[Output, ...] = (
    Output("flat_speed", "m/s", "level speed (f 0.7 Hz, theta0 0.06)", "walks"),
    Output("flat_step", "m", "level step length", "walks"),
    Output("up8_speed", "m/s", "8 deg speed (f 0.5 Hz, theta0 0.10)", "walks"),
    Output("up8_step", "m", "8 deg step length", "walks"),
    Output("split_speed", "m/s", "Table 2's split walk: 8 deg, theta0 0.06", "walks"),
    Output("drift", "%", "level lateral drift, % of the distance", "walks"),
    Output("heading", "deg", "level heading change, |deg|", "walks"),
    Output("falls", "walks", "walks that fall (of 3)", "walks"),
    Output("paper_distance", "m", "claims: paper trial, eq. 15 distance", "claims"),
    Output("steepest_slope", "deg", "claims: steepest slope after 5 s level (4: none of 6-12)", "claims"),
    Output("scenario_a", "m", "claims: scenario A, forward progress", "claims"),
    Output("scenario_b", "m", "claims: scenario B, forward progress", "claims"),
    Output("scenarios_walked", "scenarios", "claims: scenarios A and B walked through (of 2)", "claims"),
)


def outputs_of(which: str) -> tuple[Output, ...]:
    """The outputs of ``--outputs`` walks, claims or both."""
    return tuple(o for o in OUTPUTS if which == "both" or o.group == which)


def short(q: OpenQuantity) -> str:
    """A quantity's name in figures: its parameter name, the contact's with its group."""
    return f"contact {q.name}" if q.group == "contact" else q.name


def problem(quantities: Sequence[OpenQuantity]) -> dict[str, Any]:
    """SALib's problem: every quantity in its unit coordinate [0, 1] (:meth:`OpenQuantity.value`)."""
    return {"num_vars": len(quantities), "names": [q.key for q in quantities], "bounds": [[0.0, 1.0]] * len(quantities)}


def quantity_table(rows: Sequence[Mapping[str, Any]], quantities: Sequence[OpenQuantity], outputs: Sequence[Output],
                   heading: Callable[[Output], str], cell: Callable[[Mapping[str, Any]], str]) -> list[str]:
    """A markdown table with one row per quantity (with its bounds) and one column per output
    (``heading``), each cell ``cell`` of the quantity's row for the output; each output's three
    first-ranked in bold."""
    by = {(r["output"], r["quantity"]): r for r in rows}
    lines = ["| quantity (bounds) | " + " | ".join(heading(o) for o in outputs) + " |",
             "| --- |" + " --- |" * len(outputs)]
    for q in quantities:
        cells = []
        for o in outputs:
            r = by[(o.name, q.key)]
            cells.append(f"**{cell(r)}**" if int(r["rank"]) <= 3 else cell(r))
        lines.append(f"| `{q.key}` ({q.low:g} to {q.high:g}) | " + " | ".join(cells) + " |")
    return lines


# --- the figures' parts ---------------------------------------------------------------------------

GROUP_COLOURS = {"robot": "tab:blue", "actuator": "tab:orange", "contact": "tab:green"}


def grid(n: int, ncols: int, width: float, height: float):
    """A figure of ``n`` panels in rows of ``ncols``, each ``width`` x ``height`` inches; the unused
    panels of the last row hidden. Returns the figure and its ``n`` axes."""
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows), layout="constrained",
                             squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def group_legend(fig) -> None:
    """The colours of the quantities' groups (robot, actuator, contact), below the panels."""
    handles = [plt.Line2D([], [], marker="s", ls="none", color=c, label=f"{g} quantity") for g, c in GROUP_COLOURS.items()]
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=9)
