"""The validation set (``[evolution] validation``): its table and errors, its profiles, which walker
it chooses, that it leaves the search as it is, that its trials count walking as the slope studies
do, and that every-claim-validated.toml's three sets of profiles (training, validation, claims) are
apart."""
import csv
import json
import math
from pathlib import Path

import pytest

from tailwalker.evolve import validation
from tailwalker.evolve.checkpoint import differences
from tailwalker.evolve.config import from_mapping, load_config, with_overrides
from tailwalker.evolve.loading import load_run_config
from tailwalker.evolve.confirm import reference_settings
from tailwalker.evolve.evaluate import PoolEvaluator, SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.validation import scenario, select_validated, validate, validation_trial
from tailwalker.evolve.validation_set import ValidationSet
from tailwalker.model.scenarios import UNSEEN, get_scenario
from tailwalker.studies.slopes import scenario_for, slope_trial

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "studies" / "configs" / "every-claim-validated.toml"
TABLE = {"steps_deg": [5.5, 8], "step_times_s": [4.4, 6.3], "starts_deg": [-2.5], "duration_s": 25}


def test_the_table_gives_each_step_at_each_time_then_each_start():
    vs = ValidationSet.from_table(TABLE)
    names = [p[0] for p in vs.profiles()]
    assert len(vs) == 5 and names == ["validation-level-then-5.5-at-4.4s", "validation-level-then-5.5-at-6.3s",
                                      "validation-level-then-8-at-4.4s", "validation-level-then-8-at-6.3s",
                                      "validation-start-on--2.5"]
    step = scenario(vs.profiles()[1], vs.duration_s)
    assert step.slope.times == (0.0, 6.3) and step.slope.values == (0.0, math.radians(5.5)) and step.duration == 25
    start = scenario(vs.profiles()[-1], vs.duration_s)
    assert start.slope.values == (math.radians(-2.5),) and start.changes() == ()


def test_the_record_holds_every_key_as_floats_so_equal_sets_hash_alike():
    a = from_mapping({"evolution": {"confirm": "each-generation", "validation": TABLE}})
    b = from_mapping({"evolution": {"confirm": "each-generation", "validation": {
        **TABLE, "steps_deg": [5.5, 8.0], "duration_s": 25.0}}})
    assert a.digest() == b.digest()
    assert a.to_dict()["evolution"]["validation"] == {"steps_deg": [5.5, 8.0], "step_times_s": [4.4, 6.3],
                                                      "starts_deg": [-2.5], "duration_s": 25.0}
    assert from_mapping({}).to_dict()["evolution"]["validation"] == {}


@pytest.mark.parametrize("table, message", [
    ({"step": [1]}, r"unknown key\(s\) step; expected some of steps_deg"),
    ({"steps_deg": [1, "x"], "step_times_s": [1]}, r"validation.steps_deg = \[1, 'x'\]: expected a list of numbers"),
    ({"starts_deg": [float("nan")]}, r"validation.starts_deg = \[nan\]"),
    ({"starts_deg": [40]}, r"validation.starts_deg: 40 deg: expected slopes from -30 to 30 deg"),
    ({"steps_deg": [5], "step_times_s": [30]}, r"step_times_s: 30 s: expected times after 0 and before duration_s \(25 s\)"),
    ({"steps_deg": [5]}, r"steps_deg = \[5.0\] with step_times_s = \[\]: expected both or neither"),
    ({"duration_s": 0}, r"validation.duration_s = 0: expected a positive number of seconds"),
    ("steep", r"validation = 'steep': expected a table"),
    ({"moved": {"scenario": "paper"}}, r"validation.moved = .*: expected a list of tables"),
    ({"moved": [{"scenario": "paper", "change": 1}]}, r"validation.moved\[0\] = .*: expected a table with exactly scenario"),
    ({"moved": [{"scenario": "paper", "change": 0, "times_s": [4]}]}, r"validation.moved\[0\].change = 0: expected which"),
    ({"moved": [{"scenario": "paper", "change": 1, "times_s": []}]}, r"validation.moved\[0\].times_s = \[\]: expected a list"),
    ({"moved": [{"scenario": "paper", "change": 5, "times_s": [4]}]}, r"scenario 'paper': change 5, expected 1 to 4"),
    ({"moved": [{"scenario": "paper", "change": 2, "times_s": [4]}]}, r"expected changes after 0 s, in their order"),
])
def test_a_bad_table_is_named(table, message):
    with pytest.raises(ValueError, match=message):
        from_mapping({"evolution": {"confirm": "each-generation", "validation": table}})


