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
