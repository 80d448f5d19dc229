"""The energy balance of the multibody model, measured from a plant's readings in either engine.

What is stored (J), from the state alone:

- **kinetic**: per body 1/2 m |v_c|^2 (v_c the velocity of its centre of mass, which is not always
  the body's reference point: the torso's sits above the hip axes) plus 1/2 w . (R I_c R^T) w
  (I_c the inertia about the centre of mass in the body frame, :func:`~.builder.body_inertias`);
- **gravity**: -sum m g . p_c with the slope's rotated gravity (:func:`~.geometry.gravity_vector`);
- **ankle springs**: 1/2 k (q - offset)^2 each (eq. 1 as :mod:`.ankle` reads it);
- **roll stop**: 1/2 k_stop p^2, p the penetration beyond +-``roll_stop_angle`` of the torso's roll
  relative to the left top link (the joint the stop acts on);
- **tail servo's spring**: 1/2 kp (q - q_ref)^2 (stored only while the reference is held: the
  passive case);
- **contacts' elastic energy**: 1/2 k gap^2 of each sole sphere whose contact acts (Exudyn's
  penalty contacts; MuJoCo's soft constraints do not expose one, so it is 0 there and its change is
  in the constraints' work). It cancels out of the residual: the contacts' sink is their work less
  its change.

What flows (W): the tail servo's power tau qdot (tau from :meth:`~.plant.Plant.tail_state`, qdot the
tail's rate relative to the torso, so it is the net power the servo puts in), the ankle dampers'
-b qdot^2 each, the roll stop's and roll joint's damping -(d_stop ramp + c) w_rel^2, and the
contacts' power: Exudyn's contact forces and torques on the feet times the feet's velocities; in
MuJoCo the power of all constraint forces (contacts and loop closures, ``qfrc_constraint . qvel``).

:func:`measure` samples a plant at every solver step and :func:`balance` integrates the powers
(trapezoidal) into the table of docs/model.md ("Energy balance"); what is left is the residual,
the integrator's own dissipation (or gain). ``python -m tailwalker.model.energy`` prints both
cases in both engines.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .ankle import ankle_spring
from .builder import ROLL_STOP_RAMP, body_inertias
from .command import FLAT_GAIT, GaitCommand
from .geometry import SIDES, gravity_vector
from .parameters import EVOLUTION_VARIANT, ModelParameters
from .plant import Plant, open_plant

#: body name prefix -> its kind in :func:`~.builder.body_inertias`
_KINDS = {"foot": "foot", "rear_bar": "bar", "front_bar": "bar", "top": "top"}


@dataclass(frozen=True)
class EnergyState:
    """The stored energies [J] and the powers [W] of one plant at one time [s]."""

    time: float
    kinetic_translational: float
    kinetic_rotational: float
    gravity: float
    ankle_springs: float
    roll_stop_spring: float
    servo_spring: float      #: 1/2 kp (q - q_ref)^2 of the tail servo
    contact_elastic: float   #: 0 in MuJoCo (not exposed)
    tail_power: float        #: tau qdot of the tail servo
    ankle_damping_power: float  #: -b qdot^2, both ankles
    roll_damping_power: float   #: the roll stop's and roll joint's damping (<= 0)
    servo_damping_power: float  #: -kd qdot (qdot - qdot_ref): the servo's damper part of tail_power
    contact_power: float     #: power of the contact forces (MuJoCo: all constraint forces)

    @property
    def kinetic(self) -> float:
        return self.kinetic_translational + self.kinetic_rotational

    @property
    def stored(self) -> float:
        """Everything stored except the servo's spring (the servo is counted by its power)."""
        return (self.kinetic + self.gravity + self.ankle_springs + self.roll_stop_spring
                + self.contact_elastic)


def _kind(name: str) -> str:
    return _KINDS.get(name.rsplit("_", 1)[0], name)


