"""The report's sensitivity section: which open quantity moves which number, from a sensitivity
study's folder (``tailwalker study sensitivity``, Morris or Sobol).

A folder is one that holds ``sensitivity.json`` and ``sensitivity.csv``: found under the run's
``studies/`` or given to ``tailwalker report`` / ``reproduce`` with ``--sensitivity DIR``. For each,
the section says what was sampled (method, engine, size, outputs), shows its ranking figure and lists
each output's three leading quantities with their numbers: mu* in the output's unit (Morris) or ST
and S1 (Sobol). Nothing is simulated here.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from .claims import read_csv, read_json
from .run_folder import RunFolder

SECTION = "Sensitivity of the open quantities"
RANKING = "sensitivity_ranking.png"
TOP = 3  #: quantities named per output


@dataclass(frozen=True)
class Leader:
    """One of an output's leading quantities: its name and its numbers as the table prints them."""

    quantity: str
    numbers: str


@dataclass(frozen=True)
class OutputRanking:
    """An output of a sensitivity study and its :data:`TOP` leading quantities."""

    output: str
    unit: str
    leaders: tuple[Leader, ...]


@dataclass(frozen=True)
class SensitivityStudy:
    """What the report shows of one sensitivity folder."""

    folder: Path
    info: dict[str, Any]
    outputs: tuple[OutputRanking, ...]

    @property
    def method(self) -> str:
        return str(self.info.get("method", "morris"))  # folders written before Sobol say nothing

    @property
    def figure(self) -> Path | None:
        path = self.folder / RANKING
        return path if path.is_file() else None

    def description(self) -> str:
        """One sentence: the method, its size, the engine and what was measured."""
        i = self.info
        if self.method == "sobol":
            size = (f"Sobol indices (Saltelli sample of N {i.get('samples')} base points, {i.get('points')} robots); "
                    "ST: the share of the output's variance a quantity explains with its interactions, S1: alone")
        else:
            size = (f"Morris screening ({i.get('trajectories')} trajectories of {i.get('points_per_trajectory')} "
                    f"points, {i.get('points')} robots); mu*: the mean change of the output across a quantity's "
                    "whole range")
        what = {"walks": "the calibration's walks", "claims": f"the claims of {i.get('genome')}",
                "both": f"the calibration's walks and the claims of {i.get('genome')}"}.get(i.get("outputs"), "?")
        return f"{size}; in {i.get('engine')}, on {what}, seed {i.get('seed')}."


def _short(key: str) -> str:
    group, _, name = key.partition(".")
    return f"contact {name}" if group == "contact" else name


def _numbers(row: dict[str, str], method: str) -> str:
    if method == "sobol":
        return f"ST {float(row['ST']):.2f}, S1 {float(row['S1']):.2f}"
    return f"mu* {float(row['mu_star']):.3g} {row['unit']}"


def read_study(folder: Path) -> SensitivityStudy | None:
    """A sensitivity folder's summary, or None when ``folder`` holds no finished study."""
    folder = Path(folder)
    info, rows = read_json(folder / "sensitivity.json"), read_csv(folder / "sensitivity.csv")
    if not info or not rows:
        return None
    method = str(info.get("method", "morris"))
    outputs: dict[str, list[dict[str, str]]] = {}
    for r in rows:
        outputs.setdefault(r["output"], []).append(r)
    ranked = tuple(OutputRanking(name, mine[0]["unit"], tuple(
        Leader(_short(r["quantity"]), _numbers(r, method)) for r in sorted(mine, key=lambda r: int(r["rank"]))[:TOP]))
        for name, mine in outputs.items())
    return SensitivityStudy(folder, info, ranked)


def find(run: Path, given: Sequence[Path] = ()) -> list[SensitivityStudy]:
    """The sensitivity studies of the report: every study folder of ``run`` that holds one, then the
    ``given`` folders (a folder named twice is shown once). A given folder without a finished study
    is an error, since it was asked for."""
    st = RunFolder(run).studies
    inside = sorted(p.parent for p in st.glob("*/sensitivity.json")) if st.is_dir() else []
    found, seen = [], set()
    for folder in [*inside, *map(Path, given)]:
        if folder.resolve() in seen:
            continue
        study = read_study(folder)
        if study is None:
            if folder in inside:
                continue  # a study still running: it shows once it has written its table
            raise ValueError(f"--sensitivity {folder}: no sensitivity.json and sensitivity.csv there")
        seen.add(folder.resolve())
        found.append(study)
    return found


def folders(studies: Sequence[SensitivityStudy]) -> set[Path]:
    """The folders the section shows, whose figures the report's other sections leave out."""
    return {s.folder.resolve() for s in studies}


def _where(path: Path, run: Path) -> str:
    return Path(os.path.relpath(path.resolve(), Path(run).resolve())).as_posix()


def markdown(studies: Sequence[SensitivityStudy], run: Path) -> list[str]:
    """The section as markdown lines (empty without a study)."""
    if not studies:
        return []
    md = [f"## {SECTION}", ""]
    for s in studies:
        md += [f"`{_where(s.folder, run)}`: {s.description()}", ""]
        if s.figure:
            md += [f"![{RANKING}]({_where(s.figure, run)})", ""]
        md += ["| output | first | second | third |", "| --- | --- | --- | --- |"]
        for o in s.outputs:
            cells = [f"{x.quantity} ({x.numbers})" for x in o.leaders] + [""] * (TOP - len(o.leaders))
            md.append(f"| {o.output} [{o.unit}] | " + " | ".join(cells) + " |")
        md.append("")
    return md


def html(studies: Sequence[SensitivityStudy], run: Path, image: Any) -> str:
    """The section as HTML (empty without a study); ``image(path)`` gives a figure's ``<img>``."""
    import html as h

    e = h.escape
    if not studies:
        return ""
    parts = [f"<h2>{e(SECTION)}</h2>"]
    for s in studies:
        parts.append(f"<p><code>{e(_where(s.folder, run))}</code>: {e(s.description())}</p>")
        if s.figure:
            parts.append(f"<figure>{image(s.figure)}<figcaption>The quantities ranked for each output "
                         f"<code>{e(_where(s.figure, run))}</code></figcaption></figure>")
        rows = "".join("<tr><td>" + e(f"{o.output} [{o.unit}]") + "</td>"
                       + "".join(f"<td>{e(x.quantity)} ({e(x.numbers)})</td>" for x in o.leaders) + "</tr>"
                       for o in s.outputs)
        parts.append(f"<table><tr><th>output</th><th>first</th><th>second</th><th>third</th></tr>{rows}</table>")
    return "\n".join(parts)
