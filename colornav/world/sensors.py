"""Ray casting for the distance / hue sensors: NumPy (and the compiled march), no shapely.

The robot's sensor ray `i` looks at relative angle `-fov/2 + i * fov/(count-1)` (index 0 = right).
`cast_rays` is the plain kernel (every ray against every edge, an `(R, E)` matrix); `EdgeGrid`
first gathers the edges of the grid cells the sweep can reach and runs the same kernel on those
only (kernel "numpy"), or marches each ray through the cells until its first hit
(`colornav.world.kernels.march`, kernel "numba", the default). All evaluate the same formula edge by
edge, so they return bit-identical results.

Edges are rows `(x1, y1, x2, y2)` of a float64 `(E, 4)` array.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from colornav.jit import jit_inline
from colornav.world import kernels
from colornav.world.kernels import resolve_kernel

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


# Numerical tolerances of the ray/segment kernel. A ray is `o + t d` (|d| = 1, t >= 0), an edge is
# `a + s e` (0 <= s <= 1); the kernel solves t = (w x e)/(d x e), s = (w x d)/(d x e), w = a - o.
PARALLEL_TOL = 1e-12
"""A ray whose |d x e| <= PARALLEL_TOL * |e| (sine of the angle to the edge below 1e-12) is taken as
parallel to it and misses it: t and s would be ratios of rounding noise. A ray running exactly along
an edge of a closed outline still hits the neighbouring edges at the shared vertex."""
ENDPOINT_TOL = 1e-9
"""Edge parameter slack: s in [-ENDPOINT_TOL, 1 + ENDPOINT_TOL] counts as a hit, so a ray through a
shared vertex hits at least one of the two edges instead of slipping through the crack that rounding
can open between them (s = 1 + 1e-16 on one edge, -1e-16 on the other)."""
ORIGIN_TOL = 1e-9
"""Distance slack behind the origin: a hit at -ORIGIN_TOL <= t < 0 is reported at distance 0, so an
origin lying on an edge (rounding may put it just behind) sees that edge, not what lies beyond."""
GRID_PAD = 1e-6
"""Absolute padding (world units) of every grid bounding box, edges and queries alike: the grid may
only ever add candidates, never lose an edge the plain kernel would hit (rounding of hit points,
ENDPOINT_TOL overhang)."""


def sensor_offsets(count: int, fov_deg: float) -> FloatArray:
    """Relative angles (radians) of the `count` rays, index 0 rightmost, evenly over `fov_deg`."""
    if count < 1:
        raise ValueError(f"sensor count must be >= 1, got {count}")
    if count == 1:
        return np.zeros(1)
    return np.radians(np.linspace(-fov_deg / 2.0, fov_deg / 2.0, count))


def nearest_sensor(rel_angle_rad: float, count: int, fov_deg: float) -> int:
    """Index of the sensor whose direction is closest to `rel_angle_rad` (relative to heading).

    The angle is wrapped to (-pi, pi]; directions outside the field of view (e.g. behind the robot)
    map to the end sensor on their side: 0 on the right (negative angles), `count - 1` on the left.
    """
    if count <= 1:
        return 0
    a = math.remainder(rel_angle_rad, 2.0 * math.pi)  # in [-pi, pi]
    if a == -math.pi:
        a = math.pi
    step = math.radians(fov_deg) / (count - 1)
    i = math.floor((a + math.radians(fov_deg) / 2.0) / step + 0.5)
    return min(max(i, 0), count - 1)


def ieee_remainder(x: float, y: float) -> float:
    """`math.remainder(x, y)` for finite x and y != 0, by CPython's own algorithm (m_remainder:
    exact, the half-way case to the even multiple), in operations numba compiles (it has neither
    math.remainder nor math.fmod; fmod is exact, so np.fmod's bits are C's): the same bits
    (tests/world/test_settle.py)."""
    absx, absy = abs(x), abs(y)
    m = float(np.fmod(absx, absy))
    c = absy - m
    if m < c:
        r = m
    elif m > c:
        r = -c
    else:
        r = m - 2.0 * float(np.fmod(0.5 * (absx - m), absy))
    return math.copysign(1.0, x) * r


_remainder_jit = jit_inline(ieee_remainder)


@jit_inline
def nearest_sensor_jit(rel_angle_rad: float, count: int, fov_deg: float) -> int:
    """`nearest_sensor` for the compiled contact step (`arena.settle_jit`): the same formula,
    with `ieee_remainder` for math.remainder (finite angles only, as every contact's is)."""
    if count <= 1:
        return 0
    a = _remainder_jit(rel_angle_rad, 2.0 * math.pi)
    if a == -math.pi:
        a = math.pi
    step = math.radians(fov_deg) / (count - 1)
    i = math.floor((a + math.radians(fov_deg) / 2.0) / step + 0.5)
    return min(max(i, 0), count - 1)


class _Workspace:
    """Flat float/bool buffers reused as `(R, C)` views, so a sweep allocates no large temporaries
    (glibc hands blocks over 128 KB back to the OS; re-faulting them costs more than the math)."""

    def __init__(self) -> None:
        self._f = np.empty((4, 0))
        self._b = np.empty((2, 0), dtype=bool)

    def views(self, rows: int, cols: int) -> tuple[list[FloatArray], list[NDArray[np.bool_]]]:
        n = rows * cols
        if self._f.shape[1] < n:
            cap = max(n, 2 * self._f.shape[1])
            self._f = np.empty((4, cap))
            self._b = np.empty((2, cap), dtype=bool)
        f = [self._f[k, :n].reshape(rows, cols) for k in range(4)]
        b = [self._b[k, :n].reshape(rows, cols) for k in range(2)]
        return f, b


def _kernel(
    ox: float,
    oy: float,
    cos: FloatArray,
    sin: FloatArray,
    seg: FloatArray,
    max_dist: float,
    ws: _Workspace,
) -> tuple[FloatArray, IntArray]:
    """First hit of each ray among the edges of `seg` (rows ax, ay, ex, ey, |e|; shape (5, C)).

    Returns the distance (inf: none within max_dist) and the column in `seg` (-1: none). Ties go to
    the lowest column.
    """
    n_rays, n_edges = cos.size, seg.shape[1]
    if n_edges == 0:
        return np.full(n_rays, np.inf), np.full(n_rays, -1, dtype=np.int64)
    ax, ay, ex, ey, elen = seg
    (denom, s, t, tmp), (ok, m) = ws.views(n_rays, n_edges)
    wx = ax - ox
    wy = ay - oy
    num_t = wx * ey - wy * ex  # w x e, one per edge
    c = cos[:, None]
    sn = sin[:, None]
    np.multiply(c, ey, out=denom)  # d x e
    np.multiply(sn, ex, out=tmp)
    np.subtract(denom, tmp, out=denom)
    np.multiply(wx, sn, out=s)  # w x d
    np.multiply(wy, c, out=tmp)
    np.subtract(s, tmp, out=s)
    np.abs(denom, out=tmp)
    np.greater(tmp, PARALLEL_TOL * elen, out=ok)
    with np.errstate(divide="ignore", invalid="ignore"):
        np.divide(num_t, denom, out=t)
        np.divide(s, denom, out=s)
    np.greater_equal(t, -ORIGIN_TOL, out=m)
    ok &= m
    np.less_equal(t, max_dist, out=m)
    ok &= m
    np.greater_equal(s, -ENDPOINT_TOL, out=m)
    ok &= m
    np.less_equal(s, 1.0 + ENDPOINT_TOL, out=m)
    ok &= m
    np.maximum(t, 0.0, out=t)
    np.logical_not(ok, out=m)
    np.copyto(t, np.inf, where=m)
    col = t.argmin(axis=1)
    dist = t[np.arange(n_rays), col]
    col[~np.isfinite(dist)] = -1
    return dist, col.astype(np.int64, copy=False)


def _pack(edges: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Validated `(E, 4)` edges and their kernel rows `(5, E)`: ax, ay, ex, ey, |e|."""
    e = np.ascontiguousarray(edges, dtype=np.float64)
    if e.size == 0:
        e = e.reshape(0, 4)
    if e.ndim != 2 or e.shape[1] != 4:
        raise ValueError(f"edges must have shape (E, 4), got {e.shape}")
    ex = e[:, 2] - e[:, 0]
    ey = e[:, 3] - e[:, 1]
    seg = np.stack([e[:, 0], e[:, 1], ex, ey, np.hypot(ex, ey)])
    return e, seg


def cast_rays(
    origin: ArrayLike, angles: ArrayLike, edges: ArrayLike, max_dist: float
) -> tuple[FloatArray, IntArray]:
    """Distance from `origin` to the first edge along each absolute angle (radians).

    Returns `(dist, edge_index)`: `inf` / `-1` where no edge lies within `max_dist`. This is the
    plain `(R, E)` kernel; `EdgeGrid.cast` gives the same result faster on large worlds.
    """
    o = np.asarray(origin, dtype=np.float64)
    a = np.atleast_1d(np.asarray(angles, dtype=np.float64))
    _, seg = _pack(edges)
    return _kernel(float(o[0]), float(o[1]), np.cos(a), np.sin(a), seg, max_dist, _Workspace())


class EdgeGrid:
    """Uniform-grid pre-filter over a fixed set of edges.

    Each edge is registered in every cell its (padded) bounding box overlaps; a query gathers the
    edges of the cells overlapping a box, deduplicated and in ascending edge order. With kernel
    "numpy", `cast` queries the bounding box of the sweep's ray segments, so it feeds the kernel
    every edge a ray can hit within `max_dist`; with "numba" each ray visits its cells in order
    and stops past its first hit. Either way it returns exactly what `cast_rays` returns on all
    edges. `kernel=None` reads $COLORNAV_KERNEL (`colornav.jit.resolve_kernel`).
    """

    def __init__(self, edges: ArrayLike, cell: float, kernel: str | None = None) -> None:
        if not (math.isfinite(cell) and cell > 0):
            raise ValueError(f"grid cell must be a positive finite size, got {cell}")
        self.kernel = resolve_kernel(kernel)
        """"numba" (`cast` marches each ray through the cells) or "numpy" (the reference: one box
        query and the (R, C) matrix kernel); both return the same bits."""
        self.edges, self._seg = _pack(edges)
        self.packed = np.ascontiguousarray(self._seg.T)
        """(E, 5) kernel rows per edge (ax, ay, ex, ey, |e|): `packed[cand].T` feeds the kernels."""
        n = self.edges.shape[0]
        self.cell = float(cell)
        self._mark = np.zeros(n, dtype=bool)
        self._ws = _Workspace()
        e = self.edges
        pad = GRID_PAD + ENDPOINT_TOL * self._seg[4]
        lo_x = np.minimum(e[:, 0], e[:, 2]) - pad
        hi_x = np.maximum(e[:, 0], e[:, 2]) + pad
        lo_y = np.minimum(e[:, 1], e[:, 3]) - pad
        hi_y = np.maximum(e[:, 1], e[:, 3]) + pad
        if n:
            self.x0, self.y0 = float(lo_x.min()), float(lo_y.min())
            span_x, span_y = float(hi_x.max()) - self.x0, float(hi_y.max()) - self.y0
        else:
            self.x0 = self.y0 = 0.0
            span_x = span_y = 0.0
        self.nx = max(1, math.ceil(span_x / self.cell))
        self.ny = max(1, math.ceil(span_y / self.cell))
        cx0, cx1 = self._cols(lo_x), self._cols(hi_x)
        cy0, cy1 = self._rows(lo_y), self._rows(hi_y)
        width = cx1 - cx0 + 1
        counts = width * (cy1 - cy0 + 1)
        total = int(counts.sum())
        owner = np.repeat(np.arange(n, dtype=np.int64), counts)
        local = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(counts) - counts, counts)
        w = width[owner]
        cell_id = (cy0[owner] + local // w) * self.nx + cx0[owner] + local % w
        order = np.lexsort((owner, cell_id))
        self._cell_edges = owner[order]
        self._cell_start = np.zeros(self.nx * self.ny + 1, dtype=np.int64)
        np.cumsum(np.bincount(cell_id, minlength=self.nx * self.ny), out=self._cell_start[1:])
        # The compiled kernels' view of the grid: (x0, y0, cell) and (nx, ny).
        self.geom = np.array([self.x0, self.y0, self.cell])
        self.shape = np.array([self.nx, self.ny], dtype=np.int64)
        self._all = np.ones(n, dtype=bool)
        counts = np.diff(self._cell_start)
        self.fill = float(counts[counts > 0].mean()) if n else 0.0
        """Mean number of edges registered in a non-empty cell."""

    def arrays(self, active: NDArray[np.bool_] | None = None) -> kernels.GridArrays:
        """The grid as the compiled kernels read it, with the edges `active` (default: all)."""
        act = self._all if active is None else np.ascontiguousarray(active, dtype=np.bool_)
        return kernels.GridArrays(
            self.packed, self._cell_start, self._cell_edges, self.geom, self.shape, act
        )

    def _cols(self, x: FloatArray) -> IntArray:
        c = np.floor((x - self.x0) / self.cell).astype(np.int64)
        return np.clip(c, 0, self.nx - 1)

    def _rows(self, y: FloatArray) -> IntArray:
        r = np.floor((y - self.y0) / self.cell).astype(np.int64)
        return np.clip(r, 0, self.ny - 1)

    def query_box(self, xmin: float, ymin: float, xmax: float, ymax: float) -> IntArray:
        """Ascending indices of the edges registered in the cells overlapping the box (padded)."""
        xmin, ymin = xmin - GRID_PAD, ymin - GRID_PAD
        xmax, ymax = xmax + GRID_PAD, ymax + GRID_PAD
        gx1, gy1 = self.x0 + self.nx * self.cell, self.y0 + self.ny * self.cell
        if xmax < self.x0 or ymax < self.y0 or xmin > gx1 or ymin > gy1 or not self.edges.size:
            return np.empty(0, dtype=np.int64)
        c0 = min(max(math.floor((xmin - self.x0) / self.cell), 0), self.nx - 1)
        c1 = min(max(math.floor((xmax - self.x0) / self.cell), 0), self.nx - 1)
        r0 = min(max(math.floor((ymin - self.y0) / self.cell), 0), self.ny - 1)
        r1 = min(max(math.floor((ymax - self.y0) / self.cell), 0), self.ny - 1)
        # In row-major order the cells c0..c1 of one row are contiguous in the CSR arrays.
        base = np.arange(r0, r1 + 1, dtype=np.int64) * self.nx
        starts = self._cell_start[base + c0]
        lengths = self._cell_start[base + c1 + 1] - starts
        total = int(lengths.sum())
        if total == 0:
            return np.empty(0, dtype=np.int64)
        shift = np.repeat(starts - (np.cumsum(lengths) - lengths), lengths)
        hits = self._cell_edges[np.arange(total, dtype=np.int64) + shift]
        mark = self._mark
        mark[hits] = True
        cand = np.flatnonzero(mark)
        mark[cand] = False
        return cand.astype(np.int64, copy=False)

    def cast(
        self,
        origin: ArrayLike,
        angles: ArrayLike,
        max_dist: float,
        active: NDArray[np.bool_] | None = None,
    ) -> tuple[FloatArray, IntArray]:
        """Same as `cast_rays(origin, angles, self.edges, max_dist)`; edges with `active[k]` False
        (e.g. those of captured objects) are ignored."""
        o = np.asarray(origin, dtype=np.float64)
        a = np.atleast_1d(np.asarray(angles, dtype=np.float64))
        return self.cast_dirs(float(o[0]), float(o[1]), np.cos(a), np.sin(a), max_dist, active)

    def cast_dirs(
        self,
        ox: float,
        oy: float,
        cos: FloatArray,
        sin: FloatArray,
        max_dist: float,
        active: NDArray[np.bool_] | None = None,
    ) -> tuple[FloatArray, IntArray]:
        """`cast` from (ox, oy) along unit directions (cos[i], sin[i]) given directly."""
        if self.kernel == "numba":
            dist = np.empty(cos.size)
            edge = np.empty(cos.size, dtype=np.int64)
            kernels.march(
                ox,
                oy,
                np.ascontiguousarray(cos, dtype=np.float64),
                np.ascontiguousarray(sin, dtype=np.float64),
                float(max_dist),
                self.arrays(active),
                dist,
                edge,
                PARALLEL_TOL,
                ENDPOINT_TOL,
                ORIGIN_TOL,
            )
            return dist, edge
        # Every hit lies on some ray segment o .. o + max_dist * d: their bounding box is tight.
        ex, ey = ox + max_dist * cos, oy + max_dist * sin
        cand = self.query_box(
            min(ox, float(ex.min())),
            min(oy, float(ey.min())),
            max(ox, float(ex.max())),
            max(oy, float(ey.max())),
        )
        if active is not None and cand.size:
            cand = cand[active[cand]]
        dist, col = _kernel(ox, oy, cos, sin, self.packed[cand].T, max_dist, self._ws)
        edge = np.where(col >= 0, cand[col] if cand.size else col, -1)
        return dist, edge.astype(np.int64, copy=False)