@pytest.mark.parametrize("confirm", ["each-generation", "end"])
def test_a_validation_needs_a_run_in_a_fast_engine(confirm, tmp_path):
    cfg = from_mapping({"evolution": {"confirm": confirm, "validation": TABLE}})
    with pytest.raises(ValueError, match="expected a run in mujoco"):
        evolve(cfg, tmp_path, SerialEvaluator(), progress=lambda s: None)


def test_the_run_reports_the_walker_that_walks_the_most_then_the_higher_score():
    rows = [{"source": "a", "exudyn_fitness_m": 3.6, "validation_walked": 12},
            {"source": "b", "exudyn_fitness_m": 3.2, "validation_walked": 14},
            {"source": "c", "exudyn_fitness_m": 3.4, "validation_walked": 14},
            {"source": "d", "exudyn_fitness_m": 3.4, "validation_walked": 14},
            {"source": "e", "exudyn_fitness_m": 3.9}]  # fell in Exudyn: not validated
    assert select_validated(rows)["source"] == "c"
    with pytest.raises(ValueError, match="none was validated"):
        select_validated([rows[-1]])


def test_with_the_forward_tie_the_walker_that_went_farther_on_the_validation_profiles_breaks_a_tie():
    """``validation_tie = "forward"``: among the walkers of the most profiles, the longer forward
    progress summed over them, not the higher training score (c's); the profiles walked still come first."""
    rows = [{"source": "a", "exudyn_fitness_m": 3.6, "validation_walked": 12, "validation_forward_m": 60.0},
            {"source": "b", "exudyn_fitness_m": 3.2, "validation_walked": 14, "validation_forward_m": 51.5},
            {"source": "c", "exudyn_fitness_m": 3.4, "validation_walked": 14, "validation_forward_m": 50.0},
            {"source": "d", "exudyn_fitness_m": 3.3, "validation_walked": 14, "validation_forward_m": 51.5}]
    assert select_validated(rows)["source"] == "c"
    assert select_validated(rows, "forward")["source"] == "b"
    with pytest.raises(ValueError, match=r"validation_tie = 'forward' ranks tied walkers by validation_forward_m, "
                                         r"which the rows of b lack"):
        select_validated([rows[0], {k: v for k, v in rows[1].items() if k != "validation_forward_m"}], "forward")
    with pytest.raises(ValueError, match=r"validation_tie = 'longest': expected one of exudyn-fitness, forward"):
        select_validated(rows, "longest")


@pytest.mark.parametrize("value, expected", [("fitness", "one of exudyn-fitness, forward"),
                                             ("", "one of exudyn-fitness, forward"), (1, "a string"),
                                             (None, "a string")])
def test_a_bad_validation_tie_is_named(value, expected):
    with pytest.raises(ValueError, match=rf"evolution.validation_tie = {value!r}: expected {expected}"):
        from_mapping({"evolution": {"validation_tie": value}})


def test_a_version_8_record_broke_ties_by_the_exudyn_score():
    from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, EvolutionConfig
    from tailwalker.evolve.records import config_of_record, upgrade

    record = EvolutionConfig().to_dict()
    del record["evolution"]["validation_tie"]
    record[VERSION_KEY] = 8
    new = upgrade(record)
    assert new["evolution"]["validation_tie"] == "exudyn-fitness" and new[VERSION_KEY] == RECORD_VERSION
    assert config_of_record(record).digest() == EvolutionConfig().digest()


def confirmed_rows():
    return [{"source": "w1", "genes": [0.1] * 24, "exudyn_status": "ok", "exudyn_fitness_m": 3.0},
            {"source": "f", "genes": [0.2] * 24, "exudyn_status": "fell", "exudyn_fitness_m": 3.5},
            {"source": "w2", "genes": [0.3] * 24, "exudyn_status": "ok", "exudyn_fitness_m": 2.0}]


