"""Value types of the command lines' options: numbers checked as argparse reads them, so a bad value
is named on one line before any simulation starts."""
from __future__ import annotations

import argparse
import math


def add_engine_option(parser: argparse.ArgumentParser, default: str) -> None:
    """``--engine exudyn|mujoco``: the multibody engine that simulates the biped (``default`` says in
    words what applies without it); every command that simulates has it."""
    from .parameters import ENGINES

    parser.add_argument("--engine", choices=ENGINES,
                        help=f"multibody engine: exudyn (the reference) or mujoco (fast; pip install -e \".[mujoco]\") "
                             f"(default: {default})")


def float_list(text: str) -> list[float]:
    """Comma-separated numbers, e.g. ``0,2,4,6,8``."""
    try:
        values = [float(x) for x in text.split(",") if x.strip() != ""]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected comma-separated numbers") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"{text!r}: expected finite comma-separated numbers")
    return values


def positive(text: str) -> float:
    """A finite number > 0 (a duration, a step), e.g. ``0.01``."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive number")
    return value
