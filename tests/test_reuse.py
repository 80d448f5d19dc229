"""--reuse-scores: a run takes the scores another run with the same trials recorded, simulates only
the genomes the record lacks, and evolves the same generations to the bit."""
import json

import pytest

from tailwalker.evolve.config import from_mapping, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.reuse import ReusingEvaluator, recorded_scores


def cfg(confirm="end", duration=4.0, generations=3):
    """CMA-ES, 6 genomes of 4 s trials in MuJoCo: most of generation 0 falls, some walk."""
    c = from_mapping({"evolution": {"algorithm": "cmaes", "population": 6, "elites": 1, "generations": generations,
                                    "seed": 2, "confirm": confirm}, "trial": {"duration": duration}})
    return with_overrides(c, engine="mujoco")


class Counting(SerialEvaluator):
    """Counts the genomes it simulates in MuJoCo."""

    in_mujoco = 0

    def evaluate(self, genomes, scoring, settings, done=None):
        if settings.model.solver.engine == "mujoco":
            self.in_mujoco += len(genomes)
        return super().evaluate(genomes, scoring, settings, done)


@pytest.fixture(scope="module")
def first(tmp_path_factory):
    run = tmp_path_factory.mktemp("first")
    evolve(cfg(), run, SerialEvaluator(), progress=lambda s: None, export_best=False)
    return run


def test_a_run_reusing_anothers_scores_evolves_the_same_generations(first, tmp_path):
    known = recorded_scores(first, cfg("each-generation"))
    fell = sum(1 for line in (first / "failures.jsonl").read_text().splitlines() if line)
    assert len(known) == fell > 0
    inner = Counting()
    ev = ReusingEvaluator(inner, known, cfg("each-generation"))
    evolve(cfg("each-generation"), tmp_path, ev, progress=lambda s: None, export_best=False)
    a, b = (json.loads((r / "checkpoint.json").read_text()) for r in (first, tmp_path))
    assert a["population"] == b["population"] and a["fitness"] == b["fitness"] and a["status"] == b["status"]
    assert [h["best"] for h in a["history"]] == [h["best"] for h in b["history"]]
    walked = sum(h["ok"] for h in a["history"])  # CMA-ES scores every genome of every generation anew
    assert ev.reused == fell and inner.in_mujoco == walked
    assert (tmp_path / "failures.jsonl").read_text() == (first / "failures.jsonl").read_text()


def test_scores_of_other_trials_are_refused(first):
    with pytest.raises(ValueError, match=r"trials differ from this one's \(trial.duration: 4.0 -> 5.0\)"):
        recorded_scores(first, cfg(duration=5.0))
    assert recorded_scores(first, cfg(generations=9))  # the [evolution] table only chooses the genomes


def test_a_folder_without_a_record_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"--reuse-scores .*: no config.json there"):
        recorded_scores(tmp_path, cfg())


def test_a_damaged_record_names_its_line(first, tmp_path):
    (tmp_path / "config.json").write_text((first / "config.json").read_text())
    (tmp_path / "failures.jsonl").write_text('{"genes": [0.5], "fitness": 1.0, "status": "fell"}\n{"genes": [\n')
    with pytest.raises(ValueError, match=r"failures.jsonl line 2: not a recorded score"):
        recorded_scores(tmp_path, cfg())
