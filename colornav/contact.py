"""Disc-versus-edge kernels for the robot's motion and contacts: pure NumPy, vectorised over edges.

Edges come as kernel rows `(ax, ay, ex, ey, |e|)` (see `colornav.sensors`): the edge runs from
`a` to `a + e`. The robot is a disc of radius `r` centred at `p`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

CONTACT_EPS = 1e-9
"""A blocked move stops this far (along the path) short of the exact first-touch distance, so the
disc never overlaps an object through rounding of the touching position."""
CONTACT_TOL = 1e-6
"""A disc whose centre lies within `radius + CONTACT_TOL` of an object's boundary touches it.
Well above CONTACT_EPS, so a robot stopped by a blocked move always registers the contact."""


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
    n = ax.size
    t_best = np.full(n, np.inf)
    if n == 0:
        return t_best
    with np.errstate(divide="ignore", invalid="ignore"):
        ux, uy = ex / elen, ey / elen
        wx, wy = px - ax, py - ay
        h0 = uy * -wx + ux * wy  # signed distance of p from the edge line (normal n = (-uy, ux))
        vn = -uy * dx + ux * dy  # rate of change of that distance per unit travel
        side = np.sign(h0)
        approach = side * vn < 0.0
        t_line = np.maximum((np.abs(h0) - radius) / (-side * vn), 0.0)
        foot = (ux * (wx + t_line * dx) + uy * (wy + t_line * dy)) / elen
        ok = approach & (foot >= 0.0) & (foot <= 1.0)
    t_best[ok] = t_line[ok]
    for cx, cy in ((ax, ay), (ax + ex, ay + ey)):
        qx, qy = cx - px, cy - py
        b = qx * dx + qy * dy  # > 0: moving towards the end point
        c = qx * qx + qy * qy - radius * radius  # <= 0: already within reach of it
        disc = b * b - c
        hit = (b > 0.0) & (disc >= 0.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            # c / (b + sqrt(disc)) is the smaller root b - sqrt(disc) without cancellation.
            t_c = np.where(c <= 0.0, 0.0, c / (b + np.sqrt(np.maximum(disc, 0.0))))
        t_c = np.where(hit, t_c, np.inf)
        np.minimum(t_best, t_c, out=t_best)
    return t_best


def closest_points(
    px: float, py: float, seg: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per edge, the distance from `p` to the edge and the closest point `(qx, qy)` on it."""
    ax, ay, ex, ey, elen = seg
    wx, wy = px - ax, py - ay
    s = np.clip((wx * ex + wy * ey) / (elen * elen), 0.0, 1.0)
    qx, qy = ax + s * ex, ay + s * ey
    return np.hypot(px - qx, py - qy), qx, qy
