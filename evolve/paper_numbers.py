"""The paper's numbers, each with the section, table or figure it comes from: the one place the
report's claims, the studies' figures, the evolution's fitness figure (the plateau) and the tests
read them from.

Slopes are in degrees as the paper gives them (they are compared with the studies' tables, which
are in degrees too); everything else is SI.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from tailwalker.controller.outputs import OutputRanges


@dataclass(frozen=True)
class PaperNumber:
    """One number the paper reports: its value, unit, what it measures and where it is stated."""

    value: float
    unit: str
    what: str
    where: str

    def text(self, digits: int | None = None) -> str:
        """The value with its unit, e.g. ``0.17 m/s``."""
        v = f"{self.value:.{digits}f}" if digits is not None else f"{self.value:g}"
        return f"{v} {self.unit}".strip()


TRIAL_DURATION = PaperNumber(25.0, "s", "duration of the evolution's trial", "section 5")
TRIAL_SLOPE_STEP = PaperNumber(2.0, "deg", "slope step of the trial's staircase, every 5 s", "section 5")
TRIAL_FIRST_SLOPE = PaperNumber(0.0, "deg", "first slope of the trial's staircase", "section 5")
TRIAL_LAST_SLOPE = PaperNumber(8.0, "deg", "last slope of the trial's staircase", "section 5")
POPULATION = PaperNumber(20, "", "genomes per generation", "section 4.3")
GENERATIONS = PaperNumber(70, "", "generations of the evolution", "section 6, Fig. 10")
PLATEAU = PaperNumber(3.0, "m", "best fitness (eq. 15) on its plateau", "section 6, Fig. 10")
PLATEAU_GENERATION = PaperNumber(59, "", "generation the plateau begins after", "section 6, Fig. 10")
SPEED_LEVEL = PaperNumber(0.17, "m/s", "average speed on level ground", "section 6, Fig. 14a")
SPEED_LAST_SLOPE = PaperNumber(0.08, "m/s", "average speed on the 8 deg step", "section 6, Fig. 14a")
STEP_START = PaperNumber(0.12, "m", "step length at the start of the trial", "section 6, Fig. 14b")
STEP_END = PaperNumber(0.08, "m", "step length at the end of the trial (8 deg)", "section 6, Fig. 14b")
SLOPE_UP = PaperNumber(12.0, "deg", "steepest constant slope walked up", "section 6")
SLOPE_DOWN = PaperNumber(-2.0, "deg", "steepest constant slope walked down", "section 6")
START_UP = PaperNumber(10.0, "deg", "steepest slope started on (not 12 deg)", "section 6")
START_DOWN = PaperNumber(-2.0, "deg", "steepest downhill slope started on", "section 6")
SCENARIO_A_DURATION = PaperNumber(35.0, "s", "scenario A: from 10 deg, 2 deg less every 5 s, down to -2", "Fig. 18a")
SCENARIO_B_DURATION = PaperNumber(40.0, "s", "scenario B: from -2 deg, 2 deg more every 5 s, up to 12", "Fig. 18b")
#: Table 2: ranges of the constant parameters that walk up the constant slopes (theta0 per slope band);
#: the ranges themselves are the controller's default output ranges (controller/outputs.py), split at 6 deg
_TABLE_2 = OutputRanges()
TABLE_2 = {"f": _TABLE_2.f, "K": _TABLE_2.K, "b": _TABLE_2.b, "theta0_0_6": (_TABLE_2.theta0[0], 0.07),
           "theta0_6_8": (0.07, _TABLE_2.theta0[1])}
TABLE_2_WHERE = "section 6, Table 2"

#: every single number above, for listings and tests
NUMBERS: tuple[PaperNumber, ...] = (
    TRIAL_DURATION, TRIAL_SLOPE_STEP, TRIAL_FIRST_SLOPE, TRIAL_LAST_SLOPE, POPULATION, GENERATIONS, PLATEAU,
    PLATEAU_GENERATION, SPEED_LEVEL, SPEED_LAST_SLOPE, STEP_START, STEP_END, SLOPE_UP, SLOPE_DOWN, START_UP,
    START_DOWN, SCENARIO_A_DURATION, SCENARIO_B_DURATION)

#: how close a measured speed or step length must come to the paper's to count as holding (our rule):
#: one-sided, a floor at the paper's value less this fraction, with no ceiling
TOLERANCE = 0.2


def within(measured: float | None, paper: PaperNumber) -> bool:
    """Whether a speed or step length reaches the paper's value less :data:`TOLERANCE` (or more).

    One-sided, deliberately: a floor, not a band. 0.122 m/s on 8 degrees holds against the paper's
    0.08 m/s as 0.064 does; the report and the claims grid state the rule (studies/claims.py
    ``FLOOR_RULE``) and each such claim's row names its floor."""
    return measured is not None and measured == measured and measured >= paper.value * (1 - TOLERANCE)


def is_paper_trial(trial: Mapping[str, Any]) -> bool:
    """Whether a run's ``[trial]`` table (as its config records it) scores genomes on the paper's
    trial alone: the ``paper`` scenario at its own 25 s, no other profile. Only such runs are
    compared with the paper's fitness."""
    duration = trial.get("duration")
    return (trial.get("scenario", "paper") == "paper" and not trial.get("extra_scenarios")
            and (duration is None or duration == TRIAL_DURATION.value))
