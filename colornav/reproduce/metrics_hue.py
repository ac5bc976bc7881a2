"""Metrics of claims 4, 5, 6a and 6b measured fairly (issue 15, hue).

- **Claim 4 / 6b, `hue_contrast`** (test world scenarios/reproduce/hue-only.yaml: identical
  discs at the same places, stages with attractive discs only and with repulsive discs only,
  recoloured with the trained hues): a disc is *approached* when touched at or after it was
  first in view (`hueworld.views`); per seed, P(approach | in view) of the attractive class minus
  that of the repulsive class, over its stages; median over seeds. A hue-blind brain scores 0
  (same discs, same places), a pure avoider of the repulsive hue only its chance contacts with
  the other (the discs lie off its path), a seeker that avoids up to 1. Touching nothing scores
  0; for claim 6b (a low contrast) such a seed scores 1, against the claim.
- **`hue_contrast_swapped`**: the same contrast (by class) in the same world with the classes'
  hues exchanged at test time: a brain that discriminates by hue follows the hue, so the
  contrast inverts (towards -1).
- P(approach | in view) per hue is recorded beside them (`extra`): approached / seen discs of
  each hue, pooled over seeds.
- **Claim 5, `nearest_first_angle`** (scenarios/reproduce/spatial-angle.yaml: the far target at
  the same visual angle as the near one, and larger): per condition (equal, larger), the pooled
  share of a seed's two arrangements (near target left and right) whose first capture is the
  nearer target, seeds resampled with their arrangements (a brain that always turns one way
  scores 0.5); `chance` beside it is half the share of arrangements with a capture (a brain that
  picks one of the two at random when it captures), and each side's share.
- **Claim 6a, `nearest_first_angle_captured`**: among a seed's arrangements in that world with a
  capture, 1 when the nearer target came first; pooled, seeds resampled with their arrangements;
  chance 0.5. The ablation keeps seeking, so its captures are there to be judged.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np

HUE, HUE_SWAPPED, ANGLE = "hue", "hue-swapped", "angle"  # the test roles these metrics read


def approached(v: dict[str, Any]) -> list[tuple[int, bool]]:
    """(behaviour, approached?) of each disc in view during a pass (`hueworld.views`): approached
    = touched at or after the first iteration it was in view."""
    return [
        (int(b), 0 <= s <= t)
        for b, s, t in zip(v["behaviours"], v["seen"], v["touched"], strict=True)
        if s >= 0
    ]


def hue_outcomes(entries: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """One seed's outcomes in the hue world: 1 per approached disc of the attractive class, 0 per
    approached disc of the repulsive class; and the seen / approached counts per class."""
    out: list[float] = []
    counts = {"seen+": 0, "approached+": 0, "seen-": 0, "approached-": 0}
    for e in entries:
        for b, ok in approached(e["trained"]["views"]):
            sign = "+" if b > 0 else "-"
            counts["seen" + sign] += 1
            counts["approached" + sign] += int(ok)
            if ok:
                out.append(1.0 if b > 0 else 0.0)
    return {"outcomes": out, "counts": counts}


def angle_outcomes(entries: Sequence[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per two-target stage: {"nearest": 1.0 if the first capture was the nearer target,
    "any": whether anything was captured}."""
    out = {}
    for e in entries:
        if e["targets"] < 2:
            continue
        order = e["trained"]["capture_order"]
        out[e["stage"]] = {
            "nearest": float(bool(order) and order[0] == e["nearest"]),
            "any": bool(order),
        }
    return out


def seed_metrics_hue(tests: dict[str, Any]) -> dict[str, Any]:
    """The per-seed numbers of this module's metrics, from one record's tests."""
    m: dict[str, Any] = {}
    for role in (HUE, HUE_SWAPPED):
        if role in tests:
            m[role] = hue_outcomes(tests[role])
    if ANGLE in tests:
        m[ANGLE] = angle_outcomes(tests[ANGLE])
    return m


class Values(NamedTuple):
    """One claim's data from one variant, as `claimset.Series` takes it (claimset wraps it)."""

    seeds: list[int]
    per_seed: list[float]
    groups: list[list[float]] | None
    extra: dict[str, Any]


def _series(seeds: list[int], groups: list[list[float]], extra: dict[str, Any]) -> Values:
    return Values(seeds, [x for g in groups for x in g], groups, extra)


