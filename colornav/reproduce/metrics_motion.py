"""Motion metrics of claims 1c, 2, 3a and 3b (issue 15, item 4): measures of the behaviour named.

Per pass (`motion_row`, added to `run_pass`'s row) and per seed (the `claimset` metrics):

- **circling** (shown beside claim 1c): laps per 1000 iterations, |net heading change| / 360
  degrees per 1000 iterations. A robot circling in place at the full turn makes
  1000 * max_turn / 360 laps (about 42 at 15 deg); a lane follower in a loop corridor makes one
  lap per circuit (a few); a bouncer's reflex turns go both ways and cancel. Also reported:
  the share of iterations at the full turn (|heading change| >= `FULL_TURN` * max_turn).
- **travel** (claim 1c): how far the robot gets, not how much it moves: over every window of
  `travel_window` iterations (the time to drive `TRAVEL_RADII` robot radii), the straight-line
  displacement over the path length driven, averaged over windows, a window holding a contact
  counting 0. 1 for a straight run, near 1 for a lane follower (corners cost a little), near 0
  for a circler (it comes back to where it was every lap) and for a bouncer (the literal
  preset ricochets down the corridors, travel 0.92 without the contact rule, 0.06 with it).
- **coverage** (claim 2): free cells visited in the transfer rooms, trained over control. A
  brain circling in a corner avoids collisions by going nowhere: a seed whose coverage ratio is
  below `COVERAGE_MIN` counts its collision ratio as at least 1 (no better than the control),
  so claim 2 needs both fewer collisions and getting around.
- **sight to capture** (claim 3b): per target, the iterations from first sight (the target
  within sensor range of the rim and within the field of view, occlusion ignored) to its
  capture; a target seen and never captured is right-censored at the pass's end. The per-seed
  value is the control's restricted mean time to capture over the trained brain's (Kaplan-Meier,
  `scipy.stats.ecdf` on `CensoredData`, integrated to `SEEK_HORIZON`): how many times faster
  the trained brain takes a target once it has seen it. Captured targets leave the world, but
  time from sight does not depend on how many targets the world holds, so it cannot be capped
  by a count as the capture-rate ratio was.
- **seeking capture** (claim 3a): a capture is *sought* when, in the contact-free approach from
  the target's first sight, driving straight on would have missed it (the target's surface does
  not cross the robot's straight path within sensor range) and the robot turned towards it by at
  least `SEEK_TURN_MIN` degrees more than its habitual turning predicts (its mean signed turn
  over the pass times the approach's length, signed by the target's side): a straight driver
  that hits what lies ahead, and a circler whose constant turn sweeps over a target, are not
  seeking. That geometric test alone took the hue-blind avoider's turn away from a wall onto a
  target, and a hue-blind circler's slowing sweep, for seeking (docs/model.md D43), so a capture
  counts as sought (`sought_caused`) only when the counterfactual replay of
  `colornav.reproduce.counterfactual` also says the target caused it: the same driver from the
  same state at first sight, with that target removed, does not get to its place in the same
  time. Contacts per target: per target id, the captures of that target during training
  before its first sought capture (inf if never); the seed's value is their median, and inf
  when the seed's very first capture was already sought (no onset through contacts).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy import stats
from shapely.geometry.base import BaseGeometry

FULL_TURN = 0.95  # share of max_turn counted as a full turn (the clamp itself is exact)
TRAVEL_RADII = 20.0  # the travel window: time to drive 20 robot radii (10 diameters)
SEEK_TURN_MIN = 15.0  # degrees beyond habit: one full turn's worth, 3x the old TURN_MIN
SEEK_HORIZON_RANGES = 10.0  # 3b horizon: time to drive 10 sensor ranges
COVERAGE_MIN = 0.5  # claim 2: the trained brain must visit at least half the control's cells

FloatArray = NDArray[np.float64]


class Body(NamedTuple):
    """What the motion metrics need to know of the robot (from `World`)."""

    radius: float
    speed: float
    max_turn: float
    sensor_range: float
    fov: float


def body_of(world: Any) -> Body:
    return Body(world.radius, world.speed, world.max_turn, world.range, world.fov)


# --------------------------------------------------------------------------- 1c: circling, travel


def heading_steps(heading: FloatArray) -> FloatArray:
    """Each iteration's heading change in degrees, wrapped to [-180, 180)."""
    return (np.diff(np.asarray(heading, dtype=np.float64)) + 180.0) % 360.0 - 180.0


def laps_per_1000(heading: FloatArray) -> float:
    """|net heading change| / 360 degrees, per 1000 iterations (0 for fewer than 2 poses)."""
    dh = heading_steps(heading)
    return abs(float(dh.sum())) / 360.0 * 1000.0 / dh.size if dh.size else 0.0


