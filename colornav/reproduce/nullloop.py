"""The random walk's quiet iterations in one compiled call: turn -> move, no Python per step.

The random walk (`colornav.reproduce.null_agents.RandomWalk`, the lifelong test's `random`
reference) senses nothing and its turns do not depend on what happens: a pass's turns can be
drawn before it starts, in one call (`rng.uniform(-m, m, size=n)` gives the very doubles of n
scalar calls, tests/reproduce/test_nullloop.py). Between two contacts `World.step` then needs no
Python: `walk` runs such iterations back to back with the world's own kernel (`kernels.move`),
the turn clamp and the heading wrap of `World.step`, as `colornav.run.fastloop` does for a brain,
and hands back to Python after an iteration whose move touched something (the caller finishes
that step with `World.settle_compiled_move`; the contact iterations that follow go through
`World.step`). So a pass gives exactly the trajectory and the contacts of the step-by-step loop.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.jit import jit
from colornav.world import arena, kernels
from colornav.world.arena import StepResult, World

JIT_DEPENDS = ("colornav.world.kernels", "colornav.world.arena")

FloatArray = NDArray[np.float64]

# What a span replaces; a subclass or a patched method (instrumentation) must run as written.
_STEP = World.step


def available(world: World) -> bool:
    """True when `world` runs the numba kernels and colornav's own `World.step`; the span's
    heading wrap is exact for |heading + turn| <= 360 (World.step wraps anything)."""
    return type(world).step is _STEP and world.kernel == "numba" and world.max_turn <= 180.0


def run_turns(
    world: World,
    turns: FloatArray,
    poses: FloatArray,
    moved: FloatArray,
    behaviour: NDArray[np.int8],
    on_contact: Callable[[int, StepResult], None],
) -> None:
    """`len(turns)` iterations of `world` (already reset) with the given turns: row i + 1 of
    `poses` the pose after iteration i, `moved[i]` the distance moved, `behaviour[i]` the step's
    behaviour; `on_contact(i, step)` for every iteration that touched or captured something."""
    n = turns.shape[0]
    poses[0] = world.pose
    spans = available(world)
    heading = float(world._pose[2])
    if spans and -180.0 < heading <= 180.0:
        # every iteration compiled, contacts too (`walk_all`); the contacts reported after
        events = np.empty((n, 6), dtype=np.int64)
        sensor, dirty = world.contact_state
        x, y, heading, sensor, dirty, count = walk_all(
            (float(world._pose[0]), float(world._pose[1]), heading),
            (int(sensor), bool(dirty)),
            world.max_turn,
            turns,
            (poses, moved, behaviour, events),
            world._near,
            (world._move_args, world._settle_args),
        )
        world.set_contact_state((x, y, heading), sensor, dirty)
        for it, obj, side, code, collision, captured in events[:count].tolist():
            on_contact(it, StepResult(obj, side, code, collision != 0, captured, float(moved[it])))
        return
    i = 0
    while i < n:
        heading = float(world._pose[2])
        if spans and world.quiet and -180.0 < heading <= 180.0:
            end, mv, x, y, heading, win, count, qx, qy = walk(
                i,
                (float(world._pose[0]), float(world._pose[1]), heading),
                world.max_turn,
                turns,
                poses,
                moved,
                world._near,
                world._move_args,
            )
            behaviour[i:end] = 0
            if win >= 0:  # the last iteration touched something
                step = world.settle_compiled_move(mv, x, y, heading, win, count, qx, qy)
                behaviour[end - 1] = step.behaviour
                if step.contact_obj >= 0 or step.captured >= 0:
                    on_contact(end - 1, step)
            else:
                world._pose[0], world._pose[1], world._pose[2] = x, y, heading
            i = end
            continue
        step = world.step(float(turns[i]))
        poses[i + 1] = world.pose
        moved[i] = step.moved
        behaviour[i] = step.behaviour
        if step.contact_obj >= 0 or step.captured >= 0:
            on_contact(i, step)
        i += 1


@jit
def walk_all(
    pose: tuple[float, float, float],
    contact: tuple[int, bool],
    max_turn: float,
    turns: FloatArray,
    out: tuple[FloatArray, FloatArray, NDArray[np.int8], NDArray[np.int64]],
    near: NDArray[np.int64],
    world_args: tuple[Any, ...],
) -> tuple[float, float, float, int, bool, int]:
    """Every iteration of `turns` from `pose` and the world's contact state (sensor, touching
    flag), quiet and contact ones alike: `World.step` is `arena.step_jit` (as in
    `colornav.run.fastloop`'s spans), and the walk's turns do not depend on what happens. `out`
    = (poses, moved, behaviour, events): an event row (iteration, object, sensor, behaviour,
    collision, captured) per iteration that touched something. Returns the pose, the contact
    state and the number of events."""
    x, y, heading = pose
    sensor, dirty = contact
    count = 0
    for t in range(turns.shape[0]):
        x, y, heading, sensor, _, dirty, count = arena.step_jit(
            t, (x, y, heading), turns[t], (dirty, count), max_turn, near, world_args, out
        )
    return x, y, heading, sensor, dirty, count


@jit
def walk(
    t: int,
    pose: tuple[float, float, float],
    max_turn: float,
    turns: FloatArray,
    poses: FloatArray,
    moved: FloatArray,
    near: NDArray[np.int64],
    move_args: tuple[Any, ...],
) -> tuple[int, float, float, float, float, int, int, float, float]:
    """Iterations t .. len(turns) - 1 from `pose` (x, y, heading) until one touches something:
    returns (end, its move, x, y, heading, the touched edge (-1: none), touching edges, contact
    point), the arguments of `World.settle_compiled_move`."""
    x, y, heading = pose
    stop = turns.shape[0]
    while t < stop:
        mv, x, y, heading, win, count, qx, qy = kernels.turn_and_move(
            x, y, heading, turns[t], max_turn, near, move_args
        )
        poses[t + 1, 0] = x
        poses[t + 1, 1] = y
        poses[t + 1, 2] = heading
        moved[t] = mv
        t += 1
        if win >= 0:
            return t, mv, x, y, heading, win, count, qx, qy
    return t, 0.0, x, y, heading, -1, 0, 0.0, 0.0


# --------------------------------------------------------------------------- the avoider

# Exponents NumPy's `power` computes by a shortcut (reciprocal, one, sqrt, identity, square)
# rather than by `pow`: the compiled turn calls `pow`, so it takes the other exponents only.
_POWER_SHORTCUTS = (-1.0, 0.0, 0.5, 1.0, 2.0)
MAX_PAIRWISE = 128  # NumPy's pairwise sum is one block of 8 running sums up to this many rays


def avoider_available(world: World, exponent: float, n_sensors: int) -> bool:
    """True when the avoider's quiet iterations may run compiled (`avoid_walk`): the world's
    spans are (`available`), colornav's own `World.sense` runs, and the turn's sums and power
    are the ones `HueBlindAvoider.turn` computes (tests/reproduce/test_nullloop.py)."""
    return (
        available(world)
        and type(world).sense is _SENSE
        and float(exponent) not in _POWER_SHORTCUTS
        and 8 <= n_sensors <= MAX_PAIRWISE
    )


_SENSE = World.sense


def run_avoider(
    world: World,
    turn: Callable[[Any, int], float],
    gains: tuple[float, float, float, float, FloatArray],
    tr: Any,
    iterations: int,
    on_contact: Callable[[int, StepResult], None],
) -> None:
    """The avoider's pass (`protocol.agent_trace`'s loop): quiet iterations in `avoid_walk`,
    the others (a contact pending) with `world.sense`, `turn(obs, innate)` and `world.step`.
    `gains` = (max_turn, avoid, front_bias, exponent, sin of each sensor's angle)."""
    tr.poses[0] = world.pose
    spans = avoider_available(world, gains[3], world.n_sensors)
    n = world.n_sensors
    obs = np.empty(n), np.empty(n), np.empty(n)
    innate = 0
    i = 0
    while i < iterations:
        heading = float(world._pose[2])
        if spans and innate == 0 and world.quiet and -180.0 < heading <= 180.0:
            end, mv, x, y, heading, win, count, qx, qy = avoid_walk(
                (i, iterations),
                (float(world._pose[0]), float(world._pose[1]), heading),
                world.max_turn,
                gains,
                (tr.poses, tr.turns, tr.moved),
                obs,
                world._sense_args,
                world._near,
                world._move_args,
            )
            tr.behaviour[i:end] = 0
            if win >= 0:
                step = world.settle_compiled_move(mv, x, y, heading, win, count, qx, qy)
                innate = int(step.behaviour)
                tr.behaviour[end - 1] = innate
                if step.contact_obj >= 0 or step.captured >= 0:
                    on_contact(end - 1, step)
            else:
                world._pose[0], world._pose[1], world._pose[2] = x, y, heading
            i = end
            continue
        t = turn(world.sense(), innate)
        step = world.step(t)
        tr.poses[i + 1] = world.pose
        tr.turns[i], tr.moved[i] = t, step.moved
        innate = int(step.behaviour)
        tr.behaviour[i] = innate
        if step.contact_obj >= 0 or step.captured >= 0:
            on_contact(i, step)
        i += 1


@jit
def _pairwise_sum(a: FloatArray) -> float:
    """`a.sum()` as NumPy adds up 8 <= len(a) <= 128 doubles: 8 running sums, combined in
    pairs, then the rest in order."""
    n = a.shape[0]
    r0, r1, r2, r3 = a[0], a[1], a[2], a[3]
    r4, r5, r6, r7 = a[4], a[5], a[6], a[7]
    i = 8
    last = n - n % 8
    while i < last:
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    s = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        s += a[i]
        i += 1
    return s


@jit
def avoid_walk(
    span: tuple[int, int],
    pose: tuple[float, float, float],
    world_turn: float,
    gains: tuple[float, float, float, float, FloatArray],
    record: tuple[FloatArray, FloatArray, FloatArray],
    obs: tuple[FloatArray, FloatArray, FloatArray],
    sense_args: tuple[Any, ...],
    near: NDArray[np.int64],
    move_args: tuple[Any, ...],
) -> tuple[int, float, float, float, float, int, int, float, float]:
    """Quiet iterations span[0] .. span[1] - 1 of the avoider from `pose`: `world.sense()` (no
    contact pending), `HueBlindAvoider.turn` with innate 0, `world.step`; returns as `walk`."""
    t, stop = span
    x, y, heading = pose
    mt, avoid, bias, exponent, sin = gains
    poses, turns, moved = record
    distance, hue, contact = obs
    n = distance.shape[0]
    p = np.empty(n)
    while t < stop:
        hr = math.radians(heading)
        kernels.sense(x, y, math.cos(hr), math.sin(hr), -1, distance, hue, contact, *sense_args)
        for k in range(n):
            p[k] = (1.0 - distance[k]) ** exponent
        turn = mt * (-avoid * np.dot(p, sin) / n + bias * _pairwise_sum(p) / n)
        turn = min(max(turn, -mt), mt) if math.isfinite(turn) else 0.0
        mv, x, y, heading, win, count, qx, qy = kernels.turn_and_move(
            x, y, heading, turn, world_turn, near, move_args
        )
        poses[t + 1, 0] = x
        poses[t + 1, 1] = y
        poses[t + 1, 2] = heading
        turns[t] = turn
        moved[t] = mv
        t += 1
        if win >= 0:
            return t, mv, x, y, heading, win, count, qx, qy
    return t, 0.0, x, y, heading, -1, 0, 0.0, 0.0
