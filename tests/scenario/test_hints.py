"""Help for a researcher's own scenario (issue 17): YAML syntax errors with their column and the
usual cause, a hue given in degrees, and two classes the brain cannot tell apart."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.scenario import scenario_warnings
from tests.helpers.scenario import BASE, edit, one_problem, parse


def test_a_tab_in_the_indentation() -> None:
    text = edit("  food: {hue", "\tfood: {hue")
    assert one_problem(text) == (
        "x.yaml:4: YAML syntax error: found character that cannot start any token (column 1); "
        "a tab: YAML indents with spaces only"
    )


def test_an_indentation_that_does_not_line_up() -> None:
    text = edit("  food: {hue", "   food: {hue")
    msg = one_problem(text)
    assert msg.startswith("x.yaml:4: YAML syntax error: ") and "(column 4)" in msg
    assert msg.endswith("check the indentation (the keys of one mapping start in one column)")


def test_an_unclosed_bracket() -> None:
    msg = one_problem(edit("behaviour: attractive}", "behaviour: attractive"))
    assert "(column " in msg and msg.endswith("a '{' or '[' left open?")


def test_a_hue_in_degrees() -> None:
    assert one_problem(edit("hue: 0.333", "hue: 60")) == (
        "x.yaml:4: classes.food.hue: must be <= 1, got 60 (hues are fractions of the colour "
        "circle: 60 degrees is 60/360 = 0.167)"
    )
    assert "degrees" not in one_problem(edit("hue: 0.333", "hue: 400"))  # not a degree
    assert "degrees" not in one_problem(edit("hue: 0.333", "hue: 7"))  # likelier a slip


def test_same_hue_opposite_behaviours_warn(tmp_path: Path) -> None:
    assert scenario_warnings(parse(BASE)) == []
    close = parse(edit("hue: 0.333", "hue: 0.66"))  # 0.007 from the walls' 0.667
    (line,) = scenario_warnings(close)
    assert line.startswith("classes.wall, classes.food: hues 0.667 and 0.66 are within")
    assert "cannot tell them apart" in line
    same_kind = parse(
        edit(
            "food: {hue: 0.333, behaviour: attractive}", "food: {hue: 0.667, behaviour: repulsive}"
        )
    )
    assert scenario_warnings(same_kind) == []  # the same behaviour: nothing to tell apart
    path = tmp_path / "close.yaml"
    path.write_text(edit("hue: 0.333", "hue: 0.66"))
    r = CliRunner().invoke(app, ["validate", str(path)])
    assert r.exit_code == 0
    assert r.stderr.strip() == f"{path}: warning: {line}"
