"""Where a study's controller and trial settings come from: an evolution run folder or a genome file.

``--run RUN`` takes the run's best genome (``best.json``, else the best of its last checkpoint) and
the exact trial settings the run was evolved with; ``--genome FILE`` takes a genome file and the
settings of its ``--config``, else the run config the file records (an evolution's ``best.json``),
else the default evolution settings. Both are checked before any simulation.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from tailwalker.evolve.config import EvolutionConfig, load_config, with_overrides
from tailwalker.evolve.loading import best_of_run, load
from tailwalker.model.arguments import add_engine_option
from tailwalker.evolve.replay import read_genome_file
from tailwalker.trial.trial import TrialSettings


@dataclass(frozen=True)
class ControllerSource:
    """The controller a study runs: the genes, the evolution config that sets the trial, and where they
    came from."""

    genes: tuple[float, ...]
    config: EvolutionConfig
    origin: str  #: "run NAME" or "genome FOLDER/FILE", for titles and summaries

    @property
    def settings(self) -> TrialSettings:
        """The trial settings of the config (model, controller, output ranges, communication step)."""
        return self.config.settings


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options that choose a study's controller: ``--run`` or ``--genome`` with an optional
    ``--config``."""
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--run", type=Path, help="evolution run folder: its best genome and its settings")
    g.add_argument("--genome", type=Path, help='genome file {"genes": [24 numbers in [0, 1]]}')
    p.add_argument("--config", type=Path, help="with --genome: evolution config (TOML) for the trial settings "
                                               "(default: the one the genome file records, else the paper's)")
    add_engine_option(p, "the run's or genome file's, else exudyn")
    p.add_argument("--step-size", type=float, metavar="S",
                   help="the solver's step [s] (default: the run's or genome file's config, else 0.001): a "
                        "verdict that changes with it is one on a knife edge")


def of_run(run: Path) -> ControllerSource:
    """An evolution run's best genome, with the trial settings the run was evolved with."""
    return ControllerSource(best_of_run(run), load(run).run_config(), f"run {_name(run)}")


def from_args(args: argparse.Namespace) -> ControllerSource:
    """The controller the options chose; a ``--genome`` gets ``--config``, else the config it records, else
    the paper's; ``--engine`` and ``--step-size`` replace the engine and the solver's step of either."""
    if args.run is not None:
        if not args.run.is_dir():
            raise FileNotFoundError(f"run folder {args.run} does not exist")
        source = of_run(args.run)
    else:
        source = of_genome_file(args.genome, args.config)
    return in_engine(source, getattr(args, "engine", None), getattr(args, "step_size", None))


def of_genome_file(genome: Path, config: Path | None = None) -> ControllerSource:
    """A genome file's genes, with the settings of ``config``, else the run config the file records,
    else the paper's."""
    genes, cfg, _ = read_genome_file(genome, config)
    return ControllerSource(genes, cfg or load_config(None), f"genome {_name(genome)}")


def in_engine(source: ControllerSource, engine: str | None, step_size: float | None = None) -> ControllerSource:
    """The source with its config's engine replaced by ``engine`` and its solver's step by
    ``step_size`` [s] (None: as it is); a step out of the solver's range is an error naming it."""
    if engine is None and step_size is None:
        return source
    if step_size is not None and not (math.isfinite(step_size) and step_size > 0):
        raise ValueError(f"--step-size {step_size:g}: expected a solver step above 0 s")
    origin = source.origin if step_size is None else f"{source.origin}, solver step {step_size * 1e3:g} ms"
    return dataclasses.replace(source, config=with_overrides(source.config, engine=engine, step_size=step_size),
                               origin=origin)


def _name(path: Path) -> str:
    """A run folder or genome file as figures and summaries name it: its own name and its folder's,
    never the machine's path to it (``paper-seed1``, ``paper-seed1/best.json``)."""
    path = path.resolve()
    return path.name if path.is_dir() else f"{path.parent.name}/{path.name}"