def contrast(counts: dict[str, int]) -> float:
    """P(approach | in view) of the attractive class minus that of the repulsive class (nan
    when a class was never in view)."""
    if not counts["seen+"] or not counts["seen-"]:
        return math.nan
    return counts["approached+"] / counts["seen+"] - counts["approached-"] / counts["seen-"]


def _hue(role: str, nothing: float) -> Callable[[Sequence[dict[str, Any]]], Values]:
    """Per seed, `contrast` in `role`'s world; a seed that approached no disc (or never saw a
    class) scores `nothing`: the value against its claim (0 for a claim that the contrast is
    high, where 0 is also what touching nothing gives; 1 for a claim that it is low), so a
    brain that touches nothing can pass neither."""

    def fn(ms: Sequence[dict[str, Any]]) -> Values:
        rows = [m for m in ms if role in m]
        keys = ("seen+", "approached+", "seen-", "approached-")
        tot = {k: sum(m[role]["counts"][k] for m in rows) for k in keys}
        p = lambda a, s: a / s if s else math.nan  # noqa: E731
        per_seed = []
        for m in rows:
            c = contrast(m[role]["counts"])
            per_seed.append(nothing if not m[role]["outcomes"] or math.isnan(c) else c)
        extra = {
            "P(approach | in view), attractive class": p(tot["approached+"], tot["seen+"]),
            "P(approach | in view), repulsive class": p(tot["approached-"], tot["seen-"]),
            "approached discs per seed": [float(len(m[role]["outcomes"])) for m in rows],
            "chance": 0.0,
        }
        return Values([m["seed"] for m in rows], per_seed, None, extra)

    return fn


def condition(stage: str) -> str:
    """A spatial-angle stage's condition: its name less the side ("equal-left" -> "equal")."""
    head, _, side = stage.rpartition("-")
    return head if head and side in ("left", "right") else stage


def _angle_per_condition(ms: Sequence[dict[str, Any]]) -> dict[str, Values]:
    """{condition: pooled nearest-first outcomes of its stages (both sides), per seed}: a brain
    that always turns one way takes the nearer target first on one side only (0.5)."""
    rows = [m for m in ms if ANGLE in m]
    stages = sorted({st for m in rows for st in m[ANGLE]})
    out = {}
    for cond in sorted({condition(st) for st in stages}):
        mine = [st for st in stages if condition(st) == cond]
        have = [m for m in rows if any(st in m[ANGLE] for st in mine)]
        groups = [[m[ANGLE][st]["nearest"] for st in mine if st in m[ANGLE]] for m in have]
        anyc = [float(m[ANGLE][st]["any"]) for m in have for st in mine if st in m[ANGLE]]
        extra: dict[str, Any] = {
            "chance": 0.5 * float(np.mean(anyc)),
            "share of arrangements with a capture": float(np.mean(anyc)),
        }
        for st in mine:  # each side's share of seeds beside the pooled one
            side = [m[ANGLE][st]["nearest"] for m in have if st in m[ANGLE]]
            extra[f"nearest first, {st}"] = float(np.mean(side))
        out[cond] = _series([m["seed"] for m in have], groups, extra)
    return out


def _angle_captured(ms: Sequence[dict[str, Any]]) -> Values:
    rows = [m for m in ms if ANGLE in m]
    groups = [[v["nearest"] for v in m[ANGLE].values() if v["any"]] for m in rows]
    pairs = [float(v["any"]) for m in rows for v in m[ANGLE].values()]
    extra = {
        "chance": 0.5,
        "share of arrangements with a capture": float(np.mean(pairs)) if pairs else float("nan"),
    }
    return _series([m["seed"] for m in rows], groups, extra)


METRICS_HUE: dict[str, Callable[[Sequence[dict[str, Any]]], Any]] = {
    "hue_contrast": _hue(HUE, 0.0),  # claims 4, 4-swapped: at least a threshold
    "hue_contrast_ablated": _hue(HUE, 1.0),  # claim 6b: at most a threshold
    "hue_contrast_swapped": _hue(HUE_SWAPPED, 0.0),  # claim 4-inverted: at most a (negative) one
    "nearest_first_angle": _angle_per_condition,
    "nearest_first_angle_captured": _angle_captured,
}
