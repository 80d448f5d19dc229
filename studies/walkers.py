"""walkers: every genome a run confirmed as walking in Exudyn, on the paper trial side by side.

A run screened in a fast engine confirms its candidates in Exudyn (``confirm.json``); the ones that
walk every training profile there are its walkers, and the run reports one of them. Whether a claim
the reported one misses is the choice's (another walker holds it) or the search's (none does) shows
here: each walker runs the paper trial (or --scenario) in the study's engine, and walkers.csv gives
the paper trial's measures of the claims: eq. 15's distance, how the trial ended, the first theta0
command (the robot starts at rest at the static lean of its first commands), the mean speed of the
centre of mass on the first and on the last constant-slope segment (as paper-trial measures them),
the first three steps' length, and the validation profiles walked. Each walker is written as a
genome file, genomes/<walker>.json, recording the run's settings as best.json does, which every
command takes (with ``--engine exudyn``, since the file names the engine its run screened in):
``tailwalker study slope-range --genome DIR/genomes/generation-62-best.json --engine exudyn``.
Writes walkers.csv, walkers.png, genomes/ and results.jsonl (raw, resumable). With ``--claims``
the named walkers are measured claim by claim as reproduce measures the run's choice (the same
studies, in the study's engine): <walker>/best.json and <walker>/studies/, then claims/, the run's
own column beside theirs, so that whether a claim the choice misses is held by another walker is
one command.
"""
from __future__ import annotations

import argparse
import csv
import json
import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.evolve.confirm import CONFIRM_JSON, REFERENCE, walkers
from tailwalker.evolve.paper_numbers import SPEED_LEVEL, TOLERANCE
from tailwalker.model.arguments import add_engine_option, positive
from tailwalker.model.plotting import plt, save
from tailwalker.model.scenarios import Scenario, get_scenario
from tailwalker.model.status import OK
from tailwalker.trial.trial import TrialSettings, run_trial

from . import claims_table, controller_source
from .jobs import Job, run_jobs
from .paper_figures import segments
from .paper_trial import gait_measures
from .reproduce import PRESETS, claim_studies

