"""Claim 3a (issue 15, 3a; docs/model.md D43): contacts per target before the first capture that
the target itself caused, with seeking that must appear through contacts.

Hand-worked inputs for the per-seed value (a learning brain's pattern, the nulls' patterns: sought
from the start, never sought), fixed seed sets that pass and fail the protocol's threshold, and
the counterfactual replay on scripted drivers whose paths are known: a homing driver that steers
onto the target it sees (caused), a blind driver that drives the very same turns whatever it sees
(not caused), and the hue-blind avoider, whose wall-avoiding turn onto a target in targets.yaml
the geometric test alone took for seeking.
"""

from __future__ import annotations

import math

import numpy as np

from colornav.reproduce.claims import FAIL, PASS, bootstrap, verdict
from colornav.reproduce.counterfactual import Start, caused, reached, replay_without
from colornav.reproduce.metrics_motion import contacts_per_target, motion_seed_metrics
from colornav.reproduce.null_agents import make_null_agent
from colornav.reproduce.plan import load_protocol
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import Scenario, StageSpec, load_scenario
from colornav.world.arena import Observation, World
from tests.helpers import SCENARIOS

CLAIM = {c.id: c for c in load_protocol().spec.claims}["3a"]
TINY = load_scenario(SCENARIOS / "tiny.yaml")
FOOD_HUE = TINY.classes["food"].hue


def _passes(*orders: list[tuple[str, bool]]) -> list[dict[str, object]]:
    return [
        {"capture_order": [t for t, _ in o], "sought_caused": [s for _, s in o]} for o in orders
    ]


# --------------------------------------------------------------------------- the per-seed value


def test_contacts_per_target_by_hand() -> None:
    # pass 1: a (not sought: the first capture ever), b sought, c not; pass 2: a sought, c not.
    # a: 1 capture before its sought one; b: 0; c: never (inf). Median of [1, 0, inf] = 1.
    passes = _passes([("a", False), ("b", True), ("c", False)], [("a", True), ("c", False)])
    assert contacts_per_target(passes) == 1.0
    # two of three targets never sought: the median target is not sought
    passes = _passes([("a", False), ("b", True), ("c", False)], [("a", False), ("c", False)])
    assert contacts_per_target(passes) == math.inf


def test_seeking_from_the_first_capture_is_no_onset() -> None:
    # a null whose every capture is flagged (an accident of its path, each pass the same)
    # would score 0 under "captures before the first sought one": it has no onset, so inf
    passes = _passes([("t6", True)], [("t6", True)])
    assert contacts_per_target(passes) == math.inf
    # the rule reads the first capture of training only: a later sought capture is an onset
    # (t1 never sought: inf; t6 and t2 sought at their first capture: 0; median 0)
    assert contacts_per_target(_passes([("t1", False), ("t6", True), ("t2", True)])) == 0.0


def test_never_sought_and_nothing_captured_are_inf() -> None:
    assert contacts_per_target(_passes([("a", False), ("b", False)])) == math.inf
    assert contacts_per_target(_passes([], [])) == math.inf


def test_the_geometric_flags_are_read_only_when_asked() -> None:
    passes = [
        {"capture_order": ["a", "b", "c"], "sought": [False, True, True], "sought_caused": [False]}
    ]
    # sought_caused is shorter: zip stops with it; b and c have no flag there and are left out
    assert contacts_per_target(passes) == math.inf
    # the geometric flags: a inf, b 0, c 0 (the median of two values is their mean: 0.5 for 0
    # and 1, inf with an inf)
    assert contacts_per_target(passes, "sought") == 0.0


def test_seed_metrics_need_the_counterfactual_flags() -> None:
    row = {"scenario": "targets", "capture_order": ["a"], "sought": [True]}
    assert "contacts_per_target" not in motion_seed_metrics({"train": [row], "tests": {}})
    row["sought_caused"] = [False]
    m = motion_seed_metrics({"train": [row], "tests": {}})
    assert m["contacts_per_target"] == math.inf
    assert m["contacts_per_target_geometric"] == math.inf  # sought at the first capture
    assert (m["train_sought_share"], m["train_sought_geometric_share"]) == (0.0, 1.0)


def _verdict(values: list[float]) -> str:
    _, lo, hi = bootstrap(values)
    return verdict(lo, hi, CLAIM.threshold, CLAIM.direction)


def test_fixed_seed_sets_pass_and_fail() -> None:
    assert (CLAIM.metric, CLAIM.threshold, CLAIM.direction) == ("contacts_per_target", 3.0, "<=")
    # a brain that seeks most targets after at most one capture each, on every seed: pass
    assert _verdict([0.0, 1.0, 1.0, 0.5, 0.0, 1.0, 0.0, 1.0]) == PASS
    # the nulls' patterns: never sought, or sought from the first capture on (both inf): fail
    nulls = [contacts_per_target(_passes([("t6", True)], [("t6", True)])) for _ in range(8)]
    assert _verdict(nulls) == FAIL


