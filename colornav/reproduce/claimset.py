"""The protocol's claims as verdicts, each beside its nulls (issues 5 and 15).

`colornav.reproduce.claims` defines the per-seed metrics (`seed_metrics`), the statistics and
`Claim`; `colornav.reproduce.plan` reads the protocol (which claim reads which metric of which
variant, its threshold, direction and nulls). This module computes each metric by name
(`METRICS`), builds the claims of a protocol from the job records (`evaluate_claims`) and measures
every claim's metric on its nulls and references with the same statistic and verdict rule, with
a paired test against the claim's own per-seed values (same seeds).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from colornav.reproduce.claims import (
    Claim,
    Null,
    Resampling,
    estimate,
    make_claim,
    paired_test,
    seed_metrics,
    share,
    verdict,
)
from colornav.reproduce.metrics_heldout import heldout_seed_metrics
from colornav.reproduce.metrics_hue import METRICS_HUE, Values
from colornav.reproduce.plan import CONTROL, METRIC_NEEDS, PER_STAGE, ClaimSpec, LoadedProtocol

CONTROL_LABEL = "untrained control (the same seed's initial brain, learning off)"

Metrics = Sequence[dict[str, Any]]  # per-seed metrics of one variant, sorted by seed


@dataclass
class Series:
    """One claim's data from one variant: per-seed values (or per-seed 0/1 outcome groups)."""

    seeds: list[int]
    per_seed: list[float]
    groups: list[list[float]] | None = None  # pooled metrics: one list of outcomes per seed
    extra: dict[str, Any] = field(default_factory=dict)

    def by_seed(self) -> dict[int, float]:
        """One number per seed for paired tests (a group's mean; nan for an empty group)."""
        if self.groups is None:
            return dict(zip(self.seeds, self.per_seed, strict=True))
        return {
            s: (float(np.mean(g)) if g else math.nan)
            for s, g in zip(self.seeds, self.groups, strict=True)
        }


def _col(ms: Metrics, key: str) -> Series:
    rows = [m for m in ms if key in m]
    return Series([m["seed"] for m in rows], [float(m[key]) for m in rows])


def _with(s: Series, **extra: Any) -> Series:
    s.extra = extra
    return s


def _cols(ms: Metrics, *keys: str) -> list[float]:
    return [float(m[k]) for m in ms for k in keys if k in m]


def _coverage_ratio(ms: Metrics) -> Series:
    vals = [
        m["last_pass_coverage"] / m["first_pass_coverage"] if m["first_pass_coverage"] else 0.0
        for m in ms
    ]
    return Series(
        [m["seed"] for m in ms],
        vals,
        extra={"first": _cols(ms, "first_pass_coverage"), "last": _cols(ms, "last_pass_coverage")},
    )


def _discrimination_extra(ms: Metrics) -> dict[str, Any]:
    return {
        "trained": _cols(ms, "discrimination_trained"),
        "control": _cols(ms, "discrimination_control"),
        "contacts (trained)": _cols(ms, "discrimination_contacts"),
    }


def _stages(ms: Metrics, kind: str) -> list[str]:
    out: set[str] = set()
    for m in ms:
        out.update(
            k[5:] for k, v in m.get("spatial", {}).items() if k.startswith("kind:") and v == kind
        )
    return sorted(out)


def _spatial(ms: Metrics, who: str, kind: str) -> dict[str, list[float]]:
    return {
        st: [m["spatial"][f"{who}:{st}"] for m in ms if f"{who}:{st}" in m.get("spatial", {})]
        for st in _stages(ms, kind)
    }


def _per_stage(kind: str) -> Callable[[Metrics], dict[str, Series]]:
    def fn(ms: Metrics) -> dict[str, Series]:
        out = {}
        for st in _stages(ms, kind):
            rows = [m for m in ms if f"trained:{st}" in m.get("spatial", {})]
            out[st] = Series(
                [m["seed"] for m in rows],
                [float(m["spatial"][f"trained:{st}"]) for m in rows],
                extra={"control": [float(m["spatial"][f"control:{st}"]) for m in rows]},
            )
        return out

    return fn


