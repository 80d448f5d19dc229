"""The calibration's chosen robots side by side (studies/calibration_seeds.py), with a stand-in walk
whose numbers follow from the robot and the engine."""
import json
import math
from pathlib import Path

import pytest

from tailwalker.model.parameters import ModelParameters
from tailwalker.studies import calibration_seeds as seeds
from tailwalker.studies.calibration import SEARCHED, WALKS, cost
from tailwalker.studies.cli import main
from tailwalker.studies.jobs import RESULTS

CALIBRATION = Path(__file__).resolve().parent.parent / "docs" / "figures" / "calibration"
WIDTH = next(q for q in SEARCHED if q.key == "robot.foot_width")


def stand_in(overrides, walk_spec, tail_direction=1.0, staircase=()):
    """Level speed 0.1 m/s plus 0.1 per the foot width's place between its bounds, 0.01 more in
    MuJoCo; 8 degrees at 0.08 m/s (theta0 0.10) and 0.04 m/s (0.06); a robot with feet narrower than
    80 mm falls at 3 s on 8 degrees."""
    width = overrides["robot"]["foot_width"]
    mujoco = overrides.get("solver", {}).get("engine") == "mujoco"
    speed = {0.0: 0.1 + 0.1 * WIDTH.unit(width) + 0.01 * mujoco}.get(walk_spec["slope_deg"],
                                                                      0.08 if walk_spec["theta0"] > 0.08 else 0.04)
    fell = walk_spec["slope_deg"] > 0 and width < 0.08
    return {"status": "fell" if fell else "ok", "simulated_time_s": 3.0 if fell else walk_spec["duration"],
            "steady_speed_mps": float("nan") if fell else speed, "step_length_m": speed / (2 * walk_spec["frequency"]),
            "distance_m": speed * 15, "lateral_drift_m": 0.03 * speed * 15, "heading_change_rad": math.radians(-2.0),
            "min_foot_clearance_m": 0.03, "realtime_factor": 1.0}


def calibration_folder(path, width, seed):
    path.mkdir(parents=True)
    values = {q.key: 0.5 * (q.low + q.high) for q in SEARCHED} | {"robot.foot_width": width}
    path.joinpath("calibrate.json").write_text(json.dumps(
        {"seed": seed, "candidates": 104, "cost": 12.5, "values": values,
         "fixed": {"torso_to_h_t": True, "ankle_reference": "gravity"}}))
    return path


def test_each_chosen_robot_walks_in_both_engines_and_a_rerun_walks_nothing_new(tmp_path, monkeypatch):
    monkeypatch.setattr(seeds, "walk", stand_in)
    robots = [seeds.read_robot(f"wide={calibration_folder(tmp_path / 'a', 0.16, 1)}"),
              seeds.read_robot(str(calibration_folder(tmp_path / 'b', 0.07, 2)))]
    assert [r.label for r in robots] == ["wide", "b"] and robots[1].seed == 2
    out = tmp_path / "out"
    rows = seeds.study(out, robots, ("exudyn", "mujoco"), say=lambda s: None)
    by = {(r["robot"], r["engine"]): r for r in rows}
    wide, narrow = by[("wide", "exudyn")], by[("b", "exudyn")]
    assert wide["robot.foot_width (place)"] == pytest.approx(1.0) and narrow["robot.foot_width (place)"] == pytest.approx(0.1)
    assert wide["flat_speed_mps"] == pytest.approx(0.2) and by[("wide", "mujoco")]["flat_speed_mps"] == pytest.approx(0.21)
    assert wide["split"] == pytest.approx(0.5) and wide["flat_drift_percent"] == pytest.approx(3.0)
    assert wide["flat_heading_deg"] == pytest.approx(-2.0)
    assert narrow["up8_status"] == "fell" and narrow["up8_speed_mps"] is None and narrow["split"] is None
    stats = {w.name: stand_in({"robot": {"foot_width": 0.16}}, {**w.__dict__}) for w in WALKS}
    assert wide["cost"] == pytest.approx(cost(stats))
    assert narrow["cost"] > 100  # a fall on 8 degrees
    md = (out / "seeds.md").read_text()
    assert "| `robot.foot_width` (0.06 to 0.16) | 0.16 (1.00) | 0.07 (0.10) | 0.90 |" in md
    assert "| b | mujoco |" in md and "fell at 3.0 s" in md
    assert (out / "seeds.png").stat().st_size > 0
    recorded = (out / RESULTS).read_text().splitlines()
    assert len(recorded) == 2 * 2 * len(WALKS)
    assert seeds.study(out, robots, ("exudyn", "mujoco"), say=lambda s: None) == rows
    assert (out / RESULTS).read_text().splitlines() == recorded
    fewer = seeds.study(out, robots, ("exudyn", "mujoco"), say=lambda s: None, only={"b": ["mujoco"]})
    assert [(r["robot"], r["engine"]) for r in fewer] == [("wide", "exudyn"), ("wide", "mujoco"), ("b", "mujoco")]
    assert "| b | exudyn |" not in (out / "seeds.md").read_text()
    assert "0.07 (0.10)" in (out / "seeds.md").read_text()  # its values stay in the table


