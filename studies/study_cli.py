"""tailwalker study NAME ... --out DIR: the studies, each in its own module. Every study can be
rerun on its folder: finished trials are not redone."""
from __future__ import annotations

import argparse
import importlib
import os
from dataclasses import dataclass
from pathlib import Path

from .jobs import rerun_hint


@dataclass(frozen=True)
class Study:
    """Where a study lives: its module, its entry point, the module attribute holding its
    description (the module's docstring unless two studies share a module) and whether it runs many
    trials side by side (only then has it ``--workers``)."""

    module: str
    entry: str
    doc: str = "__doc__"
    parallel: bool = True


STUDIES: dict[str, Study] = {
    "calibrate": Study("tailwalker.studies.calibrate", "main"),
    "geometry": Study("tailwalker.studies.geometry", "main"),
    "parameter-ranges": Study("tailwalker.studies.parameter_ranges", "main"),
    "slope-range": Study("tailwalker.studies.slopes", "main_slope_range", "SLOPE_RANGE_DOC"),
    "initial-conditions": Study("tailwalker.studies.slopes", "main_initial_conditions", "INITIAL_CONDITIONS_DOC"),
    "scenarios": Study("tailwalker.studies.scenarios", "main"),
    "paper-trial": Study("tailwalker.studies.paper_trial", "main", parallel=False),
    "animation": Study("tailwalker.studies.animation", "main", parallel=False),
    "seeds": Study("tailwalker.studies.seeds", "main", parallel=False),
    "optimizers": Study("tailwalker.studies.optimizers", "main", parallel=False),
    "claims": Study("tailwalker.studies.claims_table", "main", parallel=False),
    "slope-reader": Study("tailwalker.studies.slope_reader", "main", parallel=False),
    "engines": Study("tailwalker.studies.engines", "main"),
    "sensitivity": Study("tailwalker.studies.sensitivity", "main"),
    "calibration-seeds": Study("tailwalker.studies.calibration_seeds", "main"),
    "cycles": Study("tailwalker.studies.cycles", "main"),
    "step-timing": Study("tailwalker.studies.step_timing", "main"),
    "slope-range-timing": Study("tailwalker.studies.slope_range_timing", "main"),
    "walkers": Study("tailwalker.studies.walkers", "main"),
}


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``study`` and one subcommand per study, each with its module's options and description."""
    p = sub.add_parser("study", help="run a study (parameter sweeps, post-evaluations)", description=__doc__)
    studies = p.add_subparsers(dest="study", metavar="NAME", parser_class=type(p))
    studies.required = True
    for name, study in STUDIES.items():
        mod = importlib.import_module(study.module)
        doc = getattr(mod, study.doc) or ""
        s = studies.add_parser(name, help=doc.splitlines()[0].replace("``", "") if doc else name, description=doc)
        s.add_argument("--out", "-o", type=Path, required=True, help="study folder (rerun to continue)")
        if study.parallel:
            s.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="worker processes")
        mod.add_arguments(s)
        s.set_defaults(func=getattr(mod, study.entry), resume_hint=rerun_hint)
