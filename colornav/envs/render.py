"""Frames for `ColorNavEnv.render()` (issue 17 item 9): drawn with Pillow, not matplotlib.

A matplotlib figure per frame ran at 6 frames/s, too slow for `gymnasium.wrappers.RecordVideo`.
This draws the same scene as `colornav show` (objects in their class hues, the arena walls as a
thick frame, the 67 rays coloured by what they hit, the robot as a disc with its heading as a
filled half) straight into an RGB image, in the colours of `colornav.plotting.scene`, with the
world's y axis pointing up. It has no legend and no axes: a video frame, not a figure.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from shapely.geometry import Polygon

from colornav.plotting.scene import NOTHING_GREY, edge_colour, fill_colour, ray_colour
from colornav.world.arena import World

WIDTH_PX = 600  # enough to tell objects and rays apart, cheap to draw
ROBOT_RGB = (51, 51, 51)
HEADER_PX = 16  # a strip above the arena for the title line


def _rgb8(colour: tuple[float, float, float]) -> tuple[int, int, int]:
    r, g, b = (round(255 * c) for c in colour)
    return (r, g, b)


def render_frame(world: World, title: str = "", width: int = WIDTH_PX) -> NDArray[np.uint8]:
    """The world at the robot's current pose as an (H, W, 3) uint8 image, `width` pixels wide."""
    from PIL import Image, ImageDraw  # lazy: only rendering needs it (matplotlib brings it)

    w, h = world.size
    s = width / w
    height = max(1, round(h * s))
    img = Image.new("RGB", (width, height + HEADER_PX), "white")
    d = ImageDraw.Draw(img)

    def px(x: float, y: float) -> tuple[float, float]:
        return (x * s, HEADER_PX + height - y * s)

    objs = world.objects
    for k, geom in enumerate(objs.geoms):
        if not world.alive[k]:
            continue
        hue = float(objs.hues[k])
        if isinstance(geom, Polygon):
            ring = [px(float(x), float(y)) for x, y in geom.exterior.coords]
            d.polygon(ring, fill=_rgb8(fill_colour(hue)), outline=_rgb8(edge_colour(hue)))
        else:  # the arena walls: a thick frame in the walls' colour
            line = [px(float(x), float(y)) for x, y in geom.coords]
            d.line(line, fill=_rgb8(edge_colour(hue)), width=max(3, round(0.12 * s)))
    x, y, heading = (float(v) for v in world.pose)
    r = world.radius
    angles, dist, hit = world.scan()
    reach = np.where(np.isfinite(dist), dist, world.max_dist)
    for a, far, k in zip(angles, reach, hit, strict=True):
        c, sn = math.cos(float(a)), math.sin(float(a))
        colour: Any = ray_colour(float(objs.hues[k])) if k >= 0 else NOTHING_GREY
        d.line([px(x + r * c, y + r * sn), px(x + far * c, y + far * sn)], fill=_rgb8(colour))
    cx, cy = px(x, y)
    box = [cx - r * s, cy - r * s, cx + r * s, cy + r * s]
    d.ellipse(box, outline=ROBOT_RGB)
    # the heading half: image angles run clockwise from +x (y points down)
    d.pieslice(box, -heading - 90.0, -heading + 90.0, fill=ROBOT_RGB)
    if title:
        d.text((4, 2), title, fill=(0, 0, 0))
    return np.asarray(img, dtype=np.uint8)
