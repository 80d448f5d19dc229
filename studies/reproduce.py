"""``tailwalker reproduce --out RUN``: the evolution, every study and the report, in one command.

Presets: ``paper`` (the default: the paper's GA, 25 s trials, slopes -6 to 14 degrees in 1-degree
steps; about 70 minutes for the evolution on 2 cores, then about 5 for the studies), ``quick`` (the
same pipeline, small: population 10, 5 generations of 10 s trials, 5 slopes; 2 to 4 minutes on 2
cores) and ``smoke`` (about a minute: the tests run it). The report of a quick or smoke run says at
its top that its trials are shortened and the paper's claims are not expected to hold. Rerunning on
an existing folder continues: a finished evolution is not repeated, studies skip their finished trials.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from tailwalker.evolve.checkpoint import CHECKPOINT
from tailwalker.evolve.config import with_overrides
from tailwalker.evolve.evaluate import make_evaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.loading import load_run_config
from tailwalker.evolve.progress import ConsoleProgress
from tailwalker.evolve.restarts import holds_restarts
from tailwalker.evolve.reuse import add_reuse_option, reusing
from tailwalker.evolve.runlog import logged
from tailwalker.model.scenarios import UNSEEN
from tailwalker.trial.walking import trial_title
from tailwalker.model.arguments import add_engine_option
from tailwalker.model.parameters import ENGINES

from . import animation, paper_trial, parameter_ranges, scenarios, slopes
from .controller_source import ControllerSource, of_run
from .jobs import rerun_hint
from .report import write_report
from .run_folder import RunFolder
from .report import __doc__ as report_doc


@dataclass(frozen=True)
class Preset:
    """The scale of a reproduction: the GA's size and trial length, and each study's slopes, grid and
    durations."""

    population: int | None
    generations: int | None
    trial_duration: float | None
    slopes: tuple[float, ...]
    slope_duration: float
    settle: float
    scenario_duration: float | None
    ranges_grid: dict
    ranges_slopes: tuple[float, ...]
    ranges_duration: float
    animation_duration: float
    fps: int


#: what ``reproduce --quick`` takes, measured (the README says the same; tests/test_docs.py checks it)
QUICK_TIME = "2 to 4 minutes on 2 cores"

PRESETS: dict[str, Preset] = {
    "paper": Preset(None, None, None, tuple(float(s) for s in range(-6, 15)), 25.0, 5.0, None,
                    {"f": [0.5, 0.6, 0.7], "K": [9.5], "b": [0.5], "theta0": [0.05, 0.07, 0.09, 0.12]},
                    (0.0, 2.0, 4.0, 6.0, 8.0), 15.0, 10.0, 20),
    "quick": Preset(10, 5, 10.0, (-2.0, 0.0, 4.0, 8.0, 12.0), 10.0, 3.0, 12.0,
                    {"f": [0.5, 0.7], "K": [9.5], "b": [0.5], "theta0": [0.06, 0.12]},
                    (0.0, 8.0), 8.0, 4.0, 12),
    "smoke": Preset(3, 2, 1.0, (0.0, 4.0), 2.0, 1.0, 2.0,
                    {"f": [0.6], "K": [9.5], "b": [0.5], "theta0": [0.06]}, (0.0,), 1.5, 1.0, 5),
}


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``reproduce``: the folder, the preset, the config, the seed, the generations."""
    p.add_argument("--out", "-o", type=Path, required=True, help="run folder (rerun to continue)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_const", const="quick", dest="preset",
                   help=f"the quick preset ({QUICK_TIME})")
    g.add_argument("--preset", choices=tuple(PRESETS), help="paper (about 75 minutes on 2 cores), quick or smoke")
    p.set_defaults(preset="paper")
    p.add_argument("--config", type=Path, help="evolution config (TOML) (default: the paper's)")
    p.add_argument("--seed", type=int, help="random seed (default: the config's, else 1)")
    p.add_argument("--generations", type=int, help="override the preset's (and the config's) number of generations")
    add_engine_option(p, "the config's, else exudyn; with mujoco the evolution ends by confirming its best "
                         "genomes in Exudyn")
    p.add_argument("--studies-engine", choices=ENGINES,
                   help="the engine the studies simulate in (default: the evolution's): evolve in mujoco and "
                        "measure the claims in exudyn")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="worker processes")
    p.add_argument("--dask", metavar="ADDRESS",
                   help="run the evolution's trials on this Dask scheduler (the studies run on --workers)")
    add_reuse_option(p)
    add_sensitivity_option(p)


def add_sensitivity_option(p: argparse.ArgumentParser) -> None:
    """``--sensitivity DIR ...``: sensitivity study folders the report shows beside the run's own."""
    p.add_argument("--sensitivity", type=Path, nargs="+", default=[], metavar="DIR",
                   help="folders of tailwalker study sensitivity for the report's sensitivity section "
                        "(one under the run's studies/ is found without it)")


