"""Issue 14, resume: it validates everything it will use before it touches a file.

Tampered trajectory arrays, meta.json fields, a robot pose outside the arena or inside an object,
a captured wall, an edited events.csv, a finished pass's deleted trajectory, a checkpoint.npz that
is a folder: each is refused with exit 2, one line naming the file, and the folder byte for byte as
it was (the logs were cut first, before; the robot drove off to y = -953; DONE was written).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.store import npz
from colornav.store.npz import load_npz
from tests.helpers.reliability import assert_same_results
from tests.helpers.reliability_v2 import TWO_PASSES, refuse_resume, train_stopped

# The tiny corridor with a rock below the robot's path (its disc passes 0.5 above it).
OBSTACLE = TWO_PASSES.replace(
    "        - {id: target",
    "        - {id: rock, class: wall, circle: {center: [10, 1], radius: 0.5}}\n"
    "        - {id: target",
)


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("v2resume")
    return {
        "pass1": train_stopped(base / "pass1", 70, OBSTACLE),  # in pass 1, target captured
        "pass2": train_stopped(base / "pass2", 150),  # stopped in pass 2: pass 1 is finished
        "reference": train_stopped(base / "reference", None),
        "reference-obstacle": train_stopped(base / "reference-obstacle", None, OBSTACLE),
    }


def _copy(runs: dict[str, Path], which: str, tmp: Path) -> tuple[Path, Path]:
    run = tmp / which
    shutil.copytree(runs[which], run)
    return run, rundir.list_checkpoints(run)[-1][1]


def _arrays(change: Callable[[dict[str, np.ndarray]], None]) -> Callable[[Path], None]:
    def damage(ckpt: Path) -> None:
        a = load_npz(ckpt)
        change(a)
        npz.save_npz_reproducible(ckpt, a)

    return damage


def _put(key: str, value: Any) -> Callable[[Path], None]:
    def change(a: dict[str, np.ndarray]) -> None:
        a[key] = value(a[key]) if callable(value) else value

    return _arrays(change)


def _pose(x: float | None = None, y: float | None = None, h: float | None = None) -> Any:
    def edit(p: np.ndarray) -> np.ndarray:
        p = p.copy()
        for i, v in enumerate((x, y, h)):
            if v is not None:
                p[i] = v
        return p

    return edit


# Objects of OBSTACLE's world: rock, target, the arena's walls. By iteration 70 the target is
# captured (the run's pass counts one capture), which the checks below rely on.
def _alive(rock: bool, target: bool, walls: bool) -> Callable[[Path], None]:
    return _put("world/alive", np.array([rock, target, walls]))


CHECKPOINT_DAMAGE: dict[str, Callable[[Path], None]] = {
    # tampered trajectory event arrays of the open pass
    "traj-nan": _put("run/traj/collision_iterations", np.array([np.nan])),
    "traj-0d": _put("run/traj/capture_iterations", np.array(5, dtype=np.int64)),
    "traj-strings": _put("run/traj/collision_iterations", np.array(["a", "b"])),
    "traj-future": _put("run/traj/collision_iterations", np.array([10_000], dtype=np.int64)),
    # found by reliability/test_v2_fuzz: a repeated collision iteration was accepted, and the
    # resumed pass's trajectory file then differed from the run left alone
    "traj-repeated": _put("run/traj/collision_iterations", lambda a: np.repeat(a, 2)),
    "traj-negative": _put("run/traj/collision_iterations", np.array([-1], dtype=np.int64)),
    "traj-ids-wrong": _put("run/traj/capture_ids", np.array(["rock"])),
    "traj-ids-missing": _put("run/traj/capture_ids", np.array([], dtype=np.str_)),
    "cells-1d": _put("run/window/cells", np.arange(4, dtype=np.int64)),
    "cells-float": _put("run/pass/cells", np.zeros((1, 2), dtype=np.float64)),
    # found by the full-size reliability/test_v2_fuzz: a visited cell moved far outside the
    # arena was accepted, and the resumed pass counted one cell more than the run left alone
    "cells-outside": _put("run/pass/cells", lambda a: a + np.array([0, 458], dtype=a.dtype)),
    "cells-negative": _put("run/window/cells", np.array([[-1, 0]], dtype=np.int64)),
    # the world state: a pose the robot cannot be in, objects that cannot be captured
    "pose-below-arena": _put("world/pose", _pose(y=-953.0)),
    "pose-past-arena": _put("world/pose", _pose(x=19.9)),
    "pose-inside-rock": _put("world/pose", _pose(x=10.0, y=1.2)),
    "pose-heading": _put("world/pose", _pose(h=1e9)),
    "pose-float32": _put("world/pose", lambda p: p.astype(np.float32)),
    "alive-floats": _put("world/alive", lambda a: a.astype(np.float64) * np.nan),
    "alive-captured-rock": _alive(False, False, True),
    "alive-captured-walls": _alive(True, False, False),
    "alive-target-revived": _alive(True, True, True),
    "alive-too-long": _put("world/alive", np.ones(5, dtype=bool)),
    "contact-sensor-float": _put("world/contact_sensor", np.array([0.5])),
    # run state fields that parse but do not add up
    "trajectory-bytes": _arrays(
        lambda a: a.__setitem__(
            "run/state_json",
            np.array(json.dumps({**json.loads(str(a["run/state_json"])), "trajectory_bytes": 12})),
        )
    ),
}


@pytest.mark.parametrize("name", sorted(CHECKPOINT_DAMAGE))
def test_resume_refuses_tampered_state_before_cutting(
    runs: dict[str, Path], tmp_path: Path, name: str
) -> None:
    run, ckpt = _copy(runs, "pass1", tmp_path)
    CHECKPOINT_DAMAGE[name](ckpt)
    refuse_resume(run, [str(ckpt), str(run)])


META_DAMAGE: dict[str, Callable[[dict[str, Any]], None]] = {
    "seed-deleted": lambda m: m.pop("seed"),
    "seed-text": lambda m: m.__setitem__("seed", "abc"),
    "seed-negative": lambda m: m.__setitem__("seed", -1),
    "seed-huge": lambda m: m.__setitem__("seed", 2**70),
    "seed-float": lambda m: m.__setitem__("seed", 3.0),
    "resumes-int": lambda m: m.__setitem__("resumes", 5),
    "resumes-strings": lambda m: m.__setitem__("resumes", ["x"]),
    "window-zero": lambda m: m.__setitem__("window", 0),
    "checkpoint-every-text": lambda m: m.__setitem__("checkpoint_every", "5"),
    "hash-deleted": lambda m: m.pop("scenario_hash"),
}


@pytest.mark.parametrize("name", sorted(META_DAMAGE))
def test_resume_refuses_a_bad_meta_json(runs: dict[str, Path], tmp_path: Path, name: str) -> None:
    run, _ = _copy(runs, "pass1", tmp_path)
    meta = json.loads((run / rundir.META).read_text())
    META_DAMAGE[name](meta)
    (run / rundir.META).write_text(json.dumps(meta))
    line = refuse_resume(run, [str(run)])
    assert len(line) < 300


def test_resume_refuses_a_duplicated_events_row(runs: dict[str, Path], tmp_path: Path) -> None:
    run, _ = _copy(runs, "pass1", tmp_path)
    lines = (run / rundir.EVENTS).read_text().splitlines(keepends=True)
    assert len(lines) >= 3, "the tiny run must have contacts before its checkpoint"
    lines.insert(2, lines[1])  # the first data row twice, well before the checkpoint
    (run / rundir.EVENTS).write_text("".join(lines))
    line = refuse_resume(run, [str(run / rundir.EVENTS)])
    assert "edited" in line or "rows" in line or "inside a row" in line


def test_resume_refuses_an_edited_metrics_row(runs: dict[str, Path], tmp_path: Path) -> None:
    run, _ = _copy(runs, "pass1", tmp_path)
    text = (run / rundir.METRICS).read_text()
    lines = text.splitlines(keepends=True)
    lines[1] = lines[1].replace("window,corridor,0,1,25", "window,corridor,0,1,2X", 1)
    (run / rundir.METRICS).write_text("".join(lines))
    refuse_resume(run, [str(run / rundir.METRICS)])


def test_resume_refuses_when_a_finished_pass_lost_its_trajectory(
    runs: dict[str, Path], tmp_path: Path
) -> None:
    run, _ = _copy(runs, "pass2", tmp_path)
    (run / rundir.TRAJECTORIES / "corridor_p1.npz").unlink()
    line = refuse_resume(run, [str(run / rundir.TRAJECTORIES)])
    assert "pass 1" in line


@pytest.mark.parametrize("name", [rundir.FINAL_CHECKPOINT, rundir.DONE, rundir.METRICS])
def test_resume_refuses_a_folder_where_a_file_goes(
    runs: dict[str, Path], tmp_path: Path, name: str
) -> None:
    run, _ = _copy(runs, "pass1", tmp_path)
    target = run / name
    target.unlink(missing_ok=True)
    target.mkdir()
    (target / "x").write_text("x")  # folder_bytes sees it: the refusal must keep it
    line = refuse_resume(run, [str(target)])
    assert "not a regular file" in line


def test_the_intact_runs_still_resume_to_identical_results(
    runs: dict[str, Path], tmp_path: Path
) -> None:
    # The checks above are not a resume that refuses everything: both stops resume exactly.
    for which, reference in (("pass1", "reference-obstacle"), ("pass2", "reference")):
        run, _ = _copy(runs, which, tmp_path)
        result = CliRunner().invoke(app, ["resume", str(run), "-q"])
        assert result.exit_code == 0, result.output
        assert_same_results(run, runs[reference])
