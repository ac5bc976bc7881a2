"""The simulated world of one curriculum stage: objects, the disc robot, sensing, motion, contacts.

Geometry is built once with shapely (`colornav.world.geometry`); every step runs on NumPy arrays
only: sensing through the `EdgeGrid` ray kernel, motion and contacts through the swept-disc kernels
of `colornav.world.contact`. Object index `k` is the scenario's `objects[k]`; with `walls` set,
the arena boundary is one more object (last index, id `<walls>`) of the walls' class.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from colornav.conventions import CONTACT_EPS, CONTACT_TOL, NO_HUE
from colornav.jit import jit_inline
from colornav.world import kernels, sensors
from colornav.world.contact import barrier_time, closest_points, swept_disc_hits
from colornav.world.geometry import ObjectTable, build_objects, extract_edges, reference_cast
from colornav.world.sensors import (
    ENDPOINT_TOL,
    GRID_PAD,
    ORIGIN_TOL,
    PARALLEL_TOL,
    EdgeGrid,
    nearest_sensor,
    sensor_offsets,
)

if TYPE_CHECKING:
    from colornav.scenario import ClassSpec, RobotSpec, StageSpec

FloatArray = NDArray[np.float64]

JIT_DEPENDS = ("colornav.world.sensors", "colornav.world.kernels")

MAX_GRID_CELLS = 1 << 16
"""Upper bound on grid cells, so a huge arena with a short sensor range stays small in memory."""
CELL_FILL = 4.0
"""The default grid cell starts at range / 4 and is halved (down to range / 16) while the
non-empty cells hold more than this many edges on average: a ray pays about as much to step into
a cell as to test an edge, so finely drawn outlines get finer cells (docs/performance.md)."""
STATE_KEYS = ("pose", "alive", "touching", "contact_sensor")


def wrap_deg(angle: float) -> float:
    """Angle in degrees wrapped to (-180, 180]."""
    a = math.remainder(angle, 360.0)
    return 180.0 if a == -180.0 else a


@dataclass(frozen=True, slots=True)
class Observation:
    """What the robot senses, three `(count,)` arrays indexed by sensor (0 = rightmost)."""

    distance: FloatArray  # (hit - radius) / range in [0, 1]; 1 = nothing in range
    hue: FloatArray  # hue of the object seen, NO_HUE = nothing
    contact: FloatArray  # 1.0 at the sensor closest to the current contact point, else 0


@dataclass(frozen=True, slots=True)
class StepResult:
    """Outcome of one `World.step`."""

    contact_obj: int  # object touched after the move (closest one), -1 if none
    contact_sensor: int  # sensor closest to the contact point, -1 if none
    behaviour: int  # innate code of the contact: +1 attractive, -1 repulsive, 0 none
    collision: bool  # first step of a contact episode with a repulsive object
    captured: int  # attractive object removed by this step, -1 if none
    moved: float  # distance travelled (speed unless blocked)


class World:
    """One stage's arena with the robot. `reset()` restores the stage as written."""

    def __init__(
        self,
        stage: StageSpec,
        classes: Mapping[str, ClassSpec],
        robot: RobotSpec,
        cell: float | None = None,
        kernel: str | None = None,
    ) -> None:
        self.stage = stage
        w, h = stage.world.size
        self.size = (float(w), float(h))
        self.objects: ObjectTable = build_objects(stage, classes)
        self.edges, self.edge_obj = extract_edges(self.objects.geoms)
        self.radius = float(robot.radius)
        self.speed = float(robot.speed)
        self.max_turn = float(robot.max_turn)
        self.n_sensors = int(robot.sensors.count)
        self.fov = float(robot.sensors.fov)
        self.range = float(robot.sensors.range)
        self.offsets = sensor_offsets(self.n_sensors, self.fov)
        # Ray directions are the offsets' unit vectors rotated by the heading: two trig calls a
        # sweep, and the same arithmetic in the NumPy and the compiled path on every platform.
        self._off_cos, self._off_sin = np.cos(self.offsets), np.sin(self.offsets)
        # `range` is measured from the robot's rim: a ray from the centre sees range + radius.
        self.max_dist = self.range + self.radius
        if cell is None:
            self.grid = self._default_grid(kernel)
        else:
            self.grid = EdgeGrid(self.edges, cell, kernel)
        self.kernel = self.grid.kernel
        """"numba" (compiled hot path, the default) or "numpy" (the reference); same results."""
        self._seg_t = self.grid.packed
        n_obj = len(self.objects)
        # Index -1 (no hit) picks the appended NO_HUE.
        self._edge_hue = np.append(self.objects.hues[self.edge_obj], NO_HUE)
        self._edge_obj_ext = np.append(self.edge_obj, -1)
        self._obj_edges = np.searchsorted(self.edge_obj, np.arange(n_obj + 1))
        # Without walls the arena edge is an invisible barrier: it blocks, it is never a contact.
        self._barrier = stage.world.walls is None
        st = stage.start
        self._start = np.array([float(st.x), float(st.y), wrap_deg(float(st.heading))])
        self._pose: FloatArray = self._start.copy()
        self._alive: NDArray[np.bool_] = np.ones(n_obj, dtype=bool)
        self._edge_active = np.ones(len(self.edges), dtype=bool)
        self._touching: NDArray[np.bool_] = np.zeros(n_obj, dtype=bool)
        self._touch_dirty = True
        self._contact_sensor = -1
        self._tols = np.array([PARALLEL_TOL, ENDPOINT_TOL, ORIGIN_TOL])
        w, h = self.size
        self._barrier_box = np.array([w, h, 1.0 if self._barrier else 0.0])
        # Scratch for the compiled move: one slot per grid entry (an edge may sit in many cells).
        self._near = np.empty(self.grid._cell_edges.size + 1, dtype=np.int64)
        self._free_step = StepResult(-1, -1, 0, False, -1, self.speed)
        # The compiled kernels' fixed arguments (arrays are updated in place, never replaced).
        grid = self.grid.arrays(self._edge_active)
        self._sense_args = (
            self._off_cos,
            self._off_sin,
            self.max_dist,
            self.radius,
            self.range,
            grid,
            self._edge_hue,
            self._tols,
        )
        self._move_args = (
            self.speed,
            self.radius,
            CONTACT_TOL,
            CONTACT_EPS,
            GRID_PAD,
            grid,
            self._barrier_box,
        )
        # `settle_jit`'s arrays (updated in place) and the sensor layout, for compiled spans.
        self._settle_args = (
            self._touching,
            self._alive,
            self._edge_active,
            self.objects.behaviours,
            self.edge_obj,
            self._obj_edges,
            self.n_sensors,
            self.fov,
        )
        self.reset()

    def _default_grid(self, kernel: str | None) -> EdgeGrid:
        """The grid of the default cell size (see CELL_FILL and MAX_GRID_CELLS)."""
        floor = math.sqrt(self.size[0] * self.size[1] / MAX_GRID_CELLS)
        cell = max(self.range / 4.0, floor)
        grid = EdgeGrid(self.edges, cell, kernel)
        while grid.fill > CELL_FILL and cell / 2.0 >= max(self.range / 16.0, floor):
            cell /= 2.0
            grid = EdgeGrid(self.edges, cell, kernel)
        return grid

    # -- state -------------------------------------------------------------------------------
    @property
    def pose(self) -> FloatArray:
        """Copy of (x, y, heading in degrees, wrapped to (-180, 180])."""
        copy: FloatArray = self._pose.copy()  # typed: numpy's stubs give Any on 3.10
        return copy

    @property
    def alive(self) -> NDArray[np.bool_]:
        """Copy of the per-object mask; False once an attractive object has been captured."""
        copy: NDArray[np.bool_] = self._alive.copy()  # typed: numpy's stubs give Any on 3.10
        return copy

    @property
    def touching(self) -> NDArray[np.bool_]:
        """Copy of the per-object mask of objects the disc touches now."""
        copy: NDArray[np.bool_] = self._touching.copy()  # typed: numpy's stubs give Any on 3.10
        return copy

    def reset(self) -> None:
        """Back to the stage as written: all objects alive, start pose, no contact episode."""
        self._pose[:] = self._start
        self._alive[:] = True
        self._edge_active[:] = True
        self._touching[:] = False
        self._contact_sensor = -1
        found = self._touch(self._pose[0], self._pose[1], math.radians(self._pose[2]))
        if found is not None:
            self._touching[found[0]] = True
            self._contact_sensor = found[2]
        self._touch_dirty = found is not None

    def get_state(self) -> dict[str, np.ndarray]:
        """Everything `step` depends on, as arrays for a checkpoint (bit-exact resume)."""
        return {
            "pose": self._pose.copy(),
            "alive": self._alive.copy(),
            "touching": self._touching.copy(),
            "contact_sensor": np.array([self._contact_sensor], dtype=np.int64),
        }

    def set_state(self, state: Mapping[str, np.ndarray]) -> None:
        """Restore `get_state()`'s dict; ValueError naming the key if it does not fit this world."""
        missing = [k for k in STATE_KEYS if k not in state]
        if missing:
            raise ValueError(f"world state: missing {', '.join(missing)}")
        n = len(self.objects)
        want = {"pose": (3,), "alive": (n,), "touching": (n,), "contact_sensor": (1,)}
        arrays = {k: np.asarray(state[k]) for k in STATE_KEYS}
        for k, shape in want.items():
            if arrays[k].shape != shape:
                raise ValueError(f"world state: {k} has shape {arrays[k].shape}, expected {shape}")
        cs = int(arrays["contact_sensor"][0])
        if not -1 <= cs < self.n_sensors:
            raise ValueError(f"world state: contact_sensor {cs} outside -1..{self.n_sensors - 1}")
        pose = arrays["pose"].astype(np.float64)
        if not np.all(np.isfinite(pose)):
            raise ValueError("world state: pose is not finite")
        self._pose[:] = pose
        self._alive[:] = arrays["alive"].astype(bool)
        self._edge_active[:] = self._alive[self.edge_obj]
        self._touching[:] = arrays["touching"].astype(bool)
        self._touch_dirty = True
        self._contact_sensor = cs

    # -- sensing -----------------------------------------------------------------------------
    def scan(
        self, pose: FloatArray | None = None
    ) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
        """Raw sweep from `pose` (default: the robot's): absolute ray angles (rad), centre-to-hit
        distances (inf: none within range + radius) and the object hit (-1)."""
        p = self._pose if pose is None else np.asarray(pose, dtype=np.float64)
        h = math.radians(float(p[2]))
        cos, sin = self._directions(h)
        dist, edge = self.grid.cast_dirs(
            float(p[0]), float(p[1]), cos, sin, self.max_dist, self._edge_active
        )
        return h + self.offsets, dist, self._edge_obj_ext[edge]

    def _directions(self, heading_rad: float) -> tuple[FloatArray, FloatArray]:
        """Unit ray directions: the offsets rotated by the heading (as kernels.sense does)."""
        ch, sh = math.cos(heading_rad), math.sin(heading_rad)
        oc, os_ = self._off_cos, self._off_sin
        return ch * oc - sh * os_, sh * oc + ch * os_

    def sense(self) -> Observation:
        """Distance, hue and contact per sensor; captured objects are invisible.

        `contact` reports the contact found by the last `step` (or at `reset`), including a capture
        in that step, so the brain learns from the sensor that touched the target.
        """
        h = math.radians(self._pose[2])
        x, y = float(self._pose[0]), float(self._pose[1])
        if self.kernel == "numba":
            n = self.n_sensors
            # Fresh arrays every sweep (an Observation may be kept); filled by the kernel.
            distance, hue, contact = np.empty(n), np.empty(n), np.empty(n)
            kernels.sense(
                x,
                y,
                math.cos(h),
                math.sin(h),
                self._contact_sensor,
                distance,
                hue,
                contact,
                *self._sense_args,
            )
            return Observation(distance=distance, hue=hue, contact=contact)
        cos, sin = self._directions(h)
        dist, edge = self.grid.cast_dirs(x, y, cos, sin, self.max_dist, self._edge_active)
        return self._observation(dist, self._edge_hue[edge])

    def reference_sense(self) -> Observation:
        """`sense()` computed with shapely, one intersection per ray and object: the test oracle."""
        angles = math.radians(self._pose[2]) + self.offsets
        dist, obj = reference_cast(
            self._pose[:2], angles, self.objects.geoms, self._alive, self.max_dist
        )
        hue = np.where(obj >= 0, self.objects.hues[obj], NO_HUE)
        return self._observation(dist, hue)

    def _observation(self, dist: FloatArray, hue: FloatArray) -> Observation:
        distance = np.clip((dist - self.radius) / self.range, 0.0, 1.0)
        contact = np.zeros(self.n_sensors)
        if self._contact_sensor >= 0:
            contact[self._contact_sensor] = 1.0
        return Observation(distance=distance, hue=hue, contact=contact)

    # -- motion ------------------------------------------------------------------------------
    def _touch(
        self, x: float, y: float, heading_rad: float, cand: NDArray[np.int64] | None = None
    ) -> tuple[NDArray[np.int64], int, int] | None:
        """Objects the disc at (x, y) touches, the closest one and its contact sensor, or None."""
        if cand is None:
            reach = self.radius + CONTACT_TOL
            cand = self.grid.query_box(x - reach, y - reach, x + reach, y + reach)
            cand = cand[self._edge_active[cand]]
        if cand.size == 0:
            return None
        dist, qx, qy = closest_points(x, y, self._seg_t[cand].T)
        near = dist <= self.radius + CONTACT_TOL
        if not near.any():
            return None
        # Edges are grouped by object in ascending order: argmin's first minimum is the lowest
        # object index among equally close ones.
        j = int(np.argmin(dist))
        rel = math.atan2(qy[j] - y, qx[j] - x) - heading_rad
        sensor = nearest_sensor(rel, self.n_sensors, self.fov)
        return self.edge_obj[cand[near]], int(self.edge_obj[cand[j]]), sensor

    def _move_numpy(
        self, x: float, y: float, dx: float, dy: float, hr: float
    ) -> tuple[float, float, float, tuple[NDArray[np.int64], int, int] | None]:
        """The reference motion: (moved, new x, new y, `_touch` result at the new position)."""
        # One query covers the whole swept path and the contact test at its end.
        pad = self.radius + CONTACT_TOL
        x1, y1 = x + self.speed * dx, y + self.speed * dy
        cand = self.grid.query_box(
            min(x, x1) - pad, min(y, y1) - pad, max(x, x1) + pad, max(y, y1) + pad
        )
        cand = cand[self._edge_active[cand]]
        if cand.size:
            # Only edges within speed + radius (+ tolerance) of the centre can be touched during
            # or after the move; usually there are none, and the exact kernels are skipped.
            d0 = closest_points(x, y, self._seg_t[cand].T)[0]
            cand = cand[d0 <= self.speed + pad]
        t_free = math.inf
        if cand.size:
            t_free = float(swept_disc_hits(x, y, dx, dy, self.radius, self._seg_t[cand].T).min())
        if self._barrier:
            t_free = min(t_free, barrier_time(x, y, dx, dy, self.radius, *self.size))
        # Stop CONTACT_EPS short of the touching point; a gap of no more than that is kept, not
        # crept into by rounding-sized moves.
        moved = min(self.speed, t_free - CONTACT_EPS)
        if moved < CONTACT_EPS:
            moved = 0.0
        x, y = x + moved * dx, y + moved * dy
        return moved, x, y, self._touch(x, y, hr, cand)

    def _move_compiled(
        self, x: float, y: float, dx: float, dy: float, hr: float
    ) -> tuple[float, float, float, tuple[NDArray[np.int64], int, int] | None]:
        """`_move_numpy` in one compiled call (same candidates, formulas and tie rules)."""
        moved, x, y, win, count, qx, qy = kernels.move(x, y, dx, dy, self._near, *self._move_args)
        return moved, x, y, self._touch_found(x, y, hr, win, count, qx, qy)

    def _touch_found(
        self, x: float, y: float, hr: float, win: int, count: int, qx: float, qy: float
    ) -> tuple[NDArray[np.int64], int, int] | None:
        """`_touch`'s result from what `kernels.move` returned (touching edges in `_near`)."""
        if win < 0:
            return None
        sensor = nearest_sensor(math.atan2(qy - y, qx - x) - hr, self.n_sensors, self.fov)
        return self.edge_obj[self._near[:count]], int(self.edge_obj[win]), sensor

    @property
    def quiet(self) -> bool:
        """True when the compiled kernels run this world and no contact is pending (no touched
        object, contact sensor -1)."""
        return self.kernel == "numba" and self._contact_sensor < 0 and not self._touch_dirty

    @property
    def contact_state(self) -> tuple[int, bool]:
        """(contact sensor, touching mask maybe set): the scalars `settle_jit` carries."""
        return self._contact_sensor, self._touch_dirty

    def set_contact_state(self, pose: tuple[float, float, float], sensor: int, dirty: bool) -> None:
        """Take back what a compiled span (`colornav.run.fastloop`) ran the world to: the pose,
        the contact sensor and the touching flag (its arrays it changed in place)."""
        self._pose[0], self._pose[1], self._pose[2] = pose
        self._contact_sensor, self._touch_dirty = int(sensor), bool(dirty)

    def settle_compiled_move(
        self,
        moved: float,
        x: float,
        y: float,
        heading: float,
        win: int,
        count: int,
        qx: float,
        qy: float,
    ) -> StepResult:
        """Finish a step whose turn and `kernels.move` ran in compiled code (the null agents'
        loops, `colornav.reproduce.nullloop`): the pose and the contact resolution, exactly as
        `step` does after its move."""
        found = self._touch_found(x, y, math.radians(heading), win, count, qx, qy)
        return self._settle(moved, x, y, heading, found)

    def step(self, turn_deg: float) -> StepResult:
        """Turn by `turn_deg` (clamped to +-max_turn), then move `speed` forward or, if that would
        make the disc penetrate an object, up to touching it. Then resolve contacts."""
        turn = float(turn_deg)
        if not math.isfinite(turn):
            raise ValueError(f"turn must be finite, got {turn_deg}")
        turn = min(max(turn, -self.max_turn), self.max_turn)
        heading = wrap_deg(self._pose[2] + turn)
        hr = math.radians(heading)
        dx, dy = math.cos(hr), math.sin(hr)
        x, y = float(self._pose[0]), float(self._pose[1])
        if self.kernel == "numba":
            moved, x, y, found = self._move_compiled(x, y, dx, dy, hr)
        else:
            moved, x, y, found = self._move_numpy(x, y, dx, dy, hr)
        return self._settle(moved, x, y, heading, found)

    def _settle(
        self,
        moved: float,
        x: float,
        y: float,
        heading: float,
        found: tuple[NDArray[np.int64], int, int] | None,
    ) -> StepResult:
        """The end of a step: the new pose, then the contact resolution of what it touches."""
        self._pose[0], self._pose[1], self._pose[2] = x, y, heading
        if found is None:
            if self._touch_dirty:  # clearing costs a NumPy call; skip it when already clear
                self._touching[:] = False
                self._touch_dirty = False
            self._contact_sensor = -1
            if moved == self.speed:
                return self._free_step  # immutable: one shared instance for the common case
            return StepResult(-1, -1, 0, False, -1, moved)
        touched, obj, sensor = found
        code = int(self.objects.behaviours[obj])
        collision = code < 0 and not self._touching[obj]
        self._touching[:] = False
        self._touching[touched] = True
        self._touch_dirty = True
        self._contact_sensor = sensor
        captured = -1
        if code > 0:
            captured = obj
            self._alive[obj] = False
            self._touching[obj] = False
            self._edge_active[self._obj_edges[obj] : self._obj_edges[obj + 1]] = False
        return StepResult(obj, sensor, code, collision, captured, moved)


