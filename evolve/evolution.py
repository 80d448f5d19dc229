"""An evolution run: the GA loop with evaluation, checkpoints, progress and the run folder's files.

Run folder contents (README: output files): ``checkpoint.json`` (after every generation),
``generations.csv`` (best, mean and worst fitness and the best genome per generation),
``fitness.png`` (paper Fig. 10), ``failures.jsonl`` (trials that did not end ``ok``, with genome),
``config.json``; at the end ``best.json`` (genome, decoded network, fitness, and the run's config, so
that ``tailwalker trial --genome RUN/best.json`` replays it as it was scored) and ``best.fmu``
(the controller exported for the best genome).

Generation 0 is the random initial population; ``generations`` counts every evaluated population,
so the paper's 70 generations are 0..69, and the log, ``generations.csv``, ``fitness.png``, the
checkpoint and the report all number them so. Generation 0 is checkpointed as soon as it is drawn
(``generation`` -1 in the checkpoint: drawn, not yet evaluated), so a run interrupted at any point
after it started can be resumed. Elites are not re-evaluated: a trial is a pure function of its
genome, so their fitness is already known.
"""
from __future__ import annotations

import csv
import dataclasses
import json
import time
from pathlib import Path
from typing import Callable

import numpy as np

from tailwalker.controller.genome import GENES, decode

from . import checkpoint as ckpt
from .config import EvolutionConfig, from_mapping
from .evaluate import Evaluator, Score
from tailwalker.studies import paper_numbers

from .figures import fitness_figure
from .ga import initial_population, next_generation, ranking
from .progress import minutes


@dataclasses.dataclass(frozen=True)
class EvolutionResult:
    best_genes: list[float]
    best_fitness: float
    history: list[dict]
    run: Path


def _stats(generation: int, population: np.ndarray, fitness: np.ndarray, status: list[str], trials: int) -> dict:
    order = ranking(fitness)
    b = int(order[0])
    return {"generation": generation, "best": float(fitness[b]), "mean": float(np.mean(fitness)),
            "worst": float(np.min(fitness)), "ok": sum(s == "ok" for s in status), "trials": trials,
            "best_genes": [float(x) for x in population[b]]}


def fitness_label(cfg: EvolutionConfig) -> str:
    """The fitness axis' label, from the run's own trials, e.g. ``eq. 15 distance in 10 s [m]``."""
    scenarios = cfg.scenarios()
    durations = sorted({s.duration for s in scenarios})
    length = " or ".join(f"{d:g}" for d in durations) + " s"
    if len(scenarios) == 1:
        return f"fitness: eq. 15 distance in {length} [m]"
    return f"fitness: mean eq. 15 distance over {len(scenarios)} profiles, {length} each [m]"


def paper_plateau(cfg: EvolutionConfig) -> float | None:
    """The paper's plateau (Fig. 10) for a run on the paper's trial, else None: other trials give
    other distances, and the paper's line would mislead."""
    return paper_numbers.PLATEAU.value if paper_numbers.is_paper_trial(cfg.to_dict()["trial"]) else None


def _write_tables(run: Path, history: list[dict], cfg: EvolutionConfig) -> None:
    with open(run / "generations.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["generation", "best_m", "mean_m", "worst_m", "ok_trials", "evaluated_trials"]
                   + [f"best_{g.name}" for g in GENES])
        for h in history:
            w.writerow([h["generation"], f"{h['best']:.6f}", f"{h['mean']:.6f}", f"{h['worst']:.6f}", h["ok"],
                        h["trials"]] + [f"{x:.9f}" for x in h["best_genes"]])
    fitness_figure([h["generation"] for h in history], [h["best"] for h in history],
                   [h["mean"] for h in history], run / "fitness.png", fitness_label(cfg), paper_plateau(cfg),
                   total=cfg.ga.generations)