def _pairs(captured_only: bool) -> Callable[[Metrics], Series]:
    """Per seed, its two-target arrangements' 1/0 (first capture was the nearer target); with
    `captured_only`, only the arrangements in which anything was captured."""

    def fn(ms: Metrics) -> Series:
        groups = []
        for m in ms:
            sp, anyc = m.get("spatial", {}), m.get("spatial_any", {})
            stages = sorted(
                k[5:] for k, v in sp.items() if k.startswith("kind:") and v == "nearest-first"
            )
            groups.append(
                [sp[f"trained:{st}"] for st in stages if anyc.get(st) or not captured_only]
            )
        pairs_any = [
            float(m["spatial_any"][k[5:]])
            for m in ms
            for k, v in m.get("spatial", {}).items()
            if k.startswith("kind:") and v == "nearest-first"
        ]
        return Series(
            [m["seed"] for m in ms],
            [x for g in groups for x in g],
            groups,
            extra={"pairs with any capture": pairs_any, "alone": _spatial(ms, "trained", "alone")},
        )

    return fn


# name -> per-seed values of a variant (METRIC_NEEDS in colornav.reproduce.plan says what part
# of the record each reads and which statistic summarises it)
METRICS: dict[str, Callable[[Metrics], Any]] = {
    "last_over_first": lambda ms: _with(
        _col(ms, "last_over_first"),
        first=_cols(ms, "first_pass_collisions_per_1000"),
        last=_cols(ms, "last_pass_collisions_per_1000"),
    ),
    "last_pass_collisions": lambda ms: _col(ms, "last_pass_collisions_per_1000"),
    "coverage_ratio": _coverage_ratio,
    "contacts_before_seeking": lambda ms: _col(ms, "contacts_before_seeking"),
    "transfer_ratio": lambda ms: _with(
        _col(ms, "transfer_ratio"),
        trained=_cols(ms, "transfer_trained_collisions_per_1000"),
        control=_cols(ms, "transfer_control_collisions_per_1000"),
    ),
    "capture_ratio": lambda ms: _with(
        _col(ms, "capture_ratio"),
        trained=_cols(ms, "targets_trained_captures_per_1000"),
        control=_cols(ms, "targets_control_captures_per_1000"),
        **{"count ratio": _cols(ms, "capture_count_ratio")},
    ),
    "discrimination_ratio": lambda ms: _with(
        _col(ms, "discrimination_ratio"), **_discrimination_extra(ms)
    ),
    "nearest_first": _per_stage("nearest-first"),
    "alone_captured": _per_stage("alone"),
    "nearest_first_pairs": _pairs(captured_only=False),
    "nearest_first_captured_pairs": _pairs(captured_only=True),
    "lifelong_worst_after_first": lambda ms: _with(
        _col(ms, "lifelong_worst_after_first"),
        last=_cols(ms, "lifelong_last_collisions_per_1000"),
    ),
    "lifelong_last_vs_random": lambda ms: _with(
        _col(ms, "lifelong_last_vs_random"),
        last=_cols(ms, "lifelong_last_collisions_per_1000"),
        random=_cols(ms, "lifelong_random_last_collisions_per_1000"),
    ),
    "lifelong_captures_vs_random": lambda ms: _with(
        _col(ms, "lifelong_captures_vs_random"),
        last=_cols(ms, "lifelong_last_captures_per_1000"),
        random=_cols(ms, "lifelong_random_last_captures_per_1000"),
    ),
    # issue 15, item 5: the held-out worlds (colornav.reproduce.metrics_heldout)
    "heldout_collision_ratio": lambda ms: _with(
        _col(ms, "heldout_collision_ratio"),
        trained=_cols(ms, "heldout_trained_collisions_per_1000"),
        control=_cols(ms, "heldout_control_collisions_per_1000"),
    ),
    # issue 15, held-out avoidance (D44): against the seed's random walk in the same worlds
    "heldout_collision_vs_walk": lambda ms: _with(
        _col(ms, "heldout_collision_vs_walk"),
        trained=_cols(ms, "heldout_trained_collisions_per_1000"),
        **{"random walk": _cols(ms, "heldout_walk_collisions_per_1000")},
        control=_cols(ms, "heldout_control_collisions_per_1000"),
        **{"vs control (old)": _cols(ms, "heldout_collision_ratio")},
    ),
    "heldout_seek_speed": lambda ms: _with(
        _col(ms, "heldout_seek_speed"),
        trained=_cols(ms, "heldout_seek_rmst_trained"),
        control=_cols(ms, "heldout_seek_rmst_control"),
        **{"capture ratio (old)": _cols(ms, "heldout_capture_ratio")},
    ),
    "heldout_capture_ratio": lambda ms: _with(
        _col(ms, "heldout_capture_ratio"),
        trained=_cols(ms, "heldout_trained_captures_per_1000"),
        control=_cols(ms, "heldout_control_captures_per_1000"),
        **{"count ratio": _cols(ms, "heldout_capture_count_ratio")},
    ),
    # issue 15, motion (colornav.reproduce.metrics_motion)
    "last_pass_travel": lambda ms: _with(
        _col(ms, "last_pass_travel"),
        first=_cols(ms, "first_pass_travel"),
        **{"laps/1000": _cols(ms, "last_pass_laps_per_1000")},
        **{"full-turn share": _cols(ms, "last_pass_full_turn_share")},
    ),
    "transfer_ratio_covered": lambda ms: _with(
        _col(ms, "transfer_ratio_covered"),
        ratio=_cols(ms, "transfer_ratio"),
        **{"coverage ratio": _cols(ms, "transfer_coverage_ratio")},
        **{"travel (trained)": _cols(ms, "transfer_travel_trained")},
    ),
    "contacts_per_target": lambda ms: _with(
        _col(ms, "contacts_per_target"),
        **{"sought share": _cols(ms, "train_sought_share")},
        # the geometric test alone (D35), beside the counterfactual one (D43)
        **{"sought share (geometric)": _cols(ms, "train_sought_geometric_share")},
        **{"value (geometric)": _cols(ms, "contacts_per_target_geometric")},
    ),
    "seek_speed": lambda ms: _with(
        _col(ms, "seek_speed"),
        trained=_cols(ms, "seek_rmst_trained"),
        control=_cols(ms, "seek_rmst_control"),
        **{"targets seen (trained)": _cols(ms, "seek_seen_trained")},
    ),
}


