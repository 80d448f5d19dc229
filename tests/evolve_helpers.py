"""Work functions for the evolution tests that must be importable by spawned worker processes."""
import os
from pathlib import Path

from tailwalker.evolve.evaluate import score

MARKER_ENV = "TAILWALKER_TEST_DIE_ONCE"


def die_once(genes, scenario, settings):
    """Kill this worker process the first time it is called (marker file), then score normally."""
    marker = Path(os.environ[MARKER_ENV])
    if not marker.exists():
        marker.write_text("died")
        os._exit(1)
    return score(genes, scenario, settings)


def die(*task):
    """Kill this worker process, every time."""
    os._exit(1)


def evolved(tmp_path_factory, name, cfg):
    """A module's shared run: ``cfg`` evolved serially, silently, without its FMU, in a new folder."""
    from tailwalker.evolve.evaluate import SerialEvaluator
    from tailwalker.evolve.evolution import evolve

    run = tmp_path_factory.mktemp(name)
    evolve(cfg, run, SerialEvaluator(), progress=lambda s: None, export_best=False)
    return run


class Recording:
    """A serial evaluator that keeps ``keep(scoring)`` of each call: what the tests check each
    generation was scored on (the profiles' change times, the drawn robots)."""

    def __init__(self, keep):
        from tailwalker.evolve.evaluate import SerialEvaluator

        self.inner, self.keep, self.seen = SerialEvaluator(), keep, []
        self.description = self.inner.description

    def evaluate(self, genomes, scenario, settings, done=None):
        """Keep what ``scenario`` (a scoring) holds, then score serially."""
        self.seen.append(self.keep(scenario))
        return self.inner.evaluate(genomes, scenario, settings, done)

    def map(self, function, tasks, each=None, lost=None):
        """Other work (the validation's trials), serially."""
        return self.inner.map(function, tasks, each, lost)

    def close(self):
        """Nothing to release."""
