"""trial/walking.py: the slope limits counted outward from 0."""
import pytest

from tailwalker.trial.walking import contiguous_limits


@pytest.mark.parametrize("walks, expected", [
    ({-4: False, -2: True, 0: True, 2: True, 4: False, 6: True}, (2, -2)),  # a gap ends the range
    ({0: False, 2: True}, (None, None)),                                  # nothing from 0
    ({1: True, 2: True, 3: False}, (2, None)),                            # no downhill tested
    ({-1: True, 0: True}, (0, -1)),
])
def test_limits_count_outward_from_zero_without_gaps(walks, expected):
    assert contiguous_limits(walks) == expected
