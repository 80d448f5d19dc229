"""The report: the paper's claims beside a run's numbers (each row measured on its own slope, a fall
shown as a fall), the figures in the paper's order, the note on shortened runs."""
import html
import json
import shutil
from pathlib import Path

import pytest

from tailwalker.evolve import paper_numbers as paper
from tailwalker.studies.claims import claims, limits, walked_ranges
from tailwalker.studies.report import banner, config_rows, figures, scale_notes, write_report


def slope_csv(path, walks: dict[float, bool]):
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["slope_deg,walks,status,fitness_m,forward_m,lateral_m,speed_on_slope_mps,step_length_m,duration_s,time_s"]
    lines += [f"{s},{w},{'ok' if w else 'fell'},1.0,0.9,0.01,0.05,0.08,25,25" for s, w in walks.items()]
    path.write_text("\n".join(lines) + "\n")


def segment(slope, t0, t1, speed, step):
    return {"slope_deg": slope, "t_start_s": t0, "t_end_s": t1, "mean_velocity_mps": speed, "step_length_m": step}


def paper_trial(run, status, segments, end_time, end_slope, start_step=0.11, forward=1.0):
    (run / "studies" / "paper-trial").mkdir(parents=True, exist_ok=True)
    (run / "studies" / "paper-trial" / "summary.json").write_text(json.dumps(
        {"status": status, "fitness_m": 1.5, "forward_m": forward, "lateral_m": 0.02, "end_time_s": end_time,
         "end_slope_deg": end_slope, "step_length_start_m": start_step, "segments": segments,
         # the keys of the first summaries, which the report no longer trusts
         "speed_last_segment_mps": segments[-1]["mean_velocity_mps"], "last_segment_slope_deg": end_slope}))


def by_what(run):
    return {c.what.split(",")[0]: c for c in claims(run)}


def test_limits_count_outward_from_zero_without_gaps():
    rows = [{"slope_deg": str(s), "walks": str(w)} for s, w in
            [(-4, False), (-2, True), (0, True), (2, True), (4, False), (6, True)]]
    assert limits(rows) == (2.0, -2.0)
    assert walked_ranges(rows) == "-2 to 2 deg, 6 deg"


def test_a_paper_trial_that_walked_through(tmp_path):
    paper_trial(tmp_path, "ok", [segment(0, 0, 4.99, 0.16, 0.11), segment(2, 5, 9.99, 0.1, 0.1),
                                 segment(8, 20, 24.99, 0.05, 0.07)], 25.0, 8.0)
    got = by_what(tmp_path)
    assert str(got["paper trial: 25 s on 0-8 deg"].holds) == "yes"
    assert str(got["mean speed on the 0 deg step"].holds) == "yes"           # 0.16 is within 20 % of 0.17
    assert str(got["mean speed on the 8 deg step"].holds) == "no"            # 0.05 is far below 0.08
    assert str(got["mean step length on the 8 deg step"].holds) == "yes"     # 0.07 is within 20 % of 0.08
    assert "20.0-25.0 s" in next(c.what for c in claims(tmp_path) if c.what.startswith("mean speed on the 8"))


def test_a_paper_trial_that_fell_on_the_6_degree_step_shows_the_fall(tmp_path):
    """It never reached 8 degrees: no row may say "at 8 deg" with the 6-degree step's number, and
    the step length "at the end" is not measured during the fall."""
    paper_trial(tmp_path, "fell", [segment(0, 0, 4.99, 0.17, 0.12), segment(2, 5, 9.99, 0.12, 0.1),
                                   segment(4, 10, 14.99, 0.1, 0.09), segment(6, 15, 16.4, 0.09, 0.08)], 16.4, 6.0)
    got = by_what(tmp_path)
    assert str(got["paper trial: 25 s on 0-8 deg"].holds) == "no (fell at 16.4 s on 6 deg)"
    for name in ("mean speed on the 8 deg step", "mean step length on the 8 deg step"):
        assert str(got[name].holds) == "no (fell at 16.4 s on 6 deg)", name
        assert got[name].ours.startswith("never on 8 deg") and "0.09" not in got[name].ours
    assert str(got["mean speed on the 0 deg step"].holds) == "yes"


