"""The bookkeeping of `colornav train`'s loop (colornav.run.training): what one stage's iterations
leave in the run (tallies, the pass's trajectory spool, events.csv rows, the cursor), whether
an iteration ran step by step or inside a compiled span of quiet iterations (colornav.run.fastloop).

A span runs iterations back to back in one numba call until the next boundary at which the loop
writes something (a metrics window row, a progress tick, a checkpoint, the end of the pass) or
until a contact or the brain hands back; its quiet iterations are booked with the same bits as
one at a time (behaviour 0, no event, `Tally.add_steps`), the iteration that touched something
exactly as a step-by-step one. tests/run/test_spans.py compares whole run folders both ways.
"""

from __future__ import annotations

import numpy as np

from colornav.run import fastloop
from colornav.run.context import Run, object_table
from colornav.run.state import cell_of
from colornav.scenario import StageSpec
from colornav.world.arena import StepResult, World

PROGRESS_TICK = 256
"""Iterations between progress-bar updates; also the longest span, so a stop request (seen
when the compiled call returns) waits at most that many iterations (a few milliseconds)."""


def span_stop(r: Run, stage: StageSpec) -> int:
    """Where a span must end: the pass's next iteration boundary at which the loop writes
    something (a window row, a progress tick, a checkpoint) or the end of the pass. A signal
    is seen when the compiled call returns, so the tick also bounds how long a stop waits."""
    c = r.cursor
    i, w = c.iteration, r.window_size
    stop = min(stage.iterations, (i // w + 1) * w, (i // PROGRESS_TICK + 1) * PROGRESS_TICK)
    if r.checkpoint_every > 0:
        stop = min(stop, i + r.checkpoint_every - c.global_iteration % r.checkpoint_every)
    return stop


class StageBook:
    """One stage's iterations as the run records them (tallies, trajectory, events.csv, cursor),
    whether they ran one by one (`step`) or in a compiled span (`span`)."""

    def __init__(self, r: Run, world: World, stage: StageSpec) -> None:
        self.r, self.world, self.stage = r, world, stage
        self.ids, self.classes, self.behaviours = object_table(world)
        self.cell = 2.0 * r.scenario.robot.radius  # cells_visited grid: one robot diameter
        self.spans = fastloop.available(r.brain, world)
        self.one_step = False  # the next iteration needs `brain.step` (the kernel left it)
        if self.spans:
            # What `fastloop.run_quiet` records, for at most PROGRESS_TICK iterations a span.
            self.poses = np.empty((PROGRESS_TICK + 1, 3), dtype=np.float64)
            self.turns = np.empty(PROGRESS_TICK, dtype=np.float64)
            self.moved = np.empty(PROGRESS_TICK, dtype=np.float64)
            self.attract = np.empty(PROGRESS_TICK, dtype=np.int64)
            self.bits = np.zeros(r.brain.params.columns, dtype=np.int64)  # AR bits: unused

    def targets_left(self) -> int:
        alive = self.world.alive
        return int(sum(1 for i, b in enumerate(self.behaviours) if b > 0 and alive[i]))

    def step(self, step: StepResult) -> None:
        """Book iteration `r.cursor.iteration`, which has just ended with `step`."""
        r, c = self.r, self.r.cursor
        assert r.record is not None
        iteration = c.iteration
        c.innate = int(step.behaviour)
        x, y, heading = self.world.pose.tolist()  # Python floats
        captured = step.captured >= 0
        here = cell_of(x, y, self.cell)
        for t in (r.window, r.pass_tally):
            t.add(c.innate, step.collision, captured, step.moved, here)
        r.record.add(x, y, heading)
        if step.collision:
            r.record.collisions.append(iteration)
        if captured:
            r.record.captures.append(iteration)
            r.record.capture_ids.append(self.ids[step.captured])
        obj = step.contact_obj if step.contact_obj >= 0 else step.captured
        if obj >= 0:
            r.events.write(
                {
                    "global_iteration": c.global_iteration,
                    "stage": self.stage.name,
                    "pass": c.pass_no,
                    "iteration": iteration,
                    "x": x,
                    "y": y,
                    "object": self.ids[obj],
                    "class": self.classes[obj],
                    "behaviour": self.behaviours[obj],
                    "sensor": int(step.contact_sensor),
                    "collision": bool(step.collision),
                    "captured": captured,
                }
            )
        c.iteration, c.global_iteration = iteration + 1, c.global_iteration + 1

    def span(self) -> int:
        """Run the next iterations while quiet, up to `span_stop` (call only when the world is
        quiet and the innate signal 0), and book them; return how many ran."""
        r, c = self.r, self.r.cursor
        stop = span_stop(r, self.stage)
        assert r.record is not None
        span = fastloop.run_quiet(
            r.brain,
            self.world,
            True,
            0,
            stop - c.iteration,
            self.poses,
            self.turns,
            self.moved,
            self.attract,
            self.bits,
        )
        # Iterations before a touch are quiet: behaviour 0, no event, the pose rows the span
        # wrote; Tally.add_steps counts them with the bits of `add` one at a time.
        n = span.t - (span.step is not None)
        if n:
            rows, moved = self.poses[1 : n + 1], self.moved[:n]
            zeros = np.zeros(n, dtype=np.int8)
            for t in (r.window, r.pass_tally):
                t.add_steps(zeros, 0, 0, moved, rows[:, 0], rows[:, 1], self.cell)
            add = r.record.add
            for x, y, heading in rows.tolist():
                add(x, y, heading)
            c.innate = 0
            c.iteration += n
            c.global_iteration += n
        if span.step is not None:  # the last iteration touched something: book it as `step`
            self.step(span.step)
        self.one_step = span.status == fastloop.BRAIN
        return span.t
