"""Where a run folder keeps what: the one description of its layout that the reproduction, the
report and the claims read and write through, so no path is spelled out twice.

A run folder holds the evolution's files (``checkpoint.json``, ``config.json``, ``best.json``,
``generations.csv``) and, under ``studies/``, one folder per study, each with its table named after
it (``studies/slope-range/slope-range.csv``)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

#: the run folder's subfolder of studies
STUDIES = "studies"


@dataclass(frozen=True)
class RunFolder:
    """The files of one run folder."""

    path: Path

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path))

    @property
    def checkpoint(self) -> Path:
        return self.path / "checkpoint.json"

    @property
    def config(self) -> Path:
        return self.path / "config.json"

    @property
    def best(self) -> Path:
        return self.path / "best.json"

    @property
    def generations(self) -> Path:
        return self.path / "generations.csv"

    @property
    def studies(self) -> Path:
        """The folder of every study of the run."""
        return self.path / STUDIES

    def study(self, name: str) -> Path:
        """One study's folder, e.g. ``studies/paper-trial``."""
        return self.studies / name

    def table(self, name: str) -> Path:
        """A study's own table, named after it: ``studies/slope-range/slope-range.csv``."""
        return self.study(name) / f"{name}.csv"

    @property
    def paper_trial(self) -> Path:
        """The paper trial study's summary (its segments and how it ended)."""
        return self.study("paper-trial") / "summary.json"

    @property
    def scenarios(self) -> Path:
        """The scenarios study's table: one row per scenario."""
        return self.study("scenarios") / "scenarios.csv"

    def segments(self, scenario: str) -> Path:
        """The scenarios study's per-slope table of one scenario."""
        return self.study("scenarios") / f"{scenario}_segments.csv"

    def figure(self, study: str, name: str) -> str:
        """A study's figure as the report links it, relative to the run folder."""
        return f"{STUDIES}/{study}/{name}"