def test_a_fall_on_the_last_step_is_a_fall_there(tmp_path):
    paper_trial(tmp_path, "fell", [segment(0, 0, 4.99, 0.17, 0.12), segment(8, 20, 22.0, 0.09, 0.09)], 22.0, 8.0)
    speed = by_what(tmp_path)["mean speed on the 8 deg step"]
    assert str(speed.holds) == "no (fell at 22.0 s on 8 deg)" and "until it fell" in speed.ours


def test_a_backwards_paper_trial_does_not_walk(tmp_path):
    paper_trial(tmp_path, "ok", [segment(0, 0, 24.99, -0.02, 0.05)], 25.0, 0.0, forward=-0.4)
    trial = by_what(tmp_path)["paper trial: 25 s on 0-8 deg"]
    assert str(trial.holds) == "no (went backwards)" and "forward -0.40 m" in trial.ours


def test_slope_studies_against_the_paper(tmp_path):
    st = tmp_path / "studies"
    slope_csv(st / "slope-range" / "slope-range.csv", {s: -2 <= s <= 12 for s in range(-6, 15)})
    slope_csv(st / "initial-conditions" / "initial-conditions.csv", {s: 0 <= s <= 6 for s in range(-6, 15)})
    got = by_what(tmp_path)
    assert str(got["constant slopes walked onto after level ground (-6 to 14 deg tested"].holds) == "yes"
    assert str(got["constant slopes started on at rest (-6 to 14 deg tested"].holds) == "no"
    md, page = write_report(tmp_path)
    assert "| constant slopes walked onto" in md.read_text() and page.read_text().startswith("<!doctype html>")


def scenarios_csv(run, rows):
    (run / "studies" / "scenarios").mkdir(parents=True, exist_ok=True)
    head = "scenario,walks,status,fitness_m,forward_m,lateral_m,duration_s,time_s,end_slope_deg,steady_speed_mps,step_length_m"
    (run / "studies" / "scenarios" / "scenarios.csv").write_text("\n".join([head, *rows]) + "\n")


def test_a_scenario_that_slid_backwards_does_not_walk_it_through(tmp_path):
    """Eq. 15's distance is unsigned: 0.58 m for a torso that went 0.45 m back and 0.37 m sideways."""
    scenarios_csv(tmp_path, ["scenario-a,False,ok,0.58,-0.45,0.37,35,35,-2,-0.01,0.05",
                             "scenario-b,False,fell,1.1,1.0,0.1,40,18.7,4,0.1,0.08"])
    got = by_what(tmp_path)
    a, b = got["scenario-a: 35 s"], got["scenario-b: 40 s"]
    assert str(a.holds) == "no (went backwards)" and "forward -0.45 m, lateral +0.37 m" in a.ours and "0.58" in a.ours
    assert str(b.holds) == "no (fell at 18.7 s on 4 deg)"


def test_the_unseen_profiles_are_claims_beyond_the_paper(tmp_path):
    """Each profile no evolution trains on is a row of its own: walked through, fell, or shortened."""
    scenarios_csv(tmp_path, ["level-60,True,ok,8.1,8.1,0.2,60,60,0,0.14,0.11",
                             "ramp,False,fell,2.0,1.9,0.1,48,30.2,7.55,0.1,0.08",
                             "hills,True,ok,1.2,1.2,0.0,10,10,3,0.1,0.1"])
    got = by_what(tmp_path)
    level = got["level-60: 60 s"]
    assert str(level.holds) == "yes" and level.paper == "not in the paper" and "in 60.0 s" in level.ours
    assert str(got["ramp: 48 s"].holds) == "no (fell at 30.2 s on 7.55 deg)"
    assert str(got["hills: 40 s"].holds) == "not measured (shortened to 10 s)"
    assert not any(w.startswith("shuffled") for w in got)  # not run: no row


