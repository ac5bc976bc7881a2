"""Deterministic random benchmark worlds of a given edge count.

Two families, both seeded (`numpy.random.default_rng(seed)`), so every run measures the same
worlds:

- `constant`: the arena grows with the edge count (about 60 square units per 20-edge polygon, the
  density of the shipped scenarios), as a bigger map with more objects would. A spatial pre-filter
  should make the cost per step flat here.
- `fixed`: a 40 x 30 arena with 20 polygons (fewer, of at least 4 edges, below 84 edges) whose
  outlines get finer (E / 20 edges each): the same space, more edges near every ray. This
  stresses the per-cell work of the grid.

Each world has walls (4 edges) of a repulsive class, polygons of two classes (one attractive) and a
start pose clear of every object.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from colornav.scenario import ClassSpec, RobotSpec, StageSpec

CLASSES = {
    "wall": ClassSpec(hue=0.667, behaviour="repulsive"),
    "rock": ClassSpec(hue=0.05, behaviour="repulsive"),
    "food": ClassSpec(hue=0.333, behaviour="attractive"),
}
ROBOT = RobotSpec()  # the paper's robot: radius 0.5, speed 0.35, 67 rays over 180 deg, range 10
POLY_EDGES = 20  # edges per polygon in the `constant` family
AREA_PER_POLY = 60.0  # square units per polygon in the `constant` family
FIXED_SIZE = (40.0, 30.0)
FIXED_POLYS = 20  # polygons in the `fixed` family (fewer when the edge count is small)


def _star(
    rng: np.random.Generator, cx: float, cy: float, reach: float, n: int
) -> list[list[float]]:
    """A simple star-shaped polygon of `n` vertices around (cx, cy), within `reach` of it."""
    base = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    ang = base + rng.uniform(-0.3, 0.3, n) * (2.0 * math.pi / n)  # stays sorted: simple
    rad = reach * rng.uniform(0.6, 1.0, n)
    return np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)]).tolist()


def _place(
    rng: np.random.Generator, size: tuple[float, float], count: int, reach: float, gap: float
) -> list[tuple[float, float]]:
    """`count` centres at least 2 reach + gap apart and reach + gap from the walls."""
    w, h = size
    out: list[tuple[float, float]] = []
    pts = np.empty((0, 2))
    lo = reach + gap
    tries = 0
    while len(out) < count:
        tries += 1
        if tries > 200 * count + 1000:
            raise RuntimeError(f"cannot place {count} polygons in a {w} x {h} arena")
        c = rng.uniform((lo, lo), (w - lo, h - lo))
        if pts.size and np.min(np.hypot(*(pts - c).T)) < 2.0 * reach + gap:
            continue
        out.append((float(c[0]), float(c[1])))
        pts = np.vstack([pts, c])
    return out


def random_stage(n_edges: int, family: str = "constant", seed: int = 0) -> StageSpec:
    """A stage whose world has exactly `n_edges` edges (walls included)."""
    rng = np.random.default_rng([seed, n_edges, 0 if family == "constant" else 1])
    body = n_edges - 4
    if family == "constant":
        counts = [POLY_EDGES] * (body // POLY_EDGES)
        if body % POLY_EDGES:
            counts.append(body % POLY_EDGES)
        side = math.sqrt(AREA_PER_POLY * len(counts) * 4.0 / 3.0)
        size = (round(side, 3), round(side * 0.75, 3))
        reach = 1.2
    elif family == "fixed":
        n_polys = min(FIXED_POLYS, body // 4)
        counts = [body // n_polys] * n_polys
        for k in range(body % n_polys):
            counts[k] += 1
        size = FIXED_SIZE
        reach = 2.0
    else:
        raise ValueError(f"unknown world family {family!r}")
    if min(counts) < 3:
        raise ValueError(f"{n_edges} edges is too few for the {family} family")
    gap = 2.5 * ROBOT.radius
    centres = _place(rng, size, len(counts) + 1, reach, gap)
    start, centres = centres[0], centres[1:]
    objects: list[dict[str, Any]] = []
    for k, (n, (cx, cy)) in enumerate(zip(counts, centres, strict=True)):
        cls = "food" if k % 5 == 4 else "rock"
        objects.append({"id": f"p{k}", "class": cls, "polygon": _star(rng, cx, cy, reach, n)})
    return StageSpec.model_validate(
        {
            "name": f"{family}-{n_edges}",
            "iterations": 1000,
            "start": {"x": start[0], "y": start[1], "heading": float(rng.uniform(-180, 180))},
            "world": {"size": list(size), "walls": "wall", "objects": objects},
        }
    )
