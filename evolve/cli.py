"""``tailwalker trial`` (one genome on one scenario, closed loop through the FMU controller) and
``tailwalker evolve`` (the paper's GA: parallel, seeded, checkpointed, resumable)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tailwalker.model.arguments import add_engine_option, positive
from tailwalker.model.parameters import VARIANTS, engine_label
from tailwalker.model.recording import json_ready, save_series

from tailwalker.trial.walking import Progress, ending, trial_title

from .figures import ankle_figure, hidden_figure, outputs_figure
from .progress import ConsoleProgress
from .runlog import logged
from .replay import trial_inputs
from .reuse import add_reuse_option, reusing
from tailwalker.model.scenarios import BUILT_IN
from tailwalker.trial.trial import run_trial


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``trial`` and ``evolve`` commands to the command line."""
    p = sub.add_parser("trial", help="one genome on one scenario (closed loop, FMU controller)",
                       description="tailwalker trial: one genome on one scenario, closed loop through the FMU "
                                   "controller (paper Fig. 9). Writes summary.json (fitness, how it ended, gait "
                                   "statistics), series.csv and the figures outputs.png (Fig. 12), hidden.png "
                                   "(Fig. 11) and ankles.png (Fig. 13).")
    p.add_argument("--genome", type=Path, required=True,
                   help='JSON file {"genes": [24 numbers in [0, 1]]}; a run\'s best.json also brings the '
                        "settings it was scored with (scenario, model, output ranges, controller), which the "
                        "options below override")
    p.add_argument("--scenario", help=f"{', '.join(BUILT_IN)}, or a .toml/.csv profile (default: the genome "
                                      "file's first scoring scenario, else paper)")
    p.add_argument("--duration", type=positive, help="override the scenario's duration [s]")
    p.add_argument("--controller", choices=("fmu", "reference"), help="default: the genome file's, else fmu")
    p.add_argument("--fmi-version", type=int, choices=(2, 3), help="default: the genome file's, else 2")
    p.add_argument("--communication-step", type=positive, help="co-simulation step [s] (default: the genome file's, else 0.01)")
    p.add_argument("--variant", choices=VARIANTS, help="default: the genome file's, else redundant")
    add_engine_option(p, "the genome file's, else exudyn")
    p.add_argument("--config", type=Path, help="an evolution config (TOML with [evolution], [trial], [ranges]: "
                                               "its settings and first scenario replace the genome file's) or "
                                               "a model config (replaces the genome file's model)")
    p.add_argument("--format", choices=("csv", "npz"), default="csv", help="time-series file format")
    p.add_argument("--out", "-o", type=Path, required=True, help="output folder")
    p.set_defaults(func=main)

    e = sub.add_parser("evolve", help="the paper's genetic algorithm (resumable, parallel)",
                       description="Evolve the CTRNN's 24 genes with the paper's GA. With no config the paper's "
                                   "settings: population 20, 5 elites, 70 generations (numbered 0-69; 0 is the "
                                   "random initial population), 25 s on 0-8 degrees. Progress goes to standard "
                                   "error: a header, the trials within each generation (a bar on a terminal, "
                                   "a line per quarter in a log) and a line per generation. A checkpoint is "
                                   "written from the start and after every generation: after Ctrl-C or a kill, "
                                   "--resume RUN continues with the same result as a run never stopped.")
    e.add_argument("--config", type=Path, help="TOML with [evolution], [trial], [ranges], [model.*] tables "
                                               "(default: the paper's settings)")
    e.add_argument("--out", "-o", type=Path, help="run folder to create")
    e.add_argument("--resume", type=Path, metavar="RUN", help="continue the run in this folder")
    e.add_argument("--force", action="store_true", help="resume despite a changed config, or overwrite a run")
    e.add_argument("--generations", type=int, help="number of generations (default: the config's, else 70)")
    e.add_argument("--population", type=int, help="genomes per generation (default: the config's, else 20)")
    e.add_argument("--seed", type=int, help="random seed (default: with --resume the run's, else the config's, "
                                            "else 1)")
    e.add_argument("--duration", type=positive, help="trial duration [s] (quick runs)")
    add_engine_option(e, "the config's, else exudyn; a mujoco run ends by confirming its best genomes in Exudyn")
    e.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    e.add_argument("--dask", metavar="ADDRESS", help="run trials on this Dask scheduler")
    e.add_argument("--dask-local", type=int, metavar="N", help="run trials on a local Dask cluster of N workers")
    e.add_argument("--no-fmu-export", action="store_true", help="do not export best.fmu at the end")
    add_reuse_option(e)
    e.set_defaults(func=evolve_main, resume_hint=resume_hint)


