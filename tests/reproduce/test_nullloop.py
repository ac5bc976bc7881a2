"""The random walk's compiled spans (colornav.reproduce.nullloop) give the step-by-step passes."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from colornav.jit import HAVE_NUMBA
from colornav.reproduce import null_agents, nullloop
from colornav.reproduce.lifelong import random_pass, stepped_pass
from colornav.reproduce.protocol import agent_trace
from colornav.run.driver import Trace
from colornav.scenario import load_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="the spans need numba")


class _Stepped:
    """A null agent without its `trace`: `agent_trace` steps it from Python."""

    def __init__(self, walk: Any) -> None:
        self.walk = walk
        self.senses = walk.senses

    def turn(self, obs: Any, innate: int) -> float:
        return float(self.walk.turn(obs, innate))


def _same(a: Trace, b: Trace) -> None:
    assert a.n == b.n
    for name in ("poses", "turns", "moved", "behaviour", "attract"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and np.array_equal(x, y), name
    assert a.poses.tobytes() == b.poses.tobytes()
    assert [(t, s) for t, s in a.contacts] == [(t, s) for t, s in b.contacts]
    assert (a.collisions, a.captures) == (b.collisions, b.captures)


def test_vector_draws_are_the_scalar_draws() -> None:
    walk = null_agents.make_null_agent("random", load_scenario(SCENARIOS / "targets.yaml").robot, 5)
    twin = null_agents.make_null_agent("random", load_scenario(SCENARIOS / "targets.yaml").robot, 5)
    assert isinstance(walk, null_agents.RandomWalk)
    scalar = np.array([twin.turn(None, 0) for _ in range(1000)])
    vector = np.concatenate([walk.turns(300), walk.turns(700)])
    assert scalar.tobytes() == vector.tobytes()


@pytest.mark.parametrize(
    ("name", "seed", "iterations"),
    [("corridors.yaml", 0, 3000), ("targets.yaml", 1, 3000), ("spatial.yaml", 2, 1500)],
)
def test_random_walk_spans_give_the_stepped_pass(name: str, seed: int, iterations: int) -> None:
    sc = load_scenario(SCENARIOS / name)
    for st in sc.curriculum[:3]:
        fast = null_agents.make_null_agent("random", sc.robot, seed)
        slow = _Stepped(null_agents.make_null_agent("random", sc.robot, seed))
        traces = []
        for agent in (fast, slow):
            world = World(st, sc.classes, sc.robot)
            world.reset()
            tr = agent_trace(agent, world, iterations)  # type: ignore[arg-type]
            traces.append((tr, world.pose.tobytes(), world.alive.tobytes()))
        (a, pa, aa), (b, pb, ab) = traces
        _same(a, b)
        assert (pa, aa) == (pb, ab)
        assert a.contacts, "a pass without a contact tests nothing of the hand-back"


@pytest.mark.parametrize(
    ("name", "iterations"),
    [("corridors.yaml", 3000), ("targets.yaml", 3000), ("spatial.yaml", 1500)],
)
def test_avoider_spans_give_the_stepped_pass(name: str, iterations: int) -> None:
    sc = load_scenario(SCENARIOS / name)
    touched = []
    for st in sc.curriculum[:3]:
        fast = null_agents.make_null_agent("avoider", sc.robot, 0)
        slow = _Stepped(null_agents.make_null_agent("avoider", sc.robot, 0))
        traces = []
        for agent in (fast, slow):
            world = World(st, sc.classes, sc.robot)
            world.reset()
            assert nullloop.avoider_available(world, 1.5, world.n_sensors)
            tr = agent_trace(agent, world, iterations)  # type: ignore[arg-type]
            traces.append((tr, world.pose.tobytes(), world.alive.tobytes()))
        (a, pa, aa), (b, pb, ab) = traces
        _same(a, b)
        assert (pa, aa) == (pb, ab)
        touched.append(bool(a.contacts))
    # the avoider may clear a corridor or the spatial test untouched; in targets.yaml it bumps
    # into things (so the hand-back to World.step and back is exercised)
    assert any(touched) or name != "targets.yaml", "no contact: the hand-back is untested"


def test_avoider_spans_only_where_numpy_computes_the_same_turn() -> None:
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    world = World(sc.curriculum[0], sc.classes, sc.robot)
    assert nullloop.avoider_available(world, 1.5, 67)
    for e in (0.5, 2.0, 1.0):  # NumPy's power shortcuts
        assert not nullloop.avoider_available(world, e, 67)
    assert not nullloop.avoider_available(world, 1.5, nullloop.MAX_PAIRWISE + 1)


def test_pairwise_sum_is_numpys_sum() -> None:
    rng = np.random.default_rng(3)
    for n in (8, 9, 15, 16, 67, 127, 128):
        for _ in range(50):
            a = rng.normal(size=n) * 10.0 ** rng.integers(-8, 8, n)
            assert nullloop._pairwise_sum(a) == float(a.sum())


def test_lifelong_random_pass_is_the_stepped_walk() -> None:
    sc = load_scenario(SCENARIOS / "paper.yaml")
    for st in sc.curriculum[:2]:
        fast, slow = np.random.default_rng(7), np.random.default_rng(7)

        def turn(w: World, _s: int, _b: int, rng: np.random.Generator = slow) -> float:
            return float(rng.uniform(-w.max_turn, w.max_turn))

        stepped = stepped_pass(turn)
        runs = []
        for fn in (random_pass(fast), stepped):
            world = World(st, sc.classes, sc.robot)
            runs.append([fn(world, 2500), fn(world, 1200)])  # two passes from one stream
        assert runs[0] == runs[1]
        assert any(c for c, _ in runs[0])


def test_spans_step_aside_for_a_patched_world_step() -> None:
    class Counted(World):
        def step(self, turn_deg: float) -> Any:
            return super().step(turn_deg)

    sc = load_scenario(SCENARIOS / "corridors.yaml")
    world = Counted(sc.curriculum[0], sc.classes, sc.robot)
    assert not nullloop.available(world)
    assert nullloop.available(World(sc.curriculum[0], sc.classes, sc.robot))


def test_a_random_walk_replay_is_the_stepped_replay() -> None:
    """claim 3a's counterfactual replay of the random walk (compiled, in two parts) gives the
    poses of the replay stepped from Python."""
    from colornav.reproduce.counterfactual import Start, replay_without

    sc = load_scenario(SCENARIOS / "targets.yaml")
    world = World(sc.curriculum[0], sc.classes, sc.robot)
    k = int(np.flatnonzero(world.objects.behaviours > 0)[0])
    for t0, n_after in ((0, 500), (700, 900), (2500, 1)):
        got = []
        for wrap in (False, True):
            walk = null_agents.make_null_agent("random", sc.robot, 3)
            agent = _Stepped(walk) if wrap else walk
            poses = replay_without(Start(agent, False, None), world, t0, k, n_after)
            got.append((poses.tobytes(), poses.shape, world.alive.tobytes(), world.pose.tobytes()))
        assert got[0] == got[1]
        assert got[0][1] == (n_after + 1, 3)
