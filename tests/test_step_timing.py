"""study step-timing: a step of the slope met at several times, each row the very trial slope-range
runs for that slope with that flat start (two commands, one trial, to the bit), and its outputs."""
import csv
import json

import numpy as np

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
