"""What can be read off the biped's state at the current time without changing it: bodies, sole
corners, ankles, tail, the torso's roll and heading. The recording, the plant FMU and the tests read
the simulation through these.

:class:`PoseReadings` derives what follows from the bodies' poses alone (sole corners, roll,
heading), so every engine shares it; :class:`BipedReadings` adds Exudyn's own readings."""
from __future__ import annotations

import math

import exudyn as exu
import numpy as np

from .ankle import AnkleSpring
from .builder import BipedHandles
from .parameters import ModelParameters
from .tail import TailReference

_OUT = exu.OutputVariableType


class PoseReadings:
    """Readings that follow from the bodies' poses: an engine provides :meth:`body_position` and
    :meth:`body_rotation` (of each body's reference point: the node Exudyn builds it on)."""

    params: ModelParameters

    def body_position(self, name: str) -> np.ndarray:
        raise NotImplementedError

    def body_rotation(self, name: str) -> np.ndarray:
        raise NotImplementedError

    def foot_corner_heights(self, side: int) -> np.ndarray:
        """Heights above the ground of the four sole corners of one foot."""
        robot = self.params.robot
        name = "foot_left" if side < 0 else "foot_right"
        p, R = self.body_position(name), self.body_rotation(name)
        corners = np.array([[cx * robot.foot_length / 2, -robot.h_foot / 2, cz * robot.foot_width / 2]
                            for cx in (-1, 1) for cz in (-1, 1)])
        return p[1] + corners @ R[1, :]

    def roll(self) -> float:
        """Roll of the torso about x [rad]: positive when its top leans toward +z."""
        return self.roll_and_heading()[0]

    def roll_and_heading(self) -> tuple[float, float]:
        """:meth:`roll`, and the heading of the torso in the ground plane [rad] (the angle of its
        forward axis from +x, positive when it turns toward +z, the robot's right), from one read of
        the torso's rotation."""
        R = self.body_rotation("torso")
        return math.atan2(R[2, 1], R[1, 1]), math.atan2(R[2, 0], R[0, 0])


class BipedReadings(PoseReadings):
    """The readings of :class:`~.simulation.BipedSimulation`, from the Exudyn system it owns and the
    inputs in force (the ankle spring, the tail's reference)."""

    mbs: exu.MainSystem
    handles: BipedHandles
    tail: TailReference
    time: float
    _nodes: dict[str, int]   #: body name -> its node
    _servo: int              #: the tail servo's connector
    _spring: AnkleSpring     #: what each ankle's spring holds now
    _kff: float              #: the tail servo's feed-forward inertia (0 without feed-forward)

    def body_position(self, name: str) -> np.ndarray:
        return self.mbs.GetNodeOutput(self._nodes[name], _OUT.Position)

    def body_velocity(self, name: str) -> np.ndarray:
        return self.mbs.GetNodeOutput(self._nodes[name], _OUT.Velocity)

    def body_rotation(self, name: str) -> np.ndarray:
        return self.mbs.GetNodeOutput(self._nodes[name], _OUT.RotationMatrix).reshape(3, 3)

    def ankle(self, side: int) -> tuple[float, float, float]:
        """(q, qdot, torque) of one ankle: q the joint angle from the foot, the torque eq. 1's as
        :mod:`.ankle` reads it (:meth:`~.ankle.AnkleSpring.torque`) with the spring in force."""
        handle = self.handles.ankle_springs[side]
        q = self.mbs.GetObjectOutput(handle, _OUT.Rotation)
        qd = self.mbs.GetObjectOutput(handle, _OUT.AngularVelocityLocal)
        return q, qd, self._spring.torque(q, qd)

    def tail_state(self) -> tuple[float, float, float, float]:
        """(q, qdot, q_ref, servo torque on the tail) of the tail joint."""
        q = self.mbs.GetObjectOutput(self._servo, _OUT.Rotation)
        qd = self.mbs.GetObjectOutput(self._servo, _OUT.AngularVelocityLocal)
        qr, qdr, qddr = self.tail.reference(self.time)
        a = self.params.actuator
        torque = a.tail_kp * (qr - q) + a.tail_kd * (qdr - qd) + self._kff * qddr
        return q, qd, qr, torque

    def body_angular_velocity(self, name: str) -> np.ndarray:
        """Angular velocity of a body [rad/s], in the world frame (read-only: the energy balance)."""
        return self.mbs.GetNodeOutput(self._nodes[name], _OUT.AngularVelocity)

    def contact_objects(self) -> list[int]:
        """The sole corners' contact objects in build order (left foot's four corners, then the
        right's, each as :func:`~.builder._sole_contacts` makes them); found once by their type."""
        found = getattr(self, "_contact_objects", None)
        if found is None:
            mbs = self.mbs
            found = [i for i in range(mbs.systemData.NumberOfObjects())
                     if mbs.GetObject(i)["objectType"].startswith("Contact")]
            self._contact_objects = found
        return found

    def contact_forces(self) -> np.ndarray:
        """(8, 7): per sole corner its gap [m] (negative while the sphere penetrates the ground), the
        contact force on the foot [N] (applied at the sphere's centre) and the torque on the foot
        [N m] (friction acting at the contact point), world frame, as Exudyn computes them at the
        current state. Exudyn's ``Torque`` output is the torque it adds to the equations' left-hand
        side, so the torque on the foot is its negative (tests/test_energy.py checks it against the
        force's arm). Read-only: the energy balance."""
        mbs = self.mbs
        return np.array([[mbs.GetObjectOutput(i, _OUT.DisplacementLocal), *mbs.GetObjectOutput(i, _OUT.Force),
                          *(-mbs.GetObjectOutput(i, _OUT.Torque))] for i in self.contact_objects()])
