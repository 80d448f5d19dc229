"""``scenarios``: the controller on changing slopes it never saw (paper Fig. 18).

Runs ``scenario-a`` (35 s from 10 degrees down to -2), ``scenario-b`` (40 s from -2 up to 12) and any
profile given with ``--profile`` (a .toml file with duration, times and slopes_deg, or a CSV file with
columns time_s,slope_deg). Per scenario it writes ``<name>.csv`` (time series), ``<name>.png`` and
``<name>_segments.csv`` (each figure captioned with the paper's Fig. 18a or 18b, or, for a profile
beyond the paper, with what the profile is; per constant-slope segment: distance, speed, steps and the mean f, K,
theta0 and b the controller set, so whether it answers the slope can be read off); ``scenarios.csv``
holds one row each: how it ended, eq. 15's distance, the signed forward progress and lateral drift,
and whether it walked the scenario through (ended ``ok`` and went forward). A ``:`` in a name
becomes ``-`` in its file names (``constant:8`` writes ``constant-8.csv``), so a study folder checks
out on every system.
"""
from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import Any

from tailwalker.model.scenarios import file_stem, get_scenario
from tailwalker.trial.trial import TrialSettings, run_trial
from tailwalker.trial.walking import Progress, trial_title, walks
from tailwalker.model.recording import load_csv, save_series
from tailwalker.model.status import ERROR

from . import controller_source
from .claims import scenario_source
from .jobs import Job, run_jobs
from .paper_figures import segments, slope_trial_figure
from .tables import write_rows


def scenario_trial(genes: list[float], settings: TrialSettings, spec: str, out: str,
                   duration: float | None) -> dict[str, Any]:
    """One scenario; its time series goes to ``out/<name>.csv``."""
    scenario = get_scenario(spec)
    if duration:
        scenario = scenario.with_duration(duration)
    r = run_trial(genes, scenario, settings)
    save_series(r.series, Path(out) / f"{file_stem(scenario.name)}.csv")
    return {"scenario": scenario.name, "status": r.status, "fitness_m": r.fitness, "duration_s": scenario.duration,
            "time_s": float(r.series["t"][-1]), "steady_speed_mps": r.summary["steady_speed_mps"],
            "step_length_m": r.summary["step_length_m"]}


def where_it_went(series: dict[str, Any]) -> dict[str, float]:
    """The signed progress and the slope it ended on, from a scenario's series (so results recorded
    before these columns existed get them too)."""
    moved = Progress.of(series)
    return {"forward_m": moved.forward, "lateral_m": moved.lateral,
            "end_slope_deg": round(math.degrees(float(series["slope"][-1])), 6)}


def walked_through(row: dict[str, Any]) -> bool:
    """The scenario ended ``ok`` and the torso went forward (:data:`~.walking.MIN_SPEED` on average)."""
    if row.get("forward_m") is None or not row.get("time_s"):
        return False
    return walks(row.get("status"), float(row["forward_m"]) / float(row["time_s"]))


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The scenarios study's options: the controller, extra profiles, a shorter duration for quick runs."""
    controller_source.add_arguments(p)
    p.add_argument("--profile", action="append", default=[], help="extra slope profile (.toml/.csv); repeatable")
    p.add_argument("--duration", type=float, help="shorten every scenario to this many seconds (quick runs)")


def study(source: controller_source.ControllerSource, out: Path, specs: list[str], workers: int,
          duration: float | None = None) -> list[dict[str, Any]]:
    """Run the controller on each scenario (resumable) and write each one's series, figure and per-slope
    table and ``scenarios.csv``."""
    for spec in specs:
        get_scenario(spec)  # every profile is checked before any trial
    out.mkdir(parents=True, exist_ok=True)
    jobs = [Job(spec, scenario_trial, {"genes": list(source.genes), "settings": source.settings, "spec": spec,
                                       "out": str(out), "duration": duration}) for spec in specs]
    rows = run_jobs(jobs, out, workers, "scenarios")
    for row in rows:
        if row.get("status") == ERROR:
            row["walks"] = False
            continue
        stem = file_stem(row["scenario"])
        series = load_csv(out / f"{stem}.csv")
        row.update(where_it_went(series))
        slope_trial_figure(series, out / f"{stem}.png",
                           trial_title(row["scenario"], row["status"], series, row["fitness_m"]),
                           scenario_source(row["scenario"]))
        write_rows(segments(series), out / f"{stem}_segments.csv")
        row["walks"] = walked_through(row)
    with open(out / "scenarios.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["scenario", "walks", "status", "fitness_m", "forward_m", "lateral_m",
                                           "duration_s", "time_s", "end_slope_deg", "steady_speed_mps",
                                           "step_length_m"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return rows


def profiles(given: list[str]) -> list[str]:
    """The scenarios the study runs: Fig. 18's two, then the ones given, each once, in that order."""
    return list(dict.fromkeys(["scenario-a", "scenario-b", *given]))


def main(args: argparse.Namespace) -> int:
    """Run the scenarios study as the options say and say how each scenario went; returns the exit status."""
    source = controller_source.from_args(args)
    rows = study(source, args.out, profiles(args.profile), args.workers, args.duration)
    for r in rows:
        if r.get("status") == ERROR:
            print(f"{r['key']}: error, {r.get('message', '')}")
            continue
        print(f"{r['scenario']}: {r['status']}, forward {r['forward_m']:+.3f} m, lateral {r['lateral_m']:+.3f} m "
              f"(eq. 15 distance {r['fitness_m']:.3f} m); {'walks it through' if r['walks'] else 'does not walk it'}")
    return 0
