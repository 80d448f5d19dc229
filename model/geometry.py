"""Geometry of the biped: where every body and joint sits for a given ankle lean.

Frame: x forward, y up, z lateral (right-handed, so z points to the robot's right). The ground is
the plane y = 0; a slope is applied by rotating gravity (paper eq. 13), never the ground.

Each leg is a sagittal parallelogram: foot, rear bar, front bar, top link. Its one degree of freedom
is the shear angle q (the ankle angle of eq. 1), positive when the bars lean forward. The top link
stays parallel to the foot and carries the hip roll axis; the torso hangs between the two hip axes
and the small ``paral`` link joins the two top links ``h_paral`` lower, closing the frontal
parallelogram that keeps the legs parallel.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .parameters import RobotParameters

GRAVITY = 9.81  #: m/s^2, paper eq. 13
SIDES: tuple[int, int] = (-1, +1)  #: left (z < 0) and right (z > 0) leg
SIDE_NAMES: dict[int, str] = {-1: "left", +1: "right"}


def gravity_vector(slope: float) -> np.ndarray:
    """Gravity for a ground slope ``slope`` [rad] (paper eq. 13); positive slope = uphill along +x."""
    return np.array([-GRAVITY * math.sin(slope), -GRAVITY * math.cos(slope), 0.0])


def leaning_mass_moment(robot: RobotParameters) -> float:
    """Sum of mass times height-above-ankle of everything a leg's shear tilts, per unit cos q [kg m].

    Shearing both parallelograms by q moves every body above the bars rigidly by
    l_bar (sin q, cos q) and tilts the bars about their lower pivots, so the potential energy is
    V(q) = g * M_lean * cos(q - slope) with M_lean = l_bar (M_above + 4 M_bar / 2).
    """
    m_above = robot.m_total - 2 * robot.m_foot - 4 * robot.m_bar
    return robot.l_bar * (m_above + 2 * robot.m_bar)


def static_lean(robot: RobotParameters, stiffness: float, theta0: float, slope: float = 0.0) -> float:
    """Ankle angle q [rad] from the foot at which both ankle springs balance gravity, both feet flat,
    tail centred; ``stiffness`` and ``theta0`` are each ankle's spring and its rest angle from the
    foot (:func:`~.ankle.ankle_spring` turns a reading of eq. 1 into them).

    Equilibrium of V(q) = g M_lean cos(q - slope) + 2 * K/2 (q - theta0)^2:
    2 K (q - theta0) = g M_lean sin(q - slope). Unique and stable while 2K > g M_lean.
    """
    gm = GRAVITY * leaning_mass_moment(robot)
    if 2 * stiffness <= gm:
        raise ValueError(f"ankle stiffness K = {stiffness} N m/rad cannot hold the robot up: "
                         f"expected K > {gm / 2:.3f} N m/rad")
    residual = lambda q: 2 * stiffness * (q - theta0) - gm * math.sin(q - slope)  # noqa: E731
    return brentq(residual, -1.2, 1.2, xtol=1e-14)


@dataclass(frozen=True)
class LegPose:
    """Positions of one leg's bodies and joints in the initial configuration."""

    side: int
    z: float                  #: lateral position of the leg's plane
    foot_center: np.ndarray
    rear_ankle: np.ndarray
    front_ankle: np.ndarray
    rear_hip: np.ndarray      #: upper pivot of the rear bar
    front_hip: np.ndarray
    rear_bar_center: np.ndarray
    front_bar_center: np.ndarray
    top_center: np.ndarray    #: centre of the top link, on the hip roll axis
    paral_joint: np.ndarray   #: where the paral link joins this leg's top link


@dataclass(frozen=True)
class Pose:
    """The robot standing with both feet flat, legs sheared by ``lean``, tail at ``tail_angle``."""

    lean: float
    tail_angle: float
    legs: dict[int, LegPose]
    torso_center: np.ndarray
    paral_center: np.ndarray
    tail_pivot: np.ndarray
    tail_com: np.ndarray


def foot_center_z(robot: RobotParameters, side: int) -> float:
    """Lateral position of a foot's centre: offset outward so the two feet keep ``foot_gap`` apart."""
    return side * (robot.foot_gap / 2 + robot.foot_width / 2)


def tail_com_distance(robot: RobotParameters) -> float:
    """Distance of the tail's centre of mass from its pivot (rod plus optional tip mass)."""
    tip = robot.tail_tip_mass_fraction
    return robot.l_tail * ((1 - tip) / 2 + tip)


def tail_direction(robot: RobotParameters, tail_angle: float) -> np.ndarray:
    """Unit vector from the tail pivot along the tail; positive angle swings it toward +z."""
    back = -1.0 if robot.tail_backward else 1.0
    return np.array([back * math.cos(tail_angle), 0.0, -back * math.sin(tail_angle)])


def pose(robot: RobotParameters, lean: float = 0.0, tail_angle: float = 0.0, x0: float = 0.0,
         sole_height: float = 0.0) -> Pose:
    """Initial configuration: feet flat with their soles at ``sole_height``, leg centre at ``x0``."""
    s, c = math.sin(lean), math.cos(lean)
    up = np.array([s, c, 0.0])
    legs: dict[int, LegPose] = {}
    y_ankle = sole_height + robot.ankle_height
    for side in SIDES:
        z = side * robot.d_body / 2
        rear_ankle = np.array([x0 - robot.h_bar / 2, y_ankle, z])
        front_ankle = np.array([x0 + robot.h_bar / 2, y_ankle, z])
        rear_hip = rear_ankle + robot.l_bar * up
        front_hip = front_ankle + robot.l_bar * up
        top_center = 0.5 * (rear_hip + front_hip)
        legs[side] = LegPose(
            side=side, z=z,
            foot_center=np.array([x0 + robot.foot_offset, sole_height + robot.h_foot / 2, foot_center_z(robot, side)]),
            rear_ankle=rear_ankle, front_ankle=front_ankle, rear_hip=rear_hip, front_hip=front_hip,
            rear_bar_center=0.5 * (rear_ankle + rear_hip), front_bar_center=0.5 * (front_ankle + front_hip),
            top_center=top_center, paral_joint=top_center - np.array([0.0, robot.h_paral, 0.0]))
    hip = 0.5 * (legs[-1].top_center + legs[1].top_center)
    tail_pivot = hip + np.array([robot.l_adv, robot.tail_pivot_height, 0.0])
    return Pose(lean=lean, tail_angle=tail_angle, legs=legs, torso_center=hip,
                paral_center=hip - np.array([0.0, robot.h_paral, 0.0]), tail_pivot=tail_pivot,
                tail_com=tail_pivot + tail_com_distance(robot) * tail_direction(robot, tail_angle))
