"""The ``[evolution] validation`` table: the profiles a run's confirmed walkers are validated on.

A run screened in a fast engine and confirmed in Exudyn (evolve/confirm.py: each generation, or its
best few at its end) ends with a few genomes that walk every training profile in Exudyn; which of them holds the claims is, on the
training profiles alone, a matter of luck: a step of the slope is walked through or not depending
on where in its stride it comes (docs/results.md). The validation is a third set of profiles, apart
from the training profiles and from the profiles the claims are measured on: level ground then a
constant slope from a given time (``steps_deg`` at each of ``step_times_s``), and starts at rest on
constant slopes (``starts_deg``), each ``duration_s`` long, any further profiles (``scenarios``:
built-in names or profile files, recorded as tables like the training profiles), and profiles with
one slope change moved to several times (``moved``: a list of tables ``{scenario = ..., change = K,
times_s = [...]}``, the K-th change of that profile at each time, the rest of it as it is; a step
that comes after other steps, met at several phases of the stride). Each profile runs at each of
``step_sizes_s``, Exudyn's solver steps (by default the run's own step alone): a walker that walks a
profile at one step and falls at another walks on a knife edge, and counting both verdicts ranks
the walkers with a margin first. The run reports the walker that walks the most of these trials in
Exudyn (evolve/validation.py).

Degrees and seconds at the user's edge, as the table is written; the trials run in radians. This
module only reads and checks the table (no physics), so the ``[evolution]`` table can hold it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from tailwalker.model.scenarios import spec_name

#: the keys of the table, and what each holds
KEYS = {"steps_deg": "slopes met after level ground [deg]",
        "step_times_s": "when each of those slopes begins [s]",
        "starts_deg": "slopes started on at rest [deg]",
        "scenarios": "further profiles: built-in names or profile files, as [trial] extra_scenarios",
        "moved": "profiles with one slope change moved: tables {scenario, change, times_s}",
        "duration_s": "each trial's length [s]",
        "step_sizes_s": "Exudyn's solver steps each profile runs at [s] (default: the run's own)"}
#: the keys of a ``moved`` table, and what each holds
MOVED_KEYS = {"scenario": "the profile: a built-in name or a profile file",
              "change": "which of its slope changes moves, counted from 1",
              "times_s": "the times it moves to [s]"}
#: the steepest slope a validation trial may ask, either way [deg]
STEEPEST_DEG = 30.0
DEFAULT_DURATION = 25.0


@dataclass(frozen=True)
class ValidationSet:
    """The validation profiles, as the config gives them (an empty set: no validation)."""

    steps_deg: tuple[float, ...] = ()
    step_times_s: tuple[float, ...] = ()
    starts_deg: tuple[float, ...] = ()
    duration_s: float = DEFAULT_DURATION
    #: further profiles, each a built-in scenario's name or a scenario table (a profile file, read)
    scenarios: tuple[Any, ...] = ()
    #: moved changes, each ``{"scenario": spec, "change": K, "times_s": [...]}`` (spec as in ``scenarios``)
    moved: tuple[Mapping[str, Any], ...] = ()
    #: the solver steps every profile runs at [s]; empty: the run's own step alone
    step_sizes_s: tuple[float, ...] = ()

    @classmethod
    def from_table(cls, table: Any) -> "ValidationSet":
        """The set a config's ``evolution.validation`` table holds; a bad key or value is an error
        naming it and what was expected."""
        where = "evolution.validation"
        if not isinstance(table, Mapping):
            raise ValueError(f"{where} = {table!r}: expected a table with some of {', '.join(KEYS)}")
        unknown = sorted(set(table) - set(KEYS))
        if unknown:
            raise ValueError(f"{where}: unknown key(s) {', '.join(map(str, unknown))}; expected some of "
                             + "; ".join(f"{k} ({what})" for k, what in KEYS.items()))
        duration = table.get("duration_s", DEFAULT_DURATION)
        if not _number(duration) or duration <= 0:
            raise ValueError(f"{where}.duration_s = {duration!r}: expected a positive number of seconds")
        lists = {}
        for key in ("steps_deg", "step_times_s", "starts_deg"):
            values = table.get(key, [])
            if not isinstance(values, (list, tuple)) or not all(_number(v) for v in values):
                raise ValueError(f"{where}.{key} = {values!r}: expected a list of numbers ({KEYS[key]})")
            lists[key] = tuple(float(v) for v in values)
        for key in ("steps_deg", "starts_deg"):
            bad = [v for v in lists[key] if abs(v) > STEEPEST_DEG]
            if bad:
                raise ValueError(f"{where}.{key}: {bad[0]:g} deg: expected slopes from {-STEEPEST_DEG:g} "
                                 f"to {STEEPEST_DEG:g} deg")
        bad = [t for t in lists["step_times_s"] if not 0 < t < duration]
        if bad:
            raise ValueError(f"{where}.step_times_s: {bad[0]:g} s: expected times after 0 and before "
                             f"duration_s ({float(duration):g} s)")
        if bool(lists["steps_deg"]) != bool(lists["step_times_s"]):
            raise ValueError(f"{where}: steps_deg = {list(lists['steps_deg'])} with step_times_s = "
                             f"{list(lists['step_times_s'])}: expected both or neither (each step is met "
                             f"at each time)")
        scenarios = table.get("scenarios", [])
        if not isinstance(scenarios, (list, tuple)) or not all(isinstance(x, (str, Mapping)) for x in scenarios):
            raise ValueError(f"{where}.scenarios = {scenarios!r}: expected a list of scenario names or profile files")
        moved = table.get("moved", [])
        if not isinstance(moved, (list, tuple)):
            raise ValueError(f"{where}.moved = {moved!r}: expected a list of tables with {', '.join(MOVED_KEYS)}")
        steps = table.get("step_sizes_s", [])
        if (not isinstance(steps, (list, tuple)) or not all(_number(h) and h > 0 for h in steps)
                or len(set(map(float, steps))) != len(steps)):
            raise ValueError(f"{where}.step_sizes_s = {steps!r}: expected a list of distinct solver steps "
                             f"above 0 s ({KEYS['step_sizes_s']})")
        return cls(lists["steps_deg"], lists["step_times_s"], lists["starts_deg"], float(duration), tuple(scenarios),
                   tuple(_moved(m, f"{where}.moved[{i}]") for i, m in enumerate(moved)),
                   tuple(float(h) for h in steps))

    def table(self) -> dict[str, Any]:
        """The set as a run records it: every key, numbers as floats; an empty set as an empty
        table (so ``[5]`` and ``[5.0]`` record, and hash, alike)."""
        if not len(self):
            return {}
        return {"steps_deg": list(self.steps_deg), "step_times_s": list(self.step_times_s),
                "starts_deg": list(self.starts_deg), "duration_s": self.duration_s,
                **({"scenarios": [dict(x) if isinstance(x, Mapping) else x for x in self.scenarios]}
                   if self.scenarios else {}),
                **({"moved": [{**m, "scenario": dict(m["scenario"]) if isinstance(m["scenario"], Mapping)
                               else m["scenario"], "times_s": list(m["times_s"])} for m in self.moved]}
                   if self.moved else {}),
                **({"step_sizes_s": list(self.step_sizes_s)} if self.step_sizes_s else {})}

    def __len__(self) -> int:
        """How many trials a genome's validation runs: every profile at every step."""
        return len(self.profiles()) * max(len(self.step_sizes_s), 1)

    def steps(self, own: float) -> tuple[float, ...]:
        """The solver steps the profiles run at [s], given the run's own step ``own``."""
        return self.step_sizes_s or (own,)

    def trials(self, own: float) -> tuple[tuple[str, tuple[str, str, Any, float | None], float], ...]:
        """Each validation trial as (its name, its profile (:meth:`profiles`), its solver step [s]):
        every profile at the first step, then at the next. A trial at the run's own step ``own`` is
        named as its profile; one at another step has the step appended (``...@0.5ms``), so the
        trials of a set without ``step_sizes_s`` keep their names when steps are added."""
        return tuple((trial_name(p[0], h, own), p, h) for h in self.steps(own) for p in self.profiles())

    def profiles(self) -> tuple[tuple[str, str, Any, float | None], ...]:
        """Each validation trial as (name, kind, slope [rad], the step's time [s] or None): every
        step at every time (kind "step"), every start ("start"), every further profile ("scenario",
        with its spec in place of the slope), then every moved change at every time ("moved", with
        its table in place of the slope and the change's time)."""
        steps = tuple((f"validation-level-then-{d:g}-at-{t:g}s", "step", math.radians(d), t)
                      for d in self.steps_deg for t in self.step_times_s)
        starts = tuple((f"validation-start-on-{d:g}", "start", math.radians(d), None) for d in self.starts_deg)
        further = tuple((x["name"] if isinstance(x, Mapping) else str(x), "scenario", x, None) for x in self.scenarios)
        moved = tuple((f"{spec_name(m['scenario'])}-change-{m['change']}-at-{t:g}s", "moved", m, t)
                      for m in self.moved for t in m["times_s"])
        return steps + starts + further + moved


