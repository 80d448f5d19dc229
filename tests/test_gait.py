"""Gait statistics on synthetic series whose answers are known."""
import math

import numpy as np
import pytest

from tailwalker.model.gait import distance, steady_speed, steps, summarize


def synthetic(duration=12.0, dt=0.01, speed=0.1, period=1.0, lift=0.02, slip=0.0):
    """Feet that swing in turn (half a period each, alternating), torso moving at ``speed``."""
    t = np.arange(0, duration + dt / 2, dt)
    phase = (t % (2 * period)) / period          # 0..2: left swings in [0.25, 0.75), right in [1.25, 1.75)
    left_up = (phase >= 0.25) & (phase < 0.75) & (t > 1)
    right_up = (phase >= 1.25) & (phase < 1.75) & (t > 1)
    s = {"t": t, "torso_x": speed * t, "torso_z": 0.01 * np.sin(t), "tail_energy": 0.1 * t, "heading": 0.0 * t}
    for name, up, offset in (("left", left_up, 0.0), ("right", right_up, 0.05)):
        s[f"foot_{name}_height"] = np.where(up, lift * np.sin(np.pi * ((phase % 1) - 0.25) / 0.5), -1e-4)
        s[f"foot_{name}_contact"] = (~up).astype(float)
        s[f"foot_{name}_x"] = offset + slip * t  # feet that stay put (or creep at ``slip`` m/s)
    return s


def test_distance_is_eq15_in_the_ground_plane():
    s = synthetic()
    assert distance(s) == pytest.approx(math.hypot(0.1 * 12, 0.01 * math.sin(12)))


def test_steady_speed_skips_the_warmup():
    s = synthetic()
    s["torso_x"] = np.where(s["t"] < 5, 0.0, 0.1 * (s["t"] - 5))
    assert steady_speed(s, warmup=5.0) == pytest.approx(0.1)


def test_steps_are_found_with_length_and_clearance():
    s = synthetic()
    found = steps(s)
    assert len(found) == 11 and {f.foot for f in found} == {"left", "right"}
    assert all(f.length == pytest.approx(0.05, abs=1e-9) for f in found)
    assert all(f.clearance == pytest.approx(0.02, abs=2e-3) for f in found)
    assert all(f.slip < 1e-9 for f in found)
    creeping = steps(synthetic(slip=0.01))
    assert all(f.slip == pytest.approx(0.005, abs=1e-3) for f in creeping)  # 0.01 m/s over a 0.5 s swing


def test_chatter_and_rocking_are_not_steps():
    s = synthetic(lift=5e-4)                      # lifts below the 1 mm clearance
    assert steps(s) == []
    summary = summarize(s)
    assert summary["step_count"] == 0 and math.isnan(summary["step_length_m"])
