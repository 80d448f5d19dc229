"""FmuController: the CTRNN FMU driven through fmpy, implementing the controller Protocol.

One FMU instance lives for the controller's lifetime (instantiate once per worker); ``reset`` starts a
trial with fmiReset, the parameters, and initialisation. ``step`` is setReal(slope, when it changed) +
doStep + getReal(outputs) on the raw ctypes functions with preallocated arguments, so a step costs a few
microseconds. Any FMI status worse than Warning becomes an :class:`FmuError` carrying what the FMU
logged.
"""
from __future__ import annotations

import ctypes
import math
import shutil
import weakref
from collections import deque
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from tailwalker.controller.genome import GENE_COUNT
from tailwalker.controller.interface import ControllerSettings, NetworkState, StateProperties
from tailwalker.model.command import GaitCommand

from .sources import FMI_VERSION, check_fmi_version
from .variables import group_names

_STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
_WARNING = 1


class FmuError(RuntimeError):
    """An FMI function returned Discard, Error or Fatal; the message includes what the FMU logged."""

    def __init__(self, function: str, status: int, logged: Sequence[str]) -> None:
        label = _STATUS[status] if 0 <= status < len(_STATUS) else f"status {status}"
        detail = "; ".join(logged) if logged else "the FMU logged nothing"
        super().__init__(f"{function} returned {label}: {detail}")
        self.function = function
        self.status = status
        self.logged = tuple(logged)


class _Log:
    """Collects the FMU's log messages until the next error reads them."""

    def __init__(self) -> None:
        self.messages: deque[str] = deque(maxlen=50)

    def add(self, message: bytes | None) -> None:
        self.messages.append(message.decode("utf-8", "replace") if message else "")

    def check(self, function: str, status: int) -> None:
        """Raise FmuError for a status worse than Warning."""
        if status > _WARNING:
            logged = list(self.messages)
            self.messages.clear()
            raise FmuError(function, status, logged)


class _Calls:
    """The raw FMI functions of one instance behind a version-neutral signature; each checks status.

    The library is opened a second time with ctypes (dlopen returns the same handle fmpy loaded) so
    the functions carry no argtypes: arguments are passed as preallocated ctypes objects, which is
    about twice as fast per call as fmpy's typed wrappers.
    """

    def __init__(self, version: int, library: str, instance: int, log: _Log) -> None:
        self.version = version
        self.log = log
        self.dll = ctypes.CDLL(library)
        self.instance = ctypes.c_void_p(instance)
        self.prefix = p = f"fmi{version}"
        get, set_, set_int = ("GetReal", "SetReal", "SetInteger") if version == 2 else (
            "GetFloat64", "SetFloat64", "SetInt32")
        self.names = {"get": p + get, "set": p + set_, "set_int": p + set_int, "do_step": p + "DoStep"}
        self.functions = {key: getattr(self.dll, name) for key, name in self.names.items()}
        self._flags = [ctypes.c_bool() for _ in range(3)]
        self._last = ctypes.c_double()
        # FMI 3 getters/setters take nValues after the values; fmi3DoStep has four output arguments
        self._v3 = version == 3
        self._do_tail = tuple(ctypes.byref(f) for f in self._flags) + (ctypes.byref(self._last),) \
            if self._v3 else ()

    def call(self, key: str, vr: ctypes.Array, values: ctypes.Array) -> None:
        """get / set / set_int on all elements of the arrays."""
        n = ctypes.c_size_t(len(vr))
        status = self.functions[key](self.instance, vr, n, values, *((n,) if self._v3 else ()))
        if status:
            self.log.check(self.names[key], status)

    def stepper(self, slope_vr: ctypes.Array, slope: ctypes.Array, out_vr: ctypes.Array, out: ctypes.Array):
        """A function (slope, t, dt) -> list of outputs doing setReal (of a changed slope) + doStep +
        getReal (hot path). ``slope`` must be NaN whenever the FMU's input may differ from it (after a
        reset, or a set by name)."""
        set_, do_step, get = (self.functions[k] for k in ("set", "do_step", "get"))
        inst, check, names = self.instance, self.log.check, self.names
        one, n_out = ctypes.c_size_t(1), ctypes.c_size_t(len(out_vr))
        set_tail, get_tail = ((one,), (n_out,)) if self._v3 else ((), ())
        t_c, dt_c, no_rollback, do_tail = ctypes.c_double(), ctypes.c_double(), ctypes.c_int(1), self._do_tail

        def step(slope_rad: float, t: float, dt: float) -> list[float]:
            # an FMI input keeps its value until set again, and a scenario's slope changes only a few
            # times per trial: only a new value is sent (``slope`` holds the last one sent; NaN after a
            # reset, and a NaN input is never equal to it, so the FMU still rejects it)
            if slope_rad != slope[0]:
                slope[0] = slope_rad
                status = set_(inst, slope_vr, one, slope, *set_tail)
                if status:
                    slope[0] = math.nan
                    check(names["set"], status)
            t_c.value = t
            dt_c.value = dt
            status = do_step(inst, t_c, dt_c, no_rollback, *do_tail)
            if status:
                check(names["do_step"], status)
            status = get(inst, out_vr, n_out, out, *get_tail)
            if status:
                check(names["get"], status)
            return out[:]

        return step

    def reset(self) -> None:
        self.log.check(self.prefix + "Reset", getattr(self.dll, self.prefix + "Reset")(self.instance))

    def initialize(self, start_time: float = 0.0) -> None:
        """Enter and exit initialisation mode (FMI 2: after fmi2SetupExperiment)."""
        t0, zero, false = ctypes.c_double(start_time), ctypes.c_double(0.0), ctypes.c_int(0)
        if self._v3:
            self.log.check("fmi3EnterInitializationMode", self.dll.fmi3EnterInitializationMode(
                self.instance, ctypes.c_bool(False), zero, t0, ctypes.c_bool(False), zero))
        else:
            self.log.check("fmi2SetupExperiment",
                           self.dll.fmi2SetupExperiment(self.instance, false, zero, t0, false, zero))
            self.log.check("fmi2EnterInitializationMode", self.dll.fmi2EnterInitializationMode(self.instance))
        exit_name = self.prefix + "ExitInitializationMode"
        self.log.check(exit_name, getattr(self.dll, exit_name)(self.instance))


