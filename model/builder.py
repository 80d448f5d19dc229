"""Build the biped as an Exudyn multibody system.

Eleven rigid bodies (per leg: foot, rear bar, front bar, top link; then torso, paral link, tail) and
thirteen revolute joints (eight in the legs, four in the frontal chain, one for the tail). The
``redundant`` variant makes all thirteen full revolute joints, as the design card asks: each of the
three planar four-bar loops then carries three redundant constraints, nine in all, which Exudyn
solves with a dense full-pivot LU (``ignoreSingularJacobian``). The ``minimal`` variant closes each
loop with a generic joint that fixes only the two in-plane translations, so no constraint is
redundant and the sparse solver works; the two must give the same motion (tests/test_builder.py).

The reference configuration is the upright robot (ankle angle 0), so every torsional spring measures
its angle from upright; the robot starts from the given :class:`~.geometry.Pose` through initial
displacements and rotations.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import exudyn as exu
import exudyn.utilities as eu
import numpy as np

from .geometry import SIDES, Pose, gravity_vector, pose, tail_com_distance, tail_direction
from .parameters import ModelParameters, RobotParameters
from .tail import TailReference, symbolic_servo_torque

#: Ground quad for the foot contact, large enough for any trial: x from -20 m to 200 m.
GROUND_X = (-20.0, 200.0)
GROUND_Z = 5.0
#: Penetration [rad] over which the roll stop's damping rises from 0 to its full value.
ROLL_STOP_RAMP = 0.02


@dataclass
class BipedHandles:
    """Indices of everything the simulation reads or changes while it runs."""

    ankle_springs: dict[int, int]                #: side -> the ankle's torsional spring-damper
    tail_servo: int
    bodies: dict[str, int]                       #: body name -> object index
    masses: dict[str, float]                     #: body name -> mass [kg]
    gravity_loads: dict[str, int]                #: body name -> load index of its weight
    joints: list[int] = field(default_factory=list)
    tail_inertia: float = 0.0                    #: tail's moment of inertia about its pivot axis
    symbolic_functions: list = field(default_factory=list)  #: kept alive for Exudyn


def _rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix for ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def _box(mass: float, sides: tuple[float, float, float]) -> eu.RigidBodyInertia:
    return eu.InertiaCuboid(density=mass / (sides[0] * sides[1] * sides[2]), sideLengths=list(sides))


def tail_inertia(robot: RobotParameters) -> eu.RigidBodyInertia:
    """Tail as a rod along its local x (pointing away from the pivot) plus an optional tip mass,
    expressed about its centre of mass."""
    back = -1.0 if robot.tail_backward else 1.0
    rod_mass = robot.m_tail * (1 - robot.tail_tip_mass_fraction)
    inertia = _box(max(rod_mass, 1e-9), (robot.l_tail, robot.h_tail, robot.h_tail)).Translated(
        [back * robot.l_tail / 2, 0, 0])
    if robot.tail_tip_mass_fraction > 0:
        inertia = inertia + eu.InertiaMassPoint(robot.m_tail * robot.tail_tip_mass_fraction).Translated(
            [back * robot.l_tail, 0, 0])
    return inertia.Translated([-back * tail_com_distance(robot), 0, 0])


def tail_pivot_inertia(robot: RobotParameters, inertia: eu.RigidBodyInertia | None = None) -> float:
    """The tail's moment of inertia about its pivot's vertical axis [kg m^2]: its inertia about the
    centre of mass (:func:`tail_inertia`) shifted back to the pivot; the servo's feed-forward gain."""
    inertia = inertia or tail_inertia(robot)
    d = tail_com_distance(robot)
    return float(inertia.InertiaCOM()[1, 1]) + robot.m_tail * d * d


def sole_height(params: ModelParameters, slope: float) -> float:
    """Where the soles start [m]: sunk to the static penetration of the 8 corner contacts on ground
    of ``slope``, so the robot starts at rest in every engine."""
    return -params.robot.m_total * 9.81 * math.cos(slope) / (8 * params.contact.stiffness)


def _torso(robot: RobotParameters) -> eu.RigidBodyInertia:
    """The torso as a box from ``h_top / 2`` below the hip axes up to ``torso_top``, about the hip
    centre (its centre of mass sits above the axes when it reaches up to H_T)."""
    height = robot.torso_top + robot.h_top / 2.0
    box = _box(robot.m_body, (robot.d_body, height, robot.d_body))
    rise = (robot.torso_top - robot.h_top / 2.0) / 2.0
    return box.Translated([0.0, rise, 0.0]) if rise else box


