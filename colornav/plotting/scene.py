"""`colornav show`: the arena, its objects in their class hues, the robot and its sensor rays.

Objects are filled with their class hue (HSV hue, fixed saturation and value so every hue reads
clearly on white) with a darker outline of the same hue; the robot is drawn as a semicircle facing
its heading, as in the paper's figures, over a dotted outline of its whole disc; each sensor ray
runs from the robot's rim to what it hits, in the hit object's outline colour, or to the end of
its range in light grey when it sees nothing.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.colors import hsv_to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Wedge
from matplotlib.patches import Polygon as PolygonPatch
from numpy.typing import NDArray
from shapely.geometry import Polygon

from colornav.run import rundir
from colornav.store import atomic
from colornav.world.arena import World

if TYPE_CHECKING:
    from colornav.scenario import ClassSpec, Scenario

RGB = tuple[float, float, float]

FILL_SV = (0.55, 0.92)
"""Saturation and value of object fills: light enough for rays to show on top, saturated enough
that blue and green (and any other hue) are told apart at a glance."""
EDGE_SV = (0.9, 0.5)
"""Saturation and value of outlines: the same hue, darker."""
RAY_SV = (0.8, 0.78)
"""Saturation and value of rays that hit: between fill and outline, so 67 rays do not drown the
objects."""
NOTHING_GREY = (0.72, 0.72, 0.72)
ROBOT_COLOUR = "0.2"
PANEL_WIDTH_IN = 6.0
DPI = 150


def fill_colour(hue: float) -> RGB:
    r, g, b = (float(v) for v in hsv_to_rgb((hue, *FILL_SV)))
    return (r, g, b)


def edge_colour(hue: float) -> RGB:
    r, g, b = (float(v) for v in hsv_to_rgb((hue, *EDGE_SV)))
    return (r, g, b)


def ray_colour(hue: float) -> RGB:
    r, g, b = (float(v) for v in hsv_to_rgb((hue, *RAY_SV)))
    return (r, g, b)


def _legend_handles(classes: Sequence[tuple[str, ClassSpec]]) -> list[Any]:
    handles: list[Any] = [
        Patch(
            facecolor=fill_colour(c.hue),
            edgecolor=edge_colour(c.hue),
            label=f"{name}: {c.behaviour} (hue {c.hue:g})",
        )
        for name, c in classes
    ]
    handles.append(
        Wedge(
            (0, 0),
            1,
            0,
            180,
            facecolor=ROBOT_COLOUR,
            edgecolor="k",
            label="robot (faces its heading)",
        )
    )
    handles.append(Line2D([], [], color=NOTHING_GREY, lw=1.0, label="ray: nothing in range"))
    return handles


def frame_arena(ax: Axes, w: float, h: float) -> None:
    """Axes for a w x h arena: a 3 % margin around it, equal scales, labelled in distance units."""
    margin = 0.03 * max(w, h)
    ax.set_xlim(-margin, w + margin)
    ax.set_ylim(-margin, h + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (distance units)")
    ax.set_ylabel("y (distance units)")


def draw_scene(
    ax: Axes,
    world: World,
    pose: Sequence[float] | NDArray[np.float64] | None = None,
    rays: bool = True,
    title: str | None = None,
    legend: bool = True,
    classes: dict[str, ClassSpec] | None = None,
) -> None:
    """Draw `world` (live objects only) with the robot at `pose` (default: the world's pose).

    `classes` (the scenario's) names the legend entries; without it the legend lists the classes
    present in the world with their behaviour.
    """
    w, h = world.size
    p = world.pose if pose is None else np.asarray(pose, dtype=np.float64)
    objs = world.objects
    alive = world.alive
    ax.add_patch(PolygonPatch([(0, 0), (w, 0), (w, h), (0, h)], closed=True, fill=False, lw=0.8))
    for k, geom in enumerate(objs.geoms):
        if not alive[k]:
            continue
        hue = float(objs.hues[k])
        if isinstance(geom, Polygon):
            ax.add_patch(
                PolygonPatch(
                    np.asarray(geom.exterior.coords),
                    closed=True,
                    facecolor=fill_colour(hue),
                    edgecolor=edge_colour(hue),
                    lw=1.0,
                    zorder=2,
                )
            )
        else:  # the arena walls: a thick frame in the walls' colour
            xy = np.asarray(geom.coords)
            ax.plot(xy[:, 0], xy[:, 1], color=edge_colour(hue), lw=4.0, zorder=2)
    x, y, heading = float(p[0]), float(p[1]), float(p[2])
    r = world.radius
    if rays:
        angles, dist, hit = world.scan(p)
        reach = np.where(np.isfinite(dist), dist, world.max_dist)
        c, s = np.cos(angles), np.sin(angles)
        segs = np.stack(
            [
                np.column_stack([x + r * c, y + r * s]),
                np.column_stack([x + reach * c, y + reach * s]),
            ],
            axis=1,
        )
        colours = [ray_colour(float(objs.hues[k])) if k >= 0 else NOTHING_GREY for k in hit]
        widths = np.where(hit >= 0, 0.6, 0.5)
        ax.add_collection(LineCollection(list(segs), colors=colours, linewidths=widths, zorder=3))
        seen = hit >= 0
        ax.scatter(
            segs[seen, 1, 0],
            segs[seen, 1, 1],
            s=4,
            c=[colours[i] for i in np.flatnonzero(seen)],
            zorder=4,
            linewidths=0,
        )
    ax.add_patch(Circle((x, y), r, fill=False, ls=":", lw=0.8, ec=ROBOT_COLOUR, zorder=5))
    ax.add_patch(
        Wedge((x, y), r, heading - 90.0, heading + 90.0, fc=ROBOT_COLOUR, ec="k", lw=0.8, zorder=6)
    )
    frame_arena(ax, w, h)
    if title:
        ax.set_title(title, fontsize=10)
    if legend:
        ax.legend(handles=_legend_handles(_classes_of(world, classes)), fontsize=7, loc="best")


def _classes_of(world: World, classes: dict[str, ClassSpec] | None) -> list[tuple[str, Any]]:
    """(name, spec-like) of each class present in the world, in order of first appearance."""
    out: dict[str, Any] = {}
    for k, name in enumerate(world.objects.classes):
        if name in out:
            continue
        if classes is not None:
            out[name] = classes[name]
        else:
            code = int(world.objects.behaviours[k])
            out[name] = _Cls(
                float(world.objects.hues[k]), "attractive" if code > 0 else "repulsive"
            )
    return list(out.items())


class _Cls:
    def __init__(self, hue: float, behaviour: str) -> None:
        self.hue, self.behaviour = hue, behaviour


def default_out(scenario: Scenario, stage_name: str | None) -> Path:
    """results/<scenario>/show.png (all stages) or results/<scenario>/show_<stage>.png."""
    base = Path("results") / rundir.safe_name(scenario.name)
    return base / ("show.png" if stage_name is None else f"show_{rundir.safe_name(stage_name)}.png")


def render_scene(
    scenario: Scenario, stage_name: str | None = None, out_png: Path | str | None = None
) -> Path:
    """Draw one stage (`stage_name`) or every stage (one panel each, in curriculum order) at its
    start pose with its rays, and write the PNG atomically. Returns the path written.

    An unknown `stage_name` raises the scenario's UnknownStageError (a ScenarioError).
    """
    stages = [scenario.stage(stage_name)] if stage_name is not None else list(scenario.curriculum)
    out = Path(out_png) if out_png is not None else default_out(scenario, stage_name)
    worlds = [World(st, scenario.classes, scenario.robot) for st in stages]
    ncols = 1 if len(stages) == 1 else 2
    nrows = math.ceil(len(stages) / ncols)
    aspect = max(w.size[1] / w.size[0] for w in worlds)
    fig = Figure(
        figsize=(PANEL_WIDTH_IN * ncols, (PANEL_WIDTH_IN * aspect + 0.6) * nrows + 0.8),
        layout="constrained",
    )
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax, st, world in zip(axes, stages, worlds, strict=False):
        w, h = world.size
        n_obj = len(st.world.objects)
        title = (
            f"{st.name}: {w:g} x {h:g}, {n_obj} object{'s' if n_obj != 1 else ''}, "
            f"{st.iterations} iterations x {st.repeat}"
        )
        if len(stages) == 1:
            title = f"scenario '{scenario.name}', stage {title}"
        draw_scene(ax, world, title=title, legend=False)
    for ax in axes[len(stages) :]:
        ax.set_visible(False)
    used = {name for world in worlds for name in world.objects.classes}
    present = [(n, c) for n, c in scenario.classes.items() if n in used]
    fig.legend(
        handles=_legend_handles(present),
        loc="outside lower center",
        ncol=2 if ncols == 1 else 4,
        fontsize=8,
        frameon=False,
    )
    if len(stages) > 1:
        fig.suptitle(f"scenario '{scenario.name}': stages at their start pose, with sensor rays")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_bytes(out, buf.getvalue())
    return out
