import math

import pytest

from tailwalker.model.slope import SlopeProfile


def test_staircase_of_the_paper():
    s = SlopeProfile.staircase([0, 2, 4, 6, 8], 5.0)
    assert s(0.0) == 0.0 and s(4.99) == 0.0
    assert s(5.0) == pytest.approx(math.radians(2))
    assert s(24.9) == pytest.approx(math.radians(8)) and s(100) == pytest.approx(math.radians(8))
    assert [seg[2] for seg in s.segments(25.0)] == pytest.approx([math.radians(d) for d in (0, 2, 4, 6, 8)])


def test_linear_profile_interpolates():
    s = SlopeProfile((0.0, 10.0), (0.0, 0.1), "linear")
    assert s(5.0) == pytest.approx(0.05)
    assert s(20.0) == pytest.approx(0.1)


@pytest.mark.parametrize("times, values, word", [
    ((0.0, 0.0), (0.0, 0.1), "increasing"),
    ((0.0,), (float("nan"),), "finite"),
    ((0.0,), (2.0,), "90 deg"),
    ((0.0, 1.0), (0.0,), "as many"),
])
def test_bad_profiles(times, values, word):
    with pytest.raises(ValueError, match=word):
        SlopeProfile(times, values)
