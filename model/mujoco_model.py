"""The biped as a MuJoCo model, generated from the same parameters as the Exudyn one.

Never a hand-kept XML file: :func:`mjcf` writes the model from :class:`~.parameters.ModelParameters`
with the same geometry (:func:`~.geometry.pose`) and the same masses and inertias
(:func:`~.builder.body_inertias`) as :func:`~.builder.build`. How each quantity maps
(docs/model.md, MuJoCo):

- **Bodies and joints.** MuJoCo needs a tree: the torso is the root (a free joint); the tail hangs
  on it (hinge about y at the pivot); each top link hangs on it (hinge about x at the hip: the roll
  joints); under each top link the rear bar (hinge about -z at the rear hip), under it the foot
  (hinge about +z at the rear ankle, whose angle is the ankle's q from the foot, positive leaning
  forward, and which carries the ankle spring), under the foot the front bar (hinge at the front
  ankle); the paral link hangs on the left top link. The three loops are closed by ``connect``
  equalities (front bar to top at each front hip, paral to the right top link), the MuJoCo form
  of the ``minimal`` variant's closing joints. Each body's frame sits where Exudyn's node does,
  with the same centre of mass and inertia, so positions and velocities read the same points.
- **Ankle springs** (eq. 1 as :mod:`.ankle` reads it): the foot hinge's joint stiffness, spring
  reference and damping, set from :class:`~.ankle.AnkleSpring` at every change.
- **Tail servo**: an actuator on the tail hinge with force ``ctrl - kp q - kd qdot``; the plant
  sets ``ctrl = kp q_ref + kd qdot_ref + I qddot_ref`` at every step, the same PD and feed-forward
  as Exudyn's servo, with the servo's velocity term implicit in the integrator.
- **Roll stop**: the same torque law as Exudyn's (spring beyond the stop angle, damping ramped in
  over :data:`~.builder.ROLL_STOP_RAMP`), applied on the left roll hinge at every step.
- **Contact**: a sphere of the contact's radius at each of the 8 sole corners (the same local
  positions) against the ground plane y = 0, pyramidal friction cone with the same friction
  coefficient. MuJoCo's contacts are soft constraints with acceleration-level stiffness and
  damping: the corner's penalty stiffness k and damping d become ``solref = (-k / m_c, -d / m_c)``
  with m_c = :data:`CONTACT_MASS_SHARE` of the robot's mass, the share one corner carries at rest
  (both feet flat, 8 corners loaded), and ``solimp`` :data:`CONTACT_SOLIMP` (docs/model.md, MuJoCo:
  the shares 1/6 and 1/4 tried).
- **Slope**: gravity rotated by the slope (eq. 13), set in ``opt.gravity`` while the robot walks.
"""
from __future__ import annotations

from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

from .builder import body_inertias
from .geometry import SIDE_NAMES, SIDES, gravity_vector, pose, tail_com_distance, tail_direction
from .parameters import ModelParameters

#: a sole corner's share of the robot's mass for the contact's acceleration-level stiffness: the share
#: it carries at rest on both feet
CONTACT_MASS_SHARE = 1.0 / 8.0
#: MuJoCo's impedance of the contacts (d from 0.9 at first touch to 0.95 at 1 mm)
CONTACT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
#: the loop-closing equalities: 2 ms time constant (twice the 1 ms step), critically damped, stiff
EQUALITY_SOLREF = (0.002, 1.0)
EQUALITY_SOLIMP = (0.99, 0.999, 0.001, 0.5, 2.0)

#: the joint that carries each ankle's spring, and the roll joint that carries the roll stop
ANKLE_JOINT = {side: f"ankle_{SIDE_NAMES[side]}" for side in SIDES}
ROLL_STOP_JOINT = "roll_left"
TAIL_JOINT = "tail"


def _v(values) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


@dataclass(frozen=True)
class _Body:
    """One body of the tree: its name, parent, frame position (world, reference configuration) and
    its joint (type, world position, axis)."""

    name: str
    parent: str | None
    position: np.ndarray
    joint: tuple[str, np.ndarray, tuple[float, float, float]] | None


def _tree(params: ModelParameters, sole: float) -> list[_Body]:
    """The bodies in tree order, in the upright reference configuration with soles at ``sole``."""
    robot = params.robot
    ref = pose(robot, 0.0, sole_height=sole)
    tail_com = ref.tail_pivot + tail_com_distance(robot) * tail_direction(robot, 0.0)
    bodies = [_Body("torso", None, ref.torso_center, None),
              _Body("tail", "torso", tail_com, (TAIL_JOINT, ref.tail_pivot, (0.0, 1.0, 0.0)))]
    for side in SIDES:
        leg, name = ref.legs[side], SIDE_NAMES[side]
        bodies += [
            _Body(f"top_{name}", "torso", leg.top_center, (f"roll_{name}", leg.top_center, (1.0, 0.0, 0.0))),
            _Body(f"rear_bar_{name}", f"top_{name}", leg.rear_bar_center, (f"hip_{name}", leg.rear_hip, (0.0, 0.0, -1.0))),
            _Body(f"foot_{name}", f"rear_bar_{name}", leg.foot_center, (ANKLE_JOINT[side], leg.rear_ankle, (0.0, 0.0, 1.0))),
            _Body(f"front_bar_{name}", f"foot_{name}", leg.front_bar_center,
                  (f"front_ankle_{name}", leg.front_ankle, (0.0, 0.0, -1.0))),
        ]
    bodies.append(_Body("paral", "top_left", ref.paral_center, ("paral_left", ref.legs[-1].paral_joint, (1.0, 0.0, 0.0))))
    return bodies


