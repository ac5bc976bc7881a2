"""Where eq. (10) puts u: per corridor pass, the u gained at contacts by near and far prototypes.

Usage: .venv/bin/python experiments/u_growth.py SEED [--order STAGE:N,...] [brain.key=value ...]
Trains one brain through `--order` (stages of scenarios/corridors.yaml, learning on) and, per
pass, prints the collisions, the u gained at contact iterations by PI neurons whose prototype's
mean distance is below 0.2 ('near'), in [0.2, 0.5] ('mid': walls 2-5 units away) and above 0.5
('far'), the mean degree of activity e at the moment of learning (the e(n) of eq. 10) of the
near and mid neurons that gained, and the share of mid neurons with u > 0.5 at the end.
Finding 8 of shared/model-findings.md asks whether many contacts
drive u of far patterns towards 1 (the late relapses).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from colornav.reproduce.protocol import make_brain
from colornav.scenario import load_scenario, parse_override
from colornav.world import World

SC = Path(__file__).resolve().parents[1] / "scenarios" / "corridors.yaml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("seed", type=int)
    ap.add_argument(
        "--order",
        default="hexagon-ring:1,wide-ring:3,narrow-ring:3,blocks:2,hexagon-ring-final:2",
    )
    ap.add_argument("sets", nargs="*")
    a = ap.parse_intermixed_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    sc = load_scenario(SC)
    stages = {st.name: st for st in sc.curriculum}
    b = make_brain(sc, brain, a.seed)
    print(f"# seed {a.seed} {brain}")
    print("pass                      coll  du_near  du_mid  du_far  e_near  e_mid  mid u>0.5")
    for item in a.order.split(","):
        name, n = item.split(":")
        st = stages[name]
        w = World(st, sc.classes, sc.robot)
        for p in range(int(n)):
            w.reset()
            innate, coll = 0, 0
            gain = {"near": 0.0, "mid": 0.0, "far": 0.0}
            e_at: dict[str, list[float]] = {"near": [], "mid": [], "far": []}
            for _ in range(st.iterations):
                o = w.sense()
                if innate != 0:
                    u0, e0 = b.pi_u, b.pi_e
                    mean_d = b.pi_weights.mean(axis=2)
                b.step(o.distance, o.hue, o.contact, innate, learn=True)
                if innate != 0:
                    du = b.pi_u - u0
                    moved = du > 0
                    bands = (
                        ("near", mean_d < 0.2),
                        ("mid", (mean_d >= 0.2) & (mean_d <= 0.5)),
                        ("far", mean_d > 0.5),
                    )
                    for key, mask in bands:
                        gain[key] += float(du[mask].sum())
                        e_at[key].extend(e0[mask & moved].tolist())
                s = w.step(b.last.turn if b.last is not None else 0.0)
                innate = int(s.behaviour)
                coll += bool(s.collision)
            d_end = b.pi_weights.mean(axis=2)
            mid = (d_end >= 0.2) & (d_end <= 0.5)
            share = float((b.pi_u[mid] > 0.5).mean()) if mid.any() else float("nan")
            en = np.mean(e_at["near"]) if e_at["near"] else float("nan")
            em = np.mean(e_at["mid"]) if e_at["mid"] else float("nan")
            print(
                f"{name + ' ' + str(p + 1):24s} {coll:5d}  {gain['near']:7.2f}  "
                f"{gain['mid']:6.2f}  {gain['far']:6.2f}  {en:6.2f}  {em:5.2f}  {share:.3f}"
            )


if __name__ == "__main__":
    main()
