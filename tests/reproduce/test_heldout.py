"""Held-out worlds and hue pairs (issue 15, item 5): scenarios/reproduce/heldout/.

The worlds load and are what their headers say (geometry unlike the shipped worlds, their own
hue pairs, an explore stage then a target stage of the same world); no training default or
tuning experiment names them; the held-out claims are wired to the protocol with the main
claims' thresholds, and their per-seed numbers are checked against values worked out by hand.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

from colornav.reproduce.claims import FAIL, PASS, Resampling
from colornav.reproduce.claimset import Sources, claims_of_spec, metrics_of
from colornav.reproduce.metrics_heldout import HELDOUT, WALK, heldout_seed_metrics
from colornav.reproduce.plan import TRAINING, load_protocol
from colornav.reproduce.protocol import run_protocol
from colornav.reproduce.study import variant_spec, variants
from colornav.scenario import Scenario, load_scenario, parse_scenario
from colornav.world.arena import World

ROOT = Path(__file__).resolve().parents[2]
HELD = ROOT / "scenarios" / "reproduce" / "heldout"
WORLDS = ("maze", "hall", "octagon")
PROTOCOL = load_protocol()
HOW = Resampling()


def _hues(s: Scenario) -> tuple[float, float]:
    """(repulsive hue, attractive hue) of a two-class scenario."""
    by = {c.behaviour: c.hue for c in s.classes.values()}
    return by["repulsive"], by["attractive"]


def _objects(stage: Any, s: Scenario, behaviour: str) -> list[dict[str, Any]]:
    return [
        o.model_dump(exclude_none=True)
        for o in stage.world.objects
        if s.classes[o.class_].behaviour == behaviour
    ]


# --------------------------------------------------------------------------- the worlds


def test_every_held_out_file_says_it_is_held_out_and_loads() -> None:
    files = sorted(HELD.glob("*.yaml"))
    assert {f.name for f in files} == {
        "shipped-hues.yaml",
        *(f"{w}.yaml" for w in WORLDS),
        *(f"{w}-targets.yaml" for w in WORLDS),
    }
    for f in files:
        assert f.read_text().startswith("# HELD OUT (issue 15, item 5): never used to choose")
        s = load_scenario(f)
        for st in s.curriculum:
            World(st, s.classes, s.robot)  # builds: the start is clear, objects in the arena


@pytest.mark.parametrize("world", WORLDS)
def test_a_world_is_an_explore_stage_then_the_same_world_with_targets(world: str) -> None:
    s = load_scenario(HELD / f"{world}.yaml")
    explore, targets, final = s.curriculum
    assert [st.name for st in s.curriculum] == [
        f"{world}-{k}" for k in ("explore", "targets", "explore-final")
    ]
    assert [st.repeat for st in s.curriculum] == [2, 2, 1]
    # the last pass is in the first pass's world (first against last: like with like)
    assert (final.world, final.start) == (explore.world, explore.start)
    assert _objects(explore, s, "attractive") == []
    assert explore.world.size == targets.world.size and explore.start == targets.start
    assert _objects(explore, s, "repulsive") == _objects(targets, s, "repulsive")
    # the test world is that target stage on its own
    alone = load_scenario(HELD / f"{world}-targets.yaml")
    assert alone.curriculum == [targets] and _hues(alone) == _hues(s)
    # targets of several shapes, and sizes that overlap the obstacles': shape is no class cue
    w = World(targets, s.classes, s.robot)
    attractive = w.objects.attractive
    kinds = {
        next(k for k in ("circle", "rect", "polygon") if k in o)
        for o in _objects(targets, s, "attractive")
    }
    assert attractive.sum() >= 5 and len(kinds) >= 2
    areas = [g.area for g in w.objects.geoms]
    target_areas = [a for a, at in zip(areas, attractive, strict=True) if at]
    obstacle_areas = [a for a, at in zip(areas, attractive, strict=True) if not at and a > 0]
    assert min(obstacle_areas) < max(target_areas)


def test_held_out_hue_pairs_are_new_and_one_is_close() -> None:
    shipped = _hues(load_scenario(ROOT / "scenarios" / "paper.yaml"))
    pairs = {w: _hues(load_scenario(HELD / f"{w}.yaml")) for w in WORLDS}
    assert pairs == {"maze": (0.1, 0.9), "hall": (0.8, 0.5), "octagon": (0.3, 0.4)}
    assert shipped not in pairs.values()
    # attractive above repulsive in one world, below in another, 0.1 apart in the third
    assert min(abs(a - r) for r, a in pairs.values()) == pytest.approx(0.1)


def test_held_out_geometry_is_unlike_the_shipped_worlds() -> None:
    def signature(st: Any) -> tuple[Any, ...]:
        return (
            tuple(st.world.size),
            tuple(json.dumps(o.model_dump(), sort_keys=True) for o in st.world.objects),
        )

    shipped = {
        signature(st)
        for f in [
            *(ROOT / "scenarios").glob("*.yaml"),
            *(ROOT / "scenarios" / "lifelong").glob("*.yaml"),
        ]
        for st in load_scenario(f).curriculum
    }
    held = [st for w in WORLDS for st in load_scenario(HELD / f"{w}.yaml").curriculum]
    assert not shipped & {signature(st) for st in held}
    # thin walls in the maze (0.3 wide)
    maze = load_scenario(HELD / "maze.yaml").curriculum[0]
    widths = [
        min(o.rect.max[0] - o.rect.min[0], o.rect.max[1] - o.rect.min[1])
        for o in maze.world.objects
        if o.rect is not None and o.id.startswith("w")
    ]
    assert widths and max(widths) <= 0.3 + 1e-9


def test_shipped_hues_file_is_the_target_stages_with_the_shipped_meanings() -> None:
    s = load_scenario(HELD / "shipped-hues.yaml")
    assert [st.name for st in s.curriculum] == [f"{w}-targets" for w in WORLDS]
    for w, st in zip(WORLDS, s.curriculum, strict=True):
        assert st == load_scenario(HELD / f"{w}-targets.yaml").curriculum[0]
    assert _hues(s) == _hues(load_scenario(ROOT / "scenarios" / "paper.yaml"))


# --------------------------------------------------------------------------- never a default


def _names() -> list[str]:
    return sorted(f.name for f in HELD.glob("*.yaml"))


def test_no_training_default_or_tuning_experiment_names_a_held_out_file() -> None:
    # the code, the experiments, the benchmarks, the Makefile and every other scenario file
    where = [
        *(ROOT / "colornav").rglob("*.py"),
        *(ROOT / "experiments").rglob("*"),
        *(ROOT / "benchmarks").rglob("*"),
        ROOT / "Makefile",
        ROOT / "pyproject.toml",
        *(f for f in (ROOT / "scenarios").rglob("*.yaml") if HELD not in f.parents),
    ]
    pattern = re.compile("|".join(re.escape(n) for n in _names()) + r"|reproduce/heldout|heldout/")
    hits = []
    for f in where:
        if not f.is_file() or f.suffix not in ("", ".py", ".yaml", ".toml", ".md", ".txt"):
            continue
        if f == ROOT / "scenarios" / "reproduce" / "protocol.yaml":
            continue  # the protocol: checked below
        for n, line in enumerate(f.read_text(encoding="utf-8").splitlines(), 1):
            if pattern.search(line):
                hits.append(f"{f.relative_to(ROOT)}:{n}: {line.strip()}")
    assert hits == []


def test_the_protocol_trains_on_held_out_worlds_only_from_scratch() -> None:
    p = PROTOCOL.spec
    for name, v in p.variants.items():
        held_train = [f for f in v.train if f.startswith("heldout/")]
        if name.startswith("scratch-"):
            # a fresh brain: one held-out curriculum, tested on its own target stage only
            world = name.split("-")[1]
            assert v.train == [f"heldout/{world}.yaml"] and not v.test_stage
            assert v.tests == {HELDOUT: f"heldout/{world}-targets.yaml"}
        else:
            assert held_train == [], name
            # shipped brains meet the held-out geometry only as a test, with the shipped hues
            for role, f in v.tests.items():
                assert (role == HELDOUT) == f.startswith("heldout/"), (name, role)
                if role == HELDOUT:
                    assert f == "heldout/shipped-hues.yaml"
    assert p.variants["scratch-maze-literal"].brain == {"preset": "literal"}
    assert not p.variants["scratch-maze-literal"].inherit
    assert p.variants["scratch-maze"].brain == {} and p.variants["scratch-maze"].inherit


# --------------------------------------------------------------------------- the claims


def _claim(cid: str) -> Any:
    (spec,) = [c for c in PROTOCOL.spec.claims if c.id == cid]
    return spec


def test_held_out_claims_reuse_the_main_claims_thresholds() -> None:
    same = {"heldout-avoidance": "2", "heldout-seeking": "3b"}
    for w in WORLDS:
        same.update(
            {
                f"heldout-learning-{w}": "1a",
                f"heldout-avoidance-{w}": "2",
                f"heldout-seeking-{w}": "3b",
            }
        )
    for cid, main in same.items():
        spec, ref = _claim(cid), _claim(main)
        assert (spec.threshold, spec.direction) == (ref.threshold, ref.direction), cid
        assert spec.group == "heldout" and spec.nulls
        if cid.endswith(WORLDS):
            world = cid.rsplit("-", 1)[1]
            assert spec.variant == f"scratch-{world}"
            literal = f"scratch-{world}-literal"
            if "avoidance" in cid:  # D44: the control a null, the literal preset a comparison
                assert (spec.nulls, spec.references) == (["control"], [literal])
            else:
                assert spec.nulls == [literal]
            assert spec.test == (TRAINING if "learning" in cid else HELDOUT)
        else:
            assert spec.variant == "main" and spec.test == HELDOUT
    assert _claim("heldout-seeking").nulls == _claim("3b").nulls
    assert _claim("heldout-avoidance").nulls == ["control", *_claim("2").nulls]


def _row(**kw: Any) -> dict[str, Any]:
    row: dict[str, Any] = {"iterations": 2000, "collisions": 0, "captures": 0}
    row.update(kw)
    return row


def _record(
    seed: int, trained: dict[str, Any], control: dict[str, Any], last: int = 4
) -> dict[str, Any]:
    """A scratch-maze record: training 40 collisions in the first pass, `last` in the last."""
    train = [
        {
            "scenario": "heldout-maze",
            "stage": st,
            "pass": 1,
            "iterations": 2000,
            "collisions": n,
            "captures": 0,
            "cells_visited": 50,
            "free_cells": 100,
            "reactive": [],
        }
        for st, n in (("maze-explore", 40), ("maze-targets", last))
    ]
    entry = {
        "stage": "maze-targets",
        "targets": 6,
        "nearest": "t1",
        "trained": trained,
        "control": control,
        WALK: control,  # the seed's random walk (D44; tests/reproduce/test_heldavoid.py)
    }
    return {"seed": seed, "train": train, "tests": {HELDOUT: [entry]}}


def test_held_out_numbers_by_hand() -> None:
    # 3 collisions against the control's 11: (3 + 1) / (11 + 1) = 1/3; 2 of 6 targets taken
    # (some left: the whole 2000 iterations count) against none: (2 + 1) / (0 + 1) = 3
    rec = _record(
        0, _row(collisions=3, captures=2, capture_iterations=[100, 300]), _row(collisions=11)
    )
    m = heldout_seed_metrics(rec)
    assert m["heldout_collision_ratio"] == pytest.approx(1 / 3)
    assert m["heldout_trained_collisions_per_1000"] == 1.5
    assert m["heldout_control_collisions_per_1000"] == 5.5
    assert m["heldout_capture_count_ratio"] == 3.0 and m["heldout_capture_ratio"] == 3.0
    # every target taken, the last at iteration 999: 1000 iterations had a target left, so
    # (6 + 1) / 1000 over the control's (0 + 1) / 2000 = 14 (count ratio 7)
    six = _row(collisions=0, captures=6, capture_iterations=[1, 2, 3, 4, 5, 999])
    m = heldout_seed_metrics(_record(0, six, _row(collisions=11)))
    assert m["heldout_capture_count_ratio"] == 7.0
    assert m["heldout_capture_ratio"] == pytest.approx(14.0)
    assert m["heldout_collision_ratio"] == pytest.approx(1 / 12)
    # without a held-out test: nothing (the other variants' records)
    assert heldout_seed_metrics({"tests": {"targets": []}}) == {}


# the untrained control: 20 collisions, no capture in 2000 iterations; it saw 5 targets and
# took none within the seek horizon of 100 iterations (censored: restricted mean 100)
SIGHTS = {"seek_horizon": 100.0}
CONTROL_ROW = _row(collisions=20, sight_durations=[100.0] * 5, sight_captured=[False] * 5, **SIGHTS)
# a brain that learnt: 1 collision and 5 of the 6 targets (one left: the whole stage counts),
# each 10 iterations after it first saw it (restricted mean 10)
LEARNT = _row(
    collisions=1,
    captures=5,
    capture_iterations=[10, 20, 30, 40, 50],
    sight_durations=[10.0] * 5,
    sight_captured=[True] * 5,
    **SIGHTS,
)


def _sources(variant: str, learnt: bool) -> Sources:
    """Ten seeds of `variant` that learnt, or did not (the control's numbers, and no fall of
    collisions in training), beside a literal null that learnt nothing."""
    recs = [
        _record(s, LEARNT, CONTROL_ROW) if learnt else _record(s, CONTROL_ROW, CONTROL_ROW, 40)
        for s in range(10)
    ]
    nulls = [_record(s, CONTROL_ROW, CONTROL_ROW, 40) for s in range(10)]
    names = [f"{variant}-literal", "literal", "no-colour", "corridors-only", "hue-blind"]
    names += ["random", "avoider"]
    return Sources({variant: recs, **{n: nulls for n in names}}, {})


# learnt: avoidance (1 + 1) / (20 + 1) = 2/21 <= 0.5; seeking (claim 3b's seek speed) 100 / 10
# = 10 >= 3; training 4 / 40 = 0.1 <= 0.25. Not learnt: 1 (the control's own numbers), 1 and
# 40 / 40 = 1.
LEARNT_VALUES = {"avoidance": 2 / 21, "seeking": 10.0, "learning": 0.1}


@pytest.mark.parametrize(
    "cid",
    [
        "heldout-avoidance",
        "heldout-seeking",
        *(f"heldout-{k}-{w}" for w in WORLDS for k in ("learning", "avoidance", "seeking")),
    ],
)
def test_held_out_claims_pass_for_a_learner_and_fail_for_its_nulls(cid: str) -> None:
    spec = _claim(cid)
    (good,) = claims_of_spec(spec, _sources(spec.variant, True), HOW)
    assert good.value == pytest.approx(LEARNT_VALUES[cid.split("-")[1]])
    assert good.verdict == PASS, good.public()
    assert [n.name for n in good.nulls] == spec.nulls
    for n in good.nulls:  # a null that learnt nothing: 1, on the wrong side of the threshold
        assert n.value == pytest.approx(1.0) and n.verdict == FAIL
    (bad,) = claims_of_spec(spec, _sources(spec.variant, False), HOW)
    assert bad.value == pytest.approx(1.0) and bad.verdict == FAIL


def test_the_control_is_measured_in_the_trained_brains_place() -> None:
    recs = [_record(s, _row(collisions=1), _row(collisions=7)) for s in range(3)]
    (m,) = metrics_of(recs[:1], "control")
    assert m["heldout_collision_ratio"] == 1.0  # the control against itself
    (m,) = metrics_of(recs[:1])
    assert m["heldout_collision_ratio"] == pytest.approx(2 / 8)


# --------------------------------------------------------------------------- one real job


def test_a_scratch_job_trains_on_its_world_and_tests_its_target_stage(tmp_path: Path) -> None:
    (v,) = [v for v in variants(protocol=PROTOCOL) if v.name == "scratch-octagon"]
    spec = variant_spec(v, quick=True)
    prot = {
        "brain": spec["brain"],
        "train": [parse_scenario(t, "train") for t in spec["train"]],
        "tests": {r: parse_scenario(t, r) for r, t in spec["tests"].items()},
    }
    rec = run_protocol(prot, 3, tmp_path, lambda *_: False)
    stages = [p["stage"] for p in rec["train"]]
    assert stages == ["octagon-explore"] * 2 + ["octagon-targets"] * 2 + ["octagon-explore-final"]
    assert all(rec["train"][k]["captures"] == 0 for k in (0, 1, 4))  # nothing to capture there
    (entry,) = rec["tests"][HELDOUT]
    assert entry["stage"] == "octagon-targets" and entry["targets"] == 5
    m = heldout_seed_metrics(rec)
    t, c = entry["trained"], entry["control"]
    assert m["heldout_collision_ratio"] == pytest.approx(
        (t["collisions"] + 1) / (c["collisions"] + 1)
    )
    assert math.isfinite(m["heldout_capture_ratio"]) and m["heldout_capture_ratio"] > 0
