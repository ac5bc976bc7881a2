"""Iterations back to back in one compiled call: sense -> brain -> turn -> move -> contacts.

The paper's loop (`world.sense()`, `brain.step(...)`, `world.step(turn)`) needs no Python when the
brain and the world have compiled kernels: `run_span` runs iterations in one numba call, made of the
very kernels the step-by-step path calls (`kernels.sense`, `compiled_quiet.quiet_core` for a quiet
iteration, `compiled_contact.decide` / `apply` for a contact iteration, then `arena.step_jit`:
`World.step`'s turn clamp, heading wrap and `kernels.move`, and `arena.settle_jit` for the contact
resolution and capture), and records what a loop needs (poses, turns, moved distances, behaviours,
the AR-active bits, every contact) into the caller's arrays. It hands back to Python:

- before a contact iteration when the span runs quiet iterations only (`contacts` false: a
  learning pass, whose contact iterations compute eq. (11)'s distances with NumPy's einsum):
  status CONTACT, the caller runs it step by step;
- before an iteration the kernels cannot decide alone (a near-tie, an input the reference step
  rejects, a lesson needing NumPy): status BRAIN, the caller runs it with `brain.step` (which
  falls back to NumPy) and the world's own calls; nothing of that iteration has changed;
- at the end of the span asked for (END).

So a pass gives exactly the trajectory, weights and counts of the step-by-step loop
(tests/run/test_fastloop.py compares them on shipped scenarios, with learning on and off;
tests/run/test_contact_spans.py a contact-heavy evaluation, trace for trace).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from colornav.brain import Brain
from colornav.brain import compiled_contact as cc
from colornav.brain import compiled_kept as ck
from colornav.brain import compiled_quiet as cq
from colornav.jit import jit, jit_inline
from colornav.world import arena, kernels
from colornav.world.arena import World

JIT_DEPENDS = (
    "colornav.world.kernels",
    "colornav.world.arena",
    "colornav.brain.compiled_quiet",
    "colornav.brain.compiled_contact",
    "colornav.brain.compiled_kept",
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

END, BRAIN, CONTACT = 0, 2, 3
"""`run_span`'s status: span done; the next iteration needs the step-by-step brain; the next
iteration is a contact iteration the span does not run."""
EVENT_FIELDS = ("iteration", "object", "sensor", "behaviour", "collision", "captured")
"""The columns of `Record.events`: one row per iteration that ended touching something."""


class Record(NamedTuple):
    """The caller's arrays a span writes: row t + 1 of `poses` the pose after iteration t,
    `turns[t]` the brain's turn, `moved[t]` the distance moved, `behaviour[t]` the step's
    behaviour (the next innate signal), `attract[t]` the sum of `bits[k]` over the AR neurons
    k active, and rows of `events` (EVENT_FIELDS) from row 0 for the contacts."""

    bits: IntArray
    poses: FloatArray
    turns: FloatArray
    moved: FloatArray
    attract: IntArray
    behaviour: NDArray[np.int8]
    events: IntArray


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


def contacts_inside(brain: Brain, learn: bool) -> bool:
    """True when a span runs contact iterations too: the brain's contact kernels, learning off
    (a lesson's eq. (11) distances come from NumPy's einsum, between two compiled calls)."""
    return brain.contact_kernel and not learn


@dataclass
class Span:
    """What `run_span` did: iterations up to `t` (exclusive) are done, `events` rows of
    `Record.events` written; `innate` is the next iteration's reflex signal."""

    t: int
    status: int
    innate: int
    events: int


def run_span(
    brain: Brain,
    world: World,
    learn: bool,
    t: int,
    stop: int,
    record: Record,
    innate: int,
    contacts: bool,
) -> Span:
    """Run iterations t .. stop - 1 of a pass from reflex signal `innate` (call only when
    `available`; with `contacts` false only while quiet: innate 0, see `contacts_inside`)."""
    x, y, heading = (float(v) for v in world._pose)
    if not -180.0 < heading <= 180.0:
        return Span(t, BRAIN, innate, 0)  # a hand-set pose: let World.step wrap it
    n = world.n_sensors
    obs = np.empty(n), np.empty(n), np.empty(n)
    scalars, cargs, no_rows = brain.contact_args()
    sensor, dirty = world.contact_state
    args = (
        (t, stop),
        (x, y, heading),
        (innate, sensor, dirty, contacts, learn),
        world.max_turn,
        tuple(record),
        obs,
        world._near,
        (_sense_args(brain, world), world._move_args, world._settle_args),
        brain.quiet_args(learn),
    )
    got = _run(*args, (scalars, *cargs, no_rows)) if contacts else _run_quiet(*args, scalars)
    end, status, x, y, heading, innate, sensor, dirty, events, *rest = got
    if end > t:
        brain.span_done(end - t, tuple(rest))
        world.set_contact_state((x, y, heading), sensor, dirty)
    return Span(end, status, innate, events)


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
    flags: tuple[int, int, bool, bool, bool],
    max_turn: float,
    record: tuple[Any, ...],
    obs: tuple[FloatArray, FloatArray, FloatArray],
    near: IntArray,
    world_args: tuple[Any, ...],
    quiet: tuple[Any, ...],
    contact_args: tuple[Any, ...],
) -> tuple[Any, ...]:
    """`_loop` with contact iterations inside (see there)."""
    return _loop(span, pose, flags, max_turn, record, obs, near, world_args, quiet, contact_args)


