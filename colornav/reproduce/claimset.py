"""The claims of issue 5 as verdicts: claims 1-5 of a variant, the swapped-hue and ablation claims.

`colornav.reproduce.claims` defines the per-seed metrics (`seed_metrics`), the statistics and
`Claim`; this module says which metric each claim of issue 5 uses, its threshold and direction, and
which variant of `colornav.reproduce` it reads (main, swapped, u-frozen, no-proximity, no-colour).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from colornav.reproduce.claims import Claim, make_claim, seed_metrics, share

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


DISCRIMINATION_METRIC = (
    "median over seeds of [(captures+1)/(collisions+1)] trained / the same for the control "
    "(1 for a seed that touches nothing)"
)


def _discrimination_extra(ms: Sequence[dict[str, Any]]) -> dict[str, Any]:
    return {
        "trained": _col(ms, "discrimination_trained"),
        "control": _col(ms, "discrimination_control"),
        "contacts (trained)": _col(ms, "discrimination_contacts"),
    }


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
            DISCRIMINATION_METRIC,
            _col(ms, "discrimination_ratio"),
            5.0,
            ">=",
            extra=_discrimination_extra(ms),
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
            extra=_discrimination_extra(ms),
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


def _nearest_first_pairs(ms: Sequence[dict[str, Any]], captured_only: bool) -> list[float]:
    """1/0 per (seed, two-target arrangement): the first capture was the nearer target; with
    `captured_only`, only the pairs in which anything was captured."""
    return [
        m["spatial"][f"trained:{k[5:]}"]
        for m in ms
        for k, v in m.get("spatial", {}).items()
        if k.startswith("kind:")
        and v == "nearest-first"
        and (m["spatial_any"][k[5:]] or not captured_only)
    ]


def _any_capture_pairs(ms: Sequence[dict[str, Any]]) -> list[float]:
    return [
        float(m["spatial_any"][k[5:]])
        for m in ms
        for k, v in m.get("spatial", {}).items()
        if k.startswith("kind:") and v == "nearest-first"
    ]


def ablation_claims(
    u_frozen: Sequence[dict[str, Any]],
    no_proximity: Sequence[dict[str, Any]],
    no_colour: Sequence[dict[str, Any]],
) -> list[Claim]:
    """Claim 6: each ablation moves its claim towards chance / the control.

    6a is the issue's ablation (PI proximity learning off: u frozen at u(0)), measured as claim
    5 measures it (a seed that captures nothing has not taken the nearer target first).
    6a-distance takes only the distance out of attraction (AR reads its column's mean u, D28)
    and asks whether the preference survives among the pairs with a capture: it tells whether
    u's distance gradient, rather than the nearer target's larger image, carries the choice.
    """
    cs = []

    def preference(cid: str, statement: str, metric: str, ms: Sequence[Any], only: bool) -> None:
        cs.append(
            make_claim(
                cid,
                statement,
                f"{metric}; passes at <= {TOWARDS_CHANCE} (chance {CHANCE})",
                _nearest_first_pairs(ms, captured_only=only),
                TOWARDS_CHANCE,
                "<=",
                stat=share,
                extra={
                    "pairs with any capture": _any_capture_pairs(ms),
                    "alone": _spatial(ms, "trained", "alone"),
                },
            )
        )

    if u_frozen:
        preference(
            "6a",
            "With PI proximity learning off (u frozen at u(0); eq. 10 off), the closer-first "
            "preference of claim 5 falls towards chance",
            "share of (seed, arrangement) pairs whose first capture (learning off) is the "
            "nearer target, as in claim 5 (no capture counts as not nearer-first)",
            u_frozen,
            False,
        )
    if no_proximity:
        preference(
            "6a-distance",
            "With only the distance taken out of attraction (ablation proximity_ar: AR takes "
            "its column's mean u, docs/model.md D28), the closer-first preference falls "
            "towards chance, i.e. the learned proximity code, not the nearer target's larger "
            "image, carries it",
            "share of nearest-first captures among the (seed, arrangement) pairs with a "
            "capture, ablated brain",
            no_proximity,
            True,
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
                extra=_discrimination_extra(no_colour),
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
                _metrics(records.get("u-frozen", [])),
                _metrics(records.get("no-proximity", [])),
                _metrics(records.get("no-colour", [])),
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
