"""Corridor-curriculum probe with a free stage order: claims 1a/1b/1c per seed for brain settings.

Usage:
  .venv/bin/python experiments/curriculum_probe.py [--seeds 8] [--first-seed 0]
      [--file corridors.yaml] [--order wide-ring:2,narrow-ring:2,blocks:1,hexagon-ring:1]
      [brain.key=value ...]

`--order` lists stage names of the scenario file with their passes; a stage may appear twice
(e.g. a curriculum that ends with a pass of its first world), which the scenario file itself
cannot express without a second stage name. Prints the median collisions per 1000 iterations of
every pass, the untrained control's rate (learning off) in the first world, and for 1a (last /
first), 1b (last pass per 1000) and 1c (coverage last / first) the median over seeds with a 95%
percentile bootstrap interval (colornav.reproduce.claims.bootstrap), and the per-seed last-pass
values.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from colornav.reproduce.claims import bootstrap
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import load_scenario, parse_override
from colornav.world import World

SC = Path(__file__).resolve().parents[1] / "scenarios"


def job(args: tuple[dict, int, str, list[tuple[str, int]]]) -> dict:
    brain, seed, file, order = args
    sc = load_scenario(SC / file)
    stages = {st.name: st for st in sc.curriculum}
    b = make_brain(sc, brain, seed)
    first = stages[order[0][0]]
    ctrl = make_brain(sc, brain, seed)
    r0 = run_pass(ctrl, World(first, sc.classes, sc.robot), first.iterations, False)["row"]
    coll, cov = [], []
    for name, n in order:
        st = stages[name]
        w = World(st, sc.classes, sc.robot)
        for _ in range(n):
            r = run_pass(b, w, st.iterations, True)["row"]
            coll.append(1000 * r["collisions"] / r["iterations"])
            cov.append(r["cells_visited"] / r["free_cells"])
    return {"coll": coll, "cov": cov, "control": 1000 * r0["collisions"] / r0["iterations"]}


def _ci(v: list[float]) -> str:
    med, lo, hi = bootstrap(np.asarray(v, dtype=np.float64))
    return f"{med:.3g} [{lo:.3g}, {hi:.3g}]"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--first-seed", type=int, default=0, help="seeds first .. first + seeds - 1")
    ap.add_argument("--file", default="corridors.yaml")
    ap.add_argument("--order", default="wide-ring:2,narrow-ring:2,blocks:1,hexagon-ring:1")
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    order = [(s.split(":")[0], int(s.split(":")[1])) for s in a.order.split(",")]
    with Pool(2) as pool:
        seeds = range(a.first_seed, a.first_seed + a.seeds)
        res = pool.map(job, [(brain, s, a.file, order) for s in seeds])
    coll = np.array([r["coll"] for r in res])
    cov = np.array([r["cov"] for r in res])
    first, last = coll[:, 0], coll[:, -1]
    ratio = np.where(first > 0, last / np.maximum(first, 1e-12), np.where(last == 0, 0.0, np.inf))
    print(f"# {brain} order {a.order} seeds {a.first_seed}..{a.first_seed + a.seeds - 1}")
    print(f"  per pass median {np.round(np.median(coll, 0), 2).tolist()}")
    print(f"  control (untrained, learning off) first world: {_ci([r['control'] for r in res])}")
    print(f"  1a last/first {_ci(ratio.tolist())}")
    print(f"  1b last pass  {_ci(last.tolist())}  per seed {np.round(last, 1).tolist()}")
    print(f"  1c coverage   {_ci((cov[:, -1] / cov[:, 0]).tolist())}")
    print(f"  first pass per seed {np.round(first, 1).tolist()}")


if __name__ == "__main__":
    main()
