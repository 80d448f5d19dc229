"""Model configuration files (TOML): the tables [robot], [contact], [actuator], [solver], [fall].

Every key is optional; the built-in defaults are the values of :mod:`.parameters`. Unknown tables or
keys, wrong types and out-of-range values are errors that name the key and what was expected.
"""
from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from .parameters import ModelParameters, iter_fields, with_tables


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


def model_tables(data: dict[str, Any], section: str | None = "model") -> dict[str, Any]:
    """The model's tables of a parsed config: its ``[model.*]`` tables when ``section`` is given and
    present (an evolution config), else its top-level ``[robot]``, ``[contact]``, ... tables (a model
    config; every other table is then left to the config's own reader)."""
    if section and section in data:
        return data[section]
    if section is None:
        return data
    groups = {name for name, _, _ in iter_fields(ModelParameters())}
    return {k: v for k, v in data.items() if k in groups}


def load_model(path: Path | str | None = None, section: str | None = "model",
               overrides: dict[str, dict[str, Any]] | None = None) -> ModelParameters:
    """Model parameters from ``path`` (:func:`model_tables` of it), with ``overrides`` on top; the
    defaults when ``path`` is None."""
    params = ModelParameters() if path is None else with_tables(ModelParameters(), model_tables(read_toml(path), section))
    return with_tables(params, overrides or {})
