"""The scenario schema: pydantic models of the YAML language and the checks that span fields.

Field-local rules (types, bounds, shapes) live on the models. Rules that relate fields (objects
inside the arena, classes defined, start pose clear of objects, speed <= radius, unique ids and
names) are plain functions returning `(path, message)` pairs, so the loader can give every problem
its own line. The models' after-validators call the same functions, so a `Scenario` built directly
in Python is checked too; the loader switches that off with the validation context
`{"defer_checks": True}` and runs the functions itself.

Every bound below is documented in docs/scenarios.md; keep the two in step.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
    ValidationInfo,
    field_validator,
    model_validator,
)
from shapely.geometry import MultiPoint, Point, Polygon
from shapely.validation import explain_validity

from colornav.brain.params import BrainParams
from colornav.conventions import CONTACT_TOL

MAX_SENSORS = 1024
MAX_ITERATIONS = 100_000_000
MAX_REPEAT = 10_000
MAX_STAGES = 1_000
MAX_OBJECTS = 10_000
MAX_VERTICES = 10_000
MAX_SIDE = 1e6  # arena side, and the bound on every length
MAX_SEED = 2**64 - 1
MAX_BRAIN_WEIGHTS = 1_000_000  # columns x neurons x window: each of PI and CI holds that many

Path = tuple[str | int, ...]
Problem = tuple[Path, str]

# Finite numbers only (YAML's .nan/.inf are refused); strict: no "1" strings, no booleans.
Num = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Length = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_SIDE)]
Int = Annotated[int, Field(strict=True)]
Point2 = Annotated[tuple[Num, Num], Field(strict=False)]  # a YAML list [x, y]
Name = Annotated[
    str,
    StringConstraints(strict=True, pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]*$", max_length=64),
]
NAME_RULE = "1-64 letters, digits, '.', '_' or '-', starting with a letter or digit"


_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


class ScenarioError(Exception):
    """Invalid scenario; `problems` holds one line per problem (`FILE:LINE: field.path: msg`)."""

    def __init__(self, problems: list[str]) -> None:
        # One problem, one line: control characters from user text (a quoted "a\nb" key) are
        # shown escaped.
        self.problems = [_CONTROL.sub(lambda m: repr(m.group())[1:-1], p) for p in problems]
        super().__init__("\n".join(self.problems))

    def __str__(self) -> str:
        return "\n".join(self.problems)


class UnknownStageError(ScenarioError, KeyError):
    """`Scenario.stage(name)` with a name that is not in the curriculum."""


def suggest(word: str, choices: list[str] | tuple[str, ...] | set[str]) -> str:
    """` (did you mean 'x'?)` for the closest of `choices`, or ``."""
    close = difflib.get_close_matches(word, sorted(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def fmt_path(path: Path) -> str:
    """('curriculum', 0, 'world') -> 'curriculum[0].world'."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _g(x: float) -> str:
    return f"{x:g}"


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_by_name=True)


def _checks_deferred(info: ValidationInfo) -> bool:
    return isinstance(info.context, dict) and bool(info.context.get("defer_checks"))


def _raise_problems(problems: list[Problem]) -> None:
    if problems:
        raise ValueError("; ".join(f"{fmt_path(p) or 'scenario'}: {m}" for p, m in problems))


class SensorSpec(_Spec):
    """The ray fan: `count` rays spread over `fov` degrees centred on the heading."""

    count: Int = Field(67, ge=2, le=MAX_SENSORS, description="sensor positions (rays)")
    fov: Num = Field(180.0, gt=0, le=360, description="field of view, degrees")
    range: Length = Field(10.0, description="how far a ray sees, distance units")


class RobotSpec(_Spec):
    """The disc robot: constant speed, bounded turn per iteration."""

    radius: Length = Field(0.5, description="disc radius")
    speed: Length = Field(0.35, description="distance per iteration (<= radius)")
    max_turn: Num = Field(15.0, gt=0, le=180, description="largest heading change, degrees")
    sensors: SensorSpec = Field(default_factory=SensorSpec)

    @model_validator(mode="after")
    def _check(self, info: ValidationInfo) -> RobotSpec:
        if not _checks_deferred(info):
            _raise_problems(robot_problems(self))
        return self


