"""``paper-trial``: the controller on the paper's scenario with the paper's whole analysis.

Writes the hidden neurons (Fig. 11: ``hidden.png``), network outputs (Fig. 12: ``outputs.png``),
ankle signals (Fig. 13: ``ankles.png``), body velocity and step length (Fig. 14:
``velocity_steps.png``), distance, velocity and acceleration per slope (Fig. 15: ``segments.png``
and ``segments.csv``), tail power and energy (Fig. 16: ``power.png``), ankle limit cycles per slope
(Fig. 17: ``limit_cycles.png``), the time series (``series.csv``) and ``summary.json`` with the
numbers the report compares with the paper.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from tailwalker.evolve.figures import ankle_figure, hidden_figure, outputs_figure
from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import run_trial
from tailwalker.trial.walking import Progress, trial_title
from tailwalker.model.gait import steps
from tailwalker.model.recording import json_ready, load_csv, save_series

from . import controller_source
from .jobs import Job, inputs
from .paper_figures import (limit_cycle_figure, power_figure, segments, segments_figure,
                            velocity_steps_figure)
from .tables import write_rows


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The paper trial's options: the controller and the scenario."""
    controller_source.add_arguments(p)
    p.add_argument("--scenario", default="paper", help="scenario (default: the paper's)")


def gait_measures(series: dict, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The numbers the claims read from a trial: the mean speed on the first and the last
    constant-slope segment (``rows``, :func:`~.paper_figures.segments`), the last one's slope, and the
    mean length of the first and of the last three steps."""
    found = steps(series)
    first = [s.length for s in found[:3]]
    last = [s.length for s in found[-3:]]
    return {"speed_first_segment_mps": rows[0]["mean_velocity_mps"],
            "speed_last_segment_mps": rows[-1]["mean_velocity_mps"],
            "last_segment_slope_deg": rows[-1]["slope_deg"],
            "step_length_start_m": sum(first) / len(first) if first else math.nan,
            "step_length_end_m": sum(last) / len(last) if last else math.nan}


def analyse(series: dict, out: Path, title: str, base: dict[str, Any]) -> dict[str, Any]:
    """All figures and numbers from a trial's series."""
    hidden_figure(series, out / "hidden.png", title)
    outputs_figure(series, out / "outputs.png", title)
    ankle_figure(series, out / "ankles.png", title)
    velocity_steps_figure(series, out / "velocity_steps.png", title)
    power_figure(series, out / "power.png", title)
    limit_cycle_figure(series, out / "limit_cycles.png", title)
    rows = segments(series)
    segments_figure(rows, out / "segments.png", title)
    write_rows(rows, out / "segments.csv")
    moved = Progress.of(series)
    summary = {**base,
               "end_time_s": float(series["t"][-1]),
               "end_slope_deg": round(math.degrees(float(series["slope"][-1])), 6),
               "forward_m": moved.forward, "lateral_m": moved.lateral,
               **gait_measures(series, rows),
               "tail_energy_J": float(series["tail_energy"][-1]),
               "segments": rows}
    (out / "summary.json").write_text(json.dumps(json_ready(summary), indent=2) + "\n")
    return summary


def study(source: controller_source.ControllerSource, out: Path, scenario_name: str = "paper") -> dict[str, Any]:
    """Run the trial once (a finished one of the same controller, settings and scenario is read
    back) and write the paper's figures and ``summary.json``."""
    out.mkdir(parents=True, exist_ok=True)
    scenario = get_scenario(scenario_name)
    call = inputs(Job("paper-trial", run_trial, {"genes": list(source.genes), "scenario": scenario,
                                                 "settings": source.settings}))
    held = json.loads((out / "summary.json").read_text()) if (out / "summary.json").is_file() else {}
    if (out / "series.csv").is_file() and held.get("inputs") == call:
        base = held
        series = load_csv(out / "series.csv")     # finished before: redo the analysis only
    else:
        r = run_trial(source.genes, scenario, source.settings)
        save_series(r.series, out / "series.csv")
        series = r.series
        base = {"inputs": call, "fitness_m": r.fitness, "status": r.status, "scenario": scenario.describe(),
                "controller": source.origin, "genes": list(source.genes),
                "realtime_factor": r.summary["realtime_factor"], "steady_speed_mps": r.summary["steady_speed_mps"],
                "step_length_m": r.summary["step_length_m"]}
    return analyse(series, out, trial_title(scenario.name, base["status"], series, base["fitness_m"]), base)


def main(args: argparse.Namespace) -> int:
    """Run the paper trial as the options say; returns the exit status."""
    source = controller_source.from_args(args)
    get_scenario(args.scenario)
    s = study(source, args.out, args.scenario)
    print(f"paper-trial: {s['status']}, {s['fitness_m']:.3f} m; wrote {args.out}")
    return 0