def _of_values(fn: Callable[[Metrics], Any]) -> Callable[[Metrics], Any]:
    """A metric of another module (its `Values`, or {stage: Values}) as Series."""

    def wrapped(ms: Metrics) -> Any:
        got = fn(ms)
        if isinstance(got, Values):
            return Series(*got)
        return {k: Series(*v) for k, v in got.items()}

    return wrapped


METRICS.update({name: _of_values(fn) for name, fn in METRICS_HUE.items()})  # issue 15, hue
STATS: dict[str, Callable[[Any], float] | None] = {"median": None, "share": share, "pooled": None}


# --------------------------------------------------------------------------- records -> metrics


def metrics_of(records: Sequence[dict[str, Any]], who: str = "trained") -> list[dict[str, Any]]:
    """Per-seed metrics of one variant's records, sorted by seed; `who="control"` measures the
    untrained control in the trained brain's place (its test rows; it has no training)."""
    out = []
    for r in sorted(records, key=lambda r: r["seed"]):
        if who == "control":
            tests = {
                role: [{**e, "trained": e["control"]} for e in entries]
                for role, entries in r["tests"].items()
            }
            r = {**r, "tests": tests}
        out.append({**seed_metrics(r), **heldout_seed_metrics(r), "seed": r["seed"]})
    return out


def _series(spec: ClaimSpec, ms: Metrics) -> dict[str | None, Series]:
    """{stage: Series} of a per-stage metric, {None: Series} of the others; {} without data."""
    if not ms:
        return {}
    got = METRICS[spec.metric](ms)
    if spec.metric in PER_STAGE:
        return {str(k): v for k, v in got.items()}
    # no seed has the metric at all: the brain was not run on its test world (e.g. a record
    # without the held-out test), so there is no claim, as for a variant that was not run
    return {None: got} if got.seeds else {}


def _claim_id(spec: ClaimSpec, stage: str | None) -> str:
    return spec.id if stage is None else f"{spec.group}-{stage}"


def _measure(spec: ClaimSpec, s: Series, how: Resampling) -> tuple[float, float, float, str]:
    stat = STATS[METRIC_NEEDS[spec.metric][1]]
    value, lo, hi = estimate(s.per_seed, stat, s.groups, how)
    return value, lo, hi, verdict(lo, hi, spec.threshold, spec.direction)