class ClassSpec(_Spec):
    """What an object is: the brain sees only its hue; the behaviour drives the innate signal."""

    hue: Num = Field(ge=0, le=1, description="HSV hue / 360, in [0, 1]")
    behaviour: Literal["attractive", "repulsive"]

    @property
    def code(self) -> int:
        """The innate signal of a contact: +1 attractive, -1 repulsive."""
        return 1 if self.behaviour == "attractive" else -1


class CircleSpec(_Spec):
    center: Point2
    radius: Length


class RectSpec(_Spec):
    min: Point2
    max: Point2

    @model_validator(mode="after")
    def _ordered(self) -> RectSpec:
        if not (self.min[0] < self.max[0] and self.min[1] < self.max[1]):
            raise ValueError(
                f"min ({_g(self.min[0])}, {_g(self.min[1])}) must be below and left of max "
                f"({_g(self.max[0])}, {_g(self.max[1])}): min < max in both x and y"
            )
        return self


class ObjectSpec(_Spec):
    """One object of the world: exactly one of `polygon`, `circle`, `rect`."""

    id: Name
    class_: str = Field(alias="class", min_length=1, description="a key of `classes`")
    polygon: list[Point2] | None = None
    circle: CircleSpec | None = None
    rect: RectSpec | None = None

    @model_validator(mode="before")
    @classmethod
    def _yaml_key(cls, data: Any, info: ValidationInfo) -> Any:
        # `class_` is the Python name; in a file the key is `class`.
        from_file = isinstance(info.context, dict) and info.context.get("from_file")
        if isinstance(data, dict) and "class_" in data and from_file:
            raise ValueError("unknown key 'class_' (did you mean 'class'?)")
        return data

    @field_validator("polygon")
    @classmethod
    def _simple_polygon(cls, pts: list[tuple[float, float]] | None) -> Any:
        if pts is None:
            return pts
        if len(pts) < 3:
            raise ValueError(f"needs at least 3 vertices (got {len(pts)})")
        if len(pts) > MAX_VERTICES:
            raise ValueError(f"has {len(pts)} vertices; at most {MAX_VERTICES} allowed")
        if MultiPoint(pts).convex_hull.area <= 0.0:
            raise ValueError("has zero area (its vertices are collinear or repeated)")
        poly = Polygon(pts)
        if not poly.is_valid:
            raise ValueError(f"is not a simple polygon: {_explain(poly)}")
        return pts

    @model_validator(mode="after")
    def _one_shape(self) -> ObjectSpec:
        given = [k for k in ("polygon", "circle", "rect") if getattr(self, k) is not None]
        if len(given) != 1:
            got = ", ".join(given) if given else "none"
            raise ValueError(f"needs exactly one of polygon, circle, rect (got {got})")
        return self

    @property
    def kind(self) -> Literal["polygon", "circle", "rect"]:
        if self.polygon is not None:
            return "polygon"
        return "circle" if self.circle is not None else "rect"

    def bounds(self) -> tuple[float, float, float, float]:
        """(min_x, min_y, max_x, max_y) of the exact shape (circles are not polygonised)."""
        if self.circle is not None:
            (cx, cy), r = self.circle.center, self.circle.radius
            return (cx - r, cy - r, cx + r, cy + r)
        if self.rect is not None:
            return (*self.rect.min, *self.rect.max)
        assert self.polygon is not None
        xs = [p[0] for p in self.polygon]
        ys = [p[1] for p in self.polygon]
        return (min(xs), min(ys), max(xs), max(ys))

    def distance_to(self, x: float, y: float) -> float:
        """Euclidean distance from (x, y) to the shape (0 inside it); exact for circles too."""
        if self.circle is not None:
            (cx, cy), r = self.circle.center, self.circle.radius
            return max(0.0, math.hypot(x - cx, y - cy) - r)
        if self.rect is not None:
            (x0, y0), (x1, y1) = self.rect.min, self.rect.max
            return math.hypot(max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1))
        assert self.polygon is not None
        return float(Polygon(self.polygon).distance(Point(x, y)))


