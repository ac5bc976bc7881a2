"""Shared scenarios and helpers of the runner tests (experiment, CLI, plots)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from tests.helpers import ROOT

# Two stages, several passes, obstacles and targets: every path of the loop (window rows, pass
# ends, stage changes, captures, collisions) is exercised in ~5000 iterations.
MULTI = """\
name: multi
seed: 5
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: box
    iterations: 1300
    repeat: 2
    start: {x: 3, y: 3, heading: 0}
    world:
      size: [14, 9]
      walls: wall
      objects:
        - {id: block, class: wall, rect: {min: [6, 1], max: [7, 5]}}
        - {id: t1, class: food, circle: {center: [10, 6], radius: 0.6}}
        - {id: t2, class: food, circle: {center: [3, 7], radius: 0.6}}
  - name: open
    iterations: 1700
    start: {x: 2, y: 2, heading: 45}
    world:
      size: [10, 10]
      walls: wall
      objects:
        - {id: t3, class: food, circle: {center: [7, 7], radius: 0.6}}
"""

# A straight run at a wall, worked out by hand. The robot starts at x = 2 heading +x; nothing is
# within sensor range (0.2) of its rim until the end, so the untrained brain does not turn. The
# wall at x = 30 is touched when the centre reaches x = 30 - radius = 29.5: 27.5 / 0.35 = 78.57, so
# 78 full steps (to x = 29.3) and the 79th step (iteration index 78) stops at the wall: the first
# contact, a collision. The centre visits x in [2.35, 29.5) at y = 5: cells 2..29 of width
# 2 * radius = 1, i.e. 28 cells.
CORRIDOR = """\
name: corridor
robot: {radius: 0.5, speed: 0.35, sensors: {range: 0.2}}
classes:
  wall: {hue: 0.6, behaviour: repulsive}
curriculum:
  - name: straight
    iterations: 79
    start: {x: 2, y: 5, heading: 0}
    world: {size: [30, 10], walls: wall}
"""
CORRIDOR_FIRST_CONTACT = 78  # iteration index of the first contact
CORRIDOR_CELLS = 28


def write(tmp: Path, name: str, text: str) -> Path:
    p = tmp / f"{name}.yaml"
    p.write_text(text)
    return p


def env() -> dict[str, str]:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    return e


def colornav_cmd(*args: str | Path) -> list[str]:
    return [sys.executable, "-m", "colornav", *map(str, args)]


def run_cli(*args: str | Path, check: bool = True) -> subprocess.CompletedProcess[str]:
    """`python -m colornav ARGS` in a real subprocess."""
    proc = subprocess.run(
        colornav_cmd(*args), capture_output=True, text=True, env=env(), cwd=ROOT, timeout=120
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"colornav {args} exited {proc.returncode}: {proc.stderr}")
    return proc


def files_of(run_dir: Path, skip: tuple[str, ...] = ("meta.json", "command.txt")) -> set[str]:
    return {
        str(p.relative_to(run_dir))
        for p in run_dir.rglob("*")
        if p.is_file() and p.name not in skip and "plots" not in p.parts
    }


def assert_same_run(a: Path, b: Path) -> None:
    """Same files with the same bytes, apart from meta.json (timestamps) and command.txt."""
    fa, fb = files_of(a), files_of(b)
    assert fa == fb, f"different files: {sorted(fa ^ fb)}"
    for name in sorted(fa):
        assert (a / name).read_bytes() == (b / name).read_bytes(), f"{name} differs"
