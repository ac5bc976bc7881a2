"""Attraction probe: the reproduction's protocol for claims 2-6a, with diagnostics of AR.

Usage: .venv/bin/python experiments/attraction_probe.py [--seeds 8] [--variant main]
       [brain.key=value ...]
Variants (as colornav.reproduce.study.variants builds them, same scenario texts and repeats):
main, no-proximity, no-colour, swapped. Each seed trains the brain exactly as
colornav.reproduce.protocol.run_protocol does, then tests it and its control with learning off.
Printed per seed and as median [95% bootstrap interval] (share for spatial stages):

- the claim metrics of colornav.reproduce.claims.seed_metrics (transfer ratio, captures,
  discrimination, contacts before seeking, spatial first captures);
- `ar_on_repulsive`: share of transfer-test iterations in which an AR neuron is active in a
  column whose centre sensor sees a repulsive hue (attraction to walls), and the median u of
  the PI winner in those columns;
- `targets_last_capture`: iteration of the last capture in the targets test (3000 = never all);
- `targets_ar_share`: share of targets-test iterations with any AR neuron active;
- `targets_coverage` (cells visited / free cells) and `targets_missed` (targets not captured;
  their ids are printed per seed) in the targets test.
`--jobs N` processes (default 1: the machine has 2 cores shared with others).
"""

from __future__ import annotations

import argparse
import copy
import json
import math
from multiprocessing import Pool
from typing import Any

import numpy as np

from colornav.brain.wiring import column_centres
from colornav.reproduce.claims import bootstrap, seed_metrics
from colornav.reproduce.protocol import make_brain, nearest_target, run_pass
from colornav.reproduce.study import variant_spec, variants
from colornav.scenario import apply_overrides, dump_scenario_yaml, parse_override, parse_scenario
from colornav.world import World


def targets_of(stage: Any, scenario: Any) -> dict[str, Any]:
    """The stage's target count and nearest target, as the protocol's test entries hold them."""
    world = World(stage, scenario.classes, scenario.robot)
    return {"targets": int(world.objects.attractive.sum()), "nearest": nearest_target(world)}


def job(args: tuple[dict[str, Any], int]) -> dict[str, Any]:
    spec, seed = args
    train = [parse_scenario(t, "probe:train") for t in spec["train"]]
    tests = {r: parse_scenario(t, f"probe:{r}") for r, t in spec["tests"].items()}
    brain = make_brain(train[0], spec["brain"], seed)
    control = copy.deepcopy(brain)
    passes = []
    for sc in train:
        for st in sc.curriculum:
            world = World(st, sc.classes, sc.robot)
            for p in range(1, st.repeat + 1):
                res = run_pass(brain, world, st.iterations, learn=True)
                passes.append({"scenario": sc.name, "stage": st.name, "pass": p, **res["row"]})
    out_tests: dict[str, Any] = {}
    extra: dict[str, float] = {}
    for role, sc in tests.items():
        entries = []
        for st in sc.curriculum:
            entry: dict[str, Any] = {"stage": st.name, **targets_of(st, sc)}
            for who, b in (("trained", brain), ("control", control)):
                world = World(st, sc.classes, sc.robot)
                res = run_pass(copy.deepcopy(b), world, st.iterations, learn=False)
                entry[who] = res["row"]
                if who == "trained" and role == "targets":
                    row = res["row"]
                    extra["targets_coverage"] = row["cells_visited"] / max(row["free_cells"], 1)
                    ids = [world.objects.ids[k] for k in np.flatnonzero(world.objects.attractive)]
                    missed = [i for i in ids if i not in row["capture_order"]]
                    extra["targets_missed"] = float(len(missed))
                    print(f"seed {seed} targets missed {missed}", flush=True)
                    caps = res["traj"]["capture_iterations"]
                    extra["targets_last_capture"] = (
                        float(caps[-1]) if caps.size == entry["targets"] else float(st.iterations)
                    )
            if role in ("transfer", "targets"):
                d = _diag(copy.deepcopy(brain), World(st, sc.classes, sc.robot), st.iterations)
                for k, v in d.items():
                    extra.setdefault(f"{role}_{k}", [])
                    extra[f"{role}_{k}"].append(v)  # type: ignore[attr-defined]
            entries.append(entry)
        out_tests[role] = entries
    m = seed_metrics({"train": passes, "tests": out_tests})
    for k, v in extra.items():
        m[k] = float(np.nanmean(v)) if isinstance(v, list) else v
    m["seed"] = seed
    return m


