"""studies/slopes.py: what counts as walking, the slope limits, and the scenarios the two studies run."""
import math

import pytest

from tailwalker.studies.slopes import reach, scenario_for, walk_limits, walked
from tailwalker.trial.walking import MIN_SPEED


def test_walked_needs_ok_status_and_forward_speed():
    assert walked({"status": "ok", "speed_on_slope_mps": MIN_SPEED})
    assert not walked({"status": "ok", "speed_on_slope_mps": MIN_SPEED / 2})   # standing, or sliding back
    assert not walked({"status": "ok", "speed_on_slope_mps": -0.05})
    assert not walked({"status": "fell", "speed_on_slope_mps": 0.1})
    assert not walked({"status": "ok", "speed_on_slope_mps": math.nan})
    assert not walked({"status": "ok"})


def test_walk_limits_reads_result_rows():
    rows = [{"slope_deg": s, "status": "ok" if s < 3 else "fell", "speed_on_slope_mps": 0.05} for s in range(-2, 6)]
    assert walk_limits(rows) == (2, -2)


def test_reach_names_the_range_from_0_or_else_the_slopes_walked():
    """A scan through 0 reads as a range; a scan of steep slopes only (no 0) or one whose 0 falls
    names the slopes it walked, never a range with a missing end."""
    def rows(walking, slopes):
        return [{"slope_deg": s, "status": "ok" if s in walking else "fell", "speed_on_slope_mps": 0.05}
                for s in slopes]

    assert reach(rows({-2, -1, 0, 1, 2}, range(-3, 6))) == "walks from -2 to 2 deg"
    assert reach(rows({-2, -1, 0, 1, 2, 4}, range(-3, 6))) == "walks from -2 to 2 deg, and beyond a gap 4 deg"
    # limits both 0: not "walks from 0 to 0 deg"
    assert reach(rows({0}, range(-2, 3))) == "walks level ground (0 deg) but not the slopes next to it"
    assert reach(rows({0, 2}, range(-2, 3))) == "walks level ground (0 deg) but not the slopes next to it, and beyond a gap 2 deg"
    assert reach(rows({0, 1}, range(0, 3))) == "walks from 0 to 1 deg"
    assert reach(rows({0}, [0])) == "walks level ground (0 deg) only"
    assert reach(rows({7, 8, 10}, range(7, 13))) == "walks 7, 8, 10 deg"
    assert reach(rows({3}, range(-2, 5))) == "walks 3 deg"
    assert reach(rows(set(), range(0, 3))) == "walks none of the slopes tested"


def test_slope_range_walks_onto_the_slope_and_initial_conditions_start_on_it():
    walk_on = scenario_for("slope-range", 6.0, 25.0, 5.0)
    assert walk_on.slope(4.99) == 0.0 and walk_on.slope(5.0) == pytest.approx(math.radians(6))
    start_on = scenario_for("initial-conditions", 6.0, 25.0, 5.0)
    assert start_on.slope(0.0) == pytest.approx(math.radians(6)) and start_on.duration == 25.0


def test_progress_is_signed_and_a_backwards_run_does_not_walk():
    """Eq. 15 gives 0.58 m for a torso that went from +0.02 to -0.43 m and 0.37 m sideways; the
    forward progress is -0.45 m, the lateral drift +0.37 m, and neither study counts it as walking."""
    import numpy as np

    from tailwalker.model.gait import distance
    from tailwalker.studies.scenarios import walked_through
    from tailwalker.trial.walking import Progress, trial_title

    series = {"t": np.array([0.0, 35.0]), "torso_x": np.array([0.02, -0.43]), "torso_z": np.array([0.0, 0.37]),
              "slope": np.radians([10.0, -2.0])}
    moved = Progress.of(series)
    assert moved.forward == pytest.approx(-0.45) and moved.lateral == pytest.approx(0.37)
    assert distance(series) == pytest.approx(0.58, abs=0.005)
    assert walked_through({"status": "ok", "forward_m": moved.forward, "time_s": 35.0}) is False
    assert walked_through({"status": "ok", "forward_m": 0.45, "time_s": 35.0}) is True
    assert walked_through({"status": "fell", "forward_m": 0.45, "time_s": 35.0}) is False
    assert not walked({"status": "ok", "speed_on_slope_mps": 0.05, "forward_m": -0.1})  # forward on the slope, behind its start
    title = trial_title("scenario-a", "ok", series, distance(series))
    assert title == "scenario scenario-a: ok, forward -0.45 m, lateral +0.37 m (eq. 15 distance 0.58 m)"
    assert trial_title("b", "fell", series, 1.0).startswith("scenario b: fell at 35.0 s on -2 deg, forward -0.45 m")
    # a scenario's name never reads as a claim of the paper
    assert trial_title("paper", "fell", series, 1.0).startswith("scenario paper (the paper's trial): fell at 35.0 s")
    assert trial_title("paper", "ok", series, 1.0, "first 5 s").startswith("scenario paper (the paper's trial), first 5 s: ok")
