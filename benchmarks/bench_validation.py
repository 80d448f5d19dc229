"""Benchmark: what validating one walker costs (its config's validation profiles, in Exudyn).

Run: python benchmarks/bench_validation.py RUN [--genome FILE]

Runs each validation profile of the run's config (``[evolution] validation``, the trials
evolve/validation.py runs per confirmed walker: 17 in every-claim-validated.toml, 38 in
every-claim-dense.toml, 58 in every-claim-phase.toml, 68 in every-claim-drops.toml and
every-claim-phase-down.toml) for the run's ``best.json`` (or ``--genome``), one after another in one
process, as a one-worker run validates (a run with more workers spreads the trials over them), and
prints per profile the simulated time, the wall and CPU seconds and the simulated seconds per CPU
second, then the total. A walker that falls early costs less than one that walks every profile;
the run's best.json is its most-walking walker, so the total is about the dearest a walker gets.
Not a test: run it on an idle core and record the output in docs/performance.md.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

from tailwalker.controller.genome import load_genome
from tailwalker.evolve.confirm import reference_settings
from tailwalker.evolve.loading import load_run_config
from tailwalker.evolve.validation import validation_trial


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="a run folder whose config has a validation set")
    ap.add_argument("--genome", type=Path, help="the genome to validate (default: the run's best.json)")
    args = ap.parse_args(argv)
    cfg = load_run_config(args.run)
    vs = cfg.ga.validation_set()
    if not len(vs):
        raise SystemExit(f"{args.run}: its config has no [evolution] validation set")
    genes = load_genome(args.genome or args.run / "best.json")
    settings = reference_settings(cfg)
    sim = wall = cpu = 0.0
    walked = 0
    profiles = vs.profiles()
    print(f"{'profile':48s} {'status':>6s} {'sim s':>6s} {'wall s':>7s} {'CPU s':>6s} {'sim/CPU':>7s}")
    for p in profiles:
        w0, c0 = time.perf_counter(), time.process_time()
        r = validation_trial(genes, p, vs.duration_s, settings)
        dw, dc = time.perf_counter() - w0, time.process_time() - c0
        sim, wall, cpu, walked = sim + r["time_s"], wall + dw, cpu + dc, walked + bool(r["walks"])
        print(f"{p[0]:48s} {r['status']:>6s} {r['time_s']:6.1f} {dw:7.1f} {dc:6.1f} {r['time_s'] / dc:7.2f}")
    print(f"{'all ' + str(len(profiles)) + f' ({walked} walked)':48s} {'':>6s} {sim:6.1f} {wall:7.1f} {cpu:6.1f} "
          f"{sim / cpu:7.2f}")
    print(f"one walker's validation: {wall / 60:.1f} min wall, {cpu / 60:.1f} min CPU")


if __name__ == "__main__":
    main()
