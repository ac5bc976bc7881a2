"""The training loop: one brain, learning online through every pass of every stage of a curriculum.

Read `_loop` top to bottom: it is the whole experiment. Per iteration (architecture.md):

    obs  = world.sense()                                          # 67 distance / hue / contact
    turn = brain.step(obs.distance, obs.hue, obs.contact, innate) # reasoning (1)-(7), learning
    step = world.step(turn)                                       # move or touch; step.behaviour
    innate = step.behaviour                                       # feeds the next brain step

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

import numpy as np

from colornav import fastloop, runio
from colornav.runckpt import write_checkpoint
from colornav.runner import (
    KEEP_CHECKPOINTS,
    Run,
    StopFlag,
    catch_signals,
    new_brain,
    new_world,
    object_table,
    progress_bar,
    rebuild,
    resolve_seed,
    scale_iterations,
    seed_streams,
    spool_path,
    untrained_brain,
)
from colornav.runstate import PassRecord, Tally, cell_of
from colornav.scenario import Scenario, StageSpec
from colornav.world import StepResult, World

DEFAULT_WINDOW = 500  # iterations per metrics.csv window row
DEFAULT_CHECKPOINT_EVERY = 5000  # iterations between periodic checkpoints (0: none)
EXIT_INTERRUPTED = 130  # the shell's code for "stopped by SIGINT"; also used for SIGTERM
PROGRESS_TICK = 256  # iterations between progress-bar updates; also the longest span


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
    for stage_index in range(c.stage_index, len(sc.curriculum)):
        stage = sc.curriculum[stage_index]
        c.stage_index = stage_index
        world = new_world(stage, sc)
        book = _Book(r, world, stage)
        task = _progress_task(r, stage, stage_index)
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
            book.one_step = False
            while c.iteration < stage.iterations:
                if book.spans and not book.one_step and c.innate == 0 and world.quiet:
                    # --- the paper's loop, quiet iterations in one compiled call ------------
                    if book.span(_span_stop(r, stage)) == 0:
                        continue  # the brain asked for its step-by-step path at once
                else:
                    # --- the paper's loop, one iteration ------------------------------------
                    obs = world.sense()
                    turn = r.brain.step(obs.distance, obs.hue, obs.contact, c.innate, learn=True)
                    book.step(world.step(turn))
                    book.one_step = False
                # --- at an iteration boundary: window row, progress, checkpoint, signal -----
                if c.iteration % r.window_size == 0:
                    r.metrics_row("window", stage, r.window, book.targets_left())
                    r.window = Tally()
                if task is not None and c.iteration % PROGRESS_TICK == 0:
                    r.progress.update(task, advance=PROGRESS_TICK)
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
            traj = r.run_dir / runio.TRAJECTORIES / runio.trajectory_name(stage.name, pass_no)
            runio.save_npz(traj, r.record.arrays())
            # The spool stays until a newer checkpoint exists: the newest one may still point
            # into it (a resume from there re-runs the end of this pass).
            r.record.close()
            if task is not None:
                r.progress.update(task, completed=stage.iterations * pass_no)
            c.pass_open, r.record = False, None
            r.window, r.pass_tally = Tally(), Tally()
        c.pass_no = 1
    c.stage_index, c.finished = len(sc.curriculum), True


def _span_stop(r: Run, stage: StageSpec) -> int:
    """Where a span must end: the pass's next iteration boundary at which the loop writes
    something (a window row, a progress tick, a checkpoint) or the end of the pass. A signal
    is seen when the compiled call returns, so the tick also bounds how long a stop waits."""
    c = r.cursor
    i, w = c.iteration, r.window_size
    stop = min(stage.iterations, (i // w + 1) * w, (i // PROGRESS_TICK + 1) * PROGRESS_TICK)
    if r.checkpoint_every > 0:
        stop = min(stop, i + r.checkpoint_every - c.global_iteration % r.checkpoint_every)
    return stop


class _Book:
    """One stage's iterations as the run records them (tallies, trajectory, events.csv, cursor),
    whether they ran one by one (`step`) or in a compiled span (`span`)."""

    def __init__(self, r: Run, world: World, stage: StageSpec) -> None:
        self.r, self.world, self.stage = r, world, stage
        self.ids, self.classes, self.behaviours = object_table(world)
        self.cell = 2.0 * r.scenario.robot.radius  # cells_visited grid: one robot diameter
        self.spans = fastloop.available(r.brain, world)
        self.one_step = False  # the next iteration needs `brain.step` (the kernel left it)
        if self.spans:
            # What `fastloop.run_quiet` records, for at most PROGRESS_TICK iterations a span.
            self.poses = np.empty((PROGRESS_TICK + 1, 3), dtype=np.float64)
            self.turns = np.empty(PROGRESS_TICK, dtype=np.float64)
            self.moved = np.empty(PROGRESS_TICK, dtype=np.float64)
            self.attract = np.empty(PROGRESS_TICK, dtype=np.int64)
            self.bits = np.zeros(r.brain.params.columns, dtype=np.int64)  # AR bits: unused

    def targets_left(self) -> int:
        alive = self.world.alive
        return int(sum(1 for i, b in enumerate(self.behaviours) if b > 0 and alive[i]))

    def step(self, step: StepResult) -> None:
        """Book iteration `r.cursor.iteration`, which has just ended with `step`."""
        r, c = self.r, self.r.cursor
        assert r.record is not None
        iteration = c.iteration
        c.innate = int(step.behaviour)
        x, y, heading = self.world.pose.tolist()  # Python floats
        captured = step.captured >= 0
        here = cell_of(x, y, self.cell)
        for t in (r.window, r.pass_tally):
            t.add(c.innate, step.collision, captured, step.moved, here)
        r.record.add(x, y, heading)
        if step.collision:
            r.record.collisions.append(iteration)
        if captured:
            r.record.captures.append(iteration)
            r.record.capture_ids.append(self.ids[step.captured])
        obj = step.contact_obj if step.contact_obj >= 0 else step.captured
        if obj >= 0:
            r.events.write(
                {
                    "global_iteration": c.global_iteration,
                    "stage": self.stage.name,
                    "pass": c.pass_no,
                    "iteration": iteration,
                    "x": x,
                    "y": y,
                    "object": self.ids[obj],
                    "class": self.classes[obj],
                    "behaviour": self.behaviours[obj],
                    "sensor": int(step.contact_sensor),
                    "collision": bool(step.collision),
                    "captured": captured,
                }
            )
        c.iteration, c.global_iteration = iteration + 1, c.global_iteration + 1

    def span(self, stop: int) -> int:
        """Run iterations `r.cursor.iteration`.. `stop` - 1 while quiet (call only when the world
        is quiet and the innate signal 0) and book them; return how many ran."""
        r, c = self.r, self.r.cursor
        assert r.record is not None
        span = fastloop.run_quiet(
            r.brain,
            self.world,
            True,
            0,
            stop - c.iteration,
            self.poses,
            self.turns,
            self.moved,
            self.attract,
            self.bits,
        )
        # Iterations before a touch are quiet: behaviour 0, no event, the pose rows the span
        # wrote; Tally.add_steps counts them with the bits of `add` one at a time.
        n = span.t - (span.step is not None)
        if n:
            rows, moved = self.poses[1 : n + 1], self.moved[:n]
            zeros = np.zeros(n, dtype=np.int8)
            for t in (r.window, r.pass_tally):
                t.add_steps(zeros, 0, 0, moved, rows[:, 0], rows[:, 1], self.cell)
            add = r.record.add
            for x, y, heading in rows.tolist():
                add(x, y, heading)
            c.innate = 0
            c.iteration += n
            c.global_iteration += n
        if span.step is not None:  # the last iteration touched something: book it as `step`
            self.step(span.step)
        self.one_step = span.status == fastloop.BRAIN
        return span.t


def _progress_task(r: Run, stage: StageSpec, index: int) -> Any:
    if r.progress is None:
        return None
    done = (r.cursor.pass_no - 1) * stage.iterations + (
        r.cursor.iteration if r.cursor.pass_open else 0
    )
    return r.progress.add_task(
        f"{index + 1}/{len(r.scenario.curriculum)} {stage.name}",
        total=stage.iterations * stage.repeat,
        completed=done,
    )


def _execute(r: Run, progress: bool, handle_signals: bool) -> Path:
    """Run the loop, then finish the folder; on a signal leave it resumable; on error say so."""
    try:
        with catch_signals(r.stop, handle_signals), progress_bar(progress) as p:
            r.progress = p
            _loop(r)
            # Finished: final checkpoint, then meta, then the marker (last, so a folder that
            # has it is complete, whatever happened before).
            write_checkpoint(r.run_dir / runio.FINAL_CHECKPOINT, r.brain, r.extra_arrays(None))
            runio.prune_checkpoints(r.run_dir, r.checkpoint_every, KEEP_CHECKPOINTS, final=True)
            r.remove_spools()
    except Interrupted:
        r.close()
        runio.update_meta(
            r.run_dir,
            status="interrupted",
            ended=runio.timestamp(),
            iterations_done=r.cursor.global_iteration,
        )
        raise
    except BaseException as exc:
        r.close()
        runio.update_meta(
            r.run_dir,
            status="failed",
            ended=runio.timestamp(),
            error=f"{type(exc).__name__}: {exc}",
            iterations_done=r.cursor.global_iteration,
        )
        raise
    r.metrics.close()
    r.events.close()
    runio.update_meta(
        r.run_dir,
        status="complete",
        ended=runio.timestamp(),
        iterations_done=r.cursor.global_iteration,
    )
    runio.mark_complete(r.run_dir)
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
) -> Path:
    """Train a fresh brain on the scenario's curriculum; return the (complete) run folder.

    `out_dir` is the run folder itself (created; must be empty if it exists); by default a new
    `results_dir/<scenario>/<timestamp>_s<seed>/`. `overrides` ({"brain.eta": 0.2}) and
    `iterations_scale` are applied first and recorded; config.yaml is the scenario actually run.
    Raises Interrupted (folder resumable) when a signal stopped it.
    """
    from colornav.scenario import apply_overrides, dump_scenario_yaml, scenario_hash

    if window < 1:
        raise ValueError(f"window must be >= 1 (got {window})")
    if checkpoint_every < 0:
        raise ValueError(f"checkpoint_every must be >= 0 (got {checkpoint_every})")
    if overrides:
        scenario = apply_overrides(scenario, dict(overrides))
    scenario = scale_iterations(scenario, iterations_scale)
    seed, seed_source = resolve_seed(seed, scenario)
    run_dir = (
        runio.claim_run_dir(out_dir)
        if out_dir is not None
        else runio.new_run_dir(results_dir, scenario.name, seed)
    )
    text = dump_scenario_yaml(scenario)
    s_hash = scenario_hash(scenario)
    for sub in (runio.TRAJECTORIES, runio.CHECKPOINTS):
        (run_dir / sub).mkdir(exist_ok=True)
    runio.atomic_write_text(run_dir / runio.CONFIG, text)
    runio.atomic_write_text(
        run_dir / runio.COMMAND,
        (command or f"colornav.experiment.train({scenario.name!r}, seed={seed})") + "\n",
    )
    brain_rng, world_rng = seed_streams(seed)
    brain = new_brain(scenario, brain_rng)
    runio.write_meta(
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
            "environment": runio.environment(),
            "git": runio.git_revision(),
            "started": runio.timestamp(),
            "ended": None,
            "resumes": [],
        },
    )
    r = Run(
        run_dir=run_dir,
        scenario=scenario,
        scenario_yaml=text,
        scenario_hash=s_hash,
        seed=seed,
        brain=brain,
        brain_rng=brain_rng,
        world_rng=world_rng,
        checkpoint_every=checkpoint_every,
        window_size=window,
        metrics=runio.CsvLog(run_dir / runio.METRICS, runio.METRICS_COLUMNS),
        events=runio.CsvLog(run_dir / runio.EVENTS, runio.EVENTS_COLUMNS),
    )
    return _execute(r, progress, handle_signals)


def resume(
    run_dir: Path,
    *,
    progress: bool = False,
    handle_signals: bool = True,
    command: str | None = None,
) -> Path:
    """Continue an interrupted (or killed) run from its newest checkpoint to the end.

    The CSV logs are cut back to the sizes the checkpoint recorded (rows written after it are
    written again, identically), so the finished folder equals that of an uninterrupted run. A
    run killed before its first checkpoint restarts from iteration 0 in the same folder. Refuses
    (RunDirError) a complete run, or one whose config.yaml no longer matches what was trained.
    """
    r = rebuild(Path(run_dir))
    runio.update_meta(
        r.run_dir,
        status="running",
        ended=None,
        resumes=[
            *runio.read_meta(r.run_dir).get("resumes", []),
            {
                "at": runio.timestamp(),
                "from_iteration": r.cursor.global_iteration,
                "command": command or "colornav.experiment.resume()",
            },
        ],
    )
    return _execute(r, progress, handle_signals)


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
