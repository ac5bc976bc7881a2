"""colornav.world.arena: sensing against the shapely oracle, motion, contacts, captures, state."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point

from colornav.conventions import CONTACT_EPS, CONTACT_TOL, NO_HUE
from colornav.scenario import ClassSpec, ObjectSpec, RobotSpec, StageSpec
from colornav.world.arena import World, wrap_deg
from colornav.world.geometry import WALLS_ID, object_geometry

CLASSES = {
    "wall": ClassSpec(hue=0.667, behaviour="repulsive"),
    "rock": ClassSpec(hue=0.05, behaviour="repulsive"),
    "food": ClassSpec(hue=0.333, behaviour="attractive"),
}
ROBOT = RobotSpec()  # the paper's: radius 0.5, speed 0.35, 15 degrees, 67 rays over 180, range 10
SEEDS = st.integers(min_value=0, max_value=2**32 - 1)


def stage(
    objects: list[dict[str, Any]],
    size: tuple[float, float] = (20.0, 10.0),
    walls: str | None = "wall",
    start: tuple[float, float, float] = (5.0, 5.0, 0.0),
) -> StageSpec:
    return StageSpec.model_validate(
        {
            "name": "t",
            "iterations": 10,
            "start": {"x": start[0], "y": start[1], "heading": start[2]},
            "world": {"size": list(size), "walls": walls, "objects": objects},
        }
    )


def rect(oid: str, cls: str, x0: float, y0: float, x1: float, y1: float) -> dict[str, Any]:
    return {"id": oid, "class": cls, "rect": {"min": [x0, y0], "max": [x1, y1]}}


def robot(**kw: Any) -> RobotSpec:
    sensors = kw.pop("sensors", {})
    return RobotSpec.model_validate({**ROBOT.model_dump(), **kw, "sensors": sensors})


# -- random worlds -----------------------------------------------------------------------------
def random_objects(rng: np.random.Generator, size: tuple[float, float]) -> list[dict[str, Any]]:
    """Random star-shaped polygons, circles and rectangles (some very thin) inside the arena."""
    w, h = size
    out: list[dict[str, Any]] = []
    for k in range(int(rng.integers(1, 9))):
        cls = str(rng.choice(["wall", "rock", "food"]))
        kind = rng.choice(["polygon", "circle", "rect", "thin"])
        reach = float(rng.uniform(0.3, 3.0))
        cx, cy = rng.uniform(reach, w - reach), rng.uniform(reach, h - reach)
        if kind == "polygon":
            n = int(rng.integers(3, 10))
            while True:  # star-shaped around (cx, cy) with every gap < pi: a simple polygon
                ang = np.sort(rng.uniform(0, 2 * np.pi, n))
                gaps = np.diff(np.append(ang, ang[0] + 2 * np.pi))
                if gaps.max() < np.pi - 0.1 and gaps.min() > 1e-3:
                    break
            rad = reach * rng.uniform(0.3, 1.0, n)
            pts = np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)])
            out.append({"id": f"o{k}", "class": cls, "polygon": pts.tolist()})
        elif kind == "circle":
            out.append(
                {"id": f"o{k}", "class": cls, "circle": {"center": [cx, cy], "radius": reach}}
            )
        else:
            hw = reach if kind == "rect" else 0.005  # thin: 1 % of the radius wide
            hh = float(rng.uniform(0.3, reach))
            if rng.random() < 0.5:
                hw, hh = hh, hw
            out.append(rect(f"o{k}", cls, cx - hw, cy - hh, cx + hw, cy + hh))
    return out


def random_world(seed: int, rob: RobotSpec = ROBOT) -> World | None:
    """A random world with a start pose clear of every object, or None if none was found."""
    rng = np.random.default_rng(seed)
    size = (float(rng.uniform(8, 30)), float(rng.uniform(8, 30)))
    objects = random_objects(rng, size)
    walls = "wall" if rng.random() < 0.7 else None
    geoms = [object_geometry(ObjectSpec.model_validate(o)) for o in objects]
    r = rob.radius
    for _ in range(200):
        x, y = rng.uniform(r + 0.01, size[0] - r - 0.01), rng.uniform(r + 0.01, size[1] - r - 0.01)
        if all(g.distance(Point(x, y)) > r + 0.01 for g in geoms):
            heading = float(rng.uniform(-180, 180))
            return World(stage(objects, size, walls, (x, y, heading)), CLASSES, rob)
    return None


def clearance(world: World) -> float:
    """Shapely distance from the robot's centre to the nearest live object (0 inside one)."""
    x, y, _ = world.pose
    p = Point(x, y)
    return min(
        (g.distance(p) for g, a in zip(world.objects.geoms, world.alive, strict=True) if a),
        default=math.inf,
    )


