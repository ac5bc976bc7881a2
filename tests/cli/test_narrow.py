"""An 80-column terminal (issue 17): eval's table stacks rather than cutting numbers, and
`train --help` shows every option's help whole."""

from __future__ import annotations

import io
import re

import pytest
from rich.console import Console
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run.evaluate import render_class_table, render_tables
from colornav.scenario import Scenario

RESULT = {
    "stages": [
        {
            "name": "hexagon-ring-final",
            "pass": 1,
            "iterations": 123456,
            "collisions": 98765,
            "captures": 4321,
            "targets": 5678,
            "capture_order": ["t1", "t2"],
            "collisions_per_1000": 876.5,
            "captures_per_1000": 35.1,
            "attractive_contacts": 24680,
            "repulsive_contacts": 13579,
            "cells_visited": 97531,
            "by_class": {
                "wall": {
                    "behaviour": "repulsive",
                    "hue": 0.667,
                    "contacts": 13579,
                    "episodes": 98765,
                    "captures": 0,
                    "objects": 7,
                },
            },
        }
    ],
}
RESULT["total"] = {**RESULT["stages"][0], "name": "total"}  # type: ignore[index]


def _printed(tables: list[object], width: int) -> str:
    console = Console(width=width, file=io.StringIO(), force_terminal=False)
    for t in tables:
        console.print(t)
    out = console.file.getvalue()  # type: ignore[attr-defined]
    assert max(len(line) for line in out.splitlines()) <= width
    return out


@pytest.mark.parametrize("width", [80, 200])
def test_eval_table_loses_no_number(width: int) -> None:
    tables = render_tables(RESULT, "a title", width)
    assert len(tables) == (2 if width == 80 else 1)
    out = _printed([*tables, render_class_table(RESULT)], width)
    assert "…" not in out
    for number in ("123456", "98765", "4321/5678", "876.5", "35.1", "24680", "13579", "97531"):
        assert number in out, number
    assert "t1 t2" in out and "hexagon" in out


def test_train_help_at_80_columns() -> None:
    r = CliRunner().invoke(app, ["train", "--help"], env={"COLUMNS": "80", "TERM": "dumb"})
    assert r.exit_code == 0
    assert "…" not in r.output and "18446744073709551615" not in r.output
    words = " ".join(r.output.replace("│", " ").split())
    assert "[default: RESULTS/<name>/<time>_s<seed>, name: the scenario's]" in words


def test_seed_range_is_still_checked(multi: Scenario) -> None:
    for bad in ("-1", str(2**64)):
        r = CliRunner().invoke(app, ["eval", "--untrained", "x.yaml", "--seed", bad])
        assert r.exit_code == 2 and re.search(r"not in 0\.\.2\*\*64-1", r.output), r.output