def test_every_null_of_the_issue_stands_beside_3a() -> None:
    want = {"no-colour", "u-frozen", "literal", "hue-blind", "random", "avoider"}
    assert want <= set(CLAIM.nulls)


# --------------------------------------------------------------------------- the replay


def _tiny(y: float) -> StageSpec:
    """tiny.yaml's corridor with the robot starting at height `y` heading +x: from y = 1 the
    straight path passes 0.3 below the target at (17, 2.5)."""
    st = TINY.curriculum[0]
    return st.model_copy(update={"start": st.start.model_copy(update={"y": y})})


class Homing:
    """Turns towards the mean bearing of the rays that see the target's hue (at most 15 deg)."""

    name, senses = "homing", True

    def __init__(self, sc: Scenario) -> None:
        s = sc.robot.sensors
        self.angles = np.linspace(-s.fov / 2.0, s.fov / 2.0, s.count)

    def turn(self, obs: Observation | None, innate: int) -> float:
        assert obs is not None
        sees = np.abs(obs.hue - FOOD_HUE) < 1e-6
        return float(np.clip(self.angles[sees].mean(), -15.0, 15.0)) if sees.any() else 0.0


class Blind:
    """Drives a fixed list of turns, whatever it senses."""

    name, senses = "blind", False

    def __init__(self, turns: list[float]) -> None:
        self.turns, self.i = list(turns), 0

    def turn(self, obs: Observation | None, innate: int) -> float:
        self.i += 1
        return self.turns[self.i - 1] if self.i <= len(self.turns) else 0.0


def _homing_pass() -> tuple[World, list[float], int]:
    world = World(_tiny(1.0), TINY.classes, TINY.robot)
    agent, turns = Homing(TINY), []
    for t in range(200):
        obs = world.sense()
        turns.append(agent.turn(obs, 0))
        if world.step(turns[-1]).captured >= 0:
            return world, turns, t
    raise AssertionError("the homing driver must capture the target")


def test_homing_is_caused_and_the_same_turns_driven_blind_are_not() -> None:
    world, turns, t_cap = _homing_pass()
    target = world.objects.geoms[0]
    # first sight: at once (the target is 15 ahead, within range, in the field of view)
    assert caused(Start(Homing(TINY), True, None), world, 0, t_cap, 0, target)
    # the blind driver takes the same path (it captures at the same iteration) but would
    # have taken it without the target too
    assert not caused(Start(Blind(turns), True, None), world, 0, t_cap, 0, target)


def test_the_replay_without_the_target_drives_straight_past_it() -> None:
    world, _, t_cap = _homing_pass()
    poses = replay_without(Start(Homing(TINY), True, None), world, 0, 0, 2 * t_cap)
    # no target hue to see: straight along y = 1, which misses the target's place by 0.3
    np.testing.assert_allclose(poses[: t_cap + 1, 1], 1.0)
    assert not reached(poses, world.objects.geoms[0], world.radius)


def test_a_brain_replay_reproduces_its_pass_bit_for_bit() -> None:
    # removing the target after its capture changes nothing: the replay is the pass itself
    sc = TINY
    st = _tiny(2.5)
    brain = make_brain(sc, {}, 3)
    start = Start(make_brain(sc, {}, 3), True, None)
    world = World(st, sc.classes, sc.robot)
    res = run_pass(brain, world, st.iterations, True)
    t_cap = int(res["row"]["capture_iterations"][0])
    poses = np.stack([res["traj"][k] for k in ("x", "y", "heading")], axis=1)
    again = replay_without(start, world, t_cap + 1, 0, st.iterations - t_cap - 1)
    np.testing.assert_array_equal(again.astype(np.float32), poses[t_cap + 1 :])


def test_the_avoiders_turn_onto_a_target_is_not_seeking() -> None:
    # in targets.yaml the avoider turns away from a wall onto t6 (iteration 192, first seen at
    # 156): straight on would have missed it and it turned 124 deg towards it, so the geometric
    # test took it for seeking; without t6 it turns the same way and gets there all the same
    sc = load_scenario(SCENARIOS / "targets.yaml")
    st = sc.curriculum[0].model_copy(update={"iterations": 220})
    world = World(st, sc.classes, sc.robot)
    row = run_pass(make_null_agent("avoider", sc.robot, 0), world, 220, True)["row"]
    assert row["capture_order"] == ["t6"]
    assert row["sought"] == [True]
    assert row["sought_caused"] == [False]