def _omega(plant: Plant, name: str) -> np.ndarray:
    """A body's angular velocity, world frame [rad/s] (both plants have ``body_angular_velocity``;
    the plant interface, :class:`~.plant.Plant`, does not list it)."""
    return plant.body_angular_velocity(name)  # type: ignore[attr-defined]


def body_energies(plant: Plant, params: ModelParameters) -> tuple[float, float, float]:
    """(translational kinetic, rotational kinetic, gravitational potential) [J] of all bodies."""
    inertias = body_inertias(params.robot)
    g = gravity_vector(plant.slope)
    trans = rot = pot = 0.0
    for name, mass in plant.body_masses.items():
        inertia = inertias[_kind(name)]
        R = plant.body_rotation(name)
        w = _omega(plant, name)
        arm = R @ np.asarray(inertia.COM())  # reference point -> centre of mass, world frame
        v = plant.body_velocity(name) + np.cross(w, arm)
        trans += 0.5 * mass * float(v @ v)
        rot += 0.5 * float(w @ (R @ np.asarray(inertia.InertiaCOM()) @ R.T) @ w)
        pot -= mass * float(g @ (plant.body_position(name) + arm))
    return trans, rot, pot


def roll_stop(plant: Plant, params: ModelParameters) -> tuple[float, float]:
    """(elastic energy [J], damping power [W]) of the roll stop and the roll joint's damping, from
    the torso's roll relative to the left top link (the law of :func:`~.builder._roll_stop_torque`)."""
    robot = params.robot
    if not (robot.roll_stop or robot.roll_damping > 0):
        return 0.0, 0.0
    top, torso = plant.body_rotation("top_left"), plant.body_rotation("torso")
    rel = top.T @ torso
    angle = math.atan2(rel[2, 1], rel[1, 1])
    axis = top[:, 0]
    rate = float((_omega(plant, "torso") - _omega(plant, "top_left")) @ axis)
    lim = robot.roll_stop_angle if robot.roll_stop else 10.0
    over = max(angle - lim, 0.0) + min(angle + lim, 0.0)
    engaged = min(abs(over) / ROLL_STOP_RAMP, 1.0)
    damping = robot.roll_stop_damping * engaged + robot.roll_damping
    return 0.5 * robot.roll_stop_stiffness * over * over, -damping * rate * rate


def contacts(plant: Plant, params: ModelParameters) -> tuple[float, float]:
    """(elastic energy [J], power of the contact forces on the robot [W]).

    Exudyn: each sole sphere's elastic energy 1/2 k gap^2 and the power of the force and torque it
    applies to its foot (:meth:`~.readings.BipedReadings.contact_forces`: the force at the sphere's
    centre, the friction's torque about it). MuJoCo: no elastic energy; the power of all constraint
    forces (:meth:`~.mujoco_simulation.MujocoBiped.constraint_power`)."""
    if hasattr(plant, "constraint_power"):
        return 0.0, float(plant.constraint_power())  # type: ignore[attr-defined]
    readings = plant.contact_forces()  # type: ignore[attr-defined]
    k = params.contact.stiffness
    local = _corner_offsets(params)
    elastic = power = 0.0
    for index, name in enumerate(("foot_left", "foot_right")):
        R, w, v = plant.body_rotation(name), _omega(plant, name), plant.body_velocity(name)
        for corner in range(4):
            row = readings[4 * index + corner]
            centre_velocity = v + np.cross(w, R @ local[corner])
            power += float(row[1:4] @ centre_velocity + row[4:7] @ w)
            if np.any(row[1:4] != 0.0):  # the contact acts (Exudyn's contact state, which can lag the gap)
                elastic += 0.5 * k * float(row[0]) ** 2
    return elastic, power


