"""studies/slopes.py: what counts as walking, the slope limits, and the scenarios the two studies run."""
import math

import pytest

from tailwalker.studies.slopes import MIN_SPEED, contiguous_limits, scenario_for, walk_limits, walked


def test_walked_needs_ok_status_and_forward_speed():
    assert walked({"status": "ok", "speed_on_slope_mps": MIN_SPEED})
    assert not walked({"status": "ok", "speed_on_slope_mps": MIN_SPEED / 2})   # standing, or sliding back
    assert not walked({"status": "ok", "speed_on_slope_mps": -0.05})
    assert not walked({"status": "fell", "speed_on_slope_mps": 0.1})
    assert not walked({"status": "ok", "speed_on_slope_mps": math.nan})
    assert not walked({"status": "ok"})


@pytest.mark.parametrize("walks, expected", [
    ({-4: False, -2: True, 0: True, 2: True, 4: False, 6: True}, (2, -2)),  # a gap ends the range
    ({0: False, 2: True}, (None, None)),                                  # nothing from 0
    ({1: True, 2: True, 3: False}, (2, None)),                            # no downhill tested
    ({-1: True, 0: True}, (0, -1)),
])
def test_limits_count_outward_from_zero_without_gaps(walks, expected):
    assert contiguous_limits(walks) == expected


def test_walk_limits_reads_result_rows():
    rows = [{"slope_deg": s, "status": "ok" if s < 3 else "fell", "speed_on_slope_mps": 0.05} for s in range(-2, 6)]
    assert walk_limits(rows) == (2, -2)


def test_slope_range_walks_onto_the_slope_and_initial_conditions_start_on_it():
    walk_on = scenario_for("slope-range", 6.0, 25.0, 5.0)
    assert walk_on.slope(4.99) == 0.0 and walk_on.slope(5.0) == pytest.approx(math.radians(6))
    start_on = scenario_for("initial-conditions", 6.0, 25.0, 5.0)
    assert start_on.slope(0.0) == pytest.approx(math.radians(6)) and start_on.duration == 25.0
