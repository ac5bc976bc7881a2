"""The compiled quiet spans of colornav.run.fastloop against the step-by-step loop and NumPy.

`run_pass` (colornav reproduce's loop) runs its iterations through `fastloop.run_span`; every
pass here is run three ways: with the spans, step by step with the compiled kernels, and step by
step with the NumPy reference (COLORNAV_KERNEL=numpy) -- rows, trajectories, weights identical.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest

from colornav.jit import ENV_VAR, HAVE_NUMBA
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.run import fastloop
from colornav.run.driver import Driver
from colornav.run.state import Tally, cell_of
from colornav.scenario import Scenario, StageSpec, load_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")


def _short(stage: StageSpec, iterations: int, walls: bool = True) -> StageSpec:
    world = stage.world if walls else stage.world.model_copy(update={"walls": None})
    return stage.model_copy(
        update={"iterations": min(stage.iterations, iterations), "world": world}
    )


def _passes(
    sc: Scenario, stage: StageSpec, brain_block: dict[str, Any], mode: str, seed: int, spans: list
) -> tuple[list[dict[str, Any]], dict[str, np.ndarray]]:
    """A learning pass then a test pass of `stage` in `mode` ("spans", "steps" or "numpy")."""
    with pytest.MonkeyPatch.context() as mp:
        kernel = "numpy" if mode == "numpy" else "numba"
        mp.setenv(ENV_VAR, kernel)
        if mode == "steps":
            mp.setattr(fastloop, "available", lambda brain, world: False)
        real = fastloop.run_span

        def counting(*args: Any) -> fastloop.Span:
            span = real(*args)
            spans.append((args[3], span.t, span.status))
            return span

        mp.setattr(fastloop, "run_span", counting)
        brain = make_brain(sc, brain_block, seed)
        world = World(stage, sc.classes, sc.robot, kernel=kernel)
        out = [run_pass(brain, world, stage.iterations, learn) for learn in (True, False)]
    return out, brain.state_dict()


def _same(a: tuple, b: tuple) -> None:
    (passes_a, state_a), (passes_b, state_b) = a, b
    for pa, pb in zip(passes_a, passes_b, strict=True):
        assert json.dumps(pa["row"]) == json.dumps(pb["row"])
        for key in pa["traj"]:
            assert np.array_equal(pa["traj"][key], pb["traj"][key]), key
    for key in state_a:
        assert np.array_equal(state_a[key], state_b[key]), key


CASES = [
    ("corridors", {}, 0, 1500),
    ("targets", {}, 1, 1500),
    ("targets", {"preset": "literal"}, 2, 1200),
    ("spatial", {}, 3, 1000),
    ("corridors", {"preset": "literal"}, 4, 1000),
    ("targets", {"ablation": "proximity_ar"}, 6, 1200),
    ("corridors", {"ablation": "proximity_frozen"}, 8, 1000),
    ("targets", {"ablation": "colour", "ci_silent": "centre_empty"}, 9, 800),
]


@pytest.mark.parametrize(("name", "block", "seed", "iterations"), CASES)
def test_spans_give_the_step_by_step_and_numpy_passes(
    name: str, block: dict[str, Any], seed: int, iterations: int
) -> None:
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    stage = _short(sc.curriculum[0], iterations)
    spans: list = []
    fast = _passes(sc, stage, block, "spans", seed, spans)
    _same(fast, _passes(sc, stage, block, "steps", seed, []))
    _same(fast, _passes(sc, stage, block, "numpy", seed, []))
    covered = sum(end - start for start, end, _ in spans)
    assert covered > stage.iterations  # most iterations of both passes ran in spans
    assert any(status == fastloop.CONTACT for *_, status in spans)
    if name == "targets" and not block:
        assert fast[0][0]["row"]["captures"] > 0  # a capture ended a span


def test_spans_against_the_arena_barrier() -> None:
    """Without walls the arena edge stops the robot (moved < speed) and is never a contact."""
    sc = load_scenario(SCENARIOS / "targets.yaml")
    stage = _short(sc.curriculum[0], 1500, walls=False)
    block = {"pi_map_rate": 0.01}  # also the every-iteration map step (9) inside the spans
    fast = _passes(sc, stage, block, "spans", 5, [])
    _same(fast, _passes(sc, stage, block, "numpy", 5, []))
    world = World(stage, sc.classes, sc.robot)
    brain = make_brain(sc, block, 5)
    traj = run_pass(brain, world, stage.iterations, True)["traj"]
    speed = sc.robot.speed
    steps = np.hypot(np.diff(traj["x"]), np.diff(traj["y"]))
    assert (steps < 0.5 * speed).any()  # the barrier was reached


def test_near_ties_in_spans_are_numpys() -> None:
    """PI neurons 0 and 1 of column 0 mirrored around the first input (a near-tie of distances):
    decided inside the span as the NumPy reference decides it."""
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    stage = _short(sc.curriculum[0], 400)

    def tied(mode: str) -> tuple:
        kernel = "numpy" if mode == "numpy" else "numba"
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv(ENV_VAR, kernel)
            brain = make_brain(sc, {}, 7)
        world = World(stage, sc.classes, sc.robot, kernel=kernel)
        state = brain.state_dict()
        x = world.sense().distance[brain.column_windows[0]]
        delta = np.array([1.0, 2.0, 3.0, -3.0, -2.0])[: x.size] * 1e-3
        state["pi_w"][0, 0] = x + delta
        state["pi_w"][0, 1] = x - delta[::-1]
        brain.load_state_dict(state)
        return [run_pass(brain, world, stage.iterations, True)], brain.state_dict()

    _same(tied("spans"), tied("numpy"))


def test_a_hand_set_heading_is_left_to_world_step() -> None:
    """The span's heading wrap assumes a wrapped heading; any other hands the step back."""
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    stage = _short(sc.curriculum[0], 50)
    world = World(stage, sc.classes, sc.robot)
    brain = make_brain(sc, {}, 1)
    state = world.get_state()
    state["pose"][2] = 350.0
    world.set_state(state)
    n = 10
    driver = Driver(brain, world, False, n, np.ones(brain.params.columns, dtype=np.int64))
    span = fastloop.run_span(brain, world, False, 0, n, driver.record, 0, True)
    assert (span.t, span.status, span.innate, span.events) == (0, fastloop.BRAIN, 0, 0)
    assert world.pose[2] == 350.0 and brain.steps == 0


