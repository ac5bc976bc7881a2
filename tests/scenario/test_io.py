"""Shipped scenarios, includes, the dump/reload round trip, hashing, --set overrides and the CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.scenario import (
    ScenarioError,
    apply_overrides,
    dump_scenario_yaml,
    load_scenario,
    parse_override,
    parse_scenario,
    scenario_hash,
    scenario_to_dict,
)
from tests.helpers import SCENARIOS
from tests.helpers.scenario import BASE, edit, parse

SHIPPED = sorted(SCENARIOS.glob("*.yaml"))


def test_the_shipped_set_is_there() -> None:
    names = {p.stem for p in SHIPPED}
    assert {"corridors", "targets", "spatial", "paper", "transfer", "swapped", "tiny"} <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_scenario_validates_and_round_trips(path: Path) -> None:
    s = load_scenario(path)
    text = dump_scenario_yaml(s)
    again = parse_scenario(text, source="config.yaml")
    assert again == s
    assert scenario_hash(again) == scenario_hash(s)
    json.dumps(scenario_to_dict(s), allow_nan=False)  # plain data


def test_shipped_scenarios_follow_the_standard_classes() -> None:
    for path in SHIPPED:
        s = load_scenario(path)
        for cls in s.classes.values():
            assert cls.hue in (0.333, 0.667)
        behaviour = {c.hue: c.behaviour for c in s.classes.values()}
        if path.stem == "swapped":
            assert behaviour == {0.333: "repulsive", 0.667: "attractive"}
        else:
            assert behaviour == {0.667: "repulsive", 0.333: "attractive"}


def test_corridors_is_obstacle_only_and_paper_is_the_whole_curriculum() -> None:
    corridors = load_scenario(SCENARIOS / "corridors.yaml")
    for st in corridors.curriculum:
        assert all(corridors.classes[o.class_].behaviour == "repulsive" for o in st.world.objects)
    targets = load_scenario(SCENARIOS / "targets.yaml")
    spatial = load_scenario(SCENARIOS / "spatial.yaml")
    paper = load_scenario(SCENARIOS / "paper.yaml")
    assert paper.curriculum == corridors.curriculum + targets.curriculum + spatial.curriculum


def test_spatial_targets_are_where_the_file_says() -> None:
    s = load_scenario(SCENARIOS / "spatial.yaml")

    def polar(stage: str, obj: str) -> tuple[float, float]:
        st = s.stage(stage)
        (cx, cy) = next(o for o in st.world.objects if o.id == obj).circle.center  # type: ignore[union-attr]
        dx, dy = cx - st.start.x, cy - st.start.y
        return math.hypot(dx, dy), math.degrees(math.atan2(dy, dx)) - st.start.heading

    for stage, near_side in (("near-left", 1), ("near-right", -1)):
        d, a = polar(stage, "near")
        assert d == pytest.approx(4, abs=1e-3) and a == pytest.approx(30 * near_side, abs=1e-2)
        d, a = polar(stage, "far")
        assert d == pytest.approx(9, abs=1e-3) and a == pytest.approx(-30 * near_side, abs=1e-2)
    assert polar("far-left-alone", "far")[1] == pytest.approx(30, abs=1e-2)
    assert polar("far-right-alone", "far")[1] == pytest.approx(-30, abs=1e-2)


def test_dump_uses_file_keys_and_keeps_one_shape() -> None:
    d = scenario_to_dict(parse(BASE))
    objects = d["curriculum"][0]["world"]["objects"]
    assert objects[0] == {
        "id": "c1",
        "class": "wall",
        "polygon": [[10.0, 0.0], [12.0, 0.0], [12.0, 20.0], [10.0, 20.0]],
    }
    assert set(objects[1]) == {"id", "class", "circle"} and set(objects[2]) == {
        "id",
        "class",
        "rect",
    }
    assert d["robot"]["sensors"] == {"count": 67, "fov": 180.0, "range": 10.0}
    assert d["curriculum"][0]["repeat"] == 1


def test_hash_changes_with_content() -> None:
    a, b = parse(BASE), parse(edit("iterations: 100", "iterations: 101"))
    assert scenario_hash(a) != scenario_hash(b) and len(scenario_hash(a)) == 64
    assert scenario_hash(a) == scenario_hash(parse(BASE.replace("{x: 2, y: 2,", "{x: 2.0, y: 2,")))


# --- includes -------------------------------------------------------------------------------


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


INCLUDER = """\
name: main
classes:
  wall: {hue: 0.667, behaviour: repulsive}
curriculum:
  - include: parts/base.yaml
  - name: own
    iterations: 5
    start: {x: 2, y: 2}
    world: {size: [10, 10]}