def body_inertias(robot: RobotParameters) -> dict[str, eu.RigidBodyInertia]:
    """Inertia of each body kind about its own centre of mass (boxes, the tail a rod)."""
    return {
        "foot": _box(robot.m_foot, (robot.foot_length, robot.h_foot, robot.foot_width)),
        "bar": _box(robot.m_bar, (robot.d_leg, robot.l_bar, robot.d_leg)),
        "top": _box(robot.m_top, (robot.h_bar, robot.h_top, robot.d_leg)),
        "torso": _torso(robot),
        "paral": _box(robot.m_paral, (0.01, 0.01, robot.d_body)),
        "tail": tail_inertia(robot),
    }


def _roll_stop_torque(robot: RobotParameters):
    """Symbolic spring-torque user function of the roll stop (evaluated in C++ by Exudyn).

    Returns k * p + d_stop * min(|p| / ramp, 1) * omega + d_roll * omega, p the penetration beyond
    +-angle, with the connector's sign convention (a positive value resists a positive rotation).
    The stop's damping grows with the penetration over the first ``ROLL_STOP_RAMP`` rad instead of
    switching on at contact, so the torque stays continuous (no jump at the moment of impact, which
    the integrator would otherwise have to resolve with tiny steps).
    """
    lim, k, d, c = robot.roll_stop_angle, robot.roll_stop_stiffness, robot.roll_stop_damping, robot.roll_damping
    sym = exu.symbolic

    def springTorqueUserFunction(mbs, t, itemNumber, rotation, angularVelocity, stiffness, damping, offset):
        over = sym.max(rotation - lim, 0.) + sym.min(rotation + lim, 0.)
        engaged = sym.min(sym.abs(over) * (1.0 / ROLL_STOP_RAMP), 1.)
        return k * over + (d * engaged + c) * angularVelocity

    return springTorqueUserFunction


class _Assembly:
    """Adds bodies and joints to ``mbs`` and keeps the indices the simulation needs on the way: each
    body's object, mass and gravity load, and every joint."""

    def __init__(self, mbs: exu.MainSystem, slope: float, minimal: bool) -> None:
        self.mbs = mbs
        self.gravity = list(gravity_vector(slope))
        self.minimal = minimal
        self.bodies: dict[str, int] = {}
        self.masses: dict[str, float] = {}
        self.loads: dict[str, int] = {}
        self.joints: list[int] = []

    def body(self, name: str, inertia: eu.RigidBodyInertia, ref_pos: np.ndarray, start_pos: np.ndarray,
             rotation: np.ndarray | None = None) -> int:
        """A rigid body with its weight, defined at ``ref_pos`` (the upright robot) and starting at
        ``start_pos`` with ``rotation``."""
        info = self.mbs.CreateRigidBody(name=name, referencePosition=list(ref_pos), inertia=inertia,
                                        initialDisplacement=list(start_pos - ref_pos),
                                        initialRotationMatrix=(rotation if rotation is not None else np.eye(3)).tolist(),
                                        gravity=self.gravity, returnDict=True)
        self.bodies[name], self.masses[name], self.loads[name] = info["bodyNumber"], inertia.Mass(), info["loadNumber"]
        return info["bodyNumber"]

    def revolute(self, b0: int, b1: int, position: np.ndarray, axis: list[float], closing: bool = False) -> None:
        """A revolute joint; with ``closing`` in the minimal variant, only the translations in the
        loop's plane (the plane normal to ``axis``) are fixed."""
        mbs = self.mbs
        if closing and self.minimal:
            normal = np.abs(np.asarray(axis)) > 0.5
            constrained = [0 if n else 1 for n in normal] + [0, 0, 0]
            self.joints.append(mbs.CreateGenericJoint(itemNumbers=[b0, b1], position=list(position),
                                                      constrainedAxes=constrained, useGlobalFrame=True, show=False))
        else:
            self.joints.append(mbs.CreateRevoluteJoint(itemNumbers=[b0, b1], position=list(position), axis=axis,
                                                       useGlobalFrame=True, show=False))


def _ground(mbs: exu.MainSystem) -> tuple[int, exu.Vector3DList]:
    """The ground object and one ground triangle that covers the whole strip x in GROUND_X,
    |z| <= GROUND_Z (normal +y): each sole corner needs one sphere-triangle contact (a quad needs
    two, and its diagonal crosses the walking strip); its edges lie far outside the strip, so edge
    contact is switched off."""
    ground = mbs.CreateGround(referencePosition=[0, 0, 0])
    x0, x1 = GROUND_X
    triangle = exu.Vector3DList([[x0, 0.0, 2.0 * GROUND_Z], [2.0 * x1 - x0, 0.0, 0.0], [x0, 0.0, -2.0 * GROUND_Z]])
    return ground, triangle


