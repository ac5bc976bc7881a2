"""Scenario schema: the base is valid, and every rejection names file, line, field and problem."""

from __future__ import annotations

import math

import pytest
from pydantic import ValidationError

from colornav.scenario import (
    ObjectSpec,
    Scenario,
    ScenarioError,
    StageSpec,
    UnknownStageError,
    Where,
    scenario_to_dict,
    validate_data,
)
from tests.helpers.scenario import BASE, edit, one_problem, parse, problems


def test_base_is_valid_and_has_the_papers_defaults() -> None:
    s = parse(BASE)
    assert s.name == "t" and s.seed is None
    assert (s.robot.radius, s.robot.speed, s.robot.max_turn) == (0.5, 0.35, 15.0)
    assert (s.robot.sensors.count, s.robot.sensors.fov, s.robot.sensors.range) == (67, 180.0, 10.0)
    st = s.curriculum[0]
    assert st.repeat == 1 and st.start.heading == 90.0 and st.world.size == (40.0, 30.0)
    assert [o.kind for o in st.world.objects] == ["polygon", "circle", "rect"]
    assert [o.class_ for o in st.world.objects] == ["wall", "food", "wall"]
    assert s.classes["food"].code == 1 and s.classes["wall"].code == -1
    assert st.world.objects[1].bounds() == (29.0, 19.0, 31.0, 21.0)


def test_stage_lookup_lists_valid_names() -> None:
    s = parse(BASE)
    assert s.stage("s1") is s.curriculum[0]
    with pytest.raises(UnknownStageError) as info:
        s.stage("s1x")
    assert str(info.value) == "t: no stage 's1x' (did you mean 's1'?); stages: s1"
    assert isinstance(info.value, KeyError) and isinstance(info.value, ScenarioError)