def _corner_offsets(params: ModelParameters) -> np.ndarray:
    """The sole spheres' centres in the foot's frame, in the order of :func:`~.builder._sole_contacts`."""
    robot, r = params.robot, params.contact.sphere_radius
    return np.array([[cx * (robot.foot_length / 2 - r), -robot.h_foot / 2 + r, cz * (robot.foot_width / 2 - r)]
                     for cx in (-1, 1) for cz in (-1, 1)])


def energy_state(plant: Plant) -> EnergyState:
    """Every stored energy and every power of ``plant`` now (nothing in the plant changes)."""
    params = plant.params
    trans, rot, pot = body_energies(plant, params)
    a = params.actuator
    command = plant.command
    spring = ankle_spring(a.ankle_reference, a.ankle_split, command.K, command.theta0, command.b,
                          plant.slope, a.ankle_zero)
    springs = dampers = 0.0
    for side in SIDES:
        q, qd, _ = plant.ankle(side)
        springs += 0.5 * spring.stiffness * (q - spring.rest_angle) ** 2
        dampers -= spring.damping * qd * qd
    roll_elastic, roll_power = roll_stop(plant, params)
    contact_elastic, contact_power = contacts(plant, params)
    q, qd, q_ref, tau = plant.tail_state()
    qd_ref = plant.tail.reference(plant.time)[1]  # type: ignore[attr-defined]
    return EnergyState(time=plant.time, kinetic_translational=trans, kinetic_rotational=rot, gravity=pot,
                       ankle_springs=springs, roll_stop_spring=roll_elastic,
                       servo_spring=0.5 * a.tail_kp * (q - q_ref) ** 2, contact_elastic=contact_elastic,
                       tail_power=tau * qd, ankle_damping_power=dampers, roll_damping_power=roll_power,
                       servo_damping_power=-a.tail_kd * qd * (qd - qd_ref), contact_power=contact_power)


def measure(plant: Plant, duration: float, start: float | None = None) -> list[EnergyState]:
    """Advance ``plant`` by ``duration`` [s] one solver step (``solver.step_size``) at a time and read
    its :class:`EnergyState` at ``start`` (default: now) and after every step; stops early if the
    run ends. One read per step, so the trapezoidal integrals of :func:`balance` see every step."""
    h = plant.params.solver.step_size
    states = []
    if start is not None and start > plant.time:
        plant.advance_to(start)
    t0 = plant.time
    states.append(energy_state(plant))
    n = int(round(duration / h))
    for i in range(1, n + 1):
        if not plant.advance_to(t0 + i * h):
            break
        states.append(energy_state(plant))
    return states


