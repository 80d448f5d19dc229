"""Parameters of the biped, its contact, its actuators and the solver.

Every quantity is a dataclass field in SI units (radians for angles) whose metadata carries its unit
and its source: ``"Table 1"`` for the paper's values, or ``"assumed: <why>"`` for the quantities the
paper leaves open. :func:`parameter_table` turns that metadata into the table in docs/model.md, so
the documentation cannot drift from the code.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Iterator, Literal, get_args

from .ankle import check_reading

#: the joint formulations (module docstring of :mod:`.builder`)
Variant = Literal["redundant", "minimal"]
VARIANTS: tuple[Variant, ...] = get_args(Variant)
#: the variant evolution and the open-loop studies simulate: the minimal one, which moves like the
#: redundant reference at about 2.5 times its speed (tests/test_simulation.py)
EVOLUTION_VARIANT: Variant = "minimal"
#: the multibody engines that can simulate the biped (:mod:`.plant`): Exudyn, the reference, and
#: MuJoCo, the fast one (:mod:`.mujoco_model`)
Engine = Literal["exudyn", "mujoco"]
ENGINES: tuple[Engine, ...] = get_args(Engine)


def _p(default: float, unit: str, source: str, *, minimum: float | None = None,
       maximum: float | None = None) -> Any:
    """A float field with unit, source and an optional admissible range in its metadata."""
    return field(default=default, metadata={"unit": unit, "source": source,
                                            "min": minimum, "max": maximum})


@dataclass(frozen=True)
class RobotParameters:
    """Masses and dimensions of Zappa (paper Table 1) and the geometry the table leaves open."""

    # --- Table 1: masses
    m_body: float = _p(0.050, "kg", "Table 1 (M_body): the torso", minimum=0.0)
    m_top: float = _p(0.050, "kg", "Table 1 (M_top): top link of one leg, with its hip bracket", minimum=0.0)
    m_bar: float = _p(0.200, "kg", "Table 1 (M_bar): one bar; M_leg = 2 M_bar + M_top", minimum=1e-6)
    m_foot: float = _p(0.150, "kg", "Table 1 (M_foot)", minimum=1e-6)
    m_tail: float = _p(0.700, "kg", "Table 1 (M_tail)", minimum=1e-6)
    m_paral: float = _p(0.005, "kg", "Table 1 (M_paral): the lower frontal link", minimum=1e-6)
    # --- Table 1: lengths
    l_bar: float = _p(0.400, "m", "Table 1 (L_bar): pivot-to-pivot length of a bar", minimum=0.05)
    h_bar: float = _p(0.200, "m", "Table 1 (h_bar), read as the spacing of a leg's two bars along x", minimum=0.01)
    l_tail: float = _p(0.150, "m", "Table 1 (L_tail)", minimum=0.01)
    h_tail: float = _p(0.015, "m", "Table 1 (h_tail), read as the tail's thickness", minimum=0.001)
    d_body: float = _p(0.050, "m", "Table 1 (d_body), read as the lateral distance of the two legs' planes", minimum=0.005)
    d_leg: float = _p(0.020, "m", "Table 1 (d_leg), read as a bar's width (inertia only)", minimum=0.001)
    h_top: float = _p(0.030, "m", "Table 1 (h_top): height of the top link", minimum=0.001)
    h_foot: float = _p(0.005, "m", "Table 1 (h_foot): thickness of the foot plate", minimum=0.001)
    ankle_height: float = _p(0.010, "m", "Table 1 (L_foot), read as the height of the ankle pivots above the sole", minimum=0.0)
    h_paral: float = _p(0.050, "m", "Table 1 (H_paral): distance of the lower frontal link below the hip roll axes", minimum=0.005)
    l_adv: float = _p(0.000, "m", "Table 1 (L_adv), read as the forward offset of the tail pivot from the hips")
    h_t: float = _p(0.510, "m", "Table 1 (H_T): total height, soles to the top of the torso (torso_top follows from it)", minimum=0.1)
    # --- open quantities
    foot_length: float = _p(0.268, "m", "calibrated to the paper's gait numbers (docs/model.md)", minimum=0.01)
    foot_width: float = _p(0.113, "m", "calibrated (docs/model.md); 60 mm and narrower feet fall sideways under the tail's moment", minimum=0.005)
    foot_offset: float = _p(0.010, "m", "calibrated (docs/model.md): forward offset of the foot's centre from the midpoint of its two bar pivots")
    foot_gap: float = _p(0.010, "m", "assumed: lateral gap between the inner edges of the two feet, so they never overlap (its sensitivity: docs/model.md)", minimum=0.0)
    tail_pivot_height: float = _p(0.067, "m", "calibrated (docs/model.md): height of the tail pivot above the hip roll axes, on the torso that reaches to H_T (negative: below)")
    tail_tip_mass_fraction: float = _p(0.24, "1", "calibrated (docs/model.md): share of the tail's mass lumped at its tip (0: uniform rod)", minimum=0.0, maximum=0.95)
    tail_backward: bool = field(default=True, metadata={"unit": "-", "source": "assumed: at q_tail = 0 the tail points backward (-x); forward barely walks (docs/model.md)"})
    roll_stop: bool = field(default=True, metadata={"unit": "-", "source": "assumed: a mechanical stop limits the frontal roll, so single support cannot flip about the stance hip (docs/model.md)"})
    roll_stop_angle: float = _p(0.54, "rad", "calibrated (docs/model.md): frontal roll at which the hip hits its stop", minimum=0.01, maximum=1.2)
    roll_stop_stiffness: float = _p(22.0, "N m/rad", "calibrated (docs/model.md): stiffness of the roll stop beyond its angle", minimum=0.0)
    roll_stop_damping: float = _p(0.83, "N m s/rad", "calibrated (docs/model.md): damping of the roll stop while engaged", minimum=0.0)
    torso_to_h_t: bool = field(default=True, metadata={"unit": "-", "source": "reading of H_T: the torso reaches from the hip axes up to H_T (true), or is a block h_top high centred on them (false)"})
    roll_damping: float = _p(0.0, "N m s/rad", "assumed: viscous damping of the frontal roll joints (the paper: negligible friction)", minimum=0.0)

    @property
    def m_leg(self) -> float:
        """Mass of one leg without its foot: two bars and the top link (Table 1: 450 g)."""
        return 2.0 * self.m_bar + self.m_top

    @property
    def m_total(self) -> float:
        """Mass of the whole robot (Table 1: M_T = 1955 g)."""
        return self.m_body + 2.0 * self.m_leg + 2.0 * self.m_foot + self.m_tail + self.m_paral

    @property
    def hip_height(self) -> float:
        """Height of the hip roll axes (the bars' upper pivots) above the soles, legs upright."""
        return self.ankle_height + self.l_bar

    @property
    def torso_top(self) -> float:
        """Height of the torso's top above the hip axes: the torso (the tail servo's housing) reaches
        up to H_T; with ``torso_to_h_t`` off it is the hip block, ``h_top`` high, centred on the axes."""
        return self.h_t - self.hip_height if self.torso_to_h_t else self.h_top / 2.0

    @property
    def total_height(self) -> float:
        """Height of the top of the robot above the soles, legs upright (Table 1: H_T)."""
        return self.hip_height + max(self.torso_top, self.tail_pivot_height + self.h_tail / 2.0)


@dataclass(frozen=True)
class ContactParameters:
    """Penalty contact of the eight foot corners with the ground."""

    stiffness: float = _p(3.0e4, "N/m", "assumed: about 0.08 mm static penetration per corner, both feet down (its sensitivity: docs/model.md)", minimum=1.0)
    damping: float = _p(100.0, "N s/m", "assumed: well damped, no bouncing at touch-down", minimum=0.0)
    friction: float = _p(0.8, "1", "assumed: rubber-like sole on a board (its sensitivity: docs/model.md)", minimum=0.0)
    friction_zone: float = _p(5.0e-3, "m/s", "assumed: regularisation speed of Coulomb friction (docs/model.md, Solver settings)", minimum=1e-6)
    sphere_radius: float = _p(0.004, "m", "assumed: radius of the contact sphere at each sole corner", minimum=1e-4)


@dataclass(frozen=True)
class ActuatorParameters:
    """The tail's PD servo and how the tail starts."""

    tail_kp: float = _p(20.0, "N m/rad", "assumed: tracks within about 0.02 rad (its sensitivity: docs/model.md)", minimum=0.0)
    tail_kd: float = _p(0.5, "N m s/rad", "assumed: about critical damping with the tail's inertia", minimum=0.0)
    tail_feedforward: bool = field(default=True, metadata={"unit": "-", "source": "assumed: add the reference's inertial torque I_tail qddot_ref"})
    tail_amplitude: float = _p(math.pi / 2.0, "rad", "paper eq. 2: amplitude pi/2", minimum=0.0, maximum=math.pi)
    tail_ramp_time: float = _p(1.0, "s", "assumed: the amplitude rises along a smoothstep over this time, so the tail starts from rest without a jerk", minimum=0.0)
    ankle_reference: str = field(default="foot", metadata={"unit": "-", "source": "reading of eq. 1: q and theta0 measured from the foot ('foot', section 3) or from gravity's vertical ('gravity', whose springs follow the slope by themselves; docs/model.md)"})
    ankle_split: str = field(default="each", metadata={"unit": "-", "source": "reading of eq. 1: K and b are each ankle's ('each') or the pair's, half per ankle ('shared'; docs/model.md)"})
    ankle_zero: float = _p(0.08, "rad", "calibrated (docs/model.md): the joint angle from the foot, leaning forward, at which eq. 1's q reads 0 (the ankle sensor's zero)", minimum=-0.5, maximum=0.5)

    def __post_init__(self) -> None:
        check_reading(self.ankle_reference, self.ankle_split)


@dataclass(frozen=True)
class SolverParameters:
    """The engine, its formulation and its time integration (the Newton settings are Exudyn's; MuJoCo
    takes the step size alone)."""

    engine: Engine = field(default="exudyn", metadata={"unit": "-", "source": "design card: Exudyn (the reference); 'mujoco' builds the same robot in MuJoCo for fast screening (docs/model.md, MuJoCo)"})
    variant: Variant = field(default="redundant", metadata={"unit": "-", "source": "design card: redundant joints for the parallel linkages (reference); 'minimal' closes each loop with a planar joint"})
    step_size: float = _p(1.0e-3, "s", "assumed: largest step of the implicit integrator (docs/model.md, Step size)", minimum=1e-5, maximum=0.01)
    record_step: float = _p(0.01, "s", "assumed: sampling period of the recorded time series", minimum=1e-4, maximum=1.0)
    newton_relative_tolerance: float = _p(1.0e-3, "1", "assumed: the main lever on speed (docs/performance.md)", minimum=1e-12, maximum=1.0)
    newton_absolute_tolerance: float = _p(1.0e-5, "1", "assumed: with the relative tolerance above", minimum=1e-14, maximum=1.0)
    spectral_radius: float = _p(0.6, "1", "assumed: generalized-alpha numerical damping; 0.6 damps the contact modes (docs/model.md, Solver settings)", minimum=0.0, maximum=1.0)
    newton_max_iterations: int = field(default=10, metadata={"unit": "-", "source": "assumed: Newton iterations before the step is halved (docs/model.md, Solver settings)", "min": 2, "max": 100})

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise ValueError(f"variant {self.variant!r}: expected one of {', '.join(VARIANTS)}")
        if self.engine not in ENGINES:
            raise ValueError(f"solver.engine = {self.engine!r}: expected one of {', '.join(ENGINES)}")


@dataclass(frozen=True)
class FallCriteria:
    """When a run counts as a fall and stops."""

    min_hip_height: float = _p(0.25, "m", "assumed: hips this low mean the robot lies on the ground", minimum=0.0)
    max_roll: float = _p(0.9, "rad", "assumed: torso rolled this far has tipped over sideways", minimum=0.0)
    max_pitch: float = _p(0.9, "rad", "assumed: legs leaning this far (relative to the foot or gravity) have fallen", minimum=0.0)


@dataclass(frozen=True)
class ModelParameters:
    """Everything that defines one simulated robot."""

    robot: RobotParameters = field(default_factory=RobotParameters)
    contact: ContactParameters = field(default_factory=ContactParameters)
    actuator: ActuatorParameters = field(default_factory=ActuatorParameters)
    solver: SolverParameters = field(default_factory=SolverParameters)
    fall: FallCriteria = field(default_factory=FallCriteria)

    def replace(self, **groups: dict[str, Any]) -> "ModelParameters":
        """A copy with some fields of some groups changed, e.g. ``replace(solver={"variant": "minimal"})``."""
        return with_tables(self, groups)


def engine_label(params: ModelParameters) -> str:
    """How figures and logs name the simulation: Exudyn's variant (``minimal``, ``redundant``) or
    ``mujoco``."""
    return "mujoco" if params.solver.engine == "mujoco" else params.solver.variant


def iter_fields(obj: Any) -> Iterator[tuple[str, dataclasses.Field, Any]]:
    """(name, field, value) of a parameter dataclass."""
    for f in dataclasses.fields(obj):
        yield f.name, f, getattr(obj, f.name)


def validate(obj: Any, group: str) -> None:
    """Check every numeric field of a parameter group: finite and inside its admissible range."""
    for name, f, value in iter_fields(obj):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        if not math.isfinite(value):
            raise ValueError(f"{group}.{name} = {value!r}: expected a finite number {f.metadata.get('unit', '')}")
        lo, hi = f.metadata.get("min"), f.metadata.get("max")
        if lo is not None and value < lo or hi is not None and value > hi:
            raise ValueError(f"{group}.{name} = {value!r}: expected a value in "
                             f"[{lo if lo is not None else '-inf'}, {hi if hi is not None else 'inf'}] {f.metadata.get('unit', '')}")


def to_dict(params: ModelParameters) -> dict[str, dict[str, Any]]:
    """Plain nested dict (for JSON outputs and TOML configs)."""
    return {name: dataclasses.asdict(value) for name, _, value in iter_fields(params)}


#: how an error names the kind of value a key expects
_KINDS = {bool: "true or false", int: "a whole number", float: "a number", str: "a string", tuple: "a list",
          dict: "a table", list: "a list"}


def dataclass_from_table(cls: type, data: Any, section: str, base: Any = None) -> Any:
    """A validated dataclass ``cls`` from one TOML table on top of ``base`` (default: ``cls()``):
    unknown keys, wrong types and values out of range are errors naming ``section.key``; integers
    are accepted for floats, lists for tuples."""
    if not isinstance(data, dict):
        raise ValueError(f"[{section}]: expected a table of parameters, got {data!r}")
    default = cls() if base is None else base
    known = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ValueError(f"[{section}] has unknown key(s) {', '.join(unknown)}; expected some of {', '.join(known)}")
    values: dict[str, Any] = {}
    for key, value in data.items():
        expected = getattr(default, key)
        if isinstance(expected, float) and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        elif isinstance(expected, tuple) and isinstance(value, list):
            value = tuple(float(v) if isinstance(v, int) and not isinstance(v, bool) else v for v in value)
        elif expected is not None and not isinstance(value, type(expected)):
            raise ValueError(f"{section}.{key} = {value!r}: expected {_KINDS.get(type(expected), type(expected).__name__)}")
        values[key] = value
    try:
        obj = dataclasses.replace(default, **values)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"[{section}] {exc}") from None
    validate(obj, section)
    return obj


