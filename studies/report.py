"""``tailwalker report RUN``: the run's results beside the paper's, as report.md and report.html.

Reads what the evolution and the studies wrote into RUN (nothing is simulated here) and writes
``report.md`` (figures linked) and ``report.html`` (figures embedded, so it opens from disk): a
note at the top when the run is smaller than the paper's, the paper's claims beside this run's
numbers, the figures in the order of the paper's argument with a caption each, the sensitivity of
the open quantities when a sensitivity study is in the run's studies or given with --sensitivity,
provenance (when, by which command, how long, package versions, seed, git commit) and the config
as a table.
"""
from __future__ import annotations

import base64
import html
import platform
from dataclasses import dataclass
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any, Sequence

from tailwalker.evolve.evolution import FIRST_STAGE
from tailwalker.evolve.runlog import read_log
from tailwalker.model.scenarios import get_scenario

from tailwalker.evolve import paper_numbers as paper
from . import report_sensitivity
from .claims import FLOOR_RULE, STUDIES, Claim, claims, read_csv, read_json, scenario_source
from .report_sensitivity import SensitivityStudy
from .run_folder import RunFolder

PACKAGES = ("tailwalker", "exudyn", "fmpy", "numpy", "scipy", "matplotlib")


@dataclass(frozen=True)
class Figure:
    """A figure of the report: its file in the run folder, the section it belongs to, a caption."""

    path: Path
    section: str
    caption: str


#: the paper trial's figures (Figs. 11-17): file name in the study's folder, caption
PAPER_TRIAL_FIGURES = (
    ("hidden", "State and Delta of both hidden neurons (Fig. 11)."),
    ("outputs", "The network's outputs f, K, theta0 and b (Fig. 12)."),
    ("ankles", "Ankle angle, rate and spring torque (Fig. 13)."),
    ("velocity_steps", "Forward velocity of the torso and the distance between the feet at each touch-down (Fig. 14)."),
    ("segments", "Distance, mean velocity and mean acceleration on each slope (Fig. 15)."),
    ("power", "Tail power and energy (Fig. 16)."),
    ("limit_cycles", "Ankle limit cycles, one per slope (Fig. 17)."),
)

#: (section, file in the run folder, caption), in the order of the paper's argument
CATALOGUE: tuple[tuple[str, str, str], ...] = (
    ("Evolution", "fitness.png", "Best and mean fitness per generation (paper Fig. 10); generation 0 is the "
                                 "random initial population."),
    ("Evolution", "validation.png", "The genomes that walk every training profile in Exudyn on the validation "
                                    "profiles (green walks); the one reported is marked (docs/evolution.md)."),
    *(("The paper trial", f"{STUDIES}/paper-trial/{name}.png", caption) for name, caption in PAPER_TRIAL_FIGURES),
    ("Constant slopes", f"{STUDIES}/slope-range/slope-range.png",
     "Walking onto constant slopes after level ground: forward progress and speed on the slope (section 6)."),
    ("Starting on a slope", f"{STUDIES}/initial-conditions/initial-conditions.png",
     "Starting at rest on constant slopes: forward progress and speed (section 6)."),
    ("Changing slopes", f"{STUDIES}/scenarios/scenario-a.png",
     "Scenario A, from 10 deg down to -2 deg: progress, speed and the rest angle the controller set (Fig. 18a)."),
    ("Changing slopes", f"{STUDIES}/scenarios/scenario-b.png",
     "Scenario B, from -2 deg up to 12 deg: progress, speed and the rest angle the controller set (Fig. 18b)."),
    ("Constant parameters", f"{STUDIES}/parameter-ranges/heatmap.png",
     "Constant f and theta0 that walk up each slope, without the controller (Table 2)."),
    ("Animation", f"{STUDIES}/animation/walk.gif", "The best controller on the paper's scenario, side and front view."),
)


