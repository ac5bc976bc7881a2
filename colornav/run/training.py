"""The training loop: one brain, learning online through every pass of every stage of a curriculum.

Read `_loop` top to bottom: it is the whole experiment. Per iteration (architecture.md):

    obs  = world.sense()                                          # 67 distance / hue / contact
    turn = brain.step(obs.distance, obs.hue, obs.contact, innate) # reasoning (1)-(7), learning
    step = world.step(turn)                                       # move or touch; step.behaviour
    innate = step.behaviour                                       # feeds the next brain step

`colornav.run.driver.Driver` runs those iterations, up to the next window row, progress tick,
checkpoint or the pass's end; between two contacts it runs quiet iterations back to back in one
compiled call when the brain and the world have the compiled path, with the same bits
(colornav.run.book books them; tests/run/test_spans.py).

Everything else is bookkeeping that a researcher can trace: metrics.csv (a row per window and per
pass), events.csv (a row per contact step), one trajectory .npz per pass, periodic checkpoints of
the exact state, and on SIGINT/SIGTERM a last checkpoint and exit status 130 (`resume` goes on
from it, and the finished run is identical to one never interrupted).

Randomness: one seed. `np.random.SeedSequence(seed).spawn(2)` gives the brain's Generator (its
random initial weights) and the world's (for any stochastic world feature); nothing else draws.
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from colornav.run import rundir
from colornav.run.board import Board
from colornav.run.book import PROGRESS_TICK, StageBook, next_boundary
from colornav.run.checkpoint import write_checkpoint
from colornav.run.context import (
    KEEP_CHECKPOINTS,
    Run,
    StopFlag,
    catch_signals,
    new_brain,
    new_world,
    progress_bar,
    rebuild,
    resolve_seed,
    scale_iterations,
    seed_streams,
    spool_path,
    untrained_brain,
)
from colornav.run.driver import Driver
from colornav.run.lock import FolderLock, claim_run_dir
from colornav.run.progress import make_report
from colornav.run.state import PassRecord, Tally
from colornav.scenario import (
    Scenario,
    apply_overrides,
    dump_scenario_yaml,
    scenario_hash,
)
from colornav.store import atomic, npz

DEFAULT_WINDOW = 500  # iterations per metrics.csv window row
DEFAULT_CHECKPOINT_EVERY = 5000  # iterations between periodic checkpoints (0: none)
EXIT_INTERRUPTED = 130  # the shell's code for "stopped by SIGINT"; also used for SIGTERM


class Interrupted(Exception):
    """Training stopped by a signal after saving a checkpoint; `colornav resume` continues it."""

    def __init__(self, run_dir: Path, global_iteration: int) -> None:
        super().__init__(f"{run_dir}: interrupted at iteration {global_iteration}")
        self.run_dir = run_dir
        self.global_iteration = global_iteration


# --------------------------------------------------------------------------- set-up helpers


# --------------------------------------------------------------------------- the run


def _loop(r: Run) -> None:
    """Run the curriculum from `r.cursor` to the end (or to a stop request)."""
    sc, c = r.scenario, r.cursor

    def halt() -> bool:  # a signal was caught: stop after this iteration, checkpoint, exit
        return r.stop.signum is not None

    for stage_index in range(c.stage_index, len(sc.curriculum)):
        stage = sc.curriculum[stage_index]
        c.stage_index = stage_index
        world = new_world(stage, sc)
        book = StageBook(r, world, stage)
        driver = Driver(r.brain, world, True, PROGRESS_TICK)
        if r.progress is not None:
            r.progress.stage(r, stage, stage_index)
        for pass_no in range(c.pass_no, stage.repeat + 1):
            c.pass_no = pass_no
            if not c.pass_open:
                # A new pass: the stage as written, no contact, empty counters (the brain keeps
                # everything it learnt).
                world.reset()
                c.pass_open, c.iteration, c.innate = True, 0, 0
                r.window, r.pass_tally = Tally(), Tally()
                r.record = PassRecord(spool_path(r.run_dir, stage.name, pass_no))
                r.record.add(*(float(v) for v in world.pose))
            elif r.world_state is not None:
                world.set_state(r.world_state)
                r.world_state = None
            driver.begin(c.innate)
            while c.iteration < stage.iterations:
                # --- the paper's loop up to the next boundary (colornav.run.driver) ----------
                trace = driver.run(next_boundary(r, stage) - c.iteration, halt)
                book.book(trace, driver.innate)
                # --- at an iteration boundary: window row, progress, checkpoint, signal -----
                if c.iteration % r.window_size == 0:
                    r.metrics_row("window", stage, r.window, book.targets_left())
                    r.window = Tally()
                if r.progress is not None and c.iteration % PROGRESS_TICK == 0:
                    r.progress.tick(r, stage)
                periodic = r.checkpoint_every > 0 and c.global_iteration % r.checkpoint_every == 0
                if periodic or r.stop.signum is not None:
                    r.save_checkpoint(world)
                    if r.stop.signum is not None:
                        raise Interrupted(r.run_dir, c.global_iteration)
            # --- end of the pass: the last partial window, the pass row, the trajectory -------
            assert r.record is not None
            left = book.targets_left()
            if r.window.iterations:
                r.metrics_row("window", stage, r.window, left)
            r.metrics_row("pass", stage, r.pass_tally, left)
            traj = r.run_dir / rundir.TRAJECTORIES / rundir.trajectory_name(stage.name, pass_no)
            npz.save_npz_reproducible(traj, r.record.arrays())
            # The spool stays until a newer checkpoint exists: the newest one may still point
            # into it (a resume from there re-runs the end of this pass).
            r.record.close()
            if r.progress is not None:
                r.progress.pass_end(r, stage)
            c.pass_open, r.record = False, None
            r.window, r.pass_tally = Tally(), Tally()
        c.pass_no = 1
    c.stage_index, c.finished = len(sc.curriculum), True


def _execute(
    r: Run,
    progress: bool,
    handle_signals: bool,
    log_every: float | None,
    tensorboard: Path | None = None,
) -> Path:
    """Run the loop, then finish the folder; on a signal leave it resumable; on error say so."""
    if tensorboard is not None:
        # A resume writes again the rows after its checkpoint: TensorBoard drops its old ones.
        g = r.cursor.global_iteration
        r.board = Board(tensorboard, list(r.scenario.classes), purge_step=g + 1 if g else None)
    try:
        with catch_signals(r.stop, handle_signals), progress_bar(progress) as bar:
            r.progress = make_report(bar, log_every)
            _loop(r)
            # Finished: final checkpoint, then meta, then the marker (last, so a folder that
            # has it is complete, whatever happened before).
            write_checkpoint(r.run_dir / rundir.FINAL_CHECKPOINT, r.brain, r.extra_arrays(None))
            rundir.prune_checkpoints(r.run_dir, r.checkpoint_every, KEEP_CHECKPOINTS, final=True)
            r.remove_spools()
    except Interrupted:
        r.close()
        rundir.update_meta(
            r.run_dir,
            status="interrupted",
            ended=rundir.timestamp(),
            iterations_done=r.cursor.global_iteration,
        )
        raise
    except BaseException as exc:
        r.close_failed(exc)  # best effort: a full disk may refuse meta.json too
        raise
    finally:
        if r.board is not None:
            r.board.close()
    r.metrics.close()
    r.events.close()
    rundir.update_meta(
        r.run_dir,
        status="complete",
        ended=rundir.timestamp(),
        iterations_done=r.cursor.global_iteration,
    )
    rundir.mark_complete(r.run_dir)
    return r.run_dir


# --------------------------------------------------------------------------- public entry points


def train(
    scenario: Scenario,
    seed: int | None = None,
    out_dir: Path | None = None,
    *,
    results_dir: Path = Path("results"),
    overrides: Mapping[str, Any] | None = None,
    iterations_scale: float = 1.0,
    checkpoint_every: int = DEFAULT_CHECKPOINT_EVERY,
    window: int = DEFAULT_WINDOW,
    progress: bool = False,
    handle_signals: bool = True,
    command: str | None = None,
    log_every: float | None = None,
    tensorboard: Path | None = None,
) -> Path:
    """Train a fresh brain on the scenario's curriculum; return the (complete) run folder.

    `out_dir` is the run folder itself (created; must be empty if it exists); by default a new
    `results_dir/<scenario>/<timestamp>_s<seed>/`. `overrides` ({"brain.eta": 0.2}) and
    `iterations_scale` are applied first and recorded; config.yaml is the scenario actually run.
    Raises Interrupted (folder resumable) when a signal stopped it. Progress on stderr
    (colornav.run.progress): a bar with `progress`, else with `log_every` a plain line at every
    pass end and every `log_every` seconds (None: nothing). `tensorboard`: a folder for
    TensorBoard scalars of every metrics row (colornav.run.board; needs tensorboardX).
    """

    if window < 1:
        raise ValueError(f"window must be >= 1 (got {window})")
    if checkpoint_every < 0:
        raise ValueError(f"checkpoint_every must be >= 0 (got {checkpoint_every})")
    if overrides:
        scenario = apply_overrides(scenario, dict(overrides))
    scenario = scale_iterations(scenario, iterations_scale)
    seed, seed_source = resolve_seed(seed, scenario)
    if out_dir is not None:  # locked before it is looked at: one command per folder
        lock = claim_run_dir(out_dir)
    else:
        lock = FolderLock(rundir.new_run_dir(results_dir, scenario.name, seed)).acquire()
    run_dir = lock.folder
    with lock:
        text = dump_scenario_yaml(scenario)
        s_hash = scenario_hash(scenario)
        for sub in (rundir.TRAJECTORIES, rundir.CHECKPOINTS):
            (run_dir / sub).mkdir(exist_ok=True)
        atomic.atomic_write_text(run_dir / rundir.CONFIG, text)
        atomic.atomic_write_text(
            run_dir / rundir.COMMAND,
            (command or f"colornav.run.training.train({scenario.name!r}, seed={seed})") + "\n",
        )
        rngs = seed_streams(seed)  # (brain, world)
        brain = new_brain(scenario, rngs[0])
        rundir.write_meta(
            run_dir,
            {
                "status": "running",
                "scenario": scenario.name,
                "scenario_hash": s_hash,
                "brain_config_hash": brain.config_hash(),
                "seed": seed,
                "seed_source": seed_source,
                "overrides": dict(overrides or {}),
                "iterations_scale": iterations_scale,
                "total_iterations": scenario.total_iterations,
                "checkpoint_every": checkpoint_every,
                "window": window,
                "environment": rundir.environment(),
                "git": rundir.git_revision(),
                "started": rundir.timestamp(),
                "ended": None,
                "resumes": [],
            },
        )
        r = Run.open(run_dir, scenario, text, s_hash, seed, brain, rngs, checkpoint_every, window)
        return _execute(r, progress, handle_signals, log_every, tensorboard)


def resume(
    run_dir: Path,
    *,
    progress: bool = False,
    handle_signals: bool = True,
    command: str | None = None,
    log_every: float | None = None,
    tensorboard: Path | None = None,
) -> Path:
    """Continue an interrupted (or killed) run from its newest checkpoint to the end.

    The CSV logs are cut back to the sizes the checkpoint recorded (rows written after it are
    written again, identically), so the finished folder equals that of an uninterrupted run. A
    run killed before its first checkpoint restarts from iteration 0 in the same folder. Refuses
    (RunDirError) a complete run, or one whose config.yaml no longer matches what was trained.
    """
    with FolderLock(rundir.require_run_dir(Path(run_dir))):  # before anything is read
        r = rebuild(Path(run_dir))
        rundir.update_meta(
            r.run_dir,
            status="running",
            ended=None,
            resumes=[
                *rundir.read_meta(r.run_dir).get("resumes", []),
                {
                    "at": rundir.timestamp(),
                    "from_iteration": r.cursor.global_iteration,
                    "command": command or "colornav.run.training.resume()",
                },
            ],
        )
        return _execute(r, progress, handle_signals, log_every, tensorboard)


def command_line(argv: list[str] | None = None) -> str:
    """The command that is running, as the user would retype it (for command.txt)."""
    args = list(sys.argv if argv is None else argv)
    return shlex.join(["colornav", *args[1:]])


__all__ = [
    "DEFAULT_CHECKPOINT_EVERY",
    "DEFAULT_WINDOW",
    "EXIT_INTERRUPTED",
    "Interrupted",
    "StopFlag",
    "catch_signals",
    "command_line",
    "new_brain",
    "new_world",
    "resolve_seed",
    "resume",
    "scale_iterations",
    "seed_streams",
    "train",
    "untrained_brain",
]