FIELDS = ["walker", "selected", "validation_walked", "validation_of", "confirmed_fitness_m", "fitness_m",
          "status", "time_s", "theta0_start_rad", "speed_first_segment_mps", "speed_last_segment_mps", "step_length_start_m", "genome"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The run whose walkers are studied, the scenario and the engine."""
    p.add_argument("--run", type=Path, required=True, help="evolution run folder with a confirm.json")
    p.add_argument("--scenario", default="paper", help="the scenario each walker runs (default: the paper's)")
    p.add_argument("--duration", type=positive, help="override the scenario's duration [s]")
    add_engine_option(p, "exudyn, the engine the walkers were confirmed in")
    p.add_argument("--claims", nargs="+", metavar="WALKER",
                   help="also measure these walkers claim by claim: each one's claims' studies (as reproduce runs them) "
                        "in OUT/WALKER/studies, then claims/ (study claims over the run and them, side by side; the "
                        "run's column reads the run's own studies); WALKER is a genome file's name in genomes/ "
                        "without .json (generation-49-best), or all for every walker but the reported one")
    p.add_argument("--claims-preset", choices=tuple(PRESETS), default="paper",
                   help="the scale of the claims' studies, as reproduce's --preset (default: paper, the claims' own)")


def walkers_of(run: Path) -> list[dict[str, Any]]:
    """The rows of ``run/confirm.json`` that walk every training profile in Exudyn, in its order; a run
    without one, or with no walker, is an error naming it."""
    path = Path(run) / CONFIRM_JSON
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: expected a run screened in a fast engine (--engine mujoco) "
                                "and confirmed in Exudyn")
    rows = json.loads(path.read_text())["rows"]
    found = walkers(rows)
    if not found:
        raise ValueError(f"{path}: none of its {len(rows)} confirmed genomes walks every training profile in Exudyn, "
                         "so the run has no walker to study")
    return found


def file_name(source: str) -> str:
    """A walker's genome file name from its confirm row's source: ``generation 52 #1`` ->
    ``generation-52-1.json``."""
    return re.sub(r"[^a-z0-9]+", "-", source.lower()).strip("-") + ".json"


def write_genome(best: dict[str, Any], row: dict[str, Any], path: Path) -> None:
    """The walker as a genome file: the run's best.json (``best``) with this walker's genes, fitness and
    source, so it replays with the settings the run scored it with."""
    kept = {k: v for k, v in best.items() if k not in ("genes", "fitness_m", "status", "generation", "network",
                                                        "selected", "scored_on")}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"genes": row["genes"], "fitness_m": row["fitness_m"], "status": row["status"],
                                "source": row["source"], "exudyn_fitness_m": row["exudyn_fitness_m"], **kept},
                               indent=1) + "\n")


#: the paper trial's measures (:func:`~.paper_trial.gait_measures`) the table keeps
MEASURES = ("speed_first_segment_mps", "speed_last_segment_mps", "step_length_start_m")


def walker_trial(genes: list[float], scenario: Scenario, settings: TrialSettings) -> dict[str, Any]:
    """One walker's trial and the paper trial's measures of it."""
    r = run_trial(genes, scenario, settings)
    measured = gait_measures(r.series, segments(r.series))
    return {"fitness_m": r.fitness, "status": r.status, "time_s": float(r.series["t"][-1]),
            "theta0_start_rad": float(r.series["theta0"][0]), **{k: measured[k] for k in MEASURES}}


def study(run: Path, out: Path, scenario: Scenario, engine: str | None, workers: int) -> list[dict[str, Any]]:
    """Each walker's genome file and trial (resumable); writes the table and the figure."""
    found, engine = walkers_of(run), engine or REFERENCE
    best = json.loads((Path(run) / "best.json").read_text())
    jobs, names = [], []
    for row in found:
        name = file_name(row["source"])
        write_genome(best, row, out / "genomes" / name)
        source = controller_source.in_engine(controller_source.of_genome_file(out / "genomes" / name), engine)
        jobs.append(Job(row["source"], walker_trial, {"genes": list(source.genes), "scenario": scenario,
                                                      "settings": source.settings}))
        names.append(name)
    results = run_jobs(jobs, out, workers, "walkers")
    table = [{"walker": row["source"], "selected": bool(row.get("selected")),
              "validation_walked": row.get("validation_walked"), "validation_of": row.get("validation_of"),
              "confirmed_fitness_m": row["exudyn_fitness_m"], **{k: v for k, v in r.items() if k != "key"},
              "genome": f"genomes/{name}"} for row, r, name in zip(found, results, names)]
    with open(out / "walkers.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(table)
    _figure(table, out / "walkers.png", f"{Path(run).resolve().name}, {scenario.name}, {engine}")
    return table


def claim_walkers(asked: list[str], run: Path) -> list[str]:
    """The walkers of ``run`` that ``--claims`` names, as genome file stems: ``all`` is every walker
    but the reported one; a name that is no walker's is an error listing theirs."""
    stems = {Path(file_name(r["source"])).stem: r for r in walkers_of(run)}
    if asked == ["all"]:
        return [stem for stem, r in stems.items() if not r.get("selected")]
    if "all" in asked:
        raise ValueError(f"--claims {' '.join(asked)}: all stands alone; expected all or walker names")
    unknown = [name for name in asked if name not in stems]
    if unknown:
        raise ValueError(f"--claims {' '.join(unknown)}: no such walker; expected all or some of {', '.join(stems)}")
    return list(dict.fromkeys(asked))


def claims(run: Path, out: Path, names: list[str], engine: str | None, workers: int,
           preset: str = "paper") -> list[dict[str, Any]]:
    """Each named walker's claims' studies in ``out/<name>/studies`` (its genome file copied to
    ``out/<name>/best.json``, the folder ``study claims`` reads), in ``engine`` (Exudyn by default),
    at ``preset``'s scale (reproduce's), then ``out/claims``: the run and the walkers side by side."""
    folders = []
    for name in names:
        folder = out / name
        folder.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(out / "genomes" / f"{name}.json", folder / "best.json")
        source = controller_source.in_engine(controller_source.of_genome_file(folder / "best.json"), engine or REFERENCE)
        claim_studies(source, folder / "studies", PRESETS[preset], workers, lambda study: print(f"walkers: {name}: {study}"))
        folders.append(folder)
    return claims_table.study([Path(run), *folders], out / "claims")


def _figure(table: list[dict[str, Any]], path: Path, origin: str) -> None:
    """Per walker: eq. 15's distance (green ended ok, red not) and the speed on the first segment, with
    the floor of the level-ground claim; the reported walker in bold."""
    y = np.arange(len(table))
    labels = [r["walker"] + (f" ({r['validation_walked']}/{r['validation_of']})" if r["validation_of"] else "")
              for r in table]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 1.2 + 0.35 * len(table)), sharey=True, layout="constrained")
    colours = ["tab:green" if r["status"] == OK else "tab:red" for r in table]
    a1.barh(y, [r.get("fitness_m") or 0.0 for r in table], color=colours)
    a1.set_xlabel("eq. 15 distance [m]")
    a2.barh(y, [r.get("speed_first_segment_mps") or 0.0 for r in table], color=colours)
    floor = SPEED_LEVEL.value * (1 - TOLERANCE)
    a2.axvline(floor, color="k", ls="--", lw=0.8)
    a2.set_xlabel(f"speed on the first segment [m/s]\n(dashed: the level-ground claim's floor, {floor:.3f})")
    a1.set_yticks(y, labels)
    for tick, r in zip(a1.get_yticklabels(), table):
        tick.set_fontweight("bold" if r["selected"] else "normal")
    a1.invert_yaxis()
    for a in (a1, a2):
        a.grid(alpha=0.3, axis="x")
    fig.suptitle(f"the run's walkers (validation profiles walked; the reported one in bold), green: the trial ends "
                 f"ok\n({origin})", fontsize=9)
    save(fig, path)


def main(args: argparse.Namespace) -> int:
    """Run ``study walkers``; returns the exit status."""
    if not args.run.is_dir():
        raise FileNotFoundError(f"run folder {args.run} does not exist")
    scenario = get_scenario(args.scenario)
    if args.duration is not None:
        scenario = scenario.with_duration(args.duration)
    names = claim_walkers(args.claims, args.run) if args.claims else []
    table = study(args.run, args.out, scenario, args.engine, args.workers)
    chosen = next((r for r in table if r["selected"]), None)
    print(f"walkers: {len(table)} walker(s) of {args.run.resolve().name} on {scenario.name}"
          + (f", the reported one {chosen['walker']}" if chosen else "") + f"; wrote {args.out}")
    if names:
        rows = claims(args.run, args.out, names, args.engine, args.workers, args.claims_preset)
        for line in claims_table.held_lines(rows, [args.run, *(args.out / name for name in names)]):
            print(f"walkers: {line}")
        print(f"walkers: wrote {args.out / 'claims'}")
    return 0
