"""What a run counts and where its loop stands: the state a checkpoint saves (see run.checkpoint).

`Tally` is the single definition of every number colornav reports: training (metrics.csv) and
evaluation (the eval JSON) both count through `Tally.add`, so the same pass gives the same numbers
in both. `PassRecord` spools the open pass's trajectory to disk; `Cursor` is the loop's position.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from colornav.run.rundir import RunDirError
from colornav.world.arena import StepResult

if TYPE_CHECKING:
    from colornav.run.driver import Trace

FORMAT = "colornav-run/1"

Cell = tuple[int, int]


def cell_of(x: float, y: float, size: float) -> Cell:
    """Grid cell (one robot diameter wide, origin at the world's origin) holding point (x, y)."""
    return (math.floor(x / size), math.floor(y / size))


@dataclass
class Tally:
    """Counts over a span of iterations (a metrics window, a pass, an eval pass)."""

    iterations: int = 0
    collisions: int = 0
    captures: int = 0
    attractive_contacts: int = 0
    repulsive_contacts: int = 0
    distance: float = 0.0
    cells: set[Cell] = field(default_factory=set)
    by_class: dict[str, ClassCounts] = field(default_factory=dict)

    def add(self, behaviour: int, collision: bool, captured: bool, step_length: float, cell: Cell):
        """Count one iteration, described by the world's StepResult and the robot's new cell."""
        self.iterations += 1
        self.collisions += int(collision)
        self.captures += int(captured)
        self.attractive_contacts += int(behaviour > 0)
        self.repulsive_contacts += int(behaviour < 0)
        self.distance += step_length
        self.cells.add(cell)

    def add_steps(
        self,
        behaviour: np.ndarray,
        collisions: int,
        captures: int,
        moved: np.ndarray,
        x: np.ndarray,
        y: np.ndarray,
        size: float,
    ) -> None:
        """`add` for a run of iterations at once (arrays in iteration order, `x`/`y` the new
        positions, `size` the cell of `cell_of`): the same counts, cells and distance bits."""
        b = np.asarray(behaviour)
        self.iterations += int(b.size)
        self.collisions += int(collisions)
        self.captures += int(captures)
        self.attractive_contacts += int(np.count_nonzero(b > 0))
        self.repulsive_contacts += int(np.count_nonzero(b < 0))
        if b.size:
            # cumsum adds one term at a time, left to right: `distance += step_length` repeated
            steps = np.concatenate(([self.distance], np.asarray(moved, dtype=np.float64)))
            self.distance = float(np.cumsum(steps)[-1])
        cx = np.floor(np.asarray(x, dtype=np.float64) / size).astype(np.int64)
        cy = np.floor(np.asarray(y, dtype=np.float64) / size).astype(np.int64)
        self.cells.update(zip(cx.tolist(), cy.tolist(), strict=True))

    def add_trace(self, tr: Trace, size: float) -> None:
        """`add_steps` for the `tr.n` iterations of a `Driver.run` (training's and eval's)."""
        n, rows = tr.n, tr.after
        self.add_steps(
            tr.behaviour[:n], tr.collisions, tr.captures, tr.moved[:n], rows[:, 0], rows[:, 1], size
        )

    def add_contacts(self, contacts: list[tuple[int, StepResult]], objects: ObjectInfo) -> None:
        """Count the contact steps of a trace (its `contacts`) per class of the object touched.

        A step touching several objects counts for the closest (`contact_obj`), as the
        attractive / repulsive counts do, so each class's contacts sum to those two.
        """
        for _, step in contacts:
            obj = step.contact_obj if step.contact_obj >= 0 else step.captured
            if obj < 0:
                continue
            name = objects.classes[obj]
            c = self.by_class.get(name)
            if c is None:
                c = self.by_class[name] = ClassCounts()
            c.contacts += int(step.behaviour != 0)
            # A collision opens a repulsive episode; a capture is a whole attractive one (the
            # target is removed by the step that touches it).
            c.episodes += int(step.collision or step.captured >= 0)
            c.captures += int(step.captured >= 0)
            c.objects.add(objects.ids[obj])

    def class_counts(self, name: str) -> ClassCounts:
        """The counts of class `name` (zeros if none of its objects was touched)."""
        return self.by_class.get(name, ClassCounts())

    def class_row(self, classes: Sequence[str]) -> dict[str, int]:
        """The per-class metrics.csv columns (rundir.class_columns) of this tally."""
        out: dict[str, int] = {}
        for name in classes:
            c = self.class_counts(name)
            for key, value in c.counts().items():
                out[f"{key}[{name}]"] = value
        return out

    def class_state(self) -> dict[str, dict[str, Any]]:
        """`by_class` as JSON (a checkpoint's run state): touched object ids sorted."""
        return {k: v.state() for k, v in sorted(self.by_class.items())}

    def row(self) -> dict[str, Any]:
        """The metrics.csv / eval columns of this tally (cells as a count)."""
        return {
            "iterations": self.iterations,
            "collisions": self.collisions,
            "captures": self.captures,
            "attractive_contacts": self.attractive_contacts,
            "repulsive_contacts": self.repulsive_contacts,
            "distance": self.distance,
            "cells_visited": len(self.cells),
        }

    def scalars(self) -> dict[str, Any]:
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if f.name not in ("cells", "by_class")
        }

    def cells_array(self) -> np.ndarray:
        return np.array(sorted(self.cells), dtype=np.int64).reshape(-1, 2)

    @classmethod
    def restore(
        cls,
        scalars: dict[str, Any],
        cells: np.ndarray,
        by_class: dict[str, dict[str, Any]] | None = None,
    ) -> Tally:
        t = cls(**scalars)
        t.cells = {(int(a), int(b)) for a, b in np.asarray(cells).reshape(-1, 2)}
        t.by_class = {k: ClassCounts.restore(v) for k, v in (by_class or {}).items()}
        return t


