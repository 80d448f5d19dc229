"""``claims``: which of the paper's claims (and the ones beyond it) hold, per run, side by side.

Reads each run folder's results as its report does (:func:`~.claims.claims`; nothing is simulated)
and writes ``claims.csv`` (one row per claim: what it measures, the paper's number, how many of the
runs that measured it hold it, then per run its number and whether it holds), ``claims.json`` and
``claims.png`` (the verdicts as a grid: a row per claim, a column per run; held, not held, not
measured). A speed, step length or fitness is a one-sided claim, held from 0.8 times the paper's
value up (``FLOOR_RULE`` in studies/claims.py): its paper column says so (``holds from 0.064``) and
the grid's title states the rule. For several seeds of one config this is the table of which
claims each seed's controller holds.
"""
from __future__ import annotations

import argparse
import csv
import json
import textwrap
from pathlib import Path
from typing import Any

from tailwalker.evolve import paper_numbers as paper
from tailwalker.model.plotting import plt, save, wrapped_title

from .claims import Verdict, claims

#: the grid's title: what its cells say and the rule a speed, step length or fitness holds by
TITLE = (f"the paper's claims and those beyond it, per run: yes (holds), no, - (not measured); a speed, "
         f"step length or fitness holds from {1 - paper.TOLERANCE:g} times the paper's value up (a floor, "
         f"not a band: claims.csv's paper column gives each floor); claims.csv has each number")

#: the grid's colours: held, not held, not measured (or not run)
COLOURS = {"yes": "#4caf50", "no": "#e57373", "other": "#d0d0d0"}


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The study's options: the run folders."""
    p.add_argument("--runs", type=Path, nargs="+", required=True, help="run folders with their studies (reproduce)")


def table(runs: list[Path]) -> list[dict[str, Any]]:
    """One row per claim, in the order the first run that has it lists it, with every run's number
    and verdict (None where a run has no such row)."""
    found = []
    for run in runs:
        if not run.is_dir():
            raise FileNotFoundError(f"run folder {run} does not exist")
        found.append({c.what: c for c in claims(run)})
    order: list[str] = []
    for per_run in found:
        order += [w for w in per_run if w not in order]
    rows = []
    for what in order:
        first = next(per_run[what] for per_run in found if what in per_run)
        rows.append({"what": what, "paper": first.paper,
                     "runs": [{"run": run.name, "ours": per_run[what].ours if what in per_run else None,
                               "holds": per_run[what].holds if what in per_run else None}
                              for run, per_run in zip(runs, found)]})
    return rows


def column_label(run: str, width: int = 14) -> str:
    """A run's name as a column heading, wrapped at its hyphens so that neighbours do not overlap."""
    return "\n".join(textwrap.wrap(run, width, break_on_hyphens=True)) or run


def row_labels(whats: list[str], width: int = 60) -> list[str]:
    """Each claim's label, cut to ``width`` characters at its end; where two would read the same
    (two runs trained on differently described profiles give two fitness rows that differ at the
    end), both keep their ends instead, which is where they differ."""
    head = [w if len(w) <= width else w[:width - 2] + "..." for w in whats]
    tail = [w if len(w) <= width else w[:width // 2 - 2] + "..." + w[-(width // 2 - 1):] for w in whats]
    return [t if head.count(h) > 1 else h for h, t in zip(head, tail)]


def figure(rows: list[dict[str, Any]], path: Path) -> None:
    """The verdicts as a grid, a row per claim and a column per run."""
    runs = [r["run"] for r in rows[0]["runs"]] if rows else []
    fig, ax = plt.subplots(figsize=(6.5 + 0.9 * len(runs), 1.4 + 0.3 * len(rows)), layout="constrained")
    for i, row in enumerate(rows):
        for j, cell in enumerate(row["runs"]):
            v = cell["holds"].grid if cell["holds"] else "other"
            ax.add_patch(plt.Rectangle((j, i), 1, 1, facecolor=COLOURS[v], edgecolor="white"))
            ax.text(j + 0.5, i + 0.5, {"yes": "yes", "no": "no", "other": "-"}[v], ha="center", va="center", fontsize=7)
    ax.set_xlim(0, len(runs))
    ax.set_ylim(len(rows), 0)
    ax.set_xticks([j + 0.5 for j in range(len(runs))], [column_label(r) for r in runs], fontsize=8)
    ax.set_yticks([i + 0.5 for i in range(len(rows))], row_labels([r["what"] for r in rows]), fontsize=7)
    ax.xaxis.tick_top()
    wrapped_title(fig, TITLE, fontsize=9)
    save(fig, path)


def held_by(row: dict[str, Any]) -> tuple[int, int]:
    """How many runs hold a claim, of the runs that measured it (a yes or a no, not "-")."""
    verdicts = [cell["holds"].grid for cell in row["runs"] if cell["holds"]]
    return verdicts.count("yes"), verdicts.count("yes") + verdicts.count("no")


def study(runs: list[Path], out: Path) -> list[dict[str, Any]]:
    """Read every run, then write the table (with how many runs hold each claim), its JSON and the grid."""
    rows = [{**row, "held_by": held_by(row)} for row in table(runs)]
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "claims.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["claim", "paper", "held by"]
                   + [f"{r['run']}: {k}" for r in (rows[0]["runs"] if rows else []) for k in ("ours", "holds")])
        for row in rows:
            held, of = row["held_by"]
            w.writerow([row["what"], row["paper"], f"{held} of {of}" if of else ""]
                       + [v for cell in row["runs"] for v in (cell["ours"], _text(cell["holds"]))])
    (out / "claims.json").write_text(json.dumps(rows, indent=1, default=str) + "\n")
    figure(rows, out / "claims.png")
    return rows


def _text(verdict: Verdict | None) -> str | None:
    return None if verdict is None else str(verdict)


def held_lines(rows: list[dict[str, Any]], runs: list[Path]) -> list[str]:
    """Per run (column of ``rows``, in ``runs``' order), how many of its measured claims hold and
    which do not, as a line of text."""
    lines = []
    for j, run in enumerate(runs):
        measured = [(row["what"], row["runs"][j]["holds"].grid) for row in rows if row["runs"][j]["holds"]]
        held = sum(v == "yes" for _, v in measured)
        other = sum(v == "other" for _, v in measured)
        failed = [what for what, v in measured if v == "no"]
        lines.append(f"{run}: {held} of {len(measured)} claims hold"
                     + (f", {other} not measured or without a paper counterpart" if other else "")
                     + (f"; not: {'; '.join(failed)}" if failed else ""))
    return lines


def main(args: argparse.Namespace) -> int:
    """``tailwalker study claims``: write the files, print per run how many claims hold."""
    rows = study(args.runs, args.out)
    for line in held_lines(rows, args.runs):
        print(line)
    if len(args.runs) > 1:
        missed = sorted((row for row in rows if row["held_by"][0] < row["held_by"][1]),
                        key=lambda row: row["held_by"][0] / row["held_by"][1])
        for row in missed:
            print(f"held by {row['held_by'][0]} of {row['held_by'][1]} runs: {row['what']}")
    return 0
