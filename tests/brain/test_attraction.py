"""Attraction options: learning from the last view of a captured target (D22), RR silencing AR in
its column (D24), and claim 3b's capture rate per iteration with a target left."""

from __future__ import annotations

import numpy as np

from colornav.brain import Brain, BrainParams
from colornav.brain.wiring import sensor_angles_deg
from colornav.reproduce.claims import seed_metrics

N = 67
ANGLES = sensor_angles_deg(N, 180.0)
BLUE, GREEN = 0.667, 0.333


def view(side: float, hue: float, dist: float, half: float) -> tuple[np.ndarray, np.ndarray]:
    d, h = np.ones(N), np.full(N, -1.0)
    inside = np.abs(ANGLES - side) <= half
    d[inside], h[inside] = dist, hue
    return d, h


def capture(b: Brain) -> None:
    """The robot sees a green target ahead, touches it; the world removes it before the next
    observation, which shows the blue wall behind."""
    target_d, target_h = view(0.0, GREEN, 0.02, 20.0)
    wall_d, wall_h = view(0.0, BLUE, 0.4, 90.0)
    contact = np.zeros(N)
    contact[N // 2] = 1.0
    b.step(target_d, target_h, np.zeros(N), 0)
    b.step(wall_d, wall_h, contact, 1)


def ar_weight_of(b: Brain, hue: float) -> float:
    """Largest AR weight of the CI neurons that win a window filled with `hue`."""
    d, h = view(0.0, hue, 0.5, 90.0)
    b.step(d, h, np.zeros(N), 0, learn=False)
    tr = b.last
    assert tr is not None
    cols = np.flatnonzero(tr.ci_winner >= 0)
    return float(b.ar_weights[cols, tr.ci_winner[cols]].max())


def test_capture_input_previous_learns_the_target_not_what_lies_behind() -> None:
    current = Brain(BrainParams(capture_input="current"), N, 15.0, np.random.default_rng(0))
    previous = Brain(BrainParams(capture_input="previous"), N, 15.0, np.random.default_rng(0))
    for _ in range(3):
        capture(current)
        capture(previous)
    # 'current' learns that the wall behind the vanished target attracts; 'previous' the target.
    assert ar_weight_of(current, BLUE) > 0.5
    assert ar_weight_of(current, GREEN) < 0.1
    assert ar_weight_of(previous, GREEN) > 0.5
    assert ar_weight_of(previous, BLUE) < 0.1


def test_capture_input_previous_state_round_trip() -> None:
    p = BrainParams(capture_input="previous")
    a = Brain(p, N, 15.0, np.random.default_rng(1))
    capture(a)
    target_d, target_h = view(10.0, GREEN, 0.03, 10.0)
    a.step(target_d, target_h, np.zeros(N), 0)  # the view kept for the next contact
    state = a.state_dict()
    assert {"prev_distance", "prev_hue"} <= set(state)
    assert np.array_equal(state["prev_hue"], target_h)
    b = Brain(p, N, 15.0, np.random.default_rng(2))
    b.load_state_dict(state)
    contact = np.zeros(N)
    contact[N // 2 + 3] = 1.0
    wall_d, wall_h = view(0.0, BLUE, 0.4, 90.0)
    assert a.step(wall_d, wall_h, contact, 1) == b.step(wall_d, wall_h, contact, 1)
    for k, v in a.state_dict().items():
        assert np.array_equal(v, b.state_dict()[k]), k
    plain = Brain(BrainParams(capture_input="current"), N, 15.0, np.random.default_rng(0))
    assert "prev_hue" not in plain.state_dict()


def test_rr_inhibits_silences_ar_where_rr_fires() -> None:
    results = {}
    for mode in ("independent", "rr_inhibits"):
        b = Brain(BrainParams(ar_rr=mode, phi_ar=0.0), N, 15.0, np.random.default_rng(4))
        d, h = view(30.0, BLUE, 0.02, 20.0)
        contact = np.zeros(N)
        contact[int(np.argmin(np.abs(ANGLES - 30.0)))] = 1.0
        for _ in range(6):
            b.step(d, h, contact, -1)  # RR learns blue near on the left
        b.step(d, h, np.zeros(N), 0, learn=False)
        tr = b.last
        assert tr is not None
        results[mode] = tr
    both = (results["independent"].rr > 0) & (results["independent"].ar > 0)
    assert both.any()  # with phi_AR = 0 every seen column's AR fires too
    assert not (results["rr_inhibits"].ar[results["rr_inhibits"].rr > 0] > 0).any()
    assert np.array_equal(results["independent"].rr, results["rr_inhibits"].rr)


def _record(trained_times: list[int], control_times: list[int], targets: int) -> dict:
    def row(times: list[int]) -> dict:
        return {
            "iterations": 3000,
            "captures": len(times),
            "collisions": 0,
            "capture_iterations": times,
            "reactive": [],
        }

    corridor = {"scenario": "c", "collisions": 1, "iterations": 1000}
    corridor |= {"cells_visited": 1, "free_cells": 2, "reactive": []}
    entry = {"stage": "targets", "targets": targets}
    entry |= {"trained": row(trained_times), "control": row(control_times)}
    return {"train": [corridor], "tests": {"targets": [entry]}}


def test_capture_rate_counts_only_iterations_with_a_target_left() -> None:
    # All 3 targets taken by iteration 999: the rate is per 1000 available iterations.
    m = seed_metrics(_record([100, 500, 999], [1500], 3))
    assert m["targets_trained_available_iterations"] == 1000.0
    assert m["capture_ratio"] == (4 / 1000) / (2 / 3000)
    assert m["capture_count_ratio"] == 2.0
    # Not all taken: the whole stage counts, as before.
    m = seed_metrics(_record([100, 500], [1500], 3))
    assert m["capture_ratio"] == m["capture_count_ratio"] == 1.5