def _cumulative(times: np.ndarray, power: np.ndarray) -> np.ndarray:
    """Trapezoidal running integral of a sampled power [W] over time [s]: the work done so far [J]."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(times))])


def series(states: list[EnergyState], name: str) -> np.ndarray:
    """One field (or property) of the states as an array."""
    return np.array([getattr(s, name) for s in states])


def running_balance(states: list[EnergyState], tail_sign: float = 1.0, rotational: bool = True,
                    servo: str = "source") -> dict[str, np.ndarray]:
    """The terms of the energy balance from the first state to each state [J], and the residual:

    sources - change of stored energy - sinks = residual,

    ``servo`` "source": the servo counted by its work, tau qdot (the walk); "held": the servo's
    spring stored and its damper a sink (valid while the reference is held: the passive case).
    Stored: :attr:`EnergyState.stored` (kinetic, gravity, ankle springs, roll stop, contacts'
    elastic). Sinks: the ankle dampers, the roll stop, the contacts (the work the contact forces
    take less their elastic energy's change). The residual is what the integrator dissipates
    (positive) or creates (negative) beside the physics. ``tail_sign`` -1 and ``rotational`` False
    are wrong physics, for the tests to show the balance detects them."""
    t = series(states, "time")
    stored = series(states, "stored") - (0.0 if rotational else series(states, "kinetic_rotational"))
    contact_elastic = series(states, "contact_elastic")
    out = {"time": t,
           "delta_kinetic": series(states, "kinetic") - states[0].kinetic,
           "delta_gravity": series(states, "gravity") - states[0].gravity,
           "ankle_dampers": -_cumulative(t, series(states, "ankle_damping_power")),
           "roll_stop": -_cumulative(t, series(states, "roll_damping_power")),
           "contacts": -_cumulative(t, series(states, "contact_power")) - (contact_elastic - contact_elastic[0])}
    if not rotational:
        out["delta_kinetic"] = out["delta_kinetic"] - (series(states, "kinetic_rotational")
                                                       - states[0].kinetic_rotational)
    if servo == "held":
        stored = stored + series(states, "servo_spring")
        out["servo_damper"] = -_cumulative(t, series(states, "servo_damping_power"))
        source = np.zeros_like(t)
    else:
        source = out["tail_work"] = tail_sign * _cumulative(t, series(states, "tail_power"))
    out["delta_stored"] = stored - stored[0]
    out["delta_springs"] = out["delta_stored"] - out["delta_kinetic"] - out["delta_gravity"]
    sinks = out["ankle_dampers"] + out["roll_stop"] + out["contacts"] + out.get("servo_damper", 0.0)
    out["residual"] = source - out["delta_stored"] - sinks
    return out


def balance(states: list[EnergyState], tail_sign: float = 1.0, rotational: bool = True) -> dict[str, float]:
    """The walk's balance over ``states`` [J] (:func:`running_balance` with the servo as the source,
    at the last state): tail work = change of kinetic + gravity + springs (ankles, roll stop,
    contacts' elastic) + ankle dampers + roll stop + contacts + residual, and the residual as a
    fraction of the tail's work."""
    run = running_balance(states, tail_sign, rotational)
    out = {"duration_s": float(run["time"][-1] - run["time"][0])}
    for name in ("tail_work", "delta_kinetic", "delta_gravity", "delta_springs", "ankle_dampers", "roll_stop",
                 "contacts", "residual"):
        out[name] = float(run[name][-1])
    out["residual_fraction"] = out["residual"] / out["tail_work"] if out["tail_work"] else math.nan
    return out


def passive_balance(states: list[EnergyState], rotational: bool = True) -> dict[str, float]:
    """The balance of a run with the tail's reference held [J] (:func:`running_balance` with the
    servo held): initial energy - final energy = ankle dampers + servo damper + roll stop + contacts
    + residual, the energy being :attr:`EnergyState.stored` plus the servo's spring. ``swing`` is
    the largest kinetic energy (the motion's scale), ``drift`` the largest change of the energy,
    ``residual_drift`` the largest departure of the running residual from zero."""
    run = running_balance(states, rotational=rotational, servo="held")
    out = {"duration_s": float(run["time"][-1] - run["time"][0]), "swing": float(series(states, "kinetic").max()),
           "drift": float(np.max(np.abs(run["delta_stored"]))), "energy_lost": float(-run["delta_stored"][-1])}
    for name in ("ankle_dampers", "servo_damper", "roll_stop", "contacts", "residual"):
        out[name] = float(run[name][-1])
    out["residual_drift"] = float(np.max(np.abs(run["residual"])))
    return out


#: the walk of the balance: Table 2's level-ground settings (f 0.6 Hz, K 9.5 N m/rad, theta0 0.06 rad,
#: b 0.5 N m s/rad), the tests' walk
WALK = FLAT_GAIT
#: the passive case: tail held on the centre line (f 0), no ankle damping
PASSIVE = GaitCommand(0.0, FLAT_GAIT.K, FLAT_GAIT.theta0, 0.0)
#: the passive case starts at rest on this slope [rad] and swings on level ground after
PASSIVE_START_SLOPE = 0.1
#: ... once the contacts have settled for this long [s] (MuJoCo's soft contacts find their own
#: penetration in the first ~20 ms, which moves the robot up by 0.07 mm)
PASSIVE_SETTLE = 0.2
#: the two engines as the balance runs them (Exudyn: the minimal variant the GA uses)
ENGINES = {"exudyn": ModelParameters().replace(solver={"variant": EVOLUTION_VARIANT}),
           "mujoco": ModelParameters().replace(solver={"engine": "mujoco"})}


def passive_case(params: ModelParameters, duration: float = 3.0) -> list[EnergyState]:
    """The robot standing with its tail held and no ankle damping, set swinging by a change of the
    slope (from :data:`PASSIVE_START_SLOPE`, where it stood at rest, to level ground), measured for
    ``duration`` [s] after the change. The disturbance is exact: the state is the static
    equilibrium of the first slope, and only gravity changes."""
    plant = open_plant(params, PASSIVE, slope=PASSIVE_START_SLOPE)
    plant.advance_to(PASSIVE_SETTLE)
    plant.set_slope(0.0)
    states = measure(plant, duration)
    if plant.status != "ok":
        raise RuntimeError(f"the passive case ended {plant.status}: {plant.message}")
    return states


def walk_case(params: ModelParameters, start: float = 5.0, duration: float = 10.0) -> list[EnergyState]:
    """The walk :data:`WALK` on level ground from rest, measured from ``start`` for ``duration`` [s]
    (5-15 s: the tail's ramp is over and the gait has settled)."""
    plant = open_plant(params, WALK)
    states = measure(plant, duration, start=start)
    if plant.status != "ok":
        raise RuntimeError(f"the walk ended {plant.status} at {plant.time:.2f} s: {plant.message}")
    return states


def _table(rows: dict[str, dict[str, float]], names: list[str]) -> list[str]:
    """A markdown table: one column per engine, one row per term."""
    lines = ["| term | " + " | ".join(rows) + " |", "| --- |" + " --- |" * len(rows)]
    for name in names:
        lines.append(f"| {name} | " + " | ".join(f"{row[name]:.6g}" for row in rows.values()) + " |")
    return lines


def main(argv: list[str] | None = None) -> None:
    """Print the passive case's and the walk's balances in both engines (docs/model.md, Energy
    balance): ``--step S`` runs both at another solver step [s], ``--quick`` 1 s and 2 s instead of
    3 s and 10 s."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m tailwalker.model.energy", description=main.__doc__)
    parser.add_argument("--step", type=float, default=None, help="solver step [s] (default: the model's 1 ms)")
    parser.add_argument("--quick", action="store_true", help="1 s passive, 2 s walk")
    args = parser.parse_args(argv)
    engines = {name: (p if args.step is None else p.replace(solver={"step_size": args.step}))
               for name, p in ENGINES.items()}
    passive = {name: passive_balance(passive_case(p, 1.0 if args.quick else 3.0)) for name, p in engines.items()}
    for row in passive.values():
        row["residual_drift / swing"] = row["residual_drift"] / row["swing"]
        row["energy_lost / swing"] = row["energy_lost"] / row["swing"]
    step = next(iter(engines.values())).solver.step_size
    print(f"passive: tail held, b = 0, slope 0.1 rad -> 0 at 0.2 s, step {step:g} s, energies in J")
    print("\n".join(_table(passive, ["duration_s", "swing", "drift", "energy_lost", "contacts", "servo_damper",
                                     "residual", "residual_drift", "residual_drift / swing",
                                     "energy_lost / swing"])))
    walk = {name: balance(walk_case(p, 5.0, 2.0 if args.quick else 10.0)) for name, p in engines.items()}
    print(f"\nwalk from 5 s: f 0.6, K 9.5, theta0 0.06, b 0.5, level, step {step:g} s, energies in J")
    print("\n".join(_table(walk, ["duration_s", "tail_work", "delta_kinetic", "delta_gravity", "delta_springs",
                                  "ankle_dampers", "roll_stop", "contacts", "residual", "residual_fraction"])))


if __name__ == "__main__":
    main()
