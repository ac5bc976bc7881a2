"""Why a trained robot still hits walls: the state behind each collision of the final corridor pass.

Usage: .venv/bin/python experiments/avoidance_mechanism.py SEED [--order STAGE:N,...]
           [--final hexagon-ring] [--show 3] [brain.key=value ...]
Trains one brain through `--order` (stages of scenarios/corridors.yaml, learning on), then runs
one pass of `--final` with learning on and, for the first `--show` collisions, prints the learned
turn (eq. 7) against the executed one, five distances (right, right-front, ahead, left-front,
left) and the RR outputs of every fourth column, for the 8 iterations before the collision. At
the end: per column the u of the prototype nearest the contact pattern (u of what that column
sees at contact distance) and the actuator neuron each RR column is mapped to (eq. 14; 0 turns
right, r-1 left). Used for the mechanism of D23 in docs/model.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import load_scenario, parse_override
from colornav.world import World

SC = Path(__file__).resolve().parents[1] / "scenarios" / "corridors.yaml"
COLS = [0, 4, 8, 10, 12, 14, 16, 20, 24]
SENSORS = [0, 16, 33, 50, 66]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("seed", type=int)
    ap.add_argument("--order", default="hexagon-ring:1,wide-ring:2,narrow-ring:2,blocks:1")
    ap.add_argument("--final", default="hexagon-ring")
    ap.add_argument("--show", type=int, default=3)
    ap.add_argument("sets", nargs="*")
    a = ap.parse_intermixed_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    sc = load_scenario(SC)
    stages = {st.name: st for st in sc.curriculum}
    b = make_brain(sc, brain, a.seed)
    for item in a.order.split(","):
        name, n = item.split(":")
        w = World(stages[name], sc.classes, sc.robot)
        for _ in range(int(n)):
            run_pass(b, w, stages[name].iterations, True)
    st = stages[a.final]
    w = World(st, sc.classes, sc.robot)
    w.reset()
    np.set_printoptions(precision=2, suppress=True, linewidth=200)
    innate, hist, shown, total = 0, [], 0, 0
    for t in range(st.iterations):
        o = w.sense()
        turn = b.step(o.distance, o.hue, o.contact, innate, learn=True)
        tr = b.last
        assert tr is not None
        hist.append((t, tr.learned_turn, turn, o.distance[SENSORS].copy(), tr.rr[COLS].copy()))
        s = w.step(turn)
        innate = int(s.behaviour)
        total += bool(s.collision)
        if s.collision and shown < a.show:
            shown += 1
            print(f"collision at iteration {t}, pose {np.round(w.pose, 2)}")
            for it, lt, tu, d, rr in hist[-8:]:
                print(f"  {it:5d} learned {lt:6.1f} turn {tu:6.1f} dist {d} RR(cols {COLS}) {rr}")
    print(f"{total} collisions in {st.iterations} iterations of {a.final}")
    proto = b.pi_weights.mean(axis=2)
    near_u = b.pi_u[np.arange(proto.shape[0]), np.argmin(proto, axis=1)]
    print("u of each column's nearest prototype:", near_u)
    rr_act = b.actuator_weights[:, b.params.columns :]
    print("RR column -> actuator neuron (argmax):", np.argmax(rr_act, axis=0))
    print("                        its weight:", rr_act.max(axis=0))


if __name__ == "__main__":
    main()
