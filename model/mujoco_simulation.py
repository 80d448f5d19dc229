"""Stepping the MuJoCo biped (:mod:`.mujoco_model`) behind the plant interface (:mod:`.plant`).

The same start as the Exudyn biped: at rest in the static equilibrium of :func:`~.geometry.static_lean`
on the start slope, tail centred, soles at the static penetration of the corner contacts. Each
communication step runs MuJoCo's ``implicitfast`` integrator at ``solver.step_size``; before each
of its steps the tail servo's command and the roll stop's torque are set from the state, the only
Python inside a communication step. The fall check is Exudyn's (:class:`~.parameters.FallCriteria`,
after every communication step); a state that is no longer finite is a solver failure.

MuJoCo is deterministic for one build and one machine, so a run replays to the bit with the same
``mujoco`` version (recorded as ``mujoco`` in every summary and checkpoint).
"""
from __future__ import annotations

import math
import time

import numpy as np

from .ankle import ankle_spring
from .builder import ROLL_STOP_RAMP, sole_height, tail_pivot_inertia
from .command import GaitCommand, GaitInputs
from .geometry import SIDE_NAMES, SIDES, gravity_vector, static_lean
from .mujoco_model import ANKLE_JOINT, ROLL_STOP_JOINT, TAIL_JOINT, mjcf
from .parameters import ModelParameters
from .readings import PoseReadings
from .status import OK, SOLVER_FAILED
from .tail import TailReference


def load_mujoco():
    """The ``mujoco`` module, or an error that says how to install it."""
    try:
        import mujoco
    except ImportError:
        raise ValueError("solver.engine = 'mujoco' needs the mujoco package: pip install -e \".[mujoco]\"") from None
    return mujoco


