import math
import re

import pytest

from tailwalker.model.scenarios import get_scenario


def test_paper_scenario():
    s = get_scenario("paper")
    assert s.duration == 25.0
    assert [math.degrees(s.slope(t)) for t in (0, 5, 10, 15, 20, 24.9)] == pytest.approx([0, 2, 4, 6, 8, 8])


def test_paper_reversed_is_the_staircase_backwards_in_time():
    s, paper = get_scenario("paper-reversed"), get_scenario("paper")
    assert s.duration == paper.duration == 25.0
    for t in (0.0, 2.5, 7.5, 12.5, 17.5, 22.5):
        assert s.slope(t) == pytest.approx(paper.slope(paper.duration - t))
    assert math.degrees(s.slope(0.0)) == pytest.approx(8)


def test_post_evaluation_scenarios():
    a, b = get_scenario("scenario-a"), get_scenario("scenario-b")
    assert a.duration == 35.0 and math.degrees(a.slope(0.0)) == pytest.approx(10)
    assert math.degrees(a.slope(34.9)) == pytest.approx(-2)
    assert b.duration == 40.0 and math.degrees(b.slope(0.0)) == pytest.approx(-2)
    assert math.degrees(b.slope(39.9)) == pytest.approx(12)
    assert math.degrees(get_scenario("constant:-3.5").slope(7)) == pytest.approx(-3.5)


def test_scenario_file_names_hold_no_character_windows_forbids():
    from tailwalker.model.scenarios import file_stem

    assert file_stem("constant:-3.5") == "constant--3.5"
    assert file_stem("paper-reversed") == "paper-reversed"
    assert not set(file_stem('a<b>c:d"e/f\\g|h?i*')) & set('<>:"/\\|?*')


def test_the_unseen_profiles():
    """level-60, ramp, shuffled-staircase and hills: the slopes and durations their docs give."""
    from tailwalker.model.scenarios import UNSEEN, BUILT_IN

    assert set(UNSEEN) <= set(BUILT_IN)
    level, ramp, shuffled, hills = (get_scenario(n) for n in UNSEEN)
    assert level.duration == 60 and level.slope(59) == 0
    assert ramp.duration == 48 and math.degrees(ramp.slope(20)) == pytest.approx(5) and math.degrees(ramp.slope(48)) == pytest.approx(12)
    assert [round(math.degrees(shuffled.slope(t))) for t in (1, 6, 11, 16, 21)] == [4, 0, 8, 2, 6]
    assert hills.duration == 40
    assert [round(math.degrees(hills.slope(5.0 * i)), 9) for i in range(9)] == [0, 6, -2, 10, 0, 12, 4, -2, 0]
    assert math.degrees(hills.slope(7.5)) == pytest.approx(2)  # ramped halfway from 6 down to -2


def test_user_profiles(tmp_path):
    toml = tmp_path / "ramp.toml"
    toml.write_text('duration = 12\ntimes = [0, 10]\nslopes_deg = [0, 5]\ninterpolation = "linear"\n')
    s = get_scenario(str(toml))
    assert s.duration == 12 and math.degrees(s.slope(5)) == pytest.approx(2.5)
    csv = tmp_path / "steps.csv"
    csv.write_text("time_s,slope_deg\n0,1\n4,3\n")
    c = get_scenario(str(csv))
    assert c.duration == 9 and math.degrees(c.slope(5)) == pytest.approx(3)


@pytest.mark.parametrize("spec, word", [("nope", "unknown scenario"), ("constant:x", "constant:<degrees>"),
                                        ("missing.toml", "does not exist")])
def test_bad_scenarios(spec, word):
    with pytest.raises((ValueError, FileNotFoundError), match=word):
        get_scenario(spec)


def test_bad_profile_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("duration = 10\ntimes = [0, 0]\nslopes_deg = [0, 1]\n")
    with pytest.raises(ValueError, match="increasing"):
        get_scenario(str(bad))


@pytest.mark.parametrize("rows, where", [("0,1\n4,x\n", "row 2 (line 3), slope_deg 'x'"),
                                         ("0,1\n,3\n", "row 2 (line 3), time_s missing"),
                                         ("0\n", "row 1 (line 2), slope_deg missing")])
def test_a_bad_csv_row_is_named(tmp_path, rows, where):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,slope_deg\n" + rows)
    with pytest.raises(ValueError, match=re.escape(f"scenario file {bad}: {where}: expected a number")):
        get_scenario(str(bad))


def test_the_scenarios_study_runs_each_profile_once():
    from tailwalker.studies.scenarios import profiles

    assert profiles(["paper", "scenario-a", "paper"]) == ["scenario-a", "scenario-b", "paper"]


def test_a_constant_profile_writes_files_without_a_colon(tmp_path):
    """``--profile constant:2`` names its files constant-2.*, and scenarios.csv keeps the scenario's name."""
    from tailwalker.evolve.config import EvolutionConfig
    from tailwalker.studies.controller_source import ControllerSource
    from tailwalker.studies.scenarios import study

    source = ControllerSource(tuple([0.5] * 24), EvolutionConfig(), "genome test/genome.json")
    rows = study(source, tmp_path, ["constant:2"], workers=1, duration=0.2)
    assert [r["scenario"] for r in rows] == ["constant:2"]
    assert {p.name for p in tmp_path.glob("constant*")} == {"constant-2.csv", "constant-2.png", "constant-2_segments.csv"}
