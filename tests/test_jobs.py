import json
import re

import pytest

from tailwalker.studies.jobs import Job, load_results, run_jobs

CALLS = []


def square(x):
    CALLS.append(x)
    if x < 0:
        raise ValueError(f"negative {x}")
    return {"status": "ok", "y": x * x}


def test_results_in_order_and_rerun_redoes_nothing(tmp_path):
    jobs = [Job(f"x{i}", square, {"x": i}) for i in (3, 1, 2)]
    assert [r["y"] for r in run_jobs(jobs, tmp_path, progress=lambda s: None)] == [9, 1, 4]
    CALLS.clear()
    assert [r["y"] for r in run_jobs(jobs, tmp_path, progress=lambda s: None)] == [9, 1, 4]
    assert CALLS == []


def test_a_broken_job_is_a_result_and_a_cut_line_reruns(tmp_path):
    rows = run_jobs([Job("bad", square, {"x": -1})], tmp_path, progress=lambda s: None)
    assert rows[0]["status"] == "error" and "negative" in rows[0]["message"]
    with open(tmp_path / "results.jsonl", "a") as fh:
        fh.write('{"key": "half')  # an interrupted write
    assert set(load_results(tmp_path)) == {"bad"}


def test_parallel_equals_serial(tmp_path):
    jobs = [Job(f"x{i}", square, {"x": i}) for i in range(4)]
    a = run_jobs(jobs, tmp_path / "a", workers=1, progress=lambda s: None)
    b = run_jobs(jobs, tmp_path / "b", workers=2, progress=lambda s: None)
    assert a == b
    assert json.loads((tmp_path / "b" / "results.jsonl").read_text().splitlines()[0])["key"].startswith("x")


def test_a_held_result_counts_only_for_the_same_call(tmp_path):
    """A study folder whose controller changed (a run that reports another genome) runs its jobs
    again; the same call is taken from the folder."""
    from tailwalker.studies.jobs import Job, run_jobs

    first = run_jobs([Job("a", _double, {"x": 2})], tmp_path, progress=lambda s: None)
    assert first[0]["y"] == 4
    again = run_jobs([Job("a", _double, {"x": 2})], tmp_path, progress=lambda s: None)
    assert again == first
    other = run_jobs([Job("a", _double, {"x": 3})], tmp_path, progress=lambda s: None)
    assert other[0]["y"] == 6 and "inputs" not in other[0]
    held = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert [r["y"] for r in held] == [4, 6] and held[0]["inputs"] != held[1]["inputs"]


def _double(x):
    return {"y": 2 * x}


def test_the_paper_trial_is_read_back_only_for_the_same_controller(tmp_path):
    """A paper-trial folder holding another genome's trial (a run that now reports another genome)
    runs the trial again; the same genome's is read back."""
    from tailwalker.evolve.config import load_config, with_overrides
    from tailwalker.studies import paper_trial
    from tailwalker.studies.controller_source import ControllerSource

    cfg = with_overrides(load_config(None), engine="mujoco")
    a = ControllerSource(tuple([0.5] * 24), cfg, "a")
    b = ControllerSource(tuple([0.5] * 23 + [0.6]), cfg, "b")
    first = paper_trial.study(a, tmp_path)
    assert paper_trial.study(a, tmp_path)["fitness_m"] == first["fitness_m"]
    other = paper_trial.study(b, tmp_path)
    assert other["genes"] == list(b.genes) and other["inputs"] != first["inputs"]


def test_a_new_measures_version_runs_held_results_again(tmp_path):
    """A job function that starts returning a new measure (its measures version raised) does not take
    the rows held from before, which lack it; an unmarked function keeps its old digest."""
    from tailwalker.studies.jobs import inputs, measures

    def triple(x):
        return {"y": 3 * x}

    job = Job("a", triple, {"x": 2})
    unmarked = inputs(job)
    assert unmarked == inputs(Job("a", triple, {"x": 2}))
    run_jobs([job], tmp_path, progress=lambda s: None)
    measures(2)(triple)
    assert inputs(job) != unmarked
    again = run_jobs([job], tmp_path, progress=lambda s: None)
    held = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert again[0]["y"] == 6 and len(held) == 2 and held[1]["inputs"] == inputs(job)


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_a_bad_measures_version_is_named(bad):
    from tailwalker.studies.jobs import measures

    with pytest.raises(ValueError, match=re.escape(repr(bad))):
        measures(bad)
