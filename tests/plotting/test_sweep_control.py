"""Issue 17 item 9 for plot-sweep: short windows merged as in `colornav plot`, and the untrained
control's eval drawn as a flat dashed line per setting."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from colornav.plotting.sweep import Setting, control_level, curves
from colornav.run import rundir

HEAD = "kind,stage,stage_index,pass,global_iteration,iteration,iterations,collisions,captures,"
HEAD += "attractive_contacts,repulsive_contacts,targets_left"


def _run(base: Path, name: str, collisions: tuple[int, int, int]) -> str:
    """A run folder whose one 600-iteration pass has windows of 500 + 100, then a pass of 500."""
    d = base / name
    d.mkdir(parents=True)
    (d / rundir.META).write_text(json.dumps({"window": 500}))
    a, b, c = collisions
    rows = [
        f"window,s,0,1,500,500,500,{a},0,0,{a},0",
        f"window,s,0,1,600,600,100,{b},0,0,{b},0",
        f"window,s,0,2,1100,500,500,{c},0,0,{c},0",
    ]
    (d / rundir.METRICS).write_text("\n".join([HEAD, *rows]) + "\n")
    return name


def test_curves_merge_a_pass_short_last_window(tmp_path: Path) -> None:
    s = Setting("sc", ())
    s.rows = [
        {"run_dir": _run(tmp_path, "r0", (5, 7, 1))},
        {"run_dir": _run(tmp_path, "r1", (0, 6, 0))},
    ]
    x, y = curves(tmp_path, s, "collisions")
    assert list(x) == [600, 1100]  # two points, not 500, 600, 1100
    np.testing.assert_allclose(y, [[20.0, 2.0], [10.0, 0.0]])  # 12/600, 1/500; 6/600, 0/500


def test_control_level_is_the_median_over_seeds() -> None:
    s = Setting("sc", ())
    s.rows = [{"eval_control_collisions_per_1000": v} for v in ("4.0", "10.0", "6.0")]
    assert control_level(s, "collisions") == 6.0
    assert control_level(s, "captures") is None  # no such column: no line