def claim_studies(source: ControllerSource, st: Path, preset: Preset, workers: int,
                  say: Callable[[str], None]) -> None:
    """The studies ``study claims`` reads a controller's claims from, under ``st`` at ``preset``'s
    scale, each resumable: paper-trial, slope-range, initial-conditions and scenarios (A, B,
    paper-reversed and the unseen profiles); ``say`` gets each study's name as it starts."""
    say("paper-trial")
    paper_trial.study(source, st / "paper-trial")
    for name in ("slope-range", "initial-conditions"):
        say(name)
        slopes.study(name, source, st / name, list(preset.slopes), preset.slope_duration, preset.settle, workers)
    say("scenarios")
    scenarios.study(source, st / "scenarios", ["scenario-a", "scenario-b", "paper-reversed", *UNSEEN], workers,
                    preset.scenario_duration)


def reproduce(out: Path, preset: Preset, config: Path | None = None, seed: int | None = None, workers: int = 1,
              console: ConsoleProgress | None = None, dask: str | None = None,
              engine: str | None = None, studies_engine: str | None = None,
              running: dict[str, str] | None = None, reuse_scores: Path | None = None,
              sensitivity: tuple[Path, ...] = ()) -> tuple[Path, Path]:
    """The evolution (resumed if the folder holds one; its trials on the Dask scheduler at ``dask``
    if given, else on ``workers`` local processes; in ``engine`` if given, else the config's), every
    study on its best genome (on ``workers``; in ``studies_engine`` if given, else the evolution's)
    and the report, whose provenance names ``running`` (the command line and when it started) as
    the command that wrote it and which shows the ``sensitivity`` study folders too; with
    ``reuse_scores``, the scores that run recorded are taken, not simulated again (evolve/reuse.py);
    returns the report's paths."""
    out = Path(out)
    cfg = with_overrides(load_run_config(config), population=preset.population, generations=preset.generations,
                         seed=seed, duration=preset.trial_duration, engine=engine)
    resume = (out / CHECKPOINT).is_file() or holds_restarts(out)
    if resume:
        done = load_run_config(out)
        if done.digest() != cfg.digest():
            raise ValueError(f"{out} holds a run with another config: use another --out")
    console = console or ConsoleProgress()
    say = console.line
    evaluator = reusing(make_evaluator(workers, dask), reuse_scores, cfg)
    try:
        searches = f"{cfg.ga.restarts} searches of " if cfg.ga.restarts > 1 else ""
        say(f"reproduce: evolution ({searches}{cfg.ga.generations} generations of {cfg.ga.population}), then the studies "
            "paper-trial, slope-range, initial-conditions, scenarios, parameter-ranges, animation and the report")
        evolve(cfg, out, evaluator, resume=resume, progress=say, trials=console.trials)
    finally:
        evaluator.close()
    source = of_run(out)
    if studies_engine:
        source = dataclasses.replace(source, config=with_overrides(source.config, engine=studies_engine))
    st = RunFolder(out).studies
    claim_studies(source, st, preset, workers, lambda name: say(f"reproduce: {name}"))
    say("reproduce: parameter-ranges")
    parameter_ranges.study(st / "parameter-ranges", preset.ranges_grid, list(preset.ranges_slopes),
                           preset.ranges_duration, cfg.model.solver.variant, workers, source.config.model.solver.engine)
    say("reproduce: animation")
    (st / "animation").mkdir(parents=True, exist_ok=True)
    if not (st / "animation" / "walk.gif").is_file():
        from tailwalker.model.scenarios import get_scenario
        from tailwalker.trial.trial import run_trial

        r = run_trial(source.genes, get_scenario("paper").with_duration(preset.animation_duration), source.settings,
                      poses=True)
        animation.animate(r.series, cfg.model.robot, st / "animation" / "walk.gif", preset.fps,
                          trial_title("paper", r.status, r.series, r.fitness, f"first {preset.animation_duration:g} s"))
    return write_report(out, running, sensitivity)


def main(args: argparse.Namespace) -> int:
    """Run ``tailwalker reproduce`` as the options say; returns the exit status."""
    preset = PRESETS[args.preset]
    if args.generations is not None:
        preset = dataclasses.replace(preset, generations=args.generations)
    with logged(args.out, getattr(args, "command_line", "tailwalker reproduce")) as entry:
        md, page = reproduce(args.out, preset, args.config, args.seed, args.workers, dask=args.dask,
                             engine=args.engine, studies_engine=args.studies_engine, running=entry,
                             reuse_scores=args.reuse_scores, sensitivity=tuple(args.sensitivity))
    print(f"reproduce: wrote {page} and {md}")
    return 0


def report_main(args: argparse.Namespace) -> int:
    """Run ``tailwalker report RUN``: write the report of a run folder; returns the exit status."""
    md, page = write_report(args.run, {"command": getattr(args, "command_line", f"tailwalker report {args.run}")},
                            tuple(args.sensitivity))
    print(f"report: wrote {page} and {md}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``reproduce`` and ``report`` commands to the command line."""
    p = sub.add_parser("reproduce", help="evolution, every study and the report", description=__doc__)
    add_arguments(p)
    p.set_defaults(func=main, resume_hint=rerun_hint)
    r = sub.add_parser("report", help="write RUN/report.html and RUN/report.md from a run's results",
                       description=report_doc)
    r.add_argument("run", type=Path, help="run folder")
    add_sensitivity_option(r)
    r.set_defaults(func=report_main)
