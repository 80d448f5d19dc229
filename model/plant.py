"""The plant interface: what a loop needs of a simulated biped, whatever engine simulates it.

A plant starts at rest in the static equilibrium of the start slope (tail centred), takes a gait
command (f, K, theta0, b) and a slope between any two communication steps, advances to a time,
says how the run stands (``status``: ok, fell, solver-failed) and can be read without being
changed (bodies, sole corners, ankles, tail, roll and heading). The open-loop run
(:mod:`.run`), the co-simulation loop with a controller, the recording (:mod:`.recording`) and
the plant FMU use nothing else, so a second engine is one more class behind :func:`open_plant`:

- ``exudyn``: :class:`~.simulation.BipedSimulation`, the reference (redundant or minimal joints);
- ``mujoco``: :class:`~.mujoco_simulation.MujocoBiped`, the same robot generated from the same
  parameters for fast screening (docs/model.md, MuJoCo).
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from .command import GaitCommand
from .parameters import ModelParameters


@runtime_checkable
class Plant(Protocol):
    """One simulated biped, advanced one communication step at a time."""

    params: ModelParameters
    time: float                                   #: simulated time [s]
    slope: float                                  #: ground slope in force [rad]
    status: str                                   #: ok, fell or solver-failed (:mod:`.status`)
    message: str                                  #: why a run stopped ('' while it goes on)
    wall_time: float                              #: wall seconds spent inside the engine's stepping
    #: (x, z) of the torso at the end of the last successful step [m]: eq. 15's end point
    torso_ground_position: tuple[float, float]

    def apply(self, command: GaitCommand) -> None:
        """Set the ankle springs and the tail frequency from now on."""

    @property
    def command(self) -> GaitCommand:
        """The gait command in force now."""

    def set_slope(self, slope: float) -> None:
        """Change the ground slope [rad] from now on."""

    def advance_to(self, end: float) -> bool:
        """Advance to time ``end`` [s]; False once the run has ended (a fall, a failed step)."""

    def solver_statistics(self) -> dict[str, int]:
        """The engine's step counts since the start."""

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall second spent stepping."""

    @property
    def body_masses(self) -> dict[str, float]:
        """Body name -> mass [kg], in a fixed order (the recording's centre of mass)."""

    def body_position(self, name: str) -> np.ndarray:
        """Position of a body's reference point [m] (the same point in every engine)."""

    def body_velocity(self, name: str) -> np.ndarray:
        """Velocity of that point [m/s]."""

    def body_rotation(self, name: str) -> np.ndarray:
        """Rotation matrix of a body (3 x 3), identity in the upright reference configuration."""

    def foot_corner_heights(self, side: int) -> np.ndarray:
        """Heights of one foot's four sole corners above the ground [m]."""

    def ankle(self, side: int) -> tuple[float, float, float]:
        """(q, qdot, torque) of one ankle (q from the foot, torque eq. 1 as read)."""

    def tail_state(self) -> tuple[float, float, float, float]:
        """(q, qdot, q_ref, servo torque) of the tail joint."""

    def roll(self) -> float:
        """Roll of the torso about x [rad]."""

    def roll_and_heading(self) -> tuple[float, float]:
        """Roll and heading of the torso [rad]."""


def open_plant(params: ModelParameters, command: GaitCommand, slope: float = 0.0,
               tail_direction: float = 1.0, tail_phase: float = 0.0) -> Plant:
    """The biped of ``params`` in the engine ``params.solver.engine``, at rest on ``slope`` [rad] with
    ``command`` in force (``tail_direction`` -1 starts the tail to the other side; ``tail_phase``
    pi/2 with f = 0 holds it to one side)."""
    if params.solver.engine == "mujoco":
        from .mujoco_simulation import MujocoBiped

        return MujocoBiped(params, command, slope=slope, tail_direction=tail_direction, tail_phase=tail_phase)
    from .simulation import BipedSimulation

    return BipedSimulation(params, command, slope=slope, tail_direction=tail_direction, tail_phase=tail_phase)