def resume_hint(args: argparse.Namespace) -> str:
    """How to go on after Ctrl-C: the resume command, once the run's checkpoint exists."""
    from .checkpoint import CHECKPOINT
    from .restarts import holds_restarts

    run = args.resume or args.out
    if run is not None and ((run / CHECKPOINT).is_file() or holds_restarts(run)):
        return f"continue with: tailwalker evolve --resume {run}"
    return f"nothing was saved yet; start again with: {getattr(args, 'command_line', 'the same command')}"


def evolve_main(args: argparse.Namespace) -> int:
    """Start or resume an evolution as the options say; returns the exit status."""
    import os

    from .config import with_overrides
    from .evaluate import make_evaluator
    from .evolution import evolve
    from .loading import load_run_config

    if (args.out is None) == (args.resume is None):
        raise ValueError("give either --out RUN (a new run) or --resume RUN (continue one)")
    cfg = load_run_config(args.config if args.config is not None or args.resume is None else args.resume)
    seed = args.seed
    if seed is None and args.resume is not None and args.config is not None:  # a resume keeps the run's seed
        seed = load_run_config(args.resume).ga.seed
    cfg = with_overrides(cfg, generations=args.generations, population=args.population, seed=seed,
                         duration=args.duration, engine=args.engine)
    workers = args.workers if args.workers is not None else (os.cpu_count() or 1)
    if workers < 1:
        raise ValueError(f"--workers {workers}: expected at least 1")
    run = args.resume or args.out
    console = ConsoleProgress()
    evaluator = reusing(make_evaluator(workers, args.dask, args.dask_local), args.reuse_scores, cfg)
    try:
        with logged(run, getattr(args, "command_line", "tailwalker evolve")):
            result = evolve(cfg, run, evaluator, resume=args.resume is not None, force=args.force,
                            progress=console.line, trials=console.trials, export_best=not args.no_fmu_export)
    finally:
        evaluator.close()
    print(f"best fitness {result.best_fitness:.3f} m; wrote {result.run}")
    return 0


def main(args: argparse.Namespace) -> int:
    """Run one trial as the options say and write its summary, series and figures; returns the exit status."""
    genes, scenario, settings, source = trial_inputs(args.genome, args.scenario, args.duration, args.config,
                                                     args.variant, args.controller, args.fmi_version,
                                                     args.communication_step, args.engine)
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"trial: {scenario.name}, {scenario.duration:g} s, {engine_label(settings.model)}, "
          f"settings from {source} and the options given ...", file=sys.stderr, flush=True)
    result = run_trial(genes, scenario, settings)
    summary = {**result.summary, "settings_from": source}
    (args.out / "summary.json").write_text(json.dumps(json_ready(summary), indent=2) + "\n")
    save_series(result.series, args.out / f"series.{args.format}")
    title = trial_title(scenario.name, result.status, result.series, result.fitness)
    outputs_figure(result.series, args.out / "outputs.png", title)
    hidden_figure(result.series, args.out / "hidden.png", title)
    ankle_figure(result.series, args.out / "ankles.png", title)
    print(f"{ending(result.status, result.series)}: fitness {result.fitness:.3f} m (eq. 15), "
          f"{Progress.of(result.series).text()}, real-time factor "
          f"{result.summary['realtime_factor']:.2f}; wrote {args.out}")
    return 0
