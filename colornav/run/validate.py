"""What `colornav resume` checks before it touches a file (docs/reliability.md, promise 5).

A resume trusts nothing it reads: meta.json, the folder's layout, the checkpoint's run state and
arrays, the world state (the pose must be a place the robot can be: inside the arena, outside every
object), the logs' first bytes that the checkpoint vouches for, and the trajectories of the passes
it says are finished. Each check raises `RunDirError` with one line naming the file; `rebuild` calls
them before its first write, so a refused resume leaves the folder byte for byte as it was.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from shapely.geometry import Point

from colornav.conventions import CONTACT_TOL
from colornav.run import rundir
from colornav.run.rundir import RunDirError
from colornav.scenario import Scenario
from colornav.world.arena import World

MAX_SEED = 2**64 - 1
# A pose this far past touching is an overlap: the world stops the disc within rounding of a touch.
OVERLAP_SLACK = CONTACT_TOL


class _Meta(BaseModel):
    """The fields of meta.json a resume uses; the others are for people and are kept as they are."""

    model_config = ConfigDict(extra="allow", strict=True)

    seed: int = Field(ge=0, le=MAX_SEED)
    scenario_hash: str
    checkpoint_every: int = Field(ge=0)
    window: int = Field(ge=1)
    resumes: list[dict[str, Any]] = Field(default_factory=list)


def checked_meta(run_dir: Path) -> dict[str, Any]:
    """meta.json, refused in one line unless every field a resume uses has its type and range."""
    path = run_dir / rundir.META
    meta = rundir.read_json(path)
    try:
        _Meta.model_validate(meta)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        where = ".".join(str(p) for p in err["loc"]) or "meta"
        raise RunDirError(f"{path}: {where}: {err['msg'][:80]}") from None
    return meta


# Names a run writes, and what each must be if it exists: a file the run replaces must not be a
# folder (os.replace onto it fails only at the very end, after all the training), and so on.
_FILES = (
    rundir.CONFIG,
    rundir.COMMAND,
    rundir.META,
    rundir.METRICS,
    rundir.EVENTS,
    rundir.FINAL_CHECKPOINT,
    rundir.DONE,
)
_FOLDERS = (rundir.TRAJECTORIES, rundir.CHECKPOINTS)


def check_layout(run_dir: Path) -> None:
    """Every name the resume will read or write is a regular file / a folder, or absent."""
    for name in _FILES:
        p = run_dir / name
        if (p.exists() or p.is_symlink()) and not (p.is_file() and not p.is_symlink()):
            raise RunDirError(f"{p}: exists and is not a regular file; refusing to resume")
    for name in _FOLDERS:
        p = run_dir / name
        if (p.exists() or p.is_symlink()) and not (p.is_dir() and not p.is_symlink()):
            raise RunDirError(f"{p}: exists and is not a folder; refusing to resume")
    for folder in _FOLDERS:
        for p in sorted((run_dir / folder).glob("*.npz")) if (run_dir / folder).is_dir() else ():
            if not p.is_file():
                raise RunDirError(f"{p}: exists and is not a regular file; refusing to resume")


def check_state(
    run_dir: Path,
    scenario: Scenario,
    ckpt: Path,
    state: dict[str, Any],
    arrays: dict[str, np.ndarray],
) -> None:
    """The run state of checkpoint `ckpt` (already schema-checked by run.checkpoint) fits the
    scenario, the world and the folder: everything `rebuild` will use, checked before it cuts."""
    cursor = state["cursor"]
    for key in ("run/window/cells", "run/pass/cells"):
        _cells(ckpt, key, arrays.get(key), scenario)
    _passes_on_disk(run_dir, scenario, cursor)
    g = int(cursor["global_iteration"])
    classes = [k for key in ("window_classes", "pass_classes") for k in state.get(key) or {}]
    if set(classes) - set(scenario.classes):
        unknown = sorted(set(classes) - set(scenario.classes))[0]
        raise RunDirError(f"{ckpt}: bad run state: counts of class '{unknown[:40]}', not in it")
    # A checkpoint without class counts comes from a run whose metrics.csv has no class columns.
    metrics_columns = (
        rundir.METRICS_COLUMNS
        if state.get("pass_classes") is None
        else rundir.metrics_columns(list(scenario.classes), None)
    )
    for name, columns in (
        (rundir.METRICS, metrics_columns),
        (rundir.EVENTS, rundir.EVENTS_COLUMNS),
    ):
        size, rows = state["logs"][name.removesuffix(".csv")]
        _log_prefix(_Log(run_dir / name, columns, int(size), int(rows)), ckpt, g)
    if not cursor["pass_open"]:
        return
    stage = scenario.curriculum[cursor["stage_index"]]
    world = World(stage, scenario.classes, scenario.robot)
    it = int(cursor["iteration"])
    want = (it + 1) * 12  # row 0 the start pose, then one row (x, y, heading float32) per iteration
    if state["trajectory_bytes"] != want:
        raise RunDirError(
            f"{ckpt}: bad run state: trajectory_bytes {state['trajectory_bytes']} "
            f"for iteration {it} (expected {want})"
        )
    dead = _world_state(ckpt, world, arrays, int(state["pass"]["captures"]))
    _pass_events(ckpt, world, arrays, it, dead)


def _cells(ckpt: Path, key: str, a: np.ndarray | None, scenario: Scenario) -> None:
    """Visited cells (state.cell_of, one robot diameter wide): N x 2 integers, each inside the
    arena of some stage (the robot's centre never leaves its arena)."""
    if a is None:
        raise RunDirError(f"{ckpt}: bad run state: {key} missing")
    if a.dtype.kind not in "iu" or a.ndim != 2 or a.shape[1] != 2:
        raise RunDirError(
            f"{ckpt}: bad run state: {key} must be N x 2 integers, got {a.dtype} {a.shape}"[:160]
        )
    size = 2.0 * scenario.robot.radius
    w = max(st.world.size[0] for st in scenario.curriculum)
    h = max(st.world.size[1] for st in scenario.curriculum)
    top = np.array([math.floor(w / size), math.floor(h / size)])
    if a.size and (a.min() < 0 or (a > top).any()):
        raise RunDirError(f"{ckpt}: bad run state: {key} holds a cell outside every arena")


def _passes_on_disk(run_dir: Path, scenario: Scenario, cursor: dict[str, Any]) -> None:
    """The trajectory of every pass the checkpoint says is finished is there."""
    stages = scenario.curriculum
    for i, stage in enumerate(stages[: min(cursor["stage_index"] + 1, len(stages))]):
        if cursor["finished"] or i < cursor["stage_index"]:
            done = stage.repeat
        else:
            done = cursor["pass_no"] - 1
        for k in range(1, done + 1):
            p = run_dir / rundir.TRAJECTORIES / rundir.trajectory_name(stage.name, k)
            if not p.is_file():
                raise RunDirError(
                    f"{p}: missing, but the checkpoint says pass {k} of stage "
                    f"'{stage.name[:40]}' is finished; the run cannot be resumed exactly"
                )


class _Log(NamedTuple):
    """One CSV log and what a checkpoint recorded of it."""

    path: Path
    columns: Sequence[str]
    size: int  # bytes
    rows: int  # data rows


def _log_prefix(log: _Log, ckpt: Path, g: int) -> None:
    """The first `size` bytes of a log are exactly what the loop wrote before the checkpoint:
    the header, `rows` whole rows in order, none after iteration `g` (a row duplicated or
    edited before the checkpoint shows here, not as a silently wrong result)."""
    path, columns, size, rows = log
    metrics = path.name == rundir.METRICS
    if not path.is_file() or path.stat().st_size < size:
        return  # rebuild's own check says so, with the sizes
    with open(path, "rb") as f:
        head = f.read(size)
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        raise RunDirError(
            f"{path}: not UTF-8 before the {size} bytes {ckpt.name} vouches for"
        ) from None
    if size and not text.endswith("\n"):
        raise RunDirError(f"{path}: the {size} bytes {ckpt.name} recorded end inside a row")
    table = list(csv.reader(io.StringIO(text)))
    if not table or tuple(table[0]) != tuple(columns):
        raise RunDirError(f"{path}: header is not {','.join(columns[:3])},...")
    body = table[1:]
    if len(body) != rows:
        raise RunDirError(f"{path}: {len(body)} rows before {ckpt.name}'s cut, it recorded {rows}")
    col = columns.index("global_iteration")
    last: tuple[int, int] = (-1, 1)
    for n, row in enumerate(body, start=2):
        try:
            if len(row) != len(columns):
                raise ValueError
            here = int(row[col])
        except ValueError:
            raise RunDirError(f"{path}:{n}: not a row this run wrote") from None
        key = (here, int(row[0] == "pass")) if metrics else (here, 0)
        if key <= last or here > g or (not metrics and here >= g):
            raise RunDirError(
                f"{path}:{n}: row out of order or repeated (global_iteration {here}); "
                "the log was edited and the run cannot be resumed exactly"
            )
        last = key if metrics else (here, 1)


def _world_state(ckpt: Path, world: World, arrays: dict[str, np.ndarray], captures: int) -> int:
    """Shapes and dtypes (set_state checks the shapes again), and a pose the robot can be in.

    Returns the number of captured objects; it must equal the pass's captures."""

    def bad(msg: str) -> RunDirError:
        return RunDirError(f"{ckpt}: bad world state: {msg}")

    state = {k[len("world/") :]: a for k, a in arrays.items() if k.startswith("world/")}
    try:
        world.set_state(state)  # keys, shapes, contact sensor range, a finite pose
    except (ValueError, TypeError, IndexError) as exc:
        raise bad(str(exc)[:120]) from None
    pose, alive = state["pose"], state["alive"]
    if pose.dtype != np.float64:
        raise bad(f"pose is {pose.dtype}, not float64")
    for key in ("alive", "touching"):
        if state[key].dtype != np.bool_:
            raise bad(f"{key} is {state[key].dtype}, not bool")
    if state["contact_sensor"].dtype.kind not in "iu":
        raise bad("contact_sensor is not an integer")
    x, y, heading = (float(v) for v in pose)
    if not -180.0 <= heading <= 180.0:
        raise bad(f"heading {heading:.6g} outside -180..180")
    r, (w, h) = world.radius, world.size
    if not (
        r - OVERLAP_SLACK <= x <= w - r + OVERLAP_SLACK
        and r - OVERLAP_SLACK <= y <= h - r + OVERLAP_SLACK
    ):
        raise bad(f"pose ({x:.6g}, {y:.6g}) puts the robot outside the {w:g} x {h:g} arena")
    objs = world.objects
    dead = ~alive
    if np.any(dead & ~objs.attractive):
        raise bad("an object that cannot be captured is marked captured")
    if int(dead.sum()) != captures:
        raise bad(f"{int(dead.sum())} objects captured but the pass counted {captures}")
    centre = Point(x, y)
    for i, geom in enumerate(objs.geoms):
        if alive[i] and geom.distance(centre) < r - OVERLAP_SLACK:
            raise bad(f"pose ({x:.6g}, {y:.6g}) overlaps object '{objs.ids[i][:40]}'")
    return int(dead.sum())


def _pass_events(
    ckpt: Path, world: World, arrays: dict[str, np.ndarray], it: int, dead: int
) -> None:
    """The open pass's event lists: integer iterations of this pass, in order; captured ids."""

    def bad(msg: str) -> RunDirError:
        return RunDirError(f"{ckpt}: bad run state: run/traj/{msg}")

    got: dict[str, np.ndarray] = {}
    for key in ("collision_iterations", "capture_iterations", "capture_ids"):
        a = arrays.get(f"run/traj/{key}")
        if a is None:
            raise bad(f"{key} missing")
        got[key] = a
    for key, a in got.items():
        kinds = "U" if key == "capture_ids" else "iu"
        if a.ndim != 1 or a.dtype.kind not in kinds:
            raise bad(f"{key} must be a 1-D {'text' if kinds == 'U' else 'integer'} array")
    for key in ("collision_iterations", "capture_iterations"):
        a = got[key].astype(np.int64)
        # One collision (the first step of an episode) and one capture per step at most: the
        # iterations strictly increase. A repeated one was accepted and changed the trajectory.
        if a.size and (a.min() < 0 or a.max() >= it or np.any(np.diff(a) <= 0)):
            raise bad(f"{key} not strictly increasing within iterations 0..{it - 1}")
    ids = [str(s) for s in got["capture_ids"]]
    if len(ids) != got["capture_iterations"].size or len(ids) != dead:
        raise bad(f"capture_ids: {len(ids)} ids for {dead} captured objects")
    gone = {world.objects.ids[i] for i in np.flatnonzero(~world.alive)}
    if set(ids) != gone or len(set(ids)) != len(ids):
        raise bad("capture_ids do not name the captured objects")