def milliseconds(steps: tuple[float, ...]) -> str:
    """Solver steps [s] as the progress lines and figures write them: "1, 0.5" (in ms)."""
    return ", ".join(f"{h * 1e3:g}" for h in steps)


def trial_name(profile: str, step: float, own: float) -> str:
    """The name of ``profile``'s trial at solver step ``step`` [s] in a run whose own step is ``own``."""
    return profile if step == own else f"{profile}@{milliseconds((step,))}ms"


def _moved(table: Any, where: str) -> dict[str, Any]:
    """One ``moved`` table, checked: its keys, a change counted from 1 and a list of times [s]
    (whether the profile has that change, and the times keep it between its neighbours, is checked
    when the config builds its scenarios)."""
    if not isinstance(table, Mapping) or set(table) != set(MOVED_KEYS):
        raise ValueError(f"{where} = {table!r}: expected a table with exactly "
                         + "; ".join(f"{k} ({what})" for k, what in MOVED_KEYS.items()))
    spec, change, times = table["scenario"], table["change"], table["times_s"]
    if not isinstance(spec, (str, Mapping)):
        raise ValueError(f"{where}.scenario = {spec!r}: expected {MOVED_KEYS['scenario']}")
    if not (isinstance(change, int) and not isinstance(change, bool) and change >= 1):
        raise ValueError(f"{where}.change = {change!r}: expected {MOVED_KEYS['change']}")
    if not (isinstance(times, (list, tuple)) and times and all(_number(t) and t > 0 for t in times)):
        raise ValueError(f"{where}.times_s = {times!r}: expected a list of times after 0 s")
    return {"scenario": spec, "change": change, "times_s": tuple(float(t) for t in times)}


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
