"""The lifelong test of `colornav reproduce` (issue 16): learning on for long, beside references.

A variant with a test role `lifelong` (protocol.yaml: `tests: {lifelong: WORLD}` and a
`lifelong: {iterations, bins}` block) runs, for each seed, in WORLD's curriculum walked again and
again (every stage `repeat` times in order, then around; the last pass cut short at `iterations`):

- **trained**: a fresh brain of the seed (the initial weights `colornav train` draws) learning
  online throughout, one brain across every pass (the paper's "continuously learns");
- **control**: that brain untrained, learning off (it never learns: only the innate reflexes act);
- **frozen**: the brain after the protocol's training curriculum, learning off;
- **random**: the uniform random-turn walk (turns uniform in +-max_turn), seeded from the seed;
- **braitenberg**: the hand-wired reactive reference of `colornav.baselines.braitenberg`, given
  the hue meanings in advance.

Each curve is collisions and captures per bin (`bins` equal parts of `iterations`). The learner is
run pass by pass. The others do not learn, so a pass of a given stage starts from the same state
every time: the deterministic ones (control, frozen, braitenberg) give the same pass whenever the
stage comes round, and their curve is assembled exactly from one walk of the curriculum
(`stationary_curve`; tests/reproduce/test_lifelong.py checks it against the full run). The random
walk is assembled the same way from one walk (each stage's `repeat` passes drawn afresh): its
rates per stage are stationary, but the reuse of those passes in later rounds understates the
walk's pass-to-pass variation (said in the report).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from colornav.baselines.braitenberg import BraitenbergAgent
from colornav.brain import Brain
from colornav.reproduce import nullloop
from colornav.run.driver import Driver
from colornav.scenario import Scenario
from colornav.world.arena import StepResult, World

LIFELONG = "lifelong"

# (collision iterations, capture iterations) of one pass, counted from the pass's start
Events = tuple[list[int], list[int]]
PassFn = Callable[[World, int], Events]


@dataclass(frozen=True)
class Pass:
    """One scheduled pass: stage index, which repeat of it (0-based), first iteration, length."""

    stage: int
    repeat: int
    t0: int
    n: int


def schedule(scenario: Scenario, total: int) -> list[Pass]:
    """The passes of `total` iterations through the curriculum, cycled; the last one cut short."""
    out: list[Pass] = []
    t = 0
    if sum(st.iterations * st.repeat for st in scenario.curriculum) <= 0:
        return out
    while t < total:
        for i, st in enumerate(scenario.curriculum):
            for k in range(st.repeat):
                n = min(st.iterations, total - t)
                if n <= 0:
                    return out
                out.append(Pass(i, k, t, n))
                t += n
    return out


def binned(times: Sequence[int], total: int, bins: int) -> list[int]:
    """Counts of the events at iterations `times` in each of `bins` equal parts of `total`."""
    idx = (np.asarray(times, dtype=np.int64) * bins) // max(total, 1)
    return np.bincount(idx, minlength=bins)[:bins].astype(int).tolist()


def _curve(coll: list[int], capt: list[int], total: int, bins: int) -> dict[str, Any]:
    return {
        "iterations": total,
        "bins": bins,
        "collisions": binned(coll, total, bins),
        "captures": binned(capt, total, bins),
    }


def _worlds(scenario: Scenario) -> list[World]:
    return [World(st, scenario.classes, scenario.robot) for st in scenario.curriculum]


def learning_curve(
    fn: PassFn, scenario: Scenario, total: int, bins: int, worlds: list[World] | None = None
) -> dict[str, Any]:
    """Every scheduled pass run in order (`fn` may carry what it learnt from pass to pass).
    `worlds`: the curriculum's worlds already built (every pass resets its world first)."""
    worlds = worlds or _worlds(scenario)
    coll: list[int] = []
    capt: list[int] = []
    for p in schedule(scenario, total):
        c, k = fn(worlds[p.stage], p.n)
        coll += [p.t0 + t for t in c]
        capt += [p.t0 + t for t in k]
    return _curve(coll, capt, total, bins)