def figures(run: Path, leave_out: frozenset[Path] | set[Path] = frozenset()) -> list[Figure]:
    """The run's figures in the catalogue's order; any other figure a study wrote follows in its
    study's section (e.g. a scenario given with ``--profile``), captioned by its file name, but for
    the study folders in ``leave_out`` (the sensitivity section shows those)."""
    found = [Figure(run / rel, section, caption) for section, rel, caption in CATALOGUE if (run / rel).is_file()]
    found[0:0] = search_figures(run)
    known = {f.path for f in found}
    sections = {Path(rel).parent.name: section for section, rel, _ in CATALOGUE}
    st = RunFolder(run).studies
    extra = sorted(p for p in st.glob("*/*") if p.suffix in (".png", ".gif") and p not in known
                   and p.parent.resolve() not in leave_out) if st.is_dir() else []
    for p in extra:
        section = sections.get(p.parent.name, "Other studies")
        where = max((i for i, f in enumerate(found) if f.section == section), default=len(found) - 1)
        found.insert(where + 1, Figure(p, section, extra_caption(p)))
    return found


def search_figures(run: Path) -> list[Figure]:
    """A run with restarts (evolve/restarts.py): each search's fitness figure, in search order."""
    paths = sorted((p for p in run.glob("search-*/fitness.png") if p.parent.name[len("search-"):].isdigit()),
                   key=lambda p: int(p.parent.name[len("search-"):]))
    return [Figure(p, "Evolution", f"Best and mean fitness per generation of {p.parent.name}, one of the run's "
                                   "independent searches (paper Fig. 10; evolve/restarts.py).") for p in paths]


def extra_caption(path: Path) -> str:
    """The caption of a figure beyond the catalogue: a scenario's says it is beyond the paper and
    what its profile is (never the paper's Fig. 18 it does not show); another study's names its file."""
    if path.parent.name == "scenarios":
        return (f"Scenario {path.stem} ({scenario_source(path.stem).replace('; ', ', ')}): progress, speed and the "
                "rest angle the controller set.")
    return f"{path.parent.name}: {path.stem}."


def scale_notes(run: Path) -> list[str]:
    """How this run is smaller than the paper's (generations, population, trial length, shortened
    studies); empty for a run at the paper's scale."""
    search, trials = _scale(run)
    return search + trials


def banner(run: Path) -> str:
    """The report's note on a run smaller than the paper's, empty for one at its scale: what is
    smaller, and whether its trials are (then the paper's claims are not expected to hold)."""
    search, trials = _scale(run)
    if not (search or trials):
        return ""
    then = ("Its trials are shorter than the paper's, and the paper's claims are not expected to hold for it"
            if trials else "Its trials and studies are the paper's length, so its claims are measured as the paper's")
    return f"{'; '.join(search + trials)}. {then}."


def _scale(run: Path) -> tuple[list[str], list[str]]:
    """How the run's search (generations, population) and its trials (evolution trials, studies)
    are smaller than the paper's."""
    cfg = read_json(RunFolder(run).config) or {}
    ga, trial = cfg.get("evolution", {}), cfg.get("trial", {})
    search, notes = [], []
    if ga and (ga.get("generations", 70) < paper.GENERATIONS.value or ga.get("population", 20) < paper.POPULATION.value):
        each = f" in each of {ga['restarts']} searches" if ga.get("restarts", 1) > 1 else ""
        search.append(f"{ga.get('generations')} generations of {ga.get('population')} genomes{each} (the paper: "
                      f"{paper.GENERATIONS.value:g} of {paper.POPULATION.value:g})")
    if trial and trial.get("duration") and trial["duration"] < paper.TRIAL_DURATION.value:
        notes.append(f"{trial['duration']:g} s evolution trials (the paper: {paper.TRIAL_DURATION.text()})")
    for row in read_csv(RunFolder(run).scenarios):
        full = get_scenario(row["scenario"]).duration if row["scenario"] in ("scenario-a", "scenario-b") else None
        if full and float(row["duration_s"]) < full - 1e-6:
            notes.append(f"{row['scenario']} shortened to {float(row['duration_s']):g} s (the paper: {full:g} s)")
    for name in ("slope-range", "initial-conditions"):
        durations = {float(r["duration_s"]) for r in read_csv(RunFolder(run).table(name)) if r.get("duration_s")}
        if durations and max(durations) < paper.TRIAL_DURATION.value:
            notes.append(f"{name} trials of {max(durations):g} s")
    return search, notes