@jit_inline
def settle_jit(
    x: float,
    y: float,
    heading: float,
    win: int,
    count: int,
    qx: float,
    qy: float,
    near: NDArray[np.int64],
    dirty: bool,
    args: tuple[Any, ...],
) -> tuple[int, int, int, bool, int, bool]:
    """`World._touch_found` then `World._settle`'s contact resolution, compiled, after
    `kernels.move` returned (x, y, win, count, qx, qy) at `heading` (degrees): the same tie
    rules and writes to the touching, alive and active-edge arrays (`World._settle_args`).
    Returns (object touched or -1, its sensor or -1, behaviour code, collision, object
    captured or -1, touching flag); the caller keeps the pose and the contact sensor."""
    touching, alive, edge_active, behaviours, edge_obj, obj_edges, n_sensors, fov = args
    if win < 0:
        if dirty:
            touching[:] = False
        return -1, -1, 0, False, -1, False
    rel = math.atan2(qy - y, qx - x) - math.radians(heading)
    sensor = sensors.nearest_sensor_jit(rel, n_sensors, fov)  # the module's: numba's after load
    obj = edge_obj[win]
    code = behaviours[obj]
    collision = code < 0 and not touching[obj]
    touching[:] = False
    for j in range(count):
        touching[edge_obj[near[j]]] = True
    captured = -1
    if code > 0:
        captured = obj
        alive[obj] = False
        touching[obj] = False
        edge_active[obj_edges[obj] : obj_edges[obj + 1]] = False
    return obj, sensor, code, collision, captured, True