def test_fitness_is_compared_only_for_the_papers_trial(tmp_path):
    (tmp_path / "best.json").write_text(json.dumps({"fitness_m": 3.2}))
    (tmp_path / "generations.csv").write_text("generation,best_m\n" + "".join(f"{g},3.2\n" for g in range(70)))
    config = {"trial": {"scenario": "paper"}}
    (tmp_path / "config.json").write_text(json.dumps(config))
    (single,) = claims(tmp_path)
    assert str(single.holds) == "yes" and "25 s on paper" in single.what and "generation 0 (generations 0-69)" in single.ours
    config["trial"]["duration"] = 10.0
    (tmp_path / "config.json").write_text(json.dumps(config))
    (short,) = claims(tmp_path)
    assert "10 s on paper" in short.what and str(short.holds).startswith("not measured (10 s trials")
    config["trial"] = {"scenario": "paper", "extra_scenarios": ["paper-reversed"]}
    (tmp_path / "config.json").write_text(json.dumps(config))
    (mean,) = claims(tmp_path)
    assert "mean eq. 15 distance" in mean.what and "paper-reversed" in mean.what
    assert str(mean.holds).startswith("not comparable")


def test_a_shortened_run_says_so_and_a_paper_scale_run_does_not(tmp_path):
    (tmp_path / "config.json").write_text(json.dumps({"evolution": {"generations": 5, "population": 10},
                                                      "trial": {"duration": 10.0}}))
    notes = scale_notes(tmp_path)
    assert "5 generations of 10 genomes (the paper: 70 of 20)" in notes[0] and "10 s evolution trials" in notes[1]
    (tmp_path / "studies").mkdir()
    assert "A shortened run" in write_report(tmp_path)[1].read_text()
    assert "Its trials are shorter than the paper's" in banner(tmp_path)
    (tmp_path / "config.json").write_text(json.dumps({"evolution": {"generations": 40, "population": 15}, "trial": {}}))
    assert banner(tmp_path) == ("40 generations of 15 genomes (the paper: 70 of 20). Its trials and studies are the "
                                "paper's length, so its claims are measured as the paper's.")
    (tmp_path / "config.json").write_text(json.dumps({"evolution": {"generations": 70, "population": 20},
                                                      "trial": {}}))
    assert scale_notes(tmp_path) == []
    assert "A shortened run" not in write_report(tmp_path)[1].read_text()


def test_figures_follow_the_papers_argument(tmp_path):
    names = ["studies/scenarios/scenario-a.png", "studies/slope-range/slope-range.png", "fitness.png",
             "studies/paper-trial/outputs.png", "studies/initial-conditions/initial-conditions.png",
             "studies/paper-trial/hidden.png", "studies/scenarios/my-hill.png"]
    for name in names:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes(b"png")
    found = figures(tmp_path)
    assert [f.path.relative_to(tmp_path).as_posix() for f in found] == [
        "fitness.png", "studies/paper-trial/hidden.png", "studies/paper-trial/outputs.png",
        "studies/slope-range/slope-range.png", "studies/initial-conditions/initial-conditions.png",
        "studies/scenarios/scenario-a.png", "studies/scenarios/my-hill.png"]
    assert all(f.caption for f in found) and found[1].caption.endswith("(Fig. 11).")


def test_config_is_a_table_of_dotted_keys():
    rows = dict(config_rows({"evolution": {"population": 20, "initial_ranges": {"tau_1": [0.1, 2.0]}},
                             "trial": {"scenario": {"name": "hill", "times": [0.0, 5.0], "slopes_deg": [0, 4]},
                                       "duration": 10.0},
                             "model": {"solver": {"variant": "minimal", "step_size": 0.001}}}))
    assert rows == {"evolution.population": "20", "evolution.initial_ranges": "tau_1 = [0.1, 2]",
                    "trial.scenario": "name = hill, times = [0, 5], slopes_deg = [0, 4]", "trial.duration": "10",
                    "model.solver": "variant = minimal, step_size = 0.001"}


def test_the_papers_numbers_are_the_scenarios_the_code_runs():
    from tailwalker.model.scenarios import get_scenario

    assert get_scenario("paper").duration == paper.TRIAL_DURATION.value
    assert get_scenario("scenario-a").duration == paper.SCENARIO_A_DURATION.value
    assert get_scenario("scenario-b").duration == paper.SCENARIO_B_DURATION.value
    assert all(n.where for n in paper.NUMBERS)
    assert paper.is_paper_trial({"scenario": "paper"}) and not paper.is_paper_trial({"duration": 10.0})
    assert not paper.is_paper_trial({"scenario": "paper", "extra_scenarios": ["paper-reversed"]})


