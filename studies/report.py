"""``tailwalker report RUN``: the run's results beside the paper's, as report.md and report.html.

Reads what the evolution and the studies wrote into RUN (nothing is simulated here) and writes
``report.md`` (figures linked) and ``report.html`` (figures embedded, so it opens from disk), with
the config, provenance (package versions, seed, git commit), every figure, and a table of the
paper's numbers beside ours with whether the paper's claim holds for this run.
"""
from __future__ import annotations

import base64
import csv
import html
import json
import math
import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

from tailwalker.evolve.scenarios import get_scenario, spec_name
from .walking import contiguous_limits

STUDIES = "studies"
PACKAGES = ("tailwalker", "exudyn", "fmpy", "numpy", "scipy", "matplotlib")


@dataclass
class Claim:
    what: str
    paper: str
    ours: str
    holds: str   #: "yes", "no", or "not measured"


def _json(path: Path) -> dict[str, Any] | None:
    return json.loads(path.read_text()) if path.is_file() else None


def _csv(path: Path) -> list[dict[str, str]]:
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _fmt(x: Any, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}f}" if isinstance(x, float) else str(x)


def limits(rows: list[dict[str, str]]) -> tuple[float | None, float | None]:
    """Steepest up and down slope walked without a gap from 0 (from a slope study's CSV)."""
    return contiguous_limits({float(r["slope_deg"]): r["walks"] == "True" for r in rows})


def walked_ranges(rows: list[dict[str, str]]) -> str:
    """The walked slopes as contiguous ranges, e.g. "2 to 3 deg, 5 deg", or "none"."""
    ok = sorted(float(r["slope_deg"]) for r in rows if r["walks"] == "True")
    tested = sorted(float(r["slope_deg"]) for r in rows)
    runs: list[list[float]] = []
    for s in ok:
        if runs and tested.index(s) == tested.index(runs[-1][-1]) + 1:
            runs[-1].append(s)
        else:
            runs.append([s])
    return ", ".join(f"{r[0]:g} to {r[-1]:g} deg" if len(r) > 1 else f"{r[0]:g} deg" for r in runs) or "none"


def claims(run: Path) -> list[Claim]:
    st = run / STUDIES
    out: list[Claim] = []
    best = _json(run / "best.json")
    gens = _csv(run / "generations.csv")
    if best and gens:
        # generations.csv holds 6 decimals
        reached = next((int(g["generation"]) for g in gens if float(g["best_m"]) >= float(best["fitness_m"]) - 1e-6), None)
        n = len(gens)
        trial = (_json(run / "config.json") or {}).get("trial", {})
        names = [spec_name(x) for x in (trial.get("scenario", "paper"), *trial.get("extra_scenarios", []))]
        duration = f"{trial.get('duration') or 25:g} s"
        if len(names) == 1:
            what = f"best fitness (distance in {duration}, scenario {names[0]})"
            verdict = ("yes" if best["fitness_m"] >= 3.0 else "no") if n >= 70 else "not measured (short run)"
        else:
            what = f"best fitness (mean distance in {duration} over the scenarios {', '.join(names)})"
            verdict = "not comparable (the paper scores one profile)"
        out.append(Claim(what, "about 3.0 m in 25 s on 0-8 deg, plateau after generation 59 of 70",
                         f"{best['fitness_m']:.3f} m, reached in generation {reached} of {n}", verdict))
    pt = _json(st / "paper-trial" / "summary.json")
    if pt:
        v0, v8 = pt.get("speed_first_segment_mps"), pt.get("speed_last_segment_mps")
        out.append(Claim("speed on flat ground / at 8 deg", "0.17 m/s / 0.08 m/s", f"{_fmt(v0)} / {_fmt(v8)} m/s",
                         "yes" if v0 and v8 and v0 >= 0.17 * 0.8 and v8 >= 0.08 * 0.8 else "no"))
        s0, s1 = pt.get("step_length_start_m"), pt.get("step_length_end_m")
        out.append(Claim("step length at start / end of the trial", "0.12 m / 0.08 m", f"{_fmt(s0)} / {_fmt(s1)} m",
                         "yes" if s0 and s1 and s0 >= 0.12 * 0.8 and s1 >= 0.08 * 0.8 else "no"))
    for name, what, paper, up_ok, down_ok in (
            ("slope-range", "constant slopes walked", "up to 12 deg, down to -2 deg", 12, -2),
            ("initial-conditions", "slopes it can start on", "up to 10 deg (not 12), and -2 deg", 10, -2)):
        rows = _csv(st / name / f"{name}.csv")
        if rows:
            up, down = limits(rows)
            tested = [float(r["slope_deg"]) for r in rows]
            reaches = up is not None and down is not None and up >= up_ok and down <= down_ok
            if reaches:
                verdict = "yes"
            elif max(tested) < up_ok and up == max(tested) or min(tested) > down_ok and down == min(tested):
                verdict = f"not measured (slopes {min(tested):g} to {max(tested):g} deg tested)"
            else:
                verdict = "no"
            out.append(Claim(what, paper, f"walks on {walked_ranges(rows)} (of {min(tested):g} to {max(tested):g} tested)",
                             verdict))
    for row in _csv(st / "scenarios" / "scenarios.csv"):
        if row["scenario"] in ("scenario-a", "scenario-b"):
            desc = {"scenario-a": "35 s from 10 deg down to -2 (Fig. 18a)",
                    "scenario-b": "40 s from -2 deg up to 12 (Fig. 18b)"}[row["scenario"]]
            full_length = get_scenario(row["scenario"]).duration
            shortened = float(row["duration_s"]) < full_length - 1e-6
            verdict = ("not measured (shortened to {:g} s)".format(float(row["duration_s"])) if shortened and
                       row["status"] == "ok" else "yes" if row["status"] == "ok" else "no")
            out.append(Claim(f"{row['scenario']}: {desc}", "walks it through", f"{row['status']}, "
                             f"{float(row['fitness_m']):.2f} m in {float(row['time_s']):.0f} s", verdict))
    return out


