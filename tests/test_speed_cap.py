"""[trial] speed_cap: each profile's distance counts in the fitness up to the cap times its duration;
no simulation. A walker faster than the cap gains nothing by its speed, so a fall on one profile is
not outweighed by speed on the others, while below the cap the fitness is the plain aggregate's."""
import pytest

from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, EvolutionConfig, from_mapping, load_config
from tailwalker.evolve.checkpoint import differences
from tailwalker.evolve.evaluate import Score, Scoring, aggregate_words
from tailwalker.evolve.records import upgrade
from tailwalker.evolve.reuse import scoring_key
from tailwalker.model.scenarios import get_scenario

PAPER = get_scenario("paper")  # 25 s
SHORT = PAPER.with_duration(10.0)


def test_each_distance_counts_up_to_the_cap_times_its_own_duration():
    """0.136 m/s caps a 25 s profile at 3.4 m and a 10 s one at 1.36 m; a distance below its cap
    counts whole."""
    capped = Scoring((PAPER, SHORT, PAPER), speed_cap=0.136)
    scores = [Score(3.7, "ok"), Score(1.2, "ok"), Score(2.0, "fell")]
    assert capped.fitness(scores) == pytest.approx((3.4 + 1.2 + 2.0) / 3, rel=1e-15)
    assert capped.fitness([Score(3.7, "ok"), Score(1.5, "ok"), Score(3.5, "ok")]) == pytest.approx(
        (3.4 + 1.36 + 3.4) / 3, rel=1e-15)


def test_the_cap_ranks_a_slower_walker_above_a_fast_faller_the_mean_ranks_above():
    """Twelve 25 s trials: 3.7 m on eleven and a fall at 2.5 m on one (the mean: 3.600 m) against
    3.45 m on all twelve (3.450). Capped at 3.4 m the walker scores 3.4 and the faller 3.317; a
    faller that walks longer before its fall still scores more, and below the cap nothing changes."""
    scenarios = (PAPER,) * 12
    mean, capped = Scoring(scenarios), Scoring(scenarios, speed_cap=0.136)
    faller = [Score(3.7, "ok")] * 11 + [Score(2.5, "fell")]
    walker = [Score(3.45, "ok")] * 12
    assert mean.fitness(faller) > mean.fitness(walker)
    assert capped.fitness(faller) < capped.fitness(walker)
    longer = [Score(3.7, "ok")] * 11 + [Score(3.0, "fell")]
    assert capped.fitness(longer) > capped.fitness(faller)
    slow = [Score(d, "ok") for d in (1.0, 2.0, 3.0) * 4]
    assert capped.fitness(slow) == mean.fitness(slow)


@pytest.mark.parametrize("aggregate", ["min", "ok-mean", "lower-half"])
def test_the_cap_applies_before_any_aggregate(aggregate):
    scores = [Score(3.9, "ok"), Score(1.0, "fell"), Score(3.6, "ok")]
    assert Scoring((PAPER,) * 3, aggregate, speed_cap=0.136).fitness(scores) == pytest.approx(
        Scoring((PAPER,) * 3, aggregate).fitness([Score(3.4, "ok"), Score(1.0, "fell"), Score(3.4, "ok")]), rel=1e-15)


def test_no_cap_is_the_plain_aggregate_and_its_scores_key_is_unchanged():
    """A cap of 0 changes neither the fitness nor the key a recorded score is reused under, so the
    runs made before the cap existed reuse their scores as they did."""
    scores = [Score(3.9, "ok"), Score(1.0, "fell")]
    assert Scoring((PAPER, PAPER)).fitness(scores) == pytest.approx(2.45, rel=1e-15)
    assert scoring_key(Scoring((PAPER,), speed_cap=0.0)) == scoring_key(Scoring((PAPER,)))
    assert scoring_key(Scoring((PAPER,), speed_cap=0.136)) != scoring_key(Scoring((PAPER,)))


def test_a_capped_fitness_needs_one_score_per_profile():
    with pytest.raises(ValueError, match="2 scores for 3 scenarios"):
        Scoring((PAPER,) * 3, speed_cap=0.136).fitness([Score(1.0, "ok")] * 2)


@pytest.mark.parametrize("cap, words", [(-0.1, r"a speed of 0 \(no cap\) or more \[m/s\]"),
                                         (float("nan"), "a speed of 0"), (float("inf"), "a speed of 0"),
                                         (True, "a number"), ("fast", "a number")])
def test_a_bad_cap_is_named(cap, words):
    with pytest.raises(ValueError, match=r"trial\.speed_cap = .*expected " + words):
        from_mapping({"trial": {"speed_cap": cap}})


def test_the_config_carries_the_cap_to_the_search_and_the_confirmation():
    cfg = from_mapping({"trial": {"extra_scenarios": ["paper-reversed"], "speed_cap": 0.12, "timing_jitter": 0.5,
                                  "timing_draws": 2}})
    assert cfg.scoring().speed_cap == cfg.scoring(3).speed_cap == 0.12
    assert "0.12 m/s" in aggregate_words(cfg.trial.aggregate, cfg.trial.speed_cap)
    assert aggregate_words("mean") == "mean"


def test_a_version_10_record_counted_each_distance_whole():
    record = EvolutionConfig().to_dict()
    del record["trial"]["speed_cap"]
    record[VERSION_KEY] = 10
    new = upgrade(record)
    assert new["trial"]["speed_cap"] == 0.0 and new[VERSION_KEY] == RECORD_VERSION


def test_the_capped_config_is_f70_with_the_cap_and_the_forward_tie():
    """studies/configs/every-claim-updown-f70-capped.toml changes f70 in the cap (the claims'
    level-ground speed, 0.136 m/s) and the validation's tie alone."""
    f70 = load_config("studies/configs/every-claim-updown-f70.toml")
    capped = load_config("studies/configs/every-claim-updown-f70-capped.toml")
    assert sorted(differences(f70.to_dict(), capped.to_dict())) == [
        "evolution.validation_tie: 'exudyn-fitness' -> 'forward'", "trial.speed_cap: 0.0 -> 0.136"]