@pytest.mark.parametrize("measured, holds", [(0.136, True), (0.135, False), (None, False), (float("nan"), False)])
def test_within_the_tolerance(measured, holds):
    assert paper.within(measured, paper.SPEED_LEVEL) is holds


def test_a_slope_reader_a_clock_and_one_posture_are_told_apart():
    from tailwalker.studies.claims import slope_or_clock

    def rows(values, slopes):
        return [{"slope_deg": s, "mean_theta0": v} for s, v in zip(slopes, values)]

    up, down = [0, 2, 4, 6, 8], [8, 6, 4, 2, 0]
    reader = {0: 0.06, 2: 0.07, 4: 0.09, 6: 0.12, 8: 0.15}
    assert slope_or_clock(rows([reader[s] for s in up], up), rows([reader[s] + 0.001 for s in down], down))["verdict"] == "follows the slope"
    clock = [0.06, 0.07, 0.09, 0.12, 0.15]  # the same values in time order, whatever the slope
    found = slope_or_clock(rows(clock, up), rows(clock, down))
    assert found["verdict"] == "follows the time (a clock)" and found["time_error"] == 0.0 and found["slope_error"] > 0.03
    assert slope_or_clock(rows([0.1, 0.101, 0.1, 0.102, 0.1], up), rows(clock, down))["verdict"] == "one posture"
    fell = slope_or_clock(rows(clock, up), rows(clock[:3], down[:3]))  # fell on 4 deg: judged on 8, 6, 4
    assert fell["verdict"] == "follows the time (a clock)" and fell["reached"] == [4, 6, 8] and fell["time_error"] == 0.0
    assert slope_or_clock(rows(clock, up), rows(clock[:1], down[:1])) is None  # fell on its first step


def test_the_slope_reading_row_reads_the_paper_trial_and_its_reverse(tmp_path):
    (tmp_path / "studies" / "paper-trial").mkdir(parents=True)
    segs = [{"slope_deg": s, "mean_theta0": 0.06 + 0.01 * s} for s in (0, 2, 4, 6, 8)]
    (tmp_path / "studies" / "paper-trial" / "summary.json").write_text(json.dumps({"status": "ok", "segments": segs}))
    (tmp_path / "studies" / "scenarios").mkdir(parents=True)
    (tmp_path / "studies" / "scenarios" / "paper-reversed_segments.csv").write_text(
        "slope_deg,mean_theta0\n" + "".join(f"{s},{0.06 + 0.01 * s}\n" for s in (8, 6, 4, 2, 0)))
    from tailwalker.studies.claims import slope_reading_claims

    (row,) = slope_reading_claims(tmp_path)
    assert str(row.holds) == "yes (follows the slope)" and "0.060, 0.080, 0.100, 0.120, 0.140 rad on 0-8 deg" in row.ours


def test_a_shortened_reverse_is_judged_on_the_slopes_it_reached_and_says_why(tmp_path):
    from tailwalker.studies.claims import slope_reading_claims

    (tmp_path / "studies" / "paper-trial").mkdir(parents=True)
    segs = [{"slope_deg": s, "mean_theta0": 0.06} for s in (0, 2, 4, 6, 8)]
    (tmp_path / "studies" / "paper-trial" / "summary.json").write_text(json.dumps({"status": "ok", "segments": segs}))
    scenarios_csv(tmp_path, ["paper-reversed,True,ok,1.5,1.5,0.0,12,12,4,0.12,0.1"])
    (tmp_path / "studies" / "scenarios" / "paper-reversed_segments.csv").write_text(
        "slope_deg,mean_theta0\n8,0.06\n6,0.06\n4,0.06\n")
    (row,) = slope_reading_claims(tmp_path)
    assert str(row.holds) == "no (one posture)" and row.ours.endswith("on the 3 slopes it reached (paper-reversed shortened to 12 s)")
    (tmp_path / "studies" / "scenarios" / "paper-reversed_segments.csv").write_text("slope_deg,mean_theta0\n8,0.06\n")
    (row,) = slope_reading_claims(tmp_path)
    assert str(row.holds) == "not measured (paper-reversed shortened to 12 s)"