def provenance(run: Path) -> dict[str, str]:
    info: dict[str, str] = {"python": platform.python_version(), "platform": platform.platform()}
    for p in PACKAGES:
        try:
            info[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            info[p] = "not installed"
    cp = _json(run / "checkpoint.json")
    if cp:
        info["seed"] = str(cp["config"]["evolution"]["seed"])
        info.update({f"run {k}": v for k, v in cp.get("code_version", {}).items()})
    return info


def figures(run: Path) -> list[Path]:
    found = [run / "fitness.png"] if (run / "fitness.png").is_file() else []
    st = run / STUDIES
    if st.is_dir():
        for d in sorted(p for p in st.iterdir() if p.is_dir()):
            found += sorted(d.glob("*.png")) + sorted(d.glob("*.gif"))
    return found


def write_report(run: Path) -> tuple[Path, Path]:
    run = Path(run)
    if not run.is_dir():
        raise FileNotFoundError(f"run folder {run} does not exist")
    if not (run / "checkpoint.json").is_file() and not (run / STUDIES).is_dir():
        raise ValueError(f"{run} holds no evolution (checkpoint.json) and no studies/: nothing to report")
    table = claims(run)
    prov = provenance(run)
    config = (run / "config.json").read_text() if (run / "config.json").is_file() else "{}"
    figs = figures(run)
    md = ["# tailwalker report", "", f"Run folder: `{run.name}`", "", "## The paper's claims and this run", "",
          "| what | paper | this run | holds |", "| --- | --- | --- | --- |"]
    md += [f"| {c.what} | {c.paper} | {c.ours} | {c.holds} |" for c in table]
    md += ["", "Speeds and step lengths count as holding within 20 % of the paper's value.", "",
           "## Figures", ""]
    md += [f"### {f.parent.name}/{f.name}\n\n![{f.name}]({f.relative_to(run).as_posix()})\n" for f in figs]
    md += ["## Provenance", "", "| | |", "| --- | --- |"] + [f"| {k} | {v} |" for k, v in prov.items()]
    md += ["", "## Config", "", "```json", config.strip(), "```", ""]
    md_path = run / "report.md"
    md_path.write_text("\n".join(md))

    def img(f: Path) -> str:
        mime = "image/gif" if f.suffix == ".gif" else "image/png"
        data = base64.b64encode(f.read_bytes()).decode()
        return f'<h3>{html.escape(f.parent.name + "/" + f.name)}</h3><img src="data:{mime};base64,{data}" style="max-width:100%">'

    rows = "".join(f"<tr><td>{html.escape(c.what)}</td><td>{html.escape(c.paper)}</td><td>{html.escape(c.ours)}</td>"
                   f"<td class='{c.holds.split()[0]}'>{html.escape(c.holds)}</td></tr>" for c in table)
    prov_rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in prov.items())
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>tailwalker report: {html.escape(run.name)}</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:4px 8px}}.yes{{background:#dfd}}.no{{background:#fdd}}.not{{background:#eee}}</style>
</head><body><h1>tailwalker report</h1><p>Run folder: <code>{html.escape(run.name)}</code></p>
<h2>The paper's claims and this run</h2><table><tr><th>what</th><th>paper</th><th>this run</th><th>holds</th></tr>{rows}</table>
<p>Speeds and step lengths count as holding within 20 % of the paper's value.</p>
<h2>Figures</h2>{"".join(img(f) for f in figs)}
<h2>Provenance</h2><table>{prov_rows}</table><h2>Config</h2><pre>{html.escape(config)}</pre></body></html>
"""
    html_path = run / "report.html"
    html_path.write_text(page)
    return md_path, html_path
