"""Why a trained brain circles, loops or misses a target in the targets test: AR/RR activity.

Usage: .venv/bin/python experiments/seek_mechanism.py SEED [--variant main|swapped]
       [--every N] [brain.key=value ...]
Trains one brain exactly as the reproduction's variant does (attraction_probe's protocol), then
runs the variant's targets test with learning off and prints:

- captures and collisions, the share of iterations at full turn (|turn| >= 0.95 max) and the
  mean turn;
- per column: the share of iterations with AR / RR active, and for the AR-active iterations
  what the centre sensor saw (hue of nothing / wall / target; median distance), the median u
  of the PI winner and the median AR weight of the CI winner;
- every N iterations (--every) the pose, turn, active AR and RR columns.
"""

from __future__ import annotations

import argparse
import copy
from collections import defaultdict

import numpy as np

from colornav.brain.wiring import column_centres
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.reproduce.study import variant_spec, variants
from colornav.scenario import parse_override, parse_scenario
from colornav.world import World


def train(spec: dict, seed: int):  # type: ignore[no-untyped-def]
    scs = [parse_scenario(t, "seek:train") for t in spec["train"]]
    brain = make_brain(scs[0], spec["brain"], seed)
    for sc in scs:
        for st in sc.curriculum:
            world = World(st, sc.classes, sc.robot)
            for p in range(st.repeat):
                row = run_pass(brain, world, st.iterations, learn=True)["row"]
                print(
                    f"train {st.name} {p + 1}: collisions {row['collisions']} captures "
                    f"{row['captures']}"
                )
    return brain


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("seed", type=int)
    ap.add_argument("--variant", default="main")
    ap.add_argument("--every", type=int, default=0)
    ap.add_argument("--control", action="store_true", help="test the untrained brain instead")
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    block = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    v = next(x for x in variants("default", block) if x.name == a.variant)
    spec = variant_spec(v, quick=False)
    if a.control:
        brain = make_brain(parse_scenario(spec["train"][0], "seek"), spec["brain"], a.seed)
    else:
        brain = train(spec, a.seed)
    sc = parse_scenario(spec["tests"]["targets"], "seek:targets")
    st = sc.curriculum[0]
    world = World(st, sc.classes, sc.robot)
    b = copy.deepcopy(brain)
    world.reset()
    hues = np.asarray(world.objects.hues, dtype=float)
    beh = np.asarray(world.objects.behaviours)
    rep_h = np.unique(hues[beh < 0])
    att_h = np.unique(hues[beh > 0])
    q = b.params.columns
    centres = column_centres(b.n_sensors, q)
    ar_n = np.zeros(q)
    rr_n = np.zeros(q)
    seen: dict[int, list[tuple[str, float, float, float]]] = defaultdict(list)
    full = 0
    turns = []
    innate = 0
    caps = coll = 0
    for t in range(st.iterations):
        obs = world.sense()
        turn = b.step(obs.distance, obs.hue, obs.contact, innate, learn=False)
        tr = b.last
        assert tr is not None
        turns.append(turn)
        full += abs(tr.learned_turn) >= 0.95 * b.max_turn
        ar_n += tr.ar > 0
        rr_n += tr.rr > 0
        for c in np.flatnonzero(tr.ar > 0):
            h = obs.hue[centres[c]]
            kind = "none" if h < 0 else ("wall" if np.isclose(h, rep_h).any() else "target")
            if kind == "none" and np.isclose(obs.hue[b.column_windows[c]], att_h[:, None]).any():
                kind = "target-in-window"
            ci = tr.ci_winner[c]
            w_ar = b.ar_weights[c, ci] if ci >= 0 else np.nan
            seen[int(c)].append(
                (kind, float(obs.distance[centres[c]]), b.pi_u[c, tr.pi_winner[c]], w_ar)
            )
        s = world.step(turn)
        innate = int(s.behaviour)
        caps += s.captured >= 0
        coll += bool(s.collision)
        if a.every and t % a.every == 0:
            x, y, hd = world.pose
            print(
                f"t {t} pose ({x:.1f},{y:.1f},{hd:.0f}) turn {turn:.1f} AR "
                f"{np.flatnonzero(tr.ar > 0).tolist()} RR {np.flatnonzero(tr.rr > 0).tolist()}"
            )
    n = st.iterations
    print(
        f"test {st.name}: captures {caps} collisions {coll} full-turn share {full / n:.2f} "
        f"mean turn {np.mean(turns):.2f}"
    )
    for c in range(q):
        if ar_n[c] == 0 and rr_n[c] == 0:
            continue
        line = f"  col {c:2d} ({b.column_angles[c]:+.0f}) AR {ar_n[c] / n:.2f} RR {rr_n[c] / n:.2f}"
        if seen[c]:
            kinds = [k for k, *_ in seen[c]]
            share = {k: round(kinds.count(k) / len(kinds), 2) for k in sorted(set(kinds))}
            arr = np.array([r[1:] for r in seen[c]], dtype=float)
            med = np.nanmedian(arr, axis=0)
            line += f" sees {share} dist {med[0]:.2f} u {med[1]:.2f} w_AR {med[2]:.2f}"
        print(line)


if __name__ == "__main__":
    main()
