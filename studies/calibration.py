"""What the calibration identifies, from what, and how a candidate robot is scored.

The paper's Table 1 leaves some quantities open (docs/model.md); its section 6 and Table 2 publish
gait numbers of the robot it simulated. The calibration treats those numbers as measurements and
searches the open quantities for a robot that reproduces them, the way one identifies a model:

- :data:`OPEN_QUANTITIES`: each searched parameter with the bounds a real robot of Table 1's masses
  and sizes could have, and why;
- :data:`WALKS`: the open-loop walks a candidate is scored on, each with constant settings inside
  Table 2 (K 9.5, b 0.5; f 0.7 Hz and theta0 0.06 on level ground, f 0.5 Hz and theta0 0.10 and
  0.06 on 8 degrees) and
  20 s long, so the statistics average 15 s of gait after the warm-up and survive the gait's 2-3 %
  chaos; the search runs them at :data:`SEARCH_STEP` (the gait statistics agree with 1 ms to
  about 0.1 %) and the chosen robot is checked again at the model's own step;
- :data:`TARGETS` and :func:`cost`: the paper's numbers and how far a candidate's walks are from them.

Nothing here simulates; :func:`walk` runs one walk of one candidate (a top-level function, so any
process pool can run it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from tailwalker.model.command import FLAT_GAIT
from tailwalker.model.parameters import EVOLUTION_VARIANT, ModelParameters
from tailwalker.model.status import OK

DURATION = 20.0  #: s per walk; the statistics skip the first 5 s
STATS = ("status", "simulated_time_s", "steady_speed_mps", "step_length_m", "distance_m",
         "lateral_drift_m", "heading_change_rad", "min_foot_clearance_m", "realtime_factor")


@dataclass(frozen=True)
class OpenQuantity:
    """One open parameter, ``group.name`` of :class:`ModelParameters`, with its plausible bounds.

    ``searched`` False: held at its default in the search (measured to move the gait by a few per
    cent at most, docs/model.md), so the budget goes to the quantities that shape the gait."""

    group: str
    name: str
    low: float
    high: float
    why: str
    searched: bool = True

    @property
    def key(self) -> str:
        """The quantity's key in a model config, ``group.name`` (e.g. ``robot.foot_width``)."""
        return f"{self.group}.{self.name}"

    def value(self, u: float) -> float:
        """The physical value at ``u`` in [0, 1] (the search's own coordinate)."""
        return self.low + (self.high - self.low) * min(max(u, 0.0), 1.0)

    def unit(self, value: float) -> float:
        """The search coordinate of a physical value."""
        return (value - self.low) / (self.high - self.low)


OPEN_QUANTITIES: tuple[OpenQuantity, ...] = (
    OpenQuantity("robot", "foot_length", 0.22, 0.32, "the bar pivots stand 200 mm apart (h_bar) and need 10 mm of sole beyond each; 320 mm is a 150 g plate still stiff at 5 mm (h_foot)"),
    OpenQuantity("robot", "foot_width", 0.06, 0.16, "60 mm feet fall sideways under the tail's moment; 160 mm is as wide as the two feet together may be for a 50 mm hip spacing without a 100 mm overhang"),
    OpenQuantity("robot", "foot_gap", 0.0, 0.03, "the inner edges of the feet may touch (0) or leave a gap", searched=False),
    OpenQuantity("robot", "foot_offset", -0.03, 0.03, "where the bars stand on the foot: the sole may reach further forward or back"),
    OpenQuantity("robot", "tail_pivot_height", 0.0, 0.0925, "the servo sits on the torso, between the hip axes and the top at H_T (510 mm, 92.5 mm above the axes)"),
    OpenQuantity("robot", "tail_tip_mass_fraction", 0.0, 0.6, "from a uniform 700 g rod to a 420 g weight at the tip of a 280 g rod"),
    OpenQuantity("robot", "roll_stop_angle", 0.25, 0.55, "a hip end stop from 14 to 32 degrees: lower lifts the foot too little to swing, higher tips over"),
    OpenQuantity("robot", "roll_stop_stiffness", 20.0, 200.0, "a rubber bumper to a hard stop on a 50 g hip bracket"),
    OpenQuantity("robot", "roll_stop_damping", 0.1, 2.0, "bumper damping, from a springy to a dead stop"),
    OpenQuantity("actuator", "tail_kp", 10.0, 40.0, "a hobby servo's stiffness on a 0.7 kg tail: tracking error from about 0.05 to 0.01 rad", searched=False),
    OpenQuantity("actuator", "tail_kd", 0.2, 1.0, "from under- to over-damped with the tail's inertia", searched=False),
    OpenQuantity("contact", "stiffness", 1.0e4, 1.0e5, "a rubber sole: 0.24 to 0.024 mm static penetration per corner, both feet down", searched=False),
    OpenQuantity("contact", "damping", 50.0, 300.0, "a sole that does not bounce at touch-down", searched=False),
    OpenQuantity("contact", "friction", 0.5, 1.0, "rubber on wood or a lab floor", searched=False),
)

