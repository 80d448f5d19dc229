"""The plant FMU's variables: one table that both the Python slave and the exported modelDescription use.

The plant is the Exudyn biped (:class:`~tailwalker.model.simulation.BipedSimulation`). Its inputs are
the four quantities the controller sets (f, K, theta0, b) and, when ``slope_source`` says so, the
ground slope; its outputs are what a master or another tool needs to close the loop or score a walk
(paper eq. 15 distance, the tail's power of eq. 16's integrand). Value references are the rows' order
(pythonfmu numbers variables as they are registered), so the table fixes them.
"""
from __future__ import annotations

from dataclasses import dataclass

from tailwalker.model.command import GaitCommand
from tailwalker.model.status import FELL, OK, SOLVER_FAILED

#: The model identifier (binary and FMU name).
PLANT_IDENTIFIER = "tailwalker_plant"

#: status output: how the walk stands (the strings are BipedSimulation's statuses)
STATUS_CODES = {OK: 0, FELL: 1, SOLVER_FAILED: 2}
#: slope_source parameter: where the ground slope comes from
SLOPE_FROM_SCENARIO, SLOPE_FROM_INPUT = 0, 1

#: SI base-unit exponents of the units the plant's variables use (FMI UnitDefinitions).
PLANT_UNITS: dict[str, dict[str, int]] = {
    "s": {"s": 1},
    "m": {"m": 1},
    "rad": {"rad": 1},
    "Hz": {"s": -1},
    "N.m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
    "W": {"kg": 1, "m": 2, "s": -3},
    "J": {"kg": 1, "m": 2, "s": -2},
}


@dataclass(frozen=True)
class PlantVariable:
    """One scalar variable of the plant FMU (the attribute of the slave is its name)."""

    name: str
    type: str          #: "Real", "Integer" or "String"
    causality: str     #: input | output | parameter
    variability: str   #: continuous | discrete | fixed
    description: str
    unit: str | None = None


_ROWS = (
    ("f", "Real", "input", "continuous", "Hz", "tail oscillation frequency, paper eq. 2 (held over each step)"),
    ("K", "Real", "input", "continuous", "N.m/rad", "ankle spring stiffness, paper eq. 1 (held over each step)"),
    ("theta0", "Real", "input", "continuous", "rad", "ankle spring rest angle, paper eq. 1 (held over each step)"),
    ("b", "Real", "input", "continuous", "N.m.s/rad", "ankle damping, paper eq. 1 (held over each step)"),
    ("slope_in", "Real", "input", "continuous", "rad",
     "ground slope, used when slope_source = 1 (held over each step)"),
    ("slope_source", "Integer", "parameter", "fixed", None,
     "where the ground slope comes from: 0 the scenario parameter, 1 the slope_in input"),
    ("scenario", "String", "parameter", "fixed", None,
     "slope profile when slope_source = 0: a built-in scenario name (paper, paper-reversed, constant:<degrees>, "
     "scenario-a, scenario-b) or a JSON scenario table {name, duration, times, slopes_deg, interpolation}"),
    ("slope", "Real", "output", "continuous", "rad", "ground slope in force from this time on"),
    ("torso_x", "Real", "output", "continuous", "m", "torso (hip centre) position x, forward"),
    ("torso_y", "Real", "output", "continuous", "m", "torso (hip centre) position y, up from the ground plane"),
    ("torso_z", "Real", "output", "continuous", "m", "torso (hip centre) position z, lateral"),
    ("hip_height", "Real", "output", "continuous", "m",
     "height of the hip axes above the ground (torso_y: the slope rotates gravity, the ground stays y = 0); "
     "the fall check's hip height"),
    ("roll", "Real", "output", "continuous", "rad", "frontal roll of the torso"),
    ("distance", "Real", "output", "continuous", "m",
     "paper eq. 15: straight-line ground-plane distance of the torso from its start to the last solved state"),
    ("progress", "Real", "output", "continuous", "m", "signed forward progress of the torso, x - x(0)"),
    ("tail_power", "Real", "output", "continuous", "W", "tail servo power tau * qdot (integrand of paper eq. 16)"),
    ("tail_energy", "Real", "output", "continuous", "J",
     "paper eq. 16: integral of |tail power| over the communication points (trapezoidal)"),
    ("plant_time", "Real", "output", "continuous", "s", "time the biped has been simulated to (stops at a fall)"),
    ("status", "Integer", "output", "discrete", None, "0 walking, 1 fell, 2 the solver failed; the plant then stops"),
)

#: Every variable, in value-reference order.
PLANT_VARIABLES: tuple[PlantVariable, ...] = tuple(
    PlantVariable(name=n, type=t, causality=c, variability=v, unit=u, description=d) for n, t, c, v, u, d in _ROWS)
#: The command inputs: the gait command's fields, by name (f, K, theta0, b).
COMMAND_INPUTS: tuple[str, ...] = GaitCommand._fields