def _doubles(n: int) -> ctypes.Array:
    return (ctypes.c_double * n)()


def _references(vrs: Iterable[int]) -> ctypes.Array:
    vrs = list(vrs)
    return (ctypes.c_uint32 * len(vrs))(*vrs)


class FmuController(StateProperties):
    """The CTRNN FMU as a :class:`~tailwalker.controller.interface.Controller`.

    ``fmu_path`` defaults to a cached build of this package's FMU (:func:`~tailwalker.fmu.cache.cached_fmu`)
    for ``fmi_version``. ``settings`` (integrator, time-constant map, internal step, output ranges, slope scale) are set at every reset.
    """

    def __init__(self, fmu_path: str | Path | None = None, fmi_version: int = FMI_VERSION,
                 settings: ControllerSettings | None = None, instance_name: str = "ctrnn") -> None:
        import fmpy
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        if fmu_path is None:
            from .cache import cached_fmu

            fmu_path = cached_fmu(check_fmi_version(fmi_version))
        if not Path(fmu_path).is_file():
            raise FileNotFoundError(f"FMU {str(fmu_path)!r} does not exist")
        self.settings = settings or ControllerSettings()
        md = fmpy.read_model_description(str(fmu_path))
        self.fmi_version = check_fmi_version(int(md.fmiVersion[0]))
        self.path = Path(fmu_path)
        self.value_references = {v.name: v.valueReference for v in md.modelVariables}
        self._unzipped = fmpy.extract(str(fmu_path))
        self._log = _Log()
        cls = FMU2Slave if self.fmi_version == 2 else FMU3Slave
        self._fmu = cls(guid=md.guid, unzipDirectory=self._unzipped,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
        self._instantiate()
        self.api = _Calls(self.fmi_version, self._fmu.dll._name, self._fmu.component, self._log)
        self._finalizer = weakref.finalize(self, _release, self._fmu, self.api.dll, self._unzipped)
        self._prepare_buffers()
        self._step = self.api.stepper(self._slope_vr, self._slope, self._out_vr, self._out)
        self._time = 0.0
        self._initialised = False

    def _instantiate(self) -> None:
        log = self._log
        if self.fmi_version == 2:
            from fmpy import calloc, free
            from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                                   fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

            def logger(env, name, status, category, message):  # FMI 2: message is a printf format
                log.add(message.replace(b"%%", b"%") if message else message)

            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(logger)
            callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            self._fmu.instantiate(callbacks=callbacks)
        else:
            self._fmu.instantiate(logMessage=lambda env, status, category, message: log.add(message))

    def _prepare_buffers(self) -> None:
        vr = self.value_references
        self._slope_vr = _references([vr["slope"]])
        self._slope = _doubles(1)  # the slope last sent; reset() clears it
        outputs = group_names("output")
        self._out_vr = _references(vr[n] for n in outputs)
        self._out = _doubles(len(outputs))
        state_names = group_names("y", "delta", "out")
        self._state_vr = _references(vr[n] for n in state_names)
        self._state = _doubles(len(state_names))
        # in the order reset() fills them: internal step, output ranges, genes, y(0), slope scale
        self._param_names = group_names("h", "range", "gene", "y", "slope_scale")
        self._param_vr = _references(vr[n] for n in self._param_names)
        self._param = _doubles(len(self._param_names))
        self._int_param_vr = _references(vr[n] for n in group_names("integrator", "tau_map"))
        self._int_param = (ctypes.c_int32 * 2)()

    def reset(self, genes: Sequence[float], y0: Sequence[float] | None = None) -> GaitCommand:
        """fmiReset, set settings, genes and y0, initialise at t = 0; return the outputs at t = 0."""
        if len(genes) != GENE_COUNT:  # the parameter array's shape; the values are the FMU's to check
            raise ValueError(f"genome has {len(genes)} genes, expected {GENE_COUNT}")
        y0 = (0.0, 0.0) if y0 is None else tuple(y0)
        if len(y0) != 2:
            raise ValueError(f"y0 has {len(y0)} values, expected 2")
        s = self.settings
        self._initialised = False
        self.api.reset()
        self._slope[0] = math.nan  # the reset input is its start value: the first step sends the slope
        self._int_param[:] = [int(s.integrator), s.tau_map_code]
        self.api.call("set_int", self._int_param_vr, self._int_param)
        self._param[:] = [s.internal_step, *s.ranges.flat(), *(float(g) for g in genes), *map(float, y0),
                          s.slope_scale]
        self.api.call("set", self._param_vr, self._param)
        self.api.initialize(0.0)
        self._time = 0.0
        self._initialised = True
        return self.outputs

    def step(self, slope_rad: float, dt: float) -> GaitCommand:
        """setReal(slope) if it differs from the last one sent, doStep(t, dt), getReal(f, K, theta0, b)."""
        values = self._step(slope_rad, self._time, dt)
        self._time += dt
        return GaitCommand(*values)

    def network_state(self) -> NetworkState:
        """y, delta and out in one getReal of the FMU's eight state variables."""
        self.api.call("get", self._state_vr, self._state)
        s = self._state[:]
        return (s[0], s[1]), (s[2], s[3]), (s[4], s[5], s[6], s[7])

    @property
    def outputs(self) -> GaitCommand:
        """The physical outputs f, K, theta0, b at the current state."""
        self.api.call("get", self._out_vr, self._out)
        return GaitCommand(*self._out[:])

    def get(self, names: Sequence[str]) -> dict[str, float]:
        """Read Real variables by name (slow path, for inspection)."""
        vrs = [self._reference(n) for n in names]
        values = _doubles(len(vrs))
        self.api.call("get", _references(vrs), values)
        return dict(zip(names, values))

    def set(self, values: Mapping[str, float]) -> None:
        """Set Real variables by name (slow path); the FMU checks state, range and finiteness."""
        vrs = [self._reference(n) for n in values]
        buf = _doubles(len(vrs))
        buf[:] = [float(v) for v in values.values()]
        self._slope[0] = math.nan  # the step's record of the slope sent may no longer hold
        self.api.call("set", _references(vrs), buf)

    def _reference(self, name: str) -> int:
        try:
            return self.value_references[name]
        except KeyError:
            raise ValueError(f"the FMU has no variable {name!r}") from None

    def close(self) -> None:
        """Free the instance and delete the extracted FMU (also done when garbage collected)."""
        self._finalizer()

    def __enter__(self) -> FmuController:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _release(fmu, dll: ctypes.CDLL, unzipped: str) -> None:
    """Free the FMU instance, both library handles, then remove the extracted files."""
    from fmpy import freeLibrary

    try:
        fmu.freeInstance()
        freeLibrary(dll._handle)
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