# -- sensing -----------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(seed=SEEDS)
def test_sensing_agrees_with_the_shapely_oracle(seed: int) -> None:
    world = random_world(seed)
    assume(world is not None)
    assert world is not None
    rng = np.random.default_rng(seed + 1)
    for _ in range(4):
        fast, ref = world.sense(), world.reference_sense()
        assert np.allclose(fast.distance, ref.distance, rtol=0.0, atol=1e-9)
        assert np.array_equal(fast.hue, ref.hue)
        assert np.array_equal(fast.contact, ref.contact)
        for _ in range(int(rng.integers(1, 30))):
            world.step(float(rng.uniform(-15, 15)))


def test_distance_is_normalised_from_the_rim_and_nothing_seen_is_one_and_no_hue() -> None:
    # Wall face at x = 10, robot centre at x = 5: rim-to-wall 4.5, normalised 4.5 / 10.
    world = World(stage([rect("w", "rock", 10, 0, 11, 10)], walls=None), CLASSES, ROBOT)
    obs = world.sense()
    assert obs.distance[33] == pytest.approx(0.45, abs=1e-12)
    assert obs.hue[33] == 0.05
    # Straight right and left (sensors 0 and 66) see nothing: no walls, arena edge invisible.
    assert obs.distance[0] == 1.0 and obs.hue[0] == NO_HUE
    assert obs.distance[66] == 1.0 and obs.hue[66] == NO_HUE
    assert np.all((obs.distance >= 0) & (obs.distance <= 1))
    assert not obs.contact.any()
    # Out of range: the same wall 10.6 from the rim.
    far = World(stage([rect("w", "rock", 16.1, 0, 17, 10)], walls=None), CLASSES, ROBOT)
    assert far.sense().distance[33] == 1.0 and far.sense().hue[33] == NO_HUE
    # With walls the arena edge is seen in the walls' hue.
    walled = World(stage([], walls="wall"), CLASSES, ROBOT)
    assert walled.sense().distance[0] == pytest.approx((5.0 - 0.5) / 10.0)
    assert walled.sense().hue[0] == 0.667
    assert walled.objects.ids == (WALLS_ID,)


# -- motion ------------------------------------------------------------------------------------
def test_turns_are_clamped_and_headings_wrapped() -> None:
    world = World(stage([], start=(10.0, 5.0, 175.0)), CLASSES, ROBOT)
    world.step(100.0)
    assert world.pose[2] == pytest.approx(-170.0)
    world.step(-3.0)
    assert world.pose[2] == pytest.approx(-173.0)
    assert wrap_deg(-180.0) == 180.0 and wrap_deg(540.0) == 180.0 and wrap_deg(-181.0) == 179.0
    with pytest.raises(ValueError, match="finite"):
        world.step(math.nan)


def test_straight_corridor_first_contact_after_the_computed_number_of_steps() -> None:
    # Centre 5.0 from the wall face, radius 0.5: 4.5 to travel at 0.35 per step. 12 steps cover
    # 4.2 freely; the 13th would reach 4.55 and is cut to 0.3: first contact at step 13.
    world = World(stage([rect("w", "wall", 10, 0, 11, 10)], start=(5.0, 5.0, 0.0)), CLASSES, ROBOT)
    results = [world.step(0.0) for _ in range(20)]
    first = next(i for i, r in enumerate(results, start=1) if r.contact_obj >= 0)
    assert first == 13
    assert all(r.moved == pytest.approx(0.35) for r in results[:12])
    assert results[12].moved == pytest.approx(0.3, abs=1e-8)
    assert 9.5 - 1e-6 < world.pose[0] < 9.5
    assert results[12].collision and results[12].behaviour == -1
    assert results[12].contact_sensor == 33  # straight ahead
    # Pushing on: still touching (behaviour every step), but no new collision, no motion.
    assert all(r.contact_obj == 0 and r.behaviour == -1 and not r.collision for r in results[13:])
    assert all(r.moved == 0.0 for r in results[13:])
    assert world.sense().contact.tolist() == [1.0 if i == 33 else 0.0 for i in range(67)]