def test_a_reverse_that_fell_says_it_fell_even_when_shortened(tmp_path):
    """Fell at 3.3 s of a 12 s reverse: the fall explains the missing slopes, not the shortening."""
    from tailwalker.studies.claims import slope_reading_claims

    (tmp_path / "studies" / "paper-trial").mkdir(parents=True)
    segs = [{"slope_deg": s, "mean_theta0": 0.06} for s in (0, 2, 4, 6, 8)]
    (tmp_path / "studies" / "paper-trial" / "summary.json").write_text(json.dumps({"status": "ok", "segments": segs}))
    scenarios_csv(tmp_path, ["paper-reversed,False,fell,0.3,0.3,0.0,12,3.3,8,0.1,0.1"])
    (tmp_path / "studies" / "scenarios" / "paper-reversed_segments.csv").write_text("slope_deg,mean_theta0\n8,0.06\n")
    (row,) = slope_reading_claims(tmp_path)
    assert str(row.holds) == "not measured (paper-reversed fell at 3.3 s on 8 deg of its 12 s)"
    assert "shortened" not in row.ours


def test_scenarios_beyond_the_paper_are_captioned_as_such(tmp_path):
    from tailwalker.studies.claims import scenario_source

    assert scenario_source("scenario-a") == "paper Fig. 18a" and scenario_source("scenario-b") == "paper Fig. 18b"
    for name in ("hills", "ramp", "level-60", "shuffled-staircase", "paper-reversed", "constant:8", "my-hill"):
        assert scenario_source(name).startswith("beyond the paper: "), name
        assert "Fig. 18" not in scenario_source(name)
    assert "ramps through 0, 6, -2" in scenario_source("hills") and "never trained on" in scenario_source("hills")
    assert "never trained on" not in scenario_source("paper-reversed")
    assert "beyond" not in scenario_source("paper") and "the paper's trial" in scenario_source("paper")
    for name in ("hills", "paper-reversed"):
        (tmp_path / "studies" / "scenarios").mkdir(parents=True, exist_ok=True)
        (tmp_path / "studies" / "scenarios" / f"{name}.png").write_bytes(b"png")
    captions = {f.path.stem: f.caption for f in figures(tmp_path)}
    assert captions["hills"].startswith("Scenario hills (beyond the paper: ramps through")
    assert captions["paper-reversed"].startswith("Scenario paper-reversed (beyond the paper: the paper's staircase backwards")


def test_the_report_names_the_command_that_wrote_it(tmp_path):
    """The log's entry of a command is written when it ends, after its report: the running command
    is passed to the report instead."""
    from tailwalker.evolve.runlog import logged

    (tmp_path / "studies").mkdir()
    with logged(tmp_path, "tailwalker reproduce --quick --out r") as entry:
        md, _ = write_report(tmp_path, entry)
    assert f"| command 1 | {entry['started']}: tailwalker reproduce --quick --out r (running: it wrote this report) |" \
        in md.read_text()
    md, page = write_report(tmp_path, {"command": "tailwalker report r"})
    text = md.read_text()
    assert "| command 1 |" in text and "(finished after" in text  # the log's entry, once it ended
    assert "| report written by | tailwalker report r |" in text and "tailwalker report r" in page.read_text()


def test_reproduce_and_report_pass_their_command_line_to_the_report(tmp_path, monkeypatch):
    from tailwalker.studies import reproduce
    from tailwalker.studies.cli import main

    got = {}

    def fake(out, *args, running=None, **kwargs):
        got["running"] = running
        out.mkdir(parents=True, exist_ok=True)
        (out / "studies").mkdir(exist_ok=True)
        return write_report(out, running)

    monkeypatch.setattr(reproduce, "reproduce", fake)
    run = tmp_path / "run"
    assert main(["reproduce", "--quick", "--out", str(run)]) == 0
    assert got["running"]["command"] == f"tailwalker reproduce --quick --out {run}"
    assert f"tailwalker reproduce --quick --out {run} (running: it wrote this report)" in (run / "report.md").read_text()
    assert main(["report", str(run)]) == 0
    text = (run / "report.md").read_text()
    assert f"| report written by | tailwalker report {run} |" in text
    assert f"tailwalker reproduce --quick --out {run} (finished after" in text


