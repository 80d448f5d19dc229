"""The docs' tables and numbers that copy a committed CSV agree with it at the doc's rounding.

Each test reads one markdown table (found by a line of text just above it, `doc_table`) or one
sentence and the CSV it was copied from under docs/figures/, and fails when the two part: a CSV
regenerated without its table, or a table edited by hand.

Covered:

- docs/model.md, "The ankle's zero" scan table <- figures/calibration/ankle-zero/calibrate.csv
  (cost, speed / step of the three walks, the time of each fall), and the sentence after it on
  the zeros below 0.04 on level ground
- docs/model.md, candidate 97 / 102 rounded against the targets <- figures/calibration/default.csv
  and figures/calibration/candidate102-rounded.csv (speed / step / drift / heading, staircase distance)
- docs/model.md, the held quantities at a bound <- figures/calibration/candidate102.csv (the walks;
  the cost column is the calibration's and not in the CSV)
- docs/model.md, "What pulls against what": 0.06 against 0.10 on 8 degrees, the ratio's range and
  the number of candidates <- figures/calibration/calibrate.csv
- docs/results.md, Table 2 on the default robot (parameter ranges) <- seed 1's
  studies/parameter-ranges/walking_ranges.csv, and the wider theta0 grid on -4, -2, 10 and
  12 degrees <- figures/results/calibrated-foot/parameter-ranges-wide/walking_ranges.csv
- docs/results.md, the every-claim-centre runs' paper trial (speeds per step, steps, first and last)
  and theta0 per step on paper / paper-reversed <- each run's studies/paper-trial/segments.csv and
  studies/scenarios/paper-reversed_segments.csv; their level-ground claim speed <- claims/claims.csv
- docs/results.md, the claims of the four every-claim controllers at 1, 0.75, 0.5 and 0.25 ms <-
  levers/claims-step-size/claims/claims.csv
- docs/results.md, the settings that walk 10-13 degrees per theta0 <- the walking rows of
  levers/theta0-top/exudyn-12deg/ and mujoco-10-13deg/parameter_ranges.csv
- docs/results.md, the claims every-claim-updown-f70-theta25 seeds 1-3's walkers hold <-
  walkers/theta25-seed1/, -seed2/ and -seed3/claims/claims.csv
- docs/results.md, the levers row of every-claim-updown-f70-steep125: its walkers' claims <-
  walkers/steep125-seed<seed>/claims/claims.csv, their falls on 11.5 degrees after level ground <-
  levers/steep125-seed<seed>/validation.csv
- docs/results.md, the levers row of every-claim-updown-f70-steep125-settled: each seed's search,
  validation and choice <- levers/settled-seed<seed>/, its claims <- claims-updown-f70-steep125-settled/
  and walkers/settled-seed<seed>/ (walkers.csv, claims/claims.csv)
- docs/results.md, the levers row of the validation ranked by its groups' mean <-
  levers/validation-groups/validation_groups.json and claims/claims.csv
"""
from __future__ import annotations

import csv
import json
import math
import re
from decimal import ROUND_HALF_EVEN, ROUND_HALF_UP, Decimal
from pathlib import Path

import pytest

from tailwalker.evolve.paper_numbers import SPEED_LEVEL, TOLERANCE

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
FIGURES = DOCS / "figures"
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?")  # not the 0 of theta0


def doc_table(doc: str, marker: str) -> list[list[str]]:
    """The first markdown table after the first line of ``docs/<doc>`` that contains ``marker``:
    its rows (header first, the ``| --- |`` line left out), each a list of stripped cells."""
    lines = (DOCS / doc).read_text(encoding="utf-8").splitlines()
    start = next((i for i, line in enumerate(lines) if marker in line), None)
    assert start is not None, f"{doc}: no line with {marker!r}"
    rows, i = [], start
    while i < len(lines) and not lines[i].lstrip().startswith("|"):
        i += 1
    while i < len(lines) and lines[i].lstrip().startswith("|"):
        cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
        if not all(re.fullmatch(r":?-+:?", c) for c in cells):
            rows.append(cells)
        i += 1
    assert rows, f"{doc}: no table after {marker!r}"
    return rows


def doc_text(doc: str) -> str:
    """A doc's text with its lines joined (a sentence may break anywhere)."""
    return re.sub(r"\s*\n\s*", " ", (DOCS / doc).read_text(encoding="utf-8"))