SEARCH_STEP = 2.0e-3  #: s, the solver step of the search's walks

#: the quantities the search varies, in the order of its coordinates
SEARCHED: tuple[OpenQuantity, ...] = tuple(q for q in OPEN_QUANTITIES if q.searched)

#: the zero of the ankle's q, searched beside :data:`SEARCHED` on request (``--search-zero``): with
#: theta0 from the foot, the posture Table 2's theta0 gives depends on where q reads 0
ANKLE_ZERO = OpenQuantity("actuator", "ankle_zero", -0.05, 0.15,
                          "the ankle sensor's zero, from a leg square to its foot (0) to 8.6 degrees forward; "
                          "Table 2's level-ground theta0 is then a lean of 0.05 to 0.2 rad from the foot")


def searched(search_zero: bool = False) -> tuple[OpenQuantity, ...]:
    """The quantities a search varies, in the order of its coordinates: :data:`SEARCHED`, and the
    ankle's zero when ``search_zero``."""
    return SEARCHED + ((ANKLE_ZERO,) if search_zero else ())


#: fixed in every candidate (a candidate's own values override them): the reading of eq. 1 (each
#: search gives its own), q's zero square to the foot, the torso up to H_T, the fast joint variant
FIXED: dict[str, dict[str, Any]] = {"actuator": {"ankle_reference": "gravity", "ankle_zero": 0.0},
                                    "robot": {"torso_to_h_t": True},
                                    "solver": {"variant": EVOLUTION_VARIANT}}


@dataclass(frozen=True)
class Walk:
    """One open-loop walk a candidate is scored on: constant settings, one slope."""

    name: str
    slope_deg: float
    theta0: float
    frequency: float = FLAT_GAIT.f
    stiffness: float = FLAT_GAIT.K
    damping: float = FLAT_GAIT.b
    duration: float = DURATION


#: The tail frequencies follow from the paper's own numbers: a robot that advances one step per half
#: tail period walks at speed = 2 f x step (this model does on level ground, docs/model.md), so
#: Fig. 14's 0.17 m/s with 0.12 m steps on level ground is f = 0.71 Hz and 0.08 m/s with 0.08 m steps
#: on 8 degrees is f = 0.5 Hz: the two ends of Table 2's 0.5-0.7 Hz.
WALKS: tuple[Walk, ...] = (
    Walk("flat", 0.0, 0.06, frequency=0.7),
    Walk("up8", 8.0, 0.10, frequency=0.5),
    Walk("up8-low", 8.0, 0.06, frequency=0.5),
)


@dataclass(frozen=True)
class Target:
    """A paper number and how close a candidate must come to it (the cost's unit)."""

    value: float
    tolerance: float
    source: str


#: the paper's gait numbers (section 6, Fig. 14, Table 2) the cost compares against
TARGETS: dict[str, Target] = {
    "flat_speed": Target(0.17, 0.01, "Fig. 14a: 0.17 m/s on level ground"),
    "flat_step": Target(0.12, 0.005, "Fig. 14b: steps of 0.12 m at the start of the trial (level)"),
    "up8_speed": Target(0.08, 0.01, "Fig. 14a: 0.08 m/s on 8 degrees"),
    "up8_step": Target(0.08, 0.005, "Fig. 14b: steps of 0.08 m at the end of the trial (8 degrees)"),
    "split": Target(0.8, 0.1, "Table 2: on 8 degrees theta0 <= 0.07 walks clearly worse than 0.07-0.12 (at most 0.8 of its speed)"),
    "drift": Target(0.05, 0.01, "section 2.1: no joint to turn, so it walks straight (lateral drift < 5 % of the distance)"),
    "heading": Target(math.radians(5.0), math.radians(1.0), "section 2.1: heading change < 5 degrees"),
}
FALL_PENALTY = 100.0  #: cost of a walk that falls or fails, plus as much again for the time it missed