def test_the_speed_and_step_claims_show_the_floor_they_hold_from(tmp_path):
    """The rule is one-sided (a floor at 0.8 times the paper's value): each such row's paper column
    says where it holds from, so 0.122 m/s on 8 deg reads against "holds from 0.064"."""
    paper_trial(tmp_path, "ok", [segment(0, 0, 4.99, 0.14, 0.11), segment(8, 20, 24.99, 0.122, 0.09)], 25.0, 8.0)
    got = by_what(tmp_path)
    last = got["mean speed on the 8 deg step"]
    assert last.paper == "0.08 m/s (section 6, Fig. 14a); holds from 0.064" and str(last.holds) == "yes"
    assert got["mean speed on the 0 deg step"].paper.endswith("; holds from 0.136")
    assert got["step length: the first 3 steps"].paper.endswith("; holds from 0.096")
    assert got["mean step length on the 8 deg step"].paper.endswith("; holds from 0.064")
    assert not got["paper trial: 25 s on 0-8 deg"].paper.count("holds from")  # not a one-sided number


def test_the_fitness_claim_shows_its_floor(tmp_path):
    (tmp_path / "best.json").write_text(json.dumps({"fitness_m": 2.45}))
    (tmp_path / "generations.csv").write_text("generation,best_m\n" + "".join(f"{g},2.45\n" for g in range(70)))
    (tmp_path / "config.json").write_text(json.dumps({"trial": {"scenario": "paper"}}))
    (fitness,) = claims(tmp_path)
    assert fitness.paper.endswith("; holds from 2.4") and str(fitness.holds) == "yes"


def test_the_report_states_the_one_sided_rule_and_its_threshold(tmp_path):
    paper_trial(tmp_path, "ok", [segment(0, 0, 4.99, 0.14, 0.11), segment(8, 20, 24.99, 0.122, 0.09)], 25.0, 8.0)
    md, page = write_report(tmp_path, {"command": "tailwalker report r"})
    for text in (md.read_text(), html.unescape(page.read_text())):
        assert "one-sided" in text and "0.8 times the paper's value" in text and "a floor and not a band" in text
        assert "any fitness from 2.4 m holds the paper's 3.0 m" in text
        assert "0.08 m/s (section 6, Fig. 14a); holds from 0.064" in text


SENSITIVITY = Path(__file__).resolve().parent.parent / "docs" / "figures" / "sensitivity"


def copy_sensitivity(src, dst):
    dst.mkdir(parents=True)
    for name in ("sensitivity.json", "sensitivity.csv", "sensitivity_ranking.png", "sensitivity_plane.png"):
        shutil.copy(src / name, dst / name)
    return dst


def sobol_folder(path):
    """A Sobol study's folder as the study writes it: two outputs of known indices."""
    from tailwalker.studies import sensitivity, sobol
    from tailwalker.studies.tables import write_rows

    path.mkdir(parents=True)
    q = sensitivity.QUANTITIES[:3]
    rows = []
    for output, st in (("flat_speed", (0.2, 0.8, 0.05)), ("falls", (0.6, 0.1, 0.3))):
        order = sorted(range(3), key=lambda i: -st[i])
        rows += [{"output": output, "unit": "m/s" if output == "flat_speed" else "walks", "rank": rank,
                  "quantity": q[i].key, "low": q[i].low, "high": q[i].high, "S1": st[i] / 2, "S1_conf": 0.1,
                  "ST": st[i], "ST_conf": 0.1, "output_sd": 0.03} for rank, i in enumerate(order, 1)]
    write_rows(rows, path / "sensitivity.csv")
    (path / "sensitivity.json").write_text(json.dumps({"method": "sobol", "samples": 32, "points_per_sample": 5,
                                                       "points": 160, "seed": 1, "engine": "mujoco",
                                                       "outputs": "walks", "genome": None}))
    assert sobol.points_per_sample(q) == 5
    return path