@jit
def _run_quiet(
    span: tuple[int, int],
    pose: tuple[float, float, float],
    flags: tuple[int, int, bool, bool, bool],
    max_turn: float,
    record: tuple[Any, ...],
    obs: tuple[FloatArray, FloatArray, FloatArray],
    near: IntArray,
    world_args: tuple[Any, ...],
    quiet: tuple[Any, ...],
    scalars: tuple[float, int, int, int, float],
) -> tuple[Any, ...]:
    """`_loop` handing every contact iteration back (flags[3] false: a learning pass). The
    contact kernels' arrays are never read then, so empty arrays of their types stand in:
    unboxing their 28 arrays on every call cost more than a short span runs."""
    f8, i8, b1 = np.float64, np.int64, np.bool_
    wiring = (
        np.empty(0, i8), np.empty(0, f8), np.empty(0, f8), np.empty(0, i8),
        np.empty(0, f8), np.empty(0, i8), np.empty((0, 0), f8), np.empty(0, i8),
    )  # fmt: skip
    buffers = (
        np.empty((0, 0), f8), np.empty((0, 0), f8), np.empty(0, b1), np.empty(0, i8),
        np.empty(0, i8), np.empty(0, f8), np.empty(0, f8), np.empty((0, 0), f8),
        np.empty((0, 0), f8), np.empty(0, i8), np.empty(0, i8), np.empty(0, i8),
        np.empty(0, i8), np.empty(0, i8), np.empty(0, i8), np.empty(0, b1), np.empty(0, f8),
        np.empty(0, i8), np.empty(0, f8), np.empty(0, i8), np.empty(0, f8),
    )  # fmt: skip
    stand_in = (scalars, wiring, buffers, np.empty((0, 0), f8))
    return _loop(span, pose, flags, max_turn, record, obs, near, world_args, quiet, stand_in)


@jit_inline
def _loop(
    span: tuple[int, int],
    pose: tuple[float, float, float],
    flags: tuple[int, int, bool, bool, bool],
    max_turn: float,
    record: tuple[Any, ...],
    obs: tuple[FloatArray, FloatArray, FloatArray],
    near: IntArray,
    world_args: tuple[Any, ...],
    quiet: tuple[Any, ...],
    contact_args: tuple[Any, ...],
) -> tuple[Any, ...]:
    """Iterations span[0] .. span[1] - 1 from `pose` (x, y, heading) and `flags` = (innate,
    contact sensor, touching flag, contacts inside, learn); `record` = `Record`, `obs` =
    (distance, hue, contact) scratch; `world_args` the world's fixed kernel arguments
    (`World._sense_args`, `_move_args`, `_settle_args`), `quiet` = `Brain.quiet_args(learn)`,
    `contact_args` = `Brain.contact_args()` flattened. Returns (t, status, x, y, heading,
    innate, contact sensor, touching flag, events, then `Brain.span_done`'s scalars)."""
    t, stop = span
    x, y, heading = pose
    innate, sensor, dirty, inside, learn = flags
    bits, poses, turns, moved_out, attract, behaviour, events = record
    distance, hue, contact = obs
    sense_args, move_args, settle_args = world_args
    scalars, cwiring, cbuf, no_rows = contact_args
    held, since, run, steps, learned = scalars
    wr, st, b = cq.quiet_groups(quiet[0], quiet[1], quiet[2])
    cw, cb = cc.contact_groups(cwiring, cbuf)
    q = st.pi_w.shape[0]
    # winners kept from one quiet iteration to the next, dropped after a contact iteration
    kept = ck.kept_empty(q, wr.windows.shape[1], True)
    turn, column, n_events, status = learned, -1, 0, END
    while t < stop:
        if innate != 0 and not inside:
            status = CONTACT
            break
        # world.sense(): the contact sensor of the last step, if any
        hr = math.radians(heading)
        kernels.sense(x, y, math.cos(hr), math.sin(hr), sensor, distance, hue, contact, *sense_args)
        if innate == 0:
            # brain.step(..., innate=0)
            tq = cq.quiet_core(distance, hue, contact, wr, st, b, kept)
            if tq != tq:
                status = BRAIN
                break
            turn, learned, column = tq, tq, -1
            since = min(since + 1, cc.SINCE_MAX)
        else:
            # brain.step(..., innate=+-1): Brain._contact_step's two compiled calls
            got = (held, since, run, steps, learned)
            if cc.decide((distance, hue, contact), innate, learn, got, quiet, cwiring, cbuf):
                status = BRAIN
                break
            io, fo = cb.iout, cb.fout
            if io[cc.O_MODE] != 0 and io[cc.O_N_COLOUR] > 0 and cw.cipar[cc.I_ABLATION] != 4:
                status = BRAIN  # (11)'s distances come from NumPy's einsum
                break
            if cc.apply((distance, hue), innate, learn, no_rows, quiet, cwiring, cbuf):
                status = BRAIN
                break
            since, run, column = io[cc.O_SINCE], io[cc.O_RUN], io[cc.O_COLUMN]
            held, turn, learned = fo[cc.O_REFLEX_DIR], fo[cc.O_TURN], fo[cc.O_LEARNED_TURN]
            ck.forget(kept)
        steps += 1
        a = np.int64(0)
        for c in range(q):
            if b.out[c] > 0.0:
                a += bits[c]
        attract[t] = a
        # world.step(turn): clamp, wrap, move, then its contacts (arena.step_jit)
        x, y, heading, sensor, innate, dirty, n_events = arena.step_jit(
            t, (x, y, heading), turn, (dirty, n_events), max_turn, near,
            (move_args, settle_args), (poses, moved_out, behaviour, events),
        )  # fmt: skip
        turns[t] = turn
        t += 1
    return (
        t, status, x, y, heading, innate, sensor, dirty, n_events,
        held, since, run, turn, learned, column,
    )  # fmt: skip
