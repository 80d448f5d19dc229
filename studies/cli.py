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
import re
import shlex
import sys
import textwrap
from typing import Sequence

#: Modules that contribute subcommands, in the order ``--help`` lists them.
SUBCOMMAND_MODULES: tuple[str, ...] = (
    "tailwalker.model.cli",
    "tailwalker.studies.fmu_cli",
    "tailwalker.evolve.cli",
    "tailwalker.studies.study_cli",
    "tailwalker.studies.reproduce",
)


def plain(text: str | None) -> str | None:
    """A docstring as help text: reStructuredText roles and double backticks removed
    (``:func:`~.x.name``` -> ``name``, ````RUN/best.json```` -> ``RUN/best.json``)."""
    if not text:
        return text
    text = re.sub(r":\w+:`~?\.?([^`]+)`", lambda m: m.group(1).rsplit(".", 1)[-1], text)
    lines = text.replace("``", "").splitlines()
    return "\n".join(textwrap.fill(line, WIDTH, subsequent_indent=" " * (len(line) - len(line.lstrip(" -"))))
                     if len(line) > WIDTH else line for line in lines)


WIDTH = 100  #: descriptions' longest line


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions keep their line breaks (lists stay lists); every option with a default shows it,
    unless its help already says what the default is."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (default in (None, False, [], argparse.SUPPRESS) or not action.option_strings or action.const is not None
                or "default" in text):
            return text
        shown = ",".join(f"{v:g}" for v in default) if isinstance(default, list) else "%(default)s"
        return f"{text} (default: {shown})"


#: argparse errors about the command line's shape rather than a value: they show the usage
USAGE_ERRORS = ("unrecognized arguments", "the following arguments are required", "one of the arguments",
                "invalid choice", "not allowed with argument")


class _Probe(Exception):
    """An error or a help request met by the first pass of :func:`reject_unknown`."""


class _Parser(argparse.ArgumentParser):
    """argparse that reports errors on one line with exit status 2 (after the usage of the command
    concerned, when the error is about which options were given), shows defaults in ``--help`` and
    no markup in descriptions."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        if "description" in kwargs:
            kwargs["description"] = plain(kwargs["description"])
        super().__init__(*args, **kwargs)

    #: set during :func:`reject_unknown`'s first pass, whose parsers have nothing required: it only
    #: looks for unknown arguments, and leaves errors and help to the real pass
    probing = False

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        if _Parser.probing:
            raise _Probe(message)
        if message.startswith(USAGE_ERRORS):
            self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")

    def print_help(self, file=None) -> None:  # noqa: D401 - argparse API
        if _Parser.probing:
            raise _Probe("help")
        super().print_help(file)


def _mark_commands(parser: argparse.ArgumentParser) -> None:
    """Let every (sub)command's namespace carry its own parser, so that an unknown option is
    reported by the command it was given to (the innermost one given), with that command's usage."""
    parser.set_defaults(command_parser=parser)  # a subcommand's own overrides its parent's
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    for action in subs:
        for sub in action.choices.values():
            _mark_commands(sub)


def build_parser() -> argparse.ArgumentParser:
    """Assemble the parser from every module in :data:`SUBCOMMAND_MODULES`."""
    parser = _Parser(prog="tailwalker", description="tailwalker: evolve CTRNN controllers for the biped with a tail (Zappa).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    _mark_commands(parser)
    return parser


def _requirements(parser: argparse.ArgumentParser) -> list:
    """Every required option, positional, group and subcommand choice of ``parser`` and its
    subcommands (whatever has a ``required`` flag set)."""
    found = [a for a in parser._actions if a.required]
    found += [g for g in parser._mutually_exclusive_groups if g.required]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                found += _requirements(sub)
    return found


def _missing(command: argparse.ArgumentParser, args: argparse.Namespace) -> list[str]:
    """What ``command`` requires that ``args`` lacks, as argparse names it (``--out``, ``RUN``, or
    ``one of --run --genome``)."""
    missing = [argparse._get_action_name(a) for a in command._actions
               if a.required and getattr(args, a.dest, None) is None]
    for group in command._mutually_exclusive_groups:
        if group.required and all(getattr(args, a.dest, None) in (None, a.default) for a in group._group_actions):
            missing.append("one of " + " ".join(argparse._get_action_name(a) for a in group._group_actions))
    return missing


def reject_unknown(parser: argparse.ArgumentParser, argv: list[str]) -> None:
    """Report unknown arguments before missing required ones: argparse checks the required ones
    first, so ``trial --bogus`` would answer only that ``--genome`` and ``--out`` are required and
    never name ``--bogus``. A first pass with nothing required finds the unknown arguments; they are
    reported by the command they were given to, with what it also lacks. Any other error, and a
    request for help, the first pass leaves to the real one (its usage shows what is required)."""
    relaxed = _requirements(parser)
    for item in relaxed:
        item.required = False
    _Parser.probing = True
    try:
        args, unknown = parser.parse_known_args(argv)
    except _Probe:  # a bad value or --help: the real pass answers it, with the real usage
        return
    finally:
        _Parser.probing = False
        for item in relaxed:
            item.required = True
    if unknown:
        command = getattr(args, "command_parser", parser)
        missing = _missing(command, args)
        also = f" (and the following arguments are required: {', '.join(missing)})" if missing else ""
        command.error(f"unrecognized arguments: {' '.join(unknown)}{also}")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    reject_unknown(parser, argv)
    args, unknown = parser.parse_known_args(argv)
    if unknown:
        getattr(args, "command_parser", parser).error(f"unrecognized arguments: {' '.join(unknown)}")
    args.command_line = "tailwalker " + shlex.join(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        print(f"tailwalker {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        hint = getattr(args, "resume_hint", None)
        print(f"tailwalker {args.command}: interrupted" + (f"; {hint(args)}" if hint else ""), file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
