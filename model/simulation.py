"""Stepping the Exudyn biped in time, with inputs that may change at every step.

:class:`BipedSimulation` owns one Exudyn system and its implicit solver. The solver is initialised
once and then advanced with ``SolveSteps`` to successive end times, so its state (step size, Jacobian,
contact data) carries across steps: an outer loop (a fixed schedule, or the co-simulation loop
driving a controller) can change the ankle springs, the tail frequency and the slope between
any two steps without restarting anything.

The tail servo's reference follows :class:`~.tail.TailReference` continuously inside the solver (a
symbolic user function), so no Python runs within a communication step. A fall or a solver failure
never raises: it sets :attr:`status` and the run stops. What can be read off the state
(bodies, ankles, tail, roll) is in :mod:`.readings`, the solver's settings and counts in
:mod:`.solver`, the recording of a run in :mod:`.recording`.
"""
from __future__ import annotations

import math
import time

import exudyn as exu

from .ankle import ankle_spring
from .command import GaitCommand, GaitInputs
from .builder import build, set_slope
from .geometry import SIDES, static_lean
from .parameters import ModelParameters
from .readings import BipedReadings
from .solver import StepCounts, quiet, solver_settings
from .status import OK, SOLVER_FAILED
from .tail import TailReference

_OUT = exu.OutputVariableType


