"""Test worlds that take their hues from the trained scenario (issue 15, claims 4, 5, 6a, 6b).

The test worlds of the hue and proximity claims (scenarios/reproduce/hue-only.yaml,
spatial-angle.yaml) are written with placeholder hues: at test time each of their classes takes
the hue that the brain's training scenario gave to objects of the same behaviour (`recolour`),
so the worlds are not tied to the shipped colours. With `swap`, the objects' classes take the
other behaviour's hue instead ("the meanings swapped at test time": the same world, the classes'
hues exchanged); the boundary walls keep the repulsive hue, so only the objects change.

`views` says, for one test pass, which object each iteration could see and which it touched:
the per-hue P(approach | in view) of claim 4.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.scenario import Scenario
from colornav.world.arena import World
from colornav.world.geometry import WALLS_ID


def behaviour_hues(source: Scenario) -> dict[str, float]:
    """{"attractive": hue, "repulsive": hue} of a training scenario's classes.

    Refuses a scenario with two hues for one behaviour (which would be the "trained" one?) or
    none for either (a corridors-only scenario has no attractive class: name the scenario that
    does, e.g. the main brain's last stage, as the source).
    """
    out: dict[str, set[float]] = {"attractive": set(), "repulsive": set()}
    for c in source.classes.values():
        out[c.behaviour].add(float(c.hue))
    bad = [b for b, hs in out.items() if len(hs) != 1]
    if bad:
        raise ValueError(
            f"{source.name}: needs exactly one hue per behaviour to recolour a test world "
            f"(got {', '.join(f'{b}: {sorted(out[b])}' for b in bad)})"
        )
    return {b: next(iter(hs)) for b, hs in out.items()}


def recolour(test: Scenario, source: Scenario, swap: bool) -> Scenario:
    """`test` with each class's hue taken from `source` by behaviour; with `swap`, the classes
    of objects (not those of the boundary walls) take the opposite behaviour's hue."""
    hues = behaviour_hues(source)
    other = {"attractive": "repulsive", "repulsive": "attractive"}
    walls = {st.world.walls for st in test.curriculum if st.world.walls is not None}
    used = {o.class_ for st in test.curriculum for o in st.world.objects}
    if swap and walls & used:
        raise ValueError(
            f"{test.name}: a class used by both the walls and objects cannot be swapped alone "
            f"({', '.join(sorted(walls & used))})"
        )
    classes = {}
    for name, c in test.classes.items():
        b = other[c.behaviour] if swap and name not in walls else c.behaviour
        classes[name] = c.model_copy(update={"hue": hues[b]})
    return test.model_copy(update={"classes": classes})


def _disc(geom: Any) -> tuple[float, float, float]:
    """Centre and radius of the smallest disc about the centroid holding the object (exact for
    a circle object; the hue world holds only discs)."""
    c = geom.centroid
    xy = np.asarray(geom.exterior.coords) if hasattr(geom, "exterior") else np.zeros((0, 2))
    rho = float(np.max(np.hypot(xy[:, 0] - c.x, xy[:, 1] - c.y))) if len(xy) else 0.0
    return float(c.x), float(c.y), rho


def in_view(
    world: World, poses: NDArray[np.float64], k: int, alive: NDArray[np.bool_]
) -> NDArray[np.bool_]:
    """Per pose: does a sensor ray pass through object k's disc within the sensor reach?

    Occlusion by other objects is ignored (the hue world is open); `alive` masks the poses after
    the object was captured (a captured object is invisible).
    """
    cx, cy, rho = _disc(world.objects.geoms[k])
    dx, dy = cx - poses[:, 0], cy - poses[:, 1]
    dist = np.hypot(dx, dy)
    half = np.arcsin(np.clip(rho / np.maximum(dist, 1e-12), 0.0, 1.0))
    bearing = np.arctan2(dy, dx)
    # the rays (poses x sensors, the costly part) only at the poses in reach and alive: the
    # test is elementwise per pose, so the same booleans as testing them at every pose
    out = (dist - rho <= world.max_dist) & alive
    near = np.flatnonzero(out)
    if near.size:
        rays = np.radians(poses[near, 2])[:, None] + world.offsets[None, :]
        off = np.abs((rays - bearing[near, None] + math.pi) % (2.0 * math.pi) - math.pi)
        out[near] = np.any(off <= half[near, None], axis=1)
    return np.asarray(out)


VIEW_BLOCK = 256  # poses per `in_view` call in `first_in_view`


def first_in_view(
    world: World, poses: NDArray[np.float64], k: int, alive: NDArray[np.bool_]
) -> int:
    """The first pose at which object k is `in_view` (-1: never), looked for a block of poses
    at a time: most objects come into view early in a pass, and the test is elementwise per
    pose, so the blocks give the index of the whole-pass call (a job's tests spent a fifth of
    their time on poses after the first sight)."""
    for start in range(0, len(poses), VIEW_BLOCK):
        stop = start + VIEW_BLOCK
        hit = np.flatnonzero(in_view(world, poses[start:stop], k, alive[start:stop]))
        if len(hit):
            return start + int(hit[0])
    return -1


def views(
    world: World, poses: NDArray[np.float64], contacts: list[tuple[int, int]]
) -> dict[str, Any]:
    """Per object (the walls left out): first iteration in view and first contact (-1: never).

    `poses[i]` is the pose before iteration i (the brain decides on what it sees there);
    `contacts` are (iteration, object index) of every contact.
    """
    objs = world.objects
    n = len(poses) - 1
    first_touch: dict[int, int] = {}
    for t, k in contacts:
        first_touch.setdefault(k, t)
    seen, touched, keep = [], [], []
    for k in range(len(objs)):
        if objs.ids[k] == WALLS_ID:  # the boundary ring: not an object of the world
            continue
        keep.append(k)
        t_touch = first_touch.get(k, -1)
        alive = np.ones(n, dtype=bool)
        if t_touch >= 0 and objs.behaviours[k] > 0:
            alive[t_touch + 1 :] = False  # captured: gone after its contact
        seen.append(first_in_view(world, poses[:n], k, alive))
        touched.append(t_touch)
    return {
        "ids": [objs.ids[k] for k in keep],
        "hues": [float(objs.hues[k]) for k in keep],
        "behaviours": [int(objs.behaviours[k]) for k in keep],
        "seen": seen,
        "touched": touched,
    }
