"""The projected wall time of the 40-seed `colornav reproduce` from a smaller run's job CPU times.

    python benchmarks/reproduce_projection.py OUT [--seeds 40] [--workers 2]

OUT is a `colornav reproduce --out OUT` folder (any seeds). Each job's record.json holds its own
CPU seconds (`cpu_s`, robust to the load of a shared machine). Per variant the mean CPU of a job
is taken as the cost of each of its jobs at `--seeds` seeds (the lifelong variant: its protocol's
seed cap); the jobs are then dealt, in the engine's start order (`colornav.sweep.engine.priorities`:
long jobs first, then seed-major), to the first free of `--workers` workers. The makespan is the
projection of the jobs' wall: CPU / workers plus the imbalance of the last jobs. Add the fixed
costs (cluster start, worker imports and numba cache loads, the report), measured by
`make bench-reproduce` as the run's wall minus the same deal of its own jobs' wall times.

Prints a table (per variant: jobs, mean and total CPU) and the projection; only timing fields of
the records are read.
"""

from __future__ import annotations

import argparse
import heapq
import json
import statistics
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from colornav.reproduce.study import RECORD, spec_cost, variant_spec, variants  # noqa: E402
from colornav.sweep.engine import priorities  # noqa: E402
from colornav.sweep.job import RUNS, Job  # noqa: E402


def job_times(out: Path) -> dict[str, list[tuple[int, float, float]]]:
    """{variant: [(seed, cpu_s, wall_s)]} of the finished jobs under OUT/runs/."""
    times: dict[str, list[tuple[int, float, float]]] = {}
    for path in sorted((out / RUNS).glob(f"*/{RECORD}")):
        rec = json.loads(path.read_text(encoding="utf-8"))
        times.setdefault(rec["variant"], []).append(
            (int(rec["seed"]), float(rec["cpu_s"]), float(rec["wall_s"]))
        )
    return times


def makespan(jobs: list[tuple[str, int, float]], workers: int) -> float:
    """(variant, seed, seconds) dealt in the engine's start order to the first free worker."""
    costs = {v.name: spec_cost(variant_spec(v, quick=False)) for v in variants()}
    stub = [Job(f"{name}-{seed}", name, name, "", "", seed, (), ".") for name, seed, _ in jobs]
    rank = priorities(stub, [float(costs.get(name, 0)) for name, _, _ in jobs])
    order = sorted(range(len(jobs)), key=lambda k: -rank[k])  # stable: ties in job order
    free = [0.0] * workers
    heapq.heapify(free)
    end = 0.0
    for k in order:
        t = heapq.heappop(free) + jobs[k][2]
        end = max(end, t)
        heapq.heappush(free, t)
    return end


def project(out: Path, seeds: int = 40, workers: int = 2) -> dict[str, Any]:
    """Per-variant CPU of the run in OUT and the projected makespan at `seeds` seeds."""
    times = job_times(out)
    caps = {v.name: (v.lifelong or {}).get("seeds") for v in variants()}
    per: dict[str, Any] = {}
    projected: list[tuple[str, int, float]] = []
    measured: list[tuple[str, int, float]] = []
    for name, rows in times.items():
        cpu = [c for _, c, _ in rows]
        n = min(seeds, caps.get(name) or seeds)
        mean = statistics.fmean(cpu)
        per[name] = {"jobs": len(rows), "cpu_mean_s": mean, "cpu_s": sum(cpu), "jobs_40": n}
        projected += [(name, s, mean) for s in range(n)]
        measured += [(name, s, w) for s, _, w in rows]
    total = sum(c for _, _, c in projected)
    return {
        "variants": per,
        "seeds": seeds,
        "workers": workers,
        "measured_cpu_s": sum(v["cpu_s"] for v in per.values()),
        "measured_jobs_makespan_s": makespan(measured, workers),
        "projected_cpu_s": total,
        "projected_makespan_s": makespan(projected, workers),
        "projected_balanced_s": total / workers,
    }


def table(p: dict[str, Any]) -> str:
    head = f"{'variant':<24}{'jobs':>5}{'cpu/job s':>11}{'cpu s':>9}"
    rows = [f"{head}{'jobs@40':>9}{'cpu@40 s':>10}"]
    for name, v in sorted(p["variants"].items(), key=lambda kv: -kv[1]["cpu_mean_s"]):
        rows.append(
            f"{name:<24}{v['jobs']:>5}{v['cpu_mean_s']:>11.2f}{v['cpu_s']:>9.1f}"
            f"{v['jobs_40']:>9}{v['cpu_mean_s'] * v['jobs_40']:>10.1f}"
        )
    rows.append(
        f"projected {p['seeds']} seeds: {p['projected_cpu_s']:.0f} s CPU; on {p['workers']} "
        f"workers {p['projected_makespan_s']:.0f} s (balanced {p['projected_balanced_s']:.0f} s)"
        " + fixed costs"
    )
    return "\n".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    print(table(project(args.out, args.seeds, args.workers)))


if __name__ == "__main__":
    main()
