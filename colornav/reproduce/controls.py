"""Control passes shared between the jobs of one `colornav reproduce` (computed once per seed).

Every variant's test passes are run by the trained brain and by its **control**, the untrained
brain of the seed with learning off. Variants that share the brain block, the robot and the test
worlds (the main brain and the nulls beside it: corridors-only, random walk, avoider; swapped and
its nulls) have the very same control passes: same initial weights, same world, no learning, so
the same deterministic pass. The first job to run one writes its row here
(`OUT/runs/.controls/<key>.json`); the others of that invocation read it instead of running it.
The held-out stages' random-walk reference (`protocol.run_walk`, a function of the seed and the
world only) is shared the same way (`walk_key`, `get_row` / `put_row`).

The key hashes everything the pass depends on: the resolved brain parameters, the robot the
brain was built for, the control's whole state before the pass (`Brain.state_dict`, what a
bit-exact resume needs: its weights, and the reflex timer and step count that run on with
learning off, so a control that ran other passes first gets a key of its own), the test world
(classes, robot, the stage) and its length. A hit gives the row and the state after the pass,
which the reader loads, so its next pass starts where the writer's did. A row read back is the
JSON the job writes into its record anyway (floats round-trip exactly), so a record is
byte-identical whether its control ran or was read. The folder lives for one invocation
(`reproduce` clears it before and after its jobs): a resumed run computes afresh. Trajectories
are never shared: a pass whose trajectory is kept is run.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import uuid
from pathlib import Path
from typing import Any

import numpy as np

from colornav.brain import Brain
from colornav.scenario import RobotSpec, Scenario, StageSpec
from colornav.store import npz

CONTROLS = ".controls"


def control_key(brain: Brain, robot: RobotSpec, test: Scenario, stage: StageSpec) -> str:
    """The hash of what one control pass of `brain` depends on (see the module docstring)."""
    h = hashlib.sha256()
    ident = {
        "brain": brain.params.model_dump(mode="json"),
        "built_for": robot.model_dump(mode="json"),
        "classes": {k: c.model_dump(mode="json") for k, c in test.classes.items()},
        "robot": test.robot.model_dump(mode="json"),
        "stage": stage.model_dump(mode="json"),
        "iterations": stage.iterations,
    }
    h.update(json.dumps(ident, sort_keys=True, allow_nan=False).encode("utf-8"))
    for name, a in sorted(brain.state_dict().items()):
        h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def walk_key(test: Scenario, stage: StageSpec, seed: int) -> str:
    """The hash of what a stage's random-walk reference (`protocol.run_walk`) depends on: the
    seed, the test world (classes, robot, the stage); not the variant, which walks the same."""
    ident = {
        "walk": seed,
        "classes": {k: c.model_dump(mode="json") for k, c in test.classes.items()},
        "robot": test.robot.model_dump(mode="json"),
        "stage": stage.model_dump(mode="json"),
    }
    text = json.dumps(ident, sort_keys=True, allow_nan=False)
    return "walk-" + hashlib.sha256(text.encode("utf-8")).hexdigest()


class ControlStore:
    """Rows of control passes by key, one JSON file each under `folder`."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)

    def get(self, key: str, brain: Brain) -> dict[str, Any] | None:
        """The row stored under `key`, with `brain` set to the state after that pass; None
        (brain untouched) when there is none or it cannot be read: then the pass is run."""
        try:
            row = json.loads((self.folder / f"{key}.json").read_text(encoding="utf-8"))
            state = npz.load_npz(self.folder / f"{key}.npz")
        except (OSError, ValueError, npz.CheckpointError):
            return None
        if not isinstance(row, dict):
            return None
        brain.load_state_dict(dict(state))
        return row

    def put(self, key: str, row: dict[str, Any], brain: Brain) -> None:
        """Store `row` and `brain`'s state after the pass: the state first, then the row (temp
        file and `os.replace`: a reader finds a whole row only once its state is there; no
        fsync: the folder is a cache of one invocation, a lost file is only run again)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        tmp = self.folder / f".{key}.{uuid.uuid4().hex[:8]}.tmp"
        state: dict[str, Any] = dict(brain.state_dict())
        with open(tmp, "wb") as f:
            np.savez(f, **state)
        os.replace(tmp, self.folder / f"{key}.npz")
        tmp.write_text(json.dumps(row, sort_keys=True, allow_nan=False), encoding="utf-8")
        os.replace(tmp, self.folder / f"{key}.json")

    def get_row(self, key: str) -> dict[str, Any] | None:
        """A plain row stored by `put_row` (None when there is none or it cannot be read)."""
        try:
            row = json.loads((self.folder / f"{key}.json").read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return row if isinstance(row, dict) else None

    def put_row(self, key: str, row: dict[str, Any]) -> None:
        """Store a plain row (no brain state): temp file and `os.replace`, as `put`."""
        self.folder.mkdir(parents=True, exist_ok=True)
        tmp = self.folder / f".{key}.{uuid.uuid4().hex[:8]}.tmp"
        tmp.write_text(json.dumps(row, sort_keys=True, allow_nan=False), encoding="utf-8")
        os.replace(tmp, self.folder / f"{key}.json")

    def clear(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)
