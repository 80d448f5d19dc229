"""Does the CMA-ES mean walk where the searches' sampled genomes fall?

Run: python benchmarks/cma_mean.py RUN [RUN ...] --out DIR

Each RUN is a finished CMA-ES run screened in MuJoCo and confirmed each generation (its
``checkpoint.json`` holds the strategy as its last generation left it, its ``confirm.json`` that
generation's best in Exudyn). On a noisy fitness, and a jittered one is, ``cma`` takes its
distribution mean (``result.xfavorite``) as its best estimate of the optimum, not the best sample,
whose score is the luckiest of its generation. If the MuJoCo fallers Exudyn walks are such a noise,
the final mean would walk in Exudyn more often than the last generation's best. Each run's mean
runs its training profiles as given, in MuJoCo and in Exudyn (until its first fall, as the run's
own confirmation does), beside the last generation's best as the run confirmed it.

Writes ``cma_mean.csv`` (one row per run), ``cma_mean.json`` (each mean's genes, so each row replays)
and ``cma_mean.png``; a run already in ``cma_mean.json`` is not run again, so a rerun on the same
DIR draws the figure anew. Not a test: it reads run folders, and each run costs one MuJoCo score
of its training profiles and up to as many Exudyn trials.
"""
from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

from tailwalker.evolve.cmaes import CMAES
from tailwalker.evolve.config import EvolutionConfig
from tailwalker.evolve.confirm import score_in_reference
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import config_of_run

FIELDS = ("run", "generation", "sigma", "mean_mujoco_m", "mean_mujoco_status", "mean_exudyn_m", "mean_exudyn_status",
          "mean_exudyn_message", "last_best_mujoco_m", "last_best_mujoco_status", "last_best_exudyn_m",
          "last_best_exudyn_status")


def final_mean(run: Path, cfg: EvolutionConfig) -> tuple[int, float, list[float]]:
    """The run's last generation, CMA-ES's step size after it and its distribution mean as a genome
    (in bounds, as ``cma`` maps its mean for ``result.xfavorite``), from the strategy its checkpoint
    holds (restored as a resumed run restores it, so another ``cma`` version is refused)."""
    checkpoint = json.loads((run / "checkpoint.json").read_text())
    try:
        es = CMAES.restore(cfg.ga, cfg.tau_map, checkpoint.get("optimizer") or {}).es
    except ValueError as exc:
        raise SystemExit(f"{run}: {exc}") from None
    mean = es.to_phenotype(es.mean[:], into_bounds=es.boundary_handler.repair)
    return int(checkpoint["generation"]), float(es.sigma), [float(x) for x in mean]


def last_best(run: Path, generation: int) -> dict:
    """The run's confirmed row of its last generation's best."""
    rows = json.loads((run / "confirm.json").read_text())["rows"]
    row = next((r for r in rows if r["source"] == f"generation {generation} best"), None)
    if row is None:
        raise SystemExit(f"{run}: confirm.json has no row 'generation {generation} best'; expected a run "
                         f"confirmed each generation")
    return row


def measure(run: Path) -> tuple[dict, list[float]]:
    """One run's row and its mean's genes."""
    cfg = config_of_run(run)
    generation, sigma, genes = final_mean(run, cfg)
    best = last_best(run, generation)
    evaluator = SerialEvaluator()
    fast = evaluator.evaluate([genes], cfg.scoring(), cfg.settings)[0]
    ref = score_in_reference(cfg, [{"source": "mean", "genes": genes, "fitness_m": fast.fitness,
                                    "status": fast.status}], evaluator, until_a_fall=True)[0]
    return ({"run": str(run), "generation": generation, "sigma": f"{sigma:.4f}", "mean_mujoco_m": f"{fast.fitness:.4f}",
             "mean_mujoco_status": fast.status, "mean_exudyn_m": f"{ref['exudyn_fitness_m']:.4f}",
             "mean_exudyn_status": ref["exudyn_status"], "mean_exudyn_message": ref["exudyn_message"],
             "last_best_mujoco_m": f"{best['fitness_m']:.4f}", "last_best_mujoco_status": best["status"],
             "last_best_exudyn_m": f"{best['exudyn_fitness_m']:.4f}", "last_best_exudyn_status": best["exudyn_status"]},
            genes)


def figure(rows: list[dict], path: Path) -> None:
    """Per run, the Exudyn score of the final mean and of the last generation's best; filled where
    the genome walks every training profile in Exudyn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 1.2 + 0.38 * len(rows)), layout="constrained")
    for k, (key, colour, label) in enumerate((("mean", "tab:blue", "CMA-ES mean after the last generation"),
                                              ("last_best", "tab:orange", "the last generation's best"))):
        for i, r in enumerate(rows):
            walks = r[f"{key}_exudyn_status"] == "ok"
            ax.barh(i + 0.4 * k, float(r[f"{key}_exudyn_m"]), height=0.38, color=colour if walks else "white",
                    edgecolor=colour, hatch=None if walks else "//", label=label if i == 0 else None)
    # a search of a run with restarts is named with its run: restarts3-seed2/search-1
    labels = ["/".join(Path(r["run"]).parts[-2 if Path(r["run"]).name.startswith("search-") else -1:]) for r in rows]
    ax.set_yticks([i + 0.2 for i in range(len(rows))], labels)
    ax.invert_yaxis()
    ax.set_xlabel("fitness in Exudyn on the training profiles as given [m]")
    ax.set_title("filled: walks every training profile in Exudyn; hatched: falls", fontsize=10)
    fig.legend(loc="outside upper center", ncol=2, frameon=False)
    fig.savefig(path, dpi=100)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path, required=True)
    a = p.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    record = a.out / "cma_mean.json"
    done = json.loads(record.read_text()) if record.is_file() else {"rows": []}
    have = {r["run"] for r in done["rows"]}
    for run in a.runs:
        if str(run) in have:
            continue
        row, genes = measure(run)
        done["rows"].append({**row, "genes": genes})
        record.write_text(json.dumps(done, indent=1) + "\n")
        print(f"{run}: mean {row['mean_mujoco_m']} m {row['mean_mujoco_status']} in MuJoCo, {row['mean_exudyn_m']} m "
              f"{row['mean_exudyn_status']} in Exudyn; last generation's best {row['last_best_exudyn_m']} m "
              f"{row['last_best_exudyn_status']} in Exudyn", flush=True)
    rows = [{k: r[k] for k in FIELDS} for r in done["rows"] if r["run"] in {str(x) for x in a.runs}]
    with open(a.out / "cma_mean.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    walks = sum(r["mean_exudyn_status"] == "ok" for r in rows)
    best = sum(r["last_best_exudyn_status"] == "ok" for r in rows)
    print(f"the final mean walks every training profile in Exudyn in {walks} of {len(rows)} runs, "
          f"the last generation's best in {best}")
    figure(rows, a.out / "cma_mean.png")


if __name__ == "__main__":
    main()
