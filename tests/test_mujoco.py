"""The MuJoCo biped against the Exudyn reference: the same model, the same start, statics, agreement of
the walks, and determinism (a run replays to the bit)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import mujoco  # the test extra installs it: a missing mujoco is a failure, not a skip

from tailwalker.evolve.config import load_config, with_overrides
from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import TrialSettings, run_trial
from tailwalker.model.command import GaitCommand
from tailwalker.model.geometry import static_lean
from tailwalker.model.mujoco_model import mjcf
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.plant import Plant, open_plant
from tailwalker.studies import engines

EXUDYN = ModelParameters().replace(solver={"variant": "minimal"})
MUJOCO = ModelParameters().replace(solver={"engine": "mujoco"})
WALK = GaitCommand(0.6, 9.5, 0.06, 0.5)


def test_both_engines_are_plants_with_the_same_bodies_and_start():
    ex, mj = open_plant(EXUDYN, WALK, slope=0.05), open_plant(MUJOCO, WALK, slope=0.05)
    assert isinstance(ex, Plant) and isinstance(mj, Plant)
    assert list(mj.body_masses) == list(ex.body_masses)
    for name, m in ex.body_masses.items():
        assert mj.body_masses[name] == pytest.approx(m, rel=1e-12)
    assert sum(mj.body_masses.values()) == pytest.approx(1.955, abs=1e-9)  # Table 1's M_T
    for name in ex.body_masses:  # the same reference points, at the same place and attitude at rest
        np.testing.assert_allclose(mj.body_position(name), ex.body_position(name), atol=1e-9)
        np.testing.assert_allclose(mj.body_rotation(name), ex.body_rotation(name), atol=1e-9)
    for side in (-1, 1):
        assert mj.ankle(side) == pytest.approx(ex.ankle(side), abs=1e-9)
        np.testing.assert_allclose(mj.foot_corner_heights(side), ex.foot_corner_heights(side), atol=1e-9)


def test_the_inertias_are_exudyns():
    """Each MuJoCo body's mass, centre of mass and inertia tensor about it are the Exudyn body's."""
    from tailwalker.model.builder import body_inertias

    model = mujoco.MjModel.from_xml_string(mjcf(EXUDYN, 0.0))
    inertias = body_inertias(EXUDYN.robot)
    for name, kind in (("foot_left", "foot"), ("rear_bar_right", "bar"), ("top_left", "top"), ("torso", "torso"),
                       ("paral", "paral"), ("tail", "tail")):
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        expected = inertias[kind]
        assert model.body_mass[i] == pytest.approx(expected.Mass(), rel=1e-12)
        np.testing.assert_allclose(model.body_ipos[i], expected.COM(), atol=1e-15)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, model.body_iquat[i])
        R = R.reshape(3, 3)
        np.testing.assert_allclose(R @ np.diag(model.body_inertia[i]) @ R.T, expected.InertiaCOM(), atol=1e-12)


@pytest.mark.parametrize("slope_deg", [0.0, 6.0])
def test_the_robot_stands_at_the_static_lean_in_mujoco(slope_deg):
    """Tail held still (f = 0): after 2 s the ankles hold the analytic equilibrium of the springs and
    gravity (geometry.static_lean), and the torso has not moved."""
    gamma = math.radians(slope_deg)
    command = GaitCommand(0.0, 9.5, 0.06, 0.5)
    sim = open_plant(MUJOCO, command, slope=gamma)
    x0 = sim.body_position("torso")
    assert sim.advance_to(2.0)
    lean = static_lean(MUJOCO.robot, 9.5, 0.06 + MUJOCO.actuator.ankle_zero, gamma)
    for side in (-1, 1):
        assert sim.ankle(side)[0] == pytest.approx(lean, abs=2e-3)
    assert np.linalg.norm(sim.body_position("torso") - x0) < 2e-3


def test_mirrored_starts_mirror_each_other_in_mujoco():
    """Starting the tail to the other side mirrors the motion about the sagittal plane: to 1e-7 m while
    the tail ramps up (0.5 s; the tree MuJoCo needs is not itself symmetric, so round-off differs),
    and the same gait afterwards (the first lift-off, at about 1 s, amplifies the difference to
    3e-4 m, the gait's chaos more after it; Exudyn's minimal variant: 2e-5 m at 1.5 s)."""
    a, b = (open_plant(MUJOCO, WALK, tail_direction=d) for d in (1, -1))
    for t in (0.25, 0.5):
        a.advance_to(t), b.advance_to(t)
        pa, pb = a.body_position("torso"), b.body_position("torso")
        assert pa[0] == pytest.approx(pb[0], abs=1e-7) and pa[2] == pytest.approx(-pb[2], abs=1e-7)
        assert a.roll() == pytest.approx(-b.roll(), abs=1e-7)
    from tailwalker.model.run import run
    from tailwalker.model.slope import SlopeProfile

    walks = [run(MUJOCO, WALK, SlopeProfile.constant(0.0), 12.0, tail_direction=d).summary for d in (1, -1)]
    assert walks[1]["steady_speed_mps"] == pytest.approx(walks[0]["steady_speed_mps"], rel=0.05)
    assert walks[1]["step_length_m"] == pytest.approx(walks[0]["step_length_m"], rel=0.05)


def test_a_fall_is_a_result_in_mujoco():
    sim = open_plant(MUJOCO, GaitCommand(0.6, 9.5, 0.06, 0.5), slope=math.radians(20))
    t = 0.0
    while sim.advance_to(t + 0.01):
        t += 0.01
        assert t < 10
    assert sim.status == "fell"


def test_the_open_loop_walks_agree_away_from_the_gaits_limits(tmp_path):
    """engines.CASES on level ground at 0.5-0.7 Hz and on 8 and 10 degrees with Table 2's postures:
    the same verdict, and a cycle of MuJoCo within 5 % of a cycle of Exudyn (both starts) in steady
    speed and step length; the standing lean equal. 12 s walks (the speed is measured after 5 s)."""
    cases = tuple(c for c in engines.CASES if (c.slope_deg, c.f, c.theta0) in ((0, 0.5, 0.06), (0, 0.7, 0.06), (8, 0.5, 0.10),
                                                                         (10, 0.6, 0.12)) and not c.boundary)
    assert len(cases) == 4
    _, summary = engines.open_loop(tmp_path, cases, duration=12.0, workers=2)
    for s in summary:
        assert s["same_verdict"], s
        assert s["agrees"], s
        assert s["lean_difference_rad"] < 1e-9


def test_the_engine_is_recorded_and_a_mujoco_trial_replays_to_the_bit(tmp_path):
    """The same genome twice in one process and once in a fresh process: the same distance, bit for
    bit; the summary names the engine and MuJoCo's version."""
    settings = TrialSettings(model=MUJOCO, controller="reference")
    genes = [float(g) for g in np.random.default_rng(5).random(24)]
    scenario = get_scenario("paper").with_duration(3.0)
    a, b = run_trial(genes, scenario, settings), run_trial(genes, scenario, settings)
    assert a.fitness == b.fitness and a.summary["engine"] == "mujoco" and a.summary["mujoco"] == mujoco.__version__
    code = ("import sys, json; from tailwalker.trial.trial import TrialSettings, run_trial; "
            "from tailwalker.model.scenarios import get_scenario; from tailwalker.model.parameters import ModelParameters; "
            "s = TrialSettings(model=ModelParameters().replace(solver={'engine': 'mujoco'}), controller='reference'); "
            f"print(repr(run_trial({genes!r}, get_scenario('paper').with_duration(3.0), s).fitness))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert float(out.strip().splitlines()[-1]) == a.fitness


def test_the_fmu_controller_drives_the_mujoco_biped_as_the_reference_does():
    genes = np.random.default_rng(6).random(24)
    scenario = get_scenario("paper").with_duration(2.0)
    fmu, ref = (run_trial(genes, scenario, TrialSettings(model=MUJOCO, controller=c)) for c in ("fmu", "reference"))
    assert fmu.fitness == pytest.approx(ref.fitness, abs=1e-9)
    np.testing.assert_allclose(fmu.series["theta0"], ref.series["theta0"], atol=1e-12)


def test_an_engine_that_does_not_exist_is_named():
    with pytest.raises(ValueError, match="solver.engine = 'bullet': expected one of exudyn, mujoco"):
        ModelParameters().replace(solver={"engine": "bullet"})


def test_a_missing_mujoco_says_how_to_install_it(monkeypatch):
    import builtins

    from tailwalker.model import mujoco_simulation

    real = builtins.__import__

    def no_mujoco(name, *args, **kwargs):
        if name == "mujoco":
            raise ImportError("No module named 'mujoco'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_mujoco)
    with pytest.raises(ValueError, match=r"pip install -e \"\.\[mujoco\]\""):
        mujoco_simulation.load_mujoco()


def test_an_evolution_in_mujoco_records_its_engine_and_confirms_in_exudyn(tmp_path):
    """A small run with --engine mujoco: its config says mujoco, its best.json replays to the bit with
    ``trial``, and confirm.csv holds the best genome's fitness in both engines, the Exudyn one equal
    to a trial of the same genome in Exudyn."""
    cfg = tmp_path / "c.toml"
    cfg.write_text("[evolution]\npopulation = 4\nelites = 1\ngenerations = 2\nseed = 3\n[trial]\nduration = 1.0\n")
    run = tmp_path / "run"
    cli = [sys.executable, "-m", "tailwalker.studies.cli"]
    subprocess.run(cli + ["evolve", "--config", str(cfg), "--engine", "mujoco", "--workers", "1",
                          "--no-fmu-export", "--out", str(run)], check=True, capture_output=True)
    best = json.loads((run / "best.json").read_text())
    assert best["config"]["model"]["solver"]["engine"] == "mujoco"
    subprocess.run(cli + ["trial", "--genome", str(run / "best.json"), "--out", str(tmp_path / "t")], check=True,
                   capture_output=True)
    replay = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert replay["engine"] == "mujoco" and replay["fitness_m"] == best["fitness_m"]
    rows = json.loads((run / "confirm.json").read_text())["rows"]
    assert rows[0]["genes"] == best["genes"] and rows[0]["fitness_m"] == best["fitness_m"]
    ex = with_overrides(load_config(cfg), engine="exudyn")
    assert rows[0]["exudyn_fitness_m"] == run_trial(best["genes"], ex.scenario(), ex.settings).fitness
    assert (run / "confirm.csv").read_text().startswith("source,mujoco_fitness_m")