# (old text, new text, the expected problem line). Line numbers refer to BASE.
REJECTIONS = [
    # unknown keys, with the close match
    (
        "    iterations: 100",
        "    iterations: 100\n    iteratons: 5",
        "x.yaml:8: curriculum[0]: unknown key 'iteratons' (did you mean 'iterations'?)",
    ),
    ("name: t", "name: t\nrobto: {}", "x.yaml:2: unknown key 'robto' (did you mean 'robot'?)"),
    (
        "walls: wall",
        "walls: wall\n      wobble: 3",
        "x.yaml:12: curriculum[0].world: unknown key 'wobble'",
    ),
    (
        "{id: c1, class: wall,",
        "{id: c1, class_: wall,",
        "x.yaml:13: curriculum[0].world.objects[0]: unknown key 'class_' (did you mean 'class'?)",
    ),
    (
        "name: t",
        "name: t\nbrain: {etaa: 0.2}",
        "x.yaml:2: brain: unknown key 'etaa' (did you mean 'eta'?)",
    ),
    # wrong types
    (
        "iterations: 100",
        "iterations: many",
        "x.yaml:7: curriculum[0].iterations: expected an integer, got 'many'",
    ),
    (
        "iterations: 100",
        "iterations: 2.5",
        "x.yaml:7: curriculum[0].iterations: expected an integer, got 2.5",
    ),
    (
        "iterations: 100",
        "iterations: true",
        "x.yaml:7: curriculum[0].iterations: expected an integer, got true",
    ),
    (
        "wall: {hue: 0.667",
        "wall: {hue: '0.667'",
        "x.yaml:3: classes.wall.hue: expected a number, got '0.667'",
    ),
    ("size: [40, 30]", "size: 40", "x.yaml:10: curriculum[0].world.size: expected a list, got 40"),
    (
        "size: [40, 30]",
        "size: [40, 30, 1]",
        "x.yaml:10: curriculum[0].world.size: expected a list of 2 numbers [x, y], got a list of 3",
    ),
    (
        "[12, 20], [10, 20]]",
        "[12, 20], [10]]",
        "x.yaml:13: curriculum[0].world.objects[0].polygon[3]: expected a list of 2 "
        "numbers [x, y], "
        "got a list of 1",
    ),
    ("name: s1", "name: [s1]", "x.yaml:6: curriculum[0].name: expected a string, got a list of 1"),
    (
        "name: t",
        "name: t\nbrain: {eta: '0.2'}",
        "x.yaml:2: brain.eta: expected a number, got '0.2'",
    ),
    (
        "behaviour: repulsive}",
        "behaviour: repulsve}",
        "x.yaml:3: classes.wall.behaviour: must be 'attractive' or 'repulsive', got 'repulsve' "
        "(did you mean 'repulsive'?)",
    ),
    # non-finite numbers
    (
        "size: [40, 30]",
        "size: [40, .inf]",
        "x.yaml:10: curriculum[0].world.size[1]: must be a finite number, got .inf",
    ),
    (
        "{x: 2, y: 2,",
        "{x: .nan, y: 2,",
        "x.yaml:8: curriculum[0].start.x: must be a finite number, got .nan",
    ),
    (
        "radius: 1.0}",
        "radius: -.inf}",
        "x.yaml:14: curriculum[0].world.objects[1].circle.radius: must be a finite "
        "number, got -.inf",
    ),
    # geometry
    (
        "polygon: [[10, 0], [12, 0], [12, 20], [10, 20]]",
        "polygon: [[10, 0], [12, 0]]",
        "x.yaml:13: curriculum[0].world.objects[0].polygon: needs at least 3 vertices (got 2)",
    ),
    (
        "polygon: [[10, 0], [12, 0], [12, 20], [10, 20]]",
        "polygon: [[10, 0], [12, 20], [12, 0], [10, 20]]",
        "x.yaml:13: curriculum[0].world.objects[0].polygon: is not a simple polygon: "
        "self-intersection at (11, 10)",
    ),
    (
        "polygon: [[10, 0], [12, 0], [12, 20], [10, 20]]",
        "polygon: [[10, 0], [11, 1], [12, 2]]",
        "x.yaml:13: curriculum[0].world.objects[0].polygon: has zero area (its vertices "
        "are collinear "
        "or repeated)",
    ),
    (
        "radius: 1.0}",
        "radius: 0}",
        "x.yaml:14: curriculum[0].world.objects[1].circle.radius: must be > 0, got 0",
    ),
    (
        "max: [8, 9]",
        "max: [8, 5]",
        "x.yaml:15: curriculum[0].world.objects[2].rect: min (5, 5) must be below and left of max "
        "(8, 5): min < max in both x and y",
    ),
    (
        "class: food, circle:",
        "class: food, rect: {min: [0, 0], max: [1, 1]}, circle:",
        "x.yaml:14: curriculum[0].world.objects[1]: needs exactly one of polygon, circle, rect "
        "(got circle, rect)",
    ),
    (
        "class: food, circle: {center: [30, 20], radius: 1.0}",
        "class: food",
        "x.yaml:14: curriculum[0].world.objects[1]: needs exactly one of polygon, circle, rect "
        "(got none)",
    ),
    (
        "center: [30, 20]",
        "center: [39.5, 20]",
        "x.yaml:14: curriculum[0].world.objects[1].circle: object is not inside the arena "
        "(0, 0)-(40, 30): its bounds are (38.5, 19)-(40.5, 21)",
    ),
    (
        "min: [5, 5]",
        "min: [-5, 5]",
        "x.yaml:15: curriculum[0].world.objects[2].rect: object is not inside the arena "
        "(0, 0)-(40, 30): its bounds are (-5, 5)-(8, 9)",
    ),
    # ids, classes, names
    (
        "{id: b1,",
        "{id: c1,",
        "x.yaml:15: curriculum[0].world.objects[2].id: duplicate id 'c1' (also objects[0])",
    ),
    (
        "{id: b1,",
        "{id: 'b 1',",
        "x.yaml:15: curriculum[0].world.objects[2].id: 'b 1' is not valid: use 1-64 "
        "letters, digits, "
        "'.', '_' or '-', starting with a letter or digit",
    ),
    (
        "{id: t1, class: food,",
        "{id: t1, class: fod,",
        "x.yaml:14: curriculum[0].world.objects[1].class: unknown class 'fod' (did you "
        "mean 'food'?); "
        "defined: food, wall",
    ),
    (
        "walls: wall",
        "walls: lava",
        "x.yaml:11: curriculum[0].world.walls: unknown class 'lava'; defined: food, wall",
    ),
    (
        "  food: {hue",
        "  'bad name': {hue",
        "x.yaml:4: classes.bad name: name 'bad name' is not valid: use 1-64 letters, "
        "digits, '.', '_' "
        "or '-', starting with a letter or digit",
    ),
    ("wall: {hue: 0.667", "wall: {hue: 1.5", "x.yaml:3: classes.wall.hue: must be <= 1, got 1.5"),
    ("food: {hue: 0.333", "food: {hue: -0.1", "x.yaml:4: classes.food.hue: must be >= 0, got -0.1"),
    # start pose
    (
        "{x: 2, y: 2,",
        "{x: 6, y: 7,",
        "x.yaml:8: curriculum[0].start: robot disc (radius 0.5) at (6, 7) is inside object 'b1'",
    ),
    (
        "{x: 2, y: 2,",
        "{x: 8.5, y: 7,",
        "x.yaml:8: curriculum[0].start: robot disc (radius 0.5) at (8.5, 7) is touching "
        "object 'b1'",
    ),
    (
        "{x: 2, y: 2,",
        "{x: 28.6, y: 20,",
        "x.yaml:8: curriculum[0].start: robot disc (radius 0.5) at (28.6, 20) is "
        "touching object 't1'",
    ),
    (
        "{x: 2, y: 2,",
        "{x: 0.3, y: 2,",
        "x.yaml:8: curriculum[0].start: robot disc (radius 0.5) at (0.3, 2) is not "
        "inside the arena "
        "(0, 0)-(40, 30) (the disc must fit, not touching the boundary)",
    ),
    (
        "{x: 2, y: 2,",
        "{x: 2, y: 45,",
        "x.yaml:8: curriculum[0].start: robot disc (radius 0.5) at (2, 45) is not inside the arena "
        "(0, 0)-(40, 30) (the disc must fit, not touching the boundary)",
    ),
    # non-positive and absurd values
    ("iterations: 100", "iterations: 0", "x.yaml:7: curriculum[0].iterations: must be >= 1, got 0"),
    (
        "iterations: 100",
        "iterations: 200000000",
        "x.yaml:7: curriculum[0].iterations: must be <= 100000000, got 200000000",
    ),
    (
        "iterations: 100",
        "iterations: 100\n    repeat: 0",
        "x.yaml:8: curriculum[0].repeat: must be >= 1, got 0",
    ),
    (
        "iterations: 100",
        "iterations: 100\n    repeat: 20000",
        "x.yaml:8: curriculum[0].repeat: must be <= 10000, got 20000",
    ),
    (
        "size: [40, 30]",
        "size: [0, 30]",
        "x.yaml:10: curriculum[0].world.size[0]: must be > 0, got 0",
    ),
    (
        "size: [40, 30]",
        "size: [2000000, 30]",
        "x.yaml:10: curriculum[0].world.size[0]: must be <= 1000000, got 2000000",
    ),
    (
        "name: t",
        "name: t\nrobot: {sensors: {range: 0}}",
        "x.yaml:2: robot.sensors.range: must be > 0, got 0",
    ),
    (
        "name: t",
        "name: t\nrobot: {sensors: {count: 0}}",
        "x.yaml:2: robot.sensors.count: must be >= 2, got 0",
    ),
    (
        "name: t",
        "name: t\nrobot: {sensors: {count: 2000}}",
        "x.yaml:2: robot.sensors.count: must be <= 1024, got 2000",
    ),
    (
        "name: t",
        "name: t\nrobot: {sensors: {fov: 0}}",
        "x.yaml:2: robot.sensors.fov: must be > 0, got 0",
    ),
    (
        "name: t",
        "name: t\nrobot: {sensors: {fov: 400}}",
        "x.yaml:2: robot.sensors.fov: must be <= 360, got 400",
    ),
    ("name: t", "name: t\nrobot: {max_turn: 0}", "x.yaml:2: robot.max_turn: must be > 0, got 0"),
    (
        "name: t",
        "name: t\nrobot: {max_turn: 181}",
        "x.yaml:2: robot.max_turn: must be <= 180, got 181",
    ),
    ("name: t", "name: t\nrobot: {speed: 0}", "x.yaml:2: robot.speed: must be > 0, got 0"),
    ("name: t", "name: t\nrobot: {radius: -1}", "x.yaml:2: robot.radius: must be > 0, got -1"),
    (
        "name: t",
        "name: t\nrobot: {speed: 0.6}",
        "x.yaml:2: robot.speed: must be <= robot radius 0.5 (got 0.6): the physics guarantees no "
        "tunnelling only for moves of up to one radius per iteration",
    ),
    ("name: t", "name: t\nseed: -1", "x.yaml:2: seed: must be >= 0, got -1"),
    (
        "{id: t1, class: food,",
        "{id: t1, class: '',",
        "x.yaml:14: curriculum[0].world.objects[1].class: must not be empty",
    ),
    ("name: t", "name: " + "n" * 65, "x.yaml:1: name: is too long: at most 64 characters"),
    # required keys, empty parts
    ("name: t\n", "", "x.yaml:1: name: required key missing"),
    (
        "name: t",
        "name: 'my run'",
        "x.yaml:1: name: 'my run' is not valid: use 1-64 letters, digits, '.', '_' or "
        "'-', starting "
        "with a letter or digit",
    ),
    (
        "    start: {x: 2, y: 2, heading: 90}\n",
        "",
        "x.yaml:6: curriculum[0].start: required key missing",
    ),
]