def test_only_walkers_are_validated_and_each_trial_is_kept_as_it_ends(tmp_path, monkeypatch):
    cfg = from_mapping({"evolution": {"confirm": "each-generation", "validation": TABLE}})
    ran = []

    def fake(genes, profile, duration, settings):
        ran.append((genes[0], profile[0]))
        assert settings.model.solver.engine == "exudyn" and duration == 25.0
        walks = not (genes[0] == 0.1 and profile[1] == "start")
        raised = genes[0] == 0.3 and profile[1] == "start"  # an error's forward_m is NaN: it counts 0
        return {"status": "ok" if walks else "fell", "message": "", "time_s": 25.0, "speed_mps": 0.1,
                "forward_m": math.nan if raised else 2.0, "walks": walks}

    monkeypatch.setattr(validation, "validation_trial", fake)
    out = validate(tmp_path, cfg, confirmed_rows(), progress=lambda s: None)
    assert len(ran) == 10 and {g for g, _ in ran} == {0.1, 0.3}
    assert [r.get("validation_walked") for r in out] == [4, None, 5]
    assert out[0]["validation_fails"] == ["validation-start-on--2.5"] and select_validated(out)["source"] == "w2"
    assert [r.get("validation_forward_m") for r in out] == [10.0, None, 8.0]
    ran.clear()
    assert validate(tmp_path, cfg, confirmed_rows(), progress=lambda s: None) == out and ran == []
    other = from_mapping({"evolution": {"confirm": "each-generation", "validation": {**TABLE, "starts_deg": [-2]}}})
    validate(tmp_path, other, confirmed_rows(), progress=lambda s: None)
    assert ran == [(0.1, "validation-start-on--2"), (0.3, "validation-start-on--2")]  # the steps are kept


def test_a_validation_trial_counts_walking_as_the_slope_studies_do():
    """The same trials through two paths: a validation step and start equal slope-range's and
    initial-conditions' rows to the bit, and the evolved controller walks a 5.5 deg step."""
    run = ROOT / "docs" / "figures" / "results" / "calibrated-foot" / "every-claim-jitter-seed3"
    cfg = load_run_config(run)
    genes = json.loads((run / "best.json").read_text())["genes"]
    ref = reference_settings(cfg)
    step, start = ("v-step", "step", math.radians(5.5), 2.0), ("v-start", "start", math.radians(4.0), None)
    v = validation_trial(genes, step, 4.0, ref)
    s = slope_trial(genes, ref, "slope-range", 5.5, 4.0, 2.0)
    assert (v["status"], v["speed_mps"], v["forward_m"]) == (s["status"], s["speed_on_slope_mps"], s["forward_m"])
    assert v["walks"] and v["speed_mps"] > 0.05
    assert scenario(step, 4.0).slope == scenario_for("slope-range", 5.5, 4.0, 2.0).slope
    v = validation_trial(genes, start, 4.0, ref)
    s = slope_trial(genes, ref, "initial-conditions", 4.0, 4.0, 2.0)
    assert (v["status"], v["speed_mps"], v["forward_m"]) == (s["status"], s["speed_on_slope_mps"], s["forward_m"])


@pytest.mark.parametrize("config, count", [(CONFIG, 17), (CONFIG.with_name("every-claim-dense.toml"), 38),
                                           (CONFIG.with_name("every-claim-phase.toml"), 58),
                                           (CONFIG.with_name("every-claim-phase-down.toml"), 68),
                                           (CONFIG.with_name("every-claim-drops.toml"), 68),
                                           (CONFIG.with_name("every-claim-updown.toml"), 58),
                                           (CONFIG.with_name("every-claim-updown-f62.toml"), 58),
                                           (CONFIG.with_name("every-claim-updown-ground.toml"), 58),
                                           (CONFIG.with_name("every-claim-updown-f70-lowerhalf.toml"), 58),
                                           (CONFIG.with_name("every-claim-updown-f70-pop30.toml"), 58),
                                           (CONFIG.with_name("every-claim-updown-f70-capped.toml"), 58),
                                           (CONFIG.with_name("every-claim-refine.toml"), 58)])
def test_training_validation_and_claims_profiles_are_apart(config, count):
    cfg = load_config(config)
    vs = cfg.ga.validation_set()
    assert len(vs) == count
    def profile(s):
        return json.dumps([s.slope.times, s.slope.values])

    validating = {profile(scenario(p, vs.duration_s)) for p in vs.profiles()}
    training = {profile(s) for s in cfg.scenarios()}
    claims = {profile(scenario_for(study, d, 25.0, 5.0)) for study in ("slope-range", "initial-conditions")
              for d in range(-6, 15)}
    claims |= {profile(get_scenario(name)) for name in ("paper", "scenario-a", "scenario-b", *UNSEEN)}
    assert len(validating) == count and not validating & training and not validating & claims


@pytest.mark.parametrize("name", ["every-claim-dense.toml", "every-claim-phase.toml", "every-claim-drops.toml",
                                  "every-claim-phase-down.toml"])
