"""Compiled (numba) kernels of the world's hot path, and the choice between them and NumPy.

The NumPy code in `colornav.world.sensors` and `colornav.world.contact` is the reference: these
kernels evaluate the same per-edge formulas, operation for operation, in the same order, so they
return bit-identical results (tests/world/test_kernels.py checks it). What they do differently is
only how they find the edges:

- `march`: each ray walks the grid cell by cell from the robot outwards (a DDA) and stops at the
  first cell boundary beyond its nearest hit, so a ray tests only the edges near its path up to
  the first thing it sees, however many edges the world has.
- `move`: the swept-disc motion and the contact test over the cells of the path's box, fused in
  one call.

Kernel selection and the jit decorator: `colornav.jit`.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from colornav.jit import ENV_VAR, HAVE_NUMBA, KERNELS, jit_inline, resolve_kernel
from colornav.jit import jit as _jit
from colornav.world.contact import barrier_time

__all__ = [
    "ENV_VAR",
    "HAVE_NUMBA",
    "KERNELS",
    "GridArrays",
    "march",
    "move",
    "resolve_kernel",
    "sense",
]


class GridArrays(NamedTuple):
    """An `EdgeGrid` as the kernels read it (`EdgeGrid.arrays`): one argument instead of six.

    numba hands a NamedTuple of arrays to nopython code as it is; the arrays are the grid's own
    (updated in place, never replaced), so a World prepares this once.
    """

    packed: np.ndarray  # (E, 5) float: ax, ay, ex, ey, |e| per edge
    cell_start: np.ndarray  # (nx * ny + 1,) int64: cell i's edges: cell_edges[start[i]:start[i+1]]
    cell_edges: np.ndarray  # int64: edge indices, cell by cell, ascending within a cell
    geom: np.ndarray  # (3,) float: x0, y0 (the grid's lower-left corner) and the cell size
    shape: np.ndarray  # (2,) int64: nx, ny cells
    active: np.ndarray  # (E,) bool: the edges that count (those of captured objects do not)


@jit_inline
def _cell_range(lo: float, x0: float, cell: float, n: int) -> int:
    """Cell index of coordinate `lo`, clamped to 0..n-1 (as EdgeGrid.query_box does)."""
    c = math.floor((lo - x0) / cell)
    return min(max(c, 0), n - 1)


@jit_inline
def _slab(
    o: float, d: float, inv: float, lo: float, hi: float, t0: float, t1: float
) -> tuple[float, float, bool]:
    """One axis of the slab clip of a ray (origin `o`, direction `d`, `inv` = 1/d or 0) to the
    grid's [lo, hi]: the interval (t0, t1) narrowed, and False when the ray runs parallel to the
    axis outside the slab."""
    if d != 0.0:
        ta = (lo - o) * inv
        tb = (hi - o) * inv
        return max(t0, min(ta, tb)), min(t1, max(ta, tb)), True
    return t0, t1, not (o < lo or o > hi)


@jit_inline
def _cell_exit(o: float, d: float, inv: float, lo: float, ci: int, cell: float) -> float:
    """Distance at which the ray leaves cell `ci` along one axis (inf when parallel to it)."""
    if d > 0.0:
        return (lo + (ci + 1) * cell - o) * inv
    if d < 0.0:
        return (lo + ci * cell - o) * inv
    return math.inf


# The kernels below take scalars, arrays and the grid (GridArrays): what a nopython call is handed
# by the NumPy world and by fastloop's compiled spans.
@_jit
def march(
    ox: float,
    oy: float,
    cos: np.ndarray,
    sin: np.ndarray,
    max_dist: float,
    grid: GridArrays,
    out_dist: np.ndarray,
    out_edge: np.ndarray,
    parallel_tol: float,
    endpoint_tol: float,
    origin_tol: float,
) -> None:
    """First hit of each ray (unit direction cos[i], sin[i]) within max_dist: distance and edge
    index into `out_dist` / `out_edge` (inf / -1 when none). Same formula and tie rule (lowest edge
    index) as `colornav.world.sensors._kernel`; edges with `active[k]` False are skipped.

    The ray visits the cells it crosses in order of distance. Every hit point lies in the cell the
    ray is in at that distance, and each edge is registered in every cell its padded bounding box
    overlaps, so once the nearest hit so far lies before the exit of the current cell no later
    cell can hold a nearer (or equally near, lower-index) hit.
    """
    packed, cell_start, cell_edges, geom, shape, active = grid
    x0, y0, cell = geom[0], geom[1], geom[2]
    nx, ny = shape[0], shape[1]
    gx1 = x0 + nx * cell
    gy1 = y0 + ny * cell
    one_tol = 1.0 + endpoint_tol
    inv_cell = 1.0 / cell
    for i in range(cos.size):
        c = cos[i]
        sn = sin[i]
        best = math.inf
        best_k = -1
        # Traversal arithmetic (which cells, when to stop) never enters a result, so it uses
        # reciprocals instead of divisions; GRID_PAD covers its rounding many times over.
        inv_c = 1.0 / c if c != 0.0 else 0.0
        inv_s = 1.0 / sn if sn != 0.0 else 0.0
        # Clip the ray segment [0, max_dist] to the grid's box (slab method).
        t0, t1, inside_x = _slab(ox, c, inv_c, x0, gx1, 0.0, max_dist)
        t0, t1, inside_y = _slab(oy, sn, inv_s, y0, gy1, t0, t1)
        if inside_x and inside_y and t0 <= t1:
            cx = min(max(math.floor((ox + t0 * c - x0) * inv_cell), 0), nx - 1)
            cy = min(max(math.floor((oy + t0 * sn - y0) * inv_cell), 0), ny - 1)
            sx = 1 if c > 0.0 else -1
            sy = 1 if sn > 0.0 else -1
            # Distances at which the ray leaves the current cell through its x / y side, and
            # their increments per cell (incremental DDA).
            tx = _cell_exit(ox, c, inv_c, x0, cx, cell)
            ty = _cell_exit(oy, sn, inv_s, y0, cy, cell)
            dtx = cell * abs(inv_c) if c != 0.0 else math.inf
            dty = cell * abs(inv_s) if sn != 0.0 else math.inf
            while True:
                idx = cy * nx + cx
                lim = min(best, max_dist)
                for j in range(cell_start[idx], cell_start[idx + 1]):
                    k = cell_edges[j]
                    if not active[k]:
                        continue
                    ex = packed[k, 2]
                    ey = packed[k, 3]
                    denom = c * ey - sn * ex  # d x e
                    ad = abs(denom)
                    if not ad > parallel_tol * packed[k, 4]:
                        continue
                    wx = packed[k, 0] - ox
                    wy = packed[k, 1] - oy
                    num_t = wx * ey - wy * ex
                    num_s = wx * sn - wy * c
                    # Skip the divisions where t = num_t / denom or s = num_s / denom is out of
                    # range by far more than rounding (margins 2x and 1e-12): the exact test below
                    # would reject the edge too, so the result is unchanged.
                    pt = num_t if denom > 0.0 else -num_t
                    ps = num_s if denom > 0.0 else -num_s
                    if pt < -2.0 * origin_tol * ad or pt > lim * ad * (1.0 + 1e-12):
                        continue
                    if ps < -2.0 * endpoint_tol * ad or ps > one_tol * ad * (1.0 + 1e-12):
                        continue
                    t = num_t / denom
                    s = num_s / denom
                    if t >= -origin_tol and t <= max_dist and s >= -endpoint_tol and s <= one_tol:
                        t = max(t, 0.0)
                        if t < best or (t == best and k < best_k):
                            best = t
                            best_k = k
                            lim = min(best, max_dist)
                t_exit = min(tx, ty)
                if best <= t_exit or t_exit >= t1:
                    break
                if tx <= ty:
                    cx += sx
                    tx += dtx
                    if cx < 0 or cx >= nx:
                        break
                else:
                    cy += sy
                    ty += dty
                    if cy < 0 or cy >= ny:
                        break
        out_dist[i] = best
        out_edge[i] = best_k


@_jit
def sense(
    ox: float,
    oy: float,
    ch: float,
    sh: float,
    contact_sensor: int,
    distance: np.ndarray,
    hue: np.ndarray,
    contact: np.ndarray,
    off_cos: np.ndarray,
    off_sin: np.ndarray,
    max_dist: float,
    radius: float,
    sensor_range: float,
    grid: GridArrays,
    edge_hue: np.ndarray,
    tols: np.ndarray,
) -> None:
    """`World.sense` in one call: ray directions by rotating the fixed offsets by the heading
    (cos, sin) = (ch, sh), the march, the normalised distance and the hue of what each ray sees.
    The per-call arguments come first, the world's fixed arrays after (a World passes those as
    one prepared tuple).

    Fills `distance`, `hue` and `contact` (1.0 at `contact_sensor`, none if -1, else 0).
    `edge_hue` has NO_HUE appended, so index -1 (no hit) reads it.
    """
    n = off_cos.size
    cos = np.empty(n)
    sin = np.empty(n)
    for i in range(n):
        cos[i] = ch * off_cos[i] - sh * off_sin[i]
        sin[i] = sh * off_cos[i] + ch * off_sin[i]
    dist = np.empty(n)
    edge = np.empty(n, dtype=np.int64)
    march(ox, oy, cos, sin, max_dist, grid, dist, edge, tols[0], tols[1], tols[2])
    for i in range(n):
        v = (dist[i] - radius) / sensor_range
        distance[i] = min(max(v, 0.0), 1.0)  # np.clip: inf -> 1
        hue[i] = edge_hue[edge[i]]
        contact[i] = 0.0
    if contact_sensor >= 0:
        contact[contact_sensor] = 1.0


@jit_inline
def _closest(px: float, py: float, packed: np.ndarray, k: int) -> tuple[float, float, float]:
    """`colornav.world.contact.closest_points` for edge k: (distance, qx, qy)."""
    ax = packed[k, 0]
    ay = packed[k, 1]
    ex = packed[k, 2]
    ey = packed[k, 3]
    elen = packed[k, 4]
    wx = px - ax
    wy = py - ay
    s = (wx * ex + wy * ey) / (elen * elen)
    s = min(max(s, 0.0), 1.0)
    qx = ax + s * ex
    qy = ay + s * ey
    return math.hypot(px - qx, py - qy), qx, qy


@jit_inline
def _swept(
    px: float, py: float, dx: float, dy: float, r: float, packed: np.ndarray, k: int
) -> float:
    """`colornav.world.contact.swept_disc_hits` for edge k (same operations, same order)."""
    ax = packed[k, 0]
    ay = packed[k, 1]
    ex = packed[k, 2]
    ey = packed[k, 3]
    elen = packed[k, 4]
    ux = ex / elen
    uy = ey / elen
    wx = px - ax
    wy = py - ay
    h0 = ux * wy - uy * wx
    sign = 1.0 if h0 > 0.0 else (-1.0 if h0 < 0.0 else 0.0)
    rate = (ux * dy - uy * dx) * sign
    t_line = max((abs(h0) - r) / -rate, 0.0)
    foot = (ux * wx + uy * wy + t_line * (ux * dx + uy * dy)) / elen
    t_best = t_line if (rate < 0.0 and foot >= 0.0 and foot <= 1.0) else math.inf
    t_end = math.inf
    for end in range(2):
        if end == 0:
            qx = ax - px
            qy = ay - py
        else:
            qx = ax + ex - px
            qy = ay + ey - py
        b = qx * dx + qy * dy
        c = qx * qx + qy * qy - r * r
        disc = b * b - c
        if b > 0.0 and disc >= 0.0:
            t = 0.0 if c <= 0.0 else c / (b + math.sqrt(disc))
            t_end = min(t_end, t)
    return min(t_best, t_end)


# The barrier distance is the NumPy world's own scalar function, compiled (one definition).
_barrier_time = jit_inline(barrier_time)


@_jit
def move(
    x: float,
    y: float,
    dx: float,
    dy: float,
    near: np.ndarray,
    speed: float,
    radius: float,
    contact_tol: float,
    contact_eps: float,
    grid_pad: float,
    grid: GridArrays,
    barrier: np.ndarray,
) -> tuple[float, float, float, int, int, float, float]:
    """The geometric part of `World.step` after the turn, as the NumPy path computes it.

    Candidates: the active edges of the cells overlapping the path's box padded by radius +
    contact_tol, kept when within speed + that pad of the start. The move is speed, or up to
    contact_eps short of the first touch (swept disc), or of the barrier box `barrier` = (w, h)
    when barrier[2] > 0. At the end, the edges within radius + contact_tol touch; the closest
    (lowest index on ties) wins. Returns (moved, x, y, winner edge or -1, touching edges written
    to `near[:count]` as count, winner's closest point qx, qy).
    """
    packed, cell_start, cell_edges, geom, shape, active = grid
    x0, y0, cell = geom[0], geom[1], geom[2]
    nx, ny = shape[0], shape[1]
    pad = radius + contact_tol
    x1 = x + speed * dx
    y1 = y + speed * dy
    bx0 = min(x, x1) - pad - grid_pad
    by0 = min(y, y1) - pad - grid_pad
    bx1 = max(x, x1) + pad + grid_pad
    by1 = max(y, y1) + pad + grid_pad
    gx1 = x0 + nx * cell
    gy1 = y0 + ny * cell
    n_cand = 0
    t_free = math.inf
    if not (bx1 < x0 or by1 < y0 or bx0 > gx1 or by0 > gy1 or packed.shape[0] == 0):
        c0 = _cell_range(bx0, x0, cell, nx)
        c1 = _cell_range(bx1, x0, cell, nx)
        r0 = _cell_range(by0, y0, cell, ny)
        r1 = _cell_range(by1, y0, cell, ny)
        reach = speed + pad
        for row in range(r0, r1 + 1):
            for j in range(cell_start[row * nx + c0], cell_start[row * nx + c1 + 1]):
                k = cell_edges[j]
                if not active[k]:
                    continue
                if _closest(x, y, packed, k)[0] <= reach:
                    near[n_cand] = k  # candidates first; overwritten by the touching ones
                    n_cand += 1
                    t_free = min(t_free, _swept(x, y, dx, dy, radius, packed, k))
    if barrier[2] > 0.0:
        t_free = min(t_free, _barrier_time(x, y, dx, dy, radius, barrier[0], barrier[1]))
    moved = min(speed, t_free - contact_eps)
    if moved < contact_eps:
        moved = 0.0
    x = x + moved * dx
    y = y + moved * dy
    best = math.inf
    best_k = -1
    qx = 0.0
    qy = 0.0
    count = 0
    for j in range(n_cand):
        k = near[j]
        d, px, py = _closest(x, y, packed, k)
        if d < best or (d == best and k < best_k):
            best, best_k, qx, qy = d, k, px, py
        if d <= pad:
            near[count] = k  # count <= j: never overwrites a candidate still to be read
            count += 1
    if count == 0:
        best_k = -1
    return moved, x, y, best_k, count, qx, qy


@jit_inline
def turn_and_move(
    x: float,
    y: float,
    heading: float,
    turn: float,
    max_turn: float,
    near: np.ndarray,
    move_args: tuple[Any, ...],
) -> tuple[float, float, float, float, int, int, float, float]:
    """`World.step` up to its contacts, for compiled loops: the turn clamped to +-max_turn, the
    heading wrapped to (-180, 180] (exact as `arena.wrap_deg` here: |heading + turn| <= 360),
    then `move` (`move_args`: its arguments after `near`). Returns (moved, x, y, heading,
    winner edge or -1, touching edges count, qx, qy)."""
    tc = min(max(turn, -max_turn), max_turn)
    hd = heading + tc
    if hd > 180.0:
        hd -= 360.0
    elif hd <= -180.0:
        hd += 360.0
    hr = math.radians(hd)
    mv, x1, y1, win, count, qx, qy = move(x, y, math.cos(hr), math.sin(hr), near, *move_args)
    return mv, x1, y1, hd, win, count, qx, qy