class ObjectInfo(NamedTuple):
    """What the per-class counts need of a world's objects, by object index."""

    ids: Sequence[str]
    classes: Sequence[str]


@dataclass
class ClassCounts:
    """One class's counts over a span: `contacts` steps ending touching one of its objects,
    `episodes` contact episodes (a repulsive class: its collisions; an attractive one: its
    captures), `captures` its objects removed, `objects` the distinct objects touched (ids)."""

    contacts: int = 0
    episodes: int = 0
    captures: int = 0
    objects: set[str] = field(default_factory=set)

    def counts(self) -> dict[str, int]:
        return {
            "contacts": self.contacts,
            "episodes": self.episodes,
            "captures": self.captures,
            "objects": len(self.objects),
        }

    def state(self) -> dict[str, Any]:
        return {
            "contacts": self.contacts,
            "episodes": self.episodes,
            "captures": self.captures,
            "objects": sorted(self.objects),
        }

    @classmethod
    def restore(cls, state: dict[str, Any]) -> ClassCounts:
        return cls(
            int(state["contacts"]),
            int(state["episodes"]),
            int(state["captures"]),
            {str(i) for i in state["objects"]},
        )


class PassRecord:
    """The trajectory of the open pass, spooled to disk as it is run.

    Poses go to `trajectories/.<stage>_p<pass>.part` (raw float32 rows x, y, heading; row 0 the
    start pose, row i + 1 the pose after iteration i), so memory and checkpoints stay small however
    long a pass is: a checkpoint records only the file's byte size, and resuming cuts the file back
    to it, as for the CSV logs. At the end of the pass `arrays()` gives the trajectory .npz; the
    loop deletes a spool once a newer checkpoint no longer needs it.
    """

    ROW_BYTES = 3 * 4  # x, y, heading as float32
    FLUSH_ROWS = 4096

    def __init__(self, path: Path, size: int | None = None) -> None:
        """A new spool at `path` (`size` None), or an existing one cut back to `size` bytes."""
        self.path = Path(path)
        if size is None:
            self._f = open(self.path, "wb")  # kept open: append-only spool
        else:
            if not self.path.is_file() or self.path.stat().st_size < size:
                raise RunDirError(
                    f"{self.path}: shorter than the {size} bytes the checkpoint recorded"
                )
            with open(self.path, "r+b") as f:
                f.truncate(size)
            self._f = open(self.path, "ab")
        self.rows = (size or 0) // self.ROW_BYTES
        self._buf: list[float] = []
        self.collisions: list[int] = []  # iteration indices within the pass
        self.captures: list[int] = []
        self.capture_ids: list[str] = []

    def add(self, x: float, y: float, heading: float) -> None:
        self._buf += (x, y, heading)
        self.rows += 1
        if len(self._buf) >= 3 * self.FLUSH_ROWS:
            self._flush()

    def _flush(self) -> None:
        if self._buf:
            try:
                self._f.write(np.array(self._buf, dtype=np.float32).tobytes())
            except OSError as exc:  # a full disk names no file: name the spool
                raise OSError(exc.errno, exc.strerror, str(self.path)) from exc
            self._buf.clear()

    def sync(self) -> int:
        """Make every pose so far durable; return the spool's byte size."""
        self._flush()
        try:
            self._f.flush()
            os.fsync(self._f.fileno())
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror, str(self.path)) from exc
        return self._f.tell()

    def events(self) -> dict[str, np.ndarray]:
        return {
            "collision_iterations": np.array(self.collisions, dtype=np.int64),
            "capture_iterations": np.array(self.captures, dtype=np.int64),
            "capture_ids": np.array(self.capture_ids, dtype=np.str_),
        }

    def restore_events(self, arrays: dict[str, np.ndarray]) -> None:
        self.collisions = [int(i) for i in arrays["collision_iterations"]]
        self.captures = [int(i) for i in arrays["capture_iterations"]]
        self.capture_ids = [str(s) for s in arrays["capture_ids"]]

    def arrays(self) -> dict[str, np.ndarray]:
        """The trajectories/<stage>_p<pass>.npz content: x, y, heading and the event indices."""
        self.sync()
        poses = np.fromfile(self.path, dtype=np.float32).reshape(-1, 3)
        return {
            "x": poses[:, 0].copy(),
            "y": poses[:, 1].copy(),
            "heading": poses[:, 2].copy(),
            **self.events(),
        }

    def close(self) -> None:
        if not self._f.closed:
            try:
                self._f.close()
            except OSError as exc:
                raise OSError(exc.errno, exc.strerror, str(self.path)) from exc


