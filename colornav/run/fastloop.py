"""Quiet iterations back to back in one compiled call: sense -> brain -> turn -> move.

Between two contacts the paper's loop (`world.sense()`, `brain.step(...)`, `world.step(turn)`)
needs no Python: no learning, no capture, no contact to resolve. `run_quiet` runs such
iterations in one numba call, made of the very kernels the step-by-step path calls
(`kernels.sense`, `compiled_quiet.quiet_core`, `kernels.move`) plus the turn clamp and the
heading wrap of `World.step`, and records what a loop needs (poses, turns, moved distances, the
AR-active bits) into the caller's arrays. It hands back to Python:

- after an iteration whose move touched something: the caller finishes that step with
  `World.settle_compiled_move` (contact resolution, capture) and runs the contact iterations
  that follow step by step;
- before an iteration the brain kernel cannot decide alone (a near-tie): the caller runs that
  iteration with `brain.step` (which falls back to NumPy) and the world's own calls;
- at the end of the span asked for.

So a pass gives exactly the trajectory, weights and counts of the step-by-step loop
(tests/run/test_fastloop.py compares them on shipped scenarios, with learning on and off).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.brain import Brain
from colornav.brain import compiled_quiet as cq
from colornav.jit import jit
from colornav.world import kernels
from colornav.world.arena import StepResult, World

JIT_DEPENDS = ("colornav.world.kernels", "colornav.brain.compiled_quiet")

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

END, TOUCH, BRAIN = 0, 1, 2
"""`run_quiet`'s status: span done; the last iteration's move touched something; the next
iteration needs the step-by-step brain."""


# What a span replaces; a subclass or a patched method (instrumentation) must run as written.
_REPLACED = (
    (World, "sense", World.sense),
    (World, "step", World.step),
    (Brain, "step", Brain.step),
)


def available(brain: Brain, world: World) -> bool:
    """True when both sides have the compiled quiet path (numba kernels, supported options) and
    run colornav's own `World.sense`, `World.step` and `Brain.step`, which the span replaces."""
    for obj, cls in ((world, World), (brain, Brain)):
        for owner, name, original in _REPLACED:
            if owner is cls and getattr(type(obj), name) is not original:
                return False
    # The kernel's heading wrap is exact for |heading + turn| <= 360 (World.step wraps anything).
    return brain.quiet_kernel and world.kernel == "numba" and world.max_turn <= 180.0


@dataclass
class Span:
    """What `run_quiet` did: iterations up to `t` (exclusive) are done; `step` is the StepResult
    of iteration t - 1 when it touched something (status TOUCH), else None."""

    t: int
    status: int
    step: StepResult | None


def run_quiet(
    brain: Brain,
    world: World,
    learn: bool,
    t: int,
    stop: int,
    poses: FloatArray,
    turns: FloatArray,
    moved: FloatArray,
    attract: IntArray,
    bits: IntArray,
) -> Span:
    """Run iterations t.. stop - 1 of a pass while they are quiet (call only when `world.quiet`,
    the innate signal is 0 and `available`). Row t + 1 of `poses` gets the pose after iteration
    t; `turns[t]` the brain's turn, `moved[t]` the distance moved, `attract[t]` the sum of
    `bits[k]` over the AR neurons k active in the iteration (as run_pass records them)."""
    x, y, heading = (float(v) for v in world._pose)
    if not -180.0 < heading <= 180.0:
        return Span(t, BRAIN, None)  # a hand-set pose: let World.step wrap it
    n = world.n_sensors
    obs = np.empty(n), np.empty(n), np.empty(n)
    record = bits, poses, turns, moved, attract
    end, status, mv, x, y, heading, win, count, qx, qy, turn = _run(
        (t, stop),
        (x, y, heading),
        world.max_turn,
        record,
        obs,
        world._near,
        _sense_args(brain, world),
        world._move_args,
        *brain.quiet_args(learn),
    )
    if end > t:
        brain.quiet_done(end - t, turn)
    if status == TOUCH:
        return Span(end, status, world.settle_compiled_move(mv, x, y, heading, win, count, qx, qy))
    if end > t:
        world._pose[0], world._pose[1], world._pose[2] = x, y, heading
    return Span(end, status, None)


def _sense_args(brain: Brain, world: World) -> tuple[Any, ...]:
    """The world's sense arguments with its hue table as the brain reads it (`Brain.read_hue`:
    the hue_blind ablation, D37), so the span senses what `brain.step` would be given."""
    if not brain.hue_blind:
        return world._sense_args
    table = world._edge_hue
    read = brain.read_hue(table)
    return tuple(read if a is table else a for a in world._sense_args)


@jit
def _run(
    span: tuple[int, int],
    pose: tuple[float, float, float],
    max_turn: float,
    record: tuple[IntArray, FloatArray, FloatArray, FloatArray, IntArray],
    obs: tuple[FloatArray, FloatArray, FloatArray],
    near: IntArray,
    sense_args: tuple[Any, ...],
    move_args: tuple[Any, ...],
    wiring: tuple[Any, ...],
    state: tuple[Any, ...],
    buf: tuple[Any, ...],
) -> tuple[int, int, float, float, float, float, int, int, float, float, float]:
    """Iterations span[0] .. span[1] - 1 from `pose` (x, y, heading); `record` = (bits, poses,
    turns, moved, attract) of `run_quiet`, `obs` = (distance, hue, contact) scratch; the world's
    fixed kernel arguments `World._sense_args` / `_move_args` and the brain's
    `Brain.quiet_args`, each as the tuple its owner prepared."""
    t, stop = span
    x, y, heading = pose
    bits, poses, turns, moved_out, attract = record
    distance, hue, contact = obs
    wr, st, b = cq.quiet_groups(wiring, state, buf)
    q = st.pi_w.shape[0]
    turn = 0.0
    while t < stop:
        # world.sense(): no contact is pending, so the contact sensor is -1
        hr = math.radians(heading)
        kernels.sense(x, y, math.cos(hr), math.sin(hr), -1, distance, hue, contact, *sense_args)
        # brain.step(..., innate=0)
        turn = cq.quiet_core(distance, hue, contact, wr, st, b)
        if turn != turn:
            return t, BRAIN, 0.0, x, y, heading, -1, 0, 0.0, 0.0, turn
        a = np.int64(0)
        for c in range(q):
            if b.out[c] > 0.0:
                a += bits[c]
        attract[t] = a
        # world.step(turn): clamp, wrap_deg (exact: |heading + turn| <= 360), move
        tc = min(max(turn, -max_turn), max_turn)
        hd = heading + tc
        if hd > 180.0:
            hd -= 360.0
        elif hd <= -180.0:
            hd += 360.0
        hr = math.radians(hd)
        mv, x, y, win, count, qx, qy = kernels.move(
            x, y, math.cos(hr), math.sin(hr), near, *move_args
        )
        heading = hd
        poses[t + 1, 0] = x
        poses[t + 1, 1] = y
        poses[t + 1, 2] = heading
        turns[t] = turn
        moved_out[t] = mv
        t += 1
        if win >= 0:
            return t, TOUCH, mv, x, y, heading, win, count, qx, qy, turn
    return t, END, 0.0, x, y, heading, -1, 0, 0.0, 0.0, turn
