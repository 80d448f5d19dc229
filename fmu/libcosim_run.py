"""Run tailwalker's FMUs and the loop's SSP package in libcosim (through libcosimpy), step by step.

libcosim is an independent FMI master (C++, the Open Simulation Platform's); running the packages
there is how the tests show that they are standard, not tied to tailwalker's master. It loads FMI
2.0 only, and libcosimpy 0.0.6 crashes the process on an FMU it cannot load, so each FMU's version
is checked here first (:func:`require_fmi2`). Needs the ``cosim`` extra (``pip install
tailwalker[cosim]``).
"""
from __future__ import annotations

import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

#: libcosim counts time in nanoseconds.
NANOSECONDS = 1_000_000_000


def _libcosimpy(log_level: str):
    """libcosimpy's classes, with libcosim's console log set to ``log_level`` (its default writes
    every FMI Library parsing step to standard output)."""
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimManipulator import CosimManipulator
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except ImportError:
        raise ImportError("running in libcosim needs libcosimpy: pip install 'tailwalker[cosim]'") from None
    log_output_level(CosimLogLevel[log_level.upper()])
    return CosimExecution, CosimManipulator, CosimObserver, CosimLocalSlave


def require_fmi2(path: str | Path) -> None:
    """ValueError unless ``path`` is an FMI 2.0 FMU (libcosim loads no other version)."""
    from fmpy import read_model_description

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"FMU {str(path)!r} does not exist")
    version = read_model_description(str(path)).fmiVersion
    if version != "2.0":
        raise ValueError(f"FMU {str(path)!r} is FMI {version}: libcosim loads FMI 2.0 only")


def ssp_fmus(path: str | Path) -> list[str]:
    """The names of the FMUs an SSP package holds."""
    with zipfile.ZipFile(path) as zf:
        return [n for n in zf.namelist() if n.lower().endswith(".fmu")]


@dataclass
class CosimRun:
    """Samples after each communication step: ``time`` [s] and ``values["element.variable"]``."""

    time: np.ndarray
    values: dict[str, np.ndarray]


class _Observed:
    """Reads named variables of an execution's slaves after each step."""

    def __init__(self, execution, observer, names: Sequence[str]) -> None:
        self.execution, self.observer = execution, observer
        slaves = {s.name.decode(): s.index for s in execution.slave_infos()}
        self.slaves = slaves
        self.references = {n: {v.name.decode(): (v.reference, v.type) for v in execution.slave_variables(i)}
                           for n, i in slaves.items()}
        self.names = list(names)
        self.rows: list[list[float]] = []
        for name in self.names:
            self.reference(name)  # unknown names fail before the run

    def reference(self, name: str) -> tuple[int, int, int]:
        """(slave index, value reference, libcosim type) of ``element.variable``."""
        element, _, variable = name.partition(".")
        if element not in self.slaves or variable not in self.references[element]:
            raise ValueError(f"no variable {name!r} in the execution (elements: {', '.join(self.slaves)})")
        return (self.slaves[element], *self.references[element][variable])

    def sample(self) -> None:
        row = []
        for name in self.names:
            slave, vr, type_ = self.reference(name)
            read = self.observer.last_integer_values if type_ == 1 else self.observer.last_real_values
            row.append(float(read(slave, [vr])[0]))
        self.rows.append(row)

    def result(self, step: float) -> CosimRun:
        data = np.array(self.rows, dtype=float).reshape(len(self.rows), len(self.names))
        time = np.arange(1, len(self.rows) + 1) * step
        return CosimRun(time=time, values={n: data[:, j] for j, n in enumerate(self.names)})


def _run(execution, observer, names: Sequence[str], step: float, duration: float,
         before_step: Callable[[int], None] | None = None) -> CosimRun:
    observed = _Observed(execution, observer, names)
    for k in range(int(round(duration / step))):
        if before_step is not None:
            before_step(k)
        if not execution.step(1):
            raise RuntimeError(f"libcosim failed at step {k} (t = {k * step:g} s): {execution.status()}")
        observed.sample()
    return observed.result(step)


def run_ssp(path: str | Path, step: float, duration: float, names: Sequence[str],
            log_level: str = "warning") -> CosimRun:
    """Run an SSP package ``duration`` seconds at its own step (``step``: the one it declares, for
    the sample times) and sample ``names`` (``element.variable``) after each step; ``log_level``:
    libcosim's console log (trace, debug, info, warning, error, fatal)."""
    CosimExecution, _, CosimObserver, _ = _libcosimpy(log_level)
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"SSP package {str(path)!r} does not exist")
    with zipfile.ZipFile(path) as zf, tempfile.TemporaryDirectory(prefix="tailwalker-ssp-check-") as tmp:
        for name in ssp_fmus(path):
            zf.extract(name, tmp)
            require_fmi2(Path(tmp) / name)
    execution = CosimExecution.from_ssp_file(str(path))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    return _run(execution, observer, names, step, duration)


def run_fmu(path: str | Path, step: float, duration: float, names: Sequence[str],
            inputs: Callable[[float], Mapping[str, float]] | None = None, instance: str = "fmu",
            log_level: str = "warning") -> CosimRun:
    """Run one FMU alone in libcosim at a fixed ``step``; ``inputs(t)`` gives Real inputs (by name) to
    override before the step from t; ``names`` are the FMU's variables to sample after each step."""
    CosimExecution, CosimManipulator, CosimObserver, CosimLocalSlave = _libcosimpy(log_level)
    require_fmi2(path)
    execution = CosimExecution.from_step_size(int(round(step * NANOSECONDS)))
    slave = CosimLocalSlave(str(path), instance)
    index = execution.add_local_slave(slave)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)
    references = {v.name.decode(): v.reference for v in execution.slave_variables(index)}

    def before_step(k: int) -> None:
        for name, value in (inputs(k * step) if inputs else {}).items():
            manipulator.slave_real_values(index, [references[name]], [float(value)])

    run = _run(execution, observer, [f"{instance}.{n}" for n in names], step, duration, before_step)
    run.values = {n.partition(".")[2]: v for n, v in run.values.items()}
    return run
