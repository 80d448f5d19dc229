"""How eq. 1 is read: which angle the ankle spring measures, and whether K is per ankle or shared.

The paper's eq. 1, tau = -K (q - theta0) - b qdot, leaves two things open:

- the **reference of q and theta0**: the joint angle between the leg and its foot (``"foot"``,
  section 3: theta0 "changes the initial angle between the legs and the foot"), or the leg's angle
  from gravity's vertical (``"gravity"``: a controlled ankle torque can use any angle it senses, and
  the robot senses the slope). With gravity rotated by the slope gamma (eq. 13), a leg sheared by q
  from its foot stands q - gamma from the vertical, so the spring's rest angle from the foot is
  theta0 + gamma;
- whether **K and b** are each ankle's (``"each"``) or the pair's together (``"shared"``: each ankle
  carries half);
- the **zero of q**: the joint angle from the foot at which the ankle reads q = 0 (``zero``; 0 when
  q = 0 is the leg square to its foot). A sensor's zero is set where the robot's builder put it; the
  paper does not give it, so it is one more quantity identified from the paper's gait numbers.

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
    rest_angle: float  #: the joint angle from the foot at which the spring is relaxed [rad]

    def torque(self, q: float, qd: float) -> float:
        """Eq. 1 at joint angle ``q`` from the foot and rate ``qd``: -k (q - rest angle) - d qdot."""
        return -self.stiffness * (q - self.rest_angle) - self.damping * qd


def ankle_spring(reference: str, split: str, stiffness: float, theta0: float, damping: float,
                 slope: float, zero: float = 0.0) -> AnkleSpring:
    """Each ankle's spring for the commanded K, theta0, b on ground of ``slope`` [rad], with q's zero
    ``zero`` [rad] from the foot."""
    share = 0.5 if split == "shared" else 1.0
    rest_angle = theta0 + zero + (slope if reference == "gravity" else 0.0)
    return AnkleSpring(stiffness=share * stiffness, damping=share * damping, rest_angle=rest_angle)


def check_reading(reference: str, split: str) -> None:
    """Raise naming the value when a reading is not one of the known ones."""
    if reference not in ANKLE_REFERENCES:
        raise ValueError(f"actuator.ankle_reference = {reference!r}: expected one of {', '.join(ANKLE_REFERENCES)}")
    if split not in ANKLE_SPLITS:
        raise ValueError(f"actuator.ankle_split = {split!r}: expected one of {', '.join(ANKLE_SPLITS)}")
