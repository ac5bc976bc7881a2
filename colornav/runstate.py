"""What a run counts, and how its exact state is packed into (and out of) a checkpoint.

`Tally` is the single definition of every number colornav reports: training (metrics.csv) and
evaluation (the eval JSON) both count through `Tally.add`, so the same pass gives the same numbers
in both. A checkpoint is a flat dict of arrays (runio.save_npz):

    format           "colornav-run/1"
    scenario_yaml    the resolved scenario (so a checkpoint is usable away from its run folder)
    state_json       the loop cursor, RNG states, CSV log sizes and scalar accumulators (JSON)
    brain/<key>      brain.state_dict()
    world/<key>      world.get_state(), nested dicts flattened with "/"
    window/cells, pass/cells    (k, 2) int64 visited cells of the open window and pass, sorted
    traj/poses       (n + 1, 3) float32 x, y, heading (deg) of the open pass so far
    traj/collisions, traj/captures   int64 iteration indices within the pass
    traj/capture_ids the captured objects' ids (unicode array)
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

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

    def add(self, behaviour: int, collision: bool, captured: bool, step_length: float, cell: Cell):
        """Count one iteration, described by the world's StepResult and the robot's new cell."""
        self.iterations += 1
        self.collisions += int(collision)
        self.captures += int(captured)
        self.attractive_contacts += int(behaviour > 0)
        self.repulsive_contacts += int(behaviour < 0)
        self.distance += step_length
        self.cells.add(cell)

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
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "cells"}

    def cells_array(self) -> np.ndarray:
        return np.array(sorted(self.cells), dtype=np.int64).reshape(-1, 2)

    @classmethod
    def restore(cls, scalars: dict[str, Any], cells: np.ndarray) -> Tally:
        t = cls(**scalars)
        t.cells = {(int(a), int(b)) for a, b in np.asarray(cells).reshape(-1, 2)}
        return t


@dataclass
class PassRecord:
    """The trajectory of one pass as it is being run."""

    poses: np.ndarray  # (iterations + 1, 3) float32; row 0 the start pose, row i + 1 after step i
    n: int = 1  # rows filled
    collisions: list[int] = field(default_factory=list)  # iteration indices within the pass
    captures: list[int] = field(default_factory=list)
    capture_ids: list[str] = field(default_factory=list)

    @classmethod
    def start(cls, iterations: int, pose: ArrayLike) -> PassRecord:
        poses = np.zeros((iterations + 1, 3), dtype=np.float32)
        poses[0] = pose
        return cls(poses=poses)

    def add(self, pose: ArrayLike) -> None:
        self.poses[self.n] = pose
        self.n += 1

    def arrays(self) -> dict[str, np.ndarray]:
        """The trajectories/<stage>_p<pass>.npz content (and the checkpoint's traj/ part)."""
        p = self.poses[: self.n]
        return {
            "x": p[:, 0].copy(),
            "y": p[:, 1].copy(),
            "heading": p[:, 2].copy(),
            "collision_iterations": np.array(self.collisions, dtype=np.int64),
            "capture_iterations": np.array(self.captures, dtype=np.int64),
            "capture_ids": np.array(self.capture_ids, dtype=np.str_),
        }

    @classmethod
    def restore(cls, iterations: int, arrays: dict[str, np.ndarray]) -> PassRecord:
        poses = np.zeros((iterations + 1, 3), dtype=np.float32)
        n = len(arrays["x"])
        poses[:n, 0], poses[:n, 1], poses[:n, 2] = arrays["x"], arrays["y"], arrays["heading"]
        return cls(
            poses=poses,
            n=n,
            collisions=[int(i) for i in arrays["collision_iterations"]],
            captures=[int(i) for i in arrays["capture_iterations"]],
            capture_ids=[str(s) for s in arrays["capture_ids"]],
        )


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
