"""The run commands of the CLI: train, resume, eval, compare, plot, animate (registered by
colornav.cli).

Thin wrappers: parse options, call colornav.run.training / evaluate / plotting, turn expected
failures into one line on stderr and exit 2. `train` and `resume` print nothing on stdout but the
run folder's path, as the last line; a stop by SIGINT/SIGTERM exits 130 after a checkpoint.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NamedTuple, NoReturn

import typer

from colornav.brain import Brain
from colornav.run import board, rundir, training
from colornav.run.checkpoint import read_checkpoint
from colornav.run.evaluate import evaluate, render_class_table, render_tables
from colornav.run.rundir import RunDirError
from colornav.run.training import (
    EXIT_INTERRUPTED,
    Interrupted,
    resolve_seed,
    seed_streams,
    untrained_brain,
)
from colornav.scenario import (
    Scenario,
    ScenarioError,
    load_scenario,
    parse_override,
    scenario_warnings,
)
from colornav.store.npz import CheckpointError

EXIT_BAD_INPUT = 2
MAX_SEED = 2**64 - 1  # the scenario's bound (numpy's SeedSequence refuses negative seeds)


def _seed_range(value: int | None) -> int | None:
    """--seed's check, as a callback: click's IntRange would print its 20-digit bound in every
    help text, squeezing the other options' help in an 80-column terminal."""
    if value is not None and not 0 <= value <= MAX_SEED:
        raise typer.BadParameter(f"{value} is not in 0..2**64-1")
    return value


