"""What --help and --version print (issue 17): no default an author wrote is lost."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from colornav import __version__
from colornav.cli.main import app


def help_text(*command: str) -> str:
    res = CliRunner().invoke(app, [*command, "--help"], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    return " ".join(res.output.replace("│", " ").split())  # rich wraps cells: compare words


def test_version() -> None:
    res = CliRunner().invoke(app, ["--version"])
    assert res.exit_code == 0
    assert res.output.strip() == f"colornav {__version__}"


@pytest.mark.parametrize(
    ("command", "default"),
    [
        (["sweep"], "[default: cores]"),
        (["sweep"], "[default: results/sweeps/<name>]"),
        (["plot-sweep"], "[default: SWEEP_DIR/plots]"),
        (["reproduce"], "[default: cores]"),
        (["baseline"], "[default: paper random braitenberg]"),
        (["baseline"], "[default: walk the curriculum]"),
        (["baseline-summary"], "[default: the run's]"),
        (["plot-baselines"], "[default: RUN/plots]"),
    ],
)
def test_written_defaults_survive_the_help_markup(command: list[str], default: str) -> None:
    assert default in help_text(*command)
