"""The `colornav` command line: thin wrappers that parse options and call the library.

Every command turns expected failures (bad scenario, bad checkpoint, missing file) into one line on
stderr and exit code 2, without a traceback.
"""

from __future__ import annotations

from pathlib import Path

import typer

from colornav import __version__
from colornav.brain.params import PRESETS, preset_params
from colornav.cli import baselines, runs, studies
from colornav.cli.options import ITERATIONS_SCALE_HELP, SEEDS_HELP, STUDY_SEEDS_HELP, check_scale
from colornav.cli.sweeps import run_plot_sweep, run_sweep
from colornav.run.training import command_line
from colornav.scenario import ScenarioError, load_scenario, parse_override, scenario_warnings
from colornav.sweep import SeedsError

app = typer.Typer(
    name="colornav",
    help="Train, evaluate and inspect the paper's contact-driven navigation network.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"colornav {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: bool = typer.Option(
        False, "--version", callback=_print_version, is_eager=True, help="Print the version."
    ),
) -> None:
    """Train, evaluate and inspect the paper's contact-driven navigation network."""


runs.register(app)  # train, resume, eval, plot, animate
baselines.register(app)  # baseline, plot-baselines (issue 8)
studies.register(app)  # audit, sensitivity (issue 15)


def fail(message: str, code: int = 2) -> None:
    """Print one line to stderr and exit with `code` (2: bad input)."""
    typer.echo(message, err=True)
    raise typer.Exit(code)


@app.command()
def validate(
    files: list[Path] = typer.Argument(..., help="Scenario YAML files to check."),
) -> None:
    """Check scenario files: one line per problem (FILE:LINE: field: message), exit 2 if any."""
    bad = False
    for f in files:
        try:
            s = load_scenario(f)
        except ScenarioError as exc:
            bad = True
            for line in exc.problems:
                typer.echo(line, err=True)
            continue
        stages = ", ".join(st.name for st in s.curriculum)
        typer.echo(f"{f}: ok ({s.name}: {len(s.curriculum)} stage(s): {stages})")
        for line in scenario_warnings(s):
            typer.echo(f"{f}: warning: {line}", err=True)
    if bad:
        raise typer.Exit(2)


@app.command()
def show(
    scenario: Path = typer.Argument(..., help="Scenario YAML file."),
    stage: str | None = typer.Option(
        None, "--stage", help="Draw only this stage (default: every stage, one panel each)."
    ),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="The PNG file to write "
        "(default: results/<name>/show.png; show_<stage>.png with --stage).",
    ),
) -> None:
    """Draw the arena, the objects in their class hues, the robot at its start pose and its sensor
    rays (coloured by what they hit, grey when nothing is in range) as a PNG; print its path."""
    try:
        s = load_scenario(scenario)
        if stage is not None:
            s.stage(stage)  # an unknown name: one line listing the valid stages
    except ScenarioError as exc:
        for line in exc.problems:
            typer.echo(line, err=True)
        raise typer.Exit(2) from None
    # lazy: matplotlib: ~0.7 s of start-up
    from colornav.plotting.scene import render_scene

    try:
        path = render_scene(s, stage, out)
    except OSError as exc:
        fail(f"{out or 'results'}: cannot write the picture: {exc.strerror or exc}")
    typer.echo(str(path))


# --------------------------------------------------------------------------- sweeps (issue 7)


