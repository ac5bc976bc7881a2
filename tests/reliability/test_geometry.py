"""Geometry robustness: the robot's disc never overlaps an object and never tunnels through one,
at any speed up to its radius per iteration, in corners, along walls, against slivers, seams,
targets touching obstacles and gaps a hair narrower than the robot.

The property test drives random adversarial worlds (tests/helpers/worlds.py) with four
drivers (random turns, straight ahead, hugging the nearest object, full-lock zigzag) and checks,
with shapely as the oracle, that the whole swept path of every step keeps the disc clear of every
live object (not just its end point: that is what catches tunnelling), that the disc stays in the
arena, and that every reported contact is a real touch.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point

from colornav.conventions import CONTACT_TOL
from colornav.scenario import ClassSpec, RobotSpec, ScenarioError, StageSpec, parse_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS
from tests.helpers.reliability import record, size
from tests.helpers.worlds import random_scenario

STEPS = size(300, 2000)
WORLDS = size(60, 600)
SLACK = 1e-9  # the disc may come this close to overlapping (rounding of the stop point)
TOTAL = {"worlds": 0, "steps": 0, "contacts": 0, "blocked": 0}

CLASSES = {
    "wall": ClassSpec(hue=0.6, behaviour="repulsive"),
    "food": ClassSpec(hue=0.3, behaviour="attractive"),
}


def drive(world: World, rng: np.random.Generator, driver: str) -> float:
    """The next turn: random, straight, towards the nearest seen object, or full lock zigzag."""
    m = world.max_turn
    if driver == "random":
        return float(rng.uniform(-m, m))
    if driver == "straight":
        return 0.0
    if driver == "zigzag":
        return m if world.pose[2] >= 0 else -m
    obs = world.sense()  # hug: turn towards the closest thing in view, pressing into it
    i = int(np.argmin(obs.distance))
    return float(math.degrees(world.offsets[i])) if obs.distance[i] < 1.0 else m


def checked_step(world: World, turn: float) -> Any:
    """world.step(turn), then the shapely checks of the step's whole swept path."""
    r = world.radius
    x0, y0, _ = world.pose
    alive = world.alive
    live = [g for g, a in zip(world.objects.geoms, alive, strict=True) if a]
    step = world.step(turn)
    x1, y1, _ = world.pose
    path = Point(x0, y0) if (x0, y0) == (x1, y1) else LineString([(x0, y0), (x1, y1)])
    for g in live:
        assert g.distance(path) >= r - SLACK, "the disc overlapped or tunnelled through an object"
    w, h = world.size
    assert r - SLACK <= x1 <= w - r + SLACK and r - SLACK <= y1 <= h - r + SLACK
    assert step.moved <= world.speed + 1e-12
    if step.contact_obj >= 0:
        g = world.objects.geoms[step.contact_obj]
        assert g.distance(Point(x1, y1)) <= r + CONTACT_TOL, "a contact without a touch"
    return step


@settings(
    max_examples=WORLDS,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    seed=st.integers(0, 2**32 - 1),
    driver=st.sampled_from(["random", "straight", "hug", "zigzag"]),
    full_speed=st.booleans(),
)
def test_random_worlds_never_overlap_nor_tunnel(seed: int, driver: str, full_speed: bool) -> None:
    scenario = random_scenario(seed, STEPS)
    assume(scenario is not None)  # no valid start pose or brain (1 seed in 6-7): draw another
    if full_speed:  # exactly one radius per iteration: the largest speed the physics allows
        robot = scenario.robot.model_copy(update={"speed": scenario.robot.radius})
        scenario = scenario.model_copy(update={"robot": robot})
    world = World(scenario.curriculum[0], scenario.classes, scenario.robot)
    rng = np.random.default_rng(seed)
    for _ in range(STEPS):
        step = checked_step(world, drive(world, rng, driver))
        TOTAL["contacts"] += step.contact_obj >= 0
        TOTAL["blocked"] += step.moved < world.speed
    TOTAL["worlds"] += 1
    TOTAL["steps"] += STEPS


@pytest.fixture(scope="module", autouse=True)
def _figures() -> Iterator[None]:
    yield
    record("geometry", **TOTAL)


# --------------------------------------------------------------------------- the hard cases


def world_of(
    objects: list[dict[str, Any]],
    start: tuple[float, float, float],
    size_: tuple[float, float] = (10.0, 10.0),
    walls: str | None = "wall",
    radius: float = 0.5,
) -> World:
    stage = StageSpec.model_validate(
        {
            "name": "t",
            "iterations": 1,
            "start": {"x": start[0], "y": start[1], "heading": start[2]},
            "world": {"size": list(size_), "walls": walls, "objects": objects},
        }
    )
    robot = RobotSpec(radius=radius, speed=radius, max_turn=15.0)
    return World(stage, CLASSES, robot)


def rect(oid: str, x0: float, y0: float, x1: float, y1: float, cls: str = "wall") -> dict[str, Any]:
    return {"id": oid, "class": cls, "rect": {"min": [x0, y0], "max": [x1, y1]}}


