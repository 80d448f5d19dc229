"""The Morris screening and the Sobol indices of the open quantities (studies/sensitivity.py,
studies/sobol.py): their samples, their analyses on models whose answer is known, and the study end to
end in MuJoCo on a tiny budget."""
import csv
import json
from pathlib import Path

import numpy as np
import pytest

from tailwalker.studies import cli, sensitivity, sobol
from tailwalker.studies.calibration import OPEN_QUANTITIES
from tailwalker.studies.jobs import RESULTS

BY_KEY = {q.key: q for q in sensitivity.QUANTITIES}
#: three quantities: two of the feet and the ankle's zero
THREE = (BY_KEY["robot.foot_width"], BY_KEY["robot.foot_length"], BY_KEY["actuator.ankle_zero"])


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_every_open_quantity_and_the_ankle_zero_are_screened():
    keys = [q.key for q in sensitivity.QUANTITIES]
    assert keys[:-1] == [q.key for q in OPEN_QUANTITIES] and keys[-1] == "actuator.ankle_zero"
    assert len(set(keys)) == len(keys)
    assert {o.group for o in sensitivity.outputs_of("both")} == {"walks", "claims"}
    assert all(o.group == "walks" for o in sensitivity.outputs_of("walks"))


def test_the_sample_is_reproducible_from_the_seed():
    a = sensitivity.sample(THREE, 4, 4, seed=3)
    b = sensitivity.sample(THREE, 4, 4, seed=3)
    c = sensitivity.sample(THREE, 4, 4, seed=4)
    assert a.shape == (4 * (len(THREE) + 1), len(THREE))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert set(np.round(a.ravel(), 9)) <= {0.0, round(1 / 3, 9), round(2 / 3, 9), 1.0}  # the 4-level grid
    for u in a:  # every physical value inside its bounds
        for q, v in zip(THREE, sensitivity.values(THREE, u).values()):
            assert q.low - 1e-12 <= v <= q.high + 1e-12


def analytic_walk(overrides, walk_spec, tail_direction=1.0, staircase=()):
    """A stand-in for the calibration's walk: the level speed rises by 0.08 m/s across the foot
    width's bounds and does not depend on the foot length; the 8 degree speed depends on both."""
    w = BY_KEY["robot.foot_width"].unit(overrides["robot"]["foot_width"])
    length = BY_KEY["robot.foot_length"].unit(overrides["robot"]["foot_length"])
    speed = 0.1 + 0.08 * w if walk_spec["slope_deg"] == 0 else 0.05 + 0.02 * w * length
    return {"status": "ok", "simulated_time_s": walk_spec["duration"], "steady_speed_mps": speed,
            "step_length_m": speed / (2 * walk_spec["frequency"]), "distance_m": speed * walk_spec["duration"],
            "lateral_drift_m": 0.01, "heading_change_rad": 0.0}


def test_the_analysis_ranks_a_quantity_that_matters_above_one_that_does_not(tmp_path, monkeypatch):
    monkeypatch.setattr(sensitivity, "walk", analytic_walk)
    rows = sensitivity.study(tmp_path, trajectories=6, levels=4, seed=2, engine="mujoco", which="walks",
                             duration=20.0, workers=1, quantities=THREE, say=lambda s: None)
    speed = {r["quantity"]: r for r in rows if r["output"] == "flat_speed"}
    assert speed["robot.foot_width"]["rank"] == 1
    assert speed["robot.foot_width"]["mu_star"] == pytest.approx(0.08)  # the change across the whole bounds
    assert speed["robot.foot_width"]["sigma"] == pytest.approx(0.0, abs=1e-12)  # linear, no interaction
    assert speed["robot.foot_length"]["mu_star"] == pytest.approx(0.0, abs=1e-12)
    assert speed["actuator.ankle_zero"]["mu_star"] == pytest.approx(0.0, abs=1e-12)
    up8 = {r["quantity"]: r for r in rows if r["output"] == "up8_speed"}
    assert up8["robot.foot_length"]["mu_star"] > 0 and up8["robot.foot_length"]["sigma"] > 0  # an interaction
    assert up8["actuator.ankle_zero"]["rank"] == 3