def _beside(
    spec: ClaimSpec,
    stage: str | None,
    own: Series,
    name: str,
    label: str,
    ms: Metrics,
    how: Resampling,
) -> Null | None:
    """The claim's metric on another brain (a null or a reference), paired with the claim's."""
    s = _series(spec, ms).get(stage)
    if s is None:  # the brain was not run (or has no such stage): nothing to show
        return None
    # run, but without the events the metric needs (e.g. no capture at all): shown as
    # not measurable (nan, inconclusive), not left out
    value, lo, hi, v = _measure(spec, s, how)
    a, b = own.by_seed(), s.by_seed()
    common = [k for k in a if k in b and not (math.isnan(a[k]) or math.isnan(b[k]))]
    test, p = (
        paired_test([a[k] for k in common], [b[k] for k in common]) if common else ("", math.nan)
    )
    return Null(name, label, value, lo, hi, v, [float(x) for x in s.per_seed], test, p)


@dataclass
class Sources:
    """Per-seed metrics by variant (trained brain) and of each variant's control, computed once."""

    records: dict[str, list[dict[str, Any]]]
    labels: dict[str, str]
    cache: dict[tuple[str, str], list[dict[str, Any]]] = field(default_factory=dict)

    def get(self, variant: str, who: str = "trained") -> list[dict[str, Any]]:
        key = (variant, who)
        if key not in self.cache:
            self.cache[key] = metrics_of(self.records.get(variant, []), who)
        return self.cache[key]


def claims_of_spec(
    spec: ClaimSpec, src: Sources, how: Resampling, variant: str | None = None, beside: bool = True
) -> list[Claim]:
    """The claim(s) of one protocol entry (one per stage for a per-stage metric), with nulls."""
    own_variant = variant or spec.variant
    out = []
    for stage, s in sorted(_series(spec, src.get(own_variant)).items(), key=lambda kv: kv[0] or ""):
        c = make_claim(
            _claim_id(spec, stage),
            spec.statement.replace("{stage}", stage or ""),
            spec.description,
            s.per_seed,
            spec.threshold,
            spec.direction,
            stat=STATS[METRIC_NEEDS[spec.metric][1]],
            extra=s.extra,
            groups=s.groups,
            how=how,
        )
        c.info = {
            "group": spec.group,
            "paper": spec.paper,
            "variant": own_variant,
            "test": spec.test,
            "seeds": s.seeds,
        }
        if beside:
            for name in spec.nulls:
                ms = src.get(spec.variant, "control") if name == CONTROL else src.get(name)
                label = CONTROL_LABEL if name == CONTROL else src.labels.get(name, name)
                n = _beside(spec, stage, s, name, label, ms, how)
                if n is not None:
                    c.nulls.append(n)
            for name in spec.references:
                n = _beside(spec, stage, s, name, src.labels.get(name, name), src.get(name), how)
                if n is not None:
                    c.references.append(n)
        out.append(c)
    return out


def evaluate_claims(
    records: dict[str, list[dict[str, Any]]],
    protocol: LoadedProtocol,
    labels: dict[str, str] | None = None,
) -> dict[str, list[Claim]]:
    """{"main": every claim of the protocol with its nulls, "literal" (the protocol's
    side_by_side variant): the claims of `main` re-measured on it} from the job records."""
    p = protocol.spec
    how = Resampling(p.bootstrap.resamples, p.bootstrap.seed, p.bootstrap.confidence)
    src = Sources(records, labels or {k: v.label for k, v in p.variants.items()})
    # A per-stage entry's claims sit together at the group's first per-stage entry, sorted by
    # id (as the report has always listed claim 5's stages); the others keep the file's order.
    first: dict[str, int] = {}
    for i, spec in enumerate(p.claims):
        if spec.metric in PER_STAGE:
            first.setdefault(spec.group, i)

    def ranked(spec: ClaimSpec, i: int, cs: list[Claim]) -> list[tuple[int, str, Claim]]:
        per_stage = spec.metric in PER_STAGE
        return [(first[spec.group] if per_stage else i, c.id if per_stage else "", c) for c in cs]

    main: list[tuple[int, str, Claim]] = []
    side: list[tuple[int, str, Claim]] = []
    for i, spec in enumerate(p.claims):
        main += ranked(spec, i, claims_of_spec(spec, src, how))
        if p.side_by_side and records.get(p.side_by_side) and spec.variant == "main":
            cs = claims_of_spec(spec, src, how, variant=p.side_by_side, beside=False)
            side += ranked(spec, i, cs)
    out = {"main": [c for *_, c in sorted(main, key=lambda t: t[:2])]}
    if side:
        out["literal"] = [c for *_, c in sorted(side, key=lambda t: t[:2])]
    return out
