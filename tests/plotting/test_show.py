"""`colornav show` and the scene plot (colornav.plotting.scene)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.plotting.scene import draw_scene, edge_colour, fill_colour, render_scene
from colornav.scenario import load_scenario
from colornav.world.arena import World

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

SCENARIO = """\
name: pic
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: first
    iterations: 10
    start: {x: 2, y: 2, heading: 45}
    world:
      size: [20, 15]
      walls: wall
      objects:
        - {id: b1, class: wall, rect: {min: [6, 6], max: [9, 9]}}
        - {id: t1, class: food, circle: {center: [15, 10], radius: 1.0}}
  - name: second
    iterations: 10
    start: {x: 10, y: 7, heading: 180}
    world:
      size: [20, 15]
      objects:
        - {id: p1, class: wall, polygon: [[2, 2], [5, 2], [3, 6]]}
"""


@pytest.fixture
def scenario_file(tmp_path: Path) -> Path:
    path = tmp_path / "pic.yaml"
    path.write_text(SCENARIO)
    return path


def is_png(path: Path) -> bool:
    data = path.read_bytes()
    return len(data) > 1000 and data.startswith(PNG_MAGIC)


def test_show_one_stage_writes_a_png_and_prints_its_path(scenario_file: Path, tmp_path: Path):
    out = tmp_path / "deep" / "pic.png"
    res = CliRunner().invoke(
        app, ["show", str(scenario_file), "--stage", "second", "--out", str(out)]
    )
    assert res.exit_code == 0, res.output
    assert res.stdout.strip() == str(out)
    assert is_png(out)
    assert not [p for p in out.parent.iterdir() if p.name != "pic.png"]  # no temp file left


def test_show_defaults_to_every_stage_under_results(
    scenario_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(app, ["show", str(scenario_file)])
    assert res.exit_code == 0, res.output
    assert res.stdout.strip() == str(Path("results") / "pic" / "show.png")
    assert is_png(tmp_path / "results" / "pic" / "show.png")
    res = CliRunner().invoke(app, ["show", str(scenario_file), "--stage", "first"])
    assert res.exit_code == 0, res.output
    assert is_png(tmp_path / "results" / "pic" / "show_first.png")


def test_show_unknown_stage_is_one_line_listing_the_stages(scenario_file: Path, tmp_path: Path):
    res = CliRunner().invoke(
        app, ["show", str(scenario_file), "--stage", "frist", "--out", str(tmp_path / "x.png")]
    )
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "frist" in lines[0] and "first, second" in lines[0]
    assert not (tmp_path / "x.png").exists()


def test_show_bad_scenario_prints_the_problems(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCENARIO.replace("hue: 0.333", "hue: 1.5"))
    res = CliRunner().invoke(app, ["show", str(bad), "--out", str(tmp_path / "x.png")])
    assert res.exit_code == 2
    assert "Traceback" not in res.output
    assert "bad.yaml" in res.stderr and "hue" in res.stderr
    assert not (tmp_path / "x.png").exists()


def test_draw_scene_colours_objects_by_hue_and_rays_by_what_they_hit(scenario_file: Path) -> None:
    s = load_scenario(scenario_file)
    world = World(s.curriculum[0], s.classes, s.robot)
    fig = Figure()
    ax = fig.subplots()
    draw_scene(ax, world)
    faces = [tuple(np.round(p.get_facecolor()[:3], 6)) for p in ax.patches]
    assert tuple(np.round(fill_colour(0.667), 6)) in faces
    assert tuple(np.round(fill_colour(0.333), 6)) in faces
    rays = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert len(rays) == 1 and len(rays[0].get_segments()) == 67
    assert ax.get_aspect() == 1.0
    assert ax.get_xlabel() and ax.get_ylabel()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("wall" in t and "repulsive" in t for t in labels)
    assert any("food" in t and "attractive" in t for t in labels)
    # Outlines are the same hue, darker: blue and green stay distinct and recognisable.
    blue, green = edge_colour(0.667), edge_colour(0.333)
    assert blue[2] > blue[0] and blue[2] > blue[1]
    assert green[1] > green[0] and green[1] > green[2]


def test_captured_objects_are_not_drawn(scenario_file: Path, tmp_path: Path) -> None:
    s = load_scenario(scenario_file)
    world = World(s.curriculum[0], s.classes, s.robot)
    fig = Figure()
    ax = fig.subplots()
    draw_scene(ax, world, rays=False)
    before = len(ax.patches)
    world.set_state({**world.get_state(), "alive": np.array([True, False, True])})
    ax2 = Figure().subplots()
    draw_scene(ax2, world, rays=False)
    assert len(ax2.patches) == before - 1
    assert is_png(render_scene(s, "first", tmp_path / "r.png"))
