import json

from tailwalker.studies.report import claims, limits, walked_ranges, write_report


def slope_csv(path, walks: dict[float, bool]):
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["slope_deg,walks,status,fitness_m,speed_on_slope_mps,step_length_m,time_s"]
    lines += [f"{s},{w},{'ok' if w else 'fell'},1.0,0.05,0.08,25" for s, w in walks.items()]
    path.write_text("\n".join(lines) + "\n")


def test_limits_count_outward_from_zero_without_gaps(tmp_path):
    rows = [{"slope_deg": str(s), "walks": str(w)} for s, w in
            [(-4, False), (-2, True), (0, True), (2, True), (4, False), (6, True)]]
    assert limits(rows) == (2.0, -2.0)
    assert walked_ranges(rows) == "-2 to 2 deg, 6 deg"


def test_claims_against_the_paper(tmp_path):
    st = tmp_path / "studies"
    slope_csv(st / "slope-range" / "slope-range.csv", {s: -2 <= s <= 12 for s in range(-6, 15)})
    slope_csv(st / "initial-conditions" / "initial-conditions.csv", {s: 0 <= s <= 6 for s in range(-6, 15)})
    (st / "paper-trial").mkdir(parents=True)
    (st / "paper-trial" / "summary.json").write_text(json.dumps(
        {"speed_first_segment_mps": 0.16, "speed_last_segment_mps": 0.05, "step_length_start_m": 0.11,
         "step_length_end_m": 0.07}))
    got = {c.what: c.holds for c in claims(tmp_path)}
    assert got["constant slopes walked"] == "yes"
    assert got["slopes it can start on"] == "no"
    assert got["speed on flat ground / at 8 deg"] == "no"           # 0.05 is far below 0.08
    assert got["step length at start / end of the trial"] == "yes"  # within 20 %
    md, page = write_report(tmp_path)
    assert "| constant slopes walked |" in md.read_text() and page.read_text().startswith("<!doctype html>")


def test_fitness_claim_over_several_profiles_is_not_held_against_the_papers(tmp_path):
    """A run scored on more profiles than the paper's gives a mean distance, not the paper's fitness."""
    (tmp_path / "best.json").write_text(json.dumps({"fitness_m": 3.2}))
    (tmp_path / "generations.csv").write_text("generation,best_m\n" + "".join(f"{g},3.2\n" for g in range(70)))
    config = {"trial": {"scenario": "paper"}}
    (tmp_path / "config.json").write_text(json.dumps(config))
    (single,) = claims(tmp_path)
    assert single.holds == "yes" and "scenario paper" in single.what
    config["trial"]["extra_scenarios"] = ["paper-reversed"]
    (tmp_path / "config.json").write_text(json.dumps(config))
    (mean,) = claims(tmp_path)
    assert "mean distance" in mean.what and "paper-reversed" in mean.what
    assert mean.holds.startswith("not comparable")