"""


def test_include_splices_stages_and_merges_classes(tmp_path: Path) -> None:
    write(tmp_path / "parts" / "base.yaml", edit("hue: 0.667", "hue: 0.5"))
    s = load_scenario(write(tmp_path / "main.yaml", INCLUDER))
    assert [st.name for st in s.curriculum] == ["s1", "own"]
    assert s.classes["wall"].hue == 0.667  # the including file's definition wins
    assert s.classes["food"].hue == 0.333  # taken from the included file
    again = parse_scenario(dump_scenario_yaml(s))
    assert again == s


def test_include_problems_point_into_the_included_file(tmp_path: Path) -> None:
    base = write(tmp_path / "parts" / "base.yaml", edit("iterations: 100", "iterations: 0"))
    main = write(tmp_path / "main.yaml", INCLUDER)
    with pytest.raises(ScenarioError) as info:
        load_scenario(main)
    assert info.value.problems == [
        f"{base}:7: curriculum[0].iterations: must be >= 1, got 0 (included from {main}:5)"
    ]


def test_problem_from_the_combination_names_both_files(tmp_path: Path) -> None:
    # Valid on its own; with the including file's bigger robot the start pose touches the wall.
    base = write(tmp_path / "parts" / "base.yaml", BASE)
    main = write(tmp_path / "main.yaml", "robot: {radius: 2.5, speed: 0.3}\n" + INCLUDER)
    with pytest.raises(ScenarioError) as info:
        load_scenario(main)
    assert info.value.problems == [
        f"{base}:8: curriculum[0].start: robot disc (radius 2.5) at (2, 2) is not inside the arena "
        f"(0, 0)-(40, 30) (the disc must fit, not touching the boundary) "
        f"(included from {main}:6)",
        f"{main}:9: curriculum[1].start: robot disc (radius 2.5) at (2, 2) is not inside the arena "
        "(0, 0)-(10, 10) (the disc must fit, not touching the boundary)",
    ]


def test_include_cycles_depth_and_bad_entries(tmp_path: Path) -> None:
    def loop(target: str) -> str:
        head = "name: a\nclasses: {w: {hue: 0, behaviour: repulsive}}\ncurriculum:\n"
        return head + f"  - include: {target}\n"

    a = write(tmp_path / "a.yaml", loop("b.yaml"))
    write(tmp_path / "b.yaml", loop("a.yaml"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(a)
    assert info.value.problems == [
        f"{tmp_path / 'b.yaml'}:4: curriculum[0].include: include cycle: 'a.yaml' is already "
        f"being included (a file may not include itself, directly or not) "
        f"(included from {a}:4)"
    ]
    for i in range(12):
        write(tmp_path / f"d{i}.yaml", loop(f"d{i + 1}.yaml"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(tmp_path / "d0.yaml")
    assert (
        len(info.value.problems) == 1 and "includes nested deeper than 8" in info.value.problems[0]
    )
    bad = write(tmp_path / "bad.yaml", loop("nope.yaml") + "    repeat: 2\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(bad)
    assert info.value.problems == [
        f"{tmp_path / 'nope.yaml'}: cannot read: No such file or directory (included from {bad}:4)",
        f"{bad}:5: curriculum[0]: unknown key 'repeat': an include entry has only 'include: FILE'",
    ]


def test_include_from_a_string_resolves_from_base_dir(tmp_path: Path) -> None:
    write(tmp_path / "parts" / "base.yaml", BASE)
    s = parse_scenario(INCLUDER, source="inline", base_dir=tmp_path)
    assert [st.name for st in s.curriculum] == ["s1", "own"]


# --- overrides ------------------------------------------------------------------------------


def test_overrides_apply_and_revalidate() -> None:
    s = parse(BASE)
    t = apply_overrides(
        s, {"brain.eta": 0.2, "robot.sensors.range": 8, "curriculum[0].iterations": 100}
    )
    assert t.brain.eta == 0.2 and t.robot.sensors.range == 8.0 and t.curriculum[0].iterations == 100
    t = apply_overrides(
        s, {"curriculum[s1].repeat": 4, "classes.lava": {"hue": 0.0, "behaviour": "repulsive"}}
    )
    assert t.curriculum[0].repeat == 4 and "lava" in t.classes
    assert s.curriculum[0].repeat == 1  # the original is untouched


@pytest.mark.parametrize(
    ("overrides", "expected"),
    [
        (
            {"robot.sensor.range": 8},
            "--set robot.sensor.range: unknown key 'sensor' (did you mean 'sensors'?)",
        ),
        ({"brain.etta": 0.2}, "--set brain.etta: unknown key 'etta' (did you mean 'eta'?)"),
        (
            {"curriculum[3].iterations": 1},
            "--set curriculum[3].iterations: index 3 out of range: curriculum has 1 item(s)",
        ),
        (
            {"curriculum[s9].iterations": 1},
            "--set curriculum[s9].iterations: no item named 's9' in curriculum (names: s1)",
        ),
        ({"robot.radius.x": 1}, "--set robot.radius.x: robot.radius is a number, it has no 'x'"),
        (
            {"robot..radius": 1},
            "--set robot..radius: bad path syntax at '..radius' "
            "(use e.g. curriculum[0].iterations)",
        ),
        ({"curriculum[0].iterations": -1}, "--set curriculum[0].iterations: must be >= 1, got -1"),
        ({"brain.eta": "fast"}, "--set brain.eta: expected a number, got 'fast'"),
        (
            {"robot.sensors": {"count": "x"}},
            "--set robot.sensors: count: expected an integer, got 'x'",
        ),
        (
            {"robot.radius": 3},
            "--set: curriculum[0].start: robot disc (radius 3) at (2, 2) is not inside the arena "
            "(0, 0)-(40, 30) (the disc must fit, not touching the boundary) (after the overrides)",
        ),
    ],
)
def test_bad_overrides_name_the_path(overrides: dict[str, object], expected: str) -> None:
    with pytest.raises(ScenarioError) as info:
        apply_overrides(parse(BASE), overrides)
    assert expected in info.value.problems, info.value.problems


def test_parse_override_reads_values_as_yaml() -> None:
    assert parse_override("brain.eta=0.2") == ("brain.eta", 0.2)
    assert parse_override("curriculum[0].world.size=[50, 40]") == (
        "curriculum[0].world.size",
        [50, 40],
    )
    assert parse_override("seed=null") == ("seed", None)
    assert parse_override("name = 'x y'") == ("name", "x y")
    for bad, msg in [
        ("brain.eta", "--set brain.eta: expected PATH=VALUE (e.g. brain.eta=0.2)"),
        ("brain.eta=", "--set brain.eta: missing value after '='"),
        (
            "seed=!!python/object:os.system {}",
            "--set seed: unsupported YAML tag '!!python/object:os.system'",
        ),
    ]:
        with pytest.raises(ScenarioError) as info:
            parse_override(bad)
        assert info.value.problems == [msg]


# --- CLI ------------------------------------------------------------------------------------


def test_cli_validate_good_files() -> None:
    result = CliRunner().invoke(app, ["validate", *map(str, SHIPPED)])
    assert result.exit_code == 0, result.output
    assert f"{SCENARIOS / 'tiny.yaml'}: ok" in result.output


def test_cli_validate_bad_file_prints_one_line_per_problem(tmp_path: Path) -> None:
    bad = write(
        tmp_path / "bad.yaml",
        edit("hue: 0.667", "hue: 7", edit("iterations: 100", "iteratons: 100")),
    )
    result = CliRunner().invoke(app, ["validate", str(SCENARIOS / "tiny.yaml"), str(bad)])
    assert result.exit_code == 2
    err = result.stderr.splitlines()
    assert err == [
        f"{bad}:3: classes.wall.hue: must be <= 1, got 7",
        f"{bad}:6: curriculum[0].iterations: required key missing",
        f"{bad}:7: curriculum[0]: unknown key 'iteratons' (did you mean 'iterations'?)",
    ]
    assert "Traceback" not in result.output


def test_cli_validate_refuses_tags_and_bombs_without_traceback(tmp_path: Path) -> None:
    evil = write(tmp_path / "evil.yaml", "name: !!python/object/apply:os.system ['echo hi']\n")
    result = CliRunner().invoke(app, ["validate", str(evil)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert result.stderr.splitlines() == [
        f"{evil}:1: name: unsupported YAML tag '!!python/object/apply:os.system'"
    ]


def test_brain_block_round_trips_with_a_preset() -> None:
    s = parse(edit("name: t", "name: t\nbrain: {preset: literal, eta: 0.2}"))
    assert s.brain.eta == 0.2
    again = parse_scenario(dump_scenario_yaml(s))
    assert again == s and scenario_hash(again) == scenario_hash(s)


def test_preset_override_moves_the_parameters_onto_the_preset() -> None:
    # A dumped brain block lists every field: `--set brain.preset=literal` must change them all,
    # keeping only what the user changed relative to the old preset.
    from colornav.brain import preset_params

    s = load_scenario(Path("scenarios/tiny.yaml"))
    literal = apply_overrides(s, {"brain.preset": "literal"})
    assert literal.brain == preset_params("literal")
    tuned = apply_overrides(s, {"brain.preset": "literal", "brain.eta": 0.2})
    assert tuned.brain == preset_params("literal", eta=0.2)
    assert apply_overrides(tuned, {"brain.preset": "default"}).brain == preset_params(
        "default", eta=0.2
    )
    with pytest.raises(ScenarioError, match=r"--set brain.preset: unknown brain preset 'nope'"):
        apply_overrides(s, {"brain.preset": "nope"})
