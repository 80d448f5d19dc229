"""Independent restarts: one seed's run as several searches, and the genome it reports chosen among all of theirs.

Whether a search finds a walker that holds every claim is a matter of its draw (docs/results.md:
the same config holds every claim in one seed of three, and the seeds that fail find one walker
or none in Exudyn). A run with ``[evolution] restarts = R`` is R independent searches of the same
config: search r of seed s is the run of seed ``R * (s - 1) + r`` with ``restarts = 1``, evolved
(or resumed) in ``RUN/search-r/``, a complete run folder of its own (checkpoint, confirmed genomes,
validation). The run then reports, among the confirmed genomes of all R, the one a single search
would report among its own: the validated walker that walks the most validation profiles (ties:
the higher Exudyn score, then the earlier search), else the highest Exudyn fitness among walkers,
else among all (evolve/validation.py, evolve/confirm.py). So seed 1's searches are seeds 1 to R of
the config without restarts, to the bit, and a run folder of one of those can be copied in as its
search (it resumes with nothing left to run).

The run folder holds ``config.json`` (the run's config), ``restarts.json`` (written when the run
starts: each search's seed and folder; at its end also what each found and which one reports),
``restarts.csv`` (the same, one row per search), ``confirm.json``/``confirm.csv`` (every search's
confirmed genomes, each ``source`` prefixed with its search), with a validation set
``validation.json``/``.csv``/``.png`` (the walkers of all searches on the validation profiles),
``best.json`` (the reported genome with the config of the search that found it, so that it replays
as it was scored, and ``restarts``: which search) and ``best.fmu``.
"""
from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path
from typing import Callable

from . import checkpoint as ckpt
from .config import EvolutionConfig
from .confirm import CONFIRM_JSON, select, walkers, write_confirmed
from .evaluate import Evaluator
from .evolution import RESTARTS_JSON, EvolutionResult, evolve, write_best
from .records import config_of_record
from .validation import VALIDATION_JSON, select_validated, write_validation

RESTARTS_CSV = "restarts.csv"


def search_seed(seed: int, restarts: int, search: int) -> int:
    """The seed of search ``search`` (1 to ``restarts``) of a run of seed ``seed``."""
    if not 1 <= search <= restarts:
        raise ValueError(f"search {search}: expected a whole number from 1 to {restarts}")
    return restarts * (seed - 1) + search


def search_config(cfg: EvolutionConfig, search: int) -> EvolutionConfig:
    """The config of one search of a run with restarts: the run's with ``restarts = 1`` and the
    search's seed (:func:`search_seed`)."""
    ga = dataclasses.replace(cfg.ga, restarts=1, seed=search_seed(cfg.ga.seed, cfg.ga.restarts, search))
    return dataclasses.replace(cfg, ga=ga)


def search_folder(run: Path, search: int) -> Path:
    """Where search ``search`` of the run in ``run`` lives."""
    return Path(run) / f"search-{search}"


def holds_restarts(run: Path) -> bool:
    """Whether ``run`` holds a run with restarts (its ``restarts.json``, written when it starts)."""
    return (Path(run) / RESTARTS_JSON).is_file()


def _searches(cfg: EvolutionConfig) -> list[dict]:
    return [{"search": r, "seed": search_seed(cfg.ga.seed, cfg.ga.restarts, r), "folder": f"search-{r}"}
            for r in range(1, cfg.ga.restarts + 1)]


def _check_folder(cfg: EvolutionConfig, run: Path, resume: bool, force: bool) -> None:
    """A run with restarts may go on in ``run``: a new one finds no run there (or ``force``); a
    resumed one finds its own config there (or ``force``)."""
    if (run / ckpt.CHECKPOINT).is_file():
        raise ValueError(f"{run} holds a run of one search (checkpoint.json), not one with restarts: use another --out")
    held = holds_restarts(run) and (run / "config.json").is_file()
    if not resume:
        if held and not force:
            raise ValueError(f"{run} already holds a run: use --resume {run}, or another --out")
        return
    if not held:
        raise FileNotFoundError(f"no run with restarts in {run}: expected {run / RESTARTS_JSON}")
    started = config_of_record(json.loads((run / "config.json").read_text()))
    if started.digest() != cfg.digest() and not force:
        changed = ckpt.differences(started.to_dict(), cfg.to_dict())
        raise ValueError(f"{run} was started with another config ({'; '.join(changed[:6])}); "
                         f"use --force to continue anyway")


def _rows(folder: Path, result: EvolutionResult) -> list[dict]:
    """A finished search's confirmed genomes (its ``confirm.json``, with their validation); a search
    run in Exudyn itself confirms none: its best genome is its row, scored in Exudyn already."""
    path = folder / CONFIRM_JSON
    if path.is_file():
        return json.loads(path.read_text())["rows"]
    best = json.loads((folder / "best.json").read_text())
    return [{"source": "best", "genes": result.best_genes, "fitness_m": result.best_fitness,
             "status": best["status"], "generation": best["generation"],
             "exudyn_fitness_m": result.best_fitness, "exudyn_status": best["status"]}]


