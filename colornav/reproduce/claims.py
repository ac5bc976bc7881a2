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
- **discrimination** (claims 4, 6b): the trained brain's ratio (captures + 1) / (collisions + 1)
  over the control's; a seed whose brain touches nothing in the test counts as 1 (no evidence:
  the control's own ratio; `discrimination_ratio`).
- Every claim's value is the median over seeds (a share of seeds for claim 5, a pooled share of
  (seed, arrangement) outcomes for 6a), with a 95% percentile bootstrap interval over seeds
  (`scipy.stats.bootstrap`, a seed's outcomes resampled together) from a seeded Generator. The
  verdict is three-way by the interval (`verdict`): pass when it lies wholly on the claim's
  side of the threshold, fail when wholly on the other side, inconclusive otherwise.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy import stats
from shapely.geometry.base import BaseGeometry

from colornav.reproduce.metrics_hue import seed_metrics_hue
from colornav.reproduce.metrics_motion import motion_seed_metrics

APPROACH_RADII = 3.0
AR_ANGLE_TOL = 12.0  # degrees: about 1.5 column spacings (25 columns over 180 degrees)
TURN_MIN = 5.0  # degrees: a third of the paper's 15-degree maximum turn per iteration
BOOTSTRAP_RESAMPLES = 4000
BOOTSTRAP_SEED = 20240605
CONFIDENCE = 0.95
PASS, FAIL, INCONCLUSIVE = "pass", "fail", "inconclusive"

FloatArray = NDArray[np.float64]


class Resampling(NamedTuple):
    """How every interval is computed (the protocol's `bootstrap` block)."""

    resamples: int = BOOTSTRAP_RESAMPLES
    seed: int = BOOTSTRAP_SEED
    confidence: float = CONFIDENCE

    def rng(self) -> np.random.Generator:
        """A fresh Generator per interval: the same values always give the same interval."""
        return np.random.default_rng(self.seed)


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


def discrimination_ratio(
    captures: float, collisions: float, c_captures: float, c_collisions: float
) -> float:
    """Claim 4's per-seed value: the attractive:repulsive contact ratio over the control's.

    A brain that touches nothing gives no evidence about which hue it prefers: its value is 1,
    the control's own ratio (no better and no worse). Without this rule the pseudo-event ratio
    (0 + 1) / (0 + 1) = 1 of a brain that circles without a contact, set against a control that
    bounces off walls (say 3 / 50), read as a 17-fold discrimination it never showed.
    """
    if captures + collisions == 0:
        return 1.0
    return ratio(captures, collisions) / ratio(c_captures, c_collisions)


def bootstrap(
    values: Sequence[float],
    stat: Callable[..., Any] | None = None,
    rng: np.random.Generator | None = None,
    resamples: int = BOOTSTRAP_RESAMPLES,
    confidence: float = CONFIDENCE,
) -> tuple[float, float, float]:
    """(statistic, low, high): `stat` with its percentile bootstrap interval over seeds.

    `scipy.stats.bootstrap(method="percentile")`: `resamples` resamples of the seeds with
    replacement, the interval between the (1 - confidence) / 2 and (1 + confidence) / 2
    quantiles of the resampled statistic (2.5th and 97.5th at 95%). The Generator is explicit
    (default: one seeded with BOOTSTRAP_SEED), so the same values give the same interval. One
    value: a degenerate interval (every resample is that value). `stat` defaults to the
    median; `median` and `share` take an `axis`, so scipy evaluates them on all resamples at
    once (the same draws and the same numbers as one resample at a time).
    """
    fn: Callable[..., Any] = median if stat is None else stat
    vectorized = fn in (median, share)
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        return (math.nan, math.nan, math.nan)
    point = float(fn(v))
    if v.size == 1:
        return (point, point, point)
    rng = rng if rng is not None else np.random.default_rng(BOOTSTRAP_SEED)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        # inf per-seed values (claim 3a: no seeking) make numpy warn inside the resampling
        warnings.simplefilter("ignore", RuntimeWarning)
        res = stats.bootstrap(
            (v,),
            fn if vectorized else lambda x: float(fn(x)),
            n_resamples=resamples,
            confidence_level=confidence,
            method="percentile",
            vectorized=vectorized,
            rng=rng,
        )
    ci = res.confidence_interval
    return (point, float(ci.low), float(ci.high))


def pooled_share(
    groups: Sequence[Sequence[float]],
    rng: np.random.Generator | None = None,
    resamples: int = BOOTSTRAP_RESAMPLES,
    confidence: float = CONFIDENCE,
) -> tuple[float, float, float]:
    """(share, low, high) of 1s among all outcomes, resampling whole seeds (clusters).

    `groups[i]` are seed i's 0/1 outcomes (e.g. one per spatial arrangement). The share is the
    pooled one (successes / outcomes over all seeds), and the bootstrap resamples seeds with
    all their outcomes together (a paired bootstrap of (successes, outcomes) per seed): the
    arrangements of one seed share its brain, so they are not independent samples. Seeds
    without any outcome carry no information about the share and are left out.
    """
    kept = [np.asarray(g, dtype=np.float64) for g in groups if len(g)]
    if not kept:
        return (math.nan, math.nan, math.nan)
    hits = np.array([g.sum() for g in kept])
    trials = np.array([float(g.size) for g in kept])
    point = float(hits.sum() / trials.sum())
    if len(kept) == 1:
        return (point, point, point)
    res = stats.bootstrap(
        (hits, trials),
        lambda h, n, axis=-1: np.sum(h, axis=axis) / np.sum(n, axis=axis),
        paired=True,
        n_resamples=resamples,
        confidence_level=confidence,
        method="percentile",
        vectorized=True,
        rng=rng if rng is not None else np.random.default_rng(BOOTSTRAP_SEED),
    )
    ci = res.confidence_interval
    return (point, float(ci.low), float(ci.high))


def verdict(low: float, high: float, threshold: float, direction: str) -> str:
    """ "pass" when the whole interval lies on the claim's side of the threshold, "fail" when it
    lies wholly on the other side, "inconclusive" otherwise (and when nothing was measured).

    The claim's side includes the threshold itself: "<= 0.25" passes with an interval ending at
    0.25, and fails only when the interval starts above it.
    """
    if math.isnan(low) or math.isnan(high):
        return INCONCLUSIVE
    if direction == "<=":
        if high <= threshold:
            return PASS
        return FAIL if low > threshold else INCONCLUSIVE
    if direction == ">=":
        if low >= threshold:
            return PASS
        return FAIL if high < threshold else INCONCLUSIVE
    raise ValueError(f"direction must be '<=' or '>=', got {direction!r}")


def paired_test(a: Sequence[float], b: Sequence[float]) -> tuple[str, float]:
    """(test name, two-sided p) comparing a claim's per-seed values with a null's, seed by seed.

    0/1 outcomes: the exact McNemar test (`scipy.stats.binomtest` on the discordant seeds);
    otherwise the Wilcoxon signed-rank test (`scipy.stats.wilcoxon`) on the differences, seeds
    with equal values dropped (a seed where both are inf counts as equal). p = 1 when no seed
    differs.
    """
    x, y = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    binary = bool(np.isin(x, (0.0, 1.0)).all() and np.isin(y, (0.0, 1.0)).all())
    if binary:
        up, down = int(np.sum(x > y)), int(np.sum(x < y))
        p = stats.binomtest(up, up + down, 0.5).pvalue if up + down else 1.0
        return ("mcnemar-exact", float(p))
    same = (x == y) | (np.isnan(x) & np.isnan(y))
    x, y = x[~same], y[~same]
    if x.size == 0:
        return ("wilcoxon", 1.0)
    # Differences involving inf rank above every finite one: replace them by a finite stand-in
    # larger than any finite difference, with their sign (wilcoxon only uses ranks and signs).
    d = x - y
    finite = np.abs(d[np.isfinite(d)])
    big = (finite.max() if finite.size else 1.0) * 2.0 + 1.0
    d = np.where(np.isfinite(d), d, np.sign(d) * big)
    d = d[~np.isnan(d)]
    if d.size == 0:
        return ("wilcoxon", 1.0)
    return ("wilcoxon", float(stats.wilcoxon(d).pvalue))


def median(v: FloatArray, axis: int = -1) -> Any:
    """The median along `axis` (a float for one sample, an array for a batch of resamples)."""
    return np.median(v, axis=axis)


def share(v: FloatArray, axis: int = -1) -> Any:
    """The share of 1s (the mean) along `axis`."""
    return np.mean(v, axis=axis)


# --------------------------------------------------------------------------- claims


@dataclass
class Null:
    """A claim's metric measured on a brain lacking the ability (or on a reference brain)."""

    name: str
    label: str
    value: float
    ci_low: float
    ci_high: float
    verdict: str
    per_seed: list[float]
    test: str = ""
    p: float = math.nan

    def public(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "label": self.label,
            "value": _num(self.value),
            "ci_low": _num(self.ci_low),
            "ci_high": _num(self.ci_high),
            "verdict": self.verdict,
            "paired_test": self.test,
            "p": _num(self.p),
        }


def _num(x: float) -> float | None:
    return x if math.isfinite(x) else None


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
    verdict: str  # "pass", "fail" or "inconclusive" (`verdict`)
    direction: str  # "<=" or ">="
    per_seed: list[float] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)
    nulls: list[Null] = field(default_factory=list)
    references: list[Null] = field(default_factory=list)
    info: dict[str, Any] = field(default_factory=dict)  # the protocol's fields (paper, worlds)

    def value_side(self) -> bool:
        """Whether the point estimate (not the interval) lies on the claim's side."""
        if not math.isfinite(self.value):
            return False
        return (
            self.value <= self.threshold if self.direction == "<=" else self.value >= self.threshold
        )

    @property
    def passed(self) -> bool:
        """claims.json's older boolean: True exactly when the verdict is "pass"."""
        return self.verdict == PASS

    def public(self) -> dict[str, Any]:
        """The claims.json entry (issue 5's keys, issue 15's verdict and nulls; non-finite
        numbers as null)."""
        return {
            "id": self.id,
            "statement": self.statement,
            "metric": self.metric,
            "value": _num(self.value),
            "ci_low": _num(self.ci_low),
            "ci_high": _num(self.ci_high),
            "threshold": self.threshold,
            "direction": self.direction,
            "verdict": self.verdict,
            "passed": self.passed,
            "nulls": [n.public() for n in self.nulls],
            "references": [n.public() for n in self.references],
            **self.info,
        }


