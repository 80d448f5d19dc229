"""studies/slopes.py: what counts as walking, the slope limits, and the scenarios the two studies run."""
import math

import pytest

from tailwalker.studies.slopes import scenario_for, walk_limits, walked
from tailwalker.studies.walking import MIN_SPEED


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


def test_slope_range_walks_onto_the_slope_and_initial_conditions_start_on_it():
    walk_on = scenario_for("slope-range", 6.0, 25.0, 5.0)
    assert walk_on.slope(4.99) == 0.0 and walk_on.slope(5.0) == pytest.approx(math.radians(6))
    start_on = scenario_for("initial-conditions", 6.0, 25.0, 5.0)
    assert start_on.slope(0.0) == pytest.approx(math.radians(6)) and start_on.duration == 25.0
