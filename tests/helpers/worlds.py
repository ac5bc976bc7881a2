"""Random, adversarial scenarios for the reliability property tests (numerics and geometry).

`random_scenario(seed)` draws a whole valid scenario: robot (radius, speed up to the radius, turn,
sensor fan), classes with random hues, brain parameters anywhere in their documented ranges, and
one stage whose world mixes ordinary shapes with the hard cases: slivers a thousandth of the
radius thin, objects touching each other and the arena edge, targets touching obstacles, concave
pockets, corners, gaps a hair narrower or wider than the robot, and a start pose right at the
contact tolerance of a wall or an object. Whatever the scenario validator refuses is redrawn.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import ValidationError
from shapely.geometry import Point

from colornav.brain import BrainParams
from colornav.scenario import ObjectSpec, Scenario
from colornav.world.geometry import object_geometry

CHOICES: dict[str, list[Any]] = {
    "directions": ["even", "paper"],
    "ci_silent": ["never", "window_empty", "centre_empty"],
    "ci_reasoning": ["argmin", "accepted"],
    "ci_acceptance_distance": ["before", "after"],
    "ci_empty": ["skip", "argmin"],
    "pi_learning": ["contact", "hue"],
    "colour_learning": ["contact", "hue"],
    "repel_credit": ["all_active", "contact", "learning"],
    "attract_credit": ["all_active", "contact", "learning"],
    "teacher": ["onehot", "bump"],
    "attract_target": ["contact", "column"],
    "repel_target": ["reflex", "away_from_contact", "away_from_column"],
    "actuator_inputs": ["after_learning", "reasoning"],
    "preset": ["default", "literal"],
}


def random_brain(rng: np.random.Generator, sensors: int) -> dict[str, Any]:
    """A brain block with every number anywhere in its documented range (extremes included)."""

    def pick(lo: float, hi: float, edge: float = 0.15) -> float:
        r = rng.random()
        if r < edge:
            return lo
        if r < 2 * edge:
            return hi
        return float(rng.uniform(lo, hi))

    e_max = pick(1.0, 3.0)
    block: dict[str, Any] = {
        "columns": int(rng.integers(1, 31)),
        "neurons": int(rng.integers(1, 16)),
        "window": int(rng.integers(1, min(sensors, 8) + 1)),
        "actuators": int(rng.integers(1, 16)),
        "eta": pick(1e-3, 1.0),
        "gain": pick(0.0, 10.0),
        "loss": pick(0.0, 1.0),
        "e_max": e_max,
        "e0": pick(0.0, e_max),
        "u0": pick(0.0, 1.0),
        "m0": pick(1e-6, 1e6),
        "alpha": pick(1e-3, 100.0),
        "phi_ar": pick(0.0, 10.0),
        "phi_rr": pick(0.0, 10.0),
        "assoc_init_max": pick(0.0, 0.999),
        "actuator_init_max": pick(0.0, 0.999),
        "tanh_slope": pick(1e-3, 100.0),
        "no_hue_value": pick(-10.0, 10.0),
        "pi_map_rate": pick(0.0, 1.0),
        "hue_match_tol": pick(0.0, 1.0),
        "bump_width": pick(1e-3, 180.0),
        "reflex_turn": pick(1e-3, 1.0),
        "reflex_hold": int(rng.integers(0, 50)),
    }
    for key, options in CHOICES.items():
        if rng.random() < 0.5:
            block[key] = options[int(rng.integers(len(options)))]
    return block


def _rect(oid: str, cls: str, x0: float, y0: float, x1: float, y1: float) -> dict[str, Any]:
    return {"id": oid, "class": cls, "rect": {"min": [x0, y0], "max": [x1, y1]}}


def _objects(rng: np.random.Generator, w: float, h: float, r: float) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    cls = ["wall", "rock", "food"]
    for k in range(int(rng.integers(0, 11))):
        c = cls[int(rng.integers(3))]
        kind = int(rng.integers(9))
        x, y = float(rng.uniform(0.5, w - 0.5)), float(rng.uniform(0.5, h - 0.5))
        s = float(rng.uniform(0.2, 3.0))
        oid = f"o{k}"
        if kind == 0:  # a sliver, 1/1000 of the radius thin, any orientation of its long side
            t = r * 1e-3
            if rng.random() < 0.5:
                out.append(_rect(oid, c, x, max(y - s, 0), x + t, min(y + s, h)))
            else:
                out.append(_rect(oid, c, max(x - s, 0), y, min(x + s, w), y + t))
        elif kind == 1:  # two objects sharing an edge (a seam of zero width)
            out.append(_rect(oid, c, x - s, y - s / 2, x, y + s / 2))
            out.append(_rect(oid + "b", "rock", x, y - s / 2, x + s, y + s / 2))
        elif kind == 2:  # touching the arena edge (and so the walls)
            side = int(rng.integers(4))
            boxes = [(0, y - s, s, y + s), (w - s, y - s, w, y + s)]
            boxes += [(x - s, 0, x + s, s), (x - s, h - s, x + s, h)]
            out.append(_rect(oid, c, *boxes[side]))
        elif kind == 3:  # a target touching an obstacle
            out.append(_rect(oid, "wall", x - s, y - s, x, y + s))
            out.append(
                {
                    "id": oid + "t",
                    "class": "food",
                    "circle": {"center": [x + s / 2, y], "radius": s / 2},
                }
            )
        elif kind == 4:  # a concave pocket (a U) the robot can drive into
            d = r * float(rng.uniform(2.0, 4.0))
            pts = [[x, y], [x + d + 2 * s, y], [x + d + 2 * s, y + 3 * s], [x + d + s, y + 3 * s]]
            pts += [[x + d + s, y + s], [x + s, y + s], [x + s, y + 3 * s], [x, y + 3 * s]]
            out.append({"id": oid, "class": c, "polygon": pts})
        elif kind == 5:  # a gap a hair narrower or wider than the robot's diameter
            gap = 2 * r * (1 + float(rng.choice([-1e-6, 1e-6, 1e-3])))
            out.append(_rect(oid, c, x - s, y - s, x, y + s))
            out.append(_rect(oid + "g", c, x + gap, y - s, x + gap + s, y + s))
        elif kind == 6:  # a star polygon
            n = int(rng.integers(3, 12))
            ang = np.sort(rng.uniform(0, 2 * np.pi, n))
            if np.diff(np.append(ang, ang[0] + 2 * np.pi)).max() >= np.pi - 0.05:
                ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
            rad = s * rng.uniform(0.2, 1.0, n)
            pts = np.column_stack([x + rad * np.cos(ang), y + rad * np.sin(ang)]).tolist()
            out.append({"id": oid, "class": c, "polygon": pts})
        elif kind == 7:  # a circle
            out.append({"id": oid, "class": c, "circle": {"center": [x, y], "radius": s / 2}})
        else:  # a thin triangle (a needle)
            a = float(rng.uniform(0, 2 * np.pi))
            tip = [x + 3 * s * math.cos(a), y + 3 * s * math.sin(a)]
            n = [-math.sin(a) * r * 1e-2, math.cos(a) * r * 1e-2]
            out.append(
                {
                    "id": oid,
                    "class": c,
                    "polygon": [[x + n[0], y + n[1]], tip, [x - n[0], y - n[1]]],
                }
            )
    return [o for o in out if _fits(o, w, h)]


def _fits(obj: dict[str, Any], w: float, h: float) -> bool:
    """A valid object inside the arena (the generator overshoots; the validator would refuse)."""
    try:
        spec = ObjectSpec.model_validate(obj)
    except ValidationError:
        return False
    x0, y0, x1, y1 = spec.bounds()
    return x0 >= 0 and y0 >= 0 and x1 <= w and y1 <= h


def _start(
    rng: np.random.Generator, w: float, h: float, r: float, objects: list[dict[str, Any]]
) -> dict[str, float] | None:
    geoms = []
    for o in objects:
        try:
            geoms.append(object_geometry(ObjectSpec.model_validate(o)))
        except (ValidationError, ValueError):
            return None
    heading = float(rng.uniform(-180, 180))
    if rng.random() < 0.25:  # right at the arena edge's tolerance, facing it or not
        x = r + float(rng.choice([1e-9, 1e-7, 2e-6]))
        y = float(rng.uniform(r + 0.01, h - r - 0.01))
        if all(g.distance(Point(x, y)) > r for g in geoms):
            return {"x": x, "y": y, "heading": float(rng.choice([180.0, 179.0, 0.0, heading]))}
    for _ in range(300):
        x, y = float(rng.uniform(r, w - r)), float(rng.uniform(r, h - r))
        d = min((g.distance(Point(x, y)) for g in geoms), default=math.inf)
        if d > r and r < x < w - r and r < y < h - r:
            return {"x": x, "y": y, "heading": heading}
    return None


def random_scenario(seed: int, iterations: int = 500) -> Scenario | None:
    """A random valid scenario (see the module docstring), or None if none was found."""
    rng = np.random.default_rng(seed)
    w, h = float(rng.uniform(4, 40)), float(rng.uniform(4, 40))
    r = float(rng.choice([0.05, 0.5, 1.0, rng.uniform(0.05, min(w, h) / 6)]))
    speed = r if rng.random() < 0.4 else r * float(rng.uniform(0.05, 1.0))
    count = int(rng.choice([2, 3, 67, rng.integers(2, 68)]))
    objects = _objects(rng, w, h, r)
    start = _start(rng, w, h, r, objects)
    if start is None:
        return None
    hues = rng.uniform(0, 1, 3)
    data = {
        "name": f"random-{seed}",
        "robot": {
            "radius": r,
            "speed": speed,
            "max_turn": float(rng.choice([1.0, 15.0, 180.0, rng.uniform(1, 180)])),
            "sensors": {
                "count": count,
                "fov": float(rng.choice([10.0, 180.0, 360.0, rng.uniform(10, 360)])),
                "range": float(rng.uniform(0.5, 20)),
            },
        },
        "classes": {
            "wall": {"hue": float(hues[0]), "behaviour": "repulsive"},
            "rock": {"hue": float(hues[1]), "behaviour": "repulsive"},
            "food": {"hue": float(hues[2]), "behaviour": "attractive"},
        },
        "brain": random_brain(rng, count),
        "curriculum": [
            {
                "name": "s",
                "iterations": iterations,
                "start": start,
                "world": {
                    "size": [w, h],
                    "walls": "wall" if rng.random() < 0.7 else None,
                    "objects": objects,
                },
            }
        ],
    }
    try:
        BrainParams.model_validate(data["brain"])
        return Scenario.model_validate(data)
    except ValidationError:
        return None
