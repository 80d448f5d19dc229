"""The FMU's variables: ONE table from which both modelDescription.xml files and the C header come.

Every variable has a value reference (unique across types, as FMI 3 requires), a causality, a
variability, a unit and a description. ``group`` names the block of consecutive value references the
C code addresses (``TW_VR_<GROUP>_FIRST`` in the generated header); the C code never hard-codes a
value reference.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from tailwalker.controller.genome import GENE_COUNT, GENES, TAU_MAPS, check_genome
from tailwalker.controller.interface import ControllerSettings
from tailwalker.controller.outputs import OUTPUT_SPECS

#: Model identifier: the binary's file name and the FMU's name.
MODEL_IDENTIFIER = "tailwalker_ctrnn"

#: Communication steps and points this close [s] to the master's first step, or to a multiple of it,
#: count as that step or multiple (both FMUs): a master's floating-point time grid then gives the
#: same steps as tailwalker's own master.
TIME_TOLERANCE = 1e-9

#: SI base-unit exponents of every unit the variables use (FMI UnitDefinitions).
UNITS: dict[str, dict[str, int]] = {
    "1": {},
    "s": {"s": 1},
    "rad": {"rad": 1},
    "1/rad": {"rad": -1},
    "Hz": {"s": -1},
    "N.m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
}

# Bits of the FMU states in which a variable may be set (mirrored in ctrnn_instance.h).
STATE_INSTANTIATED = 1
STATE_INITIALIZATION = 2
STATE_STEP = 4


@dataclass(frozen=True)
class Variable:
    """One scalar FMU variable."""

    name: str
    vr: int
    group: str
    type: str  # "Real" (FMI 3: Float64) or "Integer" (FMI 3: Int32)
    causality: str  # independent | input | output | parameter | local
    variability: str  # continuous | fixed | tunable
    description: str
    unit: str | None = None  # None only for Integer variables (FMI has no unit for them)
    start: float | None = None
    initial: str | None = None  # written only when not the FMI default for causality/variability
    min: float | None = None
    max: float | None = None

    @property
    def settable_in(self) -> int:
        """Bit mask of the states in which the importer may set this variable (FMI 2/3 rules)."""
        if self.causality == "input" or (self.causality == "parameter" and self.variability == "tunable"):
            return STATE_INSTANTIATED | STATE_INITIALIZATION | STATE_STEP
        if self.causality == "parameter" or self.initial == "exact":
            return STATE_INSTANTIATED | STATE_INITIALIZATION
        return 0


def model_variables(
    genes: Sequence[float] | None = None, settings: ControllerSettings | None = None,
    y0: Sequence[float] = (0.0, 0.0),
) -> tuple[Variable, ...]:
    """The variable table; ``genes`` and ``settings`` give the start values of the parameters, ``y0``
    those of the state y (a settled network's, :func:`~tailwalker.trial.loop.settled_state`)."""
    gene_start = check_genome(genes) if genes is not None else (0.5,) * GENE_COUNT
    s = settings or ControllerSettings()
    rows: list[dict] = [
        dict(name="time", group="time", type="Real", causality="independent", variability="continuous",
             unit="s", description="simulation time"),
        dict(name="slope", group="slope", type="Real", causality="input", variability="continuous",
             unit="rad", start=0.0, description="ground slope gamma, held over each communication step"),
    ]
    rows += [
        dict(name=o.name, group="output", type="Real", causality="output", variability="continuous",
             unit=o.unit, description=f"{o.description} (from out[{k + 1}], state only)")
        for k, o in enumerate(OUTPUT_SPECS)
    ]
    rows += [
        dict(name=f"gene[{i + 1}]", group="gene", type="Real", causality="parameter", variability="tunable",
             unit="1", start=v, min=0.0, max=1.0,
             description=f"gene {i + 1} ({g.name}: {g.description}), maps onto [{g.low:g}, {g.high:g}] {g.unit}"
                         + (" as tau_map says" if g.kind == "time_constant" else ""))
        for i, (g, v) in enumerate(zip(GENES, gene_start))
    ]
    for o, (low, high) in zip(OUTPUT_SPECS, s.ranges.pairs()):
        rows += [
            dict(name=f"{o.name}_{end}", group="range", type="Real", causality="parameter",
                 variability="tunable", unit=o.unit, start=value,
                 description=f"{o.name} at out = {0 if end == 'min' else 1} ({o.description})")
            for end, value in (("min", low), ("max", high))
        ]
    rows += [
        dict(name="internal_step", group="h", type="Real", causality="parameter", variability="fixed",
             unit="s", start=float(s.internal_step), min=1e-9,
             description="nominal internal step; each communication step is split into equal steps"),
        dict(name="integrator", group="integrator", type="Integer", causality="parameter",
             variability="fixed", start=int(s.integrator), min=0, max=1,
             description="fixed-step integrator: 0 explicit Euler, 1 classical Runge-Kutta 4"),
    ]
    rows += [
        dict(name=f"y[{i}]", group="y", type="Real", causality="local", variability="continuous",
             unit="1", start=float(y0[i - 1]), initial="exact",
             description=f"state of hidden neuron {i} (settable before initialisation: y(0))")
        for i in (1, 2)
    ]
    rows += [
        dict(name=f"delta[{i}]", group="delta", type="Real", causality="local", variability="continuous",
             unit="1", description=f"Delta_h{i} of eq. 14: tau_{i} dy_{i}/dt = -y_{i} + delta[{i}]")
        for i in (1, 2)
    ]
    rows += [
        dict(name=f"out[{k}]", group="out", type="Real", causality="local", variability="continuous",
             unit="1", description=f"network output {k} in (0, 1), eq. 12")
        for k in (1, 2, 3, 4)
    ]
    rows += [  # last, so that the value references before it are those of FMUs made before it
        dict(name="slope_scale", group="slope_scale", type="Real", causality="parameter", variability="fixed",
             unit="1", start=float(s.slope_scale), min=1e-9,
             description="the slope input is multiplied by this before the gain of eq. 8: 1 reads gamma in "
                         "rad, 180/pi in degrees"),
        dict(name="tau_map", group="tau_map", type="Integer", causality="parameter", variability="fixed",
             start=s.tau_map_code, min=0, max=len(TAU_MAPS) - 1,
             description="how genes 15 and 16 map onto the time constants' range: 0 linearly (the paper), "
                         "1 logarithmically, tau = low * (high / low)^gene"),
    ]
    return tuple(Variable(vr=vr, **row) for vr, row in enumerate(rows))


def group_names(*names: str) -> tuple[str, ...]:
    """The variables' names of these groups, group after group, each in value-reference order (``gene``:
    gene[1] to gene[24]): what a driver addresses, read from the table rather than spelled again."""
    table = model_variables()
    return tuple(v.name for group in names for v in table if v.group == group)


def groups(variables: Sequence[Variable]) -> dict[str, tuple[int, int]]:
    """(first value reference, count) of each group; checks that each group is contiguous."""
    found: dict[str, list[int]] = {}
    for v in variables:
        found.setdefault(v.group, []).append(v.vr)
    result = {}
    for name, vrs in found.items():
        if vrs != list(range(vrs[0], vrs[0] + len(vrs))):
            raise AssertionError(f"variable group {name} is not contiguous: {vrs}")
        result[name] = (vrs[0], len(vrs))
    return result