class BipedSimulation(GaitInputs, BipedReadings):
    """One robot in one Exudyn system, advanced step by step.

    ``command`` sets the ankle springs and tail frequency at the start (and the standing lean:
    the robot starts at rest in the static equilibrium of :func:`~.geometry.static_lean` on the
    start slope, tail centred). ``tail_direction`` = -1 starts the tail to the other side;
    ``tail_phase`` = pi/2 with frequency 0 holds the tail to one side (after its ramp).
    """

    def __init__(self, params: ModelParameters, command: GaitCommand, slope: float = 0.0,
                 tail_direction: float = 1.0, tail_phase: float = 0.0) -> None:
        self.params = params
        self._command = GaitCommand(*command).checked()
        self.slope = slope
        self.status = OK
        self.message = ""
        self.tail = TailReference(amplitude=params.actuator.tail_amplitude,
                                  ramp_time=params.actuator.tail_ramp_time, direction=tail_direction,
                                  frequency=command.f, phase0=tail_phase)
        self.container = exu.SystemContainer()
        self.mbs = self.container.AddSystem()
        self._reading = (params.actuator.ankle_reference, params.actuator.ankle_split)
        self._zero = params.actuator.ankle_zero
        spring = self._spring = ankle_spring(*self._reading, command.K, command.theta0, command.b, slope,
                                             self._zero)
        lean = static_lean(params.robot, spring.stiffness, spring.rest_angle, slope)
        self.handles = build(self.mbs, params, lean, spring.rest_angle, spring.stiffness, spring.damping, self.tail, slope)
        self.mbs.Assemble()
        self.settings = solver_settings(params)
        self.solver = exu.MainSolverImplicitSecondOrder()
        self._nodes = {name: self.mbs.GetObject(obj)["nodeNumber"] for name, obj in self.handles.bodies.items()}
        self._servo = self.handles.tail_servo
        self._torso_node = self._nodes["torso"]
        node = self.mbs.GetNode(self._torso_node)
        if node["nodeType"] != "RigidBodyEP":
            raise TypeError(f"torso node type {node['nodeType']!r}: the fall check expects Euler parameters (RigidBodyEP)")
        self._torso_reference = [float(v) for v in node["referenceCoordinates"]]
        self._springs = tuple(self.handles.ankle_springs[side] for side in SIDES)
        self._kff = self.handles.tail_inertia if params.actuator.tail_feedforward else 0.0
        self.time = 0.0
        self.wall_time = 0.0
        self._counts = StepCounts()
        with quiet():
            ok = self.solver.InitializeSolver(self.mbs, self.settings)
        self._it = self.solver.it  # a view of the solver's own counters (no copy): kept for the step loop
        self._step_size = params.solver.step_size
        x, _, z, _ = self._torso_state()
        #: (x, z) of the torso at the end of the last successful step [m]: where a run that ends in a
        #: solver failure got to (the failed state itself is not a physical one)
        self.torso_ground_position = (x, z)
        if not ok:
            self._fail("the solver could not be initialised")

    # ---- inputs -------------------------------------------------------------------------------
    def _set_springs(self) -> None:
        """Pass eq. 1, as :mod:`.ankle` reads it for the inputs and slope in force, to both ankles."""
        _, K, theta0, b = self._command
        spring = self._spring = ankle_spring(*self._reading, K, theta0, b, self.slope, self._zero)
        mbs = self.mbs
        for handle in self._springs:
            mbs.SetObjectParameter(handle, "stiffness", spring.stiffness)
            mbs.SetObjectParameter(handle, "damping", spring.damping)
            mbs.SetObjectParameter(handle, "offset", spring.rest_angle)

    def set_slope(self, slope: float) -> None:
        """Change the ground slope [rad] from now on (gravity is rotated)."""
        if slope != self.slope:
            self.slope = slope
            set_slope(self.mbs, self.handles, slope)
            if self._reading[0] == "gravity":  # the rest angle from the foot follows the slope
                self._set_springs()

    def _fail(self, message: str) -> None:
        self.status, self.message = SOLVER_FAILED, message

    # ---- time stepping ------------------------------------------------------------------------
    def advance_to(self, end: float) -> bool:
        """Advance to time ``end`` with the inputs as they are; False once the run has ended.

        One call is one communication step: the solver takes steps of at most ``solver.step_size``
        (smaller where contact events need it) and keeps its state for the next call.
        """
        if self.status != OK:
            return False
        self._it.endTime = end
        config = exu.config
        console = config.printToConsole
        if console:  # as quiet(), unless the caller already is
            config.printToConsole = False
        try:
            ok = self._solve()
            if ok is False:
                ok = self._retry_without_contact_step_cuts()
        finally:
            if console:
                config.printToConsole = True
        self._counts.nominal += max(int(math.ceil((end - self.time) / self._step_size - 1e-9)), 0)
        if not ok:
            self._fail(self.message or "the Newton iteration did not converge, even at the smallest step")
            return False
        return self._arrive(end)

    def _solve(self) -> bool | None:
        """One ``SolveSteps`` call to the end time already set: True if it got there, False if Exudyn
        gave up at its smallest step (the state is then the last accepted step's), None if it raised
        (a diverged Newton or a singular matrix; the state is then not usable)."""
        t_wall = time.perf_counter()
        try:
            ok = bool(self.solver.SolveSteps(self.mbs, self.settings))
        except Exception as exc:
            ok = None
            self.message = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        finally:
            self.wall_time += time.perf_counter() - t_wall
        self._counts.steps += max(int(self._it.currentStepIndex) - 1, 0)
        return ok

    def _retry_without_contact_step_cuts(self) -> bool:
        """Solve the rest of a refused communication step again, without the contacts' recommended
        step sizes, once.

        Exudyn refuses a step when a sole corner's contact state keeps switching however small the
        step, while Newton converges at every one. Without the recommended step sizes the solver
        iterates the contact state (at most ``discontinuous.maxIterations`` times) and goes on,
        Exudyn's own behaviour for contacts that give no recommendation. Only the refused
        communication step runs this way, so a run that never fails is not changed; what the retry
        did to the runs that failed is measured in docs/model.md ("Runs")."""
        disc = self.settings.timeIntegration.discontinuous  # read at every step by Exudyn, not copied
        disc.useRecommendedStepSize = False
        try:
            ok = self._solve()
        finally:
            disc.useRecommendedStepSize = True
        self._counts.retries += 1
        return bool(ok)

    def _is_up(self) -> bool:
        """False when the robot has fallen: hips too low, torso rolled too far, legs leaning too far."""
        fall = self.params.fall
        x, height, z, roll = self._torso_state()
        self.torso_ground_position = (x, z)  # only a solved state gets here
        if not (height >= fall.min_hip_height and abs(roll) <= fall.max_roll):  # NaN fails too
            return False
        for spring in self._springs:
            if not abs(self.mbs.GetObjectOutput(spring, _OUT.Rotation)) <= fall.max_pitch:
                return False
        return True

    def _torso_state(self) -> tuple[float, float, float, float]:
        """(x, y, z) of the torso [m] and :meth:`roll` [rad]; all NaN if the state is not finite.

        The fall check runs this after every communication step, so it reads the torso's node
        coordinates in one call (position and Euler parameters, each reference plus displacement)
        rather than its position and rotation matrix in two; the position is the sum Exudyn's own
        position output forms, so it is the same number."""
        c = self.mbs.GetNodeOutput(self._torso_node, _OUT.Coordinates).tolist()
        r = self._torso_reference
        e0, e1, e2, e3 = r[3] + c[3], r[4] + c[4], r[5] + c[5], r[6] + c[6]
        x, y, z = r[0] + c[0], r[1] + c[1], r[2] + c[2]
        if not math.isfinite(x + y + z + e0 + e1 + e2 + e3):
            return math.nan, math.nan, math.nan, math.nan
        # the torso's up axis is column 1 of its rotation matrix: R[2][1] and R[1][1] from the parameters,
        # in the form Exudyn's RotationMatrix output uses (they differ from others by the norm's error)
        return x, y, z, math.atan2(2 * (e2 * e3 + e0 * e1), 1 - 2 * (e1 * e1 + e3 * e3))

    @property
    def body_masses(self) -> dict[str, float]:
        """Body name -> mass [kg], in the order the bodies were built."""
        return self.handles.masses

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second spent stepping so far."""
        return self.time / self.wall_time if self.wall_time > 0 else float("nan")

    def solver_statistics(self) -> dict[str, int]:
        """The solver's counts since the start (:meth:`~.solver.StepCounts.statistics`;
        ``contact_retries`` are the steps :meth:`_retry_without_contact_step_cuts` solved again)."""
        return self._counts.statistics(self.solver.it)
