"""The whole reproduction protocol for a seed range: claims 1a, 1b, 1c, 2 (avoidance) and the
attraction metrics, per seed and as medians with 95% bootstrap intervals.

Usage: .venv/bin/python experiments/protocol_seeds.py [--seeds 10] [--first-seed 0]
           [--repeat STAGE=N ...] [--jobs 1] [--split 10] [brain.key=value ...]
Same jobs as experiments/probe.py (colornav.reproduce.protocol.run_protocol, metrics of
colornav.reproduce.claims.seed_metrics); without --repeat it uses the reproduction's repeats
(colornav.reproduce.study.Variant), so its numbers are those `colornav reproduce` computes.
"""

from __future__ import annotations

import argparse
import sys
from multiprocessing import Pool
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from probe import job, spec  # noqa: E402

from colornav.reproduce.claims import bootstrap  # noqa: E402
from colornav.reproduce.study import Variant  # noqa: E402
from colornav.scenario import parse_override  # noqa: E402

KEYS = (
    "last_over_first",
    "last_pass_collisions_per_1000",
    "coverage_ratio",
    "transfer_ratio",
    "capture_ratio",
    "discrimination_ratio",
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--repeat", action="append", default=[], help="STAGE=N")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (CPU is shared)")
    ap.add_argument("--split", type=int, default=0, help="also print medians per N seeds")
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    repeats = {k: int(v) for k, v in (s.split("=") for s in a.repeat)} or dict(
        Variant("main", "", {}).repeats
    )
    sp = spec(brain, False, repeats)
    seeds = range(a.first_seed, a.first_seed + a.seeds)
    if a.jobs > 1:
        with Pool(a.jobs) as pool:
            ms = pool.map(job, [(sp, s) for s in seeds])
    else:
        ms = [job((sp, s)) for s in seeds]
    for m in ms:
        f = m["first_pass_coverage"]
        m["coverage_ratio"] = m["last_pass_coverage"] / f if f else 0.0
    print(f"# brain {brain} seeds {seeds.start}..{seeds.stop - 1} repeats {repeats}")
    for k in KEYS:
        v = np.array([m[k] for m in ms], dtype=np.float64)
        med, lo, hi = bootstrap(v)
        print(f"  {k:32s} {med:7.3f} [{lo:.3f}, {hi:.3f}]  per seed {np.round(v, 2).tolist()}")
        if a.split:
            parts = [np.median(v[i : i + a.split]) for i in range(0, v.size, a.split)]
            print(f"  {'':32s} per {a.split} seeds: {np.round(parts, 3).tolist()}")
    for k in ms[0].get("spatial", {}):
        if not k.startswith("kind"):
            sh = np.array([m["spatial"][k] for m in ms], dtype=np.float64)
            step = a.split or sh.size
            parts = [sh[i : i + step].mean() for i in range(0, sh.size, step)]
            print(f"  spatial {k:28s} share {sh.mean():.2f} {np.round(parts, 2).tolist()}")


if __name__ == "__main__":
    main()
