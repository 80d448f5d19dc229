"""The training profiles' slope changes moved at random each generation (``[trial] timing_jitter``):
the draw is the run's seed and the generation's alone, it keeps the changes in their order, it
reaches the plant, a run scores each generation on its own draw and resumes to the bit, and a bad
jitter is named."""
import json
import math

import numpy as np
import pytest

import evolve_helpers
from tailwalker.evolve import evaluate as ev
from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, EvolutionConfig, from_mapping, with_overrides, load_config
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.jitter import jittered, largest_jitter
from tailwalker.evolve.records import upgrade
from tailwalker.model.scenarios import Scenario, get_scenario
from tailwalker.model.slope import SlopeProfile


def test_moving_the_changes_keeps_slopes_start_and_duration():
    paper = get_scenario("paper")
    moved = paper.with_changes_moved((0.5, -0.25, 0.0, 1.0))
    assert moved.slope.times == (0.0, 5.5, 9.75, 15.0, 21.0) and moved.slope.values == paper.slope.values
    assert moved.duration == paper.duration and moved.name == paper.name
    assert moved.slope(5.4) == 0.0 and math.isclose(math.degrees(moved.slope(5.6)), 2.0)
    with pytest.raises(ValueError, match=r"'paper'.*expected changes after 0 s, in their order"):
        paper.with_changes_moved((6.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="3 offsets for its 4 slope changes"):
        paper.with_changes_moved((0.0, 0.0, 0.0))


def test_the_draw_is_the_seeds_and_the_generations_and_stays_within_the_jitter():
    profiles = (get_scenario("paper"), get_scenario("scenario-b"), get_scenario("constant:3"))
    one = jittered(profiles, 0.75, seed=3, generation=7)
    assert one == jittered(profiles, 0.75, seed=3, generation=7)
    assert one != jittered(profiles, 0.75, seed=3, generation=8) != jittered(profiles, 0.75, seed=4, generation=7)
    for nominal, drawn in zip(profiles, one):
        shift = np.subtract(drawn.slope.times, nominal.slope.times)
        assert shift[0] == 0.0 and np.all(np.abs(shift) <= 0.75)
        assert drawn.slope.values == nominal.slope.values
    assert one[2] == profiles[2]  # a constant slope has no change to move
    assert len({round(float(x), 9) for x in np.subtract(one[1].slope.times, profiles[1].slope.times)[1:]}) == 7
    assert jittered(profiles, 0.0, seed=3, generation=7) == profiles


@pytest.mark.parametrize("value, words", [
    (-0.1, "timing_jitter = -0.1: expected a number of seconds, 0 or more"),
    (float("nan"), "timing_jitter = nan"),
    ("1", "timing_jitter = '1'"),
    (2.5, r"timing_jitter = 2.5: expected less than 2.5 s, half the shortest time"),
])
def test_a_bad_jitter_is_named(value, words):
    with pytest.raises(ValueError, match=words):
        from_mapping({"trial": {"timing_jitter": value}})


def test_the_bound_is_half_the_shortest_hold():
    level_steep = Scenario("level-steep", SlopeProfile((0.0, 6.0), (0.0, 0.2)), 25.0)
    assert largest_jitter((get_scenario("paper"),)) == 2.5
    assert largest_jitter((level_steep,)) == 3.0 and largest_jitter((get_scenario("level-60"),)) == math.inf


def test_a_moved_change_reaches_the_plant():
    """The same genome on a 20 degree step at 0.2 s and at 0.3 s travels a different distance: the
    moved profile is what the trial runs."""
    genes = np.full(24, 0.5)
    cfg = load_config(None)
    step = Scenario("step", SlopeProfile((0.0, 0.2), (0.0, math.radians(20.0))), 0.6)
    nominal, moved = (ev.score(genes, s, cfg.settings) for s in (step, step.with_changes_moved((0.1,))))
    assert nominal.fitness != moved.fitness


def Recording():
    """A serial evaluator that keeps the profiles' change times each call scored on."""
    return evolve_helpers.Recording(lambda scoring: tuple(s.slope.times for s in scoring.scenarios))


def jittery(generations=3, draws=1):
    cfg = from_mapping({"evolution": {"algorithm": "cmaes", "population": 4, "elites": 1, "seed": 2},
                        "trial": {"timing_jitter": 0.05, "timing_draws": draws, "extra_scenarios": [
                            {"name": "early", "duration": 0.3, "times": [0.0, 0.15], "slopes_deg": [0.0, 10.0]}]}})
    return with_overrides(cfg, generations=generations, duration=0.3)


def test_each_generation_is_scored_on_its_own_draw_and_a_resumed_run_draws_the_same(tmp_path):
    cfg, seen, lines = jittery(), Recording(), []
    evolve(cfg, tmp_path / "whole", seen, progress=lines.append, export_best=False)
    assert "(each generation their slope changes moved by up to 0.05 s)" in lines[0]
    assert seen.seen == [tuple(s.slope.times for s in cfg.scoring(g).scenarios) for g in range(3)]
    assert len(set(seen.seen)) == 3
    best = json.loads((tmp_path / "whole" / "best.json").read_text())
    assert best["scored_on"] == [s.describe() for s in cfg.scoring(best["generation"]).scenarios]
    evolve(jittery(2), tmp_path / "cut", SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(cfg, tmp_path / "cut", SerialEvaluator(), resume=True, force=True, progress=lambda s: None,
           export_best=False)
    whole, cut = (json.loads((tmp_path / r / "checkpoint.json").read_text()) for r in ("whole", "cut"))
    assert (cut["population"], cut["fitness"]) == (whole["population"], whole["fitness"])


def test_a_version_1_record_scored_on_the_profiles_as_given():
    record = EvolutionConfig().to_dict()
    del record["trial"]["timing_jitter"]
    record[VERSION_KEY] = 1
    new = upgrade(record)
    assert new["trial"]["timing_jitter"] == 0.0 and new[VERSION_KEY] == RECORD_VERSION


def test_a_recorded_score_is_taken_only_for_the_profiles_it_was_scored_on():
    """A score recorded on the profiles as given is not one for a jittered generation, nor is
    generation 0's draw generation 1's; each is taken for its own profiles."""
    from tailwalker.evolve.reuse import ReusingEvaluator, scoring_key

    cfg, inner = jittery(), Recording()
    genes = tuple(np.full(24, 0.5))
    known = {(genes, scoring_key(cfg.scoring())): ev.Score(1.0, "ok", ""),
             (genes, scoring_key(cfg.scoring(0))): ev.Score(2.0, "ok", "")}
    reusing = ReusingEvaluator(inner, known, cfg)
    assert reusing.evaluate([genes], cfg.scoring(), cfg.settings)[0].fitness == 1.0
    assert reusing.evaluate([genes], cfg.scoring(0), cfg.settings)[0].fitness == 2.0 and not inner.seen
    assert reusing.evaluate([genes], cfg.scoring(1), cfg.settings)[0].fitness not in (1.0, 2.0)
    assert len(inner.seen) == 1 and reusing.reused == 2


def test_a_jittered_run_repeated_from_its_record_evolves_the_same_generations(tmp_path):
    """Each generation's fallers are taken from the record, scored on that generation's draw; only
    the walkers are simulated, and the generations are the first run's to the bit."""
    from tailwalker.evolve.reuse import ReusingEvaluator, recorded_scores

    cfg = with_overrides(jittery(), duration=4.0, engine="mujoco")  # 4 s in MuJoCo: most genomes fall
    evolve(cfg, tmp_path / "first", SerialEvaluator(), progress=lambda s: None, export_best=False)
    fell = sum(1 for line in (tmp_path / "first" / "failures.jsonl").read_text().splitlines() if line)
    inner = Recording()
    again = ReusingEvaluator(inner, recorded_scores(tmp_path / "first", cfg), cfg)
    evolve(cfg, tmp_path / "again", again, progress=lambda s: None, export_best=False)
    a, b = (json.loads((tmp_path / r / "checkpoint.json").read_text()) for r in ("first", "again"))
    assert (a["population"], a["fitness"], a["status"]) == (b["population"], b["fitness"], b["status"])
    assert fell > 0 and again.reused == fell
    seed3 = with_overrides(cfg, seed=3)  # another seed draws other profiles: nothing is taken
    other = ReusingEvaluator(SerialEvaluator(), recorded_scores(tmp_path / "first", seed3), seed3)
    evolve(seed3, tmp_path / "seed3", other, progress=lambda s: None, export_best=False)
    assert other.reused == 0


def test_more_draws_are_the_first_draw_and_others_of_their_own():
    profiles = (get_scenario("paper"), get_scenario("scenario-b"))
    one, two = (jittered(profiles, 0.75, seed=3, generation=7, draws=n) for n in (1, 2))
    assert len(two) == 4 and two[:2] == one and two[2:] != one
    for nominal, drawn in zip(profiles * 2, two):
        shift = np.subtract(drawn.slope.times, nominal.slope.times)
        assert drawn.name == nominal.name and shift[0] == 0.0 and np.all(np.abs(shift) <= 0.75)
    assert jittered(profiles, 0.75, seed=3, generation=7, draws=2) == two


@pytest.mark.parametrize("table, words", [
    ({"timing_jitter": 0.5, "timing_draws": 0}, "timing_draws = 0: expected a whole number of draws from 1 to 100"),
    ({"timing_jitter": 0.5, "timing_draws": 1.5}, "timing_draws = 1.5"),
    ({"timing_draws": 2}, r"timing_draws = 2: more than one draw .* only with a trial.timing_jitter above 0"),
])
def test_a_bad_number_of_draws_is_named(table, words):
    with pytest.raises(ValueError, match=words):
        from_mapping({"trial": table})


def test_a_run_of_two_draws_scores_each_genome_on_both(tmp_path):
    base, cfg = jittery(2), jittery(2, draws=2)
    seen, lines = Recording(), []
    evolve(cfg, tmp_path, seen, progress=lines.append, export_best=False)
    assert "moved by up to 0.05 s, in 2 draws)" in lines[0] and "(4 per genome)" in lines[-2]
    assert seen.seen == [tuple(s.slope.times for s in cfg.scoring(g).scenarios) for g in range(2)]
    assert all(len(times) == 4 for times in seen.seen) and cfg.trials_per_genome() == 4
    # the first draw is the one-draw run's; the fitness the mean over both
    assert seen.seen[0][:2] == tuple(s.slope.times for s in base.scoring(0).scenarios)
