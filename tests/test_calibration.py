"""The calibration's cost, its search space and its resumable search (with a stand-in walk)."""
import csv
import dataclasses
import math

import pytest

from tailwalker.model.config import load_model
from tailwalker.model.parameters import ModelParameters
from tailwalker.studies import calibrate
from tailwalker.studies.calibration import OPEN_QUANTITIES, SEARCHED, TARGETS, WALKS, candidate, cost, terms


def at_targets() -> dict:
    """Walk statistics that meet every target exactly."""
    flat = {"status": "ok", "simulated_time_s": 20.0, "steady_speed_mps": 0.17, "step_length_m": 0.12,
            "distance_m": 3.4, "lateral_drift_m": 0.01, "heading_change_rad": 0.01}
    up8 = dict(flat, steady_speed_mps=0.08, step_length_m=0.08)
    low = dict(up8, steady_speed_mps=0.05)
    return {"flat": flat, "up8": up8, "up8-low": low}


def test_the_paper_numbers_cost_nothing():
    assert cost(at_targets()) == 0.0


def test_each_miss_costs_in_units_of_its_tolerance():
    s = at_targets()
    s["flat"]["steady_speed_mps"] = 0.17 - 2 * TARGETS["flat_speed"].tolerance
    assert terms(s)["flat_speed"] == pytest.approx(4.0)
    s = at_targets()
    s["up8-low"]["steady_speed_mps"] = 0.08  # as fast as theta0 0.10: Table 2's split does not hold
    assert terms(s)["split"] == pytest.approx(((1.0 - 0.8) / TARGETS["split"].tolerance) ** 2)
    s = at_targets()
    s["flat"]["lateral_drift_m"] = 0.07 * 3.4  # 7 % of the distance
    assert terms(s)["drift"] == pytest.approx(4.0)
    s = at_targets()
    s["flat"]["heading_change_rad"] = -math.radians(7)
    assert terms(s)["heading"] == pytest.approx(4.0)


def test_a_fall_costs_more_than_any_miss_and_more_the_earlier_it_comes():
    early, late = at_targets(), at_targets()
    early["up8"].update(status="fell", simulated_time_s=2.0)
    late["up8"].update(status="fell", simulated_time_s=18.0)
    assert cost(early) > cost(late) > 100.0
    low_falls = at_targets()
    low_falls["up8-low"].update(status="fell", simulated_time_s=3.0, steady_speed_mps=float("nan"))
    assert cost(low_falls) == 0.0  # the split wants theta0 0.06 on 8 degrees to do worse


def test_the_search_space_stays_inside_its_bounds():
    low = candidate([-1.0] * len(SEARCHED))
    high = candidate([2.0] * len(SEARCHED))
    for q in SEARCHED:
        assert low[q.group][q.name] == q.low and high[q.group][q.name] == q.high
    for q in OPEN_QUANTITIES:  # the ones held in the search keep their default inside their bounds
        assert q.low < q.high and q.why
        assert q.searched or q.low <= getattr(getattr(ModelParameters(), q.group), q.name) <= q.high
    assert high["actuator"]["ankle_reference"] == "gravity" and high["robot"]["torso_to_h_t"] is True


def test_the_chosen_robot_is_a_config_every_command_reads(tmp_path):
    values = {q.key: q.value(0.25) for q in SEARCHED}
    calibrate.write_config(values, tmp_path / "chosen.toml", "a test")
    params = load_model(tmp_path / "chosen.toml")
    for q in SEARCHED:
        assert getattr(getattr(params, q.group), q.name) == pytest.approx(values[q.key], rel=1e-15)
    assert params.actuator.ankle_reference == "gravity" and params.robot.torso_to_h_t
    assert params.actuator.ankle_zero == 0.0  # the zero the geometry's search holds, not the default's


calls: list = []


def stand_in(overrides, walk_spec, tail_direction=1.0, staircase=()):
    """A walk in no time: a smooth function of two of the searched quantities."""
    calls.append(1)
    r = overrides["robot"]
    speed = 0.1 + 0.5 * r["tail_tip_mass_fraction"] * r["foot_width"] + 0.01 * walk_spec["slope_deg"] / 8
    return {"status": "ok", "simulated_time_s": walk_spec["duration"], "steady_speed_mps": speed,
            "step_length_m": speed * 0.7, "distance_m": 3.0, "lateral_drift_m": 0.0, "heading_change_rad": 0.0}


def test_the_search_replays_from_its_folder(tmp_path, monkeypatch):
    """Same seed, same costs: a rerun on the folder asks for the same candidates and finds every walk
    in results.jsonl, so a killed search resumes where it was (nothing is walked twice)."""
    calls.clear()
    monkeypatch.setattr(calibrate, "walk", stand_in)
    first = calibrate.search(tmp_path, workers=1, budget=8, seed=3, popsize=4, say=lambda s: None)
    assert len(first) == 8 and len(calls) == 8 * len(WALKS)
    again = calibrate.search(tmp_path, workers=1, budget=8, seed=3, popsize=4, say=lambda s: None)
    assert again == first and len(calls) == 8 * len(WALKS)
    assert (tmp_path / "calibrate.csv").is_file() and (tmp_path / "calibrate.png").is_file()


def test_the_search_on_a_dask_cluster_equals_the_local_one(tmp_path, monkeypatch):
    """The walks on a Dask client's executor (threads here, so the stand-in walk is seen) give the
    same candidates and costs as the local run."""
    from dask import distributed  # the test extra installs Dask: missing, this fails, not skips
    monkeypatch.setattr(calibrate, "walk", stand_in)
    local = calibrate.search(tmp_path / "local", workers=1, budget=8, seed=4, popsize=4, say=lambda s: None)
    with distributed.Client(distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None)) as client:
        remote = calibrate.search(tmp_path / "dask", workers=1, budget=8, seed=4, popsize=4, say=lambda s: None,
                                  executor=client.get_executor())
    assert remote == local


