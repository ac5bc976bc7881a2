"""`colornav animate RUN_DIR`: one pass of a finished run as a GIF (or MP4 with ffmpeg).

The picture is that of `plot` (objects in their class hues, trajectory as a black line, collisions
as open circles, captures as filled ones, the robot as a semicircle) plus the robot's sensor rays,
drawn up to the frame's iteration; a target disappears (dashed outline) when it is captured. The
scene is drawn once and only the moving artists are updated per frame, and frames are subsampled
evenly to at most `max_frames` (first and last iteration included), so files stay small and fast
to write.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Wedge
from matplotlib.patches import Polygon as PolygonPatch
from shapely.geometry import Polygon

from colornav.plotting.runs import (
    PlotError,
    legend_handles,
    move_to,
    no_such_pass,
    open_run,
    plural,
    read_trajectory,
)
from colornav.plotting.scene import (
    NOTHING_GREY,
    ROBOT_COLOUR,
    edge_colour,
    fill_colour,
    frame_arena,
)
from colornav.run import rundir
from colornav.scenario import Scenario, StageSpec
from colornav.store import atomic
from colornav.world.arena import World

FRAME_DPI = 72
MIN_DPI, MAX_DPI = 20, 600  # frames from ~130 to ~4000 pixels wide
FRAME_WIDTH_IN = 5.5
# Text in points of the 5.5-inch frame, so it keeps its share of the frame at any --dpi: at the
# default 72 dpi a point is a pixel, and 11 pixels is about the smallest text that stays legible
# in a GIF (the 7-9 points before were 7-9 pixels, a blur).
FONT_PT = 11  # ticks, axis labels, legend
TITLE_PT = 12
LEGEND_COLUMNS = 3


def frame_rows(n_rows: int, max_frames: int) -> list[int]:
    """Trajectory rows to draw: evenly spaced, first and last included, at most `max_frames`."""
    if n_rows <= 0:
        return []
    count = max(2, min(max_frames, n_rows))
    return sorted({int(round(v)) for v in np.linspace(0, n_rows - 1, count)})


def _check_format(out: Path) -> str:
    suffix = out.suffix.lower()
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise PlotError(f"{out}: writing MP4 needs ffmpeg on PATH; ask for a .gif instead")
    if suffix not in (".gif", ".mp4"):
        raise PlotError(f"{out}: the animation file must end in .gif or .mp4")
    return suffix


def write_gif(path: Path, frames: Iterator[np.ndarray], fps: int) -> None:
    """Frames (RGBA arrays) as a looping GIF with one palette, so unchanged pixels stay equal
    from frame to frame and Pillow stores only what moved."""
    from PIL import Image

    images = [Image.fromarray(f[..., :3]) for f in frames]
    palette = images[0].quantize(colors=64, method=Image.Quantize.MEDIANCUT)
    coded = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    coded[0].save(
        path,
        format="GIF",
        save_all=True,
        append_images=coded[1:],
        duration=max(1, round(1000 / fps)),
        loop=0,
        optimize=False,
    )


def write_mp4(path: Path, frames: Iterator[np.ndarray], fps: int) -> None:
    """Frames piped to ffmpeg as raw RGBA video, encoded H.264 (yuv420p plays everywhere)."""
    first = next(frames)
    h, w = first.shape[:2]
    cmd = [
        "ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
        "-s", f"{w}x{h}", "-r", str(fps), "-i", "-",
        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-f", "mp4", str(path),
    ]  # fmt: skip
    with subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
        assert proc.stdin is not None
        try:
            for f in (first, *frames):
                proc.stdin.write(np.ascontiguousarray(f).tobytes())
            proc.stdin.close()
        except BrokenPipeError:
            pass
        err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
        if proc.wait() != 0:
            raise PlotError(f"{path}: ffmpeg failed: {err.strip().splitlines()[-1:] or '?'}")


class Layout(NamedTuple):
    """A frame's height and margins in inches (its width is FRAME_WIDTH_IN): room for a
    two-line title, the tick labels and axis labels, and the legend's rows, at their sizes."""

    height: float
    top: float
    bottom: float
    left: float
    right: float

    def margins(self) -> dict[str, float]:
        """`Figure.subplots_adjust`'s fractions."""
        return {
            "left": self.left / FRAME_WIDTH_IN,
            "right": 1 - self.right / FRAME_WIDTH_IN,
            "top": 1 - self.top / self.height,
            "bottom": self.bottom / self.height,
        }