def _diag(brain: Any, world: World, iterations: int) -> dict[str, float]:
    world.reset()
    beh = np.asarray(world.objects.behaviours)
    hues = np.asarray(world.objects.hues, dtype=float)
    rep_hues = np.unique(hues[beh < 0])
    centres = column_centres(brain.n_sensors, brain.params.columns)
    on_rep = any_ar = 0
    us: list[float] = []
    innate = 0
    for _ in range(iterations):
        obs = world.sense()
        turn = brain.step(obs.distance, obs.hue, obs.contact, innate, learn=False)
        tr = brain.last
        ch = obs.hue[centres]
        rep = np.isin(np.round(ch, 6), np.round(rep_hues, 6))
        hit = (tr.ar > 0) & rep
        if hit.any():
            on_rep += 1
            cols = np.flatnonzero(hit)
            us.extend(brain.pi_u[cols, tr.pi_winner[cols]].tolist())
        any_ar += bool((tr.ar > 0).any())
        innate = int(world.step(turn).behaviour)
    return {
        "ar_on_repulsive": on_rep / iterations,
        "u_ar_on_repulsive": float(np.median(us)) if us else math.nan,
        "ar_share": any_ar / iterations,
    }


def flip_hues(spec: dict[str, Any]) -> dict[str, Any]:
    """The spec with every class hue h of every scenario text replaced by 1 - h."""

    def flip(text: str) -> str:
        sc = parse_scenario(text, "probe:flip")
        over = {f"classes.{n}.hue": round(1.0 - c.hue, 6) for n, c in sc.classes.items()}
        return dump_scenario_yaml(apply_overrides(sc, over))

    return {
        **spec,
        "train": [flip(t) for t in spec["train"]],
        "tests": {r: flip(t) for r, t in spec["tests"].items()},
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--variant", default="main")
    ap.add_argument("--json", default="", help="write per-seed metrics to this file")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (1: no pool)")
    ap.add_argument(
        "--flip-hues",
        action="store_true",
        help="every class hue h becomes 1 - h in training and tests (is a hue special?)",
    )
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    v = next(x for x in variants("default", brain) if x.name == a.variant)
    spec = variant_spec(v, quick=False)
    if a.flip_hues:
        spec = flip_hues(spec)
    seeds = range(a.first_seed, a.first_seed + a.seeds)
    if a.jobs > 1:
        with Pool(a.jobs) as pool:
            ms = pool.map(job, [(spec, s) for s in seeds])
    else:
        ms = [job((spec, s)) for s in seeds]
    print(f"# {a.variant} brain {brain} seeds {list(seeds)}")
    keys = [k for k, x in ms[0].items() if isinstance(x, float) and k != "seed"]
    for k in keys:
        vals = np.array([m.get(k, math.nan) for m in ms], dtype=float)
        fin = vals[np.isfinite(vals)]
        med, lo, hi = bootstrap(vals) if fin.size == vals.size else (np.median(vals), 0, 0)
        print(f"{k:38s} {med:8.3f} [{lo:.3g}, {hi:.3g}]  {np.round(vals, 2).tolist()}")
    if "spatial" in ms[0]:
        for k in ms[0]["spatial"]:
            if k.startswith("trained:") or k.startswith("control:"):
                vals = np.array([m["spatial"][k] for m in ms])
                print(f"spatial {k:30s} share {vals.mean():.2f}  {vals.astype(int).tolist()}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(ms, f, default=str)


if __name__ == "__main__":
    main()