def test_the_claims_outputs_count_the_slopes_upward_without_a_gap():
    def rows(walked_slopes, a=True, b=False):
        out = []
        for t in sensitivity.claim_trials():
            if t["kind"] == "slope":
                out.append({"status": "ok", "walks": t["slope_deg"] in walked_slopes})
            elif t["spec"] == "paper":
                out.append({"status": "ok", "fitness_m": 3.4, "walks": True})
            else:
                walks = a if t["spec"] == "scenario-a" else b
                out.append({"status": "ok", "forward_m": 4.9 if walks else -0.2, "walks": walks})
        return out

    got = sensitivity.claim_outputs(rows({6, 8, 12}))
    assert got == {"paper_distance": 3.4, "steepest_slope": 8.0, "scenario_a": 4.9, "scenario_b": -0.2,
                   "scenarios_walked": 1.0}
    assert sensitivity.claim_outputs(rows({8, 10, 12}))["steepest_slope"] == 4.0  # not even 6: below the scan
    assert sensitivity.claim_outputs(rows({6, 8, 10, 12}, b=True))["steepest_slope"] == 12.0


def test_the_study_runs_end_to_end_in_mujoco_and_a_rerun_runs_nothing_new(tmp_path):
    said = []
    rows = sensitivity.study(tmp_path, trajectories=2, levels=4, seed=1, engine="mujoco", which="both", duration=6.0,
                             workers=1, quantities=THREE, claim_scale=0.2, say=said.append)
    outputs = sensitivity.outputs_of("both")
    assert len(rows) == len(outputs) * len(THREE)
    table = read_csv(tmp_path / "sensitivity.csv")
    assert {r["output"] for r in table} == {o.name for o in outputs}
    assert all(float(r["mu_star"]) >= 0 and float(r["sigma"]) >= 0 for r in table)
    for o in outputs:  # ranked by mu*, largest first
        mu = [float(r["mu_star"]) for r in table if r["output"] == o.name]
        assert mu == sorted(mu, reverse=True)
    assert len(read_csv(tmp_path / "samples.csv")) == 2 * (len(THREE) + 1)
    for name in ("sensitivity_plane.png", "sensitivity_ranking.png", "sensitivity.json", RESULTS):
        assert (tmp_path / name).stat().st_size > 0
    info = json.loads((tmp_path / "sensitivity.json").read_text())
    assert info["engine"] == "mujoco" and info["trajectories"] == 2
    recorded = (tmp_path / RESULTS).read_text().splitlines()
    assert len(recorded) == info["simulations"] > 0
    assert all(json.loads(line).get("status") != "error" for line in recorded)

    again = []
    rerun = sensitivity.study(tmp_path, trajectories=2, levels=4, seed=1, engine="mujoco", which="both", duration=6.0,
                              workers=1, quantities=THREE, claim_scale=0.2, say=again.append)
    assert (tmp_path / RESULTS).read_text().splitlines() == recorded  # nothing ran again
    assert any(f"{len(recorded)} of {len(recorded)} results already" in s for s in again)
    assert rerun == rows


@pytest.mark.parametrize("option, message", [(["--trajectories", "1"], "--trajectories 1"),
                                             (["--levels", "3"], "--levels 3"),
                                             (["--duration", "5"], "--duration 5.0"),
                                             (["--method", "sobol", "--samples", "12"], "--samples 12"),
                                             (["--outputs", "claims", "--genome", "nowhere.json"], "--genome nowhere.json")])
def test_a_bad_option_is_a_one_line_error(tmp_path, capsys, option, message):
    assert cli.main(["study", "sensitivity", "--out", str(tmp_path / "s"), *option]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / "s").exists()


def test_a_larger_sample_keeps_the_first_trajectories():
    """More --trajectories on the same seed and folder adds trajectories: the finished ones are reused."""
    small, large = sensitivity.sample(THREE, 3, 4, seed=5), sensitivity.sample(THREE, 5, 4, seed=5)
    np.testing.assert_array_equal(small, large[:len(small)])


def test_sobol_indices_of_a_product_are_the_analytic_ones():
    """y = u1 u2 with u uniform on [0, 1]: Var y = 7/144 and Var E[y | u1] = 1/48, so S1 = 3/7 for
    each factor and ST = 1 - S1 of the other = 4/7; the third quantity does nothing."""
    x = sobol.sample(THREE, 1024, seed=1)
    assert x.shape == (1024 * (len(THREE) + 2), len(THREE))
    r = sobol.analyse(THREE, x[:, 0] * x[:, 1], seed=1)
    np.testing.assert_allclose(r["S1"][:2], 3 / 7, atol=0.01)
    np.testing.assert_allclose(r["ST"][:2], 4 / 7, atol=0.01)
    assert r["S1"][2] == 0.0 and r["ST"][2] == 0.0
    assert all(0 < c < 0.1 for c in r["S1_conf"][:2])
    constant = sobol.analyse(THREE, np.ones(len(x)), seed=1)  # no variance: nothing to share
    assert all((v == 0).all() for v in constant.values())