def full_turn_share(heading: FloatArray, max_turn: float) -> float:
    """Share of iterations whose heading change is at least FULL_TURN * max_turn."""
    dh = heading_steps(heading)
    return float(np.mean(np.abs(dh) >= FULL_TURN * max_turn)) if dh.size else 0.0


def travel_window(body: Body) -> int:
    return max(2, math.ceil(TRAVEL_RADII * body.radius / body.speed))


def travel(
    x: FloatArray, y: FloatArray, window: int, contact: NDArray[np.int8] | None = None
) -> float:
    """Mean over windows of `window` iterations of displacement / path length (0 if none).

    With `contact` (each iteration's behaviour code, 0 = no contact) a window holding a contact
    counts 0: travel is contact-free travel, so a bouncer that ricochets down a corridor does
    not pass for a lane follower."""
    p = np.stack([np.asarray(x, np.float64), np.asarray(y, np.float64)], axis=1)
    if p.shape[0] <= window:
        return 0.0
    step = np.hypot(*np.diff(p, axis=0).T)
    path = np.concatenate([[0.0], np.cumsum(step)])
    length = path[window:] - path[:-window]
    disp = np.hypot(*(p[window:] - p[:-window]).T)
    ratio = np.divide(disp, length, out=np.zeros_like(disp), where=length > 0)
    if contact is not None:
        hits = np.concatenate([[0], np.cumsum(np.asarray(contact) != 0)])
        # window t spans iterations t .. t + window - 1 (poses t .. t + window)
        ratio = np.where(hits[window:] - hits[:-window] > 0, 0.0, ratio)
    return float(np.mean(ratio))


# --------------------------------------------------------------------------- 3a, 3b: sight


def in_view(poses: FloatArray, target: BaseGeometry, body: Body) -> NDArray[np.bool_]:
    """(n + 1,) whether the target was within range of the rim and within the field of view.

    The distance (shapely, the costly part) is measured only at the poses whose bearing is in
    the field of view: elementwise, so the same booleans as measuring it at every pose."""
    c = target.centroid
    bearing = _bearing(poses, c.x, c.y)
    out = np.abs(bearing) <= body.fov / 2.0
    ahead = np.flatnonzero(out)
    if ahead.size:
        pts = shapely.points(poses[ahead, 0], poses[ahead, 1])
        surface = shapely.distance(target, pts) - body.radius
        out[ahead] = surface <= body.sensor_range
    return np.asarray(out)


VIEW_BLOCK = 256  # poses per `in_view` call in `first_in_view`


def first_in_view(poses: FloatArray, target: BaseGeometry, body: Body) -> int:
    """The first pose at which the target is `in_view` (-1: never), looked for a block of poses
    at a time: most targets come into view early in a pass and the test is elementwise per
    pose, so the blocks give the first index of the whole-pass call for a fraction of its
    distance measurements (as `colornav.reproduce.hueworld.first_in_view`)."""
    for start in range(0, poses.shape[0], VIEW_BLOCK):
        hit = np.flatnonzero(in_view(poses[start : start + VIEW_BLOCK], target, body))
        if hit.size:
            return start + int(hit[0])
    return -1


def _bearing(poses: FloatArray, cx: float, cy: float) -> FloatArray:
    b = np.degrees(np.arctan2(cy - poses[:, 1], cx - poses[:, 0])) - poses[:, 2]
    return np.asarray((b + 180.0) % 360.0 - 180.0)


class Sight(NamedTuple):
    """Per target seen in a pass: iterations from first sight to capture, and whether captured
    (False: censored at the pass's end)."""

    durations: list[int]
    captured: list[bool]


def sight_to_capture(
    poses: FloatArray,
    targets: Sequence[tuple[BaseGeometry, int | None]],
    body: Body,
) -> Sight:
    """`targets`: (geometry, capture iteration or None) per attractive object. A target captured
    without ever being in view counts from its capture (duration 1)."""
    n = poses.shape[0] - 1
    durations, captured = [], []
    for geom, t_cap in targets:
        k = first_in_view(poses[:n], geom, body)
        first = k if k >= 0 else None
        if t_cap is not None:
            first = t_cap if first is None else min(first, t_cap)
            durations.append(t_cap - first + 1)
            captured.append(True)
        elif first is not None:
            durations.append(n - first)
            captured.append(False)
    return Sight(durations, captured)


def seek_horizon(body: Body) -> float:
    return SEEK_HORIZON_RANGES * body.sensor_range / body.speed


