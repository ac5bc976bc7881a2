"""The machinery around the training loop: seeds, brain and world factories, signals, the
progress bar, and `Run`, the loop's whole state with its checkpoint writer and its `rebuild`
from a run folder (what `colornav resume` does). The loop itself is colornav.run.training.
"""

from __future__ import annotations

import math
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from colornav.brain import Brain
from colornav.run import rundir, validate
from colornav.run.checkpoint import (
    newest_checkpoint,
    read_checkpoint,
    run_arrays,
    state_digest,
    world_state,
    write_checkpoint,
)
from colornav.run.state import FORMAT, Cursor, PassRecord, Tally, flatten, pack_json
from colornav.scenario import Scenario, StageSpec, apply_overrides, load_scenario, scenario_hash
from colornav.world.arena import World

KEEP_CHECKPOINTS = 2  # periodic checkpoints kept (the newest ones)

# --------------------------------------------------------------------------- set-up


def resolve_seed(seed: int | None, scenario: Scenario) -> tuple[int, str]:
    """The run's seed and where it came from: --seed, else the scenario's `seed`, else 0."""
    if seed is not None:
        return int(seed), "--seed"
    if scenario.seed is not None:
        return int(scenario.seed), "scenario"
    return 0, "default"


def seed_streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """(brain, world) Generators; the same seed always gives the same two streams."""
    brain_ss, world_ss = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(brain_ss), np.random.default_rng(world_ss)


def new_brain(scenario: Scenario, rng: np.random.Generator) -> Brain:
    """A fresh, untrained brain for the scenario's robot."""
    robot = scenario.robot
    return Brain(scenario.brain, robot.sensors.count, robot.max_turn, rng, fov=robot.sensors.fov)


def untrained_brain(scenario: Scenario, seed: int) -> Brain:
    """Exactly the brain `train(scenario, seed)` starts from: the innate-only control."""
    return new_brain(scenario, seed_streams(seed)[0])


def new_world(stage: StageSpec, scenario: Scenario) -> World:
    return World(stage, scenario.classes, scenario.robot)


def scale_iterations(scenario: Scenario, scale: float) -> Scenario:
    """Every stage's `iterations` times `scale` (rounded, at least 1): short demo or smoke runs."""
    if scale == 1.0:
        return scenario
    if not (scale > 0 and math.isfinite(scale)):
        raise ValueError(f"iterations scale must be a finite number > 0 (got {scale})")

    return apply_overrides(
        scenario,
        {
            f"curriculum[{i}].iterations": max(1, round(st.iterations * scale))
            for i, st in enumerate(scenario.curriculum)
        },
    )


@dataclass
class StopFlag:
    """Set by SIGINT/SIGTERM; the loop checks it after every iteration."""

    signum: int | None = None

    def __call__(self, signum: int, frame: object) -> None:
        self.signum = signum


@contextmanager
def catch_signals(flag: StopFlag, enabled: bool = True) -> Iterator[None]:
    """Route SIGINT/SIGTERM to `flag` for the duration; only possible in the main thread."""
    if not enabled or threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, flag) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)


def object_table(world: World) -> tuple[list[str], list[str], list[int]]:
    """Ids, class names and behaviour codes of the world's objects, by object index."""
    objs = world.objects
    return list(objs.ids), list(objs.classes), [int(b) for b in objs.behaviours]


def spool_path(run_dir: Path, stage: str, pass_no: int) -> Path:
    """The open pass's pose spool (state.PassRecord), deleted once no checkpoint needs it."""
    return run_dir / rundir.TRAJECTORIES / f".{rundir.trajectory_name(stage, pass_no)}.part"


# --------------------------------------------------------------------------- the run state


