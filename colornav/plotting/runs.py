"""`colornav plot RUN_DIR`: figures of a finished run, drawn from its files only.

- `trajectories_<stage>.png`: chosen passes of a stage side by side, as the paper's Fig. 6/7: the
  world as it was at the end of the pass (objects in their class hues; captured targets as dashed
  outlines where they stood), the trajectory as a black line, collisions as open and captures
  as filled marks in the colour and marker of the class hit (events.csv), the start pose as a
  triangle pointing along the start heading, the robot as a semicircle at its final pose.
- `learning_curves.png`: collisions and captures per 1000 iterations of every metrics window
  over the whole training (and per class, where two or more classes add to a total), stage
  boundaries as solid lines, pass boundaries dotted; where the run holds compare.json (`colornav
  compare RUN --save`), the untrained control's rate in each stage (learning off) as a dashed
  line across that stage.
- `brain.png`: the learned state: AR and RR weights from each column's CI neurons, the PI
  activation potentials u, and the actuator weights.

Sources: config.yaml (worlds, hues), metrics.csv, events.csv, trajectories/*.npz, checkpoint.npz,
compare.json (optional).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.markers import MarkerStyle
from matplotlib.patches import Patch, Wedge
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.transforms import Affine2D
from shapely.geometry import Polygon

from colornav.plotting.scene import ROBOT_COLOUR, draw_scene, edge_colour, fill_colour
from colornav.run import rundir
from colornav.run.checkpoint import read_checkpoint
from colornav.scenario import Scenario, StageSpec, load_scenario
from colornav.store import atomic
from colornav.store.npz import load_npz
from colornav.world.arena import World

DPI = 150
START_COLOUR = "#2ca02c"  # the start mark; its shape (a triangle) tells it from the class marks
CONTROL_COLOUR = "0.35"  # the untrained control's dashed lines in the learning curves
PassChoice = tuple[str | None, int]  # (stage or None = every stage, 1-based pass)


class PlotError(Exception):
    """Nothing to plot as asked (bad --pass, missing file); one line."""


# --------------------------------------------------------------------------- reading a run


def open_run(run_dir: Path) -> Scenario:
    """The scenario of a finished run folder (RunDirError if it is not one, or is incomplete)."""
    run_dir = rundir.require_complete(Path(run_dir))
    return load_scenario(run_dir / rundir.CONFIG)


def read_trajectory(run_dir: Path, stage: str, pass_no: int) -> dict[str, np.ndarray]:
    path = Path(run_dir) / rundir.TRAJECTORIES / rundir.trajectory_name(stage, pass_no)
    if not path.is_file():
        raise PlotError(f"{path}: missing trajectory (stage {stage}, pass {pass_no})")
    return load_npz(path)


def hue_of(scenario: Scenario, behaviour: str, fallback: float) -> float:
    """The hue of the scenario's first class of that behaviour (for curves and markers)."""
    for c in scenario.classes.values():
        if c.behaviour == behaviour:
            return float(c.hue)
    return fallback