@pytest.mark.parametrize(("old", "new", "expected"), REJECTIONS, ids=lambda v: str(v)[:30])
def test_rejection(old: str, new: str, expected: str) -> None:
    found = problems(edit(old, new))
    assert expected in found, "\n".join(found)


def test_world_must_be_a_mapping() -> None:
    text = edit(
        "    world:\n      size: [40, 30]\n      walls: wall\n      objects:\n",
        "    world: 7\n    x:\n",
    )
    text = text.split("    x:\n")[0]
    assert one_problem(text) == "x.yaml:9: curriculum[0].world: expected a mapping, got 7"


def test_empty_curriculum_and_classes() -> None:
    text = "name: t\nclasses: {}\ncurriculum: []\n"
    assert problems(text) == [
        "x.yaml:2: classes: is empty: define at least one class",
        "x.yaml:3: curriculum: is empty: needs at least one stage",
    ]


def test_duplicate_stage_names() -> None:
    stage = BASE.split("curriculum:\n")[1]
    text = BASE + stage
    assert (
        one_problem(text)
        == "x.yaml:16: curriculum[1].name: duplicate stage name 's1' (also curriculum[0])"
    )


def test_all_problems_are_reported_in_line_order() -> None:
    text = edit("wall: {hue: 0.667", "wall: {hue: 2")
    text = edit("iterations: 100", "iterations: -5", text)
    text = edit("radius: 1.0}", "radius: 0}", text)
    assert problems(text) == [
        "x.yaml:3: classes.wall.hue: must be <= 1, got 2",
        "x.yaml:7: curriculum[0].iterations: must be >= 1, got -5",
        "x.yaml:14: curriculum[0].world.objects[1].circle.radius: must be > 0, got 0",
    ]


