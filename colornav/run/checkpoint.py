"""Run checkpoints: a brain checkpoint (colornav.brain.checkpoint's layout) plus the run's state.

    brain/..., format_version, config_hash, params_json   written by checkpoint.save_brain
    run/format                 "colornav-run/1"
    run/scenario_yaml          the resolved scenario the brain was trained on
    run/state_json             cursor, seed, RNG states, CSV log sizes, scalar accumulators
    run/window/cells, run/pass/cells, run/traj/...   see colornav.run.state
    world/<key>                world.get_state() of the open pass (periodic/interrupt checkpoints)

Every checkpoint, periodic or final, has this layout, so `eval --checkpoint` takes any of them and
needs nothing else (the scenario travels inside). Loading goes through
`checkpoint.load_checkpoint`, which refuses damaged files, object arrays, NaN weights and brain
size or version mismatches with a one-line CheckpointError.
"""

from __future__ import annotations

import hashlib
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from colornav.brain import Brain
from colornav.brain.checkpoint import load_checkpoint, save_brain
from colornav.run import rundir
from colornav.run.state import FORMAT, unflatten, unpack_json
from colornav.scenario import Scenario, ScenarioError, parse_scenario, scenario_hash
from colornav.store import npz
from colornav.store.npz import CheckpointError, load_npz

RUN = "run/"


Count = Annotated[int, Field(ge=0)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class _TallyState(_Strict):
    iterations: int = Field(ge=0)
    collisions: int = Field(ge=0)
    captures: int = Field(ge=0)
    attractive_contacts: int = Field(ge=0)
    repulsive_contacts: int = Field(ge=0)
    distance: float = Field(ge=0, allow_inf_nan=False)


class _ClassState(_Strict):
    contacts: int = Field(ge=0)
    episodes: int = Field(ge=0)
    captures: int = Field(ge=0)
    objects: list[str]


class _CursorState(_Strict):
    stage_index: int = Field(ge=0)
    pass_no: int = Field(ge=1)
    iteration: int = Field(ge=0)
    global_iteration: int = Field(ge=0)
    innate: int = Field(ge=-1, le=1)
    pass_open: bool
    finished: bool


class _RunState(_Strict):
    """run/state_json as written by runner.Run.extra_arrays; checked before anything uses it."""

    model_config = ConfigDict(extra="forbid", strict=True, populate_by_name=True)

    cursor: _CursorState
    seed: int = Field(ge=0)
    scenario_hash: str
    checkpoint_every: int = Field(ge=0)
    window_size: int = Field(ge=1)
    rng: dict[str, dict[str, Any]]
    # Any 128-bit number is a valid PCG64 state and any count below the iterations a valid
    # tally, so an edited one cannot be told from a real one by its value: the digest of those
    # parts catches it (absent in checkpoints written before it).
    digest: str | None = None
    logs: dict[str, tuple[Count, Count]]  # (bytes, rows) of metrics.csv and events.csv
    trajectory_bytes: int | None = Field(ge=0)
    window: _TallyState
    pass_: _TallyState = Field(alias="pass")
    # Per-class counts (absent in checkpoints written before them: those runs' metrics.csv
    # has no class columns, rundir.metrics_columns).
    window_classes: dict[str, _ClassState] | None = None
    pass_classes: dict[str, _ClassState] | None = None


DIGESTED = ("rng", "window", "pass", "window_classes", "pass_classes")


def state_digest(state: dict[str, Any]) -> str:
    """run/state_json's `digest`: sha256 of the parts no plausibility check can judge (the
    random generators' states and the tallies), as canonical JSON."""
    part = {k: state.get(k) for k in DIGESTED}
    return hashlib.sha256(json.dumps(part, sort_keys=True).encode()).hexdigest()


def _state_problem(text: str, scenario: Scenario) -> str | None:
    """Why the JSON `text` cannot be this scenario's run state, or None."""
    try:
        st = _RunState.model_validate_json(text)
    except RecursionError:
        return "nested too deeply"
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(p) for p in err["loc"]) or "state"
        return f"{where}: {err['msg']}"
    if set(st.rng) != {"brain", "world"} or set(st.logs) != {"metrics", "events"}:
        return "rng / logs: wrong keys"
    if st.digest is not None and st.digest != state_digest(json.loads(text)):
        return "digest: the random generators' states or the tallies do not match it"
    c, stages = st.cursor, scenario.curriculum
    if c.finished:
        return None if c.stage_index == len(stages) else "cursor: finished before the last stage"
    if c.stage_index >= len(stages):
        return f"cursor: stage {c.stage_index} of a {len(stages)}-stage curriculum"
    stage = stages[c.stage_index]
    if c.pass_no > stage.repeat or c.iteration > stage.iterations:
        return f"cursor: pass {c.pass_no} iteration {c.iteration} outside stage '{stage.name}'"
    if c.pass_open and st.trajectory_bytes is None:
        return "trajectory_bytes: missing for an open pass"
    return None


