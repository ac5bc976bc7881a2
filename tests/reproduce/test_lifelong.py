"""The lifelong test (issue 16): schedule, bins, exact assembly of non-learning agents, metrics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from colornav.reproduce.claims import seed_metrics
from colornav.reproduce.lifelong import (
    binned,
    brain_pass,
    learning_curve,
    random_pass,
    run_lifelong,
    schedule,
    stationary_curve,
)
from colornav.reproduce.plan import ProtocolError, parse_protocol
from colornav.reproduce.protocol import make_brain
from colornav.scenario import apply_overrides, load_scenario
from tests.helpers import ROOT, SCENARIOS

PAPER = SCENARIOS / "paper.yaml"


def _two_stage():
    """transfer.yaml shortened: 2 stages, repeats 2 and 1."""
    sc = load_scenario(SCENARIOS / "transfer.yaml")
    over = {"curriculum[0].iterations": 100, "curriculum[0].repeat": 2}
    over["curriculum[1].iterations"] = 150
    over["curriculum[1].repeat"] = 1
    return apply_overrides(sc, over)


def test_schedule_cycles_the_curriculum_and_cuts_the_last_pass() -> None:
    sc = _two_stage()
    got = [(p.stage, p.repeat, p.t0, p.n) for p in schedule(sc, 500)]
    # one round = 100 + 100 + 150 = 350 iterations; then stage 0 again, cut at 500
    assert got == [
        (0, 0, 0, 100),
        (0, 1, 100, 100),
        (1, 0, 200, 150),
        (0, 0, 350, 100),
        (0, 1, 450, 50),
    ]


def test_binned_counts_by_equal_parts() -> None:
    assert binned([0, 9, 10, 29, 30, 99], 100, 10) == [2, 1, 1, 1, 0, 0, 0, 0, 0, 1]
    assert binned([], 100, 4) == [0, 0, 0, 0]


def test_stationary_curve_is_exact_for_a_deterministic_agent() -> None:
    # A brain with learning off does not change: assembling its curve from one walk of the
    # curriculum must give the full run's curve event for event.
    sc = _two_stage()
    brain = make_brain(sc, {}, 3)
    full = learning_curve(brain_pass(brain, learn=False), sc, 1200, 6)
    once = stationary_curve(brain_pass(brain, learn=False), sc, 1200, 6)
    assert full == once
    assert sum(full["collisions"]) > 0  # the test would be empty otherwise


def test_a_learning_brain_learns_and_the_random_walk_is_seeded() -> None:
    sc = _two_stage()
    brain = make_brain(sc, {}, 3)
    before = {k: v.copy() for k, v in brain.state_dict().items()}
    learning_curve(brain_pass(brain, learn=True), sc, 700, 2)
    after = brain.state_dict()
    assert any(not np.array_equal(before[k], after[k]) for k in before)
    a = stationary_curve(random_pass(np.random.default_rng(1)), sc, 700, 7)
    b = stationary_curve(random_pass(np.random.default_rng(1)), sc, 700, 7)
    assert a == b


def test_run_lifelong_entry_and_its_metrics() -> None:
    sc = _two_stage()
    fresh = make_brain(sc, {}, 5)
    trained = make_brain(sc, {}, 6)
    e = run_lifelong(sc, fresh, trained, 5, 800, 4)
    assert set(e) >= {"trained", "control", "frozen", "random", "braitenberg"}
    assert e == run_lifelong(sc, make_brain(sc, {}, 5), make_brain(sc, {}, 6), 5, 800, 4)
    for who in ("trained", "control", "frozen", "random", "braitenberg"):
        assert len(e[who]["collisions"]) == 4 and e[who]["iterations"] == 800


def _metrics(me: list[int], rnd: list[int], caps: list[int], rcaps: list[int]) -> dict:
    def curve(c, k):
        return {"iterations": 4000, "bins": 4, "collisions": c, "captures": k}

    train = [
        {
            "scenario": "s",
            "stage": "a",
            "pass": 1,
            "iterations": 1000,
            "collisions": 1,
            "captures": 0,
            "cells_visited": 1,
            "free_cells": 1,
            "reactive": [],
            "attractive_contacts": 0,
            "capture_order": [],
            "capture_iterations": [],
        }
    ]
    rec = {
        "train": train,
        "tests": {
            "lifelong": [
                {"stage": "lifelong", "trained": curve(me, caps), "random": curve(rnd, rcaps)}
            ]
        },
    }
    return seed_metrics(rec)


def test_lifelong_metrics_by_hand() -> None:
    # bins of 1000 iterations: collisions 9, 3, 1, 0 -> per 1000 the same; worst after the
    # first = 3; last vs random (0 + 1) / (4 + 1) = 0.2; captures (2 + 1) / (1 + 1) = 1.5
    m = _metrics([9, 3, 1, 0], [5, 6, 5, 4], [0, 1, 1, 2], [1, 1, 0, 1])
    assert m["lifelong_worst_after_first"] == pytest.approx(3.0)
    assert m["lifelong_last_vs_random"] == pytest.approx(0.2)
    assert m["lifelong_captures_vs_random"] == pytest.approx(1.5)
    # the first bin is excluded from the worst: a learner that starts badly is not penalised
    assert _metrics([50, 1, 1, 1], [5] * 4, [0] * 4, [0] * 4)["lifelong_worst_after_first"] == 1


def test_protocol_requires_the_lifelong_block_with_the_test(tmp_path: Path) -> None:
    text = (ROOT / "scenarios" / "reproduce" / "protocol.yaml").read_text(encoding="utf-8")
    broken = text.replace("    lifelong: {iterations: 300000, bins: 10, seeds: 20}\n", "")
    assert broken != text
    with pytest.raises(ProtocolError, match="lifelong"):
        parse_protocol(broken, "protocol.yaml")
