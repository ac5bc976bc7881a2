"""The bookkeeping of `colornav train`'s loop (colornav.run.training): what the iterations of a
`Driver.run` (colornav.run.driver) leave in the run: tallies, the pass's trajectory spool,
events.csv rows, the cursor.

The loop runs up to the next boundary at which it writes something (a metrics window row, a
progress tick, a checkpoint, the end of the pass), so a trace never crosses one; its iterations
are booked with the same bits whichever way the driver ran them (a compiled span or step by
step; `Tally.add_steps` counts as `Tally.add` one at a time). tests/run/test_spans.py compares
whole run folders both ways.
"""

from __future__ import annotations

from colornav.run.context import Run, object_table
from colornav.run.driver import FloatArray, Trace
from colornav.run.state import ObjectInfo
from colornav.scenario import StageSpec
from colornav.world.arena import StepResult, World

PROGRESS_TICK = 256
"""Iterations between progress-bar updates; also the longest trace, so a stop request (seen
after each step and when a compiled span returns) waits at most that many iterations."""


def next_boundary(r: Run, stage: StageSpec) -> int:
    """The pass's next iteration boundary at which the loop writes something (a window row, a
    progress tick, a checkpoint) or the end of the pass."""
    c = r.cursor
    i, w = c.iteration, r.window_size
    stop = min(stage.iterations, (i // w + 1) * w, (i // PROGRESS_TICK + 1) * PROGRESS_TICK)
    if r.checkpoint_every > 0:
        stop = min(stop, i + r.checkpoint_every - c.global_iteration % r.checkpoint_every)
    return stop


class StageBook:
    """One stage's iterations as the run records them (tallies, trajectory, events.csv, cursor)."""

    def __init__(self, r: Run, world: World, stage: StageSpec) -> None:
        self.r, self.world, self.stage = r, world, stage
        self.ids, self.classes, self.behaviours = object_table(world)
        self.cell = 2.0 * r.scenario.robot.radius  # cells_visited grid: one robot diameter
        self.objects = ObjectInfo(self.ids, self.classes)

    def targets_left(self) -> int:
        alive = self.world.alive
        return int(sum(1 for i, b in enumerate(self.behaviours) if b > 0 and alive[i]))

    def book(self, tr: Trace, innate: int) -> None:
        """Book the `tr.n` iterations from `r.cursor.iteration` on; `innate` is the driver's
        signal for the next one."""
        r, c = self.r, self.r.cursor
        assert r.record is not None
        n = tr.n
        if n == 0:
            return
        for t in (r.window, r.pass_tally):
            t.add_trace(tr, self.cell)
            t.add_contacts(tr.contacts, self.objects)
        add = r.record.add
        for x, y, heading in tr.after.tolist():
            add(x, y, heading)
        for i, step in tr.contacts:
            self._event(c.iteration + i, c.global_iteration + i, tr.poses[i + 1], step)
        c.innate = innate
        c.iteration += n
        c.global_iteration += n

    def _event(
        self, iteration: int, global_iteration: int, pose: FloatArray, step: StepResult
    ) -> None:
        """An iteration that touched or captured something: the pass's lists, an events.csv row."""
        r = self.r
        assert r.record is not None
        x, y, _heading = pose.tolist()  # Python floats
        captured = step.captured >= 0
        if step.collision:
            r.record.collisions.append(iteration)
        if captured:
            r.record.captures.append(iteration)
            r.record.capture_ids.append(self.ids[step.captured])
        obj = step.contact_obj if step.contact_obj >= 0 else step.captured
        r.events.write(
            {
                "global_iteration": global_iteration,
                "stage": self.stage.name,
                "pass": r.cursor.pass_no,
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