@dataclass
class Run:
    """Everything the loop touches; what a checkpoint saves and `resume` rebuilds."""

    run_dir: Path
    scenario: Scenario
    scenario_yaml: str
    scenario_hash: str
    seed: int
    brain: Brain
    brain_rng: np.random.Generator
    world_rng: np.random.Generator
    checkpoint_every: int
    window_size: int
    metrics: rundir.CsvLog
    events: rundir.CsvLog
    cursor: Cursor = field(default_factory=Cursor)
    window: Tally = field(default_factory=Tally)
    pass_tally: Tally = field(default_factory=Tally)
    record: PassRecord | None = None
    world_state: dict[str, Any] | None = None  # restored world state for the open pass
    stop: StopFlag = field(default_factory=StopFlag)
    progress: Any = None  # a colornav.run.progress report, or None
    board: Any = None  # a colornav.run.board.Board (train --tensorboard), or None

    @classmethod
    def open(
        cls,
        run_dir: Path,
        scenario: Scenario,
        scenario_yaml: str,
        scenario_hash: str,
        seed: int,
        brain: Brain,
        rngs: tuple[np.random.Generator, np.random.Generator],
        checkpoint_every: int,
        window_size: int,
    ) -> Run:
        """A Run at iteration 0 of `run_dir`, appending to its metrics and events logs (created
        when absent): what `train` starts and `rebuild` restores (it then sets the cursor)."""
        return cls(
            run_dir=run_dir,
            scenario=scenario,
            scenario_yaml=scenario_yaml,
            scenario_hash=scenario_hash,
            seed=seed,
            brain=brain,
            brain_rng=rngs[0],
            world_rng=rngs[1],
            checkpoint_every=checkpoint_every,
            window_size=window_size,
            # the class columns, unless a run folder written before them is resumed
            metrics=rundir.CsvLog(
                run_dir / rundir.METRICS,
                rundir.metrics_columns(list(scenario.classes), run_dir / rundir.METRICS),
            ),
            events=rundir.CsvLog(run_dir / rundir.EVENTS, rundir.EVENTS_COLUMNS),
        )

    def extra_arrays(self, world: World | None) -> dict[str, np.ndarray]:
        """The run's exact state at an iteration boundary (run.checkpoint's layout), brain aside."""
        m_size, m_rows = self.metrics.sync()
        e_size, e_rows = self.events.sync()
        state = {
            "cursor": asdict(self.cursor),
            "seed": self.seed,
            "scenario_hash": self.scenario_hash,
            "checkpoint_every": self.checkpoint_every,
            "window_size": self.window_size,
            "rng": {
                "brain": self.brain_rng.bit_generator.state,
                "world": self.world_rng.bit_generator.state,
            },
            "logs": {"metrics": [m_size, m_rows], "events": [e_size, e_rows]},
            "trajectory_bytes": self.record.sync() if self.record is not None else None,
            "window": self.window.scalars(),
            "pass": self.pass_tally.scalars(),
            "window_classes": self.window.class_state(),
            "pass_classes": self.pass_tally.class_state(),
        }
        state["digest"] = state_digest(state)
        arrays: dict[str, np.ndarray] = {
            "run/format": np.array(FORMAT),
            "run/scenario_yaml": np.array(self.scenario_yaml),
            "run/state_json": pack_json(state),
            "run/window/cells": self.window.cells_array(),
            "run/pass/cells": self.pass_tally.cells_array(),
        }
        if self.record is not None:
            for k, v in self.record.events().items():
                arrays[f"run/traj/{k}"] = v
        if world is not None:
            flatten("world", world.get_state(), arrays)
        return arrays

    def save_checkpoint(self, world: World | None) -> Path:
        g = self.cursor.global_iteration
        path = self.run_dir / rundir.CHECKPOINTS / rundir.checkpoint_name(g)
        write_checkpoint(path, self.brain, self.extra_arrays(world))
        rundir.prune_checkpoints(self.run_dir, self.checkpoint_every, KEEP_CHECKPOINTS)
        self.remove_spools()
        return path

    def remove_spools(self) -> None:
        """Delete the pose spools no checkpoint needs: all but the open pass's."""
        keep = self.record.path if self.record is not None else None
        for p in (self.run_dir / rundir.TRAJECTORIES).glob(".*.part"):
            if p != keep:
                p.unlink(missing_ok=True)

    def close(self) -> None:
        """Flush and close the logs and the open pass's spool (kept for a resume)."""
        self.metrics.close()
        self.events.close()
        if self.record is not None:
            self.record.close()

    def close_failed(self, exc: BaseException) -> None:
        """After a failure: close what can be closed and record `status: failed` in meta.json.

        Best effort, never raising: on a full disk the logs' last rows (past the newest
        checkpoint, which a resume cuts back to) may not flush, and meta.json may not be writable
        either; the error the user sees stays the one that stopped the run.
        """
        for close in (self.metrics.close, self.events.close, getattr(self.record, "close", None)):
            try:
                if close is not None:
                    close()
            except OSError:
                pass
        error = f"{type(exc).__name__}: {exc}"
        try:
            rundir.update_meta(
                self.run_dir,
                status="failed",
                ended=rundir.timestamp(),
                error=error[:500],
                iterations_done=self.cursor.global_iteration,
            )
        except (OSError, rundir.RunDirError):
            pass

    def metrics_row(self, kind: str, stage: StageSpec, tally: Tally, targets_left: int) -> None:
        c = self.cursor
        row = {
            "kind": kind,
            "stage": stage.name,
            "stage_index": c.stage_index,
            "pass": c.pass_no,
            "global_iteration": c.global_iteration,
            "iteration": c.iteration,
            **tally.row(),
            "targets_left": targets_left,
            **tally.class_row(list(self.scenario.classes)),
        }
        self.metrics.write(row)
        if self.board is not None:
            self.board.row(row)


@contextmanager
def progress_bar(enabled: bool) -> Iterator[Any]:
    """A rich progress bar on stderr (stdout stays for the run folder's path)."""
    if not enabled:
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=False,
    ) as p:
        yield p


def _run_state_of(
    ckpt: Path, state: dict[str, Any] | None, s_hash: str, seed: int
) -> dict[str, Any]:
    """The run state of checkpoint `ckpt`, refused unless it belongs to this run folder."""
    if state is None:
        raise rundir.RunDirError(f"{ckpt}: a bare brain checkpoint, not a run checkpoint")
    if state["scenario_hash"] != s_hash:
        raise rundir.RunDirError(
            f"{ckpt}: trained on another scenario than {rundir.CONFIG} now holds; "
            "refusing to resume"
        )
    if int(state["seed"]) != seed:
        raise rundir.RunDirError(f"{ckpt}: seed {state['seed']} but {rundir.META} says {seed}")
    return state