def test_the_committed_calibration_reads_back_and_the_default_is_the_models():
    robot = seeds.read_robot(f"exudyn-seed1={CALIBRATION}")
    assert robot.label == "exudyn-seed1" and robot.seed == 1 and robot.reading == "gravity"
    assert robot.values["robot.foot_width"] == pytest.approx(0.11908661004508386)  # candidate 102
    default = seeds.default_robot("gravity")
    assert default.values["robot.foot_width"] == 0.113 and set(default.values) == {q.key for q in SEARCHED}


def test_a_folder_without_a_calibration_or_mixed_readings_are_one_line_errors(tmp_path, capsys):
    assert main(["study", "calibration-seeds", "--out", str(tmp_path / "o"), "--runs", str(tmp_path)]) == 2
    assert "no calibrate.json" in capsys.readouterr().err
    a = calibration_folder(tmp_path / "a", 0.1, 1)
    b = calibration_folder(tmp_path / "b", 0.1, 2)
    text = json.loads((b / "calibrate.json").read_text())
    text["fixed"]["ankle_reference"] = "foot"
    (b / "calibrate.json").write_text(json.dumps(text))
    assert main(["study", "calibration-seeds", "--out", str(tmp_path / "o"), "--runs", str(a), str(b)]) == 2
    assert "read eq. 1 differently (foot, gravity)" in capsys.readouterr().err
    assert main(["study", "calibration-seeds", "--out", str(tmp_path / "o"), "--runs", str(a),
                 "--only", "nobody=mujoco"]) == 2
    assert "--only nobody=mujoco" in capsys.readouterr().err


def stand_in_claim(genes, settings, trial):
    """The paper trial 30 m per metre of foot width, every slope walked by feet of 100 mm or wider,
    scenarios walked through by them; checks that the robot keeps the default's reading and zero."""
    robot, actuator = settings.model.robot, settings.model.actuator
    assert actuator.ankle_reference == "foot" and actuator.ankle_zero == ModelParameters().actuator.ankle_zero
    wide = robot.foot_width >= 0.1
    if trial["kind"] == "slope":
        return {"status": "ok" if wide else "fell", "walks": wide}
    if trial["spec"] == "paper":
        return {"status": "ok", "fitness_m": 30.0 * robot.foot_width, "walks": True}
    return {"status": "ok" if wide else "fell", "forward_m": 4.0 if wide else 0.5, "walks": wide}


def test_claims_measure_the_controller_on_each_robot_with_the_default_reading(tmp_path, monkeypatch):
    from tailwalker.studies import sensitivity

    monkeypatch.setattr(seeds, "walk", stand_in)
    monkeypatch.setattr(sensitivity, "claim_trial", stand_in_claim)
    robots = [seeds.read_robot(f"wide={calibration_folder(tmp_path / 'a', 0.16, 1)}"),
              seeds.read_robot(f"narrow={calibration_folder(tmp_path / 'b', 0.07, 2)}")]
    claims = seeds.read_claims(sensitivity.READER)
    rows = seeds.study(tmp_path / "out", robots, ("mujoco",), say=lambda s: None, claims=claims)
    wide, narrow = rows
    assert wide["paper_distance"] == pytest.approx(4.8) and wide["steepest_slope"] == 12.0
    assert wide["scenarios_walked"] == 2.0 and wide["scenario_b"] == 4.0
    assert narrow["paper_distance"] == pytest.approx(2.1) and narrow["steepest_slope"] == 4.0
    assert narrow["scenarios_walked"] == 0.0
    md = (tmp_path / "out" / "seeds.md").read_text()
    assert "| wide | mujoco | 4.80 | 12 | 4.00 | 4.00 | 2 of 2 |" in md
    assert "| narrow | mujoco | 2.10 | 4 | 0.50 | 0.50 | 0 of 2 |" in md
    with pytest.raises(ValueError, match="--genome .*nowhere.json: no such file"):
        seeds.read_claims(tmp_path / "nowhere.json")