def _closures(params: ModelParameters, sole: float) -> list[tuple[str, str, np.ndarray]]:
    """The loop-closing points: (body1, body2, world position in the reference configuration)."""
    ref = pose(params.robot, 0.0, sole_height=sole)
    out = [(f"front_bar_{SIDE_NAMES[s]}", f"top_{SIDE_NAMES[s]}", ref.legs[s].front_hip) for s in SIDES]
    out.append(("paral", "top_right", ref.legs[1].paral_joint))
    return out


def mjcf(params: ModelParameters, sole: float) -> str:
    """The MJCF text of the biped upright on level ground with its soles at height ``sole`` [m]."""
    robot, contact = params.robot, params.contact
    inertias = body_inertias(robot)
    kind = {"foot": "foot", "rear_bar": "bar", "front_bar": "bar", "top": "top"}
    bodies = _tree(params, sole)
    where = {b.name: b.position for b in bodies}
    children: dict[str | None, list[_Body]] = {}
    for b in bodies:
        children.setdefault(b.parent, []).append(b)
    m_c = robot.m_total * CONTACT_MASS_SHARE
    solref = (-contact.stiffness / m_c, -contact.damping / m_c)
    r = contact.sphere_radius
    corners = [(cx * (robot.foot_length / 2 - r), -robot.h_foot / 2 + r, cz * (robot.foot_width / 2 - r))
               for cx in (-1, 1) for cz in (-1, 1)]

    def body_xml(b: _Body, indent: str) -> list[str]:
        origin = where[b.parent] if b.parent else np.zeros(3)
        inertia = inertias[kind.get(b.name.rsplit("_", 1)[0], b.name)]
        I = inertia.InertiaCOM()
        lines = [f"{indent}<body name={quoteattr(b.name)} pos={quoteattr(_v(b.position - origin))}>"]
        lines.append(f"{indent}  <inertial pos={quoteattr(_v(inertia.COM()))} mass=\"{inertia.Mass():.17g}\" "
                     f"fullinertia={quoteattr(_v((I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2])))}/>")
        if b.joint is None:
            lines.append(f"{indent}  <freejoint name=\"root\"/>")
        else:
            name, at, axis = b.joint
            lines.append(f"{indent}  <joint name={quoteattr(name)} type=\"hinge\" pos={quoteattr(_v(at - b.position))} "
                         f"axis={quoteattr(_v(axis))}/>")
        if b.name.startswith("foot_"):
            for k, c in enumerate(corners):
                lines.append(f"{indent}  <geom name=\"{b.name}_corner{k}\" type=\"sphere\" size=\"{r:.17g}\" "
                             f"pos={quoteattr(_v(c))} contype=\"1\" conaffinity=\"2\" condim=\"3\" "
                             f"friction=\"{contact.friction:.17g} 0 0\" solref={quoteattr(_v(solref))} "
                             f"solimp={quoteattr(_v(CONTACT_SOLIMP))}/>")
        for child in children.get(b.name, []):
            lines += body_xml(child, indent + "  ")
        lines.append(f"{indent}</body>")
        return lines

    closures = [f"    <connect body1={quoteattr(a)} body2={quoteattr(c)} anchor={quoteattr(_v(p - where[a]))} "
                f"solref={quoteattr(_v(EQUALITY_SOLREF))} solimp={quoteattr(_v(EQUALITY_SOLIMP))}/>"
                for a, c, p in _closures(params, sole)]
    a = params.actuator
    xml = [
        "<mujoco model=\"tailwalker biped\">",
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>",
        f"  <option timestep=\"{params.solver.step_size:.17g}\" integrator=\"implicitfast\" cone=\"pyramidal\" "
        f"gravity={quoteattr(_v(gravity_vector(0.0)))}/>",
        "  <worldbody>",
        # the plane's normal is its local z: turned onto +y (a quarter turn about x)
        "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" quat=\"0.70710678118654757 -0.70710678118654757 0 0\" "
        f"contype=\"2\" conaffinity=\"1\" condim=\"3\" friction=\"{contact.friction:.17g} 0 0\" "
        f"solref={quoteattr(_v(solref))} solimp={quoteattr(_v(CONTACT_SOLIMP))}/>",  # the same as the corners: no mixing
        *body_xml(children[None][0], "    "),
        "  </worldbody>",
        "  <equality>", *closures, "  </equality>",
        "  <actuator>",
        f"    <general name=\"tail_servo\" joint=\"{TAIL_JOINT}\" gainprm=\"1\" biastype=\"affine\" "
        f"biasprm={quoteattr(_v((0.0, -a.tail_kp, -a.tail_kd)))}/>",
        "  </actuator>",
        "</mujoco>",
    ]
    return "\n".join(xml) + "\n"
