"""Does avoidance survive continued online learning? Collisions and weight drift per pass.

Usage: .venv/bin/python experiments/stability_probe.py [--seeds 5] [--first-seed 0]
           [--order SCENARIO:STAGE:N,...] [--cycles 2] [--quiet] [brain.key=value ...]
Trains one brain per seed through `--order` (stages of scenarios/*.yaml, learning on all the
time), `--cycles` times over, and prints per pass (3000 or 2000 iterations): collisions per
1000, and what may drift (docs/baselines.md: the paper brain's collisions rise again after
~10k iterations of continued learning):
  u_mid   share of PI neurons whose prototype sees walls 2-5 units away (mean distance in
          [0.2, 0.5]) with u > phi_rr - 1 (RR fires for them once w_RR is near 1, eq. 5);
  u_far   the same share for prototypes beyond 5 units (mean distance > 0.5);
  both    share of iterations with RR active in columns on both sides of the centre;
  zero    share of the pass's collisions whose learned turn (eq. 7) was within 1 degree of 0
          in the iteration before (the robot ran straight into the wall);
  tied    RR columns whose actuator weights (eq. 14) reach >= 0.5 on both a left-turn and a
          right-turn neuron (taught both ways: their turns cancel in eq. 7);
  rr_w    share of RR weights (eq. 13) above 0.9.
At the end: medians over seeds of collisions per 1000 for each block of `--block` iterations.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from colornav.reproduce.protocol import make_brain
from colornav.scenario import load_scenario, parse_override
from colornav.world import World

ROOT = Path(__file__).resolve().parents[1] / "scenarios"
ORDER = (
    "corridors:hexagon-ring:1,corridors:wide-ring:2,corridors:narrow-ring:2,corridors:blocks:1,"
    "corridors:hexagon-ring-final:2,targets:targets:2,transfer:cluttered-room:1,"
    "transfer:pillar-forest:1,corridors:hexagon-ring-final:1"
)


def run(seed: int, order: list[tuple[str, str, int]], cycles: int, brain: dict, quiet: bool):
    scs = {name: load_scenario(ROOT / f"{name}.yaml") for name, _, _ in order}
    b = make_brain(scs[order[0][0]], brain, seed)
    p = b.params
    q, half = p.columns, p.columns // 2
    left_n = b.directions > 0
    right_n = b.directions < 0
    counts: list[tuple[int, int]] = []  # (iterations, collisions) per pass
    if not quiet:
        print(f"# seed {seed} {brain}")
        print("cycle stage                 coll/1000  u_mid  u_far  both   zero  tied  rr_w")
    for c in range(cycles):
        for name, stage, n in order:
            sc = scs[name]
            st = next(s for s in sc.curriculum if s.name == stage)
            w = World(st, sc.classes, sc.robot)
            for _ in range(n):
                w.reset()
                innate, coll, zero, both, prev_lt = 0, 0, 0, 0, 0.0
                for _t in range(st.iterations):
                    o = w.sense()
                    turn = b.step(o.distance, o.hue, o.contact, innate, learn=True)
                    tr = b.last
                    assert tr is not None
                    act_rr = tr.rr > 0.0
                    both += bool(act_rr[:half].any() and act_rr[half + 1 :].any())
                    s = w.step(turn)
                    innate = int(s.behaviour)
                    if s.collision:
                        coll += 1
                        zero += abs(prev_lt) < 1.0
                    prev_lt = tr.learned_turn
                counts.append((st.iterations, coll))
                if quiet:
                    continue
                d = b.pi_weights.mean(axis=2)
                fire = b.pi_u > p.phi_rr - 1.0
                mid = (d >= 0.2) & (d <= 0.5)
                far = d > 0.5
                rr_act = b.actuator_weights[:, q:]
                tied = int(
                    np.sum(
                        (rr_act[left_n].max(axis=0) >= 0.5) & (rr_act[right_n].max(axis=0) >= 0.5)
                    )
                )
                print(
                    f"{c:5d} {stage:20s} {1000 * coll / st.iterations:9.2f}  "
                    f"{fire[mid].mean() if mid.any() else np.nan:5.2f}  "
                    f"{fire[far].mean() if far.any() else np.nan:5.2f}  "
                    f"{both / st.iterations:5.2f}  {zero / max(coll, 1):5.2f}  {tied:4d}  "
                    f"{(b.rr_weights > 0.9).mean():5.2f}"
                )
    return counts


def blocks(counts: list[tuple[int, int]], size: int) -> list[float]:
    """Collisions per 1000 in consecutive blocks of `size` iterations (passes are not split)."""
    out, it, co = [], 0, 0
    for n, c in counts:
        it += n
        co += c
        if it >= size:
            out.append(1000.0 * co / it)
            it, co = 0, 0
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--order", default=ORDER)
    ap.add_argument("--cycles", type=int, default=2)
    ap.add_argument("--block", type=int, default=6000)
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("sets", nargs="*")
    a = ap.parse_intermixed_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    order = [(x, y, int(z)) for x, y, z in (item.split(":") for item in a.order.split(","))]
    per_seed = []
    for seed in range(a.first_seed, a.first_seed + a.seeds):
        bl = blocks(run(seed, order, a.cycles, brain, a.quiet), a.block)
        per_seed.append(bl)
        print(f"seed {seed:3d} blocks of {a.block}: {np.round(bl, 1).tolist()}", flush=True)
    n = min(len(x) for x in per_seed)
    med = np.median(np.array([x[:n] for x in per_seed]), axis=0)
    print(f"# {brain} median per block of {a.block}: {np.round(med, 2).tolist()}")


if __name__ == "__main__":
    main()
