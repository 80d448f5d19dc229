import numpy as np
import pytest

from tailwalker.model.parameters import ModelParameters
from tailwalker.model.recording import Recorder, load_csv, save_series
from tailwalker.model.command import GaitCommand
from tailwalker.model.simulation import BipedSimulation


def test_series_round_trip(tmp_path):
    series = {"t": np.array([0.0, 0.01]), "torso_x": np.array([1.0, 1.5])}
    save_series(series, tmp_path / "s.csv")
    back = load_csv(tmp_path / "s.csv")
    np.testing.assert_allclose(back["torso_x"], series["torso_x"])
    save_series(series, tmp_path / "s.npz")
    assert np.load(tmp_path / "s.npz")["t"][1] == 0.01
    with pytest.raises(ValueError, match="suffix"):
        save_series(series, tmp_path / "s.txt")


def test_energy_is_the_integral_of_absolute_power():
    """Eq. 16 by the trapezoidal rule over the recorded |tau qdot|; the centre of mass is the
    mass-weighted mean of the bodies."""
    sim = BipedSimulation(ModelParameters().replace(solver={"variant": "minimal"}), GaitCommand(0.6, 9.5, 0.06, 0.5))
    rec = Recorder()
    rec.sample(sim)
    for k in range(1, 81):
        sim.advance_to(0.01 * k)
        rec.sample(sim)
    s = rec.arrays()
    p = np.abs(s["tail_power"])
    assert s["tail_energy"][-1] == pytest.approx(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(s["t"])))
    assert s["tail_energy"][-1] > 0
    masses = sim.handles.masses
    com = sum(m * sim.body_position(name) for name, m in masses.items()) / sum(masses.values())
    assert s["com_x"][-1] == pytest.approx(com[0]) and s["com_y"][-1] == pytest.approx(com[1])