def test_add_steps_counts_as_add_does() -> None:
    rng = np.random.default_rng(0)
    n = 500
    behaviour = rng.choice([-1, 0, 0, 0, 1], n).astype(np.int8)
    moved = np.where(rng.random(n) < 0.1, rng.random(n) * 0.35, 0.35)
    x, y = rng.uniform(-3, 40, n), rng.uniform(-3, 30, n)
    collision = (behaviour < 0) & (rng.random(n) < 0.5)
    captured = behaviour > 0
    one = Tally(distance=0.1)
    for i in range(n):
        cell = cell_of(float(x[i]), float(y[i]), 1.0)
        one.add(int(behaviour[i]), bool(collision[i]), bool(captured[i]), float(moved[i]), cell)
    many = Tally(distance=0.1)
    many.add_steps(
        behaviour[:200],
        collision[:200].sum(),
        captured[:200].sum(),
        moved[:200],
        x[:200],
        y[:200],
        1.0,
    )
    many.add_steps(
        behaviour[200:],
        collision[200:].sum(),
        captured[200:].sum(),
        moved[200:],
        x[200:],
        y[200:],
        1.0,
    )
    assert one.row() == many.row() and one.cells == many.cells
    assert math.isfinite(many.distance) and many.distance.hex() == one.distance.hex()


def test_an_overridden_step_keeps_the_step_by_step_loop(monkeypatch: pytest.MonkeyPatch) -> None:
    """A span replaces World.sense / World.step / Brain.step: with any of them overridden (a
    subclass, a patch) the override must run, so no span is taken."""
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    stage = _short(sc.curriculum[0], 60)
    brain = make_brain(sc, {}, 1)
    world = World(stage, sc.classes, sc.robot)
    assert fastloop.available(brain, world)
    calls = []
    real = World.step

    def counting(self: World, turn: float) -> Any:
        calls.append(turn)
        return real(self, turn)

    monkeypatch.setattr(World, "step", counting)
    assert not fastloop.available(brain, world)
    run_pass(brain, world, stage.iterations, True)
    assert len(calls) == stage.iterations
    monkeypatch.undo()

    class Slower(World):
        def sense(self) -> Any:
            return super().sense()

    assert not fastloop.available(brain, Slower(stage, sc.classes, sc.robot))