def _explain(poly: Polygon) -> str:
    why: str = explain_validity(poly)  # e.g. "Self-intersection[5 5]"
    if "[" in why:
        what, where = why.split("[", 1)
        coords = where.rstrip("]").split()
        if len(coords) == 2:
            return f"{what.lower()} at ({_g(float(coords[0]))}, {_g(float(coords[1]))})"
    return why.lower()


class StartSpec(_Spec):
    """Start pose of every pass through a stage."""

    x: Num
    y: Num
    heading: Num = Field(0.0, ge=-3600, le=3600, description="degrees, 0 = +x, CCW positive")


class WorldSpec(_Spec):
    """The arena (0,0)-(w,h), its optional boundary walls and its objects."""

    size: Annotated[tuple[Length, Length], Field(strict=False)]
    walls: str | None = Field(None, min_length=1, description="class of the four boundary walls")
    objects: list[ObjectSpec] = Field(default_factory=list, max_length=MAX_OBJECTS)


class StageSpec(_Spec):
    """One stage of the curriculum: `repeat` passes of `iterations` steps each."""

    name: Name
    iterations: Int = Field(ge=1, le=MAX_ITERATIONS, description="iterations per pass")
    repeat: Int = Field(1, ge=1, le=MAX_REPEAT, description="passes through this stage")
    start: StartSpec
    world: WorldSpec

    @model_validator(mode="after")
    def _check(self, info: ValidationInfo) -> StageSpec:
        if not _checks_deferred(info):
            _raise_problems(stage_problems(self))
        return self


class Scenario(_Spec):
    """A whole experiment: robot, object classes, brain parameters and the curriculum."""

    name: Name
    description: str = Field("", max_length=10_000)
    seed: Int | None = Field(None, ge=0, le=MAX_SEED, description="default seed (--seed wins)")
    robot: RobotSpec = Field(default_factory=RobotSpec)
    classes: dict[Name, ClassSpec] = Field(min_length=1)
    brain: BrainParams = Field(default_factory=BrainParams)
    curriculum: list[StageSpec] = Field(min_length=1, max_length=MAX_STAGES)

    @model_validator(mode="after")
    def _check(self, info: ValidationInfo) -> Scenario:
        if not _checks_deferred(info):
            _raise_problems(scenario_problems(self))
        return self

    def stage(self, name: str) -> StageSpec:
        """The stage called `name`; `UnknownStageError` (a ScenarioError) lists the valid ones."""
        for st in self.curriculum:
            if st.name == name:
                return st
        names = [st.name for st in self.curriculum]
        raise UnknownStageError(
            [f"{self.name}: no stage '{name}'{suggest(name, names)}; stages: {', '.join(names)}"]
        )

    @property
    def total_iterations(self) -> int:
        return sum(st.iterations * st.repeat for st in self.curriculum)


def robot_problems(robot: RobotSpec) -> list[Problem]:
    if robot.speed > robot.radius:
        return [
            (
                ("speed",),
                f"must be <= robot radius {_g(robot.radius)} (got {_g(robot.speed)}): the physics "
                "guarantees no tunnelling only for moves of up to one radius per iteration",
            )
        ]
    return []


def stage_problems(
    stage: StageSpec,
    radius: float | None = None,
    classes: Mapping[str, ClassSpec] | None = None,
) -> list[Problem]:
    """Problems of one stage, paths relative to the stage.

    Without `radius` the start is checked as a point; without `classes` class names are not.
    """
    out: list[Problem] = []
    w, h = stage.world.size
    known = sorted(classes) if classes is not None else []

    def unknown_class(name: str) -> str:
        # a problem line stays one readable line: a huge name (a fuzzed scalar) is cut
        shown = name if len(name) <= 40 else name[:37] + "..."
        return f"unknown class '{shown}'{suggest(name, known)}; defined: {', '.join(known)}"

    walls = stage.world.walls
    if classes is not None and walls is not None and walls not in classes:
        out.append((("world", "walls"), unknown_class(walls)))
    elif classes is not None and walls is not None and classes[walls].behaviour != "repulsive":
        out.append(
            (
                ("world", "walls"),
                f"class '{walls}' is {classes[walls].behaviour}: the boundary walls must be of a "
                "repulsive class (an attractive boundary would be captured and vanish)",
            )
        )
    first_seen: dict[str, int] = {}
    for j, obj in enumerate(stage.world.objects):
        here: Path = ("world", "objects", j)
        if obj.id in first_seen:
            out.append(
                (here + ("id",), f"duplicate id '{obj.id}' (also objects[{first_seen[obj.id]}])")
            )
        else:
            first_seen[obj.id] = j
        if classes is not None and obj.class_ not in classes:
            out.append((here + ("class",), unknown_class(obj.class_)))
        x0, y0, x1, y1 = obj.bounds()
        if x0 < 0 or y0 < 0 or x1 > w or y1 > h:
            out.append(
                (
                    here + (obj.kind,),
                    f"object is not inside the arena (0, 0)-({_g(w)}, {_g(h)}): its bounds are "
                    f"({_g(x0)}, {_g(y0)})-({_g(x1)}, {_g(y1)})",
                )
            )
    out.extend(_start_problems(stage, radius))
    return out