def test_contact_sensor_is_the_one_closest_to_the_contact_point() -> None:
    # Heading 30 degrees into a wall at x = 10: the contact point is straight +x, 30 degrees to the
    # right of the heading: sensor round((90 - 30) / (180 / 66)) = 22.
    world = World(stage([rect("w", "wall", 10, 0, 11, 10)], start=(8.0, 3.0, 30.0)), CLASSES, ROBOT)
    r = next(r for r in (world.step(0.0) for _ in range(30)) if r.contact_obj >= 0)
    assert r.contact_sensor == 22
    # Turning right while pushing into the wall keeps the contact point at +x; relative to the
    # heading it moves left: sensor index = round((90 - heading) / (180 / 66)) (no ties here).
    headings = [20.0, 5.0, -10.0, -25.0, -40.0, -55.0, -70.0, -85.0]
    turns = [-10.0] + [-15.0] * 7
    for heading, turn in zip(headings, turns, strict=True):
        r = world.step(turn)
        assert world.pose[2] == pytest.approx(heading)
        assert r.contact_obj == 0 and r.moved < 1e-8 and not r.collision
        assert r.contact_sensor == round((90.0 - heading) / (180.0 / 66))


def test_collision_once_per_contact_episode() -> None:
    rob = robot(max_turn=180.0)
    world = World(stage([rect("w", "wall", 10, 0, 11, 10)], start=(8.0, 5.0, 0.0)), CLASSES, rob)
    collisions = 0
    for _ in range(3):  # three episodes: drive in, push for a while, back off
        for _ in range(15):
            collisions += world.step(0.0).collision
        world.step(180.0)
        for _ in range(5):
            world.step(0.0)
        world.step(180.0)
    assert collisions == 3


def test_closest_of_several_touched_objects_wins_ties_to_the_lowest_index() -> None:
    # A corridor just wider than the robot: both walls are within touching tolerance.
    gap = 0.5 + CONTACT_TOL / 4
    objs = [rect("a", "wall", 0, 0, 20, 5 - gap), rect("b", "rock", 0, 5 + gap, 20, 10)]
    world = World(stage(objs, start=(5.0, 5.0, 0.0)), CLASSES, ROBOT)
    assert world.touching.tolist() == [True, True, False]  # at the start already
    r = world.step(0.0)
    assert r.contact_obj == 0  # equally close: lowest index
    assert not r.collision  # touching since the start: not a new episode
    objs[1] = rect("b", "rock", 0, 5 + gap / 2 + 0.25, 20, 10)  # now b is closer
    objs[0] = rect("a", "wall", 0, 0, 20, 5 - gap - CONTACT_TOL / 8)
    world = World(stage(objs, start=(5.0, 5.0 + (gap / 2 - 0.25) / 2, 0.0)), CLASSES, ROBOT)
    dists = [g.distance(Point(*world.pose[:2])) for g in world.objects.geoms[:2]]
    assert dists[1] < dists[0] <= 0.5 + CONTACT_TOL
    assert world.step(0.0).contact_obj == 1


def test_capture_removes_the_target_and_reset_restores_it() -> None:
    objs = [{"id": "t", "class": "food", "circle": {"center": [10.0, 5.0], "radius": 1.0}}]
    world = World(stage(objs, start=(5.0, 5.0, 0.0)), CLASSES, ROBOT)
    seen = world.sense()
    assert seen.hue[33] == 0.333
    results = [world.step(0.0) for _ in range(15)]
    caps = [r for r in results if r.captured >= 0]
    assert len(caps) == 1 and caps[0].captured == 0 and caps[0].behaviour == 1
    assert caps[0].contact_obj == 0 and not caps[0].collision
    i = results.index(caps[0])
    assert world.alive.tolist() == [False, True]
    # Once captured it is invisible and intangible: the robot drives on through its place.
    assert all(r.contact_obj == -1 and r.moved == pytest.approx(0.35) for r in results[i + 1 :])
    assert world.sense().hue[33] == 0.667  # the far wall now
    world.reset()
    assert world.alive.all() and world.sense().hue[33] == 0.333
    assert world.pose.tolist() == [5.0, 5.0, 0.0]