def test_problems_are_capped() -> None:
    objects = "".join(
        f"        - {{id: o{i}, class: wall, circle: {{center: [1000, 1], radius: 1}}}}\n"
        for i in range(80)
    )
    found = problems(BASE + objects)
    assert len(found) == 51 and found[-1] == "... and 30 more problem(s)"


def test_too_many_objects() -> None:
    # Built as data: 10001 objects of YAML take seconds to parse, the bound is what is tested.
    data = scenario_to_dict(parse(BASE))
    data["curriculum"][0]["world"]["objects"] += [
        {"id": f"o{i}", "class": "wall", "circle": {"center": [35, 5], "radius": 0.1}}
        for i in range(10_001)
    ]
    lines = {
        ("curriculum", 0, "world", "objects"): Where(
            "x.yaml", 12, ("curriculum", 0, "world", "objects")
        )
    }
    with pytest.raises(ScenarioError) as info:
        validate_data(data, lines, "x.yaml")
    assert info.value.problems == [
        "x.yaml:12: curriculum[0].world.objects: has 10004 items; at most 10000 allowed"
    ]


def test_too_many_vertices() -> None:
    # A circle of 10001 distinct vertices, inside the arena and clear of the start.
    pts = ", ".join(
        f"[{20 + 5 * math.cos(k / 1600):.6f}, {15 + 5 * math.sin(k / 1600):.6f}]"
        for k in range(10_001)
    )
    text = BASE + f"        - {{id: big, class: wall, polygon: [{pts}]}}\n"
    assert one_problem(text) == (
        "x.yaml:16: curriculum[0].world.objects[3].polygon: has 10001 vertices; at most "
        "10000 allowed"
    )