class MujocoBiped(GaitInputs, PoseReadings):
    """One robot in one MuJoCo model and data, advanced step by step (see :class:`~.plant.Plant`)."""

    def __init__(self, params: ModelParameters, command: GaitCommand, slope: float = 0.0,
                 tail_direction: float = 1.0, tail_phase: float = 0.0) -> None:
        mj = self._mj = load_mujoco()
        self.params = params
        self.status, self.message = OK, ""
        self.slope = slope
        self.time = 0.0
        self.wall_time = 0.0
        self._steps = 0
        robot, actuator = params.robot, params.actuator
        self.tail = TailReference(amplitude=actuator.tail_amplitude, ramp_time=actuator.tail_ramp_time,
                                  direction=tail_direction, frequency=command.f, phase0=tail_phase)
        self.model = mj.MjModel.from_xml_string(mjcf(params, sole_height(params, slope)))
        self.data = mj.MjData(self.model)
        m = self.model
        self._h = m.opt.timestep
        body = lambda name: mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, name)  # noqa: E731
        joint = lambda name: mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, name)  # noqa: E731
        names = ["foot_left", "rear_bar_left", "front_bar_left", "top_left",
                 "foot_right", "rear_bar_right", "front_bar_right", "top_right", "torso", "paral", "tail"]
        self._bodies = {n: body(n) for n in names}  # Exudyn's build order, so the masses sum alike
        self._masses = {n: float(m.body_mass[i]) for n, i in self._bodies.items()}
        self._ankles = {side: joint(ANKLE_JOINT[side]) for side in SIDES}
        self._ankle_q = {side: int(m.jnt_qposadr[j]) for side, j in self._ankles.items()}
        self._ankle_v = {side: int(m.jnt_dofadr[j]) for side, j in self._ankles.items()}
        tail = joint(TAIL_JOINT)
        self._tail_q, self._tail_v = int(m.jnt_qposadr[tail]), int(m.jnt_dofadr[tail])
        roll = joint(ROLL_STOP_JOINT)
        self._roll_q, self._roll_v = int(m.jnt_qposadr[roll]), int(m.jnt_dofadr[roll])
        self._kff = tail_pivot_inertia(robot) if actuator.tail_feedforward else 0.0
        self._stop = (robot.roll_stop, robot.roll_stop_angle, robot.roll_stop_stiffness, robot.roll_stop_damping,
                      robot.roll_damping)
        self._reading = (actuator.ankle_reference, actuator.ankle_split)
        self._zero = actuator.ankle_zero
        self._command = GaitCommand(*command).checked()
        self._set_springs()
        m.opt.gravity[:] = gravity_vector(slope)
        self._start(static_lean(robot, self._spring.stiffness, self._spring.rest_angle, slope))
        self.torso_ground_position = self._torso_ground()

    def _start(self, lean: float) -> None:
        """Joint angles of the standing robot sheared by ``lean`` from the foot (the torso level, its
        position that of Exudyn's start pose)."""
        mj, m, d = self._mj, self.model, self.data
        for side in SIDES:
            name = SIDE_NAMES[side]
            for joint, angle in ((f"hip_{name}", lean), (ANKLE_JOINT[side], lean), (f"front_ankle_{name}", lean)):
                d.qpos[m.jnt_qposadr[mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, joint)]] = angle
        up = np.array([math.sin(lean), math.cos(lean) - 1.0, 0.0]) * self.params.robot.l_bar
        d.qpos[0:3] = m.qpos0[0:3] + up  # the hips move with the bars' shear, the feet stay
        mj.mj_forward(m, d)

    # ---- inputs -------------------------------------------------------------------------------
    def _set_springs(self) -> None:
        """Eq. 1 as :mod:`.ankle` reads it, as the foot hinges' stiffness, rest angle and damping."""
        _, K, theta0, b = self._command
        spring = self._spring = ankle_spring(*self._reading, K, theta0, b, self.slope, self._zero)
        m = self.model
        for side, j in self._ankles.items():
            m.jnt_stiffness[j] = spring.stiffness
            m.qpos_spring[self._ankle_q[side]] = spring.rest_angle
            m.dof_damping[self._ankle_v[side]] = spring.damping

    def set_slope(self, slope: float) -> None:
        """Change the ground slope [rad] from now on (gravity is rotated)."""
        if slope != self.slope:
            self.slope = slope
            self.model.opt.gravity[:] = gravity_vector(slope)
            if self._reading[0] == "gravity":
                self._set_springs()

    # ---- time stepping ------------------------------------------------------------------------
    def advance_to(self, end: float) -> bool:
        """Advance to time ``end`` in steps of ``solver.step_size``; False once the run has ended."""
        if self.status != OK:
            return False
        mj, m, d = self._mj, self.model, self.data
        h = self._h
        n_end = int(round(end / h))
        tail, kp, kd, kff = self.tail, self.params.actuator.tail_kp, self.params.actuator.tail_kd, self._kff
        stop, lim, k_stop, d_stop, c_roll = self._stop
        rq, rv = self._roll_q, self._roll_v
        wall = time.perf_counter()
        while self._steps < n_end:
            t = self._steps * h
            qr, qdr, qddr = tail.reference(t)
            d.ctrl[0] = kp * qr + kd * qdr + kff * qddr
            if stop or c_roll:
                angle, rate = d.qpos[rq], d.qvel[rv]
                over = (max(angle - lim, 0.0) + min(angle + lim, 0.0)) if stop else 0.0
                engaged = min(abs(over) / ROLL_STOP_RAMP, 1.0)
                d.qfrc_applied[rv] = -(k_stop * over + (d_stop * engaged + c_roll) * rate)
            mj.mj_step(m, d)
            self._steps += 1
        self.wall_time += time.perf_counter() - wall
        if not np.all(np.isfinite(d.qpos)) or not np.all(np.isfinite(d.qvel)):
            self.status, self.message = SOLVER_FAILED, "the MuJoCo state is no longer finite"
            return False
        return self._arrive(end)

    def _torso_ground(self) -> tuple[float, float]:
        p = self.data.xpos[self._bodies["torso"]]
        return float(p[0]), float(p[2])

    def _is_up(self) -> bool:
        """Exudyn's fall check: hips too low, torso rolled too far, legs leaning too far."""
        fall = self.params.fall
        self.torso_ground_position = self._torso_ground()
        height = float(self.data.xpos[self._bodies["torso"]][1])
        if not (height >= fall.min_hip_height and abs(self.roll()) <= fall.max_roll):
            return False
        return all(abs(float(self.data.qpos[self._ankle_q[s]])) <= fall.max_pitch for s in SIDES)

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second spent stepping so far."""
        return self.time / self.wall_time if self.wall_time > 0 else float("nan")

    def solver_statistics(self) -> dict[str, int]:
        """MuJoCo's fixed steps taken so far."""
        return {"steps": self._steps}

    # ---- readings -----------------------------------------------------------------------------
    @property
    def body_masses(self) -> dict[str, float]:
        return self._masses

    def body_position(self, name: str) -> np.ndarray:
        return self.data.xpos[self._bodies[name]].copy()

    def _velocity(self, name: str) -> np.ndarray:
        """(angular, linear) velocity of a body's frame origin in the world frame."""
        mj = self._mj
        v = np.zeros(6)
        mj.mj_objectVelocity(self.model, self.data, mj.mjtObj.mjOBJ_XBODY, self._bodies[name], v, 0)
        return v

    def body_velocity(self, name: str) -> np.ndarray:
        return self._velocity(name)[3:]

    def body_rotation(self, name: str) -> np.ndarray:
        return self.data.xmat[self._bodies[name]].reshape(3, 3).copy()

    def body_angular_velocity(self, name: str) -> np.ndarray:
        """Angular velocity of a body [rad/s], in the world frame (read-only: the energy balance)."""
        return self._velocity(name)[:3]

    def constraint_power(self) -> float:
        """Power of all constraint forces on the robot [W]: the contacts and the loop-closing
        ``connect`` equalities, ``qfrc_constraint . qvel`` (the forces of the step just taken, the
        velocity it reached: semi-implicit Euler moves each step by h qvel). Read-only: the energy
        balance."""
        return float(self.data.qfrc_constraint @ self.data.qvel)

    def ankle(self, side: int) -> tuple[float, float, float]:
        """(q, qdot, torque) of one ankle: q the foot hinge's angle, the torque eq. 1's as read."""
        q, qd = float(self.data.qpos[self._ankle_q[side]]), float(self.data.qvel[self._ankle_v[side]])
        return q, qd, self._spring.torque(q, qd)

    def tail_state(self) -> tuple[float, float, float, float]:
        """(q, qdot, q_ref, servo torque on the tail) of the tail joint."""
        q, qd = float(self.data.qpos[self._tail_q]), float(self.data.qvel[self._tail_v])
        qr, qdr, qddr = self.tail.reference(self.time)
        a = self.params.actuator
        return q, qd, qr, a.tail_kp * (qr - q) + a.tail_kd * (qdr - qd) + self._kff * qddr
