"""Scenarios: a slope profile, a duration and a start slope (the robot starts at rest on it).

Built in (paper sections 5-6): ``paper`` (25 s, 0 to 8 degrees in steps of 2 every 5 s),
``constant:<degrees>`` (25 s), ``scenario-a`` (35 s from 10 degrees, 2 less every 5 s, down to -2:
Fig. 18a) and ``scenario-b`` (40 s from -2 degrees, 2 more every 5 s, up to 12: Fig. 18b); beyond the
paper, ``paper-reversed`` (25 s from 8 degrees, 2 less every 5 s, down to 0), the paper's staircase
run backwards in time, a second training profile for controllers that answer the slope rather than
the clock (docs/evolution.md). A user's
own scenario is a TOML file (``duration = 30``, ``times = [0, 10]``, ``slopes_deg = [0, 4]``,
optional ``interpolation = "linear"``) or a CSV file with columns ``time_s,slope_deg`` (the
duration is then the last time plus the last row's hold, given as an optional ``duration_s`` column
or 5 s).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from tailwalker.model.config import read_toml
from tailwalker.model.slope import SlopeProfile

BUILT_IN = ("paper", "paper-reversed", "constant:<degrees>", "scenario-a", "scenario-b")


@dataclass(frozen=True)
class Scenario:
    """Where and how long a trial runs."""

    name: str
    slope: SlopeProfile
    duration: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"scenario {self.name!r}: duration {self.duration!r}, expected a positive number of seconds")

    @property
    def start_slope(self) -> float:
        return self.slope(0.0)

    def with_duration(self, duration: float) -> "Scenario":
        return Scenario(self.name, self.slope, duration)

    def describe(self) -> dict[str, object]:
        return {"name": self.name, "duration_s": self.duration, "times_s": list(self.slope.times),
                "slopes_deg": [math.degrees(v) for v in self.slope.values],
                "interpolation": self.slope.interpolation}


def staircase(name: str, start_deg: float, step_deg: float, count: int, period: float = 5.0) -> Scenario:
    degrees = [start_deg + i * step_deg for i in range(count)]
    return Scenario(name, SlopeProfile.staircase(degrees, period), count * period)


def get_scenario(spec: str) -> Scenario:
    """A built-in scenario by name, or a user's scenario from a .toml or .csv file."""
    if spec == "paper":
        return staircase("paper", 0.0, 2.0, 5)
    if spec == "paper-reversed":
        return staircase("paper-reversed", 8.0, -2.0, 5)
    if spec == "scenario-a":
        return staircase("scenario-a", 10.0, -2.0, 7)
    if spec == "scenario-b":
        return staircase("scenario-b", -2.0, 2.0, 8)
    if spec.startswith("constant:"):
        try:
            degrees = float(spec.split(":", 1)[1])
        except ValueError:
            raise ValueError(f"scenario {spec!r}: expected constant:<degrees>, e.g. constant:4") from None
        return Scenario(spec, SlopeProfile.constant(math.radians(degrees)), 25.0)
    path = Path(spec)
    if path.suffix in (".toml", ".csv"):
        return _from_file(path)
    raise ValueError(f"unknown scenario {spec!r}: expected one of {', '.join(BUILT_IN)}, or a .toml or .csv file")


def _from_file(path: Path) -> Scenario:
    if not path.is_file():
        raise FileNotFoundError(f"scenario file {path} does not exist")
    if path.suffix == ".toml":
        data = read_toml(path)
        try:
            times, slopes, duration = data["times"], data["slopes_deg"], data["duration"]
        except KeyError as exc:
            raise ValueError(f"scenario file {path}: missing key {exc.args[0]!r} (need times, slopes_deg, duration)") from None
        interpolation = data.get("interpolation", "constant")
    else:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        if not rows or "time_s" not in rows[0] or "slope_deg" not in rows[0]:
            raise ValueError(f"scenario file {path}: expected a header time_s,slope_deg[,duration_s] and rows")
        try:
            times = [float(r["time_s"]) for r in rows]
            slopes = [float(r["slope_deg"]) for r in rows]
            duration = float(rows[0].get("duration_s") or (times[-1] + 5.0))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"scenario file {path}: {exc}") from None
        interpolation = "constant"
    try:
        profile = SlopeProfile(tuple(float(t) for t in times), tuple(math.radians(float(s)) for s in slopes),
                               interpolation)
        return Scenario(path.stem, profile, float(duration))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"scenario file {path}: {exc}") from None
