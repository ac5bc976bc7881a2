"""The pass driver (colornav.run.driver): a pass cut into runs of any length is the pass run at
once, `halt` ends a run after the iteration that asked, and `eval` (which now runs through the
driver's compiled spans) gives the numbers of the step-by-step loop."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from colornav.jit import HAVE_NUMBA
from colornav.reproduce.protocol import make_brain
from colornav.run import fastloop
from colornav.run.driver import Driver, Trace
from colornav.run.evaluate import evaluate
from colornav.run.training import scale_iterations
from colornav.scenario import load_scenario
from colornav.world.arena import World

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _pass(name: str, seed: int, cuts: list[int]) -> tuple[list[Trace], dict[str, np.ndarray]]:
    """The first stage of `name` (learning on), run as `Driver.run` calls of `cuts` iterations;
    copies of each trace, and the brain's state after."""
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    stage = sc.curriculum[0]
    brain = make_brain(sc, {}, seed)
    world = World(stage, sc.classes, sc.robot)
    bits = np.left_shift(np.int64(1), np.arange(brain.params.columns, dtype=np.int64))
    driver = Driver(brain, world, True, max(cuts), bits)
    assert driver.spans
    world.reset()
    driver.begin()
    out = []
    for n in cuts:
        tr = driver.run(n)
        assert tr.n == n
        out.append(
            Trace(
                tr.poses[: n + 1].copy(),
                tr.turns[:n].copy(),
                tr.moved[:n].copy(),
                tr.behaviour[:n].copy(),
                tr.attract[:n].copy(),
                n,
                list(tr.contacts),
                tr.collisions,
                tr.captures,
            )
        )
    return out, brain.state_dict()


@pytest.mark.parametrize(("name", "seed"), [("corridors", 0), ("targets", 1)])
def test_a_pass_cut_into_runs_is_the_pass_run_at_once(name: str, seed: int) -> None:
    total = 1500
    (whole,), state = _pass(name, seed, [total])
    cuts = [1, 7, 256, 300, 1, 512, total - 1077]
    parts, cut_state = _pass(name, seed, cuts)
    assert sum(cuts) == total and whole.contacts  # contacts happened
    start = 0
    for tr in parts:
        end = start + tr.n
        assert np.array_equal(tr.poses, whole.poses[start : end + 1])
        for key in ("turns", "moved", "behaviour", "attract"):
            assert np.array_equal(getattr(tr, key), getattr(whole, key)[start:end]), key
        assert [(i + start, s) for i, s in tr.contacts] == [
            (i, s) for i, s in whole.contacts if start <= i < end
        ]
        start = end
    assert sum(tr.collisions for tr in parts) == whole.collisions
    assert sum(tr.captures for tr in parts) == whole.captures
    for key in state:
        assert np.array_equal(state[key], cut_state[key]), key


def test_halt_ends_a_run_after_the_iteration_that_asked() -> None:
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    stage = sc.curriculum[0]
    brain = make_brain(sc, {}, 2)
    world = World(stage, sc.classes, sc.robot)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(fastloop, "available", lambda brain, world: False)
        driver = Driver(brain, world, True, 100)
    world.reset()
    asked: list[int] = []

    def halt() -> bool:
        asked.append(1)
        return len(asked) == 3

    tr = driver.run(100, halt)
    assert tr.n == 3 and len(asked) == 3
    assert np.array_equal(tr.poses[3], world.pose)
    assert brain.steps == 3


@pytest.mark.parametrize(
    ("name", "learn"), [("corridors", False), ("targets", False), ("targets", True)]
)
def test_eval_with_spans_gives_the_step_by_step_numbers(name: str, learn: bool) -> None:
    sc = scale_iterations(load_scenario(SCENARIOS / f"{name}.yaml"), 0.5)
    fast = evaluate(sc, None, learn=learn, seed=4, passes=1)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(fastloop, "available", lambda brain, world: False)
        slow = evaluate(sc, None, learn=learn, seed=4, passes=1)
    assert json.dumps(fast) == json.dumps(slow)
    assert fast["total"]["attractive_contacts"] + fast["total"]["repulsive_contacts"] > 0