def restricted_mean(durations: Sequence[float], captured: Sequence[bool], horizon: float) -> float:
    """Restricted mean time to capture up to `horizon`: the area under the Kaplan-Meier
    survival curve (`scipy.stats.ecdf` on `CensoredData`) from 0 to `horizon`. Nothing seen:
    `horizon` (no capture within it: the slowest possible)."""
    d = np.asarray(durations, dtype=np.float64)
    c = np.asarray(captured, dtype=bool)
    if d.size == 0:
        return float(horizon)
    if not c.any():  # no capture: the survival curve stays at 1
        return float(horizon)
    data = stats.CensoredData(uncensored=d[c], right=d[~c])
    sf = stats.ecdf(data).sf
    ts = np.concatenate([[0.0], sf.quantiles[sf.quantiles < horizon], [horizon]])
    s = np.concatenate([[1.0], sf.evaluate(ts[1:-1])])
    return float(np.sum(s * np.diff(ts)))


def seek_speed(
    trained: tuple[Sequence[float], Sequence[bool]],
    control: tuple[Sequence[float], Sequence[bool]],
    horizon: float,
) -> float:
    """Claim 3b's per-seed value: control's restricted mean time to capture / trained's."""
    return restricted_mean(*control, horizon) / restricted_mean(*trained, horizon)


def sought_capture(
    poses: FloatArray,
    contact: NDArray[np.int8],
    t_capture: int,
    target: BaseGeometry,
    body: Body,
    habit: float,
) -> bool:
    """Whether the capture at step `t_capture` was sought (see the module docstring); `habit`
    is the pass's mean heading change per iteration (deg, signed: + = left)."""
    t0 = approach_start(poses, contact, t_capture, target, body)
    if t0 is None:
        return False
    if _straight_hits(poses[t0], target, body):
        return False  # driving straight on would have hit it: no steering needed
    c = target.centroid
    side = np.sign(_bearing(poses[t0 : t0 + 1], c.x, c.y)[0])
    turned = float(heading_steps(poses[t0 : t_capture + 1, 2]).sum()) * side
    expected = habit * (t_capture - t0) * side
    return bool(turned - expected >= SEEK_TURN_MIN)


def approach_start(
    poses: FloatArray,
    contact: NDArray[np.int8],
    t_capture: int,
    target: BaseGeometry,
    body: Body,
) -> int | None:
    """The iteration of the target's first sight in the contact-free stretch before the capture
    at `t_capture` (after the reflex step of the last contact); None if it was never in view
    there or only at the capture itself."""
    before = np.flatnonzero(contact[:t_capture] != 0)
    start = int(before[-1]) + 2 if before.size else 0  # after the reflex step of a contact
    if start > t_capture:
        return None
    seen = first_in_view(poses[start : t_capture + 1], target, body)
    if seen < 0:
        return None
    t0 = start + seen
    return t0 if t0 < t_capture else None


def _straight_hits(pose: FloatArray, target: BaseGeometry, body: Body) -> bool:
    """Whether the robot's disc, driven straight on from `pose` for range + radius, touches the
    target."""
    x, y, h = (float(v) for v in pose)
    reach = body.sensor_range + body.radius
    end = (x + reach * math.cos(math.radians(h)), y + reach * math.sin(math.radians(h)))
    swept = shapely.LineString([(x, y), end]).buffer(body.radius)
    return bool(swept.intersects(target))


def transfer_ratio_covered(collision_ratio: float, coverage_ratio: float) -> float:
    """Claim 2's per-seed value: the collision ratio, at least 1 when the trained brain visited
    fewer than COVERAGE_MIN of the control's cells (it avoided collisions by going nowhere)."""
    if coverage_ratio < COVERAGE_MIN:
        return max(collision_ratio, 1.0)
    return collision_ratio


def contacts_per_target(passes: Sequence[dict[str, Any]], key: str = "sought_caused") -> float:
    """Claim 3a's per-seed value (D43): the median over target ids of the captures of that
    target before its first sought capture, `key` naming the passes' sought flags
    (`sought_caused`: the geometric test and the counterfactual replay). inf for a target never
    sought; inf when no target was captured; and inf when the seed's very first capture of
    training was already sought: seeking that was there before any target was touched did not
    appear through contacts, so the seed cannot show the claim (a null that "seeks" from the
    start by accident scores inf, not 0)."""
    seen: dict[str, int] = {}
    first: dict[str, float] = {}
    flags = [
        (tid, bool(f))
        for p in passes
        for tid, f in zip(p.get("capture_order", []), p.get(key, []), strict=False)
    ]
    if flags and flags[0][1]:
        return math.inf  # sought before any contact with a target: no onset to count
    for tid, sought in flags:
        if tid in first:
            continue
        if sought:
            first[tid] = float(seen.get(tid, 0))
        else:
            seen[tid] = seen.get(tid, 0) + 1
    counts = [first.get(t, math.inf) for t in set(seen) | set(first)]
    return float(np.median(counts)) if counts else math.inf


