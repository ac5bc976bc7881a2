"""Claim 3a's counterfactual replay (issue 15, 3a; docs/model.md D43): was a capture caused by
the target?

A capture that the geometric test of `metrics_motion.sought_capture` accepts (driving straight on
would have missed, the heading turned towards the target beyond habit) may still be an accident:
a reactive avoider turning away from a wall, or a circler whose sweep slows, turns onto a target
it does not sense as one. The test that tells them apart asks what the target itself did: the
same driver, from the same state at the target's first sight, in the same world with only that
target removed. If the driver still gets to where the target was within the same time (its disc
touches the target's place), the target did not steer it there: not sought. If it does not, the
target's presence bent the path onto it: sought.

The pass is deterministic (one seed decides the brain, the agent's stream, the world), so the
state at first sight is the pass's own, rebuilt by running a copy of the driver taken at the
pass's start up to that iteration (the compiled spans give the same bits as the step-by-step
path: tests/run/test_fastloop.py). Only captures that pass the geometric test are replayed.
"""

from __future__ import annotations

import copy
import math
from typing import Any, NamedTuple

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from colornav.brain import Brain
from colornav.reproduce.metrics_motion import approach_start, body_of
from colornav.reproduce.null_agents import RandomWalk
from colornav.run.driver import Driver
from colornav.world.arena import World

REPLAY_SLACK = 1.5  # the replay runs 1.5x the approach's length: "the same time", a little late too

FloatArray = NDArray[np.float64]


class Start(NamedTuple):
    """A pass's driver before its first iteration, and how it learns (to replay the pass)."""

    driver: Any  # a Brain or a NullAgent (colornav.reproduce.null_agents), never run itself
    learn: bool
    bits: NDArray[np.int64] | None


def replay_without(start: Start, world: World, t0: int, obj: int, n_after: int) -> FloatArray:
    """Poses (n_after + 1, 3) of a copy of `start.driver` from iteration `t0` of the pass on, with
    object `obj` removed from `world` at `t0` (the world is reset first and left as it ends)."""
    drv = copy.deepcopy(start.driver)
    world.reset()
    if isinstance(drv, Brain):
        d = Driver(drv, world, start.learn, max(t0, n_after, 1), start.bits)
        d.run(t0)  # the pass itself, up to the first sight
        _remove(world, obj)
        tr = d.run(n_after)
        return tr.poses[: tr.n + 1].copy()
    if isinstance(drv, RandomWalk):
        # its turns do not depend on what happens: its compiled pass, in two parts (the same
        # turns and steps as one at a time, tests/reproduce/test_nullloop.py)
        drv.trace(world, t0)
        _remove(world, obj)
        return drv.trace(world, n_after).poses.copy()
    innate = 0
    for _ in range(t0):
        innate = _agent_step(drv, world, innate)
    _remove(world, obj)
    poses = np.empty((n_after + 1, 3), dtype=np.float64)
    poses[0] = world.pose
    for i in range(n_after):
        innate = _agent_step(drv, world, innate)
        poses[i + 1] = world.pose
    return poses


def _agent_step(agent: Any, world: World, innate: int) -> int:
    """One iteration of a null agent, as `colornav.reproduce.protocol.agent_trace` runs it."""
    step = world.step(agent.turn(world.sense() if agent.senses else None, innate))
    return int(step.behaviour)


def _remove(world: World, obj: int) -> None:
    state = world.get_state()
    alive = state["alive"].copy()
    alive[obj] = False
    world.set_state({**state, "alive": alive})


def reached(poses: FloatArray, target: BaseGeometry, radius: float) -> bool:
    """Whether the robot's disc, at any of `poses`, touches the target's place."""
    pts = shapely.points(poses[:, 0], poses[:, 1])
    return bool(np.any(shapely.distance(target, pts) <= radius))


def caused(
    start: Start, world: World, t0: int, t_capture: int, obj: int, target: BaseGeometry
) -> bool:
    """Whether the capture at `t_capture` (first sight at `t0`) was caused by the target: the
    replay without it does not reach its place within REPLAY_SLACK x the approach."""
    n_after = max(1, math.ceil(REPLAY_SLACK * (t_capture + 1 - t0)))
    return not reached(replay_without(start, world, t0, obj, n_after), target, world.radius)


def sought_caused(
    start: Start,
    world: World,
    poses: FloatArray,
    contact: NDArray[np.int8],
    captures: list[tuple[int, int]],
    sought: list[bool],
) -> list[bool]:
    """Per capture (iteration, object) of a pass: sought by the geometric test
    (`sought` from `metrics_motion.motion_row`) *and* caused by the target (`caused`)."""
    body = body_of(world)
    out = []
    for (t, k), geometric in zip(captures, sought, strict=True):
        t0 = approach_start(poses, contact, t, world.objects.geoms[k], body) if geometric else None
        out.append(t0 is not None and caused(start, world, t0, t, k, world.objects.geoms[k]))
    world.reset()
    return out