def read_csv(relative: str) -> list[dict[str, str]]:
    with open(FIGURES / relative, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def decimals(text: str) -> int:
    """How many decimals a number in the doc is written with."""
    return len(text.split(".")[1]) if "." in text else 0


def rounds_to(value: float, text: str) -> bool:
    """Whether ``value`` written at ``text``'s number of decimals is ``text`` (a tie may go either
    way: the CSV's float may sit on either side of it)."""
    q = Decimal(1).scaleb(-decimals(text))
    exact = Decimal(repr(float(value)))
    shown = {str(exact.quantize(q, rounding=r)) for r in (ROUND_HALF_EVEN, ROUND_HALF_UP)}
    target = Decimal(text.lstrip("+"))
    return any(Decimal(s) == target for s in shown)


def numbers(cell: str) -> list[str]:
    return NUMBER.findall(cell)


def assert_shown(values, texts, where: str) -> None:
    """Each CSV value shows as its doc text at the doc's rounding."""
    assert len(values) == len(texts), f"{where}: {texts} against {values}"
    for value, text in zip(values, texts):
        assert rounds_to(value, text), f"{where}: the doc has {text}, the CSV {value!r}"


def walk_cell(row: dict[str, str], prefix: str = "") -> list[float] | str:
    """A walk as the model tables write it: speed, step, drift [% of distance], heading [deg]."""
    speed, step = float(row[f"{prefix}steady_speed_mps"]), float(row[f"{prefix}step_length_m"])
    distance = float(row[f"{prefix}distance_m"])
    drift = abs(float(row[f"{prefix}lateral_drift_m"])) / distance * 100
    return [speed, step, drift, math.degrees(float(row[f"{prefix}heading_change_rad"]))]


def test_the_ankle_zero_scan_table_is_its_csv():
    table = doc_table("model.md", "Steady speed m/s / step m of the cost's three walks")
    assert table[0][:2] == ["zero [rad]", "cost"]
    rows = read_csv("calibration/ankle-zero/calibrate.csv")
    assert len(table) - 1 == len(rows)
    for cells, row in zip(table[1:], rows):
        where = f"model.md ankle-zero scan, zero {cells[0]}"
        assert_shown([float(row["actuator.ankle_zero"]), float(row["cost"])],
                     [numbers(cells[0])[0], numbers(cells[1])[0]], where)
        for cell, walk in zip(cells[2:], ("flat", "up8", "up8-low")):
            if row[f"{walk}_status"] == "ok":
                assert "falls" not in cell, f"{where}, {walk}: {cell}"
                assert_shown([float(row[f"{walk}_steady_speed_mps"]), float(row[f"{walk}_step_length_m"])],
                             numbers(cell), f"{where}, {walk}")
            else:
                assert cell.startswith("falls at "), f"{where}, {walk}: {cell} ({row[f'{walk}_status']})"
                assert_shown([float(row[f"{walk}_simulated_time_s"])], numbers(cell), f"{where}, {walk}")


def test_the_sentence_on_level_ground_below_zero_0_04_is_the_scans():
    """The sentence on the zeros below 0.04 names each of them with what the scan's level walk did:
    the ones that fall with the time of the fall, the ones that walk with their speed (0.00 and 0.01
    walk level ground, so "below 0.04 the robot falls on level ground" is not what the table shows)."""
    text = doc_text("model.md")
    at = text.index("below 0.04")
    sentence = text[at:text.index(". ", at)]
    below = [r for r in read_csv("calibration/ankle-zero/calibrate.csv") if float(r["actuator.ankle_zero"]) < 0.04]
    assert len(below) == 4
    for r in below:
        zero = f"{float(r['actuator.ankle_zero']):.2f}"
        if r["flat_status"] == "ok":
            speed = f"{float(r['flat_steady_speed_mps']):.3f}"
            assert zero in sentence and speed in sentence, \
                f"model.md: zero {zero} walks level ground at {speed} m/s (the scan), the doc: {sentence!r}"
        else:
            fall = f"{float(r['flat_simulated_time_s']):.1f}"
            assert zero in sentence and fall in sentence, \
                f"model.md: zero {zero} falls on level ground at {fall} s (the scan), the doc: {sentence!r}"
    said = re.search(r"([\d.]+) and ([\d.]+) fall on it \(at ([\d.]+) and ([\d.]+) s\) while ([\d.]+) and "
                     r"([\d.]+) walk it at ([\d.]+) and ([\d.]+) m/s", sentence)
    assert said, f"model.md: {sentence!r}"
    fell = [r for r in below if r["flat_status"] != "ok"]
    ok = [r for r in below if r["flat_status"] == "ok"]
    assert_shown([float(r["actuator.ankle_zero"]) for r in fell], said.groups()[0:2], "zeros that fall")
    assert_shown([float(r["flat_simulated_time_s"]) for r in fell], said.groups()[2:4], "their falls")
    assert_shown([float(r["actuator.ankle_zero"]) for r in ok], said.groups()[4:6], "zeros that walk")
    assert_shown([float(r["flat_steady_speed_mps"]) for r in ok], said.groups()[6:8], "their speeds")


#: the rows of the candidate 97 / 102 table and the walks of default.csv / candidate102-rounded.csv
GRAVITY_TABLE_WALKS = [
    "checked: flat", "checked: up8", "checked: up8-low", "other side: flat", "other side: up8",
    "0 deg, theta0 0.06", "2 deg, theta0 0.06", "4 deg, theta0 0.06", "6 deg, theta0 0.06", "6 deg, theta0 0.07",
    "8 deg, theta0 0.07", "8 deg, theta0 0.1", "8 deg, theta0 0.12", "flat, f 0.5 Hz",
    "staircase, theta0 0.06/0.06/0.06/0.07/0.1", "staircase, theta0 0.06/0.06/0.06/0.1/0.1",
    "staircase, theta0 0.05/0.05/0.06/0.1/0.12",
]


def test_the_gravity_reading_table_is_default_csv_and_candidate102_rounded_csv():
    table = doc_table("model.md", "The geometry against the targets, with theta0 from gravity's vertical")
    assert table[0][2].startswith("candidate 97") and table[0][3].startswith("candidate 102")
    assert len(table) - 1 == len(GRAVITY_TABLE_WALKS)
    for column, name in ((2, "calibration/default.csv"), (3, "calibration/candidate102-rounded.csv")):
        walks = {r["walk"]: r for r in read_csv(name)}
        for cells, walk in zip(table[1:], GRAVITY_TABLE_WALKS):
            row, where = walks[walk], f"model.md gravity table, {cells[0]!r}, {name}"
            assert row["status"] == "ok", where
            expected = walk_cell(row) + ([float(row["distance_m"])] if cells[column].endswith(" m)") else [])
            assert_shown(expected, numbers(cells[column]), where)


def test_the_held_quantities_table_is_candidate102_csv():
    table = doc_table("model.md", "The quantities the search held")
    assert table[0][2:] == ["level: speed / step / drift", "8 deg: speed / step"]
    walks = {r["walk"]: r for r in read_csv("calibration/candidate102.csv")}
    assert len(table) - 1 == sum(w.endswith(": flat") and w.startswith("held ") for w in walks)
    for cells in table[1:]:
        held = cells[0].strip("`")
        flat, up8, where = walks[f"held {held}: flat"], walks[f"held {held}: up8"], f"model.md held {held}"
        if flat["status"] == "ok":
            assert_shown(walk_cell(flat)[:3], numbers(cells[2]), where + ", level")
        else:
            assert cells[2].startswith("falls at "), f"{where}: {cells[2]} ({flat['status']})"
            assert_shown([float(flat["simulated_time_s"])], numbers(cells[2]), where + ", level")
        assert_shown([float(up8["steady_speed_mps"]), float(up8["step_length_m"])], numbers(cells[3]), where + ", 8 deg")


def test_the_split_on_8_degrees_is_calibrate_csvs():
    """0.06 against 0.10 at f 0.5 on 8 degrees: the range of the speed ratio over the candidates
    that walked all three walks, and their number (calibrate.csv: 1.03 to 1.55 over 92)."""
    said = re.search(r"theta0 0\.06 climbed ([\d.]+) to ([\d.]+) times as fast as 0\.10 in every one of "
                     r"the (\d+) candidates that walked", doc_text("model.md"))
    assert said, "model.md: the sentence on 0.06 against 0.10 is gone or reworded"
    walked = [r for r in read_csv("calibration/calibrate.csv")
              if all(r[f"{w}_status"] == "ok" for w in ("flat", "up8", "up8-low"))]
    ratios = [float(r["up8-low_steady_speed_mps"]) / float(r["up8_steady_speed_mps"]) for r in walked]
    assert int(said.group(3)) == len(walked)
    assert_shown([min(ratios), max(ratios)], said.groups()[:2], "model.md, the split's ratio")
    assert min(ratios) > 1  # "in every one": 0.06 was the faster


def span(text: str) -> list[str]:
    """A CSV range ("0.05-0.09", "0-0": one value) as the numbers the doc writes for it."""
    low, _, high = text.partition("-")
    return [low] if low == high else [low, high]


def assert_walking_ranges_table(table: list[list[str]], rows: list[dict[str, str]], where: str,
                                table2: bool) -> None:
    """slope | settings that walk | theta0 range | fastest: speed (f, theta0) [| Table 2's theta0]."""
    assert len(table) - 1 == len(rows), where
    for cells, row in zip(table[1:], rows):
        at = f"{where}, {cells[0]}"
        setting = dict(kv.split("=") for kv in row["best_setting"].split())
        assert_shown([float(row["slope_deg"]), int(row["walking_settings"]), *map(float, span(row["theta0_range"])),
                      float(row["best_speed_mps"]), float(setting["f"]), float(setting["theta0"])],
                     [numbers(cells[0])[0], cells[1], *numbers(cells[2]), *numbers(cells[3])], at)
        if table2:
            assert_shown([float(v) for v in span(row["table2_theta0"])], numbers(cells[4]), at + ", Table 2")


def test_table_2_on_the_default_robot_is_seed_1s_walking_ranges_csv():
    table = doc_table("results.md", "[walking_ranges.csv](figures/results/calibrated-foot/paper-seed1/studies/parameter-ranges/walking_ranges.csv)")
    assert table[0][-1] == "paper Table 2 theta0"
    assert_walking_ranges_table(table, read_csv("results/calibrated-foot/paper-seed1/studies/parameter-ranges/walking_ranges.csv"),
                                "results.md parameter ranges", table2=True)


def test_the_wider_theta0_grid_table_is_its_walking_ranges_csv():
    table = doc_table("results.md", "[parameter-ranges-wide/walking_ranges.csv]")
    assert_walking_ranges_table(table, read_csv("results/calibrated-foot/parameter-ranges-wide/walking_ranges.csv"),
                                "results.md wider theta0 grid", table2=False)


def centre_runs_table() -> dict[str, list[str]]:
    table = doc_table("results.md", "CMA-ES started at the spans' centre: seeds 1 and 3 evolve slope readers")
    assert table[0][1:4] == ["CMA-ES from the centre, seed 1", "seed 2", "seed 3"]
    return {cells[0]: cells[1:4] for cells in table[1:]}


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_every_claim_centre_runs_paper_trial_is_their_segments_csv(seed):
    """The speeds per step, and the step lengths first -> last (seeds 2, 3), of each run's paper trial."""
    cell = centre_runs_table()["the paper trial"][seed - 1]
    rows = read_csv(f"results/calibrated-foot/every-claim-centre-seed{seed}/studies/paper-trial/segments.csv")
    speeds = re.search(r"((?:[\d.]+, ){4}[\d.]+) m/s per step", cell)
    assert speeds, cell
    where = f"results.md every-claim-centre seed {seed}, the paper trial"
    assert_shown([float(r["mean_velocity_mps"]) for r in rows], speeds.group(1).split(", "), where)
    steps = re.search(r"steps ([\d.]+) -> ([\d.]+) m", cell)
    if steps:
        assert_shown([float(rows[0]["step_length_m"]), float(rows[-1]["step_length_m"])], steps.groups(), where)


@pytest.mark.parametrize("seed", [1, 3])
def test_the_every_claim_centre_runs_theta0_per_step_is_their_segments_csv(seed):
    cell = centre_runs_table()["theta0 per step of paper / paper-reversed [rad]"][seed - 1]
    run = f"results/calibrated-foot/every-claim-centre-seed{seed}/studies"
    lists = re.findall(r"((?:[\d.]+, ){4}[\d.]+)", cell)
    assert len(lists) == 2, cell
    for text, name in zip(lists, ("paper-trial/segments.csv", "scenarios/paper-reversed_segments.csv")):
        assert_shown([float(r["mean_theta0"]) for r in read_csv(f"{run}/{name}")], text.split(", "),
                     f"results.md every-claim-centre seed {seed}, theta0 on {name}")


def test_the_every_claim_centre_runs_level_ground_speed_is_the_claims():
    """"not the level-ground speed (0.126 m/s ...)" in the claims row: claims.csv's mean speed on the 0 deg step."""
    claims = {r["claim"]: r for r in read_csv("results/calibrated-foot/claims/claims.csv")}
    level = claims["mean speed on the 0 deg step, 0.0-5.0 s"]
    cells = centre_runs_table()["claims held (`study claims`)"]
    for seed in (1, 3):
        said = re.search(r"not the level-ground speed \(([\d.]+) m/s", cells[seed - 1])
        assert said, cells[seed - 1]
        ours = level[f"every-claim-centre-seed{seed}: ours"]
        assert ours == f"{said.group(1)} m/s", f"results.md seed {seed}: {said.group(1)} m/s, claims.csv {ours}"


#: the step-size table's controllers: each row's label, and its folders' names in claims.csv at 1 ms and at another step
STEP_TABLE_CONTROLLERS = {"hand-made reader": ("slope-reader", "slope-reader"),
                          "every-claim-updown-f70 seed 1": ("every-claim-updown-f70-seed1", "f70-seed1"),
                          "every-claim-updown seed 2": ("updown-seed2", "updown-seed2"),
                          "every-claim-validated seed 3": ("every-claim-validated-seed3", "validated-seed3")}


def test_the_claims_at_other_solver_steps_table_is_its_claims_csv():
    """results.md's table of the claims at 1, 0.75, 0.5 and 0.25 ms: each cell's count is the number
    of claims levers/claims-step-size/claims/claims.csv holds for that controller and step."""
    rows = read_csv("results/calibrated-foot/levers/claims-step-size/claims/claims.csv")
    table = doc_table("results.md", "| controller | claims at 1 ms |")
    steps = [re.search(r"([\d.]+) ms", h).group(1) for h in table[0][1:]]
    assert steps == ["1", "0.75", "0.5", "0.25"]
    for label, *cells in table[1:]:
        own, other = STEP_TABLE_CONTROLLERS[label]
        for step, cell in zip(steps, cells):
            column = own if step == "1" else f"{other}-{step.replace('.', 'p')}ms"
            held = sum(r[f"{column}: holds"].startswith("yes") for r in rows)
            assert int(re.match(r"\d+", cell).group()) == held, f"{label} at {step} ms: {cell} against {held}"


def test_the_theta0_top_table_counts_its_parameter_ranges_csvs():
    """results.md's table of the settings that walk 10-13 degrees per theta0: each cell is the count
    of walking rows (of 12) in levers/theta0-top/<engine>/parameter_ranges.csv at that slope and
    theta0; a span of theta0 columns gives the counts' min-max, and a blank cell a theta0 not run."""
    folders = {"Exudyn": "exudyn-12deg", "MuJoCo": "mujoco-10-13deg"}
    counts: dict[tuple[str, float, float], list[int]] = {}
    for engine, folder in folders.items():
        for row in read_csv(f"results/calibrated-foot/levers/theta0-top/{folder}/parameter_ranges.csv"):
            tally = counts.setdefault((engine, float(row["slope_deg"]), float(row["theta0"])), [0, 0])
            tally[0] += row["walks"] == "True"
            tally[1] += 1
    table = doc_table("results.md", "[levers/theta0-top/exudyn-12deg/]")
    assert table[0][0] == "theta0 [rad]"
    columns = [[float(v) for v in h.split("-")] for h in table[0][1:]]
    for label, *cells in table[1:]:
        slope = float(re.match(r"(\d+) deg", label).group(1))
        engine = next(e for e in folders if e in label)
        for span, cell in zip(columns, cells):
            found = {t: c for (e, s, t), c in counts.items() if e == engine and s == slope and span[0] <= t <= span[-1]}
            at = f"results.md theta0-top, {label}, theta0 {span}"
            if not cell:
                assert not found, f"{at}: blank, but the CSV has {found}"
                continue
            assert found and all(runs == 12 for _, runs in found.values()), f"{at}: {found}"
            walking = [walks for _, (walks, _) in sorted(found.items())]
            shown = [int(v) for v in re.match(r"(\d+)(?:-(\d+))?", cell).groups() if v is not None]
            assert shown == sorted({min(walking), max(walking)}), f"{at}: {cell} against {walking}"
            for theta0, walks in re.findall(r"([\d.]+): (\d+)", cell):
                assert found[float(theta0)][0] == int(walks), f"{at}: {theta0}: {walks} against {found[float(theta0)]}"


def claims_held(relative: str) -> dict[str, int]:
    """How many claims each controller (column) of a committed ``study claims`` claims.csv holds."""
    rows = read_csv(relative)
    return {c[:-len(": holds")]: sum(r[c].startswith("yes") for r in rows) for c in rows[0] if c.endswith(": holds")}


def claims_by_name(relative: str) -> dict[str, dict[str, str]]:
    """A committed ``study claims`` claims.csv's rows by the claim's name, its text before any
    ``:`` or `` (`` ("constant slopes started on at rest", "shuffled-staircase")."""
    return {r["claim"].split(" (")[0].split(":")[0]: r for r in read_csv(relative)}


def theta25_held(seed: int) -> dict[str, int]:
    """The claims each controller of walkers/theta25-seed<seed>/claims/claims.csv holds."""
    return claims_held(f"results/calibrated-foot/walkers/theta25-seed{seed}/claims/claims.csv")


def test_the_theta25_walkers_claims_are_their_claims_csv():
    """results.md's claims of every-claim-updown-f70-theta25's walkers: seed 1's "hold 12, 12 and 10
    of 14" for its three walkers that walk 9-12 degrees after level ground (its choice 13), seed 2's
    "its choice holds 10, and its other two walkers ... 13 each", seed 3's "choice holds 13 ..., its
    other two walkers 11 and 8": the claims each holds in walkers/theta25-seed<seed>/claims/claims.csv."""
    text = doc_text("results.md")
    held = theta25_held(1)
    said = re.search(r"but hold (\d+), (\d+) and (\d+) of 14", text)
    assert said, "results.md: no 'but hold N, N and N of 14'"
    assert [int(v) for v in said.groups()] == [held[w] for w in ("generation-58-best", "generation-67-best", "generation-24-best")]
    assert held["theta25-seed1"] == 13
    held = theta25_held(2)
    said = re.search(r"In seed 2 its choice holds (\d+), and its other two walkers, [^,]+, (\d+) each", text)
    assert said, "results.md: no 'In seed 2 its choice holds N, and its other two walkers, ..., N each'"
    assert int(said.group(1)) == held["theta25-seed2"]
    assert {int(said.group(2))} == {held["generation-31-best"], held["generation-65-best"]}
    held = theta25_held(3)
    said = re.search(r"Seed 3's choice holds (\d+) .*?, its other two walkers (\d+) and (\d+)", text)
    assert said, "results.md: no 'Seed 3's choice holds N ..., its other two walkers N and N'"
    assert [int(v) for v in said.groups()] == [held[w] for w in ("theta25-seed3", "generation-53-best", "generation-70-best")]


#: counts as the rows write them in words
WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve")
STEEP125_WALKERS = {1: ("generation-68-best", "generation-69-best"),
                    2: ("generation-63-best", "generation-39-best", "generation-50-best", "generation-64-2",
                        "generation-66-best")}


def test_the_steep125_row_is_its_walkers_claims_and_validation_csv():
    """The levers row of every-claim-updown-f70-steep125, seed by seed: "the choice holds N of 14 ...
    walkers hold N, ... and N" <- walkers/steep125-seed<seed>/claims/claims.csv (the walkers of
    :data:`STEEP125_WALKERS` in its order); "ten of its twelve walkers ... (walkers.csv: A-B m/s)" <-
    seed 2's walkers.csv, those under the claim's floor and their range; and "falls on 11.5 degrees
    after level ground at N to N of its 20 validation steps there" <- the fewest and most of each
    walker's 11.5-degree validation steps (all times, both solver steps) that do not walk in
    levers/steep125-seed<seed>/validation.csv; seed 3 (no walker) and the verdict, "not kept: N of 3
    seeds hold every claim (N, N and N of 14" <- claims-updown-f70-steep125/claims.csv, the three runs
    side by side (seeds 1 and 2 as their walkers' claims.csv count them)."""
    row = next(cells for cells in doc_table("results.md", "| config | what changes | genomes that walk all five |")
               if cells[0].startswith("every-claim-updown-f70-steep125.toml"))
    falls, choices = [], []
    for seed, others in STEEP125_WALKERS.items():
        held = claims_held(f"results/calibrated-foot/walkers/steep125-seed{seed}/claims/claims.csv")
        choices.append(held[f"steep125-seed{seed}"])
        said = re.search(rf"seed {seed}: the choice holds (\d+) of 14: .*?walkers hold ((?:\d+, )*\d+ and \d+)", row[4])
        assert said, f"results.md steep125 row: no 'seed {seed}: the choice holds N of 14 ... walkers hold N, ... and N'"
        assert [int(v) for v in re.findall(r"\d+", " ".join(said.groups()))] == [
            held[f"steep125-seed{seed}"], *(held[w] for w in others)]
        steps = [r for r in read_csv(f"results/calibrated-foot/levers/steep125-seed{seed}/validation.csv")
                 if r["kind"] == "step" and float(r["slope_deg"]) == 11.5]
        for source in {r["source"] for r in steps}:
            mine = [r for r in steps if r["source"] == source]
            assert len(mine) == 20
            falls.append(sum(r["walks"] != "true" for r in mine))
    runs = claims_held("results/calibrated-foot/claims-updown-f70-steep125/claims.csv")
    said = re.search(r"seed 3: the choice holds (\d+) of 14", row[4])
    assert said and int(said.group(1)) == runs["steep125-seed3"]
    said = re.search(r"not kept: (\d+) of 3 seeds hold every claim \((\d+), (\d+) and (\d+) of 14", row[6])
    side_by_side = [runs[f"steep125-seed{seed}"] for seed in (1, 2, 3)]
    assert said and [int(v) for v in said.groups()] == [side_by_side.count(14), *side_by_side]
    assert side_by_side[:2] == choices
    said = re.search(r"falls on 11.5 degrees after level ground at (\d+) to (\d+) of its 20 validation steps", row[6])
    assert said and [int(v) for v in said.groups()] == [min(falls), max(falls)], (said and said.group(0), falls)
    speeds = [float(r["speed_first_segment_mps"])
              for r in read_csv("results/calibrated-foot/walkers/steep125-seed2/walkers.csv")]
    slow = [v for v in speeds if v < SPEED_LEVEL.value * (1 - TOLERANCE)]  # under the claim's floor
    said = re.search(r"as (\w+) of its (\w+) walkers do in the paper trial \(walkers.csv: ([\d.]+)-([\d.]+) m/s\)", row[6])
    assert said, "results.md steep125 row: no 'as N of its N walkers do in the paper trial (walkers.csv: A-B m/s)'"
    assert [WORDS.index(said.group(1)), WORDS.index(said.group(2))] == [len(slow), len(speeds)]
    assert [float(said.group(3)), float(said.group(4))] == [round(min(slow), 3), round(max(slow), 3)]


def validation_counts(run: str) -> tuple[str, list[int]]:
    """A validated run's choice and, from its validation.csv, the trials its choice walks, of how
    many, then each other walker's walked trials, most first."""
    trials = read_csv(f"{run}/validation.csv")
    walked: dict[str, list[bool]] = {}
    for r in trials:
        walked.setdefault(r["source"], []).append(r["walks"] == "true")
    choice = next(r["source"] for r in trials if r["selected"] == "true")
    others = sorted((sum(w) for source, w in walked.items() if source != choice), reverse=True)
    return choice, [sum(walked[choice]), len(walked[choice]), *others]


def search_record(run: str) -> tuple[int, int, list[int], int, list[str]]:
    """A screened run's search as the levers table gives it, from its generations.csv and
    confirm.csv: the trials its genomes walk in MuJoCo, of how many, the generation of each Exudyn
    walker among the confirmed, how many were confirmed, and the generation's mean distance at
    generations 39 and 79 (m, two decimals)."""
    generations, confirmed = read_csv(f"{run}/generations.csv"), read_csv(f"{run}/confirm.csv")
    found = [int(r["source"].split()[1]) for r in confirmed if r["exudyn_status"] == "ok"]
    return (sum(int(r["ok_trials"]) for r in generations), 15 * len(generations), found, len(confirmed),
            [f"{float(generations[g]['mean_m']):.2f}" for g in (39, 79)])


STEEP3_SEEDS = (1, 2)  # the seeds of every-claim-updown-f70-steep3 committed as levers/steep3-seed<seed>
STEEP3_VALIDATED = (1,)  # those whose search found walkers to validate


def test_the_steep3_row_is_its_runs_claims_and_scans_csv():
    """The levers row of every-claim-updown-f70-steep3, seed by seed: "in MuJoCo N of M walk all 16
    trials, in Exudyn N of the M confirmed; the generation's mean A m at generation 39 and B m at 79"
    <- the run's generations.csv and confirm.csv; "the choice holds N of 14" <-
    claims-updown-f70-steep3/claims.csv; the verdict, "N of 2 seeds hold every claim (N and N of 14"
    <- the same; a validated seed's "N of 116 validation trials (the other two N and N)" <- its
    validation.csv, the choice first, and "its other two walkers hold N and N" <-
    walkers/steep3-seed<seed>/claims/claims.csv (the choice there as in the side by side); seed 1's
    scans, "12 degrees after level ground at N of 31 step times (N in MuJoCo" and "9 degrees at N of
    31 (falls at ... s)" <- step-timing/steep3-seed1-*/step-timing.csv; "falls on 11.5 degrees after
    level ground at N of its 20 validation steps" <- the choice's 11.5-degree steps in validation.csv."""
    row = next(cells for cells in doc_table("results.md", "| config | what changes | genomes that walk all five |")
               if cells[0].startswith("every-claim-updown-f70-steep3.toml"))
    held = claims_held("results/calibrated-foot/claims-updown-f70-steep3/claims.csv")
    for seed in STEEP3_SEEDS:
        run = f"results/calibrated-foot/levers/steep3-seed{seed}"
        generations, confirmed = read_csv(f"{run}/generations.csv"), read_csv(f"{run}/confirm.csv")
        said = re.search(rf"seed {seed}: in MuJoCo (\d+) of (\d+) walk all 16 trials, in Exudyn (\d+) of the (\d+) "
                         r"confirmed.*?; the generation's mean ([\d.]+) m at generation 39 and ([\d.]+) m at 79", row[2])
        assert said and [int(v) for v in said.groups()[:4]] == [
            sum(int(r["ok_trials"]) for r in generations), 15 * len(generations),
            sum(r["exudyn_status"] == "ok" for r in confirmed), len(confirmed)]
        assert [said.group(5), said.group(6)] == [f"{float(generations[g]['mean_m']):.2f}" for g in (39, 79)]
        said = re.search(rf"seed {seed}: the choice holds (\d+) of 14", row[4])
        assert said and int(said.group(1)) == held[f"steep3-seed{seed}"]
    said = re.search(r"not kept: (\d+) of 2 seeds hold every claim \((\d+) and (\d+) of 14", row[6])
    side_by_side = [held[f"steep3-seed{seed}"] for seed in STEEP3_SEEDS]
    assert said and [int(v) for v in said.groups()] == [side_by_side.count(14), *side_by_side]
    for seed in STEEP3_VALIDATED:
        run = f"results/calibrated-foot/levers/steep3-seed{seed}"
        choice, counts = validation_counts(run)
        said = re.search(rf"seed {seed}: generation [^,]+, [\d.]+ / [\d.]+ m, (\d+) of (\d+) validation trials \(the other two (\d+) and (\d+)\)", row[3])
        assert said and [int(v) for v in said.groups()] == counts
        said = re.search(rf"seed {seed}: the choice holds \d+ of 14: .*?other two walkers hold (\d+) and (\d+)", row[4])
        walkers = claims_held(f"results/calibrated-foot/walkers/steep3-seed{seed}/claims/claims.csv")
        assert said and [int(v) for v in said.groups()] == sorted(
            (n for name, n in walkers.items() if name != f"steep3-seed{seed}"), reverse=True)
        assert walkers[f"steep3-seed{seed}"] == held[f"steep3-seed{seed}"]
    scans = "results/calibrated-foot/step-timing/steep3-seed1"
    twelve = [scan_words(f"{scans}-12deg-{engine}/step-timing.csv", engine) for engine in ("exudyn", "mujoco")]
    assert f"12 degrees after level ground at {twelve[0].split(' (')[0]} step times ({twelve[1]} in MuJoCo" in row[6]
    assert f"9 degrees at {scan_words(f'{scans}-9deg-exudyn/step-timing.csv', 'exudyn')}" in row[6]
    trials = read_csv("results/calibrated-foot/levers/steep3-seed1/validation.csv")
    steps = [r for r in trials if r["selected"] == "true" and r["kind"] == "step" and float(r["slope_deg"]) == 11.5]
    assert f"falls on 11.5 degrees after level ground at {sum(r['walks'] != 'true' for r in steps)} of its {len(steps)} validation steps" in row[6]


def test_the_settled_row_is_its_run_walkers_and_claims_csv():
    """The levers row of every-claim-updown-f70-steep125-settled (seed 1): "in MuJoCo N of M walk all
    12 trials, in Exudyn N of the M confirmed (generations A, B and C); the generation's mean A m at
    generation 39 and B m at 79" <- levers/settled-seed1's generations.csv and confirm.csv; "N of 116
    validation trials (the other two N and N)" <- its validation.csv, the choice first; "the choice
    holds N of 14 ... its other two walkers hold N and N: both walk level ground at A m/s" <-
    walkers/settled-seed1/claims/claims.csv (the run's column, then its walkers')."""
    row = next(cells for cells in doc_table("results.md", "| config | what changes | genomes that walk all five |")
               if cells[0].startswith("every-claim-updown-f70-steep125-settled.toml"))
    run = "results/calibrated-foot/levers/settled-seed1"
    ok_trials, trials, found, confirmed, means = search_record(run)
    said = re.search(r"seed 1: in MuJoCo (\d+) of (\d+) walk all 12 trials .*?, in Exudyn (\d+) of the (\d+) confirmed "
                     r"\(generations (\d+), (\d+) and (\d+)\); the generation's mean ([\d.]+) m at generation 39 and ([\d.]+) m at 79", row[2])
    assert said and [int(v) for v in said.groups()[:7]] == [ok_trials, trials, len(found), confirmed, *found]
    assert [said.group(8), said.group(9)] == means
    choice, counts = validation_counts(run)
    said = re.search(r"seed 1: generation (\d+)'s best, [\d.]+ \(falls\) / [\d.]+ m, (\d+) of (\d+) validation trials "
                     r"\(the other two (\d+) and (\d+)\)", row[3])
    assert said and choice == f"generation {said.group(1)} best" and [int(v) for v in said.groups()[1:]] == counts
    claims = "results/calibrated-foot/walkers/settled-seed1/claims/claims.csv"
    held = claims_held(claims)
    said = re.search(r"seed 1: the choice holds (\d+) of 14: .*?other two walkers hold (\d+) and (\d+): both walk level "
                     r"ground at ([\d.]+) m/s", row[4])
    assert said and [int(v) for v in said.groups()[:3]] == [held["settled-seed1"], *sorted(
        (n for name, n in held.items() if name != "settled-seed1"), reverse=True)]
    speed = next(r for r in read_csv(claims) if r["claim"].startswith("mean speed on the 0 deg step"))
    assert {speed[f"{name}: ours"] for name in held if name != "settled-seed1"} == {f"{said.group(4)} m/s"}
    assert held["settled-seed1"] == claims_held("results/calibrated-foot/claims-updown-f70-steep125-settled/claims.csv")["settled-seed1"]
    ours = claims_by_name(claims)
    choice_said = re.search(r"level ground at ([\d.]+) m/s, (-?\d+) to (-?\d+) degrees from rest, .*?after level ground "
                            r"(-?\d+) to (-?\d+) degrees: .*?shuffled staircase at ([\d.]+) s on (\d+) degrees", row[4])
    assert choice_said
    speed_, rest_lo, rest_hi, after_lo, after_hi, fell_at, fell_on = choice_said.groups()
    mine = lambda claim: ours[claim]["settled-seed1: ours"]  # noqa: E731
    assert mine("mean speed on the 0 deg step, 0.0-5.0 s") == f"{speed_} m/s"
    assert mine("constant slopes started on at rest") == f"walks on {rest_lo} to {rest_hi} deg"
    assert mine("constant slopes walked onto after level ground") == f"walks on {after_lo} to {after_hi} deg"
    assert mine("shuffled-staircase").startswith(f"fell at {fell_at} s on {fell_on} deg")
    starts = re.search(r"generation (\d+)'s best walks (-?\d+ to -?\d+) degrees from rest, (\d+)'s #\d+ (-?\d+ to -?\d+)\)", row[4])
    assert starts
    for name, said in (starts.groups()[:2], starts.groups()[2:]):
        column = next(c for c in ours["paper trial"] if c.startswith(f"generation-{name}-") and c.endswith(": ours"))
        assert ours["constant slopes started on at rest"][column] == f"walks on {said} deg", column


SETTLED_SEEDS = (1, 2, 3)  # the seeds of every-claim-updown-f70-steep125-settled committed as levers/settled-seed<seed>


def test_the_settled_rows_later_seeds_are_their_runs_walkers_and_claims_csv():
    """The levers row of every-claim-updown-f70-steep125-settled, seed 2 on: the search's counts and
    means as for seed 1; "generation G #N, ..., N of 116 validation trials (the other eight A-B)" <-
    validation.csv; "the choice holds N of 14: it walks the paper trial (D m), A to B degrees after
    level ground, A to B from rest, ..., and walks level ground at V m/s" <- the side by side
    claims.csv and the paper-trial study's segments.csv; "the two that walk level ground at 0.136
    m/s or more ... hold N each too: generation G's best (V m/s) ..." <- walkers/settled-seed<seed>/
    (walkers.csv and claims/claims.csv), "hold N each too" or "hold N and N" in the order named; the
    verdict's "(seeds 1-3: N, N and N of 14)", and its "six of its ten walkers, the choice among them,
    fall from rest on the validation's -2.5 degrees at both solver steps" <- seed 3's validation.csv."""
    row = next(cells for cells in doc_table("results.md", "| config | what changes | genomes that walk all five |")
               if cells[0].startswith("every-claim-updown-f70-steep125-settled.toml"))
    side = "results/calibrated-foot/claims-updown-f70-steep125-settled/claims.csv"
    held = claims_held(side)
    for seed in SETTLED_SEEDS[1:]:
        run = f"results/calibrated-foot/levers/settled-seed{seed}"
        ok_trials, trials, found, confirmed, means = search_record(run)
        said = re.search(rf"seed {seed}: in MuJoCo (\d+) of (\d+) walk all 12 trials .*?, in Exudyn (\d+) of the (\d+) confirmed "
                         r"\(from generation (\d+).*?; the generation's mean ([\d.]+) m at generation 39 and ([\d.]+) m at 79", row[2])
        assert said and [int(v) for v in said.groups()[:5]] == [ok_trials, trials, len(found), confirmed, min(found)]
        assert [said.group(6), said.group(7)] == means
        choice, counts = validation_counts(run)
        said = re.search(rf"seed {seed}: (generation \d+ #\d+|generation \d+'s best), [\d.]+(?: \(falls\))? / [\d.]+ m, "
                         r"(\d+) of (\d+) validation trials \(the other (\w+) (\d+)-(\d+)\)", row[3])
        assert said and said.group(1).replace("'s best", " best") == choice
        assert [int(said.group(2)), int(said.group(3))] == counts[:2]
        assert [said.group(4), int(said.group(5)), int(said.group(6))] == [
            WORDS[len(counts) - 2], min(counts[2:]), max(counts[2:])]
        said = re.search(rf"seed {seed}: the choice holds (\d+) of 14: it walks the paper trial \(([\d.]+) m\), (-?\d+ to -?\d+) "
                         r"degrees after level ground, (-?\d+ to -?\d+) from rest, .*?walks level ground at ([\d.]+) m/s", row[4])
        ours = {claim: r[f"settled-seed{seed}: ours"] for claim, r in claims_by_name(side).items()}
        paper = json.loads((FIGURES / run / "studies" / "paper-trial" / "summary.json").read_text())
        level = read_csv(f"{run}/studies/paper-trial/segments.csv")[0]
        assert said and [int(said.group(1)), said.group(2), said.group(5)] == [
            held[f"settled-seed{seed}"], f"{paper['fitness_m']:.3f}", f"{float(level['mean_velocity_mps']):.4f}"]
        assert ours["constant slopes walked onto after level ground"] == f"walks on {said.group(3)} deg"
        assert ours["constant slopes started on at rest"] == f"walks on {said.group(4)} deg"
        folder = f"results/calibrated-foot/walkers/settled-seed{seed}"
        speeds = {r["walker"]: float(r["speed_first_segment_mps"]) for r in read_csv(f"{folder}/walkers.csv")}
        floor = SPEED_LEVEL.value * (1 - TOLERANCE)  # the level-ground claim's floor, unrounded
        fast = {w: v for w, v in speeds.items() if w != choice and v >= floor}
        slow = [v for w, v in speeds.items() if w != choice and w not in fast]
        said = re.search(rf"seed {seed}: .*?the (\w+) that walk level ground at {floor:.3f} m/s or more in the paper trial \(the other "
                         r"(\w+) ([\d.]+)-([\d.]+), walkers.csv\) hold (\d+ each too|\d+ and \d+): (.*?)\((?:`[^`]*`; )?\[walkers/", row[4])
        assert said and [said.group(1), said.group(2)] == [WORDS[len(fast)], WORDS[len(slow)]]
        assert [said.group(3), said.group(4)] == [f"{min(slow):.3f}", f"{max(slow):.4f}"]
        named = re.findall(r"(\d+)'s best \(([\d.]+) m/s\)", said.group(6))
        assert {f"generation {g} best": v for g, v in named} == {w: f"{v:.3f}" for w, v in fast.items()}
        walkers_held = claims_held(f"{folder}/claims/claims.csv")
        counts = [int(v) for v in re.findall(r"\d+", said.group(5))]  # "N each too" or "N and N", in the named order
        assert [walkers_held[f"generation-{g}-best"] for g, _ in named] == (
            counts * len(named) if said.group(5).endswith("each too") else counts)
        assert walkers_held[f"settled-seed{seed}"] == held[f"settled-seed{seed}"]
    each = ", ".join([r"(\d+)"] * (len(SETTLED_SEEDS) - 1)) + r" and (\d+)"
    said = re.search(rf"not kept \(seeds 1-{len(SETTLED_SEEDS)}: {each} of 14\)", row[6])
    assert said and [int(v) for v in said.groups()] == [held[f"settled-seed{seed}"] for seed in SETTLED_SEEDS]
    run = "results/calibrated-foot/levers/settled-seed3"
    choice, _ = validation_counts(run)
    starts: dict[str, list[bool]] = {}
    for r in read_csv(f"{run}/validation.csv"):
        if r["kind"] == "start" and float(r["slope_deg"]) == -2.5:
            starts.setdefault(r["source"], []).append(r["walks"] == "true")
    fall = [source for source, walks in starts.items() if not any(walks)]
    said = re.search(r"as (\w+) of its (\w+) walkers, the choice among them, fall from rest on the validation's -2.5 "
                     r"degrees at both solver steps", row[6])
    assert said and [WORDS.index(said.group(1)), WORDS.index(said.group(2))] == [len(fall), len(starts)]
    assert choice in fall and {len(walks) for walks in starts.values()} == {2}


def test_the_group_mean_row_is_its_validation_groups_and_claims_csv():
    """The levers row of the validation ranked by its groups' mean: "N of the 39 runs choose another
    walker" <- levers/validation-groups/validation_groups.json, and each "RUN: new (own)" pair the
    claims csv beside it measured <- its claims.csv (the run's column and its new choice's)."""
    here = "results/calibrated-foot/levers/validation-groups"
    choices = json.loads((FIGURES / here / "validation_groups.json").read_text())
    row = next(cells for cells in doc_table("results.md", "| config | what changes | genomes that walk all five |") if cells[0].startswith("the validation ranked by the mean"))
    said = re.search(r"(\d+) of the (\d+) runs choose another walker", row[3])
    assert said and [int(v) for v in said.groups()] == [sum(c["changes"] for c in choices.values()), len(choices)]
    held = claims_held(f"{here}/claims/claims.csv")
    pairs = {"f70 seed 1, restarts3 seed 1 and margin seed 1": ("every-claim-updown-f70-seed1-generation-49-best", "every-claim-updown-f70-seed1"),
             "margin seed 3": ("margin-seed3-search-1-generation-78-10", "margin-seed3"),
             "restarts3 seed 3": ("restarts3-seed3-search-2-generation-68-best", "restarts3-seed3"),
             "draws4 seed 2": ("draws4-seed2-generation-67-5", "draws4-seed2"),
             "theta25 seed 2": ("generation-31-best", "theta25-seed2"),
             "every-claim-draws seed 1": ("every-claim-draws-seed1-generation-77-best", "every-claim-draws-seed1")}
    for label, (new, own) in pairs.items():
        shown = re.search(re.escape(label) + r": \**(\d+)\** \((\d+)\)", row[4])
        assert shown, f"results.md group-mean row: no '{label}: N (N)'"
        assert [int(v) for v in shown.groups()] == [held[new], held[own]], f"{label}: {shown.group(0)}"


#: the step-timing table's walkers, and the prefix of their scans under step-timing/ (``<prefix>-<slope>deg-<engine>``)
STEP_TIMING_SCANS = {"every-claim-dense seed 1": "dense-seed1", "every-claim-dense seed 2": "dense-seed2",
                     "every-claim-validated seed 3": "validated-seed3", "every-claim-updown-f70 seed 1": "updown-f70-seed1",
                     "every-claim-updown seed 2": "updown-seed2",
                     "every-claim-phase seed 2, generation 65 #4": "phase-seed2-g65-4",
                     "restarts3 seed 3, search 2's generation 68 best": "restarts3-seed3-g68",
                     "steep125 seed 2 (generation 44's best)": "steep125-seed2",
                     "steep125 seed 2, generation 63's best": "steep125-seed2-g63",
                     "steep3 seed 1 (generation 78 #13)": "steep3-seed1"}


def walks_of(relative: str) -> int:
    """How many step times of a committed step-timing.csv walk."""
    return sum(r["walks"] == "True" for r in read_csv(relative))


def scan_words(relative: str, engine: str) -> str:
    """A step-timing.csv as the table writes it: "N of M (falls at 4.2-4.4, 5.1 s)" in Exudyn
    (neighbouring times 0.1 s apart as one window; "N of M" alone when every time walks), "N" in
    MuJoCo."""
    rows = read_csv(relative)
    walked = walks_of(relative)
    if engine == "mujoco":
        return str(walked)
    windows: list[list[float]] = []
    for t in (float(r["step_s"]) for r in rows if r["walks"] != "True"):
        if windows and abs(t - windows[-1][-1] - 0.1) < 1e-6:
            windows[-1].append(t)
        else:
            windows.append([t])
    falls = ", ".join(f"{w[0]:.1f}" if len(w) == 1 else f"{w[0]:.1f}-{w[-1]:.1f}" for w in windows)
    return f"{walked} of {len(rows)}" + (f" (falls at {falls} s)" if falls else "")


TAU_COLUMNS = {"halved": "tau0.5", "0.1 s both": "tau0.1s", "x1.5": "tau1.5", "x2": "tau2.0", "x3": "tau3.0"}


def test_the_tau_scaled_table_is_its_genomes_and_scans_csv():
    """results.md's table of walkers with their time constants scaled: each genome file under
    step-timing/tau-scaled/genomes/ is the genome it names with only tau_1 and tau_2 changed, to the
    column's factor times the evolved value (0.1 s at least; 0.1 s both in that column); the evolved
    time constants in the walker's cell are that genome's; each count is its MuJoCo scan's walks
    ("as evolved": the step-timing table's scan); and "halving them moves the six walkers by A to +B
    of 31, and in Exudyn steep3 seed 1's from N to M" <- the same csvs."""
    from tailwalker.controller.genome import GENE_INDEX, GENES

    here = "results/calibrated-foot/step-timing"
    labels = {**STEP_TIMING_SCANS, "steep3 seed 1": "steep3-seed1", "steep125 seed 2": "steep125-seed2"}
    table = doc_table("results.md", "| walker (tau_1, tau_2 as evolved) | as evolved |")
    assert table[0][1:] == ["as evolved", *TAU_COLUMNS]
    taus = [GENE_INDEX["tau_1"], GENE_INDEX["tau_2"]]
    moves = []
    for row in table[1:]:
        label, evolved = re.fullmatch(r"(.+) \(([\d.]+), ([\d.]+) s\)", row[0]).group(1), row[0]
        prefix = labels[label]
        assert int(row[1]) == walks_of(f"{here}/{prefix}-12deg-mujoco/step-timing.csv")
        for column, cell in zip(TAU_COLUMNS.values(), row[2:]):
            genome = FIGURES / here / "tau-scaled" / "genomes" / f"{prefix}-{column}.json"
            if not cell:
                assert not genome.exists(), f"{prefix}-{column}: measured, not shown"
                continue
            scaled = json.loads(genome.read_text())
            source = json.loads((FIGURES / "results" / "calibrated-foot" / scaled["scaled_from"]).read_text())["genes"]
            assert [g for i, g in enumerate(scaled["genes"]) if i not in taus] == [
                g for i, g in enumerate(source) if i not in taus]
            was = [GENES[i].decode(source[i]) for i in taus]
            assert evolved.endswith(f"({was[0]:.3f}, {was[1]:.3f} s)")
            factor = 0.0 if column == "tau0.1s" else float(column[3:])
            for i, tau in zip(taus, was):
                assert GENES[i].decode(scaled["genes"][i]) == pytest.approx(max(0.1, factor * tau), abs=1e-9)
            assert int(cell) == walks_of(f"{here}/tau-scaled/{prefix}-{column}-12deg-mujoco/step-timing.csv")
        if row[2]:
            moves.append(int(row[2]) - int(row[1]))
    exudyn = [walks_of(f"{here}/steep3-seed1-12deg-exudyn/step-timing.csv"),
              walks_of(f"{here}/tau-scaled/steep3-seed1-tau0.5-12deg-exudyn/step-timing.csv")]
    said = re.search(r"halving them moves the (\w+) walkers by (-?\d+) to \+(\d+) of 31, and in Exudyn steep3\s+"
                     r"seed 1's from (\d+) to (\d+)", doc_text("results.md"))
    assert said and [WORDS.index(said.group(1)), *(int(v) for v in said.groups()[1:])] == [
        len(moves), min(moves), max(moves), *exudyn]


#: the slope-range-timing table's walkers: label -> (folder prefix under slope-range-timing/, the
#: run folder whose slope-range study is its 5.0 s column, the claims csv's folder, its column there)
SLOPE_RANGE_TIMING = {
    "every-claim-validated seed 3": ("validated-seed3", "every-claim-validated-seed3", "claims-validated",
                                     "every-claim-validated-seed3"),
    "every-claim-updown-f70 seed 1": ("updown-f70-seed1", "every-claim-updown-f70-seed1", "claims-updown-f70",
                                      "every-claim-updown-f70-seed1"),
    "every-claim-updown seed 2": ("updown-seed2", "levers/updown-seed2", "claims-updown", "updown-seed2"),
    "every-claim-phase seed 2, generation 65 #4": (
        "phase-seed2-g65-4", "levers/validation-groups/phase-seed2-generation-65-4", "levers/validation-groups/claims",
        "phase-seed2-generation-65-4"),
    "restarts3 seed 3, search 2's generation 68 best": (
        "restarts3-seed3-g68", "levers/validation-groups/restarts3-seed3-search-2-generation-68-best",
        "levers/validation-groups/claims", "restarts3-seed3-search-2-generation-68-best"),
    "steep125 seed 2 (generation 44's best)": ("steep125-seed2", "levers/steep125-seed2",
                                               "walkers/steep125-seed2/claims", "steep125-seed2"),
    "steep3 seed 1 (generation 78 #13)": ("steep3-seed1", "levers/steep3-seed1", "claims-updown-f70-steep3",
                                          "steep3-seed1"),
}


def misses_words(times: list[dict[str, str]]) -> str:
    """The step times a slope-range-timing-times.csv does not hold the claim at, as the table writes
    them: "4.5 s: 10, 11; 5.2 s: 11"."""
    return "; ".join(f"{float(t['step_s']):g} s: {t['falls_on_deg'].replace(' ', ', ')}" for t in times
                     if t["holds"] != "True")


def test_the_slope_range_timing_table_is_its_scans_and_claims_csv():
    """results.md's slope-range-timing table: "claims" <- the walker's column of its claims csv;
    "N / M" <- the step times its Exudyn and MuJoCo slope-range-timing-times.csv hold the claim at;
    where it does not hold in Exudyn <- the same csv's times and slopes fallen on. Each scan's 5.0 s
    trials are, to the bit, the walker's committed slope-range study on those slopes (two commands,
    one trial), and the 5.0 s column agrees with the claims' slope-range row."""
    here = "results/calibrated-foot/slope-range-timing"
    table = doc_table("results.md", "| walker | claims | the slope-range claim holds at")
    assert [r[0] for r in table[1:]] == list(SLOPE_RANGE_TIMING)
    for label, claims, holds, misses in table[1:]:
        prefix, run, claims_dir, column = SLOPE_RANGE_TIMING[label]
        assert claims == f"{claims_held(f'results/calibrated-foot/{claims_dir}/claims.csv')[column]} of 14", label
        times = {e: read_csv(f"{here}/{prefix}-{e}/slope-range-timing-times.csv") for e in ("exudyn", "mujoco")}
        held_at = {e: sum(t["holds"] == "True" for t in times[e]) for e in times}
        assert holds == f"{held_at['exudyn']} of {len(times['exudyn'])} / {held_at['mujoco']}", label
        assert misses == misses_words(times["exudyn"]), label
        at_five = {float(r["slope_deg"]): r for r in read_csv(f"{here}/{prefix}-exudyn/slope-range-timing.csv")
                   if float(r["step_s"]) == 5.0}
        study = {float(r["slope_deg"]): r for r in read_csv(f"results/calibrated-foot/{run}/studies/slope-range/slope-range.csv")}
        assert [(r["fitness_m"], r["walks"]) for r in at_five.values()] == [
            (study[s]["fitness_m"], study[s]["walks"]) for s in at_five], label
        row = next(r for r in read_csv(f"results/calibrated-foot/{claims_dir}/claims.csv")
                   if r["claim"].startswith("constant slopes walked onto after level ground"))
        five = next(t for t in times["exudyn"] if float(t["step_s"]) == 5.0)
        assert row[f"{column}: holds"].startswith("yes") == (five["holds"] == "True"), label
    every = [int(r[2].split(" of ")[0]) for r in table[1:] if r[1] == "14 of 14"]
    mujoco = [int(r[2].split(" / ")[1]) for r in table[1:]]
    said = re.search(r"The (\w+) walkers that hold every claim hold the slope-range claim at (\d+) to (\d+) of the 15 "
                     r"times.*?MuJoCo counts (\d+) to (\d+)", doc_text("results.md"), re.S)
    assert said and [WORDS.index(said.group(1)), *(int(v) for v in said.groups()[1:])] == [
        len(every), min(every), max(every), min(mujoco), max(mujoco)]


def test_the_step_timing_table_is_its_scans_csv():
    """Each cell of results.md's step-timing table, "N of 31 (falls at ... s) / M" <- the walker's
    step-timing.csv in Exudyn and in MuJoCo (step-timing/<prefix>-<slope>deg-<engine>/); an empty
    cell has no scan."""
    rows = doc_table("results.md", "| walker | 7 degrees after level ground: walks, in Exudyn / MuJoCo |")
    assert [r[0] for r in rows[1:]] == list(STEP_TIMING_SCANS)
    for row in rows[1:]:
        prefix = STEP_TIMING_SCANS[row[0]]
        for slope, cell in zip((7, 12), row[1:3]):
            folder = f"results/calibrated-foot/step-timing/{prefix}-{slope}deg"
            if not cell:
                assert not (FIGURES / f"{folder}-exudyn").exists(), f"{row[0]}: {slope} degrees scanned, not shown"
                continue
            words = [scan_words(f"{folder}-{engine}/step-timing.csv", engine) for engine in ("exudyn", "mujoco")]
            assert cell == " / ".join(words), (row[0], slope)
