"""The paper's claims as measurable tests (issue 5): per-seed metrics, intervals, verdicts.

Definitions used throughout (docs/reproduction.md repeats them):

- **control**: the untrained brain of the same seed (the very weights training starts from), run
  with learning off. Only the innate repertoire acts: the contact reflexes. With u(0) = 0 its AR
  and RR never fire, so between contacts it drives straight ahead.
- **contacts**: contact *episodes*. A repulsive one is a collision (`Tally.collisions`); an
  attractive one is a capture (a touched target is collected at once).
- **reactive capture** (`reactive_capture`): a capture the learned network steered to. Take the
  contact-free stretch before the capture (after the reflex turn that follows the previous
  contact) and, within it, the final run of iterations in which the target was within sensor
  range of the robot's rim. The capture is reactive when, in that approach, the robot was at
  least `APPROACH_RADII` robot radii from the target's surface (it came from afar, not from a
  bounce next to it) and its heading turned towards the target by at least `TURN_MIN` degrees
  in total, counting only iterations in which an AR neuron of a column looking towards the
  target (within `AR_ANGLE_TOL` degrees of its bearing) was active (the sum of each such turn
  signed by the side the target was on): a turn made only to avoid a wall, or attraction to
  something else, does not count as seeking.
- **contacts before seeking**: attractive contacts during training before the first reactive
  capture (infinite if none occurs).
- **capture rate** (claim 3b): captures per iteration in which a target was left to capture (a
  captured target is gone for the rest of the pass, so a stage whose targets were all taken
  counts up to its last capture; counted over the whole stage, 7 targets in 3000 iterations
  against the control's 2 cap the ratio at 8/3 with the pseudo-event, below the threshold 3
  whatever the brain does).
- Ratios of counts use one pseudo-event on each side, (a + 1) / (b + 1), so a seed with zero
  events on one side gives a finite, conservative (shrunk towards 1) ratio.
- Every claim's value is the median over seeds (a share of seeds for claim 5), with a 95%
  percentile bootstrap interval over seeds from a seeded Generator.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

APPROACH_RADII = 3.0
AR_ANGLE_TOL = 12.0  # degrees: about 1.5 column spacings (25 columns over 180 degrees)
TURN_MIN = 5.0  # degrees: a third of the paper's 15-degree maximum turn per iteration
BOOTSTRAP_RESAMPLES = 4000
BOOTSTRAP_SEED = 20240605

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------- per-capture metric


def reactive_capture(
    poses: FloatArray,
    turns: FloatArray,
    contact: NDArray[np.int8],
    t_capture: int,
    target: BaseGeometry,
    radius: float,
    sensor_range: float,
    attract: tuple[NDArray[np.int64], FloatArray] | None = None,
) -> bool:
    """Whether the capture at step `t_capture` was reactive (see the module docstring).

    `poses` (n + 1, 3) x, y, heading (deg) before each step; `turns` (n,) the turn of each step;
    `contact` (n,) the behaviour code at the end of each step; `attract` = (bits, angles):
    bit k of bits[t] set when AR neuron k was active in step t, angles[k] column k's direction
    (deg). Only steps in which an AR neuron looking towards the target (within
    `AR_ANGLE_TOL` of its bearing) was active count (None: every step), so a turn made to
    avoid a wall, or attraction to something else, is not taken for seeking.
    """
    before = np.flatnonzero(contact[:t_capture] != 0)
    # The step after a contact turns by the reflex, not by the network: start after it.
    start = int(before[-1]) + 2 if before.size else 0
    if start > t_capture:
        return False
    rows = np.arange(start, t_capture + 1)
    pts = shapely.points(poses[rows, 0], poses[rows, 1])
    surface = shapely.distance(target.exterior, pts) - radius
    out = np.flatnonzero(surface > sensor_range)
    if out.size:  # the approach starts once the target is in range for good
        rows, surface = rows[out[-1] + 1 :], surface[out[-1] + 1 :]
    if rows.size == 0 or surface.max() < APPROACH_RADII * radius:
        return False
    c = target.centroid
    bearing = np.degrees(np.arctan2(c.y - poses[rows, 1], c.x - poses[rows, 0])) - poses[rows, 2]
    bearing = (bearing + 180.0) % 360.0 - 180.0
    signed = turns[rows] * np.sign(bearing)
    if attract is not None:
        bits, angles = attract
        near = np.abs(angles[None, :] - bearing[:, None]) <= AR_ANGLE_TOL  # (rows, q)
        on = (bits[rows][:, None] >> np.arange(angles.size)[None, :]) & 1
        signed = np.where((near & (on > 0)).any(axis=1), signed, 0.0)
    towards = float(np.sum(signed))
    return towards >= TURN_MIN


def contacts_before_seeking(passes: Sequence[dict[str, Any]]) -> float:
    """Attractive contacts (captures) before the first reactive capture; inf if there is none."""
    seen = 0
    for p in passes:
        for reactive in p["reactive"]:
            if reactive:
                return float(seen)
            seen += 1
    return math.inf


def ratio(a: float, b: float) -> float:
    """(a + 1) / (b + 1): a count ratio with one pseudo-event on each side."""
    return (a + 1.0) / (b + 1.0)


# --------------------------------------------------------------------------- statistics


def bootstrap(
    values: Sequence[float],
    stat: Callable[[FloatArray], float] = lambda v: float(np.median(v)),
    rng: np.random.Generator | None = None,
    resamples: int = BOOTSTRAP_RESAMPLES,
) -> tuple[float, float, float]:
    """(statistic, 2.5th, 97.5th percentile) of `stat` over seeds resampled with replacement."""
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        return (math.nan, math.nan, math.nan)
    rng = rng if rng is not None else np.random.default_rng(BOOTSTRAP_SEED)
    idx = rng.integers(0, v.size, size=(resamples, v.size))
    boot = np.array([stat(v[i]) for i in idx])
    with np.errstate(invalid="ignore"):
        lo, hi = np.percentile(boot, [2.5, 97.5])
    return (stat(v), float(lo), float(hi))


def share(v: FloatArray) -> float:
    return float(np.mean(v))


# --------------------------------------------------------------------------- claims


@dataclass
class Claim:
    """One tested claim: the claims.json fields plus what the report shows."""

    id: str
    statement: str
    metric: str
    value: float
    ci_low: float
    ci_high: float
    threshold: float
    passed: bool
    direction: str  # "<=" or ">="
    per_seed: list[float] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def public(self) -> dict[str, Any]:
        """The claims.json entry (issue 5's keys; non-finite numbers as null)."""

        def num(x: float) -> float | None:
            return x if math.isfinite(x) else None

        return {
            "id": self.id,
            "statement": self.statement,
            "metric": self.metric,
            "value": num(self.value),
            "ci_low": num(self.ci_low),
            "ci_high": num(self.ci_high),
            "threshold": self.threshold,
            "passed": self.passed,
        }


def make_claim(
    cid: str,
    statement: str,
    metric: str,
    per_seed: Sequence[float],
    threshold: float,
    direction: str,
    stat: Callable[[FloatArray], float] | None = None,
    extra: dict[str, Any] | None = None,
) -> Claim:
    """Bootstrap the per-seed values and compare the statistic with the threshold."""
    value, lo, hi = bootstrap(per_seed, stat) if stat else bootstrap(per_seed)
    ok = value <= threshold if direction == "<=" else value >= threshold
    return Claim(
        cid,
        statement,
        metric,
        value,
        lo,
        hi,
        threshold,
        bool(ok and math.isfinite(value)),
        direction,
        [float(x) for x in per_seed],
        extra or {},
    )


# --------------------------------------------------------------------------- per-seed metrics


def _rate(count: float, iterations: float) -> float:
    return 1000.0 * count / iterations if iterations else 0.0


def _sum(entries: Sequence[dict[str, Any]], who: str, key: str) -> float:
    return float(sum(e[who][key] for e in entries))


def _available(entries: Sequence[dict[str, Any]], who: str) -> float:
    """Iterations in which a target was left to capture, summed over the entries.

    A captured target is removed for the rest of the pass, so once all are taken the capture
    rate is 0 whatever the brain does: a stage whose every target was captured counts up to its
    last capture. (Records without capture times count the whole stage.)
    """
    total = 0.0
    for e in entries:
        row = e[who]
        times = row.get("capture_iterations")
        if times and len(times) >= e.get("targets", math.inf):
            total += float(times[-1] + 1)
        else:
            total += float(row["iterations"])
    return total


def seed_metrics(record: dict[str, Any]) -> dict[str, Any]:
    """Every per-seed number the claims use, from one `run_protocol` record."""
    train = record["train"]
    tests = record["tests"]
    corridor = [p for p in train if p["scenario"] == train[0]["scenario"]]
    first, last = corridor[0], corridor[-1]
    c_first = _rate(first["collisions"], first["iterations"])
    c_last = _rate(last["collisions"], last["iterations"])
    m: dict[str, Any] = {
        "first_pass_collisions_per_1000": c_first,
        "last_pass_collisions_per_1000": c_last,
        "last_over_first": (c_last / c_first)
        if c_first > 0
        else (0.0 if c_last == 0 else math.inf),
        "first_pass_coverage": first["cells_visited"] / max(first["free_cells"], 1),
        "last_pass_coverage": last["cells_visited"] / max(last["free_cells"], 1),
        "corridor_collisions_per_1000": [_rate(p["collisions"], p["iterations"]) for p in corridor],
        "corridor_coverage": [p["cells_visited"] / max(p["free_cells"], 1) for p in corridor],
        "contacts_before_seeking": contacts_before_seeking(train),
        "train_reactive_share": _share_reactive(train),
    }
    if "transfer" in tests:
        t = tests["transfer"]
        it = _sum(t, "trained", "iterations")
        m["transfer_trained_collisions_per_1000"] = _rate(_sum(t, "trained", "collisions"), it)
        m["transfer_control_collisions_per_1000"] = _rate(_sum(t, "control", "collisions"), it)
        m["transfer_ratio"] = ratio(
            _sum(t, "trained", "collisions"), _sum(t, "control", "collisions")
        )
    if "targets" in tests:
        t = tests["targets"]
        it = _sum(t, "trained", "iterations")
        ct, cc = _sum(t, "trained", "captures"), _sum(t, "control", "captures")
        rt, rc = _sum(t, "trained", "collisions"), _sum(t, "control", "collisions")
        m["targets_trained_captures_per_1000"] = _rate(ct, it)
        m["targets_control_captures_per_1000"] = _rate(cc, it)
        m["targets_trained_collisions_per_1000"] = _rate(rt, it)
        m["targets_control_collisions_per_1000"] = _rate(rc, it)
        # Claim 3b compares capture *rates*: per iteration in which a target was left (see
        # _available); with the pseudo-event, as the count ratios.
        at, ac = _available(t, "trained"), _available(t, "control")
        m["targets_trained_available_iterations"] = at
        m["capture_count_ratio"] = ratio(ct, cc)
        m["capture_ratio"] = ((ct + 1.0) / at) / ((cc + 1.0) / ac)
        m["discrimination_trained"] = ratio(ct, rt)
        m["discrimination_control"] = ratio(cc, rc)
        m["discrimination_ratio"] = ratio(ct, rt) / ratio(cc, rc)
        m["test_reactive_share_trained"] = _share_reactive([e["trained"] for e in t])
        m["test_reactive_share_control"] = _share_reactive([e["control"] for e in t])
    if "spatial" in tests:
        spatial: dict[str, Any] = {}
        for e in tests["spatial"]:
            for who in ("trained", "control"):
                order = e[who]["capture_order"]
                if e["targets"] >= 2:
                    ok = bool(order) and order[0] == e["nearest"]
                else:
                    ok = bool(order)
                spatial[f"{who}:{e['stage']}"] = float(ok)
            spatial[f"kind:{e['stage']}"] = "nearest-first" if e["targets"] >= 2 else "alone"
        m["spatial"] = spatial
        m["spatial_any"] = {
            e["stage"]: bool(e["trained"]["capture_order"]) for e in tests["spatial"]
        }
    return m


def _share_reactive(rows: Sequence[dict[str, Any]]) -> float:
    flags = [f for r in rows for f in r["reactive"]]
    return float(np.mean(flags)) if flags else math.nan


# --------------------------------------------------------------------------- the claims of issue 5

NEAR_FIRST = 0.8
CHANCE = 0.5
TOWARDS_CHANCE = 0.65  # claim 6a: at most 15 points above chance
TOWARDS_CONTROL = 2.0  # claim 6b: discrimination within a factor 2 of the control's


def _metrics(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    return [seed_metrics(r) for r in sorted(records, key=lambda r: r["seed"])]


def _col(ms: Sequence[dict[str, Any]], key: str) -> list[float]:
    return [float(m[key]) for m in ms if key in m]


def _spatial(ms: Sequence[dict[str, Any]], who: str, kind: str) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {}
    for m in ms:
        for k, v in m.get("spatial", {}).items():
            if k.startswith("kind:") and v == kind:
                out.setdefault(k[5:], []).append(m["spatial"][f"{who}:{k[5:]}"])
    return out


def claims_of(ms: Sequence[dict[str, Any]], prefix: str = "") -> list[Claim]:
    """Claims 1-5 (and 4's discrimination) of one variant's per-seed metrics."""
    cs: list[Claim] = []
    if not ms:
        return cs

    def add(cid: str, *args: Any, **kw: Any) -> None:
        cs.append(make_claim(prefix + cid, *args, **kw))

    add(
        "1a",
        "Obstacle avoidance is learned: last corridor pass has at most 25% of the first pass's "
        "collisions per 1000 iterations",
        "median over seeds of (collisions/1000, last pass) / (collisions/1000, first pass)",
        _col(ms, "last_over_first"),
        0.25,
        "<=",
        extra={
            "first": _col(ms, "first_pass_collisions_per_1000"),
            "last": _col(ms, "last_pass_collisions_per_1000"),
        },
    )
    add(
        "1b",
        "The last corridor pass has at most 2 collisions per 1000 iterations",
        "median over seeds of collisions per 1000 iterations in the last corridor pass",
        _col(ms, "last_pass_collisions_per_1000"),
        2.0,
        "<=",
    )
    add(
        "1c",
        "The robot keeps travelling through the corridors (no circling in place): the last "
        "pass visits at least half as large a share of the free area as the first pass",
        "median over seeds of coverage(last pass) / coverage(first pass), coverage = "
        "cells_visited / free cells (cells one robot diameter wide)",
        [
            m["last_pass_coverage"] / m["first_pass_coverage"] if m["first_pass_coverage"] else 0.0
            for m in ms
        ],
        0.5,
        ">=",
        extra={
            "first": _col(ms, "first_pass_coverage"),
            "last": _col(ms, "last_pass_coverage"),
        },
    )
    if "transfer_ratio" in ms[0]:
        add(
            "2",
            "Generalisation: in the unseen transfer rooms, learning off, the trained brain has at "
            "most 50% of the control's collisions per 1000 iterations",
            "median over seeds of (collisions trained + 1) / (collisions control + 1) in "
            "transfer.yaml",
            _col(ms, "transfer_ratio"),
            0.5,
            "<=",
            extra={
                "trained": _col(ms, "transfer_trained_collisions_per_1000"),
                "control": _col(ms, "transfer_control_collisions_per_1000"),
            },
        )
    add(
        "3a",
        "Reactive target seeking appears after at most 3 attractive contacts",
        "median over seeds of the attractive contacts during training before the first "
        "reactive capture",
        _col(ms, "contacts_before_seeking"),
        3.0,
        "<=",
    )
    if "capture_ratio" in ms[0]:
        add(
            "3b",
            "After training, learning off, captures per 1000 iterations are at least 3x the "
            "control's (targets world)",
            "median over seeds of [(captures + 1) per iteration with a target left] trained / "
            "the same for the control",
            _col(ms, "capture_ratio"),
            3.0,
            ">=",
            extra={
                "trained": _col(ms, "targets_trained_captures_per_1000"),
                "control": _col(ms, "targets_control_captures_per_1000"),
                "count ratio": _col(ms, "capture_count_ratio"),
            },
        )
        add(
            "4",
            "Object discrimination by hue: the ratio of attractive to repulsive contacts is at "
            "least 5x the control's (targets world, learning off)",
            "median over seeds of [(captures+1)/(collisions+1)] trained / the same for the control",
            _col(ms, "discrimination_ratio"),
            5.0,
            ">=",
            extra={
                "trained": _col(ms, "discrimination_trained"),
                "control": _col(ms, "discrimination_control"),
            },
        )
    for stage, v in _spatial(ms, "trained", "nearest-first").items():
        add(
            f"5-{stage}",
            f"Spatial discrimination ({stage}): the closer target is captured first in at least "
            "80% of seeds (chance 50%)",
            "share of seeds whose first capture (learning off) is the target nearest the start",
            v,
            NEAR_FIRST,
            ">=",
            stat=share,
            extra={"control": _spatial(ms, "control", "nearest-first")[stage]},
        )
    for stage, v in _spatial(ms, "trained", "alone").items():
        add(
            f"5-{stage}",
            f"Spatial discrimination ({stage}): the far target alone, at the same place, is "
            "captured in at least 80% of seeds (a choice, not blindness)",
            "share of seeds capturing the lone target (learning off)",
            v,
            NEAR_FIRST,
            ">=",
            stat=share,
            extra={"control": _spatial(ms, "control", "alone")[stage]},
        )
    return cs


def swapped_claims(ms: Sequence[dict[str, Any]]) -> list[Claim]:
    """Claim 4's second half: the swapped-hue curriculum learns to the same thresholds."""
    if not ms:
        return []
    return [
        make_claim(
            "4-swapped",
            "With the hue meanings swapped (swapped.yaml), discrimination is learned to the same "
            "threshold (at least 5x the control's attractive/repulsive contact ratio)",
            "as claim 4, in the swapped targets world",
            _col(ms, "discrimination_ratio"),
            5.0,
            ">=",
            extra={
                "trained": _col(ms, "discrimination_trained"),
                "control": _col(ms, "discrimination_control"),
            },
        ),
        make_claim(
            "3b-swapped",
            "With the hue meanings swapped, captures per 1000 iterations are at least 3x the "
            "control's",
            "as claim 3b, in the swapped targets world",
            _col(ms, "capture_ratio"),
            3.0,
            ">=",
            extra={
                "trained": _col(ms, "targets_trained_captures_per_1000"),
                "control": _col(ms, "targets_control_captures_per_1000"),
            },
        ),
    ]


def ablation_claims(
    no_proximity: Sequence[dict[str, Any]], no_colour: Sequence[dict[str, Any]]
) -> list[Claim]:
    """Claim 6: each ablation moves its claim towards chance / the control."""
    cs = []
    if no_proximity:
        # The preference among the (seed, arrangement) pairs where something was captured: a
        # brain that captures nothing has no measurable preference (the value is then n/a).
        firsts = [
            m["spatial"][f"trained:{k[5:]}"]
            for m in no_proximity
            for k, v in m.get("spatial", {}).items()
            if k.startswith("kind:") and v == "nearest-first" and m["spatial_any"][k[5:]]
        ]
        anyc = [
            float(m["spatial_any"][k[5:]])
            for m in no_proximity
            for k, v in m.get("spatial", {}).items()
            if k.startswith("kind:") and v == "nearest-first"
        ]
        cs.append(
            make_claim(
                "6a",
                "With the PI proximity code taken out of attraction (ablation proximity_ar: AR "
                "takes its column's mean u, so it carries no distance; u frozen at u(0) = 0 "
                "leaves the brain identical to the control, docs/model.md D28), the closer-first "
                "preference of claim 5 falls towards chance",
                "share of nearest-first captures among the (seed, arrangement) pairs with a "
                f"capture, ablated brain; passes at <= {TOWARDS_CHANCE} (chance {CHANCE})",
                firsts,
                TOWARDS_CHANCE,
                "<=",
                stat=share,
                extra={
                    "pairs with any capture": anyc,
                    "alone": _spatial(no_proximity, "trained", "alone"),
                },
            )
        )
    if no_colour:
        cs.append(
            make_claim(
                "6b",
                "With CI/AR/RR learning off, the hue discrimination of claim 4 falls to the "
                "control",
                f"as claim 4 for the ablated brain; passes at <= {TOWARDS_CONTROL} (control: 1)",
                _col(no_colour, "discrimination_ratio"),
                TOWARDS_CONTROL,
                "<=",
            )
        )
    return cs


def evaluate_claims(records: dict[str, list[dict[str, Any]]]) -> dict[str, list[Claim]]:
    """{"main": claims 1-6, "literal": claims 1-5 of the literal preset} from the job records."""
    main = _metrics(records.get("main", []))
    out = {
        "main": [
            *claims_of(main),
            *swapped_claims(_metrics(records.get("swapped", []))),
            *ablation_claims(
                _metrics(records.get("no-proximity", [])), _metrics(records.get("no-colour", []))
            ),
        ]
    }
    if records.get("literal"):
        out["literal"] = claims_of(_metrics(records["literal"]))
    order = ["1a", "1b", "1c", "2", "3a", "3b", "3b-swapped", "4", "4-swapped", "5", "6a", "6b"]

    def key(c: Claim) -> tuple[int, str]:
        base = c.id if c.id in order else c.id.split("-")[0]
        return (order.index(base) if base in order else len(order), c.id)

    out["main"].sort(key=key)
    return out
