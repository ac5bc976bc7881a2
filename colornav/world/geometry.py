"""Shapely side of the world: object shapes from the scenario, their edge array, and the slow
shapely sensing oracle that the NumPy kernel is tested (and benchmarked) against.

Nothing here runs in the simulation's hot loop.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import LinearRing, LineString, Point, Polygon, box
from shapely.geometry.base import BaseGeometry

if TYPE_CHECKING:
    from colornav.scenario import ClassSpec, ObjectSpec, StageSpec

WALLS_ID = "<walls>"
"""Id of the arena boundary object (not a valid scenario id, so it never clashes with one)."""
CIRCLE_QUAD_SEGS = 8
"""Segments per quarter circle when a circle is polygonised: 32 edges, the chord sits at most
r * (1 - cos(pi/32)) ~ 0.5 % of the radius inside the true circle."""
MIN_EDGE = 1e-12
"""Edges shorter than this (repeated vertices) are dropped: they have no direction."""


@dataclass(frozen=True)
class ObjectTable:
    """The world's objects, one entry per index (the scenario's objects in order, then the walls).

    `behaviours` holds the innate code of each object: +1 attractive, -1 repulsive.
    `geoms` are shapely Polygons, or a LinearRing for the arena walls (seen from inside).
    """

    ids: tuple[str, ...]
    classes: tuple[str, ...]
    hues: NDArray[np.float64]
    behaviours: NDArray[np.int64]
    geoms: tuple[BaseGeometry, ...]

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def attractive(self) -> NDArray[np.bool_]:
        return self.behaviours > 0

    def index(self, obj_id: str) -> int:
        """Object index of `obj_id`; KeyError naming the known ids otherwise."""
        try:
            return self.ids.index(obj_id)
        except ValueError:
            raise KeyError(f"no object '{obj_id}'; objects: {', '.join(self.ids)}") from None


def object_geometry(obj: ObjectSpec) -> Polygon:
    """The shapely polygon of one scenario object (circles polygonised, see CIRCLE_QUAD_SEGS)."""
    if obj.circle is not None:
        (cx, cy), r = obj.circle.center, obj.circle.radius
        return Point(cx, cy).buffer(r, quad_segs=CIRCLE_QUAD_SEGS)
    if obj.rect is not None:
        (x0, y0), (x1, y1) = obj.rect.min, obj.rect.max
        return box(x0, y0, x1, y1)
    if obj.polygon is None:
        raise ValueError(f"object '{obj.id}': no polygon, circle or rect")
    poly = Polygon(obj.polygon)
    if not poly.is_valid or poly.area <= 0.0:
        raise ValueError(f"object '{obj.id}': polygon is not simple or has no area")
    return poly


def _behaviour_code(cls: Any) -> int:
    return 1 if cls.behaviour == "attractive" else -1


def build_objects(stage: StageSpec, classes: Mapping[str, ClassSpec]) -> ObjectTable:
    """The object table of a stage: its objects in file order, then the walls if `walls` is set."""
    ids, names, geoms = [], [], []
    for obj in stage.world.objects:
        if obj.class_ not in classes:
            raise ValueError(f"object '{obj.id}': unknown class '{obj.class_}'")
        ids.append(obj.id)
        names.append(obj.class_)
        geoms.append(object_geometry(obj))
    walls = stage.world.walls
    if walls is not None:
        if walls not in classes:
            raise ValueError(f"walls: unknown class '{walls}'")
        w, h = stage.world.size
        ids.append(WALLS_ID)
        names.append(walls)
        geoms.append(LinearRing([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)]))
    return ObjectTable(
        ids=tuple(ids),
        classes=tuple(names),
        hues=np.array([float(classes[c].hue) for c in names], dtype=np.float64),
        behaviours=np.array([_behaviour_code(classes[c]) for c in names], dtype=np.int64),
        geoms=tuple(geoms),
    )


def _rings(geom: BaseGeometry) -> list[NDArray[np.float64]]:
    if isinstance(geom, Polygon):
        return [np.asarray(geom.exterior.coords)] + [np.asarray(r.coords) for r in geom.interiors]
    if isinstance(geom, LineString):  # LinearRing is a closed LineString
        return [np.asarray(geom.coords)]
    raise TypeError(f"unsupported geometry {geom.geom_type}")


def extract_edges(
    geoms: Sequence[BaseGeometry],
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """All boundary segments as an `(E, 4)` array (x1, y1, x2, y2), grouped by object in order,
    and `edge_obj`, the object index of each edge."""
    parts, owners = [], []
    for k, g in enumerate(geoms):
        for ring in _rings(g):
            seg = np.hstack([ring[:-1, :2], ring[1:, :2]])
            seg = seg[np.hypot(seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]) > MIN_EDGE]
            parts.append(seg)
            owners.append(np.full(len(seg), k, dtype=np.int64))
    if not parts:
        return np.empty((0, 4)), np.empty(0, dtype=np.int64)
    return np.ascontiguousarray(np.vstack(parts)), np.concatenate(owners)


def _outline(geom: BaseGeometry) -> BaseGeometry:
    return geom.boundary if isinstance(geom, Polygon) else geom


def reference_cast(
    origin: Sequence[float] | NDArray[np.float64],
    angles: NDArray[np.float64],
    geoms: Sequence[BaseGeometry],
    alive: NDArray[np.bool_],
    max_dist: float,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Slow oracle: per ray, one shapely intersection of the ray segment with each live outline.

    Returns the distance to the nearest intersection (`inf` if none within `max_dist`) and the index
    of that object (-1), ties to the lowest index.
    """
    ox, oy = float(origin[0]), float(origin[1])
    o = Point(ox, oy)
    outlines = [_outline(g) if alive[k] else None for k, g in enumerate(geoms)]
    dist = np.full(len(angles), np.inf)
    obj = np.full(len(angles), -1, dtype=np.int64)
    for i, a in enumerate(angles):
        ray = LineString([(ox, oy), (ox + max_dist * math.cos(a), oy + max_dist * math.sin(a))])
        for k, outline in enumerate(outlines):
            if outline is None:
                continue
            hit = ray.intersection(outline)
            if hit.is_empty:
                continue
            d = float(shapely.distance(o, hit))
            if d < dist[i]:
                dist[i], obj[i] = d, k
    return dist, obj
