"""FmuController through fmpy: agreement with the reference, resets, and bad inputs (tailwalker.fmu.slave)."""
import math
import os

import numpy as np
import pytest

from tailwalker.controller import Controller, ControllerSettings, Integrator, ReferenceController, random_genome
from tailwalker.fmu.slave import FmuController, FmuError

VERSIONS = (2, 3)


def staircase(t):
    """The paper's trial slope: 0, 2, 4, 6, 8 degrees, changing every 5 s."""
    return math.radians(2.0 * min(int(t // 5.0), 4))


@pytest.fixture(scope="module", params=VERSIONS, ids=lambda v: f"fmi{v}")
def controller(request):
    with FmuController(fmi_version=request.param) as ctrl:
        yield ctrl


def run(ctrl, genes, dt, steps):
    """Outputs and states at every communication point of a staircase trial."""
    rows = [(*ctrl.reset(genes), *ctrl.y, *ctrl.delta, *ctrl.out)]
    for n in range(steps):
        ctrl.step(staircase(n * dt), dt)
        rows.append((*ctrl.outputs, *ctrl.y, *ctrl.delta, *ctrl.out))
    return np.array(rows)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_agrees_with_reference_over_paper_trial(controller, seed):
    """25 s staircase, 10 ms communication step, 1 ms internal RK4 step: agreement to 1e-12."""
    genes = random_genome(np.random.default_rng(seed))
    fmu = run(controller, genes, 0.01, 2500)
    ref = run(ReferenceController(controller.settings), genes, 0.01, 2500)
    assert np.abs(fmu - ref).max() <= 1e-12
    assert controller.time == pytest.approx(25.0)


def test_slope_is_sent_again_after_a_reset(controller):
    """The step sends the slope only when it changes; a reset puts the FMU's input back to its start
    value, so a second trial on the same constant slope must send it again and repeat the first."""
    genes = random_genome(np.random.default_rng(4))
    ref = ReferenceController(controller.settings)
    trials = []
    for ctrl in (controller, controller, ref):
        ctrl.reset(genes)
        trials.append([ctrl.step(0.1, 0.01) for _ in range(200)])
    assert trials[0] == trials[1]
    assert np.abs(np.subtract(trials[0], trials[2])).max() <= 1e-12
    # a set by name in between is not overwritten by the step's record of what it sent
    controller.reset(genes)
    controller.step(0.1, 0.01)
    controller.set({"slope": 0.0})
    ref.reset(genes)
    ref.step(0.1, 0.01)
    assert np.abs(np.subtract(controller.step(0.1, 0.01), ref.step(0.1, 0.01))).max() <= 1e-12


def test_agrees_with_euler_and_y0(controller):
    settings = ControllerSettings(Integrator.EULER, 2e-3)
    genes = random_genome(np.random.default_rng(7))
    fmu_ctrl = FmuController(controller.path, settings=settings)
    ref = ReferenceController(settings)
    try:
        for ctrl in (fmu_ctrl, ref):
            ctrl.reset(genes, y0=(0.8, -2.0))
        assert fmu_ctrl.y == ref.y == (0.8, -2.0)
        for n in range(500):
            a, b = fmu_ctrl.step(staircase(n * 0.02), 0.02), ref.step(staircase(n * 0.02), 0.02)
        assert np.abs(np.subtract(a, b)).max() <= 1e-12
    finally:
        fmu_ctrl.close()


def test_slope_in_degrees_agrees_with_reference(controller):
    """slope_unit = "deg": the FMU (its slope_scale parameter) and the reference agree, and reading
    the slope in degrees is the same as feeding the radian network the slope's number of degrees."""
    deg = ControllerSettings(slope_unit="deg")
    genes = random_genome(np.random.default_rng(4))
    fmu_ctrl = FmuController(controller.path, fmi_version=controller.fmi_version, settings=deg)
    try:
        fmu = run(fmu_ctrl, genes, 0.01, 1000)
    finally:
        fmu_ctrl.close()
    ref = run(ReferenceController(deg), genes, 0.01, 1000)
    assert np.abs(fmu - ref).max() <= 1e-12
    rad = ReferenceController(ControllerSettings())
    rad.reset(genes)
    as_degrees = [rad.step(deg.slope_scale * staircase(n * 0.01), 0.01) for n in range(1000)]
    assert tuple(as_degrees[-1]) == tuple(ref[-1, :4])
    assert np.abs(fmu - run(rad, genes, 0.01, 1000)).max() > 1e-6  # the unit matters


def test_logarithmic_time_constants_agree_with_reference(controller):
    """tau_map = "log": the FMU (its tau_map parameter) and the reference decode the time constants
    the same way and agree along a staircase trial; the map matters for the same genes."""
    log = ControllerSettings(tau_map="log")
    genes = list(random_genome(np.random.default_rng(5)))
    genes[14], genes[15] = 0.2, 0.55  # tau 0.40 s and 4.47 s under "log", 20.1 s and 55.0 s linearly
    fmu_ctrl = FmuController(controller.path, fmi_version=controller.fmi_version, settings=log)
    try:
        fmu = run(fmu_ctrl, genes, 0.01, 1000)
        fmu_ctrl.settings = ControllerSettings()  # a reset applies the linear map again
        fmu_linear = run(fmu_ctrl, genes, 0.01, 1000)
    finally:
        fmu_ctrl.close()
    assert np.abs(fmu - run(ReferenceController(log), genes, 0.01, 1000)).max() <= 1e-12
    assert np.abs(fmu_linear - run(ReferenceController(), genes, 0.01, 1000)).max() <= 1e-12
    assert np.abs(fmu - fmu_linear).max() > 1e-3


def rss_pages():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1])


def test_ten_thousand_resets_are_identical_and_do_not_leak(controller):
    genes = random_genome(np.random.default_rng(4))

    def trial():
        controller.reset(genes)
        for _ in range(5):
            out = controller.step(0.1, 0.01)
        return out, controller.y

    first = trial()
    before = rss_pages()
    for _ in range(10_000):
        assert trial() == first
    growth_kib = (rss_pages() - before) * os.sysconf("SC_PAGE_SIZE") / 1024
    assert growth_kib < 2048


def test_is_a_controller(controller):
    controller.reset([0.5] * 24)
    assert isinstance(controller, Controller)
    assert controller.outputs == pytest.approx((0.6, 9.5, 0.085, 0.5))


@pytest.mark.parametrize("action, message", [
    (lambda c: c.step(math.nan, 0.01), r"SetReal|SetFloat64"),
    (lambda c: c.step(math.inf, 0.01), r"slope = inf is not a finite number"),
    (lambda c: c.step(0.0, -0.01), r"step size -0.01 must be finite"),
    (lambda c: c.set({"gene[3]": 1.5}), r"gene\[3\] = 1.5 is outside \[0, 1\]"),
    (lambda c: c.set({"gene[3]": math.nan}), r"gene\[3\] = nan is not a finite number"),
    (lambda c: c.set({"internal_step": 1e-4}), r"internal_step .* cannot be set in state Step Mode"),
    (lambda c: c.set({"f": 1.0}), r"f \(value reference 2\) cannot be set"),
])
def test_bad_input_gives_error_status_and_message(controller, action, message):
    controller.reset(random_genome(np.random.default_rng(0)))
    before = controller.y
    with pytest.raises(FmuError, match=message) as info:
        action(controller)
    assert info.value.status == 3 and info.value.logged
    assert controller.y == before  # the failed call changed nothing
    controller.step(0.0, 0.01)  # and the instance is still usable


def test_unknown_value_reference_and_wrong_state(controller):
    import ctypes

    controller.reset([0.5] * 24)
    values = (ctypes.c_double * 1)()
    with pytest.raises(FmuError, match="unknown value reference 999"):
        controller.api.call("get", (ctypes.c_uint32 * 1)(999), values)
    with pytest.raises(FmuError, match=r"value reference \d+ \(integrator\) is an integer variable"):
        controller.api.call("get", (ctypes.c_uint32 * 1)(controller.value_references["integrator"]), values)
    controller.api.reset()  # back to Instantiated: stepping is now a call in the wrong state
    with pytest.raises(FmuError, match="DoStep: not allowed in state Instantiated"):
        controller.step(0.0, 0.01)
    with pytest.raises(FmuError, match=r"gene\[1\] = 2 is outside"):
        controller.reset([2.0] + [0.5] * 23)
    controller.reset([0.5] * 24)  # recovers after errors
    controller.step(0.0, 0.01)
