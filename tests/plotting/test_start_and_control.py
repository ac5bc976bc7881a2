"""Issue 17 item 9: trajectories mark the start; learning curves draw the untrained control
(from RUN/compare.json, written by `colornav compare RUN --save`) as a dashed line per stage."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from typer.testing import CliRunner

from colornav.cli import app
from colornav.plotting.runs import (
    CONTROL_COLOUR,
    _control_lines,
    draw_pass,
    plot_learning_curves,
    read_control,
)
from colornav.run import rundir, training
from colornav.scenario import Scenario, parse_scenario

TWO_STAGES = """\
name: two-stages
seed: 5
classes:
  wall: {hue: 0.667, behaviour: repulsive}
curriculum:
  - name: open
    iterations: 400
    repeat: 2
    start: {x: 2, y: 2, heading: 30}
    world: {size: [10, 8], walls: wall}
  - name: pillar
    iterations: 300
    start: {x: 2, y: 2, heading: 120}
    world:
      size: [10, 8]
      walls: wall
      objects:
        - {id: p1, class: wall, rect: {min: [4, 3], max: [5, 5]}}
"""


@pytest.fixture(scope="module")
def scenario() -> Scenario:
    return parse_scenario(TWO_STAGES, "two.yaml")


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, scenario: Scenario) -> Path:
    out = tmp_path_factory.mktemp("control") / "run"
    return training.train(scenario, None, out, checkpoint_every=0, window=200)


def test_start_is_marked_at_the_first_pose(run: Path, scenario: Scenario) -> None:
    traj = dict(np.load(run / "trajectories" / "pillar_p1.npz", allow_pickle=False))
    fig = Figure()
    ax = fig.subplots()
    draw_pass(ax, scenario, scenario.curriculum[1], traj)
    starts = [c for c in ax.collections if c.get_gid() == "start"]
    assert len(starts) == 1
    np.testing.assert_allclose(starts[0].get_offsets(), [[traj["x"][0], traj["y"][0]]])


def test_control_line_spans_each_stage_at_its_rate(scenario: Scenario) -> None:
    # A stage the control file lacks (or with a null rate) draws nothing; the others draw one
    # dashed line from the stage's first training iteration to its last, at the control's rate.
    control = {"open": {"collisions_per_1000": 12.5}, "pillar": {"collisions_per_1000": None}}
    fig = Figure()
    ax = fig.subplots()
    _control_lines(ax, scenario, control, "collisions_per_1000")
    lines = ax.get_lines()
    assert len(lines) == 1
    assert list(lines[0].get_xdata()) == [0, 800] and list(lines[0].get_ydata()) == [12.5, 12.5]
    assert lines[0].get_linestyle() == "--" and lines[0].get_color() == CONTROL_COLOUR


def test_compare_save_writes_what_plot_reads(run: Path, scenario: Scenario, tmp_path: Path) -> None:
    assert read_control(run) is None
    res = CliRunner().invoke(app, ["compare", str(run), "--save", "--json"])
    assert res.exit_code == 0, res.output
    saved = json.loads((run / rundir.COMPARE).read_text())
    assert saved["control"] == json.loads(res.output)["control"]
    assert saved["seed"] == 5
    control = read_control(run)
    assert control is not None and set(control) == {"open", "pillar"}
    assert plot_learning_curves(run, scenario, tmp_path / "curves.png").is_file()


def test_compare_save_refuses_another_scenario(run: Path, tmp_path: Path) -> None:
    other = tmp_path / "other.yaml"
    other.write_text(TWO_STAGES)
    res = CliRunner().invoke(app, ["compare", str(run), str(other), "--save"])
    assert res.exit_code == 2
    assert "compare --save" in res.output and "Traceback" not in res.output