@app.command()
def sweep(
    scenarios: list[Path] = typer.Argument(..., help="Scenario YAML files (one grid axis)."),
    seeds: str = typer.Option("0:30", help=SEEDS_HELP),
    sets: list[str] = typer.Option(
        [], "--set", help="PATH=V1,V2,... a grid axis over a scenario field (repeatable)."
    ),
    workers: int | None = typer.Option(None, help="Local worker processes \\[default: cores]."),
    scheduler: str | None = typer.Option(
        None, help="Use a running Dask cluster instead, e.g. tcp://HOST:8786."
    ),
    out: Path | None = typer.Option(
        None,
        help="The sweep folder (created, or resumed): summary.csv, sweep.json and one run "
        "folder per job in OUT/runs \\[default: results/sweeps/<name>].",
    ),
    iterations_scale: float = typer.Option(
        1.0, "--iterations-scale", help=ITERATIONS_SCALE_HELP + " Training and evaluation."
    ),
    retries: int = typer.Option(2, help="Extra attempts for a job that fails."),
    eval_scenario: Path | None = typer.Option(
        None, "--eval", help="Evaluate on this scenario's stages \\[default: the training one]."
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar, no tally."),
    dashboard: bool = typer.Option(
        False, "--dashboard", help="Start Dask's dashboard (a free port; its link on stderr)."
    ),
    tensorboard: Path | None = typer.Option(
        None,
        help="A folder for TensorBoard scalars of every finished job's metrics, one run per "
        "job named by its settings (needs tensorboardX).",
    ),
) -> None:
    """Train + evaluate every scenario x seed x --set combination on Dask; write summary.csv.

    Finished jobs are kept: rerunning the same command resumes an interrupted sweep.
    """

    args = (scenarios, seeds, sets, workers, scheduler, out, retries, eval_scenario, quiet)
    scale = check_scale(iterations_scale)
    more = (command_line(), dashboard, tensorboard, scale)
    raise typer.Exit(run_sweep(*args, *more))


@app.command("plot-sweep")
def plot_sweep(
    sweep_dir: Path = typer.Argument(..., help="A folder written by `colornav sweep`."),
    out: Path | None = typer.Option(
        None, help="The folder for the PNGs and tables \\[default: SWEEP_DIR/plots]."
    ),
    band: str = typer.Option("bootstrap", help="95% band: bootstrap (median) or percentile."),
) -> None:
    """Learning curves (median over seeds, 95% band) per setting and a table of final metrics."""

    raise typer.Exit(run_plot_sweep(sweep_dir, out, band))


# --------------------------------------------------------------------------- reproduce (issue 5)


@app.command()
def reproduce(
    seeds: str = typer.Option(
        "confirmation",
        help="confirmation (the protocol's reported set), " + STUDY_SEEDS_HELP,
    ),
    out: Path = typer.Option(
        Path("results/reproduce"),
        help="The study folder (created, or resumed): report.md, claims.json, figures and "
        "one job folder per variant and seed in OUT/runs.",
    ),
    quick: bool = typer.Option(False, help="Every stage at a tenth of its length (smoke test)."),
    iterations_scale: float = typer.Option(
        1.0,
        "--iterations-scale",
        help=ITERATIONS_SCALE_HELP + " Times --quick's tenth; at any scale but 1 the report "
        "and claims.json say the run is not the protocol's size.",
    ),
    preset: str = typer.Option("default", help="Brain preset of the main variant."),
    workers: int | None = typer.Option(None, help="Local worker processes \\[default: cores]."),
    scheduler: str | None = typer.Option(None, help="A running Dask cluster, tcp://HOST:8786."),
    sets: list[str] = typer.Option(
        [], "--set", help="brain.FIELD=VALUE: change the main brain (repeatable)."
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
    protocol: Path | None = typer.Option(
        None, help="Protocol file \\[default: scenarios/reproduce/protocol.yaml]."
    ),
) -> None:
    """Run every claim of the paper over SEEDS seeds against the untrained control, with
    ablations and the literal preset; write OUT/report.md, OUT/claims.json and figures."""
    # lazy: its figures import matplotlib: ~0.7 s of start-up
    from colornav.reproduce.plan import ProtocolError
    from colornav.reproduce.study import reproduce as run

    check_scale(iterations_scale)
    if preset not in PRESETS:
        fail(f"--preset {preset}: unknown preset ({', '.join(PRESETS)})")
    brain: dict[str, object] = {}
    for item in sets:
        try:  # the project's loader: tags, huge numbers and bad YAML are one line, like train's
            key, value = parse_override(item)
        except ScenarioError as exc:
            fail(exc.problems[0])
        if not key.startswith("brain.") or len(key) <= 6:
            fail(f"--set {item[:40]}: expected brain.FIELD=VALUE")
        brain[key[6:]] = value
    try:
        preset_params(preset, **brain)
    except Exception as exc:  # pydantic's message names the field
        fail(f"--set: {str(exc).splitlines()[0][:120]}")
    if out.exists() and not out.is_dir():
        fail(f"{out}: exists and is not a folder")
    try:
        how = (workers, preset, scheduler, not quiet, brain, protocol)
        path = run(seeds, out, quick, *how, iterations_scale=iterations_scale)
    except ProtocolError as exc:
        fail(exc.problems[0] if len(exc.problems) == 1 else "\n".join(exc.problems))
    except SeedsError as exc:  # `--seeds TEXT: problem`, as every command says it
        fail(str(exc))
    except ValueError as exc:
        fail(f"reproduce: {exc}")
    except OSError as exc:  # --out /proc/x, a full disk: one line naming the file
        if exc.filename is None and scheduler is not None:  # as `colornav sweep` says it
            fail(f"--scheduler {scheduler}: cannot connect ({str(exc).splitlines()[0][:80]})")
        fail(f"{exc.filename or out}: cannot write: {exc.strerror or exc}")
    typer.echo(str(path))