def test_a_sensitivity_study_in_the_run_gets_its_own_section(tmp_path):
    """The committed Morris screening of the walks, copied into a run's studies: the section shows its
    ranking figure and each output's three leading quantities, and its figures are not repeated
    among the other studies."""
    copy_sensitivity(SENSITIVITY / "walks", tmp_path / "studies" / "sensitivity")
    md, page = write_report(tmp_path)
    text = md.read_text()
    section = text[text.index("## Sensitivity of the open quantities"):text.index("## Provenance")]
    assert "Morris screening (40 trajectories of 16 points, 640 robots)" in section and "in mujoco" in section
    assert "](studies/sensitivity/sensitivity_ranking.png)" in section
    rows = read_csv_rows(SENSITIVITY / "walks" / "sensitivity.csv")
    first = next(r for r in rows if r["output"] == "flat_speed" and r["rank"] == "1")
    assert first["quantity"] == "robot.foot_width"
    line = next(l for l in section.splitlines() if l.startswith("| flat_speed [m/s] |"))
    assert line.split(" | ")[1] == f"foot_width (mu* {float(first['mu_star']):.3g} m/s)"
    assert len([l for l in section.splitlines() if l.startswith("| ") and "[" in l.split(" | ")[0]]) == 8
    assert "sensitivity_plane" not in text and "Other studies" not in text
    assert "Sensitivity of the open quantities" in page.read_text() and page.read_text().count("data:image/png") == 1


def read_csv_rows(path):
    import csv

    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_sensitivity_folders_given_on_the_command_line_are_shown_in_order(tmp_path):
    from tailwalker.studies.cli import main

    run = tmp_path / "run"
    (run / "studies").mkdir(parents=True)
    sobol = sobol_folder(tmp_path / "sobol")
    claims_folder = copy_sensitivity(SENSITIVITY / "claims", tmp_path / "claims")
    assert main(["report", str(run), "--sensitivity", str(sobol), str(claims_folder)]) == 0
    text = (run / "report.md").read_text()
    section = text[text.index("## Sensitivity of the open quantities"):text.index("## Provenance")]
    assert section.index("`../sobol`") < section.index("`../claims`")
    assert "Sobol indices (Saltelli sample of N 32 base points, 160 robots)" in section
    assert ("| flat_speed [m/s] | foot_width (ST 0.80, S1 0.40) | foot_length (ST 0.20, S1 0.10) | "
            "foot_gap (ST 0.05, S1 0.03) |") in section  # ranked by ST
    assert "| falls [walks] | foot_length (ST 0.60, S1 0.30) |" in section
    assert "the claims of slope-reader/genome.json" in section
    assert "](../claims/sensitivity_ranking.png)" in section and "../sobol/sensitivity_ranking.png" not in section


def test_no_sensitivity_study_no_section_and_a_wrong_folder_is_an_error(tmp_path):
    (tmp_path / "studies" / "scenarios").mkdir(parents=True)
    md, _ = write_report(tmp_path)
    assert "Sensitivity" not in md.read_text()
    with pytest.raises(ValueError, match="--sensitivity .*nowhere: no sensitivity.json"):
        write_report(tmp_path, sensitivity=(tmp_path / "nowhere",))


def test_a_genome_chosen_in_exudyn_is_named_so_in_the_fitness_claim(tmp_path):
    """A run that confirms each generation reports the genome Exudyn scores highest: its fitness row
    gives both engines' numbers and where it came from, not a generation it was "first reached" in."""
    (tmp_path / "best.json").write_text(json.dumps({"fitness_m": 3.1, "generation": 12, "selected": {
        "by": "exudyn_fitness_m", "source": "generation 12 #3", "exudyn_fitness_m": 3.25, "exudyn_status": "ok"}}))
    (tmp_path / "generations.csv").write_text("generation,best_m\n" + "".join(f"{g},3.3\n" for g in range(40)))
    (tmp_path / "config.json").write_text(json.dumps({"trial": {"scenario": "paper"}}))
    (fitness,) = claims(tmp_path)
    assert fitness.ours == ("3.100 m screened, 3.250 m in Exudyn: of the genomes confirmed, the one Exudyn "
                            "scores highest (generation 12 #3; generations 0-39)")
