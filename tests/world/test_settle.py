"""The compiled contact resolution (`arena.settle_jit`) and its sensor rule against the world's
Python step: `ieee_remainder` is math.remainder, `nearest_sensor_jit` is `nearest_sensor`, and
a compiled move settled by `settle_jit` leaves the world as `World.step` does. (Whole passes
with contacts inside the compiled spans: tests/run/test_eval_spans.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from colornav.jit import HAVE_NUMBA, _compile_module
from colornav.scenario import load_scenario
from colornav.world import arena, kernels, sensors
from colornav.world.arena import World
from colornav.world.sensors import ieee_remainder, nearest_sensor
from tests.helpers import SCENARIOS

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")


def test_ieee_remainder_is_math_remainder() -> None:
    rng = np.random.default_rng(0)
    two_pi = 2.0 * math.pi
    xs = list(rng.uniform(-20.0, 20.0, 5000)) + [k * math.pi for k in range(-9, 10)]
    xs += [0.0, -0.0, math.pi, -math.pi, 3.0 * math.pi, 1e-300, -1e-300, 1e15]
    for x in xs:
        for y in (two_pi, 1.0, 0.5, 3.0):
            want, got = math.remainder(x, y), ieee_remainder(x, y)
            assert want.hex() == got.hex(), (x, y)
    # half-way cases: the even multiple
    for x, y in ((5.0, 2.0), (7.0, 2.0), (-5.0, 2.0), (1.5, 1.0), (2.5, 1.0)):
        assert ieee_remainder(x, y) == math.remainder(x, y)


def test_nearest_sensor_jit_is_nearest_sensor() -> None:
    """Compiled, called from a kernel (a jit_inline helper is numba's once its module is)."""
    from numba import njit

    _compile_module("colornav.world.sensors")
    call = njit(lambda a, n, f: sensors.nearest_sensor_jit(a, n, f))
    rng = np.random.default_rng(1)
    angles = list(rng.uniform(-10.0, 10.0, 3000)) + [0.0, math.pi, -math.pi, math.pi / 2]
    for count, fov in ((67, 180.0), (1, 180.0), (2, 90.0), (9, 360.0), (68, 170.0)):
        step = math.radians(fov) / max(count - 1, 1)
        edges = [(k + 0.5) * step - math.radians(fov) / 2.0 for k in range(count)]
        for a in angles + edges:
            assert call(a, count, fov) == nearest_sensor(a, count, fov), (a, count, fov)


@pytest.mark.parametrize("name", ["corridors", "targets"])
def test_a_settled_compiled_move_is_world_step(name: str) -> None:
    """Random turns in a shipped stage: `kernels.move` + `settle_jit` on one world, `World.step`
    on another: the same contacts, captures and state after every step."""
    from numba import njit

    _compile_module("colornav.world.arena")
    settle = njit(
        lambda x, y, h, win, count, qx, qy, near, dirty, args: arena.settle_jit(
            x, y, h, win, count, qx, qy, near, dirty, args
        )
    )
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    stage = sc.curriculum[0]
    ref, fast = World(stage, sc.classes, sc.robot), World(stage, sc.classes, sc.robot)
    rng = np.random.default_rng(2)
    contacts = 0
    for turn in rng.uniform(-fast.max_turn, fast.max_turn, 3000):
        step = ref.step(float(turn))
        x, y, h = (float(v) for v in fast.pose)
        heading = arena.wrap_deg(h + float(turn))
        hr = math.radians(heading)
        mv, x, y, win, count, qx, qy = kernels.move(
            x, y, math.cos(hr), math.sin(hr), fast._near, *fast._move_args
        )
        sensor, dirty = fast.contact_state
        obj, sensor, code, collision, captured, dirty = settle(
            x, y, heading, win, count, qx, qy, fast._near, dirty, fast._settle_args
        )
        fast.set_contact_state((x, y, heading), sensor, dirty)
        got = (obj, sensor, code, collision, captured, mv)
        assert got == (
            step.contact_obj,
            step.contact_sensor,
            step.behaviour,
            step.collision,
            step.captured,
            step.moved,
        )
        for key, value in ref.get_state().items():
            assert np.array_equal(fast.get_state()[key], value), key
        contacts += obj >= 0
    assert contacts > 30
