"""studies/cycles.py: a walk run from the default start, the mirrored start and at half the step,
reported as the cycles those small perturbations reach, not as one number."""
import math

import pytest

import mujoco  # noqa: F401  the test extra installs it: a missing mujoco is a failure, not a skip

from tailwalker.model.command import GaitCommand
from tailwalker.studies import calibration, cycles as cyc


@pytest.fixture(scope="module")
def level():
    """Level ground at f 0.6, theta0 0.06 in MuJoCo, 6 s per run (about 2 s in all)."""
    params = cyc.default_robot().replace(solver={"engine": "mujoco"})
    return cyc.cycles(params, GaitCommand(0.6, 9.5, 0.06, 0.5), 0.0, 6.0)


def test_three_runs_with_their_own_settings(level):
    runs = level["runs"]
    assert [r["run"] for r in runs] == ["default", "mirrored", "half-step"]
    assert [r["tail_direction"] for r in runs] == [1.0, -1.0, 1.0]
    # the step each run recorded in its summary, not the one asked for
    assert [r["step_size"] for r in runs] == pytest.approx([1e-3, 1e-3, 0.5e-3])
    assert {r["engine"] for r in runs} == {"mujoco"} and {r["variant"] for r in runs} == {"minimal"}
    assert all(r["status"] == "ok" and r["simulated_time_s"] == pytest.approx(6.0) for r in runs)


def test_the_mirrored_start_drifts_to_the_other_side(level):
    default, mirrored, _ = level["runs"]
    assert default["lateral_drift_m"] * mirrored["lateral_drift_m"] < 0


def test_the_spread_is_max_minus_min(level):
    for key in ("steady_speed_mps", "step_length_m"):
        values = [r[key] for r in level["runs"]]
        assert level["spread"][key] == pytest.approx(max(values) - min(values))
    assert level["all_walk"] and 1 <= len(level["cycles"]) <= 3


def test_a_fall_is_left_out_of_the_spread_and_the_cycles():
    runs = [{"run": "default", "status": "ok", "steady_speed_mps": 0.143, "step_length_m": 0.103},
            {"run": "mirrored", "status": "ok", "steady_speed_mps": 0.133, "step_length_m": 0.107},
            {"run": "half-step", "status": "fell", "steady_speed_mps": float("nan"), "step_length_m": 0.02,
             "simulated_time_s": 3.2}]
    found = cyc.summarize(runs)
    assert found["spread"]["steady_speed_mps"] == pytest.approx(0.010)
    assert found["spread"]["step_length_m"] == pytest.approx(0.004)
    assert found["cycles"] == pytest.approx([0.133, 0.143]) and not found["all_walk"]
    assert math.isnan(cyc.spread(runs[2:], "steady_speed_mps"))


def test_speeds_within_the_gaits_own_chaos_are_one_cycle():
    assert cyc.distinct([0.155, 0.153, 0.1545]) == pytest.approx([(0.153 + 0.1545 + 0.155) / 3])
    assert cyc.distinct([0.143, 0.133, 0.1335]) == pytest.approx([0.13325, 0.143])
    assert cyc.distinct([0.030, 0.032]) == pytest.approx([0.031])  # a slow walk's mm/s are noise too
    assert cyc.distinct([0.090, 0.073, 0.090]) == pytest.approx([0.073, 0.090])


def test_the_key_walks_are_the_calibrations():
    by_name = {w.name: w for w in calibration.WALKS}
    for walk, name in zip(cyc.KEY_WALKS, ("flat", "up8", "up8-low")):
        w = by_name[name]
        assert (walk.slope_deg, tuple(walk.command)) == (w.slope_deg, (w.frequency, w.stiffness, w.theta0, w.damping))
    assert (cyc.KEY_WALKS[3].slope_deg, tuple(cyc.KEY_WALKS[3].command)) == (0.0, (0.6, 9.5, 0.06, 0.5))
    assert cyc.default_robot().solver.variant == "minimal" and cyc.default_robot().solver.engine == "exudyn"


def test_the_table_shows_every_run_and_a_fall(level):
    fell = dict(level, runs=[dict(level["runs"][0], status="fell", simulated_time_s=2.5)] + level["runs"][1:],
                all_walk=False)
    text = cyc.table([(cyc.KEY_WALKS[3], level), (cyc.KEY_WALKS[2], fell)], 1.0)
    lines = text.splitlines()
    assert lines[0].startswith("| walk") and "mirrored start, 1 ms" in lines[0] and "default start, 0.5 ms" in lines[0]
    assert len(lines) == 4 and "fell at 2.5 s" in lines[3] and "(and a fall)" in lines[3]


def test_the_study_writes_its_runs_and_figure_and_reruns_nothing(tmp_path, capsys):
    """``tailwalker study cycles`` (2 s walks in MuJoCo): one CSV row per run, the JSON per walk, the
    markdown table and the figure; run again on its folder, it takes every run from results.jsonl."""
    import json

    from tailwalker.studies.cli import main

    out = tmp_path / "cycles"
    argv = ["study", "cycles", "--engine", "mujoco", "--duration", "2", "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    rows = (out / "cycles.csv").read_text().splitlines()
    assert rows[0].startswith("walk,slope_deg,f,K,theta0,b,run,") and len(rows) == 1 + 3 * len(cyc.KEY_WALKS)
    walks = json.loads((out / "cycles.json").read_text())
    assert walks["engine"] == "mujoco" and [w["walk"] for w in walks["walks"]] == [w.name for w in cyc.KEY_WALKS]
    assert (out / "cycles.md").read_text().startswith("| walk") and (out / "cycles.png").stat().st_size > 10_000
    first = (out / "cycles.csv").read_text()
    capsys.readouterr()
    assert main(argv) == 0
    assert "12 of 12 results already" in capsys.readouterr().err and (out / "cycles.csv").read_text() == first
