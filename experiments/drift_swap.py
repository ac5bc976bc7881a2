"""Which learned weights carry the late relapse? Swap weight groups, early and late brain.

Usage: .venv/bin/python experiments/drift_swap.py [--seeds 6] [--first-seed 0]
           [--extra 24000] [brain.key=value ...]
Per seed: trains a brain through the reproduction's training (experiments/stability_probe.py's
first cycle up to the targets stage, ~30k iterations: brain A), then keeps learning for
`--extra` iterations cycling the transfer worlds and the corridor stages (brain B). Then it tests,
with learning off, brains made of A with one group of B's weights put in: PI (prototypes, u, e;
eqs. 1-3, 9-10), CI + AR/RR (prototypes, acceptance, association weights; eqs. 4-5, 11-13),
the actuator (eq. 6, 14); and B with one group of A's. Test worlds: hexagon-ring-final,
cluttered-room, pillar-forest; prints collisions per 1000 over all three, per seed and median.
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from stability_probe import ROOT  # noqa: E402

from colornav.brain import Brain  # noqa: E402
from colornav.reproduce.protocol import make_brain, run_pass  # noqa: E402
from colornav.scenario import load_scenario, parse_override  # noqa: E402
from colornav.world import World  # noqa: E402

TRAIN = [
    ("corridors", "hexagon-ring", 1),
    ("corridors", "wide-ring", 2),
    ("corridors", "narrow-ring", 2),
    ("corridors", "blocks", 1),
    ("corridors", "hexagon-ring-final", 2),
    ("targets", "targets", 2),
]
MORE = [
    ("transfer", "cluttered-room", 1),
    ("transfer", "pillar-forest", 1),
    ("corridors", "hexagon-ring-final", 1),
    ("corridors", "narrow-ring", 1),
    ("corridors", "blocks", 1),
]
TESTS = [
    ("corridors", "hexagon-ring-final"),
    ("transfer", "cluttered-room"),
    ("transfer", "pillar-forest"),
]
GROUPS = {
    "PI": ("pi_w", "pi_u", "pi_e"),
    "u": ("pi_u",),
    "CI+RR": ("ci_w", "ci_m", "ar_w", "rr_w"),
    "act": ("act_w",),
}


def _world(scs: dict, name: str, stage: str) -> tuple[World, int]:
    sc = scs[name]
    st = next(s for s in sc.curriculum if s.name == stage)
    return World(st, sc.classes, sc.robot), st.iterations


def _train(b: Brain, scs: dict, order: list, budget: int | None = None) -> int:
    done = 0
    while True:
        for name, stage, n in order:
            w, its = _world(scs, name, stage)
            for _ in range(n):
                run_pass(b, w, its, True)
                done += its
                if budget is not None and done >= budget:
                    return done
        if budget is None:
            return done


def _test(b: Brain, scs: dict) -> float:
    its = coll = 0
    for name, stage in TESTS:
        w, n = _world(scs, name, stage)
        row = run_pass(copy.deepcopy(b), w, n, False)["row"]
        its += n
        coll += int(row["collisions"])
    return 1000.0 * coll / its


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--extra", type=int, default=24000)
    ap.add_argument("sets", nargs="*")
    a = ap.parse_intermixed_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    scs = {n: load_scenario(ROOT / f"{n}.yaml") for n in ("corridors", "targets", "transfer")}
    rows: dict[str, list[float]] = {}
    for seed in range(a.first_seed, a.first_seed + a.seeds):
        b = make_brain(scs["corridors"], brain, seed)
        _train(b, scs, TRAIN)
        sa = b.state_dict()
        _train(b, scs, MORE, a.extra)
        sb = b.state_dict()
        res = {"A": _test(b_from(b, sa), scs), "B": _test(b_from(b, sb), scs)}
        for g, keys in GROUPS.items():
            res[f"A+B.{g}"] = _test(b_from(b, {**sa, **{k: sb[k] for k in keys}}), scs)
            res[f"B+A.{g}"] = _test(b_from(b, {**sb, **{k: sa[k] for k in keys}}), scs)
        for k, v in res.items():
            rows.setdefault(k, []).append(v)
        print(f"seed {seed}: " + "  ".join(f"{k} {v:.1f}" for k, v in res.items()), flush=True)
    print(f"# {brain} extra {a.extra}: median collisions / 1000 over the test worlds")
    for k, v in rows.items():
        print(f"  {k:10s} {np.median(v):6.2f}   per seed {np.round(v, 1).tolist()}")


def b_from(template: Brain, state: dict) -> Brain:
    b = copy.deepcopy(template)
    b.load_state_dict({k: np.array(v, copy=True) for k, v in state.items()})
    return b


if __name__ == "__main__":
    main()
