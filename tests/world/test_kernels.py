"""The compiled fast path against the NumPy reference: same bits per sweep and per step, the same
trajectories for a fixed seed, and the kernel selection (argument and COLORNAV_KERNEL)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colornav.run.training import train
from colornav.scenario import ClassSpec, RobotSpec, StageSpec, load_scenario
from colornav.world import kernels
from colornav.world.arena import World
from colornav.world.sensors import EdgeGrid, cast_rays, sensor_offsets
from tests.helpers import ROOT

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba not installed")

SEEDS = st.integers(min_value=0, max_value=2**32 - 1)
CLASSES = {
    "wall": ClassSpec(hue=0.667, behaviour="repulsive"),
    "rock": ClassSpec(hue=0.05, behaviour="repulsive"),
    "food": ClassSpec(hue=0.333, behaviour="attractive"),
}


def random_edges(rng: np.random.Generator, n: int) -> np.ndarray:
    """Segments of all lengths and directions, some axis-aligned, some sharing end points."""
    a = rng.uniform(0.0, 40.0, (n, 2))
    b = a + rng.normal(0.0, 4.0, (n, 2)) * rng.choice([0.05, 1.0, 3.0], (n, 1))
    e = np.hstack([a, b])
    flat = rng.random(n) < 0.2
    e[flat, 3] = e[flat, 1]  # horizontal
    chain = rng.random(n) < 0.3
    e[1:][chain[1:], :2] = e[:-1][chain[1:], 2:]  # start where the previous edge ends
    return e


def random_stage(rng: np.random.Generator) -> StageSpec:
    """Random rectangles, thin slabs and circles of every class; walls or an invisible barrier."""
    w, h = float(rng.uniform(8, 30)), float(rng.uniform(8, 30))
    objects: list[dict[str, Any]] = []
    for k in range(int(rng.integers(1, 10))):
        cls = str(rng.choice(["wall", "rock", "food"]))
        cx, cy = rng.uniform(1.0, w - 1.0), rng.uniform(1.0, h - 1.0)
        r = float(rng.uniform(0.2, 1.0))
        if rng.random() < 0.4:
            objects.append(
                {"id": f"o{k}", "class": cls, "circle": {"center": [cx, cy], "radius": r}}
            )
        else:
            hw, hh = (r, 0.005) if rng.random() < 0.3 else (r, float(rng.uniform(0.2, 1.0)))
            box = {"min": [cx - hw, cy - hh], "max": [cx + hw, cy + hh]}
            objects.append({"id": f"o{k}", "class": cls, "rect": box})
    return StageSpec.model_validate(
        {
            "name": "t",
            "iterations": 10,
            "start": {"x": 0.6, "y": 0.6, "heading": float(rng.uniform(-180, 180))},
            "world": {
                "size": [w, h],
                "walls": "wall" if rng.random() < 0.7 else None,
                "objects": objects,
            },
        },
        context={"defer_checks": True},  # the start may touch an object: a contact at reset
    )


# -- kernels -----------------------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    seed=SEEDS,
    n=st.integers(0, 300),
    cell=st.floats(0.3, 30.0),
    count=st.integers(1, 90),
    max_dist=st.floats(0.5, 30.0),
)
def test_march_is_bit_identical_to_the_plain_kernel(
    seed: int, n: int, cell: float, count: int, max_dist: float
) -> None:
    rng = np.random.default_rng(seed)
    edges = random_edges(rng, n)
    fast, ref = EdgeGrid(edges, cell, kernel="numba"), EdgeGrid(edges, cell, kernel="numpy")
    active = rng.random(n) < 0.7
    for _ in range(4):
        origin = rng.uniform(-5.0, 45.0, 2)  # also outside the grid's extent
        angles = rng.uniform(-math.pi, math.pi) + sensor_offsets(count, rng.uniform(10, 360))
        d_plain, i_plain = cast_rays(origin, angles, edges, max_dist)
        for grid in (fast, ref):
            d, i = grid.cast(origin, angles, max_dist)
            assert np.array_equal(d, d_plain) and np.array_equal(i, i_plain)
        d_fast, i_fast = fast.cast(origin, angles, max_dist, active)
        d_ref, i_ref = ref.cast(origin, angles, max_dist, active)
        assert np.array_equal(d_fast, d_ref) and np.array_equal(i_fast, i_ref)


def test_march_along_cell_boundaries_and_through_corners() -> None:
    """Rays exactly on grid lines and through grid corners, onto edges lying on grid lines."""
    xs = np.arange(0.0, 11.0)
    edges = np.array(
        [[x, 0.0, x, 10.0] for x in xs] + [[0.0, y, 10.0, y] for y in xs] + [[0, 0, 10, 10]],
        dtype=np.float64,
    )
    fast, ref = EdgeGrid(edges, 1.0, kernel="numba"), EdgeGrid(edges, 1.0, kernel="numpy")
    angles = np.radians(np.arange(0.0, 360.0, 7.5))
    for origin in ([0.0, 0.0], [5.0, 5.0], [2.5, 5.0], [10.0, 3.0], [3.0, 3.0 + 1e-12]):
        for max_dist in (0.5, 1.0, 14.2, 30.0):
            d_fast, i_fast = fast.cast(origin, angles, max_dist)
            d_ref, i_ref = ref.cast(origin, angles, max_dist)
            assert np.array_equal(d_fast, d_ref) and np.array_equal(i_fast, i_ref)


# -- the world ---------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(seed=SEEDS)
def test_world_sweeps_and_steps_are_identical_in_both_kernels(seed: int) -> None:
    rng = np.random.default_rng(seed)
    stage = random_stage(rng)
    radius = float(rng.uniform(0.2, 0.6))
    robot = RobotSpec.model_validate(
        {"radius": radius, "speed": radius * 0.7, "sensors": {"count": int(rng.integers(2, 90))}}
    )
    fast = World(stage, CLASSES, robot, kernel="numba")
    ref = World(stage, CLASSES, robot, kernel="numpy")
    assert (fast.kernel, ref.kernel) == ("numba", "numpy")
    for _ in range(150):
        a, b = fast.sense(), ref.sense()
        for name in ("distance", "hue", "contact"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        turn = float(rng.uniform(-20.0, 20.0))
        assert fast.step(turn) == ref.step(turn)
        assert np.array_equal(fast.pose, ref.pose)
        assert np.array_equal(fast.touching, ref.touching)
        assert np.array_equal(fast.alive, ref.alive)
    ra, rb = fast.scan(), ref.scan()
    for u, v in zip(ra, rb, strict=True):
        assert np.array_equal(u, v)


def test_fast_sweep_agrees_with_the_shapely_oracle() -> None:
    rng = np.random.default_rng(7)
    for _ in range(10):
        world = World(random_stage(rng), CLASSES, RobotSpec(), kernel="numba")
        for _ in range(20):
            fast, oracle = world.sense(), world.reference_sense()
            assert np.allclose(fast.distance, oracle.distance, rtol=0.0, atol=1e-9)
            assert np.array_equal(fast.hue, oracle.hue)
            world.step(float(rng.uniform(-15.0, 15.0)))


def _run_files(run: Path) -> dict[str, bytes]:
    names = ["metrics.csv", "events.csv"] + [
        f"trajectories/{p.name}" for p in sorted((run / "trajectories").glob("*.npz"))
    ]
    return {n: (run / n).read_bytes() for n in names}


@pytest.mark.parametrize(("scenario", "scale"), [("targets", 0.1), ("corridors", 0.02)])
def test_fixed_seed_training_is_identical_in_both_kernels(
    scenario: str, scale: float, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sc = load_scenario(ROOT / "scenarios" / f"{scenario}.yaml")
    files = {}
    for kernel in ("numpy", "numba"):
        monkeypatch.setenv(kernels.ENV_VAR, kernel)
        run = train(
            sc, seed=3, out_dir=tmp_path / kernel, iterations_scale=scale, handle_signals=False
        )
        files[kernel] = _run_files(run)
    assert files["numba"].keys() == files["numpy"].keys()
    assert len(files["numba"]) > 2
    for name, data in files["numpy"].items():
        assert files["numba"][name] == data, name


# -- selection ---------------------------------------------------------------------------------
def test_kernel_selection(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(kernels.ENV_VAR, raising=False)
    assert kernels.resolve_kernel(None) == "numba"
    assert kernels.resolve_kernel("numpy") == "numpy"
    monkeypatch.setenv(kernels.ENV_VAR, "NumPy ")
    assert kernels.resolve_kernel(None) == "numpy"
    assert kernels.resolve_kernel("numba") == "numba"  # the argument wins
    monkeypatch.setenv(kernels.ENV_VAR, "cuda")
    with pytest.raises(ValueError, match="COLORNAV_KERNEL: unknown kernel 'cuda'"):
        kernels.resolve_kernel(None)
    with pytest.raises(ValueError, match="kernel: unknown kernel 'fast'"):
        EdgeGrid(np.zeros((0, 4)), 1.0, kernel="fast")
