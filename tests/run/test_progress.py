"""Progress where people look (issue 17): plain lines for logs, counts in the bar."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

from colornav.run.progress import BarReport, LineReport
from colornav.run.state import Cursor, Tally
from colornav.scenario import parse_scenario
from tests.helpers.run import MULTI


def _run(stage_index: int, pass_no: int, iteration: int, g: int, coll: int) -> Any:
    cursor = Cursor(stage_index, pass_no, iteration, g, 0, True, False)
    return SimpleNamespace(
        scenario=parse_scenario(MULTI, "m.yaml"),
        cursor=cursor,
        pass_tally=Tally(iterations=iteration, collisions=coll, captures=1),
    )


def test_lines_every_period_and_at_pass_ends() -> None:
    now = [100.0]
    lines: list[str] = []
    report = LineReport(30.0, lines.append, clock=lambda: now[0])
    r = _run(0, 1, 0, 0, 0)
    box = r.scenario.curriculum[0]
    report.stage(r, box, 0)
    now[0] = 110.0
    r.cursor.iteration = r.cursor.global_iteration = 256
    report.tick(r, box)
    assert lines == []  # 10 s: not yet
    now[0] = 140.0
    r.cursor.iteration = r.cursor.global_iteration = 1024
    r.pass_tally.collisions = 12
    report.tick(r, box)
    assert lines == [
        "colornav: stage 1/2 box pass 1/2 iteration 1024/1300 (run 1024/4300): "
        "collisions 12, captures 1 this pass; 26 it/s"  # 1024 iterations in 40 s
    ]
    now[0] = 141.0
    r.cursor.iteration = r.cursor.global_iteration = 1300
    report.pass_end(r, box)  # a pass end always writes, whatever the period
    assert len(lines) == 2 and lines[1].endswith("276 it/s")  # 276 iterations in 1 s


def test_zero_period_writes_at_pass_ends_only() -> None:
    lines: list[str] = []
    report = LineReport(0.0, lines.append, clock=lambda: 5.0)
    r = _run(1, 1, 512, 3112, 3)
    stage = r.scenario.curriculum[1]
    report.stage(r, stage, 1)
    report.tick(r, stage)
    assert lines == []
    report.pass_end(r, stage)
    assert lines[0].startswith("colornav: stage 2/2 open pass 1/1 iteration 512/1700 ")
    assert lines[0].endswith("- it/s")  # no time passed: no rate


class _Bar:
    def __init__(self) -> None:
        self.calls: list[tuple[str, dict[str, Any]]] = []

    def add_task(self, description: str, **kw: Any) -> int:
        self.calls.append(("add", {"description": description, **kw}))
        return 1

    def update(self, task: int, **kw: Any) -> None:
        self.calls.append(("update", kw))


def test_bar_shows_the_pass_and_counts() -> None:
    bar = _Bar()
    report = BarReport(bar)
    r = _run(0, 2, 256, 1556, 4)
    box = r.scenario.curriculum[0]
    report.stage(r, box, 0)
    report.tick(r, box)
    add, upd = bar.calls
    assert add[1]["total"] == 2600 and add[1]["completed"] == 1300 + 256
    assert upd[1]["description"] == "1/2 box pass 2/2: collisions 4, captures 1"
    assert upd[1]["completed"] == 1556