def test_object_ids_may_repeat_across_stages_but_not_within() -> None:
    stage = BASE.split("curriculum:\n")[1].replace("name: s1", "name: s2")
    assert len(parse(BASE + stage).curriculum) == 2


def test_timestamps_stay_strings_and_merge_keys_work() -> None:
    text = edit("name: s1", "name: 2024-01-01")
    text = edit(
        "        - {id: b1, class: wall, rect: {min: [5, 5], max: [8, 9]}}\n",
        "        - &blk {id: b1, class: wall, rect: {min: [5, 5], max: [8, 9]}}\n"
        "        - {<<: *blk, id: b2, class: wal}\n",
        text,
    )
    found = problems(text)
    assert found == [
        "x.yaml:16: curriculum[0].world.objects[3].class: unknown class 'wal' (did you mean "
        "'wall'?); defined: food, wall"
    ]
    s = parse(text.replace("class: wal}", "class: wall}"))
    assert s.curriculum[0].name == "2024-01-01"
    assert s.curriculum[0].world.objects[3].rect == s.curriculum[0].world.objects[2].rect


def test_direct_construction_runs_the_cross_field_checks() -> None:
    s = parse(BASE)
    data = s.curriculum[0].model_dump(by_alias=True)
    data["start"] = {"x": 6, "y": 7, "heading": 0}
    with pytest.raises(ValidationError, match="start: start \\(6, 7\\) is inside object 'b1'"):
        StageSpec.model_validate(data)
    obj = ObjectSpec(id="a", class_="wall", circle={"center": (1, 1), "radius": 1})
    assert obj.kind == "circle" and obj.distance_to(4, 5) == pytest.approx(4.0)
    with pytest.raises(ValidationError, match="unknown class 'wall'; defined: lava"):
        Scenario.model_validate(
            {
                **s.model_dump(by_alias=True),
                "classes": {"lava": {"hue": 0.1, "behaviour": "repulsive"}},
            }
        )


def test_cross_field_problems_are_reported_alongside_type_errors() -> None:
    stage = BASE.split("curriculum:\n")[1].replace("name: s1", "name: s2")
    stage = stage.replace("{x: 2, y: 2,", "{x: 6, y: 7,")
    text = edit("iterations: 100", "iterations: lots") + stage
    assert problems(text) == [
        "x.yaml:7: curriculum[0].iterations: expected an integer, got 'lots'",
        "x.yaml:18: curriculum[1].start: robot disc (radius 0.5) at (6, 7) is inside object 'b1'",
    ]


def test_boundary_walls_must_be_repulsive() -> None:
    assert one_problem(edit("walls: wall", "walls: food")) == (
        "x.yaml:11: curriculum[0].world.walls: class 'food' is attractive: the boundary walls must "
        "be of a repulsive class (an attractive boundary would be captured and vanish)"
    )