def with_tables(base: ModelParameters, tables: Any) -> ModelParameters:
    """``base`` with the values of some groups' tables on top (``{"solver": {"variant": "minimal"}}``,
    a config file's ``[model.*]`` tables); unknown groups or keys, wrong types and values out of range
    are errors naming the key. The groups not named stay ``base``'s, as they are."""
    if not isinstance(tables, dict):
        raise ValueError(f"model: expected tables of parameters ([robot], [contact], ...), got {tables!r}")
    groups = [name for name, _, _ in iter_fields(base)]
    unknown = sorted(set(tables) - set(groups))
    if unknown:
        raise ValueError(f"unknown parameter group(s) {', '.join(unknown)}; expected some of {', '.join(groups)}")
    changed = {name: dataclass_from_table(type(getattr(base, name)), table, name, getattr(base, name))
               for name, table in tables.items()}
    return dataclasses.replace(base, **changed)


def from_dict(data: dict[str, Any]) -> ModelParameters:
    """Validated :class:`ModelParameters` from a nested dict (:func:`to_dict`'s form, or part of it:
    the keys it lacks take their defaults); unknown keys are errors."""
    return with_tables(ModelParameters(), data)


def parameter_table(params: ModelParameters | None = None) -> str:
    """Markdown table of every parameter: group, name, value, unit, source."""
    params = params or ModelParameters()
    rows = ["| parameter | value | unit | source |", "| --- | --- | --- | --- |"]
    for gname, _, group in iter_fields(params):
        for name, f, value in iter_fields(group):
            rows.append(f"| `{gname}.{name}` | {value:g} | {f.metadata['unit']} | {f.metadata['source']} |"
                        if isinstance(value, float) else
                        f"| `{gname}.{name}` | {value} | {f.metadata['unit']} | {f.metadata['source']} |")
    return "\n".join(rows)


if __name__ == "__main__":  # pragma: no cover - regenerates the table in docs/model.md
    print(parameter_table())
