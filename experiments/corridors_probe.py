"""Corridor-only probe: collisions per 1000 iterations per pass of the reproduction's corridor
curriculum (wide 2, narrow 2, blocks 1, hexagon 1 passes), median over seeds, for brain settings.

Usage: .venv/bin/python experiments/corridors_probe.py [--seeds 6] [brain.key=value ...]
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import load_scenario, parse_override
from colornav.world import World

SC = Path(__file__).resolve().parents[1] / "scenarios" / "corridors.yaml"
REPEATS = (2, 2, 1, 1)


def job(args: tuple[dict, int]) -> tuple[list[float], list[float]]:
    brain, seed = args
    sc = load_scenario(SC)
    b = make_brain(sc, brain, seed)
    coll, cov = [], []
    for st, n in zip(sc.curriculum, REPEATS, strict=True):
        w = World(st, sc.classes, sc.robot)
        for _ in range(n):
            r = run_pass(b, w, st.iterations, True)["row"]
            coll.append(1000 * r["collisions"] / r["iterations"])
            cov.append(r["cells_visited"] / r["free_cells"])
    return coll, cov


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    with Pool(2) as pool:
        res = pool.map(job, [(brain, s) for s in range(a.seeds)])
    coll = np.array([r[0] for r in res])
    cov = np.array([r[1] for r in res])
    print(f"# {brain}: collisions/1000 per pass, median {np.round(np.median(coll, 0), 2).tolist()}")
    print(f"   last pass per seed {np.round(coll[:, -1], 1).tolist()}")
    print(f"   coverage median {np.round(np.median(cov, 0), 2).tolist()}")


if __name__ == "__main__":
    main()
