"""Where a study's controller comes from: a genome file brings the run config it records."""
import argparse
import json

import numpy as np

from tailwalker.controller.genome import random_genome
from tailwalker.evolve.config import load_config, with_overrides
from tailwalker.studies.controller_source import from_args


def test_genome_file_brings_its_run_config(tmp_path):
    cfg = with_overrides(load_config(None), duration=0.3, seed=9)
    genes = list(random_genome(np.random.default_rng(3)))
    recorded = tmp_path / "best.json"
    recorded.write_text(json.dumps({"genes": genes, "config": cfg.to_dict()}))
    plain = tmp_path / "plain.json"
    plain.write_text(json.dumps({"genes": genes}))
    toml = tmp_path / "c.toml"
    toml.write_text("[trial]\nduration = 2.0\n")

    def source(genome, config=None):
        return from_args(argparse.Namespace(run=None, genome=genome, config=config))

    assert source(recorded).config.digest() == cfg.digest()
    assert source(plain).config.digest() == load_config(None).digest()
    assert source(recorded, toml).config.trial.duration == 2.0  # an explicit --config wins
    assert source(recorded).genes == tuple(genes)
    # figures and summaries name the file and its folder, not where the machine keeps them
    assert source(recorded).origin == f"genome {tmp_path.name}/best.json"


def test_every_command_resolves_a_genome_file_with_one_precedence(tmp_path):
    """A config given beats the run config the file records, which beats none; trial, the FMU
    exports and the studies all read genome files through read_genome_file."""
    import json

    from tailwalker.evolve.config import load_config
    from tailwalker.evolve.replay import DEFAULTS, GIVEN, RECORDED, genome_settings, read_genome_file

    recorded = load_config(None).to_dict()
    recorded["ranges"]["f"] = [0.4, 0.6]
    with_config, plain = tmp_path / "best.json", tmp_path / "plain.json"
    with_config.write_text(json.dumps({"genes": [0.5] * 24, "config": recorded}))
    plain.write_text(json.dumps({"genes": [0.5] * 24}))
    given = tmp_path / "c.toml"
    given.write_text("[ranges]\nf = [0.55, 0.65]\n")
    assert read_genome_file(with_config)[1].ranges.f == (0.4, 0.6) and read_genome_file(with_config)[2] == RECORDED
    assert read_genome_file(with_config, given)[1].ranges.f == (0.55, 0.65) and read_genome_file(with_config, given)[2] == GIVEN
    assert read_genome_file(plain)[1:] == (None, DEFAULTS)
    assert genome_settings(with_config)[1].ranges.f == (0.4, 0.6)


def test_step_size_replaces_the_solvers_step_as_a_config_recording_it_does(tmp_path):
    """``--step-size``: the genome's trial at that solver step, to the bit the trial of a genome file
    whose recorded config has that step, named in the origin, and not the trial at the config's own
    step; a step out of the solver's range is named."""
    import dataclasses

    import pytest

    from tailwalker.model.scenarios import get_scenario
    from tailwalker.trial.trial import run_trial

    cfg = with_overrides(load_config(None), engine="mujoco")
    genes = list(random_genome(np.random.default_rng(5)))
    plain, halved = tmp_path / "plain.json", tmp_path / "halved.json"
    plain.write_text(json.dumps({"genes": genes, "config": cfg.to_dict()}))
    halved.write_text(json.dumps({"genes": genes, "config": with_overrides(cfg, step_size=5e-4).to_dict()}))

    def source(genome, step=None):
        return from_args(argparse.Namespace(run=None, genome=genome, config=None, engine=None, step_size=step))

    given, recorded = source(plain, 5e-4), source(halved)
    assert given.config.digest() == recorded.config.digest() and given.settings.model.solver.step_size == 5e-4
    assert given.origin == f"genome {tmp_path.name}/plain.json, solver step 0.5 ms"
    scenario = dataclasses.replace(get_scenario("paper"), duration=1.0)
    a, b, own = (run_trial(genes, scenario, s.settings) for s in (given, recorded, source(plain)))
    assert np.array_equal(a.series["com_x"], b.series["com_x"]) and not np.array_equal(a.series["com_x"], own.series["com_x"])
    for bad, message in ((1.0, r"solver.step_size = 1.0: expected a value in \[1e-05, 0.01\] s"),
                         (float("nan"), r"--step-size nan: expected a solver step above 0 s")):
        with pytest.raises(ValueError, match=message):
            source(plain, bad)
