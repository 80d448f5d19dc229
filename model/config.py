"""Model configuration files (TOML): the tables [robot], [contact], [actuator], [solver], [fall].

Every key is optional; the built-in defaults are the values of :mod:`.parameters`. Unknown tables or
keys, wrong types and out-of-range values are errors that name the key and what was expected.
"""
from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from .parameters import ModelParameters, from_dict


def read_toml(path: Path | str) -> dict[str, Any]:
    """Parse a TOML file, with one-line errors for a missing or malformed file."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"config file {path} does not exist")
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"config file {path} is not valid TOML: {exc}") from None


def load_model(path: Path | str | None = None, section: str | None = "model",
               overrides: dict[str, dict[str, Any]] | None = None) -> ModelParameters:
    """Model parameters from ``path`` (its ``[model.*]`` tables when ``section`` is given and present,
    else its top-level tables), with ``overrides`` on top; the defaults when ``path`` is None."""
    data: dict[str, Any] = {}
    if path is not None:
        raw = read_toml(path)
        data = raw.get(section, raw) if section else raw
        if section and section not in raw:
            data = {k: v for k, v in raw.items() if k in ("robot", "contact", "actuator", "solver", "fall")}
    return from_dict(data, overrides=overrides)
