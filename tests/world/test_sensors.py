"""The ray kernel, the grid pre-filter and sensor indexing (colornav.world.sensors)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colornav.conventions import NO_HUE
from colornav.world.sensors import ENDPOINT_TOL, EdgeGrid, cast_rays, nearest_sensor, sensor_offsets

SEEDS = st.integers(min_value=0, max_value=2**32 - 1)


def random_edges(rng: np.random.Generator, n: int, size: float = 40.0) -> np.ndarray:
    """Short random segments plus a few long ones (long edges span many grid cells)."""
    start = rng.uniform(0.0, size, (n, 2))
    length = np.where(rng.random(n) < 0.1, size, 3.0)
    end = start + rng.uniform(-1.0, 1.0, (n, 2)) * length[:, None]
    return np.hstack([start, end])


# -- sensor geometry ---------------------------------------------------------------------------
def test_offsets_follow_the_index_convention() -> None:
    off = sensor_offsets(67, 180.0)
    assert off.shape == (67,)
    assert off[0] == pytest.approx(-math.pi / 2)  # index 0: rightmost
    assert off[33] == pytest.approx(0.0, abs=1e-15)  # middle: straight ahead
    assert off[66] == pytest.approx(math.pi / 2)  # last: leftmost
    assert np.allclose(np.diff(off), math.radians(180.0 / 66))
    assert sensor_offsets(1, 120.0).tolist() == [0.0]
    with pytest.raises(ValueError, match="sensor count"):
        sensor_offsets(0, 180.0)


@given(count=st.integers(2, 200), fov=st.floats(1.0, 359.0))  # at 360 the end rays coincide
def test_nearest_sensor_of_each_ray_direction_is_that_ray(count: int, fov: float) -> None:
    off = sensor_offsets(count, fov)
    for i in range(0, count, max(1, count // 7)):
        assert nearest_sensor(float(off[i]), count, fov) == i
        # A full turn later is the same direction.
        assert nearest_sensor(float(off[i]) + 2 * math.pi, count, fov) == i


def test_nearest_sensor_rounds_to_the_closer_ray_and_clamps_behind() -> None:
    step = math.radians(180.0 / 66)
    assert nearest_sensor(0.49 * step, 67, 180.0) == 33
    assert nearest_sensor(0.51 * step, 67, 180.0) == 34
    assert nearest_sensor(-0.51 * step, 67, 180.0) == 32
    assert nearest_sensor(math.radians(120), 67, 180.0) == 66  # behind, on the left
    assert nearest_sensor(math.radians(-120), 67, 180.0) == 0  # behind, on the right
    assert nearest_sensor(math.radians(-179.9), 67, 180.0) == 0
    assert nearest_sensor(math.pi, 67, 180.0) == 66  # exactly behind wraps to +180: left
    assert nearest_sensor(0.3, 1, 180.0) == 0


def test_no_hue_is_outside_every_valid_hue() -> None:
    assert NO_HUE == -1.0


# -- kernel ------------------------------------------------------------------------------------
def test_ray_hits_a_perpendicular_edge_at_its_distance() -> None:
    edges = np.array([[5.0, -1.0, 5.0, 1.0], [8.0, -1.0, 8.0, 1.0]])
    dist, idx = cast_rays([0.0, 0.0], [0.0, math.pi, math.atan2(0.5, 5.0)], edges, 10.0)
    assert dist[0] == pytest.approx(5.0) and idx[0] == 0  # the nearer of the two
    assert dist[1] == math.inf and idx[1] == -1  # looking away
    assert dist[2] == pytest.approx(math.hypot(5.0, 0.5)) and idx[2] == 0


def test_hits_beyond_max_dist_are_dropped() -> None:
    edges = np.array([[5.0, -1.0, 5.0, 1.0]])
    assert cast_rays([0.0, 0.0], [0.0], edges, 4.999)[1][0] == -1
    assert cast_rays([0.0, 0.0], [0.0], edges, 5.0)[1][0] == 0


def test_parallel_ray_misses_but_closed_outline_still_stops_it() -> None:
    # A ray running exactly along the bottom edge of a square hits the side edge at the corner.
    sq = np.array([[2.0, 0.0, 4.0, 0.0], [4.0, 0.0, 4.0, 2.0], [4.0, 2.0, 2.0, 2.0]])
    dist, idx = cast_rays([0.0, 0.0], [0.0], sq[:1], 10.0)
    assert idx[0] == -1  # the collinear edge alone: parallel, no hit
    dist, idx = cast_rays([0.0, 0.0], [0.0], sq, 10.0)
    assert idx[0] == 1 and dist[0] == pytest.approx(4.0)


def test_ray_through_a_shared_vertex_does_not_slip_through() -> None:
    # Two edges meeting at (5, 5); the ray at 45 degrees passes exactly through the vertex.
    edges = np.array([[5.0, 3.0, 5.0, 5.0], [5.0, 5.0, 7.0, 5.0]])
    dist, idx = cast_rays([0.0, 0.0], [math.pi / 4], edges, 20.0)
    assert idx[0] in (0, 1)
    assert dist[0] == pytest.approx(math.hypot(5.0, 5.0), abs=1e-12)


def test_endpoint_tolerance_is_relative_to_the_edge() -> None:
    edges = np.array([[5.0, 0.0, 5.0, 1.0]])
    just_past = math.atan2(1.0 + 0.5 * ENDPOINT_TOL, 5.0)
    well_past = math.atan2(1.0 + 1e-6, 5.0)
    assert cast_rays([0.0, 0.0], [just_past], edges, 10.0)[1][0] == 0
    assert cast_rays([0.0, 0.0], [well_past], edges, 10.0)[1][0] == -1


def test_origin_on_an_edge_sees_it_at_distance_zero() -> None:
    edges = np.array([[0.0, -1.0, 0.0, 1.0]])
    for x in (0.0, -1e-12, 1e-12):
        dist, idx = cast_rays([x, 0.3], [0.0, math.pi], edges, 5.0)
        assert idx.tolist() != [-1, -1]
        assert dist[np.flatnonzero(idx >= 0)].max() <= 1e-12


def test_no_edges() -> None:
    dist, idx = cast_rays([0.0, 0.0], [0.0, 1.0], np.empty((0, 4)), 5.0)
    assert np.all(np.isinf(dist)) and np.all(idx == -1)
    dist, idx = EdgeGrid(np.empty((0, 4)), 1.0).cast([0.0, 0.0], [0.0, 1.0], 5.0)
    assert np.all(np.isinf(dist)) and np.all(idx == -1)


def test_bad_edges_and_cells_are_refused() -> None:
    with pytest.raises(ValueError, match=r"shape \(E, 4\)"):
        cast_rays([0, 0], [0.0], np.zeros((3, 3)), 1.0)
    with pytest.raises(ValueError, match="positive finite"):
        EdgeGrid(np.zeros((1, 4)), 0.0)


# -- grid pre-filter ---------------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    seed=SEEDS,
    n=st.integers(0, 300),
    cell=st.floats(0.3, 30.0),
    count=st.integers(1, 90),
    max_dist=st.floats(0.5, 30.0),
)
def test_grid_is_bit_identical_to_the_plain_kernel(
    seed: int, n: int, cell: float, count: int, max_dist: float
) -> None:
    rng = np.random.default_rng(seed)
    edges = random_edges(rng, n)
    grid = EdgeGrid(edges, cell)
    for _ in range(3):
        origin = rng.uniform(-5.0, 45.0, 2)  # also outside the grid's extent
        angles = rng.uniform(-math.pi, math.pi) + sensor_offsets(count, rng.uniform(10, 360))
        d_plain, i_plain = cast_rays(origin, angles, edges, max_dist)
        d_grid, i_grid = grid.cast(origin, angles, max_dist)
        assert np.array_equal(d_plain, d_grid)
        assert np.array_equal(i_plain, i_grid)


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, n=st.integers(1, 200), cell=st.floats(0.5, 10.0))
def test_grid_active_mask_equals_casting_on_the_active_edges(
    seed: int, n: int, cell: float
) -> None:
    rng = np.random.default_rng(seed)
    edges = random_edges(rng, n)
    active = rng.random(n) < 0.6
    grid = EdgeGrid(edges, cell)
    origin = rng.uniform(0.0, 40.0, 2)
    angles = sensor_offsets(67, 180.0) + rng.uniform(-math.pi, math.pi)
    d_sub, i_sub = cast_rays(origin, angles, edges[active], 12.0)
    d_grid, i_grid = grid.cast(origin, angles, 12.0, active)
    assert np.array_equal(d_sub, d_grid)
    to_global = np.append(np.flatnonzero(active), -1)  # index -1 (no hit) stays -1
    assert np.array_equal(to_global[i_sub], i_grid)


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, n=st.integers(1, 200), cell=st.floats(0.5, 10.0))
def test_query_box_returns_every_edge_that_meets_the_box(seed: int, n: int, cell: float) -> None:
    rng = np.random.default_rng(seed)
    edges = random_edges(rng, n)
    grid = EdgeGrid(edges, cell)
    x0, y0 = rng.uniform(-5, 40, 2)
    x1, y1 = x0 + rng.uniform(0, 15), y0 + rng.uniform(0, 15)
    got = grid.query_box(x0, y0, x1, y1)
    assert np.all(np.diff(got) > 0)  # ascending, no duplicates
    # Sample points along every edge: an edge with a point inside the box must be a candidate.
    s = np.linspace(0.0, 1.0, 65)[:, None]
    for k, (ax, ay, bx, by) in enumerate(edges):
        px, py = ax + s * (bx - ax), ay + s * (by - ay)
        if np.any((px >= x0) & (px <= x1) & (py >= y0) & (py <= y1)):
            assert k in got