def _log_failures(run: Path, generation: int, genomes: np.ndarray, scores: list[Score]) -> None:
    bad = [(g, s) for g, s in zip(genomes, scores) if s.status != "ok"]
    if bad:
        with open(run / "failures.jsonl", "a") as fh:
            for g, s in bad:
                fh.write(json.dumps({"generation": generation, "status": s.status, "message": s.message,
                                     "fitness": s.fitness, "genes": [float(x) for x in g]}) + "\n")


def _checkpoint(run: Path, generation: int, population: np.ndarray, fitness: np.ndarray, status: list[str],
                rng: np.random.Generator, cfg: EvolutionConfig, history: list[dict], version: dict) -> None:
    ckpt.save(run, ckpt.Checkpoint(generation=generation, population=population.tolist(), fitness=fitness.tolist(),
                                   status=status, rng_state=rng.bit_generator.state, config=cfg.to_dict(),
                                   config_digest=cfg.digest(), history=history, code_version=version))


def header(cfg: EvolutionConfig, run: Path, evaluator: Evaluator, generation: int) -> str:
    """What the run does: generations, population, the trials each genome gets, how many trials
    are left, where they run."""
    scenarios, ga = cfg.scenarios(), cfg.ga
    per_genome = ", ".join(f"{s.name} ({s.duration:g} s)" for s in scenarios)
    new = ga.population - ga.elites
    left = sum(ga.population if g == 0 else new for g in range(generation + 1, ga.generations)) * len(scenarios)
    where = getattr(evaluator, "description", type(evaluator).__name__)
    start = "from generation 0" if generation < 0 else f"continuing with generation {generation + 1}"
    elites = f"{ga.elites} elite{'' if ga.elites == 1 else 's'} kept, not scored again"
    return (f"evolve {run}: generations 0-{ga.generations - 1} of {ga.population} genomes ({elites}), each genome "
            f"scored on {per_genome}; {start}: {left} trials to run on {where}")