@dataclass
class Cursor:
    """Where the loop is: the next iteration to run is `iteration` of `pass_no` of `stage_index`."""

    stage_index: int = 0
    pass_no: int = 1  # 1-based
    iteration: int = 0  # iterations already done in this pass
    global_iteration: int = 0  # iterations already done in the run
    innate: int = 0  # behaviour of the last step: the innate signal of the next brain step
    pass_open: bool = False  # False: the pass has not started (world not yet reset for it)
    finished: bool = False  # the whole curriculum is done


# --------------------------------------------------------------------------- flat array dicts


def flatten(prefix: str, obj: Any, out: dict[str, np.ndarray]) -> None:
    """Nested dicts of arrays / scalars -> flat {"prefix/a/b": array}. Refuses object arrays."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            if not isinstance(k, str) or "/" in k:
                raise ValueError(f"{prefix}: state key {k!r} must be a string without '/'")
            flatten(f"{prefix}/{k}", v, out)
        return
    arr = np.asarray(obj)
    if arr.dtype == object:
        raise ValueError(f"{prefix}: state value is not a plain array ({type(obj).__name__})")
    out[prefix] = arr


def unflatten(prefix: str, arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    """Inverse of flatten for the keys under `prefix/`; 0-d arrays come back as 0-d arrays."""
    root: dict[str, Any] = {}
    start = prefix + "/"
    for key, value in arrays.items():
        if not key.startswith(start):
            continue
        parts = key[len(start) :].split("/")
        node = root
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return root


def pack_json(obj: Any) -> np.ndarray:
    """A JSON document as a 0-d unicode array (loadable with allow_pickle=False)."""
    return np.array(json.dumps(obj, sort_keys=True, allow_nan=False))


def unpack_json(arr: np.ndarray) -> Any:
    return json.loads(str(arr))