# --------------------------------------------------------------------------- per pass


def motion_row(
    poses: FloatArray,
    contact: NDArray[np.int8],
    captures: Sequence[tuple[int, int]],
    world: Any,
) -> dict[str, Any]:
    """The keys `run_pass` adds to its row: circling, travel, sight-to-capture, sought flags."""
    body = body_of(world)
    objs = world.objects
    dh = heading_steps(poses[:, 2])
    habit = float(dh.mean()) if dh.size else 0.0
    taken = {k: t for t, k in captures}
    targets = [
        (objs.geoms[k], taken.get(k)) for k in range(len(objs.ids)) if objs.behaviours[k] > 0
    ]
    sight = sight_to_capture(poses, targets, body)
    return {
        "laps_per_1000": laps_per_1000(poses[:, 2]),
        "full_turn_share": full_turn_share(poses[:, 2], body.max_turn),
        "travel": travel(poses[:, 0], poses[:, 1], travel_window(body), contact),
        "sight_durations": sight.durations,
        "sight_captured": sight.captured,
        "seek_horizon": seek_horizon(body),
        "sought": [
            sought_capture(poses, contact, t, objs.geoms[k], body, habit) for t, k in captures
        ],
    }


# --------------------------------------------------------------------------- per seed


def sight_pool(entries: Sequence[dict[str, Any]], who: str) -> tuple[list[float], list[bool]]:
    """Every target sighting of `who` over the entries: time to capture (or censoring), taken."""
    d = [float(x) for e in entries for x in e[who].get("sight_durations", [])]
    c = [bool(x) for e in entries for x in e[who].get("sight_captured", [])]
    return d, c


def motion_seed_metrics(record: dict[str, Any]) -> dict[str, Any]:
    """The per-seed numbers of the motion claims from one `run_protocol` record (keys absent
    when the record predates them)."""
    train, tests = record["train"], record["tests"]
    corridor = [p for p in train if p["scenario"] == train[0]["scenario"]]
    m: dict[str, Any] = {}
    first, last = corridor[0], corridor[-1]
    if "travel" in last:
        m["first_pass_travel"] = float(first["travel"])
        m["last_pass_travel"] = float(last["travel"])
        m["first_pass_laps_per_1000"] = float(first["laps_per_1000"])
        m["last_pass_laps_per_1000"] = float(last["laps_per_1000"])
        m["last_pass_full_turn_share"] = float(last["full_turn_share"])
    if any("sought_caused" in p for p in train):  # D43; a record without it has no 3a value
        m["contacts_per_target"] = contacts_per_target(train)
        flags = [f for p in train for f in p.get("sought_caused", [])]
        m["train_sought_share"] = float(np.mean(flags)) if flags else math.nan
        geometric = [f for p in train for f in p.get("sought", [])]
        m["train_sought_geometric_share"] = float(np.mean(geometric)) if geometric else math.nan
        m["contacts_per_target_geometric"] = contacts_per_target(train, "sought")
    if "transfer" in tests:
        t = tests["transfer"]
        cells = {w: float(sum(e[w]["cells_visited"] for e in t)) for w in ("trained", "control")}
        free = float(sum(max(e["trained"]["free_cells"], 1) for e in t))
        m["transfer_coverage_trained"] = cells["trained"] / free
        m["transfer_coverage_control"] = cells["control"] / free
        # cells are counts in the hundreds: the pseudo-event only guards a control that never
        # moved
        m["transfer_coverage_ratio"] = (cells["trained"] + 1.0) / (cells["control"] + 1.0)
        hits = {w: float(sum(e[w]["collisions"] for e in t)) for w in ("trained", "control")}
        m["transfer_ratio_covered"] = transfer_ratio_covered(
            (hits["trained"] + 1.0) / (hits["control"] + 1.0), m["transfer_coverage_ratio"]
        )
        m["transfer_travel_trained"] = float(np.mean([e["trained"].get("travel", 0.0) for e in t]))
    if "targets" in tests and any("sight_durations" in e["trained"] for e in tests["targets"]):
        t = tests["targets"]
        horizon = float(t[0]["trained"]["seek_horizon"])
        tr, co = sight_pool(t, "trained"), sight_pool(t, "control")
        m["seek_rmst_trained"] = restricted_mean(*tr, horizon)
        m["seek_rmst_control"] = restricted_mean(*co, horizon)
        m["seek_speed"] = seek_speed(tr, co, horizon)
        m["seek_seen_trained"] = float(len(tr[0]))
        m["seek_seen_control"] = float(len(co[0]))
    return m
