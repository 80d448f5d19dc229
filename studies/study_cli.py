"""``tailwalker study NAME ... --out DIR``: the studies, each in its own module."""
from __future__ import annotations

import argparse
import importlib
import os
from pathlib import Path

#: study name -> (module, entry point); each module has ``add_arguments(parser)``
STUDIES: dict[str, tuple[str, str]] = {
    "calibrate": ("tailwalker.studies.calibrate", "main"),
    "geometry": ("tailwalker.studies.geometry", "main"),
    "parameter-ranges": ("tailwalker.studies.parameter_ranges", "main"),
    "slope-range": ("tailwalker.studies.slopes", "main_slope_range"),
    "initial-conditions": ("tailwalker.studies.slopes", "main_initial_conditions"),
    "scenarios": ("tailwalker.studies.scenarios", "main"),
    "paper-trial": ("tailwalker.studies.paper_trial", "main"),
    "animation": ("tailwalker.studies.animation", "main"),
    "seeds": ("tailwalker.studies.seeds", "main"),
}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="run a study (parameter sweeps, post-evaluations)", description=__doc__)
    studies = p.add_subparsers(dest="study", metavar="NAME", parser_class=type(p))
    studies.required = True
    for name, (module, entry) in STUDIES.items():
        mod = importlib.import_module(module)
        doc = mod.__doc__ or ""
        s = studies.add_parser(name, help=doc.splitlines()[0] if doc else name, description=doc)
        s.add_argument("--out", "-o", type=Path, required=True, help="study folder (rerun to continue)")
        s.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="worker processes")
        mod.add_arguments(s)
        s.set_defaults(func=getattr(mod, entry))