def candidate(u: Mapping[str, float] | list[float], reading: str = "gravity",
              engine: str = "exudyn") -> dict[str, dict[str, Any]]:
    """Model overrides (group -> {name: value}) of a point of the search: a list of coordinates in
    [0, 1] in :data:`SEARCHED` order, or a mapping ``group.name`` -> physical value; ``reading`` is
    the reading of eq. 1 every candidate has (``actuator.ankle_reference``: gravity or foot), and
    ``engine`` the engine its walks run in (named in the overrides only when not Exudyn, so a
    calibration folder made in Exudyn keeps its results' keys)."""
    values = (dict(zip((q.key for q in SEARCHED), (q.value(x) for q, x in zip(SEARCHED, u))))
              if not isinstance(u, Mapping) else dict(u))
    groups: dict[str, dict[str, Any]] = {g: dict(v) for g, v in FIXED.items()}
    groups["actuator"]["ankle_reference"] = reading
    if engine != "exudyn":
        groups["solver"] = {**groups.get("solver", {}), "engine": engine}
    for key, value in values.items():
        group, name = key.split(".")
        groups.setdefault(group, {})[name] = float(value)
    return groups


def walk(overrides: dict[str, dict[str, Any]], walk_spec: dict[str, Any], tail_direction: float = 1.0,
         staircase: tuple[float, ...] = ()) -> dict[str, Any]:
    """One walk (the fields of a :class:`Walk`) by the robot ``overrides``; its statistics
    (:data:`STATS`). With ``staircase`` (theta0 per 5 s step) the walk climbs the paper's 0-8 degree
    staircase instead of its constant slope."""
    from tailwalker.model.run import run
    from tailwalker.model.command import GaitCommand
    from tailwalker.model.slope import SlopeProfile

    w = Walk(**walk_spec)
    params = ModelParameters().replace(**overrides)
    if staircase:
        plan = lambda t: GaitCommand(w.frequency, w.stiffness, staircase[min(int(t // 5.0), 4)], w.damping)  # noqa: E731
        slope = SlopeProfile.staircase([0, 2, 4, 6, 8], 5.0)
    else:
        plan, slope = GaitCommand(w.frequency, w.stiffness, w.theta0, w.damping).checked(), SlopeProfile.constant(math.radians(w.slope_deg))
    result = run(params, plan, slope, w.duration, tail_direction=tail_direction)
    return {k: result.summary[k] for k in STATS}


def _finite(x: Any) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)


def terms(stats: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """Each part of the cost, in units of its target's tolerance, squared (0 when a bound holds)."""
    out: dict[str, float] = {"falls": fall_cost(stats)}

    def sq(x: float) -> float:
        return x * x

    def near(key: str, value: Any) -> float:
        t = TARGETS[key]
        return sq((value - t.value) / t.tolerance) if _finite(value) else sq(t.value / t.tolerance)

    flat, up8, low = stats["flat"], stats["up8"], stats["up8-low"]
    out["flat_speed"] = near("flat_speed", flat.get("steady_speed_mps"))
    out["flat_step"] = near("flat_step", flat.get("step_length_m"))
    out["up8_speed"] = near("up8_speed", up8.get("steady_speed_mps"))
    out["up8_step"] = near("up8_step", up8.get("step_length_m"))
    v_low, v_high = low.get("steady_speed_mps"), up8.get("steady_speed_mps")
    split = TARGETS["split"]
    if low.get("status") != OK or not _finite(v_low) or not _finite(v_high) or v_high <= 0:
        out["split"] = 0.0  # the low setting falls or stalls: clearly worse (its fall is not penalised)
    else:
        out["split"] = sq(max(v_low / v_high - split.value, 0.0) / split.tolerance)
    d, h = flat.get("distance_m"), flat.get("heading_change_rad")
    drift, heading = TARGETS["drift"], TARGETS["heading"]
    ratio = abs(flat.get("lateral_drift_m", 0.0)) / d if _finite(d) and d > 0.05 else 1.0
    out["drift"] = sq(max(ratio - drift.value, 0.0) / drift.tolerance)
    out["heading"] = sq(max(abs(h) - heading.value, 0.0) / heading.tolerance) if _finite(h) else 0.0
    return out


def fall_cost(stats: Mapping[str, Mapping[str, Any]]) -> float:
    """What falls cost: every walk but the one the split wants to be worse (``up8-low``)."""
    total = 0.0
    for w in WALKS:
        s = stats[w.name]
        if w.name != "up8-low" and s.get("status") != OK:
            t = s.get("simulated_time_s") if _finite(s.get("simulated_time_s")) else 0.0
            total += FALL_PENALTY * (2.0 - t / w.duration)
    return total


def cost(stats: Mapping[str, Mapping[str, Any]]) -> float:
    """The calibration's cost of one candidate from its walks' statistics (lower is better)."""
    return float(sum(terms(stats).values()))
