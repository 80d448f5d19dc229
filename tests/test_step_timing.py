"""study step-timing: a step of the slope met at several times, each row the very trial slope-range
runs for that slope with that flat start (two commands, one trial, to the bit), and its outputs."""
import csv
import json

import numpy as np
import pytest

from tailwalker.controller.genome import save_genome
from tailwalker.studies.cli import main


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_each_step_time_is_slope_ranges_trial_with_that_flat_start(tmp_path):
    genome = tmp_path / "g.json"
    save_genome(genome, np.full(24, 0.5))
    common = ["--genome", str(genome), "--engine", "mujoco", "--duration", "0.8", "--workers", "1"]
    assert main(["study", "step-timing", *common, "--slope", "30", "--from", "0.2", "--to", "0.4",
                 "--every", "0.1", "--out", str(tmp_path / "st")]) == 0
    scan = rows(tmp_path / "st" / "step-timing.csv")
    assert [r["step_s"] for r in scan] == ["0.2", "0.3", "0.4"]
    assert len({r["fitness_m"] for r in scan}) == 3  # the step's time changes the walk
    for r in scan:
        out = tmp_path / f"sr{r['step_s']}"
        assert main(["study", "slope-range", *common, "--from", "30", "--to", "30", "--settle", r["step_s"],
                     "--out", str(out)]) == 0
        (single,) = rows(out / "slope-range.csv")
        assert (single["fitness_m"], single["status"], single["walks"]) == (r["fitness_m"], r["status"], r["walks"])
    assert (tmp_path / "st" / "step-timing.png").stat().st_size > 0
    assert len((tmp_path / "st" / "results.jsonl").read_text().splitlines()) == 3
    assert json.loads((tmp_path / "st" / "results.jsonl").read_text().splitlines()[0])["key"] == "0.2"


def profile_file(tmp_path):
    path = tmp_path / "up-down.toml"
    path.write_text("duration = 1.0\ntimes = [0, 0.3, 0.6]\nslopes_deg = [0, 30, 5]\n")
    return path


def test_a_profiles_change_moved_to_its_own_time_is_that_profiles_trial(tmp_path):
    """--profile moves one slope change and leaves the rest: at the profile's own time the row is the
    scenarios study's trial of that profile, to the bit; the change's neighbours stay where they were."""
    genome, profile = tmp_path / "g.json", profile_file(tmp_path)
    save_genome(genome, np.full(24, 0.5))
    common = ["--genome", str(genome), "--engine", "mujoco", "--workers", "1"]
    assert main(["study", "step-timing", *common, "--profile", str(profile), "--change", "2", "--from", "0.4",
                 "--to", "0.6", "--every", "0.1", "--out", str(tmp_path / "st")]) == 0
    scan = rows(tmp_path / "st" / "step-timing.csv")
    assert [r["step_s"] for r in scan] == ["0.4", "0.5", "0.6"]
    assert len({r["fitness_m"] for r in scan}) == 3
    assert {float(r["time_s"]) for r in scan if r["status"] == "ok"} <= {1.0}  # the profile's own duration
    assert main(["study", "scenarios", *common, "--profile", str(profile), "--out", str(tmp_path / "sc")]) == 0
    (own,) = [r for r in rows(tmp_path / "sc" / "scenarios.csv") if r["scenario"] == "up-down"]
    assert (own["fitness_m"], own["status"]) == (scan[-1]["fitness_m"], scan[-1]["status"])


def test_a_moved_scenario_keeps_every_other_change(tmp_path):
    from tailwalker.model.scenarios import get_scenario
    from tailwalker.studies.step_timing import moved_change, step_times
    moved = get_scenario("shuffled-staircase").with_change_at(3, 14.6)
    assert moved.slope.times == (0.0, 5.0, 10.0, 14.6, 20.0)
    assert moved.slope.values == get_scenario("shuffled-staircase").slope.values
    step = moved_change(None, "shuffled-staircase", 3)
    assert step.bounds() == (10.0, 20.0) and "slope change 3 (8 to 2 deg)" in step.describe()
    assert step_times(14.6, 15.4, 0.1, 25.0, step)[-1] == 15.4
    for lo, hi in ((9.5, 15.0), (15.0, 20.0)):
        with pytest.raises(ValueError, match="moves only between the changes next to it, at 10 and 20 s"):
            step_times(lo, hi, 0.1, 25.0, step)
    with pytest.raises(ValueError, match="--change 5: expected 1 to 4"):
        moved_change(None, "shuffled-staircase", 5)
    with pytest.raises(ValueError, match="--slope 7 with --profile"):
        moved_change(7.0, "shuffled-staircase", 1)
    with pytest.raises(ValueError, match="no slope change"):
        moved_change(None, "constant:3", 1)
    with pytest.raises(ValueError, match="change 0, expected 1 to 4"):
        get_scenario("shuffled-staircase").with_change_at(0, 3.0)
    with pytest.raises(ValueError, match="expected changes after 0 s, in their order"):
        get_scenario("shuffled-staircase").with_change_at(2, 16.0)