@jit_inline
def step_jit(
    t: int,
    pose: tuple[float, float, float],
    turn: float,
    state: tuple[bool, int],
    max_turn: float,
    near: NDArray[np.int64],
    world_args: tuple[Any, ...],
    out: tuple[Any, ...],
) -> tuple[float, float, float, int, int, bool, int]:
    """`World.step(turn)` as iteration `t` of a compiled loop (`colornav.run.fastloop`'s spans,
    `colornav.reproduce.nullloop.walk_all`): `kernels.turn_and_move` then `settle_jit` from
    `pose` (x, y, heading) and `state` = (touching flag, events written so far), with
    `world_args` = (`World._move_args`, `World._settle_args`). Writes row t + 1 of `poses`,
    `moved[t]`, `behaviour[t]` and, when the step touched something, an event row (iteration,
    object, sensor, behaviour, collision, captured) of `out` = (poses, moved, behaviour,
    events). Returns (x, y, heading, contact sensor, behaviour, touching flag, events)."""
    x, y, heading = pose
    dirty, n_events = state
    move_args, settle_args = world_args
    poses, moved, behaviour, events = out
    mv, x, y, heading, win, count, qx, qy = kernels.turn_and_move(
        x, y, heading, turn, max_turn, near, move_args
    )
    obj, sensor, code, collision, captured, dirty = settle_jit(
        x, y, heading, win, count, qx, qy, near, dirty, settle_args
    )
    if obj >= 0:
        row = events[n_events]
        row[0], row[1], row[2], row[3] = t, obj, sensor, code
        row[4], row[5] = 1 if collision else 0, captured
        n_events += 1
    poses[t + 1, 0] = x
    poses[t + 1, 1] = y
    poses[t + 1, 2] = heading
    moved[t] = mv
    behaviour[t] = code
    return x, y, heading, sensor, code, dirty, n_events
