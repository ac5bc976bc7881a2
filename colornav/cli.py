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
