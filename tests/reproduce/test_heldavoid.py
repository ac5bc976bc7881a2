"""The held-out avoidance claims against the seed's random walk (issue 15; docs/model.md D44).

`heldout_collision_vs_walk` = (collisions trained + 1) / (collisions of the random walk of the
same seed in the same worlds + 1): the untrained control drives straight into walls, so the old
reference (the control) was beaten by anything that turns, the random walk included. Fixed
inputs that pass and fail, worked out by hand; the walk is run in every held-out test world
(the scratch worlds' target stages too) and is the same whichever variant runs it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from colornav.reproduce.claims import FAIL, PASS, Resampling
from colornav.reproduce.claimset import Sources, claims_of_spec, metrics_of
from colornav.reproduce.metrics_heldout import HELDOUT, WALK, WALK_ROLES, heldout_seed_metrics
from colornav.reproduce.null_agents import make_null_agent
from colornav.reproduce.plan import load_protocol
from colornav.reproduce.protocol import run_pass, run_protocol, run_walk
from colornav.reproduce.report import null_passes
from colornav.reproduce.study import variant_spec, variants
from colornav.scenario import parse_scenario
from colornav.world.arena import World

PROTOCOL = load_protocol()
HOW = Resampling()
WORLDS = ("maze", "hall", "octagon")
AVOIDANCE = ("heldout-avoidance", *(f"heldout-avoidance-{w}" for w in WORLDS))


def _row(collisions: int) -> dict[str, Any]:
    return {"iterations": 2000, "collisions": collisions, "captures": 0}


def _record(seed: int, trained: int, control: int, walk: int, stages: int = 1) -> dict[str, Any]:
    """A held-out test of `stages` stages, each with these collision counts."""
    entry = {
        "stage": "s",
        "targets": 3,
        "nearest": "t1",
        "trained": _row(trained),
        "control": _row(control),
        WALK: _row(walk),
    }
    train = [  # one training pass (the training claims' numbers; not read here)
        {
            "scenario": "w",
            "stage": "s",
            "pass": 1,
            "iterations": 2000,
            "collisions": 4,
            "captures": 0,
            "cells_visited": 50,
            "free_cells": 100,
            "reactive": [],
        }
    ]
    return {"seed": seed, "train": train, "tests": {HELDOUT: [dict(entry) for _ in range(stages)]}}


def _claim(cid: str) -> Any:
    (spec,) = [c for c in PROTOCOL.spec.claims if c.id == cid]
    return spec


def test_the_ratio_against_the_walk_by_hand() -> None:
    # 3 collisions against the walk's 15: (3 + 1) / (15 + 1) = 0.25; the control's 40: 4 / 41
    m = heldout_seed_metrics(_record(0, 3, 40, 15))
    assert m["heldout_collision_vs_walk"] == pytest.approx(0.25)
    assert m["heldout_collision_ratio"] == pytest.approx(4 / 41)  # the old one, shown beside
    assert m["heldout_walk_collisions_per_1000"] == 7.5
    # summed over stages: 2 x 3 trained, 2 x 15 walk: 7 / 31
    m = heldout_seed_metrics(_record(0, 3, 40, 15, stages=2))
    assert m["heldout_collision_vs_walk"] == pytest.approx(7 / 31)
    # a record written before D44 (no walk row): no new number, the old ones still there
    old = _record(0, 3, 40, 15)
    del old["tests"][HELDOUT][0][WALK]
    m = heldout_seed_metrics(old)
    assert "heldout_collision_vs_walk" not in m and "heldout_collision_ratio" in m


def test_the_four_avoidance_claims_measure_against_the_walk() -> None:
    for cid in AVOIDANCE:
        spec = _claim(cid)
        assert spec.metric == "heldout_collision_vs_walk", cid
        assert (spec.threshold, spec.direction, spec.test) == (0.5, "<=", HELDOUT)
        assert "random walk" in spec.statement and "random walk" in spec.description
        assert spec.nulls[0] == "control", cid  # the straight driver: a null now, not the base
    assert HELDOUT in WALK_ROLES


def _sources(variant: str, nulls: dict[str, tuple[int, int, int]], own: tuple[int, int, int]):
    """Ten seeds of `variant` with collisions `own` = (trained, control, walk), and each null
    with its own counts."""
    recs = {variant: [_record(s, *own) for s in range(10)]}
    recs.update({n: [_record(s, *c) for s in range(10)] for n, c in nulls.items()})
    return Sources(recs, {})


# A turner without avoidance: 10 collisions where the straight-driving control has 40 and the
# walk 12. Against the control it passes, (10 + 1) / (40 + 1) = 0.27 <= 0.5 (the flaw); against
# the walk it fails, 11 / 13 = 0.85 > 0.5.
TURNER = (10, 40, 12)
LEARNT = (2, 40, 12)  # avoids: 3 / 13 = 0.23 <= 0.5


@pytest.mark.parametrize("cid", AVOIDANCE)
def test_a_learner_passes_and_a_turner_without_avoidance_fails(cid: str) -> None:
    spec = _claim(cid)
    nulls = dict.fromkeys([*spec.nulls, *spec.references], TURNER)
    (good,) = claims_of_spec(spec, _sources(spec.variant, nulls, LEARNT), HOW)
    assert good.value == pytest.approx(3 / 13) and good.verdict == PASS
    for n in good.nulls:  # the control drives straight: (40 + 1) / (12 + 1), far above
        want = 41 / 13 if n.name == "control" else 11 / 13
        assert n.value == pytest.approx(want) and n.verdict == FAIL, n.name
    for r in good.references:  # shown beside with its own verdict (the turner: fail)
        assert r.value == pytest.approx(11 / 13) and r.verdict == FAIL, r.name
    (bad,) = claims_of_spec(spec, _sources(spec.variant, nulls, TURNER), HOW)
    assert bad.value == pytest.approx(11 / 13) and bad.verdict == FAIL
    # the old metric on the same numbers: the turner passed it
    assert heldout_seed_metrics(_record(0, *TURNER))["heldout_collision_ratio"] <= 0.5


@pytest.mark.parametrize("world", WORLDS)
def test_the_literal_scratch_brain_is_a_comparison_not_a_null(world: str) -> None:
    # D44: the paper's own rule learning from scratch may learn; if it does, the claim shows it
    # beside, without the "a null passes" warning, and the control stays the claim's null
    spec = _claim(f"heldout-avoidance-{world}")
    literal = f"scratch-{world}-literal"
    assert spec.nulls == ["control"] and spec.references == [literal]
    src = _sources(spec.variant, {literal: LEARNT}, LEARNT)
    (c,) = claims_of_spec(spec, src, HOW)
    (ref,) = c.references
    assert ref.name == literal and ref.verdict == PASS
    assert [n.verdict for n in c.nulls] == [FAIL] and not null_passes(c)


def test_the_walk_against_itself_cannot_pass() -> None:
    # the random-walk null: its own row and the reference are walks; equal counts give 1
    spec = _claim("heldout-avoidance")
    assert "random" in spec.nulls
    (c,) = claims_of_spec(spec, _sources("main", {"random": (12, 40, 12)}, LEARNT), HOW)
    (walk,) = [n for n in c.nulls if n.name == "random"]
    assert walk.value == 1.0 and walk.verdict == FAIL
    # the control in the trained brain's place, against the walk: (40 + 1) / (12 + 1)
    (m,) = metrics_of([_record(0, *LEARNT)], "control")
    assert m["heldout_collision_vs_walk"] == pytest.approx(41 / 13)


# --------------------------------------------------------------------------- real jobs


def _prot(name: str) -> dict[str, Any]:
    (v,) = [v for v in variants(protocol=PROTOCOL) if v.name == name]
    spec = variant_spec(v, quick=True)
    return {
        "brain": spec["brain"],
        "agent": spec.get("agent", "brain"),
        "train": [parse_scenario(t, "train") for t in spec["train"]],
        "tests": {r: parse_scenario(t, r) for r, t in spec["tests"].items()},
    }


@pytest.mark.parametrize("world", WORLDS)
def test_every_scratch_job_runs_the_walk_in_its_target_stage(world: str, tmp_path: Path) -> None:
    prot = _prot(f"scratch-{world}")
    rec = run_protocol(prot, 3, tmp_path, lambda *_: False)
    entries = rec["tests"][HELDOUT]
    assert entries and all(WALK in e for e in entries)
    # the walk depends on the seed and the world only: rerun alone, the same row
    sc = prot["tests"][HELDOUT]
    for st, e in zip(sc.curriculum, entries, strict=True):
        assert run_walk(st, sc, 3) == e[WALK]
    m = heldout_seed_metrics(rec)
    t, w = (
        sum(e["trained"]["collisions"] for e in entries),
        sum(e[WALK]["collisions"] for e in entries),
    )
    assert m["heldout_collision_vs_walk"] == pytest.approx((t + 1) / (w + 1))


def test_the_walk_counts_are_those_of_a_full_pass() -> None:
    # run_walk keeps only the counts; a full protocol pass of the same walk gives the same
    sc = _prot("scratch-hall")["tests"][HELDOUT]
    for st in sc.curriculum:
        walk = make_null_agent("random", sc.robot, 5)
        row = run_pass(walk, World(st, sc.classes, sc.robot), st.iterations, learn=False)["row"]
        got = run_walk(st, sc, 5)
        assert got == {k: row[k] for k in ("iterations", "collisions", "captures")}
        assert got["iterations"] == st.iterations and got["collisions"] > 0


def test_every_variant_tested_on_held_out_worlds_gets_the_walk() -> None:
    # the walk is added by role, so every variant with a held-out test has it, nulls included
    held = [v.name for v in variants(protocol=PROTOCOL) if HELDOUT in v.tests]
    for cid in AVOIDANCE:
        spec = _claim(cid)
        for name in [spec.variant, *spec.nulls, *spec.references]:
            # the control is the claim's own variant's untrained brain, in its records
            assert name == "control" or name in held, (cid, name)


def test_the_walk_is_the_same_whichever_variant_runs_it(tmp_path: Path) -> None:
    # the literal scratch brain and the default one, seed 3: the same walk rows, so the two
    # are measured against one reference; another seed walks otherwise
    own = run_protocol(_prot("scratch-octagon"), 3, tmp_path / "a", lambda *_: False)
    lit = run_protocol(_prot("scratch-octagon-literal"), 3, tmp_path / "b", lambda *_: False)
    walks = [[e[WALK] for e in r["tests"][HELDOUT]] for r in (own, lit)]
    assert walks[0] == walks[1]
    sc = _prot("scratch-octagon")["tests"][HELDOUT]
    other = [run_walk(st, sc, 4) for st in sc.curriculum]
    assert other != walks[0]
