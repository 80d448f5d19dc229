"""study slope-range-timing: slope-range's trial at each slope and step time, and at how many times
the slope-range claim would hold (every slope from 0 out to the claim's two walked)."""
import csv

import numpy as np
import pytest

from tailwalker.controller.genome import save_genome
from tailwalker.studies.cli import main
from tailwalker.studies.slope_range_timing import grid, time_summary


def table(folder, name):
    """A study's csv, by folder and file name."""
    with open(folder / name, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture
def flags(tmp_path):
    """The controller and trial options both studies take: a middle genome, 0.8 s MuJoCo trials."""
    save_genome(tmp_path / "g.json", np.full(24, 0.5))
    return ["--genome", str(tmp_path / "g.json"), "--engine", "mujoco", "--duration", "0.8", "--workers", "1"]


def test_each_cell_is_slope_ranges_trial_with_that_step_time(tmp_path, flags):
    slopes = ["--step", "30"]
    assert main(["study", "slope-range-timing", *flags, *slopes, "--lowest", "-30", "--highest", "30",
                 "--from", "0.2", "--to", "0.3", "--out", str(tmp_path / "srt")]) == 0
    cells = table(tmp_path / "srt", "slope-range-timing.csv")
    assert [(r["step_s"], r["slope_deg"]) for r in cells] == [(t, s) for t in ("0.2", "0.3") for s in ("-30.0", "0.0", "30.0")]
    for t in ("0.2", "0.3"):
        out = tmp_path / f"sr{t}"
        assert main(["study", "slope-range", *flags, *slopes, "--from", "-30", "--to", "30", "--settle", t,
                     "--out", str(out)]) == 0
        single = [(r["fitness_m"], r["status"], r["walks"]) for r in table(out, "slope-range.csv")]
        assert single == [(r["fitness_m"], r["status"], r["walks"]) for r in cells if r["step_s"] == t]
    times = table(tmp_path / "srt", "slope-range-timing-times.csv")
    assert [r["step_s"] for r in times] == ["0.2", "0.3"]
    for r in times:  # the summary is the cells': the claim at +-30 holds only if all three walk
        mine = [c for c in cells if c["step_s"] == r["step_s"]]
        assert r["holds"] == str(all(c["walks"] == "True" for c in mine))
        assert r["falls_on_deg"] == " ".join(f"{float(c['slope_deg']):g}" for c in mine if c["walks"] != "True")
    assert (tmp_path / "srt" / "slope-range-timing.png").stat().st_size > 0


def cells(step_s, walks):
    return [{"step_s": step_s, "slope_deg": s, "walks": w} for s, w in walks.items()]


def test_the_claim_holds_at_a_time_only_when_every_slope_out_to_both_limits_walks():
    scan = (cells(4.9, {-2.0: True, -1.0: True, 0.0: True, 1.0: True, 2.0: True})
            + cells(5.0, {-2.0: True, -1.0: True, 0.0: True, 1.0: False, 2.0: True})  # a gap: up to 0 only
            + cells(5.1, {-2.0: False, -1.0: True, 0.0: True, 1.0: True, 2.0: True}))
    summary = time_summary(scan, -2.0, 2.0)
    assert [t["holds"] for t in summary] == [True, False, False]
    assert [(t["steepest_up_deg"], t["steepest_down_deg"]) for t in summary] == [(2.0, -2.0), (0.0, -2.0), (2.0, -1.0)]
    assert [t["falls_on_deg"] for t in summary] == ["", "1", "-2"]


def test_a_grid_without_level_ground_or_past_the_trial_is_an_error_naming_it():
    with pytest.raises(ValueError, match="slopes from 1 to 12 deg every 1: expected --lowest <= 0"):
        grid(1.0, 12.0, 1.0, 4.3, 5.7, 0.1, 25.0)
    with pytest.raises(ValueError, match="step times from 4.3 to 26 s every 0.1 s in a 25 s trial"):
        grid(-2.0, 12.0, 1.0, 4.3, 26.0, 0.1, 25.0)
    assert grid(-2.0, 12.0, 1.0, 4.3, 5.7, 0.1, 25.0) == ([float(s) for s in range(-2, 13)],
                                                          [round(4.3 + 0.1 * i, 6) for i in range(15)])