@contextmanager
def _expected_errors() -> Iterator[None]:
    """Bad scenario / checkpoint / run folder: its message on stderr, exit 2, no traceback."""

    try:
        yield
    except ScenarioError as exc:
        for line in exc.problems:
            typer.echo(line, err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except (CheckpointError, RunDirError) as exc:
        typer.echo(str(exc), err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:  # disk full, no permission: the run folder keeps its last checkpoint
        where = exc.filename if exc.filename is not None else "colornav"
        typer.echo(f"{where}: cannot write: {exc.strerror or exc}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _fail(message: str) -> NoReturn:
    typer.echo(message, err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _show_progress(quiet: bool) -> bool:
    # The bar goes to stderr; only when a person is watching both streams (stdout stays clean).
    return not quiet and sys.stdout.isatty() and sys.stderr.isatty()


def _log_every(quiet: bool, seconds: float) -> float | None:
    """Plain progress lines (a log file, nohup, SLURM) wherever the bar is not shown."""
    if not seconds >= 0 or seconds == math.inf:
        _fail(f"--log-every: must be a finite number of seconds >= 0 (got {seconds})")
    return None if quiet or _show_progress(quiet) else seconds


TENSORBOARD_HELP = (
    "A folder for TensorBoard scalars of every metrics window and pass, per class too "
    "(needs tensorboardX: the tensorboard extra)."
)


def _require_tensorboard(folder: Path | None) -> None:
    if folder is not None:
        try:
            board.require()
        except board.MissingTensorBoard as exc:
            _fail(str(exc))


LOG_EVERY_HELP = (
    "Without a terminal (a log file): a progress line every SECONDS and at each pass end "
    "(0: at pass ends only)."
)


def _finish_run(run: Callable[[], Path]) -> None:

    try:
        path = run()
    except Interrupted as exc:
        typer.echo(
            f"interrupted at iteration {exc.global_iteration}; checkpoint saved. "
            f"Continue with: colornav resume {exc.run_dir}",
            err=True,
        )
        typer.echo(str(exc.run_dir))
        raise typer.Exit(EXIT_INTERRUPTED) from None
    typer.echo(str(path))


def train(
    scenario: Path = typer.Argument(..., help="Scenario YAML file."),
    seed: int | None = typer.Option(
        None,
        "--seed",
        callback=_seed_range,
        help="Seed of everything random, 0..2**64-1 (default: the scenario's, else 0).",
    ),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="The run folder to create "
        "\\[default: RESULTS/<name>/<time>_s<seed>, name: the scenario's].",
    ),
    results: Path = typer.Option(
        Path("results"), "--results", help="Where default run folders go."
    ),
    sets: list[str] = typer.Option(
        [], "--set", help="Override a scenario value, e.g. --set brain.eta=0.2 (repeatable)."
    ),
    iterations_scale: float = typer.Option(
        1.0, "--iterations-scale", help="Multiply every stage's iterations (e.g. 0.1: quick run)."
    ),
    checkpoint_every: int = typer.Option(
        5000, "--checkpoint-every", help="Iterations between checkpoints (0: only on a signal)."
    ),
    window: int = typer.Option(500, "--window", help="Iterations per metrics.csv window row."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or lines."),
    log_every: float = typer.Option(30.0, "--log-every", metavar="SECONDS", help=LOG_EVERY_HELP),
    tensorboard: Path | None = typer.Option(None, "--tensorboard", help=TENSORBOARD_HELP),
) -> None:
    """Train a fresh brain on SCENARIO's curriculum; print the run folder's path."""

    with _expected_errors():
        s = load_scenario(scenario)
        for line in scenario_warnings(s):
            typer.echo(f"{scenario}: warning: {line}", err=True)
        overrides = dict(parse_override(item) for item in sets)
        if not 0 < iterations_scale < math.inf:  # also refuses nan
            _fail(f"--iterations-scale: must be a finite number > 0 (got {iterations_scale})")
        if checkpoint_every < 0 or window < 1:
            _fail("--checkpoint-every must be >= 0 and --window >= 1")
        every = _log_every(quiet, log_every)
        _require_tensorboard(tensorboard)
        _finish_run(
            lambda: training.train(
                s,
                seed,
                out,
                results_dir=results,
                overrides=overrides,
                iterations_scale=iterations_scale,
                checkpoint_every=checkpoint_every,
                window=window,
                progress=_show_progress(quiet),
                command=training.command_line(),
                log_every=every,
                tensorboard=tensorboard,
            )
        )


def resume(
    run_dir: Path = typer.Argument(..., help="Run folder of an interrupted train."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or lines."),
    log_every: float = typer.Option(30.0, "--log-every", metavar="SECONDS", help=LOG_EVERY_HELP),
    tensorboard: Path | None = typer.Option(None, "--tensorboard", help=TENSORBOARD_HELP),
) -> None:
    """Continue an interrupted run from its last checkpoint; print the run folder's path."""

    every = _log_every(quiet, log_every)
    _require_tensorboard(tensorboard)
    with _expected_errors():
        _finish_run(
            lambda: training.resume(
                run_dir,
                progress=_show_progress(quiet),
                command=training.command_line(),
                log_every=every,
                tensorboard=tensorboard,
            )
        )


def _checkpoint_file(path: Path) -> Path:
    """CKPT as given: a run folder (its final checkpoint) or a file; refuse unfinished runs."""

    if path.is_dir():
        return rundir.require_complete(path) / rundir.FINAL_CHECKPOINT
    folder = path.parent
    if (
        path.name == rundir.FINAL_CHECKPOINT
        and (folder / rundir.CONFIG).is_file()
        and not rundir.is_complete(folder)
    ):
        rundir.require_complete(folder)  # raises: the run folder is incomplete
    return path


class Loaded(NamedTuple):
    """A checkpoint ready to evaluate: where, in which scenario, with which seed."""

    path: Path
    scenario: Scenario  # SCENARIO if given, else the run's own (as it ran: scaled, overridden)
    own: Scenario  # the scenario the brain was trained on (SCENARIO for a bare brain file)
    brain: Brain
    seed: int  # --seed, else the run's


def load_trained(checkpoint: Path, target: Scenario | None, seed: int | None) -> Loaded:
    """CKPT (a finished run folder or a .npz) and the scenario to run it in."""
    path = _checkpoint_file(checkpoint)
    # A loaded brain draws nothing after its construction; the seed is recorded only.
    ck = read_checkpoint(path, target, rng=seed_streams(seed or 0)[0])
    run_seed = seed if seed is not None else int(ck.state["seed"] if ck.state else 0)
    inner = target if target is not None else ck.scenario
    if inner is None:  # read_checkpoint refuses this case; keeps the types honest
        _fail(f"{path}: no scenario to evaluate in")
    own = ck.scenario if ck.scenario is not None else inner
    return Loaded(path, inner, own, ck.brain, run_seed)


def eval_cmd(
    scenario: Path | None = typer.Argument(
        None, help="Scenario to run in (default: the checkpoint's own)."
    ),
    checkpoint: Path | None = typer.Option(
        None, "--checkpoint", "-c", help="Checkpoint file, or a finished run folder."
    ),
    untrained: bool = typer.Option(
        False,
        "--untrained",
        help="Evaluate a fresh brain (the innate-only control); with --checkpoint, the control "
        "of that run's seed, built as its training started (see also colornav compare).",
    ),
    stages: list[str] = typer.Option([], "--stage", help="Only this stage (repeatable)."),
    seed: int | None = typer.Option(
        None,
        "--seed",
        callback=_seed_range,
        help="Seed (default: the run's / scenario's, else 0).",
    ),
    learn: bool = typer.Option(False, "--learn/--no-learn", help="Let the brain learn."),
    passes: int | None = typer.Option(
        None, "--passes", min=1, help="Passes per stage (default: the stage's repeat)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Run each stage (learning off unless --learn) and report collisions, captures, coverage."""

    if checkpoint is None and not untrained:
        _fail("eval: give --checkpoint CKPT, --untrained, or both (the run's own control)")
    with _expected_errors():
        target = load_scenario(scenario) if scenario is not None else None
        if checkpoint is None:
            if target is None:
                _fail("eval --untrained: give the SCENARIO to evaluate in")
            run_seed, _ = resolve_seed(seed, target)
            sc, brain = target, untrained_brain(target, run_seed)
            what = f"untrained control, seed {run_seed}"
        else:
            got = load_trained(checkpoint, target, seed)
            sc, brain, what, run_seed = got.scenario, got.brain, str(got.path), got.seed
            if untrained:  # the brain train started from: the run's own scenario and seed
                brain = untrained_brain(got.own, got.seed)
                what = f"untrained control of {got.path}, seed {got.seed}"
        result = evaluate(sc, brain, stages or None, learn=learn, seed=run_seed, passes=passes)
    if as_json:
        typer.echo(json.dumps(result))
        return
    from rich.console import Console

    mode = "learning on" if learn else "learning off"
    console = Console() if sys.stdout.isatty() else Console(width=160)
    for table in render_tables(result, f"{sc.name}: {what} ({mode})", console.width):
        console.print(table)
    console.print(render_class_table(result))


def compare_cmd(
    run: Path = typer.Argument(..., help="A finished run folder, or a checkpoint file."),
    scenario: Path | None = typer.Argument(
        None, help="Scenario to run both in (default: the run's own, as it ran: scaled)."
    ),
    seed: int | None = typer.Option(
        None,
        "--seed",
        callback=_seed_range,
        help="Seed of the control (default: the run's).",
    ),
    as_json: bool = typer.Option(
        False, "--json", help='Print {"trained", "control", "ratio"}, each in eval\'s schema.'
    ),
    save: bool = typer.Option(
        False,
        "--save",
        help="Also write RUN/compare.json (a run folder, its own scenario and seed only); "
        "colornav plot then draws the control in the learning curves.",
    ),
) -> None:
    """The trained brain beside its untrained control (same seed, same worlds), learning off,
    one pass per stage, per class; ratio = trained / control."""
    from colornav.run.compare import compare, render_compare, save_compare

    if save and (not run.is_dir() or scenario is not None or seed is not None):
        _fail(f"compare --save: {run}: give a run folder alone (its own scenario and seed)")
    with _expected_errors():
        target = load_scenario(scenario) if scenario is not None else None
        got = load_trained(run, target, seed)
        result = compare(got.scenario, got.brain, untrained_brain(got.own, got.seed))
        if save:
            save_compare(run, result, got.seed)
    if as_json:
        typer.echo(json.dumps(result))
        return
    from rich.console import Console

    console = Console() if sys.stdout.isatty() else Console(width=160)
    title = f"{got.scenario.name}: {got.path} against its untrained control (seed {got.seed})"
    for table in render_compare(result, title):
        console.print(table)


def _parse_pass(items: list[str]) -> list[tuple[str | None, int]]:
    out: list[tuple[str | None, int]] = []
    for item in items:
        stage, sep, k = item.rpartition(":")
        try:
            out.append((stage if sep else None, int(k)))
        except ValueError:
            _fail(f"--pass {item}: expected K or STAGE:K (K a pass number, from 1)")
    return out


def plot(
    run_dir: Path = typer.Argument(..., help="A finished run folder."),
    out: Path | None = typer.Option(
        None, "--out", help="The folder for the PNGs \\[default: RUN/plots]."
    ),
    passes: list[str] = typer.Option(
        [], "--pass", help="Trajectory to draw: K or STAGE:K (repeatable; default first and last)."
    ),
) -> None:
    """Trajectories (paper Fig. 6/7 style), learning curves and the learned brain, as PNGs."""
    # lazy: matplotlib: ~0.7 s of start-up
    from colornav.plotting.runs import PlotError, plot_run

    with _expected_errors():
        try:
            paths = plot_run(run_dir, out, _parse_pass(passes))
        except PlotError as exc:
            _fail(str(exc))
    for p in paths:
        typer.echo(str(p))


def animate(
    run_dir: Path = typer.Argument(..., help="A finished run folder."),
    stage: str | None = typer.Option(None, "--stage", help="Stage (default: the last)."),
    pass_no: str | None = typer.Option(
        None, "--pass", help="K or STAGE:K, as in plot (K from 1; default: the last)."
    ),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="The file to write: FILE.gif, or FILE.mp4 (needs ffmpeg) "
        "\\[default: RUN/plots/<stage>_p<K>.gif].",
    ),
    fps: int = typer.Option(20, "--fps", help="Frames per second."),
    frames: int = typer.Option(120, "--frames", help="At most this many frames (subsampled)."),
    dpi: int = typer.Option(
        72, "--dpi", help="Frame resolution: pixels per inch of a 5.5-inch-wide frame (20-600)."
    ),
) -> None:
    """Animate one pass of a run (GIF; MP4 when ffmpeg is on PATH and FILE ends in .mp4)."""
    # lazy: matplotlib: ~0.7 s of start-up
    from colornav.plotting.animate import animate_pass

    # lazy: matplotlib: ~0.7 s of start-up
    from colornav.plotting.runs import PlotError

    k: int | None = None
    if pass_no is not None:
        ((named, k),) = _parse_pass([pass_no])
        if named is not None and stage is not None and named != stage:
            _fail(f"--pass {pass_no}: names stage '{named}' but --stage is '{stage}'")
        stage = named if named is not None else stage
    with _expected_errors():
        try:
            path = animate_pass(run_dir, stage, k, out, fps=fps, max_frames=frames, dpi=dpi)
        except PlotError as exc:
            _fail(str(exc))
    typer.echo(str(path))


def register(app: typer.Typer) -> None:
    """Add the run commands to the `colornav` app."""
    commands: list[tuple[str, Callable[..., Any]]] = [
        ("train", train),
        ("resume", resume),
        ("eval", eval_cmd),
        ("compare", compare_cmd),
        ("plot", plot),
        ("animate", animate),
    ]
    for name, fn in commands:
        app.command(name)(fn)