def evolve(cfg: EvolutionConfig, run: Path, evaluator: Evaluator, resume: bool = False, force: bool = False,
           progress: Callable[[str], None] = print, export_best: bool = True,
           trials: Callable[[int, int, int], None] | None = None) -> EvolutionResult:
    """Run (or continue) an evolution in folder ``run``. ``progress`` gets whole lines (the header,
    one per generation); ``trials(generation, done, total)``, if given, the trials done within a
    generation (0 when it starts)."""
    run = Path(run)
    scenarios, settings = cfg.scenarios(), cfg.trial_settings()  # each genome is scored on all of them
    if resume:
        cp = ckpt.load(run)
        # the config it was started with, read as now: a profile file an older run names is read again
        started = from_mapping(cp.config, recorded=True)
        if started.digest() != cfg.digest():
            changed = ckpt.differences(started.to_dict(), cfg.to_dict())
            if not force:
                raise ValueError(f"{run} was started with another config ({'; '.join(changed[:6])}); "
                                 f"use --force to continue anyway")
            progress(f"resuming with a changed config: {'; '.join(changed)}")
        engine_changed = ckpt.engine_differences(cp.code_version)
        if engine_changed:
            if not force:
                raise ValueError(f"{run} was run with another Exudyn ({'; '.join(engine_changed)}), so it would not "
                                 f"continue as it began (EXUDYN_MODULE=fast loads exudynCPPfast, unset it for "
                                 f"exudynCPP); use --force to continue anyway")
            progress(f"resuming with another Exudyn: {'; '.join(engine_changed)}")
        rng = np.random.default_rng()
        rng.bit_generator.state = cp.rng_state
        population, fitness, status = np.array(cp.population), np.array(cp.fitness), list(cp.status)
        generation, history = cp.generation, cp.history
        if cp.config_digest != cfg.digest():  # forced: from now on the run is the new config's, even
            # if nothing is left to run (e.g. fewer generations: stop a run early and keep its result);
            # or an older run's profile file, from now on recorded as its table
            ckpt.save(run, dataclasses.replace(cp, config=cfg.to_dict(), config_digest=cfg.digest()))
        progress(f"resuming {run}: generation 0 was drawn but not evaluated, it starts again" if generation < 0 else
                 f"resuming {run}: generations 0-{generation} are done")
    else:
        run.mkdir(parents=True, exist_ok=True)
        if (run / ckpt.CHECKPOINT).exists() and not force:
            raise ValueError(f"{run} already holds a run: use --resume {run}, or another --out")
        (run / "failures.jsonl").unlink(missing_ok=True)
        rng = np.random.default_rng(cfg.ga.seed)
        population = initial_population(cfg.ga, rng, cfg.trial.tau_map)
        generation, history = -1, []
        fitness, status = np.zeros(len(population)), [""] * len(population)
    (run / "config.json").write_text(json.dumps(cfg.to_dict(), indent=1) + "\n")
    version = ckpt.code_version()
    if generation < 0:  # generation 0, drawn and not yet evaluated: resumable from the first trial on
        _checkpoint(run, generation, population, fitness, status, rng, cfg, history, version)
    total = cfg.ga.generations
    progress(header(cfg, run, evaluator, generation))
    session_genomes, t_start = 0, time.perf_counter()

    while generation + 1 < total:
        generation += 1
        if generation == 0:
            todo, origin = population, np.full(len(population), -1)
            fitness, status = np.zeros(len(population)), [""] * len(population)
        else:
            population, origin = next_generation(population, fitness, cfg.ga, rng)
            fitness = np.array([fitness[o] if o >= 0 else 0.0 for o in origin])
            status = [status[o] if o >= 0 else "" for o in origin]
        new = np.flatnonzero(origin < 0)
        per_genome, this_generation = len(scenarios), generation
        if trials is not None:
            trials(this_generation, 0, len(new) * per_genome)
        scores = evaluator.evaluate([population[i] for i in new], scenarios, settings,
                                    done=None if trials is None else
                                    lambda n: trials(this_generation, n * per_genome, len(new) * per_genome))
        for i, s in zip(new, scores):
            fitness[i], status[i] = s.fitness, s.status
        _log_failures(run, generation, population[new], scores)
        session_genomes += len(new)
        history.append(_stats(generation, population, fitness, status, len(new)))
        _checkpoint(run, generation, population, fitness, status, rng, cfg, history, version)
        _write_tables(run, history, cfg)
        elapsed = time.perf_counter() - t_start
        rate = session_genomes / elapsed * 60 if elapsed > 0 else float("nan")  # genomes per minute
        left = (total - generation - 1) * (cfg.ga.population - cfg.ga.elites) / rate if rate > 0 else float("nan")
        h = history[-1]
        progress(f"generation {generation} (of 0-{total - 1}): best {h['best']:.3f} m, mean {h['mean']:.3f} m, "
                 f"{h['ok']}/{len(population)} ok, {rate * len(scenarios):.1f} trials/min "
                 f"({len(scenarios)} per genome), {minutes(left * 60)} in the run")

    best = int(ranking(fitness)[0])
    genes = [float(x) for x in population[best]]
    net = decode(genes, cfg.trial.tau_map)
    network = {f.name: np.asarray(getattr(net, f.name)).tolist() for f in dataclasses.fields(net)}
    (run / "best.json").write_text(json.dumps({"genes": genes, "fitness_m": float(fitness[best]),
                                               "status": status[best], "generation": generation,
                                               "network": network, "scenario": scenarios[0].describe(),
                                               **({"extra_scenarios": [s.describe() for s in scenarios[1:]]}
                                                  if len(scenarios) > 1 else {}),
                                               "seed": cfg.ga.seed, "code_version": version,
                                               "config": cfg.to_dict()}, indent=1) + "\n")
    if export_best:
        from tailwalker.fmu.export import export_fmu

        export_fmu(run / "best.fmu", cfg.trial.fmi_version, genes, settings.controller_settings)
    return EvolutionResult(genes, float(fitness[best]), history, run)


def config_of_run(run: Path) -> EvolutionConfig:
    """The config a run was started with (from its checkpoint)."""
    return from_mapping(ckpt.load(Path(run)).config, recorded=True)
