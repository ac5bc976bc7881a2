"""The pass driver: the paper's loop, sense -> brain -> turn -> move, for every caller.

One iteration (architecture.md; equations (1)-(14) run inside `brain.step`):

    obs    = world.sense()                                            # distance / hue / contact
    turn   = brain.step(obs.distance, obs.hue, obs.contact, innate)   # reasoning, learning
    step   = world.step(turn)                                         # clamp, turn, move, touch
    innate = step.behaviour                                           # the next step's reflex

`Driver.run(n)` runs the next `n` iterations of a pass and leaves what they did in its `Trace`:
poses, turns, distances moved, behaviours, the AR bits, and the StepResult of every iteration that
touched something. Those three calls need no Python when the brain and the world have the
compiled path (`fastloop.available`): iterations run back to back in one compiled call
(`fastloop.run_span`) with the same bits as step by step (tests/run/test_fastloop.py,
tests/run/test_spans.py, tests/run/test_contact_spans.py): quiet stretches always, and contact
iterations too when learning is off (`fastloop.contacts_inside`; a lesson's eq. (11) needs NumPy).

Who drives what:
- `train` (colornav.run.training) runs up to its next boundary (a metrics window row, a progress
  tick, a checkpoint, the pass's end), books the trace (colornav.run.book), writes what is due;
  a stop request ends a `run` early (`halt`, asked after every step and every span);
- `eval` (colornav.run.evaluate) counts each trace in the pass's Tally;
- `reproduce` (colornav.reproduce.protocol.run_pass) runs a whole pass into one trace;
- the Gymnasium env (colornav.envs): `ColorNavEnv.drive` runs a brain's steps of an episode
  (what `colornav baseline`'s `paper` agent uses), stopping at the episode's end (`halt`);
  `ColorNavEnv.step` is one iteration whose turn comes from an agent outside, so it calls
  `world.step` itself, and `PaperAgent.act` turns with `decide`, the brain half of an iteration.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from colornav.brain import Brain
from colornav.run import fastloop
from colornav.world.arena import Observation, StepResult, World

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _events(size: int) -> IntArray:
    """Room for `size` rows of `fastloop.Record.events`."""
    return np.empty((size, len(fastloop.EVENT_FIELDS)), dtype=np.int64)


def decide(brain: Brain, obs: Observation, innate: int, learn: bool) -> float:
    """The brain half of one iteration: the turn (degrees) for `obs` and the innate signal."""
    return brain.step(obs.distance, obs.hue, obs.contact, innate, learn=learn)


@dataclass
class Trace:
    """The iterations of one `Driver.run`: row i describes the i-th iteration it ran.

    `poses[0]` is the pose before the first, `poses[i + 1]` the pose after iteration i; `turns`
    the brain's turns (before the world's clamp), `moved` the distances moved, `behaviour` each
    step's StepResult.behaviour (+1 attractive, -1 repulsive contact, 0 none), `attract` the sum
    of `bits[k]` over the AR neurons k active in the iteration (0 without bits). `contacts` holds
    (i, StepResult) of every iteration that touched or captured something, in order.
    """

    poses: FloatArray
    turns: FloatArray
    moved: FloatArray
    behaviour: NDArray[np.int8]
    attract: IntArray
    n: int = 0
    contacts: list[tuple[int, StepResult]] = field(default_factory=list)
    collisions: int = 0
    captures: int = 0
    events: IntArray = field(default_factory=lambda: _events(0))  # the spans' scratch

    @classmethod
    def empty(cls, size: int) -> Trace:
        return cls(
            poses=np.empty((size + 1, 3), dtype=np.float64),
            turns=np.empty(size, dtype=np.float64),
            moved=np.empty(size, dtype=np.float64),
            behaviour=np.zeros(size, dtype=np.int8),
            attract=np.zeros(size, dtype=np.int64),
            events=_events(size),
        )

    @property
    def after(self) -> FloatArray:
        """Poses after each iteration run, (n, 3)."""
        return self.poses[1 : self.n + 1]


class Driver:
    """Drives `brain` in `world` (learning or not), `size` iterations at most per `run`.

    With `bits` (one int64 per AR neuron) each iteration's `attract` is recorded (reproduce's
    reactive captures need it); without, it stays 0. `innate` is the reflex signal the next
    iteration starts with: 0 at a pass's start, a checkpoint's cursor on a resume (`begin`).
    """

    def __init__(
        self,
        brain: Brain,
        world: World,
        learn: bool,
        size: int,
        bits: IntArray | None = None,
    ) -> None:
        self.brain, self.world, self.learn = brain, world, learn
        self.trace = Trace.empty(size)
        self.with_ar = bits is not None
        self.bits = bits if bits is not None else np.zeros(brain.params.columns, dtype=np.int64)
        self.spans = fastloop.available(brain, world)
        self.contacts = fastloop.contacts_inside(brain, learn)
        self.record = fastloop.Record(
            self.bits,
            self.trace.poses,
            self.trace.turns,
            self.trace.moved,
            self.trace.attract,
            self.trace.behaviour,
            self.trace.events,
        )
        self.innate = 0
        self.brain_next = False  # the next iteration needs `brain.step` (a span handed it back)

    def begin(self, innate: int = 0) -> None:
        """Start (or go on with) a pass whose next iteration gets the reflex signal `innate`."""
        self.innate, self.brain_next = int(innate), False

    def run(self, n: int, halt: Callable[[], bool] | None = None) -> Trace:
        """Run the pass's next `n` iterations (at most `size`), or fewer once `halt()` is true
        (asked after every step and every span); return the trace (also `self.trace`)."""
        brain, world, tr = self.brain, self.world, self.trace
        tr.n, tr.collisions, tr.captures = 0, 0, 0
        tr.contacts.clear()
        tr.poses[0] = world.pose
        i = 0
        while i < n:
            if self.spans and not self.brain_next and (self.innate == 0 or self.contacts):
                # --- iterations in one compiled call -----------------------------------------
                span = fastloop.run_span(
                    brain, world, self.learn, i, n, self.record, self.innate, self.contacts
                )
                for row in tr.events[: span.events].tolist():
                    it, obj, sensor, code, collision, captured = row
                    moved = float(tr.moved[it])
                    step = StepResult(obj, sensor, code, collision != 0, captured, moved)
                    tr.contacts.append((it, step))
                    tr.collisions += collision
                    tr.captures += captured >= 0
                self.innate = span.innate
                self.brain_next = span.status == fastloop.BRAIN
                ran, i = span.t > i, span.t
                if not ran:
                    continue  # the next iteration runs step by step
            else:
                # --- one iteration step by step ------------------------------------------------
                obs = world.sense()
                turn = decide(brain, obs, self.innate, self.learn)
                tr.attract[i] = self._attract()
                step = world.step(turn)
                tr.poses[i + 1] = world.pose
                tr.turns[i] = turn
                tr.moved[i] = step.moved
                self._settled(i, step)
                self.brain_next = False
                i += 1
            if halt is not None and halt():
                break
        tr.n = i
        return tr

    def _settled(self, i: int, step: StepResult) -> None:
        """Record iteration i's end: its behaviour (the next innate signal) and any contact."""
        tr = self.trace
        self.innate = int(step.behaviour)
        tr.behaviour[i] = self.innate
        if step.contact_obj >= 0 or step.captured >= 0:
            tr.contacts.append((i, step))
            tr.collisions += int(step.collision)
            tr.captures += int(step.captured >= 0)

    def _attract(self) -> int:
        if not self.with_ar:
            return 0
        ar = self.brain.last_ar()
        return 0 if ar is None else int(self.bits[ar > 0.0].sum())
