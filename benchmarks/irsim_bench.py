"""IR-SIM's steps per second on a world equivalent to a colornav benchmark world.

Run by benchmarks/bench.py, in its own process and possibly with another interpreter (the one
that has `ir-sim` installed: `pip install 'colornav[bench]'` or a separate venv named by
$COLORNAV_IRSIM_PYTHON). It reads a JSON world description from argv[1] and imports nothing from
colornav. A pass is `steps` env.step calls from env.reset() (the reset not timed), the same turns
every pass, as bench.py times colornav's passes from World.reset().

- `irsim_bench.py WORLD.json`: one untimed pass (warm-up), one timed pass; prints one JSON line
  {"version", "steps", "cpu_s", "wall_s", "beams"}.
- `irsim_bench.py WORLD.json --serve`: the warm-up pass, then one line {"version", "steps",
  "beams", "ready": true}; then one timed pass per line "run" read from stdin, each answered by a
  line {"cpu_s", "wall_s"}, until EOF. bench.py interleaves these passes with colornav's, so
  both sides are timed in the same minutes of a shared machine.

The equivalent world: the same arena and polygons, one disc robot of the same radius with
differential-drive kinematics, a 2-D lidar of the same beam count, field of view and reach
(range + radius from the centre), the arena walls as a closed line, collision mode "stop",
no rendering. Each step sends
(speed / step_time, turn / step_time) with a random turn, as colornav's robot moves.
"""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
import time
from typing import Any

import numpy as np


def world_yaml(desc: dict) -> str:
    w, h = desc["size"]
    dt = 0.1
    lines = [
        "world:",
        f"  width: {w}",
        f"  height: {h}",
        f"  step_time: {dt}",
        f"  sample_time: {dt}",
        "  collision_mode: 'stop'",
        "  control_mode: 'auto'",
        "robot:",
        "  - kinematics: {name: 'diff'}",
        f"    shape: {{name: 'circle', radius: {desc['radius']}}}",
        f"    state: [{desc['start'][0]}, {desc['start'][1]}, {math.radians(desc['start'][2])}]",
        "    vel_max: [100, 100]",
        "    sensors:",
        "      - name: 'lidar2d'",
        "        range_min: 0",
        f"        range_max: {desc['reach']}",
        f"        angle_range: {math.radians(desc['fov'])}",
        f"        number: {desc['beams']}",
        "        noise: False",
        "obstacle:",
    ]
    # The arena walls: colornav's `walls` object, 4 edges the lidar sees.
    ring = f"[[0, 0], [{w}, 0], [{w}, {h}], [0, {h}], [0, 0]]"
    lines.append(f"  - shape: {{name: 'linestring', vertices: {ring}}}")
    lines.append("    state: [0, 0, 0]")
    for poly in desc["polygons"]:
        pts = ", ".join(f"[{x:.6f}, {y:.6f}]" for x, y in poly)
        lines.append(f"  - shape: {{name: 'polygon', vertices: [{pts}]}}")
        lines.append("    state: [0, 0, 0]")
    return "\n".join(lines) + "\n"


def timed_pass(env: Any, actions: list[np.ndarray]) -> tuple[float, float]:
    """(CPU, wall) seconds of one pass of `actions` from the reset start."""
    env.reset()
    c0, w0 = time.process_time(), time.perf_counter()
    for a in actions:
        env.step(a)
    return time.process_time() - c0, time.perf_counter() - w0


def main() -> None:
    desc = json.loads(open(sys.argv[1], encoding="utf-8").read())
    serve = "--serve" in sys.argv[2:]
    steps = int(desc.get("steps", 2000))
    import irsim

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "world.yaml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(world_yaml(desc))
        env = irsim.make(path, display=False, headless=True, log_level="ERROR")
    rng = np.random.default_rng(0)
    dt = 0.1
    speed = desc["speed"] / dt
    turns = np.radians(rng.uniform(-desc["max_turn"], desc["max_turn"], steps)) / dt
    actions = [np.array([[speed], [w]]) for w in turns]
    timed_pass(env, actions)  # warm-up: imports, caches, first-call costs
    head = {"version": irsim.__version__, "steps": steps}
    head["beams"] = len(env.get_lidar_scan()["ranges"])
    if not serve:
        cpu, wall = timed_pass(env, actions)
        print(json.dumps({**head, "cpu_s": cpu, "wall_s": wall}))
        return
    print(json.dumps({**head, "ready": True}), flush=True)
    for line in sys.stdin:
        if line.strip() != "run":
            break
        cpu, wall = timed_pass(env, actions)
        print(json.dumps({"cpu_s": cpu, "wall_s": wall}), flush=True)


if __name__ == "__main__":
    main()
