"""Scenarios: a slope profile, a duration and a start slope (the robot starts at rest on it).

Built in (paper sections 5-6): ``paper`` (25 s, 0 to 8 degrees in steps of 2 every 5 s),
``constant:<degrees>`` (25 s), ``scenario-a`` (35 s from 10 degrees, 2 less every 5 s, down to -2:
Fig. 18a) and ``scenario-b`` (40 s from -2 degrees, 2 more every 5 s, up to 12: Fig. 18b); beyond the
paper, ``paper-reversed`` (25 s from 8 degrees, 2 less every 5 s, down to 0), the paper's staircase
run backwards in time, a second training profile for controllers that answer the slope rather than
the clock (docs/evolution.md); and four profiles no evolution here trains on, for testing a
controller on what it never saw (:data:`UNSEEN`): ``level-60`` (60 s on level ground), ``ramp`` (0 to 12
degrees at 0.25 degrees per second, 48 s), ``shuffled-staircase`` (the paper's five steps in the order
4, 0, 8, 2, 6 degrees, 5 s each) and ``hills`` (40 s, ramped every 5 s through 0, 6, -2, 10, 0, 12,
4, -2 and 0 degrees: downhill between steep climbs, the paper's extremes included). A user's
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
from typing import Any, Mapping

from tailwalker.model.config import read_toml
from tailwalker.model.slope import SlopeProfile

#: profiles no evolution here trains on (the ``scenarios`` study and ``reproduce`` run them)
UNSEEN = ("level-60", "ramp", "shuffled-staircase", "hills")
BUILT_IN = ("paper", "paper-reversed", "constant:<degrees>", "scenario-a", "scenario-b", *UNSEEN)
#: the keys of a scenario table: a profile file's content with its name (``interpolation`` optional)
TABLE_KEYS = ("name", "duration", "times", "slopes_deg", "interpolation")


@dataclass(frozen=True)
class Scenario:
    """Where and how long a trial runs."""

    name: str
    slope: SlopeProfile
    duration: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"scenario {self.name!r}: duration {self.duration!r}, expected a positive number of seconds")

    def with_duration(self, duration: float) -> "Scenario":
        """The same slope profile for ``duration`` seconds (quick runs shorten a scenario)."""
        return Scenario(self.name, self.slope, duration)

    def with_changes_moved(self, offsets: "tuple[float, ...]") -> "Scenario":
        """The same slopes with each change after the start (every profile time after 0) moved by
        its offset [s]; the duration stays. The order of the changes must stay as it was."""
        moving = [i for i, t in enumerate(self.slope.times) if t > 0]
        if len(offsets) != len(moving):
            raise ValueError(f"scenario {self.name!r}: {len(offsets)} offsets for its {len(moving)} slope changes")
        times = list(self.slope.times)
        for i, dt in zip(moving, offsets):
            times[i] += dt
        if any(t <= 0 for t in (times[i] for i in moving)) or any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError(f"scenario {self.name!r}: moving its slope changes {list(self.slope.times)} by "
                             f"{list(offsets)} s gives {times}: expected changes after 0 s, in their order")
        return Scenario(self.name, SlopeProfile(tuple(times), self.slope.values, self.slope.interpolation),
                        self.duration)

    def with_change_at(self, change: int, at: float) -> "Scenario":
        """The same slopes with the ``change``'th slope change (counted from 1, the first after the
        start) at ``at`` s and every other change where it was: one step of a profile met at another
        phase of the stride. A change it does not have, or a time past its neighbours, is an error
        naming it."""
        changes = self.changes()
        if not (isinstance(change, int) and 1 <= change <= len(changes)):
            raise ValueError(f"scenario {self.name!r}: change {change!r}, expected 1 to {len(changes)} (its slope "
                             f"changes at {', '.join(f'{t:g}' for t in changes) or 'none'} s)")
        return self.with_changes_moved(tuple(at - t if k == change else 0.0 for k, t in enumerate(changes, start=1)))

    def changes(self) -> tuple[float, ...]:
        """The times [s] after the start at which the slope changes (or a ramp bends)."""
        return tuple(t for t in self.slope.times if t > 0)

    def describe(self) -> dict[str, object]:
        """The scenario as a summary records it: name, duration, slope times and values [deg],
        interpolation."""
        return {"name": self.name, "duration_s": self.duration, "times_s": list(self.slope.times),
                "slopes_deg": [math.degrees(v) for v in self.slope.values],
                "interpolation": self.slope.interpolation}


def _ramped(name: str, times: tuple[float, ...], degrees: tuple[float, ...], duration: float) -> Scenario:
    """A profile ramped linearly between the slopes ``degrees`` at ``times``."""
    return Scenario(name, SlopeProfile(times, tuple(math.radians(d) for d in degrees), "linear"), duration)


def level_then(name: str, slope: float, at: float, duration: float) -> Scenario:
    """Level ground until ``at`` s, then the constant slope ``slope`` [rad] to the end: a step of
    the slope met at a walk (the slope-range study's trial, the validation's steps)."""
    return Scenario(name, SlopeProfile((0.0, at), (0.0, slope)), duration)


def constant(name: str, slope: float, duration: float) -> Scenario:
    """The constant slope ``slope`` [rad] from the start, where the robot stands at rest (the
    initial-conditions study's trial, the validation's starts)."""
    return Scenario(name, SlopeProfile.constant(slope), duration)


def staircase(name: str, start_deg: float, step_deg: float, count: int, period: float = 5.0) -> Scenario:
    """A staircase scenario: ``count`` slopes from ``start_deg`` in steps of ``step_deg``, each for
    ``period`` s."""
    degrees = [start_deg + i * step_deg for i in range(count)]
    return Scenario(name, SlopeProfile.staircase(degrees, period), count * period)


def get_scenario(spec: str | Mapping[str, Any]) -> Scenario:
    """A built-in scenario by name, a user's scenario from a .toml or .csv file, or a scenario table
    (:func:`profile_table`: how a run's config records a scenario it read from a file)."""
    if isinstance(spec, Mapping):
        return scenario_from_table(spec, f"scenario table {spec.get('name', '?')!r}")
    if spec == "paper":
        return staircase("paper", 0.0, 2.0, 5)
    if spec == "paper-reversed":
        return staircase("paper-reversed", 8.0, -2.0, 5)
    if spec == "scenario-a":
        return staircase("scenario-a", 10.0, -2.0, 7)
    if spec == "scenario-b":
        return staircase("scenario-b", -2.0, 2.0, 8)
    if spec == "level-60":
        return Scenario(spec, SlopeProfile.constant(0.0), 60.0)
    if spec == "ramp":
        return _ramped(spec, (0.0, 48.0), (0.0, 12.0), 48.0)
    if spec == "shuffled-staircase":
        return Scenario(spec, SlopeProfile.staircase([4.0, 0.0, 8.0, 2.0, 6.0], 5.0), 25.0)
    if spec == "hills":
        return _ramped(spec, tuple(5.0 * i for i in range(9)), (0.0, 6.0, -2.0, 10.0, 0.0, 12.0, 4.0, -2.0, 0.0), 40.0)
    if spec.startswith("constant:"):
        try:
            degrees = float(spec.split(":", 1)[1])
        except ValueError:
            raise ValueError(f"scenario {spec!r}: expected constant:<degrees>, e.g. constant:4") from None
        return Scenario(spec, SlopeProfile.constant(math.radians(degrees)), 25.0)
    if is_profile_file(spec):
        path = Path(spec)
        return scenario_from_table(profile_table(path), f"scenario file {path}")
    raise ValueError(f"unknown scenario {spec!r}: expected one of {', '.join(BUILT_IN)}, or a .toml or .csv file")


def file_stem(name: str) -> str:
    """A scenario's name as a file name on every system: the characters Windows forbids in file names
    (``constant:8`` has one) become ``-``."""
    return "".join("-" if c in '<>:"/\\|?*' else c for c in name)


def is_profile_file(spec: object) -> bool:
    """Whether a scenario spec names a profile file (by its suffix) rather than a built-in scenario."""
    return isinstance(spec, str) and Path(spec).suffix in (".toml", ".csv")


def profile_table(path: Path) -> dict[str, Any]:
    """A profile file's content as a scenario table ``{name, duration, times, slopes_deg,
    interpolation}``: the name is the file's stem, the numbers are the file's own (degrees are
    converted to radians only when the scenario is built, so a recorded table gives the same slopes
    to the last bit)."""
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
        times = [_cell(path, n, r, "time_s") for n, r in enumerate(rows, 1)]
        slopes = [_cell(path, n, r, "slope_deg") for n, r in enumerate(rows, 1)]
        duration = _cell(path, 1, rows[0], "duration_s") if rows[0].get("duration_s") else times[-1] + 5.0
        interpolation = "constant"
    return normalized_table({"name": path.stem, "duration": duration, "times": times, "slopes_deg": slopes,
                             "interpolation": interpolation}, f"scenario file {path}")


def _cell(path: Path, row: int, values: Mapping[str, Any], column: str) -> float:
    """One number of a profile CSV; a missing or non-numeric cell is named by its data row (1 is
    the first row under the header) and column."""
    text = values.get(column)
    try:
        return float(text)
    except (TypeError, ValueError):
        shown = "missing" if text in (None, "") else repr(text)
        raise ValueError(f"scenario file {path}: row {row} (line {row + 1}), {column} {shown}: "
                         "expected a number") from None


def normalized_table(table: Mapping[str, Any], where: str) -> dict[str, Any]:
    """A scenario table with its keys checked and its numbers as floats (so a table and its copy
    read back from JSON are equal, and so are their config digests)."""
    if not isinstance(table, Mapping):
        raise ValueError(f"{where}: expected a table with keys {', '.join(TABLE_KEYS)}, got {table!r}")
    unknown = sorted(set(table) - set(TABLE_KEYS))
    missing = [k for k in TABLE_KEYS if k not in table and k != "interpolation"]
    if unknown or missing:
        raise ValueError(f"{where}: " + "; ".join(
            ([f"unknown key(s) {', '.join(unknown)}"] if unknown else [])
            + ([f"missing key(s) {', '.join(missing)}"] if missing else []))
            + f" (expected {', '.join(TABLE_KEYS)})")
    try:
        name, interpolation = table["name"], table.get("interpolation", "constant")
        if not isinstance(name, str) or not isinstance(interpolation, str):
            raise TypeError("name and interpolation must be strings")
        times, slopes = table["times"], table["slopes_deg"]
        if isinstance(times, (str, bytes)) or isinstance(slopes, (str, bytes)):
            raise TypeError("times and slopes_deg must be lists of numbers")
        return {"name": name, "duration": _number(table["duration"]), "times": [_number(t) for t in times],
                "slopes_deg": [_number(s) for s in slopes], "interpolation": interpolation}
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: {exc}") from None


def _number(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{value!r} is not a number")
    return float(value)


def scenario_from_table(table: Mapping[str, Any], where: str) -> Scenario:
    """The scenario a (checked) scenario table describes; ``where`` names it in errors."""
    t = normalized_table(table, where)
    try:
        profile = SlopeProfile(tuple(t["times"]), tuple(math.radians(s) for s in t["slopes_deg"]), t["interpolation"])
        return Scenario(t["name"], profile, t["duration"])
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}: {exc}") from None


def recorded_spec(spec: Any, base: Path | None = None) -> str | dict[str, Any]:
    """A scenario spec as a run's config records it: a built-in name as it is, a profile file as its
    table (:func:`profile_table`; a relative path counts from ``base``, else from the working
    directory), so that resuming or replaying the run needs neither the file nor the folder it was
    started in, and an edited file is a changed config."""
    if is_profile_file(spec):
        path = Path(spec)
        if base is not None and not path.is_absolute():
            path = base / path
        table, where = profile_table(path), f"scenario file {path}"
    elif isinstance(spec, Mapping):
        where = f"scenario table {spec.get('name', '?')!r}"
        table = normalized_table(spec, where)
    else:
        return spec
    scenario_from_table(table, where)  # a bad profile fails here, naming where it came from
    return table


def spec_name(spec: str | Mapping[str, Any]) -> str:
    """How a scenario spec is named in tables and reports."""
    return str(spec.get("name", "?")) if isinstance(spec, Mapping) else spec
