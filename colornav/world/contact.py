"""Disc-versus-edge kernels for the robot's motion and contacts: pure NumPy, vectorised over edges.

Edges come as kernel rows `(ax, ay, ex, ey, |e|)` (see `colornav.world.sensors`): the edge runs from
`a` to `a + e`. The robot is a disc of radius `r` centred at `p`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def barrier_time(
    x: float, y: float, dx: float, dy: float, radius: float, w: float, h: float
) -> float:
    """How far the disc at (x, y) moves along unit direction (dx, dy) before it touches the box
    (0, 0)-(w, h) from inside (0 when already there): the invisible barrier of an arena without
    walls. Scalar code that numba compiles as it is: `kernels.move` calls this same function."""
    t = math.inf
    if dx > 0.0:
        t = min(t, (w - radius - x) / dx)
    elif dx < 0.0:
        t = min(t, (x - radius) / -dx)
    if dy > 0.0:
        t = min(t, (h - radius - y) / dy)
    elif dy < 0.0:
        t = min(t, (y - radius) / -dy)
    return max(t, 0.0)


def swept_disc_hits(
    px: float, py: float, dx: float, dy: float, radius: float, seg: FloatArray
) -> FloatArray:
    """Per edge, the travel `t >= 0` along unit direction `d` at which the disc first touches it.

    Exact ray-versus-capsule: the centre path against the two lines offset by `radius` from the edge
    (where the foot falls inside the edge) and the circles of `radius` around both end points.
    `inf` where the path never touches the edge. A disc already touching or (by rounding)
    overlapping an edge gets 0 when moving towards it and no hit when moving away, so it can always
    leave a contact but never push into one.
    """
    ax, ay, ex, ey, elen = seg
    if ax.size == 0:
        return np.full(0, np.inf)
    r = radius
    with np.errstate(divide="ignore", invalid="ignore"):
        ux, uy = ex / elen, ey / elen
        wx, wy = px - ax, py - ay
        h0 = ux * wy - uy * wx  # signed distance of p from the edge line, normal (-uy, ux)
        rate = (ux * dy - uy * dx) * np.sign(h0)  # < 0: approaching the line (h0 = 0: never)
        t_line = np.maximum((np.abs(h0) - r) / -rate, 0.0)
        foot = (ux * wx + uy * wy + t_line * (ux * dx + uy * dy)) / elen  # edge parameter there
        t_best = np.where((rate < 0.0) & (foot >= 0.0) & (foot <= 1.0), t_line, np.inf)
        # Both end points at once: q = end point - p, rows (a, a + e).
        qx = np.stack([ax - px, ax + ex - px])
        qy = np.stack([ay - py, ay + ey - py])
        b = qx * dx + qy * dy  # > 0: moving towards the end point
        c = qx * qx + qy * qy - r * r  # <= 0: already within reach of it
        disc = b * b - c
        # c / (b + sqrt(disc)) is the smaller root b - sqrt(disc) without cancellation.
        t_end = np.where(c <= 0.0, 0.0, c / (b + np.sqrt(disc)))
        t_end = np.where((b > 0.0) & (disc >= 0.0), t_end, np.inf)
    hits: FloatArray = np.minimum(t_best, t_end.min(axis=0))
    return hits


def closest_points(
    px: float, py: float, seg: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per edge, the distance from `p` to the edge and the closest point `(qx, qy)` on it."""
    ax, ay, ex, ey, elen = seg
    wx, wy = px - ax, py - ay
    s = np.clip((wx * ex + wy * ey) / (elen * elen), 0.0, 1.0)
    qx, qy = ax + s * ex, ay + s * ey
    return np.hypot(px - qx, py - qy), qx, qy