def rebuild(run_dir: Path) -> Run:
    """The Run of an incomplete run folder, exactly as it was at its newest checkpoint."""

    run_dir = rundir.require_run_dir(run_dir)
    if rundir.is_complete(run_dir):
        raise rundir.RunDirError(f"{run_dir}: run is already complete; nothing to resume")
    meta = validate.checked_meta(run_dir)  # every field used below, before any write
    validate.check_layout(run_dir)
    scenario = load_scenario(run_dir / rundir.CONFIG)
    s_hash = scenario_hash(scenario)
    if s_hash != meta.get("scenario_hash"):
        raise rundir.RunDirError(
            f"{run_dir / rundir.CONFIG}: scenario changed since the run started "
            f"(hash {s_hash[:12]}, trained on {str(meta.get('scenario_hash'))[:12]}); "
            "refusing to resume"
        )
    seed = int(meta["seed"])
    rngs = seed_streams(seed)
    brain_rng, world_rng = rngs
    metrics_path, events_path = run_dir / rundir.METRICS, run_dir / rundir.EVENTS
    ckpt = newest_checkpoint(run_dir)
    if ckpt is None:
        rundir.remove_temp_files(run_dir)  # half-written files of a killed process
        # Killed before the first checkpoint: iteration 0 is fully defined by config + seed.
        traj = run_dir / rundir.TRAJECTORIES
        for p in (metrics_path, events_path, *traj.glob("*.npz"), *traj.glob(".*.part")):
            p.unlink(missing_ok=True)
        for sub in (rundir.TRAJECTORIES, rundir.CHECKPOINTS):
            (run_dir / sub).mkdir(exist_ok=True)
        text = (run_dir / rundir.CONFIG).read_text(encoding="utf-8")
        brain = new_brain(scenario, brain_rng)
        every, window_size = int(meta["checkpoint_every"]), int(meta["window"])
        return Run.open(run_dir, scenario, text, s_hash, seed, brain, rngs, every, window_size)
    ck = read_checkpoint(ckpt, scenario, rng=brain_rng)
    state = _run_state_of(ckpt, ck.state, s_hash, seed)
    validate.check_state(run_dir, scenario, ckpt, state, ck.arrays)
    # Everything that can refuse the checkpoint is checked before the first write (the cuts of
    # the logs and the pose spool), so a refused resume leaves the folder exactly as it was.
    try:
        brain_rng.bit_generator.state = state["rng"]["brain"]
        world_rng.bit_generator.state = state["rng"]["world"]
    except (TypeError, ValueError, KeyError) as exc:
        raise rundir.RunDirError(f"{ckpt}: bad random generator state ({exc})") from None
    cuts = [(metrics_path, *state["logs"]["metrics"]), (events_path, *state["logs"]["events"])]
    try:
        cursor = Cursor(**state["cursor"])
        window = Tally.restore(
            state["window"], ck.arrays["run/window/cells"], state.get("window_classes")
        )
        pass_tally = Tally.restore(
            state["pass"], ck.arrays["run/pass/cells"], state.get("pass_classes")
        )
        if cursor.pass_open:
            stage = scenario.curriculum[cursor.stage_index]
            new_world(stage, scenario).set_state(world_state(ck))  # refuses another world's
            arrays = run_arrays(ck, "traj")
            pass_events = {
                k: arrays[k] for k in ("collision_iterations", "capture_iterations", "capture_ids")
            }
            spool = spool_path(run_dir, stage.name, cursor.pass_no)
            cuts.append((spool, int(state["trajectory_bytes"]), 0))
    except (TypeError, ValueError, KeyError) as exc:
        raise rundir.RunDirError(f"{ckpt}: bad run state ({exc})") from None
    for path, size, _ in cuts:
        if not path.is_file() or path.stat().st_size < int(size):
            raise rundir.RunDirError(
                f"{path}: shorter than the {size} bytes {ckpt.name} recorded; the run cannot be "
                "resumed exactly"
            )
    rundir.remove_temp_files(run_dir)  # half-written files of a killed process
    for path, size, rows in cuts[:2]:
        rundir.truncate_log(path, int(size), int(rows))
    text = str(ck.arrays["run/scenario_yaml"])
    every, window_size = int(state["checkpoint_every"]), int(state["window_size"])
    r = Run.open(run_dir, scenario, text, s_hash, seed, ck.brain, rngs, every, window_size)
    r.cursor, r.window, r.pass_tally = cursor, window, pass_tally
    if cursor.pass_open:
        stage = scenario.curriculum[cursor.stage_index]
        r.record = PassRecord(
            spool_path(run_dir, stage.name, cursor.pass_no), int(state["trajectory_bytes"])
        )
        r.record.restore_events(pass_events)
        r.world_state = world_state(ck)
    return r
