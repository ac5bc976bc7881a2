"""Motion metrics of claims 1c, 2, 3a and 3b (issue 15, motion): each on fixed input
worked out by hand, one input that passes and one that fails its claim's threshold.

The three corridor behaviours of claim 1c are synthetic trajectories: a clean lane follower
(round a rectangular loop), a circler (the full turn every iteration) and a bouncer (ricocheting
down a corridor from wall to wall, a contact every 17 iterations, as the literal preset drives).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from shapely.geometry import Point

from colornav.reproduce.claims import FAIL, PASS, verdict
from colornav.reproduce.claimset import METRICS
from colornav.reproduce.metrics_motion import (
    COVERAGE_MIN,
    FULL_TURN,
    SEEK_TURN_MIN,
    Body,
    contacts_per_target,
    full_turn_share,
    heading_steps,
    laps_per_1000,
    motion_seed_metrics,
    restricted_mean,
    seek_speed,
    sight_to_capture,
    sought_capture,
    transfer_ratio_covered,
    travel,
    travel_window,
)
from colornav.reproduce.plan import METRIC_NEEDS, load_protocol

PROTOCOL = load_protocol()
CLAIMS = {c.id: c for c in PROTOCOL.spec.claims}
BODY = Body(radius=0.5, speed=0.35, max_turn=15.0, sensor_range=10.0, fov=180.0)


def _drive(turns: list[float], speed: float = 0.35) -> np.ndarray:
    """(n + 1, 3) poses of a robot starting at the origin heading 0 and turning `turns[i]`
    degrees before moving `speed` in iteration i."""
    poses = [(0.0, 0.0, 0.0)]
    for t in turns:
        x, y, h = poses[-1]
        h = h + t
        r = math.radians(h)
        poses.append((x + speed * math.cos(r), y + speed * math.sin(r), h))
    return np.array(poses)


def lane_follower(n: int = 3000) -> np.ndarray:
    # round a 20 x 10 loop: straight 57 / 28 iterations, corners of 6 x 15 degrees
    lap = ([0.0] * 57 + [15.0] * 6 + [0.0] * 28 + [15.0] * 6) * 2
    return _drive((lap * (n // len(lap) + 1))[:n])


def circler(n: int = 3000) -> np.ndarray:
    return _drive([15.0] * n)


def bouncer(n: int = 3000) -> tuple[np.ndarray, np.ndarray]:
    """(poses, contact): 16 straight iterations at 30 degrees to the corridor, then a contact
    and a reflex turn of 60 degrees the other way, so it zigzags along the corridor."""
    seq: list[float] = [30.0]
    contact = [0]
    sign = -1.0
    while len(seq) < n:
        seq += [0.0] * 16 + [60.0 * sign]
        contact += [0] * 15 + [-1, 0]  # the contact ends the 16th iteration, the reflex follows
        sign = -sign
    return _drive(seq[:n]), np.array(contact[:n], dtype=np.int8)


# --------------------------------------------------------------------------- 1c by hand


def test_heading_steps_wrap_and_laps_by_hand() -> None:
    # 350 -> 10 is +20, 10 -> 350 is -20
    assert heading_steps(np.array([350.0, 10.0, 350.0])).tolist() == [20.0, -20.0]
    # 24 steps of +15 degrees: one lap (360) in 24 iterations = 1000 / 24 laps per 1000
    assert laps_per_1000(np.arange(25) * 15.0) == pytest.approx(1000.0 / 24.0)
    # back and forth: +20 -20 nets 0 laps
    assert laps_per_1000(np.array([0.0, 20.0, 0.0])) == 0.0


def test_full_turn_share_by_hand() -> None:
    # steps 15, 14.25 (= 0.95 * 15, counted), 14.2 (not), -15 (counted): 3 of 4
    assert FULL_TURN == 0.95
    h = np.cumsum([0.0, 15.0, 14.25, 14.2, -15.0])
    assert full_turn_share(h, 15.0) == pytest.approx(0.75)


def test_travel_by_hand() -> None:
    # a unit square walked round: every 2-step window moves sqrt(2) along a path of 2
    x, y = np.array([0.0, 1, 1, 0, 0]), np.array([0.0, 0, 1, 1, 0])
    assert travel(x, y, 2) == pytest.approx(math.sqrt(2) / 2)
    # a contact in the last of the 4 steps: of the three 2-step windows (steps 0-1, 1-2, 2-3)
    # only the last holds it and counts 0: (2/3) sqrt(2)/2
    hit = np.array([0, 0, 0, -1], dtype=np.int8)
    assert travel(x, y, 2, hit) == pytest.approx(2 / 3 * math.sqrt(2) / 2)
    # a straight line: displacement = path; standing still: 0; too short for one window: 0
    assert travel(np.arange(10.0), np.zeros(10), 3) == pytest.approx(1.0)
    assert travel(np.zeros(10), np.zeros(10), 3) == 0.0
    assert travel(np.arange(3.0), np.zeros(3), 3) == 0.0
    # 20 radii of 0.5 at 0.35 per iteration: ceil(28.57) = 29 iterations
    assert travel_window(BODY) == 29


def test_circler_travel_by_hand() -> None:
    # a regular polygon of 0.35 chords turning 15 degrees: radius R = 0.35 / (2 sin 7.5 deg);
    # 29 chords span 435 degrees = 75 degrees of arc: displacement 2 R sin(37.5 deg)... the
    # chord of 29 steps is 2 R |sin(29 * 7.5 deg)| over a path of 29 * 0.35
    p = circler(200)
    r = 0.35 / (2 * math.sin(math.radians(7.5)))
    want = 2 * r * abs(math.sin(math.radians(29 * 7.5))) / (29 * 0.35)
    assert travel(p[:, 0], p[:, 1], 29) == pytest.approx(want, rel=1e-9)


def _judge(claim_id: str, value: float) -> str:
    c = CLAIMS[claim_id]
    return verdict(value, value, c.threshold, c.direction)


def test_claim_1c_travel_separates_the_three_behaviours() -> None:
    assert METRIC_NEEDS[CLAIMS["1c"].metric] == ("training", "median")
    w = travel_window(BODY)
    lane = lane_follower(15 * 194)  # 15 whole laps of the loop (194 iterations each)
    circle = circler()
    bounce, hits = bouncer()
    # the lane follower: 360 degrees per 194 iterations = 5.15 laps per 1000; it travels
    assert laps_per_1000(lane[:, 2]) == pytest.approx(1000 / 194)
    assert _judge("1c", travel(lane[:, 0], lane[:, 1], w, np.zeros(2910, np.int8))) == PASS
    # the circler: 41.7 laps per 1000, every iteration at the full turn, and no travel
    assert laps_per_1000(circle[:, 2]) == pytest.approx(1000 * 15 / 360)
    assert full_turn_share(circle[:, 2], 15.0) == 1.0
    assert _judge("1c", travel(circle[:, 0], circle[:, 1], w)) == FAIL
    # the bouncer gets along the corridor (without its contacts it would pass), but a contact
    # every 17 iterations puts one in every 29-iteration window: travel 0
    assert travel(bounce[:, 0], bounce[:, 1], w) > CLAIMS["1c"].threshold
    assert travel(bounce[:, 0], bounce[:, 1], w, hits) == 0.0
    assert _judge("1c", travel(bounce[:, 0], bounce[:, 1], w, hits)) == FAIL


# --------------------------------------------------------------------------- 3b by hand


def test_restricted_mean_time_to_capture_by_hand() -> None:
    # all captured at 10, 20, 30: S = 1, 2/3, 1/3, 0 on [0,10), [10,20), [20,30), [30, ...):
    # area = 10 + 20/3 + 10/3 = 20 (the plain mean)
    assert restricted_mean([10, 20, 30], [True, True, True], 100.0) == pytest.approx(20.0)
    # the middle one censored at 20: S = 1 on [0,10), 2/3 on [10,30) (the censoring leaves it),
    # then the last at risk is captured: 0. Area to 40: 10 + 40/3; to 25: 10 + 2/3 * 15 = 20
    assert restricted_mean([10, 20, 30], [True, False, True], 40.0) == pytest.approx(10 + 40 / 3)
    assert restricted_mean([10, 20, 30], [True, False, True], 25.0) == pytest.approx(20.0)
    # nothing captured or nothing seen: the horizon (the slowest possible)
    assert restricted_mean([5, 7], [False, False], 50.0) == 50.0
    assert restricted_mean([], [], 50.0) == 50.0


def test_claim_3b_seek_speed_passes_and_fails() -> None:
    c = CLAIMS["3b"]
    assert c.metric == "seek_speed" and c.direction == ">="
    # the control sees one target and never takes it (censored at 400 > horizon 300): 300;
    # the trained brain takes two, 20 and 40 iterations after sight: S = 1, 1/2, 0: 20 + 10 = 30
    fast = seek_speed(([20, 40], [True, True]), ([400], [False]), 300.0)
    assert fast == pytest.approx(10.0) and _judge("3b", fast) == PASS
    # the same speed as the control's: 1
    same = seek_speed(([20, 40], [True, True]), ([20, 40], [True, True]), 300.0)
    assert same == pytest.approx(1.0) and _judge("3b", same) == FAIL


def test_sight_to_capture_by_hand() -> None:
    # along the x axis at 1 per iteration from x = 0 to 4 (4 iterations); rim to surface of a
    # disc of radius 0.5 at (5, 0): 5 - 0.5 - x - 0.5 <= range 2 once x >= 2 (pose 2)
    body = Body(0.5, 1.0, 15.0, 2.0, 180.0)
    poses = np.array([[x, 0.0, 0.0] for x in range(5)], dtype=float)
    ahead = Point(5, 0).buffer(0.5, 64)
    behind = Point(-2.5, 0).buffer(0.5, 64)  # in range at pose 0 (1.5), but behind: unseen
    near = Point(3, 0).buffer(0.5, 64)  # in view from pose 0, never captured
    s = sight_to_capture(poses, [(ahead, 3), (behind, None), (near, None)], body)
    # captured at 3, seen from 2: 3 - 2 + 1 = 2; near: censored at n - 0 = 4; behind: unseen
    assert s.durations == [2, 4] and s.captured == [True, False]


# --------------------------------------------------------------------------- 3a by hand


def _approach(turn_sum: float, target_xy: tuple[float, float]) -> tuple[np.ndarray, Any]:
    # 4 iterations from the origin heading 0, turning turn_sum / 4 each; the capture at step 3
    poses = _drive([turn_sum / 4] * 4, speed=1.0)
    return poses, Point(*target_xy).buffer(0.5, 64)


def test_sought_capture_by_hand() -> None:
    body = Body(0.5, 1.0, 15.0, 10.0, 180.0)
    contact = np.zeros(4, dtype=np.int8)
    contact[3] = 1
    # a target up and to the left (bearing +37 deg), off the straight path: turning 15 left
    # (habit 0) is exactly SEEK_TURN_MIN: sought; 14 is not
    assert SEEK_TURN_MIN == 15.0
    poses, t = _approach(20.0, (4, 3))
    # turned = heading change over steps t0=0 .. 3 = 3 of the 4 turns = 15
    assert sought_capture(poses, contact, 3, t, body, habit=0.0)
    poses, t = _approach(18.0, (4, 3))  # 13.5 over three steps
    assert not sought_capture(poses, contact, 3, t, body, habit=0.0)
    # a circler whose habit is 5 per iteration expects 15 in three steps: no excess
    poses, t = _approach(20.0, (4, 3))
    assert not sought_capture(poses, contact, 3, t, body, habit=5.0)
    # a right-hand circler (habit -5) turning right onto a target on its right: habit expects
    # the 15 it turned towards it; the same circler turning left onto a left target: sought
    poses, t = _approach(-20.0, (4, -3))
    assert not sought_capture(poses, contact, 3, t, body, habit=-5.0)
    poses, t = _approach(20.0, (4, 3))
    assert sought_capture(poses, contact, 3, t, body, habit=-5.0)
    # a contact in step 0: step 1 is its reflex turn (40 degrees towards the target), not the
    # network's; the approach starts at pose 2 and its 5 degrees are not seeking
    poses = _drive([0.0, 40.0, 5.0, 5.0], speed=1.0)
    bumped = np.array([-1, 0, 0, 1], dtype=np.int8)
    assert not sought_capture(poses, bumped, 3, Point(4, 3).buffer(0.5, 64), body, habit=0.0)
    # the same turn away from the target (it lies to the right): negative, not sought
    poses, t = _approach(20.0, (4, -3))
    assert not sought_capture(poses, contact, 3, t, body, habit=0.0)
    # a target straight ahead: driving on would hit it, whatever the turn
    poses, t = _approach(20.0, (4, 0.5))
    assert not sought_capture(poses, contact, 3, t, body, habit=0.0)


def test_contacts_per_target_by_hand() -> None:
    passes = [
        {"capture_order": ["a", "b", "c"], "sought": [False, False, True]},
        {"capture_order": ["b", "a", "c"], "sought": [True, False, False]},
    ]
    # a: never sought (inf); b: one capture before its sought one (1); c: sought at once (0)
    assert contacts_per_target(passes, "sought") == 1.0
    assert contacts_per_target([{"capture_order": ["a"], "sought": [False]}], "sought") == math.inf
    # only the first sought capture counts, whatever comes after: c sought at once (0)
    again = [
        {"capture_order": ["b", "c"], "sought": [False, s]} for s in (True, False, True)
    ]  # b never (inf), c 0: the median of [inf, 0] is inf; a third target d sought: 0
    assert contacts_per_target(again, "sought") == math.inf
    again[0]["capture_order"] += ["d"]
    again[0]["sought"] += [True]
    assert contacts_per_target(again, "sought") == 0.0
    # sought at the very first capture of training: no onset (D43), inf
    first = [{"capture_order": ["a"], "sought": [s]} for s in (True, False, True)]
    assert contacts_per_target(first, "sought") == math.inf
    assert contacts_per_target([{"capture_order": [], "sought": []}], "sought") == math.inf
    c = CLAIMS["3a"]
    assert c.metric == "contacts_per_target"
    assert _judge("3a", 1.0) == PASS and _judge("3a", math.inf) == FAIL


# --------------------------------------------------------------------------- per seed, claim 2


def _row(cells: int, collisions: int = 0) -> dict[str, Any]:
    return {"cells_visited": cells, "free_cells": 100, "collisions": collisions}


def test_motion_seed_metrics_and_claim_2_needs_getting_around() -> None:
    corridor = {"scenario": "c", "travel": 0.5, "laps_per_1000": 3.0, "full_turn_share": 0.1}
    last = {**corridor, "travel": 0.9, "laps_per_1000": 2.0, "full_turn_share": 0.05}
    record = {
        "train": [corridor, last],
        "tests": {
            # a corner circler: 9 cells against the control's 59 in two rooms
            "transfer": [
                {"trained": _row(4), "control": _row(29, 10)},
                {"trained": _row(5), "control": _row(30, 20)},
            ]
        },
    }
    m = motion_seed_metrics(record)
    assert m["last_pass_travel"] == 0.9 and m["first_pass_travel"] == 0.5
    assert m["last_pass_laps_per_1000"] == 2.0
    # (9 + 1) / (59 + 1) = 1/6; coverage 9 / 200 and 59 / 200
    assert m["transfer_coverage_ratio"] == pytest.approx(1 / 6)
    assert m["transfer_coverage_trained"] == pytest.approx(0.045)
    # no collisions against the control's 30: (0 + 1) / (30 + 1) would pass, but it covered
    # 1/6 of the control's cells: the seed counts 1
    assert m["transfer_ratio_covered"] == 1.0
    c = CLAIMS["2"]
    assert c.metric == "transfer_ratio_covered"
    assert COVERAGE_MIN == 0.5
    # no collisions against the control's 30: 1/31 would pass, but it went nowhere: 1, fails
    assert _judge("2", transfer_ratio_covered(1 / 31, 1 / 6)) == FAIL
    assert transfer_ratio_covered(1 / 31, 1 / 6) == 1.0
    # a worse ratio stays; at exactly half the control's cells the ratio counts as it is
    assert transfer_ratio_covered(2.0, 0.1) == 2.0
    assert _judge("2", transfer_ratio_covered(1 / 31, 0.5)) == PASS
    full = motion_seed_metrics(
        {**record, "tests": {"transfer": [{"trained": _row(50, 2), "control": _row(59, 29)}]}}
    )
    # (50 + 1) / (59 + 1) = 0.85 of the control's cells: the collision ratio (2 + 1) / (29 + 1)
    assert full["transfer_coverage_ratio"] == pytest.approx(51 / 60)
    assert full["transfer_ratio_covered"] == pytest.approx(0.1)
    s = METRICS["transfer_ratio_covered"](
        [{**m, "transfer_ratio": 1 / 31, "transfer_ratio_covered": 1.0, "seed": 0}]
    )
    assert s.per_seed == [1.0] and s.extra["coverage ratio"] == [pytest.approx(1 / 6)]
