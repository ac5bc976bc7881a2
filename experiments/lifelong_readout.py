"""What a lifelong-learning brain reads at each distance (issue 16, D46: 'What bounds it').

Usage: python experiments/lifelong_readout.py SCENARIO SEED ITERATIONS [brain.key=value ...]
One brain learns as in `lifelong_probe.py` (the curriculum cycled, learning on). At 30k, 60k,
90k and 150k (those reached, at pass ends) a copy with learning off is shown a uniform view of
the repulsive hue, then of the attractive hue, at distances 0.05-0.8 filling every sensor, and
an object of that hue on the left third at 0.3. Printed: the share of PI prototypes far (mean
> 0.5), mean u, the share of RR / AR weights above 0.9, per distance the mean u of the columns'
PI winners and how many columns fire AR and RR, and the turn for the object on the left; and the
actuator's eq. (14) weights: the share above 0.9 from AR and from RR inputs, and per input how
much they differ across the actuator directions (max - min: 0 = a column that points nowhere).
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lifelong_probe import _passes  # noqa: E402

from colornav.reproduce.protocol import make_brain, run_pass  # noqa: E402
from colornav.scenario import parse_override  # noqa: E402

DISTANCES = (0.05, 0.2, 0.4, 0.6, 0.8)


def readout(brain, hue: float) -> str:
    ns, q = brain.n_sensors, brain.params.columns
    cells = []
    for d in DISTANCES:
        b = copy.deepcopy(brain)
        b.step(np.full(ns, d), np.full(ns, hue), np.zeros(ns), 0, learn=False)
        tr = b.last
        u = b.pi_u[np.arange(q), tr.pi_winner].mean()
        cells.append(
            f"d{d}: u {u:.2f} AR {int((tr.ar > 0).sum()):2d} RR {int((tr.rr > 0).sum()):2d}"
        )
    b = copy.deepcopy(brain)
    dist, seen = np.ones(ns), np.full(ns, -1.0)
    dist[ns // 2 + 5 :], seen[ns // 2 + 5 :] = 0.3, hue  # sensors are ordered right to left
    turn = b.step(dist, seen, np.zeros(ns), 0, learn=False)
    return "  ".join(cells) + f" | object on the left at 0.3: turn {turn:+.1f}"


def main() -> None:
    scenario, seed, total = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    block = {k.removeprefix("brain."): v for k, v in map(parse_override, sys.argv[4:])}
    checks = {30_000, 60_000, 90_000, 150_000}
    brain, collisions = None, 0
    for sc, world, _st, t0, n in _passes(scenario, total):
        if brain is None:
            brain = make_brain(sc, block, seed)
            hues = {c.behaviour: c.hue for c in sc.classes.values()}
        collisions += len(run_pass(brain, world, n, learn=True)["traj"]["collision_iterations"])
        if t0 + n in checks:
            far = (brain.pi_weights.mean(axis=2) > 0.5).mean()
            act, q = brain.actuator_weights, brain.params.columns
            print(
                f"t={t0 + n} far prototypes {far:.2f}, collisions {collisions}, mean u "
                f"{brain.pi_u.mean():.3f}, RR w > 0.9 {np.mean(brain.rr_weights > 0.9):.2f}, "
                f"AR w > 0.9 {np.mean(brain.ar_weights > 0.9):.2f}, actuator w > 0.9 from AR "
                f"{np.mean(act[:, :q] > 0.9):.2f} / from RR {np.mean(act[:, q:] > 0.9):.2f}, "
                f"actuator w spread over directions (max - min per input, mean) AR "
                f"{np.ptp(act[:, :q], axis=0).mean():.2f} / RR "
                f"{np.ptp(act[:, q:], axis=0).mean():.2f}"
            )
            for behaviour in ("repulsive", "attractive"):
                print(f"  {behaviour:10s} {readout(brain, hues[behaviour])}")


if __name__ == "__main__":
    main()