def test_sense_reports_the_capturing_contact_once() -> None:
    objs = [{"id": "t", "class": "food", "circle": {"center": [7.0, 5.0], "radius": 1.0}}]
    world = World(stage(objs, start=(5.0, 5.0, 0.0)), CLASSES, ROBOT)
    r = world.step(0.0)
    while r.captured < 0:
        r = world.step(0.0)
    assert world.sense().contact[r.contact_sensor] == 1.0 and r.contact_sensor == 33
    world.step(0.0)
    assert not world.sense().contact.any()


def test_without_walls_the_arena_edge_blocks_invisibly() -> None:
    world = World(stage([], walls=None, start=(18.0, 5.0, 0.0)), CLASSES, ROBOT)
    results = [world.step(0.0) for _ in range(10)]
    assert all(r.contact_obj == -1 and r.behaviour == 0 for r in results)
    assert 19.5 - 1e-6 < world.pose[0] <= 19.5
    assert results[-1].moved == 0.0
    assert np.all(world.sense().hue == NO_HUE)


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, speed_frac=st.floats(0.1, 1.0), turn_scale=st.floats(0.0, 1.0))
def test_the_disc_never_overlaps_an_object_nor_leaves_the_arena(
    seed: int, speed_frac: float, turn_scale: float
) -> None:
    rob = robot(speed=ROBOT.radius * speed_frac)
    world = random_world(seed, rob)
    assume(world is not None)
    assert world is not None
    rng = np.random.default_rng(seed + 2)
    w, h = world.size
    contacts = 0
    for _ in range(150):
        r = world.step(float(rng.uniform(-15, 15) * turn_scale))
        contacts += r.contact_obj >= 0
        x, y, _ = world.pose
        assert clearance(world) >= rob.radius - 1e-9
        assert rob.radius - 1e-9 <= x <= w - rob.radius + 1e-9
        assert rob.radius - 1e-9 <= y <= h - rob.radius + 1e-9
        if r.contact_obj >= 0:  # a reported contact is a real touch
            g = world.objects.geoms[r.contact_obj]
            assert g.distance(Point(x, y)) <= rob.radius + CONTACT_TOL
        if r.moved < rob.speed - CONTACT_EPS and r.contact_obj < 0:
            assert world.stage.world.walls is None  # only the invisible barrier stops silently


def test_blocked_moves_stop_just_short_of_touching() -> None:
    # Diagonal approach to a vertex: the endpoint-circle branch of the swept-disc test.
    world = World(stage([rect("w", "wall", 10, 6, 12, 8)], start=(5.0, 1.0, 45.0)), CLASSES, ROBOT)
    r = next(r for r in (world.step(0.0) for _ in range(40)) if r.contact_obj >= 0)
    d = shapely.distance(world.objects.geoms[0], Point(*world.pose[:2]))
    assert 0.5 <= d <= 0.5 + CONTACT_TOL
    assert r.collision


# -- state -------------------------------------------------------------------------------------
def test_state_round_trip_resumes_bit_exactly() -> None:
    world = random_world(7)
    assert world is not None
    rng = np.random.default_rng(3)
    turns = rng.uniform(-15, 15, 400)
    for t in turns[:200]:
        world.step(float(t))
    saved = world.get_state()
    assert set(saved) == {"pose", "alive", "touching", "contact_sensor"}
    first = [(world.step(float(t)), world.pose.tobytes()) for t in turns[200:]]
    end_obs = world.sense()
    world.reset()
    world.set_state({k: v.copy() for k, v in saved.items()})
    again = [(world.step(float(t)), world.pose.tobytes()) for t in turns[200:]]
    assert first == again
    assert np.array_equal(world.sense().distance, end_obs.distance)


def test_set_state_rejects_a_state_of_another_world() -> None:
    world = World(stage([rect("w", "wall", 10, 0, 11, 10)]), CLASSES, ROBOT)
    state = world.get_state()
    with pytest.raises(ValueError, match="alive has shape"):
        world.set_state({**state, "alive": np.ones(5, dtype=bool)})
    with pytest.raises(ValueError, match="missing touching"):
        world.set_state({k: v for k, v in state.items() if k != "touching"})
    with pytest.raises(ValueError, match="contact_sensor 99"):
        world.set_state({**state, "contact_sensor": np.array([99])})