def estimate(
    per_seed: Sequence[float],
    stat: Callable[[FloatArray], float] | None = None,
    groups: Sequence[Sequence[float]] | None = None,
    how: Resampling = Resampling(),
) -> tuple[float, float, float]:
    """The statistic and its interval: pooled over `groups` (one list per seed) when given,
    else `stat` (default: the median) of the per-seed values."""
    if groups is not None:
        return pooled_share(groups, how.rng(), how.resamples, how.confidence)
    if stat is None:
        return bootstrap(
            per_seed, rng=how.rng(), resamples=how.resamples, confidence=how.confidence
        )
    return bootstrap(per_seed, stat, how.rng(), how.resamples, how.confidence)


def make_claim(
    cid: str,
    statement: str,
    metric: str,
    per_seed: Sequence[float],
    threshold: float,
    direction: str,
    stat: Callable[[FloatArray], float] | None = None,
    extra: dict[str, Any] | None = None,
    groups: Sequence[Sequence[float]] | None = None,
    how: Resampling = Resampling(),
) -> Claim:
    """Bootstrap the per-seed values and judge the interval against the threshold (`verdict`)."""
    value, lo, hi = estimate(per_seed, stat, groups, how)
    return Claim(
        cid,
        statement,
        metric,
        value,
        lo,
        hi,
        threshold,
        verdict(lo, hi, threshold, direction),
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
        # no collision in the first pass leaves no fall to show: 1 (no learning shown), not 0
        # (a reactive avoider that never collides passed claim 1a as 0/0 = 0; issue 15, D42)
        "last_over_first": (c_last / c_first)
        if c_first > 0
        else (1.0 if c_last == 0 else math.inf),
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
        m["discrimination_contacts"] = ct + rt
        m["discrimination_ratio"] = discrimination_ratio(ct, rt, cc, rc)
        m["test_reactive_share_trained"] = _share_reactive([e["trained"] for e in t])
        m["test_reactive_share_control"] = _share_reactive([e["control"] for e in t])
    if "lifelong" in tests:
        m.update(_lifelong_metrics(tests["lifelong"][0]))
    m.update(seed_metrics_hue(tests))  # claims 4, 5, 6a, 6b (issue 15, hue)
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
    m.update(motion_seed_metrics(record))  # claims 1c, 2, 3a, 3b (issue 15, motion)
    return m


def _lifelong_metrics(e: dict[str, Any]) -> dict[str, Any]:
    """The lifelong test's numbers: the learner's worst bin after the first (collisions per
    1000), and its last bin's collisions and captures against the random walk's last bin."""
    me, rnd = e["trained"], e["random"]
    width = me["iterations"] / me["bins"]
    coll = [1000.0 * c / width for c in me["collisions"]]
    return {
        "lifelong_collisions_per_1000": coll,
        "lifelong_captures_per_1000": [1000.0 * c / width for c in me["captures"]],
        "lifelong_worst_after_first": max(coll[1:]),
        "lifelong_last_collisions_per_1000": coll[-1],
        "lifelong_random_last_collisions_per_1000": 1000.0 * rnd["collisions"][-1] / width,
        "lifelong_last_vs_random": ratio(me["collisions"][-1], rnd["collisions"][-1]),
        "lifelong_last_captures_per_1000": 1000.0 * me["captures"][-1] / width,
        "lifelong_random_last_captures_per_1000": 1000.0 * rnd["captures"][-1] / width,
        "lifelong_captures_vs_random": ratio(me["captures"][-1], rnd["captures"][-1]),
    }


def _share_reactive(rows: Sequence[dict[str, Any]]) -> float:
    flags = [f for r in rows for f in r["reactive"]]
    return float(np.mean(flags)) if flags else math.nan
