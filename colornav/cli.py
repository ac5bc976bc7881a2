"""The `colornav` command line: thin wrappers that parse options and call the library.

Every command turns expected failures (bad scenario, bad checkpoint, missing file) into one line on
stderr and exit code 2, without a traceback.
"""

from __future__ import annotations

from pathlib import Path

import typer

from colornav import cli_run
from colornav.scenario import ScenarioError, load_scenario

app = typer.Typer(
    name="colornav",
    help="Train, evaluate and inspect the paper's contact-driven navigation network.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
cli_run.register(app)  # train, resume, eval, plot, animate


def fail(message: str, code: int = 2) -> None:
    """Print one line to stderr and exit with `code` (2: bad input)."""
    typer.echo(message, err=True)
    raise typer.Exit(code)


@app.command()
def validate(
    files: list[Path] = typer.Argument(..., help="Scenario YAML files to check."),
) -> None:
    """Check scenario files; print one line per problem (FILE:LINE: field: message), exit 2 if any."""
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
        help="PNG to write (default: results/<name>/show.png; show_<stage>.png with --stage).",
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
    from colornav.plotting.scene import render_scene  # matplotlib only when drawing

    try:
        path = render_scene(s, stage, out)
    except OSError as exc:
        fail(f"{out or 'results'}: cannot write the picture: {exc.strerror or exc}")
    typer.echo(str(path))