def test_a_revalidating_config_is_every_claim_draws_but_its_validation(name):
    """every-claim-dense.toml, -phase.toml and -drops.toml re-validate a finished every-claim-draws run (``evolve
    --resume --force``), which is only the same search if nothing but the validation differs."""
    other, draws = (load_config(CONFIG.with_name(n)).to_dict() for n in (name, "every-claim-draws.toml"))
    assert other["evolution"].pop("validation") != draws["evolution"].pop("validation")
    assert other == draws


def small(validation_table=None, generations=2, tie="exudyn-fitness"):
    """CMA-ES, 4 genomes, 1 s trials in MuJoCo, confirmed each generation."""
    evo = {"algorithm": "cmaes", "population": 4, "elites": 1, "generations": generations, "seed": 4,
           "confirm": "each-generation", "validation_tie": tie}
    if validation_table is not None:
        evo["validation"] = validation_table
    return with_overrides(from_mapping({"evolution": evo, "trial": {"duration": 1.0}}), engine="mujoco")


SHORT = {"steps_deg": [3.0], "step_times_s": [0.6], "starts_deg": [2.0], "duration_s": 1.5}


def test_a_validation_leaves_the_search_and_a_validation_added_to_a_finished_run_equals_a_fresh_one(tmp_path):
    plain, fresh, added = tmp_path / "plain", tmp_path / "fresh", tmp_path / "added"
    evolve(small(), plain, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(small(SHORT), fresh, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(small(), added, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(small(SHORT), added, SerialEvaluator(), resume=True, force=True, progress=lambda s: None,
           export_best=False)
    a, b = (json.loads((r / "checkpoint.json").read_text()) for r in (plain, fresh))
    assert a["population"] == b["population"] and a["fitness"] == b["fitness"] and a["confirmed"] == b["confirmed"]
    best = json.loads((fresh / "best.json").read_text())
    assert best == json.loads((added / "best.json").read_text())
    walkers = [r for r in b["confirmed"] if r["exudyn_status"] == "ok"]
    assert walkers  # 1.5 s trials: every confirmed genome walks them, so the validation chooses
    assert best["selected"]["by"] == "validation_walked, then exudyn_fitness_m"
    assert best["selected"]["validation_of"] == 2
    rows = json.loads((fresh / "confirm.json").read_text())["rows"]
    assert [r["source"] for r in rows if r["selected"]] == [best["selected"]["source"]]
    lines = (fresh / "validation.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * len(walkers) and (fresh / "validation.png").stat().st_size > 0


def test_a_validation_on_worker_processes_equals_one_in_this_process(tmp_path):
    """The same validation.json, byte for byte, and the same choice, whichever worker ran which
    trial and in whatever order they ended."""
    serial, pooled = tmp_path / "serial", tmp_path / "pooled"
    evolve(small(SHORT), serial, SerialEvaluator(), progress=lambda s: None, export_best=False)
    pool = PoolEvaluator(2)
    try:
        evolve(small(SHORT), pooled, pool, progress=lambda s: None, export_best=False)
    finally:
        pool.close()
    assert (pooled / "validation.json").read_bytes() == (serial / "validation.json").read_bytes()
    assert json.loads((pooled / "best.json").read_text()) == json.loads((serial / "best.json").read_text())
    assert (pooled / "validation.csv").read_text() == (serial / "validation.csv").read_text()


def test_a_validation_trial_whose_workers_die_is_an_error_that_walks_nothing(tmp_path):
    """A trial lost with its workers is recorded (status error, not walked); the run goes on to its choice."""
    class Losing(SerialEvaluator):
        def map(self, function, tasks, each=None, lost=None):
            if function is not validation_trial:  # the search's scores
                return super().map(function, tasks, each, lost)
            results = [lost(i) for i in range(len(tasks))]
            for i, r in enumerate(results):
                each(i, r)
            return results

    evolve(small(SHORT), tmp_path, Losing(), progress=lambda s: None, export_best=False)
    trials = [t for v in json.loads((tmp_path / "validation.json").read_text())["results"].values()
              for t in v.values()]
    assert trials and all(t["status"] == "error" and not t["walks"] and "died" in t["message"] for t in trials)
    assert json.loads((tmp_path / "best.json").read_text())["selected"]["validation_walked"] == 0


def test_every_claim_updown_f62_is_every_claim_updown_but_fs_range_and_the_tie():
    f62, updown = (load_config(CONFIG.with_name(n)).to_dict() for n in ("every-claim-updown-f62.toml",
                                                                         "every-claim-updown.toml"))
    assert (f62["ranges"].pop("f"), updown["ranges"].pop("f")) == ([0.62, 0.72], [0.68, 0.72])
    assert (f62["evolution"].pop("validation_tie"), updown["evolution"].pop("validation_tie")) == \
        ("forward", "exudyn-fitness")
    assert f62 == updown


def test_every_claim_updown_ground_is_every_claim_updown_but_the_grounds_and_the_tie():
    ground, updown = (load_config(CONFIG.with_name(n)).to_dict() for n in ("every-claim-updown-ground.toml",
                                                                            "every-claim-updown.toml"))
    assert (ground["trial"].pop("model_jitter"), updown["trial"].pop("model_jitter")) == (
        {"contact": {"damping": [0.5, 2.0], "friction": [0.75, 1.25], "stiffness": [0.5, 2.0]}}, {})
    assert (ground["evolution"].pop("validation_tie"), updown["evolution"].pop("validation_tie")) == \
        ("forward", "exudyn-fitness")
    assert ground == updown


def test_every_claim_updown_f70_lowerhalf_is_every_claim_updown_f70_but_the_aggregate():
    lower, f70 = (load_config(CONFIG.with_name(n)).to_dict() for n in ("every-claim-updown-f70-lowerhalf.toml",
                                                                       "every-claim-updown-f70.toml"))
    assert (lower["trial"].pop("aggregate"), f70["trial"].pop("aggregate")) == ("lower-half", "mean")
    assert lower == f70


def test_every_claim_updown_f70_pop30_is_every_claim_updown_f70_but_the_population_the_budget_and_the_tie():
    pop30, f70 = (load_config(CONFIG.with_name(n)).to_dict() for n in ("every-claim-updown-f70-pop30.toml",
                                                                       "every-claim-updown-f70.toml"))
    changed = ("population", "generations", "validation_tie")
    assert [pop30["evolution"].pop(k) for k in changed] == [30, 60, "forward"]
    assert [f70["evolution"].pop(k) for k in changed] == [15, 80, "exudyn-fitness"]
    assert pop30 == f70


def test_a_run_with_the_forward_tie_reports_and_names_its_choice(tmp_path):
    """The same search as the default tie's (validation never changes it), its choice the forward
    tie's among its validated rows, and best.json naming that rule."""
    plain, forward = tmp_path / "plain", tmp_path / "forward"
    evolve(small(SHORT), plain, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(small(SHORT, tie="forward"), forward, SerialEvaluator(), progress=lambda s: None, export_best=False)
    a, b = (json.loads((r / "checkpoint.json").read_text()) for r in (plain, forward))
    assert a["population"] == b["population"] and a["fitness"] == b["fitness"]
    rows = json.loads((forward / "confirm.json").read_text())["rows"]
    best = json.loads((forward / "best.json").read_text())
    assert best["selected"]["by"] == "validation_walked, then validation_forward_m"
    assert best["genes"] == select_validated(rows, "forward")["genes"]
    assert all(r["validation_forward_m"] > 0 for r in rows if "validation_walked" in r)


def test_a_version_2_record_reports_its_walker_as_it_did():
    from tailwalker.evolve.config import EvolutionConfig, VERSION_KEY
    from tailwalker.evolve.records import upgrade

    record = EvolutionConfig().to_dict()
    del record["evolution"]["validation"]
    record[VERSION_KEY] = 2
    assert upgrade(record)["evolution"]["validation"] == {}
    run = ROOT / "docs" / "figures" / "results" / "calibrated-foot" / "every-claim-jitter-seed3"
    assert json.loads((run / "config.json").read_text())[VERSION_KEY] == 2
    assert len(load_run_config(run).ga.validation_set()) == 0


def test_further_profiles_are_recorded_as_tables_and_a_changed_set_keeps_the_trials_it_shares(tmp_path, monkeypatch):
    (tmp_path / "up.toml").write_text("duration = 10\ntimes = [0, 5]\nslopes_deg = [0.5, 3.5]\n")
    table = {**TABLE, "scenarios": ["up.toml"]}
    cfg = from_mapping({"evolution": {"confirm": "each-generation", "validation": table}}, base=tmp_path)
    (spec,) = cfg.to_dict()["evolution"]["validation"]["scenarios"]
    assert spec["name"] == "up" and spec["slopes_deg"] == [0.5, 3.5]  # the file's content, not its path
    assert cfg.ga.validation_set().profiles()[-1][:2] == ("up", "scenario")
    with pytest.raises((ValueError, FileNotFoundError), match="nowhere.toml"):
        from_mapping({"evolution": {"confirm": "each-generation",
                                    "validation": {**TABLE, "scenarios": ["nowhere.toml"]}}}, base=tmp_path)
    ran = []

    def fake(genes, profile, duration, settings):
        ran.append(profile[0])
        return {"status": "ok", "message": "", "time_s": 1.0, "speed_mps": 0.1, "forward_m": 1.0, "walks": True}

    monkeypatch.setattr(validation, "validation_trial", fake)
    moving = from_mapping({"evolution": {"confirm": "each-generation", "validation": {
        **table, "moved": [{"scenario": "up.toml", "change": 1, "times_s": [4.0, 6.0]}]}}}, base=tmp_path)
    (tmp_path / "m").mkdir()
    validate(tmp_path / "m", moving, confirmed_rows(), progress=lambda s: None)
    assert ran.count("up-change-1-at-4s") == 2 and len(ran) == 2 * len(moving.ga.validation_set())
    ran.clear()
    validate(tmp_path / "m", moving, confirmed_rows(), progress=lambda s: None)
    assert ran == []  # each moved time is a profile of its own in validation.json: held, not rerun
    plain = from_mapping({"evolution": {"confirm": "each-generation", "validation": TABLE}})
    validate(tmp_path, plain, confirmed_rows(), progress=lambda s: None)
    ran.clear()
    out = validate(tmp_path, cfg, confirmed_rows(), progress=lambda s: None)
    assert ran == ["up", "up"] and out[0]["validation_of"] == 6


def test_the_validation_figure_groups_its_columns_by_kind_and_slope():
    from tailwalker.evolve.figures import _column_groups
    groups = _column_groups(load_config(CONFIG.with_name("every-claim-phase.toml")).ga.validation_set().profiles())
    assert [label.split("\n")[0] for label, _ in groups] == ["-2.5 deg", "3.5 deg", "7.5 deg", "9.5 deg", "11.5 deg",
                                                             "start on", "profiles"]
    assert groups[0][1] == ["4.1", "4.3", "4.5", "4.7", "4.9", "5.1", "5.3", "5.5", "5.7", "5.9"]
    assert groups[5][1] == ["-2.5", "0.5", "3.5", "6.5", "10.5"]
    assert groups[6][1] == ["validation-up", "validation-down", "validation-shuffled"]


def test_a_moved_change_is_the_step_timing_studys_trial_and_keeps_the_rest_of_its_profile(tmp_path):
    """The K-th change of a profile moved to a time, through the validation and through ``study
    step-timing --profile``: the same trial to the bit; the record holds the profile file's table."""
    from tailwalker.studies.step_timing import profile_trial
    (tmp_path / "hop.toml").write_text("duration = 1.2\ntimes = [0, 0.3, 0.6]\nslopes_deg = [0, 20, 2]\n")
    table = {"moved": [{"scenario": "hop.toml", "change": 2, "times_s": [0.5, 0.7]}]}
    cfg = from_mapping({"evolution": {"confirm": "each-generation", "validation": table}}, base=tmp_path)
    (moved,) = cfg.to_dict()["evolution"]["validation"]["moved"]
    assert moved["scenario"]["slopes_deg"] == [0, 20, 2] and moved["times_s"] == [0.5, 0.7]
    vs = cfg.ga.validation_set()
    assert [p[0] for p in vs.profiles()] == ["hop-change-2-at-0.5s", "hop-change-2-at-0.7s"] and len(vs) == 2
    profile = vs.profiles()[1]
    assert scenario(profile, vs.duration_s).slope.times == (0.0, 0.3, 0.7)
    settings = with_overrides(cfg, engine="mujoco").settings
    genes = [0.5] * 24
    v = validation_trial(genes, profile, vs.duration_s, settings)
    s = profile_trial(genes, settings, str(tmp_path / "hop.toml"), 2, 0.7, 1.2)
    assert (v["status"], v["speed_mps"], v["forward_m"]) == (s["status"], s["speed_on_slope_mps"], s["forward_m"])


def test_step_sizes_run_every_profile_at_each_step_and_keep_the_trials_at_the_runs_own(tmp_path, monkeypatch):
    """``step_sizes_s``: every profile at each solver step, the run's own step's trials named as
    before (so a finished validation keeps them, and only the new step's run), each trial at its step."""
    ran = []

    def fake(genes, profile, duration, settings):
        ran.append((genes[0], profile[0], settings.model.solver.step_size))
        walks = not (profile[1] == "start" and settings.model.solver.step_size == 5e-4)
        return {"status": "ok" if walks else "fell", "message": "", "time_s": 25.0, "speed_mps": 0.1,
                "forward_m": 2.0, "walks": walks}

    monkeypatch.setattr(validation, "validation_trial", fake)
    plain = from_mapping({"evolution": {"confirm": "each-generation", "validation": TABLE}})
    validate(tmp_path, plain, confirmed_rows(), progress=lambda s: None)
    assert len(ran) == 10 and {h for *_, h in ran} == {1e-3}
    ran.clear()
    both = from_mapping({"evolution": {"confirm": "each-generation",
                                       "validation": {**TABLE, "step_sizes_s": [1e-3, 5e-4]}}})
    vs = both.ga.validation_set()
    assert len(vs) == 10 and both.to_dict()["evolution"]["validation"]["step_sizes_s"] == [1e-3, 5e-4]
    assert [t[0] for t in vs.trials(1e-3)][4:6] == ["validation-start-on--2.5", "validation-level-then-5.5-at-4.4s@0.5ms"]
    out = validate(tmp_path, both, confirmed_rows(), progress=lambda s: None)
    assert sorted(ran) == sorted((g, p[0], 5e-4) for g in (0.1, 0.3) for p in vs.profiles())
    assert [r.get("validation_walked") for r in out] == [9, None, 9] and out[0]["validation_of"] == 10
    assert out[0]["validation_fails"] == ["validation-start-on--2.5@0.5ms"]
    held = json.loads((tmp_path / "validation.json").read_text())
    assert held["profiles"][-1]["step_size_s"] == 5e-4 and "step_size_s" not in held["profiles"][0]
    ran.clear()
    only = from_mapping({"evolution": {"confirm": "each-generation", "validation": {**TABLE, "step_sizes_s": [5e-4]}}})
    assert validate(tmp_path, only, confirmed_rows(), progress=lambda s: None)[0]["validation_of"] == 5 and ran == []


@pytest.mark.parametrize("steps, message", [
    (0.001, r"step_sizes_s = 0.001: expected a list of distinct solver steps above 0 s"),
    ([0.001, "x"], r"step_sizes_s = \[0.001, 'x'\]: expected a list"),
    ([0.001, 0.001], r"step_sizes_s = \[0.001, 0.001\]: expected a list of distinct"),
    ([-1e-3], r"step_sizes_s = \[-0.001\]: expected"),
    ([float("nan")], r"step_sizes_s = \[nan\]: expected"),
    ([0.05], r"validation.step_sizes_s: solver.step_size = 0.05: expected a value in \[1e-05, 0.01\] s"),
])
def test_a_bad_step_size_is_named(steps, message):
    with pytest.raises(ValueError, match=message):
        from_mapping({"evolution": {"confirm": "each-generation", "validation": {**TABLE, "step_sizes_s": steps}}})


def test_a_run_validated_at_two_steps_writes_each_trial_and_its_grid(tmp_path):
    """A short MuJoCo run validated in Exudyn at its own step and at half of it: each walker's
    trials at both steps in validation.csv (its step a column), the same search as without the steps."""
    plain, both = tmp_path / "plain", tmp_path / "both"
    evolve(small(SHORT), plain, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(small({**SHORT, "step_sizes_s": [1e-3, 5e-4]}), both, SerialEvaluator(), progress=lambda s: None,
           export_best=False)
    a, b = (json.loads((r / "checkpoint.json").read_text()) for r in (plain, both))
    assert a["population"] == b["population"] and a["fitness"] == b["fitness"]
    best = json.loads((both / "best.json").read_text())
    assert best["selected"]["validation_of"] == 4
    with open(both / "validation.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    walkers = {r["source"] for r in rows}
    assert walkers and len(rows) == 4 * len(walkers) and {r["step_size_s"] for r in rows} == {"0.001", "0.0005"}
    held = json.loads((both / "validation.json").read_text())["results"]
    plain_held = json.loads((plain / "validation.json").read_text())["results"]
    for k, trials in plain_held.items():  # the run's own step: the same trials to the bit
        assert {n: t for n, t in held[k].items() if "@" not in n} == trials
        for n, t in trials.items():  # the half step ran at its step: another number, close to the own step's
            half = held[k][f"{n}@0.5ms"]
            assert half["forward_m"] != t["forward_m"] and abs(half["forward_m"] - t["forward_m"]) < 0.002
    assert (both / "validation.png").stat().st_size > 0


def test_every_claim_updown_f70_margin_is_restarts3_but_the_validations_steps_and_the_tie():
    """The same searches (restarts3's, to the bit), the same 58 profiles, each also at half the step."""
    margin, restarts3 = (load_config(CONFIG.with_name(n)).to_dict() for n in ("every-claim-updown-f70-margin.toml",
                                                                              "every-claim-updown-f70-restarts3.toml"))
    assert margin["evolution"]["validation"].pop("step_sizes_s") == [0.001, 0.0005]
    assert (margin["evolution"].pop("validation_tie"), restarts3["evolution"].pop("validation_tie")) == \
        ("forward", "exudyn-fitness")
    assert margin == restarts3
    assert load_config(CONFIG.with_name("every-claim-updown-f70-margin.toml")).settings.model.solver.step_size == 1e-3


def test_every_claim_updown_f70_margin_g120_is_margin_but_the_generations():
    """The same searches for their first 80 generations (CMA-ES has no budget-dependent setting), so a
    finished margin or restarts3 run continues into it."""
    g120, margin = (load_config(CONFIG.with_name(n)).to_dict() for n in ("every-claim-updown-f70-margin-g120.toml",
                                                                         "every-claim-updown-f70-margin.toml"))
    assert (g120["evolution"].pop("generations"), margin["evolution"].pop("generations")) == (120, 80)
    assert g120 == margin


def config_differences(name: str, other: str) -> list[str]:
    """The dotted keys (and both values) in which two configs of studies/configs differ, as a resumed
    run names them (evolve/checkpoint.py)."""
    return differences(*(load_config(CONFIG.with_name(n)).to_dict() for n in (name, other)))


def test_every_claim_updown_f70_draws4_is_margin_as_one_search_of_four_draws():
    """One search a seed, each genome on four draws of the moved profiles; the validation margin's."""
    assert config_differences("every-claim-updown-f70-draws4.toml", "every-claim-updown-f70-margin.toml") == \
        ["evolution.restarts: 1 -> 3", "trial.timing_draws: 4 -> 2"]


def test_every_claim_updown_f70_draws4_best3_is_draws4_but_the_genomes_confirmed():
    """The same search (confirmation never changes it), so a draws4 run's scores repeat it."""
    assert config_differences("every-claim-updown-f70-draws4-best3.toml", "every-claim-updown-f70-draws4.toml") == \
        ["evolution.confirm_best: 3 -> 1"]


def test_every_claim_updown_f70_theta25_is_margin_as_one_search_with_theta0_to_025():
    """One search a seed with theta0's range topped at 0.25 rad; everything else margin's."""
    assert config_differences("every-claim-updown-f70-theta25.toml", "every-claim-updown-f70-margin.toml") == \
        ["evolution.restarts: 1 -> 3", "ranges.theta0: [0.0, 0.25] -> [0.0, 0.2]"]


def test_every_claim_updown_f70_steep125_is_theta25_with_its_steep_step_at_125_degrees():
    """One training profile changes: level-steep's step from level ground, 11.5 degrees at 6 s, to
    12.5 degrees at 6 s; the search's other profiles, the validation and the ranges are theta25's."""
    steep, theta25 = (load_config(CONFIG.with_name(n)).to_dict() for n in
                      ("every-claim-updown-f70-steep125.toml", "every-claim-updown-f70-theta25.toml"))
    assert [d.split(":")[0] for d in differences(steep, theta25)] == ["trial.extra_scenarios"]
    new, old = (cfg["trial"]["extra_scenarios"] for cfg in (steep, theta25))
    changed = [(a, b) for a, b in zip(new, old, strict=True) if a != b]
    assert [(a["name"], a["times"], a["slopes_deg"], b["name"], b["times"], b["slopes_deg"]) for a, b in changed] == \
        [("level-steep-125", [0.0, 6.0], [0.0, 12.5], "level-steep", [0.0, 6.0], [0.0, 11.5])]


def test_every_claim_updown_f70_steep3_is_steep125_with_two_more_steep_steps():
    """Two training profiles are added after steep125's level-steep-125: the same step to 12.5
    degrees from level ground at 6.25 and 6.5 s; everything else, the validation and the ranges
    among it, is steep125's."""
    three, steep = (load_config(CONFIG.with_name(n)).to_dict() for n in
                    ("every-claim-updown-f70-steep3.toml", "every-claim-updown-f70-steep125.toml"))
    assert [d.split(":")[0] for d in differences(three, steep)] == ["trial.extra_scenarios"]
    new, old = (cfg["trial"]["extra_scenarios"] for cfg in (three, steep))
    assert [p for p in new if p not in old] == [
        {**next(p for p in old if isinstance(p, dict) and p["name"] == "level-steep-125"), "name": name,
         "times": [0.0, at]} for name, at in (("level-steep-125-b", 6.25), ("level-steep-125-c", 6.5))]
    assert [p for p in new if p in old] == old
