"""``tailwalker study NAME ... --out DIR``: the studies, each in its own module."""
from __future__ import annotations

import argparse
import importlib
import os
from pathlib import Path

#: study name -> module (each has ``add_arguments(parser)`` and ``main(args)``)
STUDIES = {"geometry": "tailwalker.studies.geometry"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="run a study (parameter sweeps, post-evaluations)", description=__doc__)
    studies = p.add_subparsers(dest="study", metavar="NAME", parser_class=type(p))
    studies.required = True
    for name, module in STUDIES.items():
        mod = importlib.import_module(module)
        s = studies.add_parser(name, help=(mod.__doc__ or "").splitlines()[0], description=mod.__doc__)
        s.add_argument("--out", "-o", type=Path, required=True, help="study folder (rerun to continue)")
        s.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="worker processes")
        mod.add_arguments(s)
        s.set_defaults(func=mod.main)
