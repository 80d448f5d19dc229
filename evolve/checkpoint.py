"""The run folder's checkpoint: everything needed to continue an evolution exactly.

Written after every generation, atomically (a temporary file renamed over the old one), so a run
killed at any moment leaves the last complete generation: it loses at most the one in progress.
"""
from __future__ import annotations

import json
import os
import subprocess
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from tailwalker.model.engine import engine

from .records import checkpoint_record

CHECKPOINT = "checkpoint.json"


@dataclass
class Checkpoint:
    """Everything a run needs to continue exactly where it stopped (``checkpoint.json``)."""

    generation: int                 #: index of the last evaluated generation (0 = the random start)
    population: list[list[float]]
    fitness: list[float]
    status: list[str]
    rng_state: dict[str, Any]       #: numpy bit generator state after drawing this population
    config: dict[str, Any]
    config_digest: str
    history: list[dict[str, Any]] = field(default_factory=list)   #: one row per generation
    code_version: dict[str, str] = field(default_factory=dict)
    #: the optimizer's own state beyond ``rng_state`` (CMA-ES: its pickled strategy); empty for the GA
    optimizer: dict[str, Any] = field(default_factory=dict)
    #: genomes already scored in the reference during the run (``evolution.confirm =
    #: "each-generation"``, evolve/confirm.py): one row each, with both engines' scores
    confirmed: list[dict[str, Any]] = field(default_factory=list)


def code_version() -> dict[str, str]:
    """The installed tailwalker version, the loaded Exudyn (version and compiled module: they set the
    round-off, so a run continues bit for bit only under the same ones) and, when run from a git
    checkout, its commit."""
    info = {"tailwalker": metadata.version("tailwalker") if _installed() else "unknown", **engine()}
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True,
                                timeout=5, check=True).stdout.strip()
        info["git_commit"] = commit
    except (OSError, subprocess.SubprocessError):
        pass
    return info


def engine_differences(recorded: dict[str, str]) -> list[str]:
    """How the Exudyn that wrote a checkpoint (its ``code_version``) differs from the loaded one:
    ``["exudyn_module: 'exudynCPP' -> 'exudynCPPfast'"]``, or nothing. Only what both name is
    compared: a ``code_version`` that names no Exudyn differs in nothing."""
    now = engine()
    return [f"{k}: {recorded[k]!r} -> {now[k]!r}" for k in now if k in recorded and recorded[k] != now[k]]


def _installed() -> bool:
    try:
        metadata.version("tailwalker")
        return True
    except metadata.PackageNotFoundError:
        return False


def save(run: Path, cp: Checkpoint) -> None:
    """Write the checkpoint atomically: a temporary file renamed over the old one."""
    tmp = run / (CHECKPOINT + ".tmp")
    tmp.write_text(json.dumps(cp.__dict__, indent=1) + "\n")
    os.replace(tmp, run / CHECKPOINT)


def load(run: Path) -> Checkpoint:
    """The run folder's checkpoint in today's form (:func:`~.records.checkpoint_record`); a missing
    or damaged one is an error naming the file."""
    path = run / CHECKPOINT
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint in {run}: expected {path} (is it a run folder?)")
    try:
        return Checkpoint(**checkpoint_record(json.loads(path.read_text())))
    except (json.JSONDecodeError, TypeError, ValueError) as exc:
        raise ValueError(f"checkpoint {path} is damaged: {exc}") from None


def differences(old: dict[str, Any], new: dict[str, Any], prefix: str = "") -> list[str]:
    """Dotted keys whose values differ between two nested configs."""
    out: list[str] = []
    for key in sorted(set(old) | set(new)):
        a, b = old.get(key), new.get(key)
        name = f"{prefix}{key}"
        if isinstance(a, dict) and isinstance(b, dict):
            out += differences(a, b, name + ".")
        elif a != b:
            out.append(f"{name}: {a!r} -> {b!r}")
    return out
