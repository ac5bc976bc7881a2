"""How `train` and `resume` show their progress on stderr (stdout stays for the run's path).

- In a terminal, `BarReport`: a rich bar per stage whose description shows the pass and the
  pass's running collision and capture counts.
- Elsewhere (nohup, SLURM and CI logs), `LineReport`: one plain line at the end of every pass
  and every `every` seconds in between:

      colornav: stage 2/5 wide-ring pass 1/3 iteration 1536/3000 (run 4536/25800):
      collisions 12, captures 0 this pass; 2150 it/s

  (one line; `it/s` over the iterations since the previous line).

The loop calls `stage(r, stage, index)` when a stage starts, `tick(r, stage)` at every
PROGRESS_TICK boundary and `pass_end(r, stage)` after a pass's last row. The reports only read
the run's cursor and tallies: they change nothing a run folder holds.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any, Protocol

from colornav.scenario import StageSpec


class RunView(Protocol):
    """What a report reads of colornav.run.context.Run."""

    scenario: Any
    cursor: Any
    pass_tally: Any


class Report(Protocol):
    def stage(self, r: RunView, stage: StageSpec, index: int) -> None: ...

    def tick(self, r: RunView, stage: StageSpec) -> None: ...

    def pass_end(self, r: RunView, stage: StageSpec) -> None: ...


def _counts(r: RunView) -> str:
    t = r.pass_tally
    return f"collisions {t.collisions}, captures {t.captures}"


class BarReport:
    """A rich Progress: one task per stage, its description the pass and the running counts."""

    def __init__(self, progress: Any) -> None:
        self.p = progress
        self.task: Any = None
        self.label = ""

    def stage(self, r: RunView, stage: StageSpec, index: int) -> None:
        c = r.cursor
        done = (c.pass_no - 1) * stage.iterations + (c.iteration if c.pass_open else 0)
        self.label = f"{index + 1}/{len(r.scenario.curriculum)} {stage.name}"
        self.task = self.p.add_task(
            self._text(r, stage), total=stage.iterations * stage.repeat, completed=done
        )

    def _text(self, r: RunView, stage: StageSpec) -> str:
        return f"{self.label} pass {r.cursor.pass_no}/{stage.repeat}: {_counts(r)}"

    def tick(self, r: RunView, stage: StageSpec) -> None:
        c = r.cursor
        done = (c.pass_no - 1) * stage.iterations + c.iteration
        self.p.update(self.task, completed=done, description=self._text(r, stage))

    def pass_end(self, r: RunView, stage: StageSpec) -> None:
        self.tick(r, stage)


class LineReport:
    """Plain lines (see the module) through `write`, at pass ends and every `every` seconds."""

    def __init__(
        self,
        every: float,
        write: Callable[[str], None],
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.every, self.write, self.clock = float(every), write, clock
        self.index = 0
        self.last_time = clock()
        self.last_iteration: int | None = None

    def stage(self, r: RunView, stage: StageSpec, index: int) -> None:
        self.index = index
        if self.last_iteration is None:  # the first stage of this process (a resume: midway)
            self.last_iteration = r.cursor.global_iteration

    def tick(self, r: RunView, stage: StageSpec) -> None:
        if self.every > 0 and self.clock() - self.last_time >= self.every:
            self._line(r, stage)

    def pass_end(self, r: RunView, stage: StageSpec) -> None:
        self._line(r, stage)

    def _line(self, r: RunView, stage: StageSpec) -> None:
        c, now = r.cursor, self.clock()
        g = c.global_iteration
        total = sum(st.iterations * st.repeat for st in r.scenario.curriculum)
        elapsed = now - self.last_time
        ran = g - (self.last_iteration if self.last_iteration is not None else g)
        rate = f"{ran / elapsed:.0f} it/s" if elapsed > 0 else "- it/s"
        self.write(
            f"colornav: stage {self.index + 1}/{len(r.scenario.curriculum)} {stage.name} "
            f"pass {c.pass_no}/{stage.repeat} iteration {c.iteration}/{stage.iterations} "
            f"(run {g}/{total}): {_counts(r)} this pass; {rate}"
        )
        self.last_time, self.last_iteration = now, g


def _stderr_line(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def make_report(bar: Any, log_every: float | None) -> Report | None:
    """The run's report: on a rich Progress `bar` (context.progress_bar), else lines every
    `log_every` seconds on stderr (None: no report)."""
    if bar is not None:
        return BarReport(bar)
    return None if log_every is None else LineReport(log_every, _stderr_line)