def provenance(run: Path, running: dict[str, str] | None = None) -> dict[str, str]:
    """Where the report's numbers come from: when it was written, the commands run on the folder
    (the log's, then ``running``: the command writing the report, which the log records only once
    it ends, as ``{"command": ..., "started": ...}``; without ``started`` it is named as the report's
    writer), the versions."""
    info: dict[str, str] = {"report written": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}
    log = read_log(run)
    for k, entry in enumerate(log, 1):
        info[f"command {k}"] = (f"{entry['started']}: {entry['command']} ({entry['ended']} after "
                                f"{entry['seconds'] / 60:.1f} min)")
    if running and running.get("started"):
        info[f"command {len(log) + 1}"] = f"{running['started']}: {running['command']} (running: it wrote this report)"
    elif running:
        info["report written by"] = running["command"]
    info.update({"python": platform.python_version(), "platform": platform.platform()})
    for p in PACKAGES:
        try:
            info[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            info[p] = "not installed"
    cp = read_json(RunFolder(run).checkpoint)
    if cp:
        info["seed"] = str(cp["config"]["evolution"]["seed"])
        info.update({f"run {k}": v for k, v in cp.get("code_version", {}).items()})
    return info


def _value(v: Any) -> str:
    if isinstance(v, dict):
        return ", ".join(f"{k} = {_value(x)}" for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return f"{v:g}" if isinstance(v, float) else str(v)


#: config tables shown one row each (``key = value, ...``): the model's many numbers stay a few rows
INLINE = ("model.",)


def config_rows(config: dict[str, Any], prefix: str = "") -> list[tuple[str, str]]:
    """The config as (dotted key, value) rows: nested tables flattened, the model's tables one
    row each; a scenario table (it has ``times``), ``initial_ranges`` and lists on one line each; a
    first stage's whole config (``evolution.first_stage``) is the row that points at its record."""
    rows: list[tuple[str, str]] = []
    for key, v in config.items():
        name = f"{prefix}{key}"
        if name == "evolution.first_stage" and v:
            rows.append((name, f"the run in {FIRST_STAGE}/: its config.json, with this run's seed and engine"))
        elif isinstance(v, dict) and v and "times" not in v and key != "initial_ranges" and not prefix.startswith(INLINE):
            rows += config_rows(v, name + ".")
        else:
            rows.append((name, _value(v)))
    return rows


def _markdown(run: Path, notes: str, table: list[Claim], figs: list[Figure], prov: dict[str, str],
              config: list[tuple[str, str]], sensitivity: Sequence[SensitivityStudy] = ()) -> str:
    md = ["# tailwalker report", "", f"Run folder: `{run.name}`", ""]
    if notes:
        md += [f"> **A shortened run**: {notes}", ""]
    md += ["## The paper's claims and this run", "", "| what was measured | paper | this run | holds |",
           "| --- | --- | --- | --- |"]
    md += [f"| {c.what} | {c.paper} | {c.ours} | {c.holds} |" for c in table]
    md += ["", RULES, ""]
    section = None
    for f in figs:
        if f.section != section:
            section = f.section
            md += [f"## {section}", ""]
        md += [f"![{f.path.name}]({f.path.relative_to(run).as_posix()})", "", f"*{f.caption}* "
               f"(`{f.path.relative_to(run).as_posix()}`)", ""]
    md += report_sensitivity.markdown(sensitivity, run)
    md += ["## Provenance", "", "| | |", "| --- | --- |"] + [f"| {k} | {v} |" for k, v in prov.items()]
    md += ["", "## Config", "", "| key | value |", "| --- | --- |"] + [f"| {k} | {v} |" for k, v in config] + [""]
    return "\n".join(md)


RULES = (f"{FLOOR_RULE} "
         "Eq. 15's distance (the fitness) has no sign; forward progress (along the walking direction, +x) and "
         "lateral drift (z) are signed, and a trial that fell or went backwards does not walk.")

STYLE = """body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;line-height:1.4}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}
.yes{background:#dfd}.no{background:#fdd}.not{background:#eee}.note{background:#fff3cd;border:1px solid #e0c060;
padding:.6em 1em}figure{margin:1.5em 0}figcaption{font-size:.95em;color:#333}img{max-width:100%}
code{font-size:.9em}"""


def _image(path: Path) -> str:
    """A figure embedded as an ``<img>``, so the page opens from disk."""
    mime = "image/gif" if path.suffix == ".gif" else "image/png"
    return f'<img src="data:{mime};base64,{base64.b64encode(path.read_bytes()).decode()}" alt="{html.escape(path.name)}">'


def _html(run: Path, notes: str, table: list[Claim], figs: list[Figure], prov: dict[str, str],
          config: list[tuple[str, str]], sensitivity: Sequence[SensitivityStudy] = ()) -> str:
    e = html.escape
    rows = "".join(f"<tr><td>{e(c.what)}</td><td>{e(c.paper)}</td><td>{e(c.ours)}</td>"
                   f"<td class='{c.holds.grid if c.holds.grid != 'other' else 'not'}'>{e(str(c.holds))}</td></tr>" for c in table)
    body, section = [], None
    for f in figs:
        if f.section != section:
            section = f.section
            body.append(f"<h2>{e(section)}</h2>")
        body.append(f"<figure>{_image(f.path)}<figcaption>"
                    f"{e(f.caption)} <code>{e(f.path.relative_to(run).as_posix())}</code></figcaption></figure>")
    note = f"<p class='note'><b>A shortened run</b>: {e(notes)}</p>" if notes else ""
    prov_rows = "".join(f"<tr><td>{e(k)}</td><td>{e(v)}</td></tr>" for k, v in prov.items())
    config_html = "".join(f"<tr><td><code>{e(k)}</code></td><td>{e(v)}</td></tr>" for k, v in config)
    return f"""<!doctype html><html><head><meta charset="utf-8"><title>tailwalker report: {e(run.name)}</title>
<style>{STYLE}</style></head><body><h1>tailwalker report</h1><p>Run folder: <code>{e(run.name)}</code></p>{note}
<h2>The paper's claims and this run</h2><table><tr><th>what was measured</th><th>paper</th><th>this run</th>
<th>holds</th></tr>{rows}</table><p>{e(RULES)}</p>
{"".join(body)}
{report_sensitivity.html(sensitivity, run, _image)}
<h2>Provenance</h2><table>{prov_rows}</table><h2>Config</h2><table><tr><th>key</th><th>value</th></tr>{config_html}</table>
</body></html>
"""


def write_report(run: Path, running: dict[str, str] | None = None,
                 sensitivity: Sequence[Path] = ()) -> tuple[Path, Path]:
    """Write ``report.md`` and ``report.html`` from what the evolution and the studies left in ``run``;
    ``running`` is the command writing it (see :func:`provenance`), ``sensitivity`` sensitivity study
    folders to show beside those in the run's studies; returns both paths."""
    run = Path(run)
    if not run.is_dir():
        raise FileNotFoundError(f"run folder {run} does not exist")
    folder = RunFolder(run)
    if not folder.checkpoint.is_file() and not folder.studies.is_dir():
        raise ValueError(f"{run} holds no evolution (checkpoint.json) and no studies/: nothing to report")
    shown = report_sensitivity.find(run, sensitivity)
    parts = (run, banner(run), claims(run), figures(run, report_sensitivity.folders(shown)),
             provenance(run, running), config_rows(read_json(folder.config) or {}), shown)
    md_path, html_path = run / "report.md", run / "report.html"
    md_path.write_text(_markdown(*parts))
    html_path.write_text(_html(*parts))
    return md_path, html_path