def _rgb(colour: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    return (float(colour[0]), float(colour[1]), float(colour[2]))


def plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def save_figure(fig: Figure, path: Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_bytes(path, buf.getvalue())
    return path


# --------------------------------------------------------------------------- trajectories


def world_at(scenario: Scenario, stage: StageSpec, traj: dict[str, np.ndarray], i: int) -> World:
    """The stage's world with the robot at trajectory row `i` and the targets captured by then."""
    world = World(stage, scenario.classes, scenario.robot)
    move_to(world, traj, i)
    return world


def move_to(world: World, traj: dict[str, np.ndarray], i: int) -> None:
    """Put `world` in the state of trajectory row `i`: the pose, and the targets left."""
    alive = np.ones(len(world.objects), dtype=bool)
    for it, obj_id in zip(traj["capture_iterations"], traj["capture_ids"], strict=True):
        if it + 1 <= i:  # row it + 1 is the pose after the capturing step
            alive[world.objects.index(str(obj_id))] = False
    state = world.get_state()
    state["pose"] = np.array([traj["x"][i], traj["y"][i], traj["heading"][i]], dtype=np.float64)
    state["alive"] = alive
    state["touching"] = np.zeros_like(state["touching"])
    state["contact_sensor"] = np.array([-1], dtype=np.int64)
    world.set_state(state)


def draw_captured(ax: Axes, world: World) -> None:
    """Dashed outlines of the targets no longer in the world."""
    alive = world.alive
    for k, geom in enumerate(world.objects.geoms):
        if not alive[k] and isinstance(geom, Polygon):
            ax.add_patch(
                PolygonPatch(
                    np.asarray(geom.exterior.coords),
                    closed=True,
                    fill=False,
                    ls="--",
                    lw=0.8,
                    edgecolor=edge_colour(float(world.objects.hues[k])),
                    zorder=2,
                )
            )


MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
"""Marker shapes of the classes, in the scenario's order within each behaviour (with the class's
colour, two repulsive classes' collisions look different even where hues are close)."""


def class_markers(scenario: Scenario) -> dict[str, str]:
    """{class: marker}: the k-th class of each behaviour gets MARKERS[k]."""
    seen = {"attractive": 0, "repulsive": 0}
    out = {}
    for name, c in scenario.classes.items():
        out[name] = MARKERS[seen[c.behaviour] % len(MARKERS)]
        seen[c.behaviour] += 1
    return out


def pass_hits(run_dir: Path, stage: str, pass_no: int) -> dict[int, str]:
    """{iteration: class} of the pass's collisions and captures, from events.csv (the trajectory
    .npz holds their iterations but not what was hit)."""
    out = {}
    for e in rundir.read_csv(Path(run_dir) / rundir.EVENTS):
        if e["stage"] == stage and e["pass"] == str(pass_no):
            if e["collision"] == "1" or e["captured"] == "1":
                out[int(e["iteration"])] = e["class"]
    return out


def draw_pass(
    ax: Axes,
    scenario: Scenario,
    stage: StageSpec,
    traj: dict[str, np.ndarray],
    hits: dict[int, str] | None = None,
) -> World:
    """One whole pass on `ax`: the world at its end, trajectory, collisions, captures, robot.

    With `hits` (pass_hits: the class of each collision and capture), each mark takes its class's
    colour and marker (class_markers): collisions open, captures filled; without, collisions are
    open black circles and captures filled black ones.
    """
    n = len(traj["x"])
    world = world_at(scenario, stage, traj, n - 1)
    draw_scene(ax, world, rays=False, legend=False)
    draw_captured(ax, world)
    ax.plot(traj["x"], traj["y"], color="k", lw=0.8, zorder=7)
    # The start: a triangle pointing along the start heading (">" rotated; degrees, + = left).
    ax.scatter(
        traj["x"][:1],
        traj["y"][:1],
        s=70,
        marker=MarkerStyle(">", transform=Affine2D().rotate_deg(float(traj["heading"][0]))),
        facecolors=START_COLOUR,
        edgecolors="k",
        linewidths=0.8,
        zorder=9,
        gid="start",
    )
    markers = class_markers(scenario)
    for key, filled in (("collision_iterations", False), ("capture_iterations", True)):
        its = np.asarray(traj[key], dtype=np.int64)
        classes = [hits.get(int(i)) if hits is not None else None for i in its]
        for name in dict.fromkeys(classes):
            at = its[[c == name for c in classes]] + 1  # pose row after the step
            spec = scenario.classes.get(name) if name is not None else None
            colour = _rgb(edge_colour(spec.hue)) if spec is not None else "k"
            ax.scatter(
                traj["x"][at],
                traj["y"][at],
                s=30 if filled else 28,
                marker=markers.get(name or "", "o"),
                facecolors=colour if filled else "white",
                edgecolors="k" if filled else colour,
                linewidths=0.9,
                zorder=8,
            )
    return world


def legend_handles(scenario: Scenario, stage: StageSpec, by_class: bool = False) -> list[Any]:
    """The legend of draw_pass; `by_class`: its marks per class (draw_pass with `hits`)."""
    used = {o.class_ for o in stage.world.objects} | (
        {stage.world.walls} if stage.world.walls else set()
    )
    handles: list[Any] = [
        Patch(
            facecolor=_rgb(fill_colour(c.hue)),
            edgecolor=_rgb(edge_colour(c.hue)),
            label=f"{name} ({c.behaviour})",
        )
        for name, c in scenario.classes.items()
        if name in used
    ]
    handles.append(Line2D([], [], color="k", lw=0.8, label="trajectory"))
    handles.append(
        Line2D([], [], ls="", marker=">", mfc=START_COLOUR, mec="k", ms=8, label="start (heading)")
    )
    markers = class_markers(scenario)
    attractive = any(scenario.classes[n].behaviour == "attractive" for n in used)
    if by_class:
        for name, c in scenario.classes.items():
            if name not in used:
                continue
            colour = _rgb(edge_colour(c.hue))
            capture = c.behaviour == "attractive"
            handles.append(
                Line2D(
                    [],
                    [],
                    ls="",
                    marker=markers[name],
                    mfc=colour if capture else "white",
                    mec="k" if capture else colour,
                    label=f"{'capture' if capture else 'collision'}: {name}",
                )
            )
    else:
        handles.append(Line2D([], [], ls="", marker="o", mfc="white", mec="k", label="collision"))
        if attractive:
            handles.append(Line2D([], [], ls="", marker="o", mfc="k", mec="k", label="capture"))
    if attractive:
        handles.append(Patch(fill=False, ls="--", edgecolor="0.3", label="captured target"))
    handles.append(Wedge((0, 0), 1, 0, 180, fc=ROBOT_COLOUR, ec="k", label="robot (final pose)"))
    return handles


def plot_trajectories(
    run_dir: Path, scenario: Scenario, stage: StageSpec, passes: Sequence[int], out: Path
) -> Path:
    w, h = stage.world.size
    panel = 4.5
    fig = Figure(figsize=(panel * len(passes), panel * h / w + 1.6), layout="constrained")
    axes = fig.subplots(1, len(passes), squeeze=False)[0]
    for ax, k in zip(axes, passes, strict=True):
        traj = read_trajectory(run_dir, stage.name, k)
        draw_pass(ax, scenario, stage, traj, pass_hits(run_dir, stage.name, k))
        steps = len(traj["x"]) - 1
        ax.set_title(
            f"pass {k}/{stage.repeat}: {plural(len(traj['collision_iterations']), 'collision')}, "
            f"{plural(len(traj['capture_iterations']), 'capture')} in {steps} iterations",
            fontsize=9,
        )
    fig.legend(
        handles=legend_handles(scenario, stage, by_class=True),
        loc="outside lower center",
        ncol=min(4, 1 + len(passes)),  # one panel: two columns, or the legend is cut
        fontsize=8,
        frameon=False,
    )
    fig.suptitle(f"{scenario.name} / {stage.name}: trajectories", fontsize=11)
    return save_figure(fig, out)


def choose_passes(scenario: Scenario, choices: Sequence[PassChoice]) -> dict[str, list[int]]:
    """{stage: passes} to draw; default the first and the last pass of every stage."""
    names = [st.name for st in scenario.curriculum]
    if not choices:
        return {st.name: sorted({1, st.repeat}) for st in scenario.curriculum}
    out: dict[str, list[int]] = {}
    for stage, k in choices:
        if stage is not None and stage not in names:
            raise PlotError(f"--pass {stage}:{k}: no stage '{stage}'; stages: {', '.join(names)}")
        targets = [scenario.stage(stage)] if stage is not None else list(scenario.curriculum)
        hit = False
        for st in targets:
            if 1 <= k <= st.repeat:
                out.setdefault(st.name, [])
                if k not in out[st.name]:
                    out[st.name].append(k)
                hit = True
        if not hit:
            if stage is not None:
                raise no_such_pass(scenario.stage(stage), k)
            raise PlotError(f"--pass {k}: no stage has a pass {k} (passes count from 1)")
    return {n: sorted(v) for n, v in out.items()}


def no_such_pass(stage: StageSpec, k: int) -> PlotError:
    """A pass number the stage lacks, in the words of both `plot` and `animate` (`--pass
    STAGE:K` in each)."""
    return PlotError(f"--pass {stage.name}:{k}: stage '{stage.name}' has passes 1..{stage.repeat}")


# --------------------------------------------------------------------------- learning curves


def plot_learning_curves(run_dir: Path, scenario: Scenario, out: Path) -> Path:
    rows = rundir.read_csv(Path(run_dir) / rundir.METRICS)
    size = int(rundir.read_meta(run_dir).get("window", 0))
    windows = merge_short_windows([r for r in rows if r["kind"] == "window"], size)
    if not windows:
        raise PlotError(f"{Path(run_dir) / rundir.METRICS}: no window rows")
    end = np.array([int(r["global_iteration"]) for r in windows])
    n = np.array([int(r["iterations"]) for r in windows])
    mid = end - n / 2.0  # plot each window's rate at its centre
    short = n < size  # a pass shorter than one window: a hollow mark, not a full point
    control = read_control(Path(run_dir))
    fig = Figure(figsize=(10, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    series = (
        ("collisions", "collisions / 1000 iterations", hue_of(scenario, "repulsive", 0.0)),
        ("captures", "captures / 1000 iterations", hue_of(scenario, "attractive", 0.33)),
    )
    for ax, (key, label, hue) in zip(axes, series, strict=True):
        rate = 1000.0 * np.array([int(r[key]) for r in windows]) / n
        colour = edge_colour(hue)
        ax.plot(mid, rate, color=colour, lw=1.2, marker=".", ms=3, label=label, markevery=~short)
        if short.any():
            ax.plot(
                mid[short], rate[short], ls="", marker="o", mfc="white", mec=colour, ms=4, zorder=3
            )
        _class_curves(ax, scenario, windows, key, mid, n)
        if control is not None:
            _control_lines(ax, scenario, control, f"{key}_per_1000")
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
    # Stage (solid) and pass (dotted) boundaries from the curriculum.
    start = 0
    for st in scenario.curriculum:
        for k in range(1, st.repeat):
            for ax in axes:
                ax.axvline(start + k * st.iterations, color="0.6", ls=":", lw=0.8)
        for ax in axes:
            ax.axvline(start, color="0.3", lw=1.0)
        axes[0].text(
            start + st.iterations * st.repeat / 2,
            1.02,
            st.name,
            ha="center",
            va="bottom",
            fontsize=8,
            transform=axes[0].get_xaxis_transform(),
        )
        start += st.iterations * st.repeat
    for ax in axes:
        ax.axvline(start, color="0.3", lw=1.0)
    axes[1].set_xlabel(
        f"training iteration (windows of {size} iterations; a pass's shorter last window is "
        "merged into the one before;\nopen circles: a pass shorter than one window)",
        fontsize=9,
    )
    axes[0].legend(
        handles=[
            Line2D([], [], color="0.3", lw=1.0, label="stage boundary"),
            Line2D([], [], color="0.6", ls=":", lw=0.8, label="pass boundary"),
            *(
                [Line2D([], [], color=CONTROL_COLOUR, ls="--", lw=1.2, label=CONTROL_LABEL)]
                if control is not None
                else []
            ),
        ],
        fontsize=8,
        loc="best",
    )
    fig.suptitle(
        f"{scenario.name}: learning curves (seed {rundir.read_meta(run_dir)['seed']})", fontsize=11
    )
    return save_figure(fig, out)


CONTROL_LABEL = "untrained control, learning off (compare.json)"


def read_control(run_dir: Path) -> dict[str, dict[str, Any]] | None:
    """{stage: the control's eval entry} from RUN/compare.json (`colornav compare RUN --save`),
    or None when the run has none."""
    path = run_dir / rundir.COMPARE
    if not path.exists():
        return None
    stages = rundir.read_json(path).get("control", {}).get("stages", [])
    return {str(e["name"]): e for e in stages}


def _control_lines(
    ax: Axes, scenario: Scenario, control: dict[str, dict[str, Any]], key: str
) -> None:
    """The control's rate of each stage as a dashed line across that stage's training span."""
    start = 0
    for st in scenario.curriculum:
        span = st.iterations * st.repeat
        entry = control.get(st.name)
        if entry is not None and entry.get(key) is not None:
            y = float(entry[key])
            ax.plot([start, start + span], [y, y], color=CONTROL_COLOUR, ls="--", lw=1.2, zorder=2)
        start += span


def merge_short_windows(windows: list[dict[str, str]], size: int) -> list[dict[str, str]]:
    """metrics.csv window rows with each pass's last window, when shorter than `size`, merged
    into the window before it (counts and iterations added, the later end kept): a 600-iteration
    pass in windows of 500 is one point of 600, not a point of 500 and a zigzag of 100. A pass
    of a single short window keeps it (the caller marks it)."""
    counted = {"iterations", "collisions", "captures", "attractive_contacts", "repulsive_contacts"}
    out: list[dict[str, str]] = []
    for r in windows:
        prev = out[-1] if out else None
        same_pass = prev is not None and (prev["stage_index"], prev["pass"]) == (
            r["stage_index"],
            r["pass"],
        )
        if prev is not None and same_pass and int(r["iterations"]) < size:
            merged = dict(prev)
            for k, v in r.items():
                if k in counted or k.split("[", 1)[0] in ("contacts", "episodes", "captures"):
                    merged[k] = str(int(prev[k]) + int(v))
            for k in ("global_iteration", "iteration", "targets_left"):
                merged[k] = r[k]
            out[-1] = merged
        else:
            out.append(r)
    return out


def _class_curves(
    ax: Axes,
    scenario: Scenario,
    windows: list[dict[str, str]],
    key: str,
    mid: np.ndarray,
    n: np.ndarray,
) -> None:
    """Beside the total rate, one thin line per class when two or more classes add to it (the
    class columns of metrics.csv: `episodes[C]` of each repulsive class for collisions,
    `captures[C]` of each attractive one for captures). Runs without them draw the total only."""
    behaviour = "repulsive" if key == "collisions" else "attractive"
    column = "episodes" if key == "collisions" else "captures"
    names = [k for k, c in scenario.classes.items() if c.behaviour == behaviour]
    if len(names) < 2 or f"{column}[{names[0]}]" not in windows[0]:
        return
    markers = class_markers(scenario)
    for name in names:
        rate = 1000.0 * np.array([int(r[f"{column}[{name}]"]) for r in windows]) / n
        ax.plot(
            mid,
            rate,
            color=edge_colour(scenario.classes[name].hue),
            lw=0.7,
            ls="--",
            marker=markers[name],
            ms=2.5,
            label=f"{name}",
        )
    # add_artist: the top panel's boundary legend, drawn later, would replace this one
    ax.add_artist(
        ax.legend(fontsize=7, loc="upper left", title=f"{key} by class", title_fontsize=7)
    )


# --------------------------------------------------------------------------- brain state


def _unit_heatmap(ax: Axes, data: np.ndarray, cmap: str) -> Any:
    """`data` (values in [0, 1]) as an image, row 0 at the bottom, one cell per entry."""
    return ax.imshow(
        data,
        origin="lower",
        aspect="auto",
        cmap=cmap,
        vmin=0.0,
        vmax=1.0,
        interpolation="nearest",
    )


def plot_brain(run_dir: Path, scenario: Scenario, out: Path) -> Path:

    ck = read_checkpoint(Path(run_dir) / rundir.FINAL_CHECKPOINT)
    b = ck.brain
    angles = b.column_angles
    q = len(angles)
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(2, 2)
    panels = (
        (axes[0, 0], b.ar_weights.T, "AR weights from each column's CI neurons", "weight"),
        (axes[0, 1], b.rr_weights.T, "RR weights from each column's CI neurons", "weight"),
        (axes[1, 0], b.pi_u.T, "PI activation potentials u", "u"),
    )
    ticks = np.unique(np.linspace(0, q - 1, min(q, 9)).round().astype(int))
    for ax, data, title, unit in panels:
        im = _unit_heatmap(ax, data, "viridis")
        ax.set_title(title, fontsize=10)
        ax.set_xticks(ticks, [f"{angles[i]:.0f}" for i in ticks])
        ax.set_xlabel("column: sensor direction (deg, - = right, + = left)")
        ax.set_ylabel("neuron in column")
        fig.colorbar(im, ax=ax, label=unit)
    ax = axes[1, 1]
    act = b.actuator_weights
    im = _unit_heatmap(ax, act, "magma")
    ax.axvline(q - 0.5, color="w", lw=1.0)
    ax.set_xticks([q / 2 - 0.5, 1.5 * q - 0.5], ["AR inputs (columns)", "RR inputs (columns)"])
    rows = np.unique(np.linspace(0, len(b.directions) - 1, min(len(b.directions), 7)).round())
    ax.set_yticks(rows, [f"{b.directions[int(i)]:+.0f}" for i in rows])
    ax.set_ylabel("actuator neuron: turn (deg, + = left)")
    ax.set_title("actuator weights (eq. 6)", fontsize=10)
    fig.colorbar(im, ax=ax, label="weight")
    meta = rundir.read_meta(run_dir)
    fig.suptitle(
        f"{scenario.name}: learned brain after {meta.get('iterations_done', '?')} iterations "
        f"(seed {meta['seed']})",
        fontsize=11,
    )
    return save_figure(fig, out)


# --------------------------------------------------------------------------- the command


def plot_run(
    run_dir: Path, out_dir: Path | None = None, passes: Sequence[PassChoice] = ()
) -> list[Path]:
    """Every figure of a finished run; returns the PNG paths written (default RUN/plots/)."""
    run_dir = Path(run_dir)
    scenario = open_run(run_dir)
    out_dir = Path(out_dir) if out_dir is not None else run_dir / "plots"
    written = []
    for name, ks in choose_passes(scenario, passes).items():
        stage = scenario.stage(name)
        dest = out_dir / f"trajectories_{rundir.safe_name(name)}.png"
        written.append(plot_trajectories(run_dir, scenario, stage, ks, dest))
    written.append(plot_learning_curves(run_dir, scenario, out_dir / "learning_curves.png"))
    written.append(plot_brain(run_dir, scenario, out_dir / "brain.png"))
    return written