def frame_layout(w: float, h: float, legend_entries: int) -> Layout:
    """The layout of a frame of a w x h arena with `legend_entries` legend entries."""
    pt = 1 / 72  # inches
    left, right = 5.2 * FONT_PT * pt, 0.2
    rows = -(-legend_entries // LEGEND_COLUMNS)
    top = 2 * 1.3 * TITLE_PT * pt + 0.12  # two title lines and the gap to the axes
    # tick labels and the axis label below the axes, then the legend's rows
    bottom = 3.2 * FONT_PT * pt + rows * 1.5 * FONT_PT * pt + 0.15
    axes_w = FRAME_WIDTH_IN - left - right
    return Layout(top + bottom + axes_w * h / w, top, bottom, left, right)


class _Scene:
    """The static world and the artists a frame moves."""

    def __init__(self, fig: Figure, scenario: Scenario, stage: StageSpec) -> None:
        self.handles = self.legend_of(scenario, stage)
        self.world = World(stage, scenario.classes, scenario.robot)
        world, objs = self.world, self.world.objects
        w, h = world.size
        ax = self.ax = fig.add_subplot()
        ax.add_patch(PolygonPatch([(0, 0), (w, 0), (w, h), (0, h)], closed=True, fill=False))
        self.alive_patches: dict[int, Any] = {}
        self.ghosts: dict[int, Any] = {}
        for k, geom in enumerate(objs.geoms):
            hue = float(objs.hues[k])
            if isinstance(geom, Polygon):
                xy = np.asarray(geom.exterior.coords)
                kw: dict[str, Any] = {"closed": True, "zorder": 2}
                self.alive_patches[k] = ax.add_patch(
                    PolygonPatch(xy, fc=fill_colour(hue), ec=edge_colour(hue), **kw)
                )
                self.ghosts[k] = ax.add_patch(
                    PolygonPatch(xy, fill=False, ls="--", ec=edge_colour(hue), visible=False, **kw)
                )
            else:  # the arena walls
                xy = np.asarray(geom.coords)
                ax.plot(xy[:, 0], xy[:, 1], color=edge_colour(hue), lw=3.0, zorder=2)
        self.rays = LineCollection([], linewidths=0.5, zorder=3)
        ax.add_collection(self.rays)
        (self.trail,) = ax.plot([], [], color="k", lw=0.8, zorder=7)
        self.coll = ax.scatter([], [], s=24, facecolors="white", edgecolors="k", zorder=8)
        self.capt = ax.scatter([], [], s=26, c="k", zorder=8)
        r = world.radius
        self.disc = Circle((0, 0), r, fill=False, ls=":", ec=ROBOT_COLOUR, zorder=9)
        self.robot = Wedge((0, 0), r, -90, 90, fc=ROBOT_COLOUR, ec="k", zorder=10)
        ax.add_patch(self.disc)
        ax.add_patch(self.robot)
        frame_arena(ax, w, h)
        ax.tick_params(labelsize=FONT_PT)
        ax.xaxis.label.set_fontsize(FONT_PT)
        ax.yaxis.label.set_fontsize(FONT_PT)
        self.title = ax.set_title("", fontsize=TITLE_PT)
        # Drawn every frame: what moves, and the targets that vanish when captured.
        self.moving: list[Any] = [
            *(self.alive_patches[j] for j in self.alive_patches if objs.behaviours[j] > 0),
            *(self.ghosts[j] for j in self.ghosts if objs.behaviours[j] > 0),
            self.rays, self.trail, self.coll, self.capt, self.disc, self.robot, self.title,
        ]  # fmt: skip
        fig.legend(
            handles=self.handles,
            loc="lower center",
            ncol=LEGEND_COLUMNS,
            fontsize=FONT_PT,
            frameon=False,
            borderaxespad=0.2,
        )
        layout = frame_layout(w, h, len(self.handles))
        fig.subplots_adjust(**layout.margins())

    @staticmethod
    def legend_of(scenario: Scenario, stage: StageSpec) -> list[Any]:
        return [hd for hd in legend_handles(scenario, stage) if "final" not in hd.get_label()]

    def show(self, traj: dict[str, np.ndarray], i: int) -> tuple[int, int]:
        """Move every artist to trajectory row `i`; returns (collisions, captures) so far."""
        world = self.world
        move_to(world, traj, i)
        alive = world.alive
        for k, patch in self.alive_patches.items():
            patch.set_visible(bool(alive[k]))
            self.ghosts[k].set_visible(not alive[k])
        x, y, heading = (float(v) for v in world.pose)
        self.trail.set_data(traj["x"][: i + 1], traj["y"][: i + 1])
        coll = traj["collision_iterations"] + 1
        coll = coll[coll <= i]
        capt = traj["capture_iterations"] + 1
        capt = capt[capt <= i]
        self.coll.set_offsets(np.column_stack([traj["x"][coll], traj["y"][coll]]))
        self.capt.set_offsets(np.column_stack([traj["x"][capt], traj["y"][capt]]))
        self.disc.set_center((x, y))
        self.robot.set_center((x, y))
        self.robot.set_theta1(heading - 90.0)
        self.robot.set_theta2(heading + 90.0)
        angles, dist, hit = world.scan()
        reach = np.where(np.isfinite(dist), dist, world.max_dist)
        c, s, r = np.cos(angles), np.sin(angles), world.radius
        self.rays.set_segments(
            np.stack(  # type: ignore[arg-type]
                [
                    np.column_stack([x + r * c, y + r * s]),
                    np.column_stack([x + reach * c, y + reach * s]),
                ],
                axis=1,
            )
        )
        hues = world.objects.hues
        self.rays.set_colors([edge_colour(float(hues[k])) if k >= 0 else NOTHING_GREY for k in hit])
        return len(coll), len(capt)


def frame_figure(
    scenario: Scenario, stage: StageSpec, dpi: int = FRAME_DPI
) -> tuple[Figure, _Scene]:
    """The figure of `stage`'s frames (FRAME_WIDTH_IN wide, `dpi`) and its moving artists."""
    w, h = stage.world.size
    layout = frame_layout(w, h, len(_Scene.legend_of(scenario, stage)))
    fig = Figure(figsize=(FRAME_WIDTH_IN, layout.height), dpi=dpi)
    return fig, _Scene(fig, scenario, stage)


def animate_pass(
    run_dir: Path,
    stage: str | None = None,
    pass_no: int | None = None,
    out: Path | None = None,
    fps: int = 20,
    max_frames: int = 120,
    dpi: int = FRAME_DPI,
) -> Path:
    """Write the animation of pass `pass_no` of `stage` (default: the last of the last stage);
    `dpi` sets the frame size (FRAME_WIDTH_IN inches wide), fonts scaling with it."""
    run_dir = Path(run_dir)
    scenario = open_run(run_dir)
    st = scenario.stage(stage) if stage is not None else scenario.curriculum[-1]
    k = pass_no if pass_no is not None else st.repeat
    if not 1 <= k <= st.repeat:
        raise no_such_pass(st, k)
    if fps < 1 or max_frames < 2:
        raise PlotError("--fps must be >= 1 and --frames >= 2")
    if not MIN_DPI <= dpi <= MAX_DPI:
        raise PlotError(f"--dpi {dpi}: must be {MIN_DPI} to {MAX_DPI}")
    out = (
        Path(out)
        if out is not None
        else run_dir / "plots" / f"{rundir.safe_name(st.name)}_p{k}.gif"
    )
    suffix = _check_format(out)
    traj = read_trajectory(run_dir, st.name, k)
    last = len(traj["x"]) - 1
    fig, scene = frame_figure(scenario, st, dpi)
    canvas = FigureCanvasAgg(fig)

    def frames() -> Iterator[np.ndarray]:
        # Blitting: the static scene is rendered once; each frame restores it and draws only
        # the moving artists on top.
        for a in scene.moving:
            a.set_animated(True)
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
        for i in frame_rows(last + 1, max_frames):
            coll, capt = scene.show(traj, i)
            scene.title.set_text(
                f"{scenario.name} / {st.name}, pass {k}: iteration {i}/{last}\n"
                f"{plural(coll, 'collision')}, {plural(capt, 'capture')}"
            )
            canvas.restore_region(background)
            for a in scene.moving:
                fig.draw_artist(a)
            yield np.asarray(canvas.buffer_rgba()).copy()

    out.parent.mkdir(parents=True, exist_ok=True)
    atomic.check_target(out)  # before the frames are drawn: a FIFO or device is refused at once
    # Written to a temp file next to `out`; os.replace publishes the finished file whole.
    fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=suffix)
    os.close(fd)
    try:
        (write_mp4 if suffix == ".mp4" else write_gif)(Path(tmp), frames(), fps)
        atomic.make_readable(Path(tmp))
        os.replace(tmp, out)
    finally:
        Path(tmp).unlink(missing_ok=True)
    return out
