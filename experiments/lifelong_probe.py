"""Lifelong learning probe: one brain walks a scenario's curriculum again and again, learning on.

Usage: python experiments/lifelong_probe.py SCENARIO [--seeds 0:4] [--iterations 300000]
           [--tenth 30000] [--jobs 2] [--random] [brain.key=value ...]
Per seed: collisions and captures per 1000 iterations in each tenth of the run (passes of every
stage in curriculum order, cycled; a pass cut short at the end). `--random` runs the uniform
random-turn walk in the same passes instead of the brain. Prints medians over seeds per tenth
and a JSON line per seed (for tables).
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import load_scenario, parse_override
from colornav.world import World


def _passes(scenario_path: str, total: int):
    sc = load_scenario(scenario_path)
    worlds = [(World(st, sc.classes, sc.robot), st) for st in sc.curriculum]
    t = 0
    while t < total:
        for world, st in worlds:
            for _ in range(st.repeat):
                n = min(st.iterations, total - t)
                if n <= 0:
                    return
                yield sc, world, st, t, n
                t += n


def _random_pass(world: World, n: int, rng: np.random.Generator) -> tuple[list[int], list[int]]:
    world.reset()
    coll, capt = [], []
    for t in range(n):
        step = world.step(float(rng.uniform(-world.max_turn, world.max_turn)))
        if step.collision:
            coll.append(t)
        if step.captured >= 0:
            capt.append(t)
    return coll, capt


def one_seed(args: tuple[str, int, int, int, dict[str, Any], bool]) -> dict[str, Any]:
    scenario_path, seed, total, tenth, brain_block, random = args
    n_bins = -(-total // tenth)
    coll = np.zeros(n_bins)
    capt = np.zeros(n_bins)
    brain = None
    rng = np.random.default_rng(seed)
    for sc, world, _st, t0, n in _passes(scenario_path, total):
        if random:
            c, k = _random_pass(world, n, rng)
        else:
            if brain is None:
                brain = make_brain(sc, brain_block, seed)
            res = run_pass(brain, world, n, learn=True)
            c = res["traj"]["collision_iterations"].tolist()
            k = res["traj"]["capture_iterations"].tolist()
        for x in c:
            coll[(t0 + x) // tenth] += 1
        for x in k:
            capt[(t0 + x) // tenth] += 1
    per = 1000.0 / tenth
    return {"seed": seed, "collisions": (coll * per).tolist(), "captures": (capt * per).tolist()}


def parse_seeds(text: str) -> list[int]:
    if ":" in text:
        a, b = text.split(":")
        return list(range(int(a), int(b)))
    return list(range(int(text)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--seeds", default="0:4")
    ap.add_argument("--iterations", type=int, default=300_000)
    ap.add_argument("--tenth", type=int, default=30_000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--random", action="store_true")
    ap.add_argument("--label", default="")
    ap.add_argument("--json", type=Path, help="append one JSON record of the whole run here")
    ap.add_argument("overrides", nargs="*")
    a = ap.parse_intermixed_args()
    # read as `--set` reads them (the project's safe YAML loader)
    sets = map(parse_override, a.overrides)
    block: dict[str, Any] = {k.removeprefix("brain."): v for k, v in sets}
    seeds = parse_seeds(a.seeds)
    jobs = [(a.scenario, s, a.iterations, a.tenth, block, a.random) for s in seeds]
    if a.jobs > 1:
        with ProcessPoolExecutor(a.jobs) as ex:
            rows = list(ex.map(one_seed, jobs))
    else:
        rows = [one_seed(j) for j in jobs]
    coll = np.median([r["collisions"] for r in rows], axis=0)
    capt = np.median([r["captures"] for r in rows], axis=0)
    label = a.label or ("random" if a.random else " ".join(a.overrides) or "default")
    print(
        f"{label} | coll "
        + " ".join(f"{x:.1f}" for x in coll)
        + " | capt "
        + " ".join(f"{x:.2f}" for x in capt)
    )
    if a.json:
        rec = {
            "label": label,
            "scenario": a.scenario,
            "seeds": seeds,
            "overrides": block,
            "iterations": a.iterations,
            "tenth": a.tenth,
            "random": a.random,
            "rows": rows,
        }
        with a.json.open("a") as f:
            f.write(json.dumps(rec) + "\n")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
