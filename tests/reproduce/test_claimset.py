"""Claim verdicts of issue 5 from hand-made per-seed metrics (colornav.reproduce.claimset)."""

from __future__ import annotations

from typing import Any

import pytest

from colornav.reproduce.claims import discrimination_ratio
from colornav.reproduce.claimset import ablation_claims


def test_discrimination_ratio_by_hand() -> None:
    # (6 + 1) / (2 + 1) against the control's (2 + 1) / (49 + 1): 7/3 / (3/50) = 350/9
    assert discrimination_ratio(6, 2, 2, 49) == pytest.approx(350 / 9)
    # no contact at all: no evidence, the control's own ratio
    assert discrimination_ratio(0, 0, 2, 49) == 1.0
    # a brain that only collides is worse than the control: 1/51 / (3/50)
    assert discrimination_ratio(0, 50, 2, 49) == pytest.approx(50 / 153)


def _spatial_seed(near_first: dict[str, bool | None], alone: dict[str, bool]) -> dict[str, Any]:
    """Metrics of one seed: `near_first` per two-target stage (None: nothing captured)."""
    spatial: dict[str, Any] = {}
    anyc: dict[str, bool] = {}
    for stage, v in near_first.items():
        spatial[f"kind:{stage}"] = "nearest-first"
        spatial[f"trained:{stage}"] = float(bool(v))
        spatial[f"control:{stage}"] = 0.0
        anyc[stage] = v is not None
    for stage, v in alone.items():
        spatial[f"kind:{stage}"] = "alone"
        spatial[f"trained:{stage}"] = float(v)
        spatial[f"control:{stage}"] = 0.0
        anyc[stage] = v
    return {"spatial": spatial, "spatial_any": anyc}


def test_u_frozen_counts_a_seed_without_capture_as_not_nearer_first() -> None:
    blind = [_spatial_seed({"near-left": None, "near-right": None}, {"far": False})] * 4
    (c,) = ablation_claims(blind, [], [])
    assert c.id == "6a" and c.value == 0.0 and c.passed
    assert c.extra["pairs with any capture"] == [0.0] * 8


def test_distance_ablation_looks_only_at_pairs_with_a_capture() -> None:
    seeds = [
        _spatial_seed({"near-left": True, "near-right": None}, {"far": True}),
        _spatial_seed({"near-left": True, "near-right": True}, {"far": True}),
        _spatial_seed({"near-left": False, "near-right": True}, {"far": True}),
    ]
    (c,) = ablation_claims([], seeds, [])
    # 5 pairs with a capture, 4 of them nearer first: 0.8 > 0.65, the preference survives
    assert c.id == "6a-distance"
    assert c.per_seed == [1.0, 1.0, 1.0, 0.0, 1.0]
    assert c.value == pytest.approx(0.8) and not c.passed


def test_colour_ablation_that_touches_nothing_falls_to_the_control() -> None:
    ms = [
        {
            "discrimination_ratio": discrimination_ratio(a, b, 2, 49),
            "discrimination_trained": 1.0,
            "discrimination_control": 0.06,
            "discrimination_contacts": float(a + b),
        }
        for a, b in [(0, 0), (0, 0), (0, 0), (1, 2), (4, 499)]
    ]
    (c,) = ablation_claims([], [], ms)
    assert c.id == "6b" and c.value == 1.0 and c.passed
