"""How eq. 1 is read: which angle the ankle spring measures, and whether K is per ankle or shared.

The paper's eq. 1, tau = -K (q - theta0) - b qdot, leaves two things open:

- the **reference of q and theta0**: the joint angle between the leg and its foot (``"foot"``,
  section 3: theta0 "changes the initial angle between the legs and the foot"), or the leg's angle
  from gravity's vertical (``"gravity"``: a controlled ankle torque can use any angle it senses, and
  the robot senses the slope). With gravity rotated by the slope gamma (eq. 13), a leg sheared by q
  from its foot stands q - gamma from the vertical, so the spring's rest angle from the foot is
  theta0 + gamma;
- whether **K and b** are each ankle's (``"each"``) or the pair's together (``"shared"``: each ankle
  carries half).

:func:`ankle_spring` turns the commanded K, theta0, b and the slope into what each ankle's
torsional spring-damper holds: its stiffness, damping and rest angle measured from the foot.
"""
from __future__ import annotations

from dataclasses import dataclass

ANKLE_REFERENCES: tuple[str, ...] = ("foot", "gravity")
ANKLE_SPLITS: tuple[str, ...] = ("each", "shared")


@dataclass(frozen=True)
class AnkleSpring:
    """What one ankle's spring-damper holds: eq. 1 as read, in the joint's own angle (from the foot)."""

    stiffness: float  #: [N m/rad]
    damping: float    #: [N m s/rad]
    offset: float     #: rest angle of the joint, from the foot [rad]


def ankle_spring(reference: str, split: str, stiffness: float, theta0: float, damping: float,
                 slope: float) -> AnkleSpring:
    """Each ankle's spring for the commanded K, theta0, b on ground of ``slope`` [rad]."""
    share = 0.5 if split == "shared" else 1.0
    offset = theta0 + slope if reference == "gravity" else theta0
    return AnkleSpring(stiffness=share * stiffness, damping=share * damping, offset=offset)


def check_reading(reference: str, split: str) -> None:
    """Raise naming the value when a reading is not one of the known ones."""
    if reference not in ANKLE_REFERENCES:
        raise ValueError(f"actuator.ankle_reference = {reference!r}: expected one of {', '.join(ANKLE_REFERENCES)}")
    if split not in ANKLE_SPLITS:
        raise ValueError(f"actuator.ankle_split = {split!r}: expected one of {', '.join(ANKLE_SPLITS)}")
