"""Trajectory marks by class (issue 17): a collision with one repulsive class is not drawn like a
collision with another, nor like a capture; learning curves split totals by class."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure

from colornav.plotting.runs import (
    class_markers,
    draw_pass,
    merge_short_windows,
    pass_hits,
    plot_learning_curves,
)
from colornav.run import rundir, training
from colornav.scenario import Scenario, parse_scenario

# Walls, a pillar class and a second repulsive class of another hue, and a target: the robot
# runs into the arena walls and the objects of both repulsive classes in 1500 iterations.
TWO_REPULSIVE = """\
name: two-repulsive
seed: 3
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  pillar: {hue: 0.1, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: room
    iterations: 1500
    start: {x: 2, y: 2, heading: 30}
    world:
      size: [10, 8]
      walls: wall
      objects:
        - {id: p1, class: pillar, rect: {min: [4, 3], max: [5, 5]}}
        - {id: p2, class: pillar, circle: {center: [8, 6], radius: 0.5}}
        - {id: t1, class: food, circle: {center: [2, 6], radius: 0.5}}
"""


@pytest.fixture(scope="module")
def scenario() -> Scenario:
    return parse_scenario(TWO_REPULSIVE, "two.yaml")


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, scenario: Scenario) -> Path:
    out = tmp_path_factory.mktemp("marks") / "run"
    return training.train(scenario, None, out, checkpoint_every=0, window=300)


def test_markers_per_behaviour(scenario: Scenario) -> None:
    assert class_markers(scenario) == {"wall": "o", "pillar": "s", "food": "o"}


def test_collisions_drawn_by_class(run: Path, scenario: Scenario) -> None:
    hits = pass_hits(run, "room", 1)
    events = rundir.read_csv(run / rundir.EVENTS)
    assert len(hits) == sum(e["collision"] == "1" or e["captured"] == "1" for e in events)
    assert {"wall", "pillar"} <= set(hits.values())  # the world makes both happen
    traj = np.load(run / "trajectories" / "room_p1.npz", allow_pickle=False)
    fig = Figure()
    ax = fig.subplots()
    draw_pass(ax, scenario, scenario.curriculum[0], dict(traj), hits)
    marks = [c for c in ax.collections if isinstance(c, PathCollection) and c.get_gid() != "start"]
    edges = {tuple(np.round(c.get_edgecolors()[0][:3], 3)) for c in marks}
    assert len(marks) == len(set(hits.values())) and len(edges) == len(marks)
    sizes = sorted(len(c.get_offsets()) for c in marks)
    counts = sorted(list(hits.values()).count(n) for n in set(hits.values()))
    assert sizes == counts


def test_learning_curves_split_collisions_by_class(
    run: Path, scenario: Scenario, tmp_path: Path
) -> None:
    path = plot_learning_curves(run, scenario, tmp_path / "curves.png")
    assert path.is_file()
    # The collisions panel has the total and one line per repulsive class.
    rows = [r for r in rundir.read_csv(run / rundir.METRICS) if r["kind"] == "window"]
    for r in rows:
        assert int(r["collisions"]) == int(r["episodes[wall]"]) + int(r["episodes[pillar]"])


def _row(stage: int, pass_no: int, it: int, n: int, coll: int) -> dict[str, str]:
    return {
        "stage_index": str(stage),
        "pass": str(pass_no),
        "global_iteration": str(it),
        "iteration": str(it),
        "targets_left": "0",
        "iterations": str(n),
        "collisions": str(coll),
        "captures": "0",
        "attractive_contacts": "0",
        "repulsive_contacts": str(coll),
        "episodes[wall]": str(coll),
        "contacts[wall]": str(coll),
    }


def test_short_windows_are_merged_into_the_one_before() -> None:
    """A 600-iteration pass in windows of 500 (500 + 100) is one point of 600; a pass shorter
    than a window keeps its one (short) window; windows of another pass are never merged."""
    rows = [_row(0, 1, 500, 500, 10), _row(0, 1, 600, 100, 7), _row(0, 2, 900, 300, 1)]
    rows.append(_row(1, 1, 1400, 500, 2))
    merged = merge_short_windows(rows, 500)
    assert [
        (r["pass"], r["iterations"], r["collisions"], r["global_iteration"]) for r in merged
    ] == [
        ("1", "600", "17", "600"),
        ("2", "300", "1", "900"),
        ("1", "500", "2", "1400"),
    ]
    assert merged[0]["episodes[wall]"] == "17"