def _pooled_validation(run: Path, folders: list[Path]) -> None:
    """``validation.json`` of the run: every search's validation trials (the profiles are the
    same: the searches share the run's validation set)."""
    held = [json.loads((f / VALIDATION_JSON).read_text()) for f in folders if (f / VALIDATION_JSON).is_file()]
    results: dict[str, dict] = {}
    for h in held:
        results.update(h["results"])
    (run / VALIDATION_JSON).write_text(json.dumps({"profiles": held[0]["profiles"], "results": results},
                                                  indent=1) + "\n")


def _write_summary(run: Path, cfg: EvolutionConfig, searches: list[dict]) -> None:
    (run / RESTARTS_JSON).write_text(json.dumps({"seed": cfg.ga.seed, "restarts": cfg.ga.restarts,
                                                 "searches": searches}, indent=1) + "\n")
    keys = ["search", "seed", "folder", "confirmed", "walkers", "best_validation_walked", "validation_of",
            "its_choice", "its_choice_exudyn_fitness_m", "reported"]
    with open(run / RESTARTS_CSV, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for s in searches:
            if "confirmed" in s:
                w.writerow(s)


def evolve_restarts(cfg: EvolutionConfig, run: Path, evaluator: Evaluator, resume: bool = False,
                    force: bool = False, progress: Callable[[str], None] = print, export_best: bool = True,
                    trials: Callable[[int, int, int], None] | None = None) -> EvolutionResult:
    """Evolve (or resume) each search of a run with ``evolution.restarts`` > 1 in turn, then report
    the genome chosen among all their confirmed ones (module docstring); returns it with the
    history of the search that found it."""
    run = Path(run)
    _check_folder(cfg, run, resume, force)
    run.mkdir(parents=True, exist_ok=True)
    (run / "config.json").write_text(json.dumps(cfg.to_dict(), indent=1) + "\n")
    searches = _searches(cfg)
    _write_summary(run, cfg, searches)
    pooled, results, folders = [], {}, []
    for s in searches:
        r, folder = s["search"], search_folder(run, s["search"])
        said = (lambda line, r=r, seed=s["seed"]:  # noqa: E731
                progress(f"search {r} of {cfg.ga.restarts} (seed {seed}): {line}"))
        # a search folder already there (resumed, or copied in) is resumed; evolve refuses another config
        results[r] = evolve(search_config(cfg, r), folder, evaluator, resume=(folder / ckpt.CHECKPOINT).is_file(),
                            force=force, progress=said, export_best=False, trials=trials)
        rows = _rows(folder, results[r])
        checked = [x for x in rows if "validation_walked" in x]
        own = json.loads((folder / "best.json").read_text()).get("selected", {}).get("source", "best")
        s.update({"confirmed": len(rows), "walkers": len(walkers(rows)),
                  "best_validation_walked": max((x["validation_walked"] for x in checked), default=""),
                  "validation_of": checked[0]["validation_of"] if checked else "",
                  "its_choice": own, "its_choice_exudyn_fitness_m": next(
                      (x["exudyn_fitness_m"] for x in rows if x["source"] == own), "")})
        pooled += [{**x, "source": f"search {r}: {x['source']}", "search": r} for x in rows]
        folders.append(folder)
    validated = [x for x in pooled if "validation_walked" in x]
    chosen = select_validated(pooled, cfg.ga.validation_tie) if validated else select(pooled)
    r = chosen["search"]
    sub = search_config(cfg, r)
    write_best(run, chosen["genes"], chosen["fitness_m"], chosen["status"], chosen["generation"], sub,
               ckpt.code_version(), export_best, selected=chosen,
               restarts={"seed": cfg.ga.seed, "restarts": cfg.ga.restarts, "search": r, "folder": f"search-{r}"})
    write_confirmed(run, cfg, pooled, chosen)
    if validated:
        _pooled_validation(run, folders)
        write_validation(run, cfg, pooled, chosen)
    for s in searches:
        s["reported"] = s["search"] == r
    _write_summary(run, cfg, searches)
    walked = (f", walks {chosen['validation_walked']} of {chosen['validation_of']} validation profiles"
              if "validation_walked" in chosen else "")
    progress(f"restarts: best.json is {chosen['source']}, {chosen['exudyn_fitness_m']:.3f} m in Exudyn "
             f"({chosen['exudyn_status']}){walked}; {sum(s['walkers'] for s in searches)} walker(s) in "
             f"{cfg.ga.restarts} searches; wrote {run / RESTARTS_CSV}")
    return EvolutionResult(chosen["genes"], chosen["fitness_m"], results[r].history, run)
