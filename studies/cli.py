"""The ``tailwalker`` command line.

Each subcommand lives beside the code it drives (``model``, ``fmu``, ``evolve``, ``studies``) and
registers itself here through a ``register(subparsers)`` function, so this module only assembles
them. Bad user input raises :class:`ValueError` (or a subclass such as a genome or config error) or
:class:`FileNotFoundError` while the command checks its inputs, before any simulation starts; the
command line prints it on one line and exits with status 2. Simulations themselves never raise for a
fall or a solver failure: those are results.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

#: Modules that contribute subcommands, in the order ``--help`` lists them.
SUBCOMMAND_MODULES: tuple[str, ...] = (
    "tailwalker.model.cli",
    "tailwalker.fmu.cli",
    "tailwalker.evolve.cli",
    "tailwalker.studies.study_cli",
    "tailwalker.studies.reproduce",
)


class _Parser(argparse.ArgumentParser):
    """argparse that reports errors on one line with exit status 2."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Assemble the parser from every module in :data:`SUBCOMMAND_MODULES`."""
    parser = _Parser(prog="tailwalker", description="tailwalker: evolve CTRNN controllers for the biped with a tail (Zappa).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        print(f"tailwalker {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tailwalker: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