def test_a_larger_sobol_sample_keeps_the_first_points():
    small, large = sobol.sample(THREE, 8, seed=5), sobol.sample(THREE, 32, seed=5)
    np.testing.assert_array_equal(small, large[:len(small)])
    assert not np.array_equal(small, sobol.sample(THREE, 8, seed=6))


def test_the_sobol_study_finds_the_stand_ins_indices_and_grows_on_its_folder(tmp_path, monkeypatch):
    """The stand-in's level speed is linear in the foot width alone (S1 = ST = 1) and its 8 degree
    speed is the product of the foot's width and length (S1 3/7, ST 4/7 each); a larger --samples on
    the folder runs only the new points."""
    monkeypatch.setattr(sensitivity, "walk", analytic_walk)
    sensitivity.study(tmp_path, seed=2, engine="mujoco", which="walks", workers=1, quantities=THREE,
                      say=lambda s: None, method="sobol", samples=32)
    first = (tmp_path / RESULTS).read_text().splitlines()
    assert len(first) == 32 * (len(THREE) + 2) * 3
    rows = sensitivity.study(tmp_path, seed=2, engine="mujoco", which="walks", workers=1, quantities=THREE,
                             say=lambda s: None, method="sobol", samples=128)
    grown = (tmp_path / RESULTS).read_text().splitlines()
    assert grown[:len(first)] == first and len(grown) == 128 * (len(THREE) + 2) * 3
    flat = {r["quantity"]: r for r in rows if r["output"] == "flat_speed"}
    assert flat["robot.foot_width"]["rank"] == 1
    assert flat["robot.foot_width"]["S1"] == pytest.approx(1.0, abs=0.01)
    assert flat["robot.foot_width"]["ST"] == pytest.approx(1.0, abs=0.01)
    assert flat["robot.foot_width"]["output_sd"] == pytest.approx(0.08 / 12 ** 0.5, rel=0.02)  # a uniform's sd
    for key in ("robot.foot_length", "actuator.ankle_zero"):
        assert flat[key]["S1"] == 0.0 and flat[key]["ST"] == 0.0
    up8 = {r["quantity"]: r for r in rows if r["output"] == "up8_speed"}
    for key in ("robot.foot_width", "robot.foot_length"):
        assert up8[key]["S1"] == pytest.approx(3 / 7, abs=0.08)
        assert up8[key]["ST"] == pytest.approx(4 / 7, abs=0.08)
    assert up8["actuator.ankle_zero"]["rank"] == 3 and up8["actuator.ankle_zero"]["ST"] == 0.0
    info = json.loads((tmp_path / "sensitivity.json").read_text())
    assert info["method"] == "sobol" and info["samples"] == 128 and info["points"] == 128 * (len(THREE) + 2)
    assert [r["samples"] for r in info["runs"]] == [32, 128]
    assert len(read_csv(tmp_path / "samples.csv")) == info["points"]
    assert (tmp_path / "sensitivity_ranking.png").stat().st_size > 0
    assert not (tmp_path / "sensitivity_plane.png").exists()
    assert "S1 / ST" in (tmp_path / "sensitivity.md").read_text()


MODEL_MD = Path(__file__).resolve().parent.parent / "docs" / "model.md"
FOLDERS = {"walks": "figures/sensitivity/walks", "claims": "figures/sensitivity/claims"}


@pytest.mark.parametrize("which", sorted(FOLDERS))
def test_the_docs_tables_are_the_committed_csvs(which):
    """docs/model.md's sensitivity tables are their folders' sensitivity.csv (the study's sensitivity.md)."""
    folder = MODEL_MD.parent / FOLDERS[which]
    rows = read_csv(folder / "sensitivity.csv")
    table = sensitivity.markdown(rows, sensitivity.QUANTITIES, sensitivity.outputs_of(which))
    assert table == (folder / "sensitivity.md").read_text()
    text = MODEL_MD.read_text()
    section = text[text.index("## Sensitivity: which open quantity moves which number"):
                   text.index("## MuJoCo: the same robot in a second engine")]
    assert table in section