def write_checkpoint(path: Path, brain: Brain, extra: dict[str, np.ndarray]) -> None:
    """Write a run checkpoint atomically and reproducibly (equal state, equal bytes).

    checkpoint.save_brain defines the brain's part of the layout but writes through np.savez, whose
    zip members carry the current time; the arrays are therefore laid out by save_brain in a
    scratch file and written for real by npz.save_npz_reproducible (fixed member dates).
    """
    with tempfile.TemporaryDirectory(prefix="colornav-ckpt-") as tmp:
        scratch = Path(tmp) / "brain.npz"
        save_brain(scratch, brain, extra)
        arrays = load_npz(scratch)
    npz.save_npz_reproducible(path, arrays)


@dataclass
class RunCheckpoint:
    """A loaded checkpoint: the brain, and the run's state if the file is a run checkpoint."""

    path: Path
    brain: Brain
    arrays: dict[str, np.ndarray]  # everything but the brain's own keys
    scenario: Scenario | None  # the scenario inside (None: a bare brain checkpoint)
    state: dict[str, Any] | None

    @property
    def finished(self) -> bool:
        return bool(self.state and self.state["cursor"]["finished"])


def read_checkpoint(
    path: Path,
    scenario: Scenario | None = None,
    rng: np.random.Generator | None = None,
) -> RunCheckpoint:
    """Load a checkpoint; the brain must fit `scenario`'s robot (default: the scenario inside).

    With `scenario`, the brain keeps its own parameters (it is evaluated as trained) but must have
    been built for the same sensors and turn limit. Raises CheckpointError (one line) otherwise.
    """
    path = Path(path)
    raw = load_npz(path)
    inner: Scenario | None = None
    state: dict[str, Any] | None = None
    if RUN + "format" in raw:
        if str(raw[RUN + "format"]) != FORMAT:
            raise CheckpointError(
                f"{path}: run checkpoint format {str(raw[RUN + 'format'])[:40]!r}, "
                f"this colornav reads {FORMAT!r}"
            )
        try:
            inner = parse_scenario(
                str(raw[RUN + "scenario_yaml"]), f"{path}[scenario]", includes=False
            )
            state = unpack_json(raw[RUN + "state_json"])
        except ScenarioError as exc:
            raise CheckpointError(f"{path}: bad scenario inside: {exc.problems[0]}") from None
        except RecursionError:  # `[[[[...` 100,000 deep: json gives up, no traceback
            raise CheckpointError(f"{path}: bad run state: state_json nested too deeply") from None
        except (KeyError, ValueError) as exc:
            raise CheckpointError(f"{path}: bad run state ({str(exc)[:120]})") from None
        problem = _state_problem(str(raw[RUN + "state_json"]), inner)
        if problem is not None:
            raise CheckpointError(f"{path}: bad run state: {problem}")
        assert isinstance(state, dict)
        if state["scenario_hash"] != scenario_hash(inner):
            raise CheckpointError(f"{path}: the scenario inside does not match its recorded hash")
    target = scenario if scenario is not None else inner
    if target is None:
        raise CheckpointError(f"{path}: a bare brain checkpoint; give the SCENARIO to run it in")
    robot = target.robot
    brain, extra = load_checkpoint(
        path,
        params=target.brain if scenario is None else None,
        n_sensors=robot.sensors.count,
        max_turn=robot.max_turn,
        rng=rng,
        fov=robot.sensors.fov,
    )
    return RunCheckpoint(path, brain, extra, inner, state)


def world_state(ck: RunCheckpoint) -> dict[str, Any]:
    return unflatten("world", ck.arrays)


def run_arrays(ck: RunCheckpoint, prefix: str) -> dict[str, Any]:
    return unflatten(RUN.rstrip("/") + "/" + prefix, ck.arrays)


def newest_checkpoint(run_dir: Path) -> Path | None:
    """The checkpoint a resume starts from: the final one if written, else the newest periodic."""
    final = Path(run_dir) / rundir.FINAL_CHECKPOINT
    if final.is_file():
        return final
    found = rundir.list_checkpoints(run_dir)
    return found[-1][1] if found else None
