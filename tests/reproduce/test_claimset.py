"""The claim layer (issues 5 and 15): statistics worked out by hand, per-seed metrics from a
hand-made record, the pre-registered protocol, and each claim passing and failing on fixed input.

Every number asserted here is derived in the comment beside it, not read off a run.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from colornav.reproduce.claims import (
    FAIL,
    INCONCLUSIVE,
    PASS,
    Claim,
    Null,
    Resampling,
    bootstrap,
    discrimination_ratio,
    make_claim,
    paired_test,
    pooled_share,
    seed_metrics,
    share,
    verdict,
)
from colornav.reproduce.claimset import METRICS, Sources, claims_of_spec, evaluate_claims
from colornav.reproduce.plan import (
    CONTROL,
    METRIC_NEEDS,
    PER_STAGE,
    ClaimSpec,
    LoadedProtocol,
    load_protocol,
)

PROTOCOL = load_protocol()
HOW = Resampling()

# --------------------------------------------------------------------------- statistics


def test_percentile_bootstrap_of_the_median_by_hand() -> None:
    # A resample's median is 1 when at least 3 of its 5 draws are the 1:
    # P = sum_{k>=3} C(5,k) 0.2^k 0.8^(5-k) = 0.0579 > 0.025, so the 2.5th percentile is 1;
    # by symmetry the 97.5th is 100. The point value is the sample's median, 3.
    assert bootstrap([1.0, 2.0, 3.0, 4.0, 100.0]) == (3.0, 1.0, 100.0)
    # every resample of constant data is that constant; one value: nothing to resample
    assert bootstrap([2.0, 2.0]) == (2.0, 2.0, 2.0)
    assert bootstrap([7.0]) == (7.0, 7.0, 7.0)
    assert all(math.isnan(x) for x in bootstrap([]))


def test_percentile_bootstrap_of_a_share_is_a_binomial_quantile() -> None:
    # 20 ones among 40 seeds: a resample's share is Binomial(40, 0.5) / 40.
    # cdf(13) = 0.019 < 0.025 <= cdf(14) = 0.040: the 2.5th percentile is 14/40 = 0.35, and
    # 0.65 by symmetry. The 5th percentile would be 15/40 (cdf(14) = 0.040 < 0.05 <= cdf(15)),
    # so an interval cut at [5, 95] (or at 90% confidence) is told apart.
    v = [0.0] * 20 + [1.0] * 20
    assert bootstrap(v, share) == (0.5, 0.35, 0.65)
    assert bootstrap(v, share, resamples=4000, confidence=0.9)[1] == 0.375


def test_bootstrap_is_seeded_by_its_generator() -> None:
    v = [0.1, 0.4, 2.0, 3.5, 0.2, 1.1, 9.0]
    assert bootstrap(v, share) == bootstrap(v, share)
    a = bootstrap(v, share, rng=np.random.default_rng(1))
    assert a == bootstrap(v, share, rng=np.random.default_rng(1))
    assert bootstrap(v, share, rng=np.random.default_rng(2)) != a  # the mean's interval


def test_bootstrap_keeps_infinite_seeds() -> None:
    # claim 3a: a seed that never seeks counts inf; 2 of 3 such seeds put the median at inf
    value, lo, hi = bootstrap([1.0, math.inf, math.inf])
    assert value == math.inf and hi == math.inf and lo == 1.0


def test_pooled_share_resamples_whole_seeds() -> None:
    # 10 seeds with 2 arrangements each, 5 seeds [1, 1] and 5 [0, 0]. Resampling seeds: the
    # share is Binomial(10, 0.5) / 10, cdf(1) = 0.011 < 0.025 <= cdf(2) = 0.055: [0.2, 0.8].
    # Resampling the 20 (seed, arrangement) pairs as if independent would give
    # Binomial(20, 0.5) / 20: [0.3, 0.7], too narrow.
    groups = [[1.0, 1.0]] * 5 + [[0.0, 0.0]] * 5
    assert pooled_share(groups) == (0.5, 0.2, 0.8)
    # seeds without an outcome carry no information and are left out: two seeds [1] and [0]
    # resample to shares 1, 1/2, 0, so [0, 1]; eight empty seeds beside them change nothing
    # (kept, a resample of only empty seeds would have no share at all)
    assert pooled_share([*groups, []]) == (0.5, 0.2, 0.8)
    assert pooled_share([[1.0], [0.0]] + [[]] * 8) == (0.5, 0.0, 1.0)
    # the pooled share weighs outcomes, not seeds: (2 + 0) / (2 + 1)
    assert pooled_share([[1.0, 1.0], [0.0]])[0] == pytest.approx(2 / 3)
    assert all(math.isnan(x) for x in pooled_share([[], []]))


@pytest.mark.parametrize(
    ("lo", "hi", "threshold", "direction", "want"),
    [
        (0.0, 0.25, 0.25, "<=", PASS),  # the interval may end at the threshold
        (0.0, 0.26, 0.25, "<=", INCONCLUSIVE),
        (0.25, 0.4, 0.25, "<=", INCONCLUSIVE),  # starts at it: not wholly on the other side
        (0.26, 0.4, 0.25, "<=", FAIL),
        (5.0, 9.0, 5.0, ">=", PASS),
        (4.9, 9.0, 5.0, ">=", INCONCLUSIVE),
        (1.0, 5.0, 5.0, ">=", INCONCLUSIVE),
        (1.0, 4.9, 5.0, ">=", FAIL),
        (4.0, math.inf, 3.0, ">=", PASS),
        (4.0, math.inf, 3.0, "<=", FAIL),
        (math.nan, math.nan, 3.0, "<=", INCONCLUSIVE),  # nothing measured
    ],
)
def test_three_way_verdict(
    lo: float, hi: float, threshold: float, direction: str, want: str
) -> None:
    assert verdict(lo, hi, threshold, direction) == want


def test_verdict_needs_a_direction() -> None:
    with pytest.raises(ValueError, match="direction"):
        verdict(0.0, 1.0, 0.5, "<")


def test_paired_tests_by_hand() -> None:
    # Wilcoxon signed-rank, differences 1..5 all positive: the exact two-sided p is
    # 2 * P(W+ = 15) = 2 / 2^5 = 0.0625.
    assert paired_test([2, 4, 6, 8, 10], [1, 2, 3, 4, 5]) == ("wilcoxon", pytest.approx(0.0625))
    # 0/1 outcomes: exact McNemar, 6 discordant seeds all one way: 2 * 0.5^6 = 0.03125
    assert paired_test([1] * 6 + [0, 1], [0] * 6 + [0, 1]) == (
        "mcnemar-exact",
        pytest.approx(0.03125),
    )
    # seeds with equal values (both inf too) are dropped; nothing differs: p = 1
    assert paired_test([1.5, math.inf], [1.5, math.inf]) == ("wilcoxon", 1.0)
    # an inf difference ranks above every finite one: same p as the finite case
    assert paired_test([2, 4, 6, 8, math.inf], [1, 2, 3, 4, 5])[1] == pytest.approx(0.0625)


def test_make_claim_judges_the_interval_not_the_point() -> None:
    # median 0 below 0.25, but the interval [0, 100] crosses it: inconclusive, not passed
    c = make_claim("x", "s", "m", [0.0, 0.0, 0.0, 100.0, 100.0], 0.25, "<=")
    assert c.value == 0.0 and c.verdict == INCONCLUSIVE and not c.passed
    assert c.value_side()
    c = make_claim("x", "s", "m", [0.1] * 5, 0.25, "<=")
    assert (c.verdict, c.passed) == (PASS, True)
    c = make_claim("x", "s", "m", [9.0] * 5, 5.0, ">=")
    assert c.public()["verdict"] == PASS and c.public()["passed"] is True
    c = make_claim("x", "s", "m", [1.0] * 5, 5.0, ">=")
    assert c.verdict == FAIL and not c.value_side()


# --------------------------------------------------------------------------- per-seed metrics


def _row(**kw: Any) -> dict[str, Any]:
    base = {
        "iterations": 1000,
        "collisions": 0,
        "captures": 0,
        "cells_visited": 0,
        "free_cells": 100,
        "capture_order": [],
        "capture_iterations": [],
        "reactive": [],
        # the motion metrics' per-pass keys (colornav.reproduce.metrics_motion.motion_row)
        "travel": 0.9,
        "laps_per_1000": 0.0,
        "full_turn_share": 0.0,
        "sought": [],
        "sought_caused": [],  # claim 3a's counterfactual flags (D43)
        "sight_durations": [10.0],
        "sight_captured": [True],
        "seek_horizon": 286.0,
    }
    return {**base, **kw}


def _record() -> dict[str, Any]:
    """One seed: 3 corridor passes, 1 target pass, and a test in each world."""
    corr = [
        {"scenario": "corridors", "stage": "a", **_row(collisions=10, cells_visited=50)},
        {"scenario": "corridors", "stage": "b", **_row(collisions=7, cells_visited=45)},
        {"scenario": "corridors", "stage": "a", **_row(collisions=2, cells_visited=40)},
    ]
    train = [
        *corr,
        {"scenario": "targets", "stage": "t", **_row(captures=3, reactive=[False, False, True])},
    ]
    targets = {
        "stage": "targets",
        "targets": 7,
        "nearest": "t1",
        "trained": _row(captures=5, collisions=1, capture_iterations=[1, 2, 3, 4, 5]),
        "control": _row(captures=1, collisions=9, capture_iterations=[10]),
    }
    spatial = [
        {
            "stage": "near-left",
            "targets": 2,
            "nearest": "near",
            "trained": _row(capture_order=["near", "far"]),
            "control": _row(capture_order=["far"]),
        },
        {
            "stage": "near-right",
            "targets": 2,
            "nearest": "near",
            "trained": _row(capture_order=[]),
            "control": _row(capture_order=[]),
        },
        {
            "stage": "far-alone",
            "targets": 1,
            "nearest": "far",
            "trained": _row(capture_order=["far"]),
            "control": _row(capture_order=[]),
        },
    ]
    transfer = [{"stage": "room", "trained": _row(collisions=3), "control": _row(collisions=11)}]
    return {
        "seed": 0,
        "train": train,
        "tests": {"targets": [targets], "spatial": spatial, "transfer": transfer},
    }


def test_seed_metrics_of_a_hand_made_record() -> None:
    m = seed_metrics(_record())
    # corridors: first pass 10 / 1000 iterations, last 2 / 1000 (per 1000: 10 and 2)
    assert m["first_pass_collisions_per_1000"] == 10.0
    assert m["last_pass_collisions_per_1000"] == 2.0
    assert m["last_over_first"] == pytest.approx(0.2)
    assert m["first_pass_coverage"] == 0.5 and m["last_pass_coverage"] == 0.4
    # 2 captures before the first reactive one
    assert m["contacts_before_seeking"] == 2.0
    # transfer: (3 + 1) / (11 + 1)
    assert m["transfer_ratio"] == pytest.approx(4 / 12)
    # targets: count ratio (5 + 1) / (1 + 1) = 3; the trained brain took only 5 of 7, so the
    # whole stage counts on both sides: rate ratio 3 as well
    assert m["capture_count_ratio"] == 3.0 and m["capture_ratio"] == 3.0
    # discrimination: (5 + 1) / (1 + 1) over (1 + 1) / (9 + 1) = 3 / 0.2 = 15
    assert m["discrimination_ratio"] == pytest.approx(15.0)
    assert m["discrimination_contacts"] == 6.0
    assert m["spatial"] == {
        "trained:near-left": 1.0,
        "control:near-left": 0.0,
        "kind:near-left": "nearest-first",
        "trained:near-right": 0.0,
        "control:near-right": 0.0,
        "kind:near-right": "nearest-first",
        "trained:far-alone": 1.0,
        "control:far-alone": 0.0,
        "kind:far-alone": "alone",
    }
    assert m["spatial_any"] == {"near-left": True, "near-right": False, "far-alone": True}
    # all 7 targets taken, the last at iteration 499: 500 iterations had a target left, so the
    # rate ratio is (7 + 1) / 500 over the control's (1 + 1) / 1000 = 8 (count ratio 4)
    r = _record()
    times = [10, 20, 30, 40, 50, 60, 499]
    r["tests"]["targets"][0]["trained"] = _row(captures=7, collisions=1, capture_iterations=times)
    m = seed_metrics(r)
    assert m["targets_trained_available_iterations"] == 500.0
    assert m["capture_count_ratio"] == 4.0 and m["capture_ratio"] == pytest.approx(8.0)


def test_discrimination_ratio_by_hand() -> None:
    # (6 + 1) / (2 + 1) against the control's (2 + 1) / (49 + 1): 7/3 / (3/50) = 350/9
    assert discrimination_ratio(6, 2, 2, 49) == pytest.approx(350 / 9)
    # no contact at all: no evidence, the control's own ratio
    assert discrimination_ratio(0, 0, 2, 49) == 1.0
    # a brain that only collides is worse than the control: 1/51 / (3/50)
    assert discrimination_ratio(0, 50, 2, 49) == pytest.approx(50 / 153)


# --------------------------------------------------------------------------- the protocol

# The pre-registered claims: a change here is a change of protocol (new confirmation seeds).
REGISTERED = {
    "1a": ("last_over_first", "main", 0.25, "<="),
    "1b": ("last_pass_collisions", "main", 2.0, "<="),
    # issue 15, motion: 1c, 2, 3a, 3b, 3b-swapped (tests/reproduce/test_motion.py)
    "1c": ("last_pass_travel", "main", 0.6, ">="),
    "2": ("transfer_ratio_covered", "main", 0.5, "<="),
    "3a": ("contacts_per_target", "main", 3.0, "<="),
    "3b": ("seek_speed", "main", 3.0, ">="),
    "3b-swapped": ("seek_speed", "swapped", 3.0, ">="),
    # issue 15, hue: claims 4, 5, 6a, 6b on the hue-only and equal-visual-angle test worlds
    "4": ("hue_contrast", "main", 0.5, ">="),
    "4-inverted": ("hue_contrast_swapped", "main", -0.5, "<="),
    "4-swapped": ("hue_contrast", "swapped", 0.5, ">="),
    "5": ("nearest_first_angle", "main", 0.8, ">="),
    "5-alone": ("alone_captured", "main", 0.8, ">="),
    "6a": ("nearest_first_angle_captured", "no-proximity", 0.65, "<="),
    "6a-distance": ("nearest_first_captured_pairs", "no-proximity", 0.65, "<="),
    "6b": ("hue_contrast_ablated", "no-colour", 0.25, "<="),
    # issue 16, item 3 (tests/reproduce/test_lifelong.py)
    "L1": ("lifelong_worst_after_first", "lifelong", 2.0, "<="),
    "L2": ("lifelong_last_vs_random", "lifelong", 0.2, "<="),
    "L3": ("lifelong_captures_vs_random", "lifelong", 1.5, ">="),
    # issue 15, item 5 (tests/reproduce/test_heldout.py)
    "heldout-avoidance": ("heldout_collision_vs_walk", "main", 0.5, "<="),
    "heldout-seeking": ("heldout_seek_speed", "main", 3.0, ">="),
    **{
        f"heldout-{kind}-{w}": (metric, f"scratch-{w}", threshold, direction)
        for w in ("maze", "hall", "octagon")
        for kind, metric, threshold, direction in (
            ("learning", "last_over_first", 0.25, "<="),
            ("avoidance", "heldout_collision_vs_walk", 0.5, "<="),
            ("seeking", "heldout_seek_speed", 3.0, ">="),
        )
    },
}


def test_shipped_protocol_registers_the_claims() -> None:
    p = PROTOCOL.spec
    got = {c.id: (c.metric, c.variant, c.threshold, c.direction) for c in p.claims}
    assert got == REGISTERED
    assert PROTOCOL.seed_set("tuning") == list(range(40))
    assert PROTOCOL.seed_set("confirmation") == list(range(300, 340))
    assert (p.bootstrap.resamples, p.bootstrap.seed, p.bootstrap.confidence) == (
        4000,
        20240605,
        0.95,
    )
    # each ablation variant carries its ablation
    brains = {k: v.brain.get("ablation") for k, v in p.variants.items()}
    assert brains["u-frozen"] == "proximity_frozen"
    assert brains["no-proximity"] == "proximity_ar"
    assert brains["no-colour"] == "colour"
    assert (
        p.variants["literal"].brain == {"preset": "literal"} and not p.variants["literal"].inherit
    )
    # the corridors-only null never meets a target in training
    assert p.variants["corridors-only"].train == ["../corridors.yaml"]
    assert p.variants["corridors-only"].brain == {} and p.variants["corridors-only"].inherit
    # every claim of the trained brain has at least one null
    assert all(c.nulls for c in p.claims if c.variant == "main")
    assert set(METRICS) == set(METRIC_NEEDS)


# --------------------------------------------------------------------------- each claim

SEEDS = list(range(10))
STAGES = {"nearest-first": ["near-left", "near-right"], "alone": ["far-alone"]}
ANGLE_STAGES = ["equal-left", "equal-right", "larger-left", "larger-right"]


def _fake(metric: str, value: float) -> list[dict[str, Any]]:
    """Per-seed metrics giving `metric` the value `value` in every seed (0/1 for shares)."""
    rows = []
    for s in SEEDS:
        m: dict[str, Any] = {"seed": s}
        if metric == "coverage_ratio":
            m.update(first_pass_coverage=0.5, last_pass_coverage=0.5 * value)
        elif metric == "last_pass_collisions":
            m["last_pass_collisions_per_1000"] = value
        elif METRIC_NEEDS[metric][0] in ("hue", "hue-swapped"):
            # 8 discs of each class in view; 1 + 8 * max(+-value, 0) approached: contrast value
            a, r = 1 + round(8 * max(value, 0.0)), 1 + round(8 * max(-value, 0.0))
            counts = {"seen+": 8, "approached+": a, "seen-": 8, "approached-": r}
            m[METRIC_NEEDS[metric][0]] = {"outcomes": [1.0] * a + [0.0] * r, "counts": counts}
        elif METRIC_NEEDS[metric][0] == "angle":
            m["angle"] = {st: {"nearest": value, "any": True} for st in ANGLE_STAGES}
        elif metric in PER_STAGE or METRIC_NEEDS[metric][1] == "pooled":
            sp: dict[str, Any] = {}
            for kind, names in STAGES.items():
                for st in names:
                    sp.update({f"kind:{st}": kind, f"trained:{st}": value, f"control:{st}": 0.0})
            m["spatial"] = sp
            m["spatial_any"] = {st: True for names in STAGES.values() for st in names}
        else:
            m[metric] = value
        rows.append(m)
    return rows


def _values(spec: ClaimSpec) -> tuple[float, float]:
    """(a value on the claim's side, one on the other side) for every seed."""
    if spec.metric.startswith("hue_contrast"):  # a difference of two shares, in [-1, 1]
        t = spec.threshold
        return (t + 0.25, t - 0.25) if spec.direction == ">=" else (t - 0.25, t + 0.25)
    if METRIC_NEEDS[spec.metric][1] != "median":
        return (1.0, 0.0) if spec.direction == ">=" else (0.0, 1.0)
    t = spec.threshold
    return (t * 2.0, t * 0.5) if spec.direction == ">=" else (t * 0.5, t * 2.0 + 1.0)


def _claims(spec: ClaimSpec, ms: list[dict[str, Any]], **nulls: Any) -> list[Any]:
    src = Sources({}, {})
    src.cache[(spec.variant, "trained")] = ms
    for name in [*spec.nulls, *spec.references]:
        key = (spec.variant, "control") if name == CONTROL else (name, "trained")
        src.cache[key] = nulls.get(name.replace("-", "_"), [])
    return claims_of_spec(spec, src, HOW)


@pytest.mark.parametrize("spec", PROTOCOL.spec.claims, ids=lambda s: s.id)
def test_each_claim_passes_and_fails_on_fixed_input(spec: ClaimSpec) -> None:
    good, bad = _values(spec)
    passing = _claims(spec, _fake(spec.metric, good))
    failing = _claims(spec, _fake(spec.metric, bad))
    assert passing and len(passing) == len(failing)
    assert all(c.verdict == PASS and c.passed for c in passing), [c.public() for c in passing]
    assert all(c.verdict == FAIL and not c.passed for c in failing), [c.public() for c in failing]
    if spec.metric == "nearest_first_angle":  # both sides pooled per condition
        assert [c.id for c in passing] == [f"{spec.group}-equal", f"{spec.group}-larger"]
    elif spec.metric in PER_STAGE:
        kind = "nearest-first" if spec.metric == "nearest_first" else "alone"
        assert [c.id for c in passing] == [f"{spec.group}-{st}" for st in sorted(STAGES[kind])]


def test_a_null_is_measured_with_the_claims_rule_and_paired() -> None:
    # (claim 3b since issue 15 replaced claim 4's ratio; the same median rule, threshold 3)
    (spec,) = [c for c in PROTOCOL.spec.claims if c.id == "3b"]
    # the trained brain 10x the control in every seed; the no-colour null at 1 (fails), the
    # literal null at 8 (passes: the metric would not tell)
    (c,) = _claims(
        spec,
        _fake("seek_speed", 10.0),
        no_colour=_fake("seek_speed", 1.0),
        literal=_fake("seek_speed", 8.0),
    )
    nulls = {n.name: n for n in c.nulls}
    assert nulls["no-colour"].verdict == FAIL and nulls["no-colour"].value == 1.0
    assert nulls["literal"].verdict == PASS
    # 10 seeds, all 9 above the null: Wilcoxon exact p = 2 / 2^10
    assert nulls["no-colour"].test == "wilcoxon"
    assert nulls["no-colour"].p == pytest.approx(2 / 1024)
    assert c.public()["nulls"][0]["name"] == "no-colour"


def test_control_null_reads_the_control_rows() -> None:
    # the spatial world's nearest-first metric (claim 5 before issue 15 moved it to the
    # equal-visual-angle world), with claim 5-alone's nulls
    (alone,) = [c for c in PROTOCOL.spec.claims if c.id == "5-alone"]
    spec = alone.model_copy(update={"id": "5", "metric": "nearest_first"})
    (near_left, _) = _claims(spec, _fake("nearest_first", 1.0), **{CONTROL: []})
    assert not near_left.nulls  # no data: no null, not a made-up one
    records = {"main": [{**_record(), "seed": s} for s in SEEDS]}
    src = Sources(records, {})
    cs = {c.id: c for c in claims_of_spec(spec, src, HOW)}
    # trained: near first in near-left; the control took the far one first: share 0
    assert cs["5-near-left"].value == 1.0
    (control,) = [n for n in cs["5-near-left"].nulls if n.name == CONTROL]
    assert control.value == 0.0 and control.verdict == FAIL
    assert control.test == "mcnemar-exact" and control.p == pytest.approx(2 / 1024)


def test_ablation_claims_resample_seeds_with_their_arrangements() -> None:
    (spec,) = [c for c in PROTOCOL.spec.claims if c.id == "6a-distance"]
    ms = [
        {"seed": 0, **_spatial_seed({"near-left": True, "near-right": None}, {"far": True})},
        {"seed": 1, **_spatial_seed({"near-left": True, "near-right": True}, {"far": True})},
        {"seed": 2, **_spatial_seed({"near-left": False, "near-right": True}, {"far": True})},
    ]
    (c,) = _claims(spec, ms)
    # 5 pairs with a capture, 4 of them nearer first: 0.8; the interval comes from resampling
    # the three seeds: shares of {1, 1, 1/2}-weighted pools, from 1/2 (seed 2 thrice) to 1
    assert c.per_seed == [1.0, 1.0, 1.0, 0.0, 1.0]
    assert c.value == pytest.approx(0.8)
    assert (c.ci_low, c.ci_high) == (0.5, 1.0)


def _spatial_seed(near_first: dict[str, bool | None], alone: dict[str, bool]) -> dict[str, Any]:
    """Metrics of one seed: `near_first` per two-target stage (None: nothing captured)."""
    spatial: dict[str, Any] = {}
    anyc: dict[str, bool] = {}
    for stage, v in near_first.items():
        spatial[f"kind:{stage}"] = "nearest-first"
        spatial[f"trained:{stage}"] = float(bool(v))
        spatial[f"control:{stage}"] = 0.0
        anyc[stage] = v is not None
    for stage, w in alone.items():
        spatial[f"kind:{stage}"] = "alone"
        spatial[f"trained:{stage}"] = float(w)
        spatial[f"control:{stage}"] = 0.0
        anyc[stage] = w
    return {"spatial": spatial, "spatial_any": anyc}


def test_u_frozen_counts_a_seed_without_capture_as_not_nearer_first() -> None:
    # the metric of claim 6a before issue 15 (kept: nearest_first_pairs counts no capture as
    # not nearer-first; the u-frozen brain captures nothing, so 6a now uses no-proximity)
    (d,) = [c for c in PROTOCOL.spec.claims if c.id == "6a-distance"]
    spec = d.model_copy(update={"id": "6a", "metric": "nearest_first_pairs", "variant": "u-frozen"})
    blind = [
        {"seed": s, **_spatial_seed({"near-left": None, "near-right": None}, {"far": False})}
        for s in range(4)
    ]
    (c,) = _claims(spec, blind)
    assert c.id == "6a" and c.value == 0.0 and c.passed
    assert c.extra["pairs with any capture"] == [0.0] * 8


def test_colour_ablation_that_touches_nothing_cannot_pass() -> None:
    # issue 15: the old ratio passed 6b through "touches nothing = 1x"; a seed that approaches
    # no disc now scores 1 (no loss of discrimination shown), so nine such seeds fail; nine
    # seeds approaching one disc of each class in two seen (contrast 0) pass
    (spec,) = [c for c in PROTOCOL.spec.claims if c.id == "6b"]
    seen = {"seen+": 2, "approached+": 0, "seen-": 2, "approached-": 0}
    nothing = [{"seed": s, "hue": {"outcomes": [], "counts": seen}} for s in range(9)]
    (c,) = _claims(spec, nothing)
    assert c.id == "6b" and (c.value, c.ci_low, c.ci_high, c.verdict) == (1.0, 1.0, 1.0, FAIL)
    both = {"seen+": 2, "approached+": 1, "seen-": 2, "approached-": 1}
    alike = [{"seed": s, "hue": {"outcomes": [1.0, 0.0], "counts": both}} for s in range(9)]
    (c,) = _claims(spec, alike)
    assert (c.value, c.verdict) == (0.0, PASS)


def test_evaluate_claims_orders_and_sides_by_side() -> None:
    records = {
        "main": [{**_record(), "seed": s} for s in SEEDS],
        "literal": [{**_record(), "seed": s} for s in SEEDS],
    }
    out = evaluate_claims(records, PROTOCOL)
    ids = [c.id for c in out["main"]]
    # the record has no swapped, u-frozen, no-proximity or no-colour runs: those claims are
    # absent; claim 5's stages sit together, sorted; nor hue or angle tests: claims 4,
    # 4-inverted and claim 5's angle stages are absent too (a metric no seed has gives no claim)
    assert ids == [
        "1a",
        "1b",
        "1c",
        "2",
        "3a",
        "3b",
        "5-far-alone",
    ]
    assert [c.id for c in out["literal"]] == ids
    one = {c.id: c for c in out["main"]}
    assert one["1a"].value == pytest.approx(0.2) and one["1a"].verdict == PASS
    assert {n.name for n in one["1a"].nulls} == {"literal"}
    assert one["1a"].info["variant"] == "main" and one["1a"].info["seeds"] == SEEDS


def test_protocol_hash_is_of_the_file() -> None:
    import hashlib

    text = open(PROTOCOL.path, encoding="utf-8").read()
    assert PROTOCOL.sha256 == hashlib.sha256(text.encode()).hexdigest()
    assert isinstance(PROTOCOL, LoadedProtocol)


def test_coverage_ratio_by_hand() -> None:
    # 0.4 / 0.5 = 0.8; a first pass that covered nothing gives no ratio to keep: 0, not 1
    ms = [
        {"seed": 0, "first_pass_coverage": 0.5, "last_pass_coverage": 0.4},
        {"seed": 1, "first_pass_coverage": 0.0, "last_pass_coverage": 0.3},
    ]
    s = METRICS["coverage_ratio"](ms)
    assert s.per_seed == [pytest.approx(0.8), 0.0] and s.seeds == [0, 1]
    assert s.extra == {"first": [0.5, 0.0], "last": [0.4, 0.3]}


def test_a_null_without_the_events_is_shown_not_measurable() -> None:
    # 6a-distance looks only at arrangements with a capture; a null that captured nothing is
    # run but has nothing to measure: shown as nan and inconclusive, not left out
    (spec,) = [c for c in PROTOCOL.spec.claims if c.id == "6a-distance"]
    seeds = [
        {"seed": s, **_spatial_seed({"near-left": True, "near-right": True}, {"far": True})}
        for s in range(4)
    ]
    blind = [
        {"seed": s, **_spatial_seed({"near-left": None, "near-right": None}, {"far": False})}
        for s in range(4)
    ]
    (c,) = _claims(spec, seeds, no_colour=blind)
    (n,) = [n for n in c.nulls if n.name == "no-colour"]
    assert math.isnan(n.value) and n.verdict == INCONCLUSIVE
    assert n.public()["value"] is None and n.test == ""
    assert [n.name for n in c.nulls] == ["no-colour"]  # corridors-only was not run: left out


def test_last_over_first_shows_no_learning_without_first_pass_collisions() -> None:
    # a brain (or the reactive avoider) that never collides in the first corridor pass has no
    # fall to show: 1 (no learning shown), not 0/0 = 0 (which passed claim 1a; D42)
    rec = _record()
    for p in rec["train"][:3]:
        p["collisions"] = 0
    assert seed_metrics(rec)["last_over_first"] == 1.0
    rec["train"][2]["collisions"] = 4  # none first, some last: worse without bound
    assert seed_metrics(rec)["last_over_first"] == math.inf


def test_a_null_passing_flags_the_metric_except_in_an_ablation_claim() -> None:
    from colornav.reproduce.report import null_passes

    passing = Null("avoider", "a", 0.0, 0.0, 0.0, PASS, [0.0])
    intact = Null("main", "m", 1.0, 1.0, 1.0, FAIL, [1.0])
    c = Claim("1a", "s", "m", 0.1, 0.0, 0.2, 0.25, PASS, "<=", [0.1], nulls=[passing])
    assert null_passes(c)
    c.references = [Null("avoider", "a", 0.0, 0.0, 0.0, PASS, [0.0])]  # a reference: still
    assert null_passes(c)
    c.references = [intact]  # an ablation claim (the intact brain beside it): chance expected
    assert not null_passes(c)


def test_the_report_warns_of_a_passing_null_except_in_an_ablation_claim() -> None:
    from colornav.reproduce.report import _section

    passing = Null("random", "r", 0.4, 0.3, 0.5, PASS, [0.4])
    c = Claim("6a", "s", "m", 0.3, 0.2, 0.4, 0.65, PASS, "<=", [0.3], nulls=[passing])
    text = "\n".join(_section(c, {}, 1))
    assert "cannot tell the ability apart" in text
    c.references = [Null("main", "m", 0.9, 0.8, 1.0, FAIL, [0.9])]
    text = "\n".join(_section(c, {}, 1))
    assert "cannot tell the ability apart" not in text and "ablation claim" in text
