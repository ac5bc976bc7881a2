"""Why spatial discrimination fails: AR/PI/CI state of a trained brain at the spatial start pose.

Usage: .venv/bin/python experiments/spatial_mechanism.py [SEED] [brain.key=value ...]
Trains one brain (wide ring 2 passes, then targets 2 passes), then for the near-left and
near-right stages of scenarios/spatial.yaml prints, for every column whose window sees a hue:
the window's distances and hues, the PI winner's u, the CI winner and its AR weight, and the
AR output; then runs the stage (learning off) and prints what was captured when.
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np

from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import load_scenario, parse_override
from colornav.world import World

ROOT = Path(__file__).resolve().parents[1] / "scenarios"


def main() -> None:
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 0
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, sys.argv[2:])}
    sc = load_scenario(ROOT / "corridors.yaml")
    tg = load_scenario(ROOT / "targets.yaml")
    sp = load_scenario(ROOT / "spatial.yaml")
    b = make_brain(sc, brain, seed)
    for s, st, n in ((sc, sc.curriculum[0], 2), (tg, tg.curriculum[0], 2)):
        w = World(st, s.classes, s.robot)
        for p in range(n):
            r = run_pass(b, w, st.iterations, True)["row"]
            print(st.name, p + 1, "collisions", r["collisions"], "captures", r["captures"])
    for st in sp.curriculum[:2]:
        w = World(st, sp.classes, sp.robot)
        bb = copy.deepcopy(b)
        o = w.sense()
        turn = bb.step(o.distance, o.hue, o.contact, 0, learn=False)
        tr = bb.last
        assert tr is not None
        print(st.name, "first turn", round(turn, 2))
        for c in np.flatnonzero((o.hue[b.column_windows] >= 0).any(axis=1)):
            win, ci = tr.pi_winner[c], tr.ci_winner[c]
            w_ar = b.ar_weights[c, ci] if ci >= 0 else float("nan")
            print(
                f"  column {c} ({b.column_angles[c]:.0f} deg) distance "
                f"{np.round(o.distance[b.column_windows[c]], 2).tolist()} hue "
                f"{np.round(o.hue[b.column_windows[c]], 2).tolist()} u {b.pi_u[c, win]:.2f} "
                f"CI winner {ci} w_AR {w_ar:.2f} AR {tr.ar[c]:.2f}"
            )
        res = run_pass(copy.deepcopy(b), w, st.iterations, False)
        print("  captured", res["row"]["capture_order"], "at", res["traj"]["capture_iterations"])


if __name__ == "__main__":
    main()
