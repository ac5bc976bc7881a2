"""The held-out claims (issue 15, item 5) alone: the protocol's jobs of the variants they read.

Usage: .venv/bin/python experiments/heldout_claims.py [--seeds 8] [--out results/heldout]
           [--workers 2]

Runs (or resumes: finished job folders are reused) the same jobs as `colornav reproduce` for
the variants the held-out claims and their nulls read, with the shipped protocol, on the first
N TUNING seeds only, and prints each held-out claim (group "heldout") with its nulls and its
per-seed values, and each variant's mean job wall time. The numbers are those `colornav
reproduce --seeds N` gives for these claims (the same job ids, docs/reproduction.md). Held-out
worlds are named by the protocol only: this script names variants, not files.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import time
from pathlib import Path
from typing import Any

from colornav.reproduce.claimset import evaluate_claims
from colornav.reproduce.plan import load_protocol, resolve_seeds
from colornav.reproduce.study import make_jobs, read_records, run_reproduce_job, variants
from colornav.run import rundir
from colornav.sweep.job import Job

GROUP = "heldout"


def _one(job: Job) -> tuple[str, int, float | None]:
    if rundir.is_complete(job.run_dir):
        return job.scenario_name, job.seed, None
    t0 = time.perf_counter()
    run_reproduce_job(job)
    return job.scenario_name, job.seed, time.perf_counter() - t0


def _fmt(xs: list[float]) -> str:
    return ", ".join(f"{x:.3g}" for x in xs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=8, help="the first N tuning seeds")
    ap.add_argument("--out", type=Path, default=Path("results/heldout"))
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    plan = load_protocol()
    _, seeds = resolve_seeds(str(args.seeds), plan)  # N: tuning seeds only, never confirmation
    specs = [c for c in plan.spec.claims if c.group == GROUP]
    needed = {c.variant for c in specs} | {n for c in specs for n in c.nulls + c.references}
    vs = [v for v in variants(protocol=plan) if v.name in needed]
    jobs = make_jobs(vs, seeds, args.out, quick=False)
    t0 = time.perf_counter()
    with mp.get_context("spawn").Pool(args.workers) as pool:
        for name, seed, dt in pool.imap_unordered(_one, jobs):
            took = "reused" if dt is None else f"{dt:.1f} s"
            print(f"{time.perf_counter() - t0:7.1f} s  {name} seed {seed}: {took}", flush=True)
    records = read_records(jobs)
    for name, rs in sorted(records.items()):
        wall = [float(r["wall_s"]) for r in rs]
        print(f"cost {name}: {sum(wall) / len(wall):.2f} s per seed (job wall, {len(wall)} seeds)")
    claims: list[Any] = evaluate_claims(records, plan)["main"]
    for c in claims:
        if c.info.get("group") != GROUP:
            continue
        print(
            f"{c.id}: {c.value:.3g} [{c.ci_low:.3g}, {c.ci_high:.3g}] {c.direction} "
            f"{c.threshold:g}: {c.verdict}\n    per seed: {_fmt(c.per_seed)}"
        )
        for kind, rows in (("null", c.nulls), ("reference", c.references)):
            for n in rows:
                print(
                    f"    {kind} {n.name}: {n.value:.3g} [{n.ci_low:.3g}, {n.ci_high:.3g}] "
                    f"{n.verdict} ({n.test} p = {n.p:.3g}); per seed: {_fmt(n.per_seed)}"
                )
        for k, v in c.extra.items():  # e.g. the ratio to the control beside D44's metric
            if isinstance(v, list) and v and isinstance(v[0], float):
                print(f"    {k} per seed: {_fmt(v)}")


if __name__ == "__main__":
    main()