def stationary_curve(
    fn: PassFn, scenario: Scenario, total: int, bins: int, worlds: list[World] | None = None
) -> dict[str, Any]:
    """The curve of an agent that does not learn, from one walk of the curriculum.

    Each (stage, repeat) pass is run once at full length; a later round's pass reuses it, cut to
    its scheduled length. Exact for a deterministic agent (its pass depends on the stage only).
    `worlds` as in `learning_curve`.
    """
    worlds = worlds or _worlds(scenario)
    once: dict[tuple[int, int], Events] = {}
    coll: list[int] = []
    capt: list[int] = []
    for p in schedule(scenario, total):
        key = (p.stage, p.repeat)
        if key not in once:
            once[key] = fn(worlds[p.stage], scenario.curriculum[p.stage].iterations)
        c, k = once[key]
        coll += [p.t0 + t for t in c if t < p.n]
        capt += [p.t0 + t for t in k if t < p.n]
    return _curve(coll, capt, total, bins)


def brain_pass(brain: Brain, learn: bool) -> PassFn:
    """A pass of `brain` through the pass driver (compiled spans where it can), from the start."""
    bits = np.left_shift(np.int64(1), np.arange(brain.params.columns, dtype=np.int64))

    def fn(world: World, n: int) -> Events:
        world.reset()
        tr = Driver(brain, world, learn, n, bits).run(n)
        return (
            [t for t, s in tr.contacts if s.collision],
            [t for t, s in tr.contacts if s.captured >= 0],
        )

    return fn


def stepped_pass(turn: Callable[[World, int, int], float]) -> PassFn:
    """A pass of an agent stepped from Python: `turn(world, sensor, behaviour)` gives each
    iteration's turn from the world and the last step's contact (-1 and 0 after a reset)."""

    def fn(world: World, n: int) -> Events:
        world.reset()
        coll, capt = [], []
        sensor, behaviour = -1, 0
        for t in range(n):
            s = world.step(turn(world, sensor, behaviour))
            sensor, behaviour = s.contact_sensor, s.behaviour
            if s.collision:
                coll.append(t)
            if s.captured >= 0:
                capt.append(t)
        return coll, capt

    return fn


def random_pass(rng: np.random.Generator) -> PassFn:
    """A pass of the uniform random-turn walk: its turns drawn at once (the doubles of one draw
    per iteration), its quiet iterations in compiled calls (`colornav.reproduce.nullloop`;
    `stepped_pass` with one `rng.uniform` per step gives the same pass)."""

    def fn(world: World, n: int) -> Events:
        world.reset()
        turns = np.asarray(rng.uniform(-world.max_turn, world.max_turn, size=n), dtype=float)
        coll: list[int] = []
        capt: list[int] = []

        def contact(t: int, s: StepResult) -> None:
            if s.collision:
                coll.append(t)
            if s.captured >= 0:
                capt.append(t)

        poses, moved = np.empty((n + 1, 3)), np.empty(n)
        nullloop.run_turns(world, turns, poses, moved, np.zeros(n, dtype=np.int8), contact)
        return coll, capt

    return fn


def braitenberg_pass(agent: BraitenbergAgent) -> PassFn:
    """A pass of the reactive reference (it reads the last step's contact)."""

    def turn(world: World, sensor: int, behaviour: int) -> float:
        obs = world.sense()
        return agent.turn(obs.distance, obs.hue, sensor, behaviour)

    return stepped_pass(turn)


# The Braitenberg reference depends on the world only (not on the seed): one curve per process.
_REFERENCE: dict[tuple[str, int, int], dict[str, Any]] = {}


def _braitenberg_curve(scenario: Scenario, iterations: int, bins: int) -> dict[str, Any]:
    key = (scenario.model_dump_json(), iterations, bins)
    if key not in _REFERENCE:
        agent = BraitenbergAgent(scenario.classes, scenario.robot)
        _REFERENCE[key] = stationary_curve(braitenberg_pass(agent), scenario, iterations, bins)
    return copy.deepcopy(_REFERENCE[key])


def run_lifelong(
    scenario: Scenario,
    fresh: Brain,
    trained: Brain,
    seed: int,
    iterations: int,
    bins: int,
) -> dict[str, Any]:
    """The lifelong test entry of one seed: every curve of the module docstring."""
    learner = copy.deepcopy(fresh)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 16]))  # apart from other streams
    args = (scenario, iterations, bins)
    worlds = _worlds(scenario)  # built once for the four curves (each pass resets its world)
    return {
        "stage": LIFELONG,
        "targets": 0,
        "nearest": None,
        "trained": learning_curve(brain_pass(learner, learn=True), *args, worlds),
        "control": stationary_curve(brain_pass(fresh, learn=False), *args, worlds),
        "frozen": stationary_curve(brain_pass(trained, learn=False), *args, worlds),
        "random": stationary_curve(random_pass(rng), *args, worlds),
        "braitenberg": _braitenberg_curve(*args),
    }
