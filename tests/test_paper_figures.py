"""The per-segment table of a trial on a changing slope (paper Fig. 15, and the controller's
commands per segment), from a synthetic series whose every number is known."""
import math

import numpy as np
import pytest

from tailwalker.studies.paper_figures import segments, smoothed


def series(slopes_deg, theta0_of_slope, speed=0.1, dt=0.01, period=5.0):
    """A walk at constant speed on a staircase; theta0 is a function of the slope, the other
    commands constants, so each segment's means are known exactly."""
    t = np.arange(0, period * len(slopes_deg), dt)
    slope = np.radians(np.array(slopes_deg, dtype=float)[np.minimum((t / period).astype(int), len(slopes_deg) - 1)])
    zeros = np.zeros_like(t)
    s = {"t": t, "slope": slope, "com_x": speed * t, "com_vx": zeros + speed, "torso_vx": zeros + speed,
         "f": zeros + 0.6, "K": zeros + 9.5, "b": zeros + 0.5, "theta0": np.array([theta0_of_slope(v) for v in slope])}
    for side in ("left", "right"):  # both feet flat on the ground: no steps
        s[f"foot_{side}_contact"] = zeros + 1
        s[f"foot_{side}_x"] = zeros
        s[f"foot_{side}_z"] = zeros + (0.05 if side == "right" else -0.05)
        s[f"foot_{side}_height"] = zeros
    return s


def test_segment_means_follow_the_commands():
    rows = segments(series([0, 8, 0, 6], lambda slope: 0.06 + 0.8 * slope))
    assert [round(r["slope_deg"], 9) for r in rows] == [0, 8, 0, 6]
    for r in rows:
        assert r["mean_theta0"] == pytest.approx(0.06 + 0.8 * math.radians(r["slope_deg"]), abs=1e-12)
        assert (r["mean_f"], r["mean_K"], r["mean_b"]) == pytest.approx((0.6, 9.5, 0.5))
        assert r["mean_velocity_mps"] == pytest.approx(0.1)
    # a controller that answers the slope sets the same posture on both level segments
    assert rows[0]["mean_theta0"] == pytest.approx(rows[2]["mean_theta0"], abs=1e-12)


def test_the_stride_average_keeps_a_short_series_length():
    """A series shorter than one stride (a scenario cut to 0.2 s) is averaged over its whole length."""
    t = np.linspace(0.0, 0.2, 21)
    v = np.ones_like(t)
    out = smoothed(t, v, 1.5)
    assert out.shape == t.shape and out[10] == pytest.approx(1.0)
    long = np.linspace(0.0, 10.0, 1001)
    assert np.allclose(smoothed(long, np.full_like(long, 2.0), 1.0)[200:800], 2.0)