@pytest.mark.parametrize("corner", [(0, 0), (10, 0), (10, 10), (0, 10)])
def test_squeezed_into_a_corner_at_full_speed(corner: tuple[float, float]) -> None:
    cx, cy = corner
    x, y = 5 + (cx - 5) * 0.6, 5 + (cy - 5) * 0.6
    heading = math.degrees(math.atan2(cy - y, cx - x))
    world = world_of([], (x, y, heading))
    for i in range(400):  # steer into the corner, wiggling between its two walls
        aim = math.degrees(math.atan2(cy - world.pose[1], cx - world.pose[0]))
        turn = (aim - world.pose[2] + 180.0) % 360.0 - 180.0 + (10.0 if i % 2 else -10.0)
        checked_step(world, turn)
    px, py, _ = world.pose
    assert math.hypot(px - cx, py - cy) < 2.0  # it really is in the corner
    assert min(px, 10 - px) >= 0.5 - SLACK and min(py, 10 - py) >= 0.5 - SLACK


@pytest.mark.parametrize("angle", [0.01, 0.5, 1.0, 5.0])
def test_grazing_a_wall_never_sinks_into_it(angle: float) -> None:
    world = world_of([rect("w", 0, 6, 10, 7)], (1.0, 5.0, angle))  # wall face at y = 6
    for _ in range(300):
        checked_step(world, 0.0)
    assert world.pose[1] <= 5.5 + SLACK


def test_a_target_touching_an_obstacle_is_captured_without_entering_the_obstacle() -> None:
    objects = [
        rect("w", 6, 2, 8, 8),
        {"id": "t", "class": "food", "circle": {"center": [5.5, 5.0], "radius": 0.5}},
    ]
    world = world_of(objects, (1.0, 5.0, 0.0))
    captured = False
    for _ in range(100):
        captured |= checked_step(world, 0.0).captured == 1
    assert captured and not world.alive[1] and world.alive[0]
    assert world.pose[0] <= 6 - 0.5 + SLACK  # stopped by the obstacle behind the target


@pytest.mark.parametrize("heading", [-60.0, -20.0, 0.0, 1e-9, 20.0, 60.0])
def test_two_touching_objects_leave_no_seam_to_slip_through(heading: float) -> None:
    objects = [rect("a", 6, 0, 7, 5), rect("b", 6, 5, 7, 10)]  # share the edge y = 5
    h = math.radians(heading)  # aimed at the seam's end on the objects' face (6, 5)
    world = world_of(objects, (6.0 - 3.0 * math.cos(h), 5.0 - 3.0 * math.sin(h), heading))
    for _ in range(100):
        checked_step(world, 0.0)
        assert world.pose[0] <= 5.5 + SLACK


@pytest.mark.parametrize("thickness", [1e-3, 1e-9, 1e-13])
@pytest.mark.parametrize("heading", [0.0, 30.0, -45.0, 89.0])
def test_a_sliver_wall_stops_the_robot_at_full_speed(thickness: float, heading: float) -> None:
    # A 1e-13 wide rectangle keeps only its two long edges (shorter ones are dropped), and
    # still blocks: the disc is stopped by them, not by the wall's area.
    world = world_of([rect("s", 5.0, 0.0, 5.0 + thickness, 10.0)], (2.0, 5.0, heading), walls=None)
    for _ in range(200):
        checked_step(world, 0.0)
        assert world.pose[0] <= 4.5 + SLACK


@pytest.mark.parametrize("offset", [0.0, 1e-12, 1e-9, 1e-7, 1e-6])
def test_a_start_pose_within_the_contact_tolerance_is_refused(offset: float) -> None:
    # The world counts a disc within CONTACT_TOL of a wall as touching it; so does the validator.
    tiny = (SCENARIOS / "tiny.yaml").read_text(encoding="utf-8")
    for start in (f"x: {0.5 + offset!r}, y: 2.5", f"x: 3, y: {4.5 - offset!r}"):
        text = tiny.replace("x: 2, y: 2.5", start)
        with pytest.raises(ScenarioError, match="start: robot disc"):
            parse_scenario(text, "t.yaml")
    near_object = tiny.replace("x: 2, y: 2.5", f"x: {16.3 - 0.5 - offset!r}, y: 2.5")
    with pytest.raises(ScenarioError, match="touching object 'target'"):
        parse_scenario(near_object, "t.yaml")


@pytest.mark.parametrize("offset", [2e-6, 1e-5, 1e-3])
def test_a_start_pose_just_past_the_tolerance_touches_on_its_first_step(offset: float) -> None:
    facing = world_of([], (0.5 + offset, 5.0, 180.0))
    assert facing.sense().contact.sum() == 0.0  # not touching at the start
    step = checked_step(facing, 0.0)
    assert step.contact_obj == 0 and step.collision and step.moved < offset
    away = world_of([], (0.5 + offset, 5.0, 0.0))
    assert checked_step(away, 0.0).moved == pytest.approx(0.5)


@pytest.mark.parametrize(("slack", "passes"), [(-1e-6, False), (1e-3, True)])
def test_a_gap_a_hair_narrower_than_the_robot_blocks_it(slack: float, passes: bool) -> None:
    gap = 1.0 * (1 + slack)  # the robot's diameter is 1
    objects = [rect("a", 5, 0, 6, 5 - gap / 2), rect("b", 5, 5 + gap / 2, 6, 10)]
    world = world_of(objects, (2.0, 5.0, 0.0))
    for _ in range(40):
        checked_step(world, 0.0)
    assert (world.pose[0] > 6.5) == passes