def _sole_contacts(mbs: exu.MainSystem, foot: int, ground: tuple[int, exu.Vector3DList], params: ModelParameters,
                   sole: float) -> None:
    """A sphere-triangle contact with friction at each of the sole's four corners; each starts in
    contact at the static penetration ``sole``, so the first step does not have to discover the
    contact by a discontinuous iteration."""
    robot, contact = params.robot, params.contact
    r = contact.sphere_radius
    for cx in (-1, 1):
        for cz in (-1, 1):
            local = [cx * (robot.foot_length / 2 - r), -robot.h_foot / 2 + r, cz * (robot.foot_width / 2 - r)]
            mbs.CreateSphereTriangleContact(
                itemNumbers=[foot, ground[0]], localPosition0=local, sphereRadius=r,
                trianglePoints=ground[1], includeEdges=0,
                contactStiffness=contact.stiffness, contactDamping=contact.damping,
                dynamicFriction=contact.friction, frictionProportionalZone=contact.friction_zone,
                dataInitialCoordinates=[sole, 0.0, 0.0, 0.0])


def _leg(a: _Assembly, side: int, ref: Pose, start: Pose, inertias: dict[str, eu.RigidBodyInertia],
         lean: float, spring: tuple[float, float, float]) -> tuple[int, int, int]:
    """One leg: foot, the two bars of its parallelogram (leaning by ``lean``), the top link, their four
    joints (the front hip closes the loop) and the ankle spring (``spring``: stiffness, damping,
    offset). Returns the foot, the top link and the ankle spring."""
    name = "left" if side < 0 else "right"
    lr, ls = ref.legs[side], start.legs[side]
    bar_rotation = _rotation_about(np.array([0.0, 0.0, -1.0]), lean)
    foot = a.body(f"foot_{name}", inertias["foot"], lr.foot_center, ls.foot_center)
    rear = a.body(f"rear_bar_{name}", inertias["bar"], lr.rear_bar_center, ls.rear_bar_center, bar_rotation)
    front = a.body(f"front_bar_{name}", inertias["bar"], lr.front_bar_center, ls.front_bar_center, bar_rotation)
    top = a.body(f"top_{name}", inertias["top"], lr.top_center, ls.top_center)
    a.revolute(foot, rear, lr.rear_ankle, [0, 0, 1])
    a.revolute(foot, front, lr.front_ankle, [0, 0, 1])
    a.revolute(rear, top, lr.rear_hip, [0, 0, 1])
    a.revolute(front, top, lr.front_hip, [0, 0, 1], closing=True)
    stiffness, damping, offset = spring
    ankle = a.mbs.CreateTorsionalSpringDamper(itemNumbers=[foot, rear], position=list(lr.rear_ankle),
                                              axis=[0, 0, -1], stiffness=stiffness, damping=damping,
                                              offset=offset, useGlobalFrame=True, show=False)
    return foot, top, ankle


def _frontal_chain(a: _Assembly, ref: Pose, start: Pose, inertias: dict[str, eu.RigidBodyInertia],
                   tops: dict[int, int]) -> int:
    """The torso and the paral link on the two top links (the right paral joint closes the frontal
    loop); returns the torso."""
    torso = a.body("torso", inertias["torso"], ref.torso_center, start.torso_center)
    paral = a.body("paral", inertias["paral"], ref.paral_center, start.paral_center)
    for side in SIDES:
        a.revolute(tops[side], torso, ref.legs[side].top_center, [1, 0, 0])
        a.revolute(tops[side], paral, ref.legs[side].paral_joint, [1, 0, 0], closing=side > 0)
    return torso


