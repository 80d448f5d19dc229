"""The controller FMU as another master sees it: libcosim (through tailwalker.fmu.libcosim_run)."""
import math

import numpy as np
import pytest
from fmi_helpers import started_slave

from tailwalker.controller import ControllerSettings, ReferenceController, random_genome
from tailwalker.fmu.export import export_fmu
from tailwalker.fmu.libcosim_run import run_fmu
from tailwalker.model.slope import SlopeProfile

OUTPUTS = ["f", "K", "theta0", "b"]


@pytest.mark.parametrize("unit", ["rad", "deg"])
def test_libcosim_runs_the_controller_as_the_reference(tmp_path, capfd, unit):
    """A slope staircase (0, 2, 4, 6 degrees, 0.5 s each) set before each step: the FMU's outputs
    after every step are the Python reference's to 1e-12, and loading it logs no error (the FMI
    Library rejected the FMI 2 time variable, which the description now leaves out)."""
    genes = random_genome(np.random.default_rng(11))
    settings = ControllerSettings(slope_unit=unit)
    path = export_fmu(tmp_path / "c.fmu", 2, genes, settings)
    slope = SlopeProfile.staircase([0, 2, 4, 6], 0.5)
    got = run_fmu(path, 0.01, 2.0, OUTPUTS + ["y[1]", "y[2]"], inputs=lambda t: {"slope": slope(t)})
    ref = ReferenceController(settings)
    ref.reset(genes)
    expected, states = [], []
    for k in range(200):
        expected.append(ref.step(slope(k * 0.01), 0.01))
        states.append(ref.y)
    assert np.abs(np.column_stack([got.values[n] for n in OUTPUTS]) - np.array(expected)).max() <= 1e-12
    assert np.abs(np.column_stack([got.values["y[1]"], got.values["y[2]"]]) - np.array(states)).max() <= 1e-12
    assert expected[-1] != expected[40]  # the staircase moved the network
    log = capfd.readouterr()
    assert "[error]" not in log.out + log.err


def test_an_fmi3_fmu_is_refused_before_libcosim_sees_it(tmp_path):
    path = export_fmu(tmp_path / "c3.fmu", 3)
    with pytest.raises(ValueError, match="FMI 3.0: libcosim loads FMI 2.0 only"):
        run_fmu(path, 0.01, 0.1, OUTPUTS)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        run_fmu(tmp_path / "none.fmu", 0.01, 0.1, OUTPUTS)


def test_a_master_with_a_jittering_step_gets_the_fixed_step_numbers(tmp_path):
    """Steps of 0.01 s alternating with their neighbours one ulp away (as a master forming each
    step from its time grid passes them) give the outputs of steps of exactly 0.01 s, to the bit."""
    genes = random_genome(np.random.default_rng(5))
    fmu, vr = started_slave(export_fmu(tmp_path / "c.fmu", 2, genes))
    ref = ReferenceController()
    ref.reset(genes)
    fmu.setReal([vr["slope"]], [math.radians(4)])
    steps = [0.01, math.nextafter(0.01, 1.0), math.nextafter(0.01, 0.0)] * 30
    t = 0.0
    for dt in steps:
        fmu.doStep(t, dt)
        t += dt
        expected = ref.step(math.radians(4), 0.01)
    assert fmu.getReal([vr[n] for n in OUTPUTS]) == list(expected)
    fmu.terminate()
    fmu.freeInstance()