def test_a_dask_address_nobody_answers_is_named():
    import dask.distributed  # noqa: F401  (missing, this fails, not skips)

    with pytest.raises(ValueError, match="no Dask scheduler answered"):
        calibrate._dask_client("tcp://127.0.0.1:1")


def test_the_reading_of_eq_1_is_the_calibrations_choice():
    """--ankle-reference foot: every candidate (and the chosen config) measures theta0 from the foot."""
    from tailwalker.studies.calibration import candidate

    assert candidate([0.5] * len(SEARCHED), "foot")["actuator"]["ankle_reference"] == "foot"
    assert candidate([0.5] * len(SEARCHED))["actuator"]["ankle_reference"] == "gravity"


#: the stand-in's paper numbers per walk: speed, step (the cost's targets; the low walk at a third)
PAPER_WALKS = {"flat": (0.17, 0.12), "up8": (0.08, 0.08), "up8-low": (0.027, 0.03)}


def zero_stand_in(overrides, walk_spec, tail_direction=1.0, staircase=()):
    """A walk in no time whose gait is the paper's at q's zero 0.05 and worse either side of it."""
    calls.append(overrides["actuator"])
    speed, step = PAPER_WALKS.get(walk_spec["name"], (0.1, 0.1))
    miss = abs(overrides["actuator"].get("ankle_zero", 0.0) - 0.05)
    return {"status": "ok", "simulated_time_s": walk_spec["duration"], "steady_speed_mps": speed - miss,
            "step_length_m": step - miss, "distance_m": 3.0, "lateral_drift_m": 0.0, "heading_change_rad": 0.0}


def test_a_scan_walks_one_quantity_of_the_default_robot_and_writes_the_best(tmp_path, monkeypatch):
    """--scan actuator.ankle_zero=...: one candidate per value, the rest of the robot the default's
    geometry; the chosen config holds the best value, the reading asked for and that geometry."""
    calls.clear()
    monkeypatch.setattr(calibrate, "walk", zero_stand_in)
    key, values = calibrate.parse_scan("actuator.ankle_zero=0.0,0.05,0.1")
    summary = calibrate.study(tmp_path, workers=1, budget=0, seed=1, reading="foot", scanned=(key, values))
    assert summary["scanned"] == key and summary["values"][key] == 0.05 and summary["cost"] < 1e-20
    rows = list(csv.DictReader(open(tmp_path / "calibrate.csv")))
    assert [float(r[key]) for r in rows] == values
    assert {a["ankle_reference"] for a in calls} == {"foot"}
    chosen = load_model(tmp_path / "chosen.toml")
    default = ModelParameters()
    assert chosen.actuator.ankle_zero == 0.05 and chosen.actuator.ankle_reference == "foot"
    assert chosen.robot == default.robot


@pytest.mark.parametrize("text", ["ankle_zero=0.1", "actuator.nope=0.1", "actuator.ankle_zero=a", "actuator.ankle_zero="])
def test_a_scan_that_names_no_parameter_or_no_numbers_is_named(text):
    with pytest.raises(ValueError, match="--scan"):
        calibrate.parse_scan(text)


def test_the_zero_is_searched_only_when_asked(tmp_path, monkeypatch):
    """--search-zero adds actuator.ankle_zero, inside its bounds, to the searched quantities; without
    it every candidate holds the zero square to the foot."""
    from tailwalker.studies.calibration import ANKLE_ZERO

    monkeypatch.setattr(calibrate, "walk", zero_stand_in)
    calls.clear()
    calibrate.search(tmp_path / "held", workers=1, budget=4, seed=2, popsize=4, say=lambda s: None, reading="foot")
    assert {a["ankle_zero"] for a in calls} == {0.0}
    calls.clear()
    rows = calibrate.search(tmp_path / "searched", workers=1, budget=4, seed=2, popsize=4, say=lambda s: None,
                            reading="foot", search_zero=True)
    zeros = [r[ANKLE_ZERO.key] for r in rows]
    assert len(set(zeros)) == 4 and all(ANKLE_ZERO.low <= z <= ANKLE_ZERO.high for z in zeros)
    assert sorted({a["ankle_zero"] for a in calls}) == sorted(zeros)


def test_the_engine_reaches_every_walk_and_exudyn_keeps_its_keys(tmp_path):
    """``--engine mujoco`` walks every candidate in MuJoCo at its own 1 ms step (the search's 2 ms
    is Exudyn's); with Exudyn the overrides, and so the results' keys of existing folders, are as
    before (no engine named)."""
    exudyn, mujoco = candidate({}, "foot"), candidate({}, "foot", "mujoco")
    assert "engine" not in exudyn["solver"] and mujoco["solver"]["engine"] == "mujoco"
    assert calibrate._searched(exudyn)["solver"]["step_size"] == calibrate.SEARCH_STEP
    assert "step_size" not in calibrate._searched(mujoco)["solver"]
    spec = dataclasses.asdict(dataclasses.replace(WALKS[0], duration=6.0))
    walked = calibrate.walk(mujoco, spec)
    assert walked["steady_speed_mps"] == calibrate.walk(mujoco, spec)["steady_speed_mps"]  # deterministic
    assert calibrate.walk(candidate({}, "foot"), spec)["steady_speed_mps"] != walked["steady_speed_mps"]