def _tail(a: _Assembly, params: ModelParameters, ref: Pose, start: Pose, tail_i: eu.RigidBodyInertia,
          torso: int, tail: TailReference) -> tuple[int, float, object]:
    """The tail on its vertical pivot and its PD servo following ``tail`` (a symbolic user function,
    read at every Newton iteration). Returns the servo, the tail's inertia about its pivot axis and
    the user function (to keep alive)."""
    robot, actuator = params.robot, params.actuator
    ref_tail_com = ref.tail_pivot + tail_com_distance(robot) * tail_direction(robot, 0.0)
    tail_body = a.body("tail", tail_i, ref_tail_com, start.tail_pivot + (ref_tail_com - ref.tail_pivot))
    a.revolute(torso, tail_body, ref.tail_pivot, [0, 1, 0])
    pivot_inertia = tail_pivot_inertia(robot, tail_i)
    servo_fn = eu.CreateSymbolicUserFunction(
        a.mbs, symbolic_servo_torque(tail, actuator.tail_kp, actuator.tail_kd,
                                     pivot_inertia if actuator.tail_feedforward else 0.0),
        "springTorqueUserFunction", itemTypeName="ObjectConnectorTorsionalSpringDamper")
    servo = a.mbs.CreateTorsionalSpringDamper(itemNumbers=[torso, tail_body], position=list(ref.tail_pivot),
                                              axis=[0, 1, 0], stiffness=actuator.tail_kp, damping=actuator.tail_kd,
                                              springTorqueUserFunction=servo_fn, useGlobalFrame=True, show=False)
    return servo, pivot_inertia, servo_fn


def _roll_stop(mbs: exu.MainSystem, robot: RobotParameters, left_top: int, torso: int, position: np.ndarray) -> object | None:
    """The torso's roll stop and roll damping between the left top link and the torso (none when the
    robot has neither); returns its user function (to keep alive), or None."""
    if not (robot.roll_stop or robot.roll_damping > 0):
        return None
    user = _roll_stop_torque(robot if robot.roll_stop else _no_stop(robot))
    fn = eu.CreateSymbolicUserFunction(mbs, user, "springTorqueUserFunction",
                                       itemTypeName="ObjectConnectorTorsionalSpringDamper")
    mbs.CreateTorsionalSpringDamper(itemNumbers=[left_top, torso], position=list(position),
                                    axis=[1, 0, 0], springTorqueUserFunction=fn, useGlobalFrame=True, show=False)
    return fn


def build(mbs: exu.MainSystem, params: ModelParameters, lean: float, rest_angle: float, stiffness: float,
          damping: float, tail: TailReference, slope: float = 0.0) -> BipedHandles:
    """Add the robot to an empty ``mbs`` standing at ankle angle ``lean`` on ground of ``slope``.

    The ankle springs start with ``stiffness``, ``damping`` and ``rest_angle`` (the joint angle from
    the foot at which each is relaxed, :func:`~.ankle.ankle_spring`); the tail servo follows
    ``tail`` (its symbolic variables are read at every Newton iteration), starting at rest on the
    centre line. Returns the handles; ``mbs`` is not yet assembled. The parts are added in a fixed
    order (ground, each leg with its sole contacts, frontal chain, tail, roll stop): the objects'
    numbering, and so the solver's, follows it.
    """
    robot = params.robot
    sole = sole_height(params, slope)
    ref, start = pose(robot, 0.0, sole_height=sole), pose(robot, lean, sole_height=sole)
    inertias = body_inertias(robot)
    a = _Assembly(mbs, slope, minimal=params.solver.variant == "minimal")
    ground = _ground(mbs)
    tops: dict[int, int] = {}
    springs: dict[int, int] = {}
    for side in SIDES:
        foot, tops[side], springs[side] = _leg(a, side, ref, start, inertias, lean, (stiffness, damping, rest_angle))
        _sole_contacts(mbs, foot, ground, params, sole)
    torso = _frontal_chain(a, ref, start, inertias, tops)
    servo, tail_pivot_inertia, servo_fn = _tail(a, params, ref, start, inertias["tail"], torso, tail)
    roll_fn = _roll_stop(mbs, robot, tops[-1], torso, ref.legs[-1].top_center)
    return BipedHandles(ankle_springs=springs, tail_servo=servo, bodies=a.bodies, masses=a.masses,
                        gravity_loads=a.loads, joints=a.joints, tail_inertia=tail_pivot_inertia,
                        symbolic_functions=[servo_fn] + ([roll_fn] if roll_fn is not None else []))


def _no_stop(robot: RobotParameters) -> RobotParameters:
    """The robot with a roll stop so far out that it never engages (leaves only roll damping)."""
    return dataclasses.replace(robot, roll_stop_angle=10.0)


def set_slope(mbs: exu.MainSystem, handles: BipedHandles, slope: float) -> None:
    """Rotate gravity to ground slope ``slope`` [rad] (paper eq. 13), while the robot moves."""
    g = list(gravity_vector(slope))
    for load in handles.gravity_loads.values():  # mass-proportional loads: the vector is g itself
        mbs.SetLoadParameter(load, "loadVector", g)