def _start_problems(stage: StageSpec, radius: float | None) -> list[Problem]:
    w, h = stage.world.size
    x, y = stage.start.x, stage.start.y
    r = radius if radius is not None else 0.0
    # The world counts a disc within CONTACT_TOL of an object (or of the walls) as touching it.
    reach = r + CONTACT_TOL if radius is not None else 0.0
    where = f"({_g(x)}, {_g(y)})"
    if not (reach < x < w - reach and reach < y < h - reach):
        what = f"robot disc (radius {_g(r)}) at {where}" if radius is not None else where
        return [
            (
                ("start",),
                f"{what} is not inside the arena (0, 0)-({_g(w)}, {_g(h)})"
                + (" (the disc must fit, not touching the boundary)" if radius is not None else ""),
            )
        ]
    out: list[Problem] = []
    for obj in stage.world.objects:
        d = obj.distance_to(x, y)
        if d <= reach:
            verb = "inside" if d == 0.0 else "touching"
            subject = f"robot disc (radius {_g(r)}) at {where}" if radius else f"start {where}"
            out.append((("start",), f"{subject} is {verb} object '{obj.id}'"))
    return out


def scenario_problems(s: Scenario) -> list[Problem]:
    """Every cross-field problem of a scenario, absolute paths."""
    out: list[Problem] = [(("robot",) + p, m) for p, m in robot_problems(s.robot)]
    out += brain_problems(s.brain, s.robot.sensors.count)
    return out + curriculum_problems(list(enumerate(s.curriculum)), s.robot.radius, s.classes)


def brain_problems(brain: BrainParams, sensor_count: int) -> list[Problem]:
    """A brain the robot can build: windows within the sensors, a bounded number of weights
    (without the bound, `columns: 1000, neurons: 1000, window: 1000` validates and then asks
    for 8 GB per prototype array)."""
    out: list[Problem] = []
    if brain.window > sensor_count:
        out.append(
            (
                ("brain", "window"),
                f"must be <= robot.sensors.count {sensor_count} (got {brain.window}): every "
                "column sees `window` distinct sensors",
            )
        )
    size = brain.columns * brain.neurons * brain.window
    if size > MAX_BRAIN_WEIGHTS:
        out.append(
            (
                ("brain",),
                f"columns x neurons x window = {size:,} weights per prototype array; at most "
                f"{MAX_BRAIN_WEIGHTS:,} allowed",
            )
        )
    return out


def curriculum_problems(
    stages: list[tuple[int, StageSpec]],
    radius: float | None,
    classes: Mapping[str, ClassSpec] | None,
) -> list[Problem]:
    """Cross-field problems of the given (index, stage) pairs, absolute paths. Takes a subset so
    that the loader can check the stages that did validate when others did not."""
    out: list[Problem] = []
    names: dict[str, int] = {}
    for i, st in stages:
        if st.name in names:
            out.append(
                (
                    ("curriculum", i, "name"),
                    f"duplicate stage name '{st.name}' (also curriculum[{names[st.name]}])",
                )
            )
        else:
            names[st.name] = i
        out.extend((("curriculum", i) + p, m) for p, m in stage_problems(st, radius, classes))
    return out
