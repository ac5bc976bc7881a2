"""Does a trained brain ever see a missed target, and does AR fire when it does?

Usage: .venv/bin/python experiments/target_sight.py TARGET_ID SEEDS [--variant main|swapped]
       [brain.key=value ...]     (SEEDS: comma-separated, e.g. 7,8,11)
Trains each seed as the reproduction's variant does, runs the variant's targets test with
learning off and prints, while TARGET_ID is alive: the closest approach, the iterations in which
a ray ends on it (any sensor; at a column's centre sensor), and those in which the AR neuron of
such a column is active.
"""

from __future__ import annotations

import argparse
import copy

import numpy as np
from shapely.geometry import Point

from colornav.brain.wiring import column_centres
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.reproduce.study import variant_spec, variants
from colornav.scenario import parse_override, parse_scenario
from colornav.world import World


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("target")
    ap.add_argument("seeds")
    ap.add_argument("--variant", default="main")
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    block = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    v = next(x for x in variants("default", block) if x.name == a.variant)
    spec = variant_spec(v, quick=False)
    for seed in (int(s) for s in a.seeds.split(",")):
        scs = [parse_scenario(t, "sight:train") for t in spec["train"]]
        b = make_brain(scs[0], spec["brain"], seed)
        for sc in scs:
            for st in sc.curriculum:
                w = World(st, sc.classes, sc.robot)
                for _ in range(st.repeat):
                    run_pass(b, w, st.iterations, True)
        sc = parse_scenario(spec["tests"]["targets"], "sight:targets")
        st = sc.curriculum[0]
        world = World(st, sc.classes, sc.robot)
        world.reset()
        brain = copy.deepcopy(b)
        k = list(world.objects.ids).index(a.target)
        geom = world.objects.geoms[k]
        offsets = np.radians(
            np.linspace(-sc.robot.sensors.fov / 2, sc.robot.sensors.fov / 2, sc.robot.sensors.count)
        )
        reach = sc.robot.sensors.range
        closest, seen, at_centre, attracted = np.inf, 0, 0, 0
        innate = 0
        for _ in range(st.iterations):
            obs = world.sense()
            turn = brain.step(obs.distance, obs.hue, obs.contact, innate, learn=False)
            tr = brain.last
            assert tr is not None
            x, y, h = world.pose
            if world.alive[k]:
                closest = min(closest, geom.distance(Point(x, y)))
                ang = np.radians(h) + offsets
                dist = obs.distance * reach + world.radius
                hits = [
                    obs.hue[i] >= 0
                    and geom.distance(
                        Point(x + dist[i] * np.cos(ang[i]), y + dist[i] * np.sin(ang[i]))
                    )
                    < 1e-3
                    for i in range(obs.hue.size)
                ]
                on = np.asarray(hits)
                if on.any():
                    seen += 1
                    cen = on[column_centres(brain.n_sensors, brain.params.columns)]
                    at_centre += bool(cen.any())
                    attracted += bool((tr.ar[cen] > 0).any())
            innate = int(world.step(turn).behaviour)
        state = "missed" if world.alive[k] else "captured"
        print(
            f"seed {seed}: {a.target} {state}; closest {closest:.1f}; seen {seen}, at a centre "
            f"{at_centre}, AR there {attracted}"
        )


if __name__ == "__main__":
    main()
