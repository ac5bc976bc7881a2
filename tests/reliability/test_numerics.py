"""Numerical robustness: no NaN or inf ever enters the brain, and its invariants hold on every
iteration of long episodes in random, adversarial worlds with brain parameters anywhere in their
documented ranges (tests/helpers/worlds.py).

Every iteration checks: the observation is finite (distance in [0, 1], hue NO_HUE or in [0, 1],
contact one-hot or empty); the turn is finite and within max_turn; AR/RR outputs and actuator
activations are in [0, 1]; e is in [0, e_max]; the AR, RR, actuator weights and u stay in [0, 1];
every other array is finite. Every 100 iterations the brain's state reloads into a fresh brain
(the checkpoint check accepts what the dynamics produce).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from colornav.brain import Brain, BrainParams
from colornav.brain import equations as eq
from colornav.conventions import NO_HUE
from colornav.run.training import new_brain, new_world, seed_streams
from colornav.scenario import Scenario
from tests.helpers.reliability import record, size
from tests.helpers.worlds import random_scenario

EPISODES = size(25, 400)
ITERATIONS = size(400, 3000)
TOTAL = {"episodes": 0, "iterations": 0, "contacts": 0}


def check_observation(distance: np.ndarray, hue: np.ndarray, contact: np.ndarray) -> None:
    assert np.all(np.isfinite(distance)) and distance.min() >= 0.0 and distance.max() <= 1.0
    assert np.all((hue == NO_HUE) | ((hue >= 0.0) & (hue <= 1.0)))
    assert set(np.unique(contact)) <= {0.0, 1.0} and contact.sum() <= 1.0


def check_brain(brain: Brain, turn: float, params: BrainParams) -> None:
    assert np.isfinite(turn) and abs(turn) <= brain.max_turn
    t = brain.last
    assert t is not None
    for out in (t.ar, t.rr, t.actuator):
        assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
    e = brain.pi_e
    assert e.min() >= 0.0 and e.max() <= params.e_max
    for w in (brain.ar_weights, brain.rr_weights, brain.actuator_weights, brain.pi_u):
        assert np.all(np.isfinite(w)) and w.min() >= 0.0 and w.max() <= 1.0
    for a in (brain.pi_weights, brain.ci_weights, brain.ci_acceptance):
        assert np.all(np.isfinite(a))


def run_episode(scenario: Scenario, seed: int, iterations: int) -> int:
    """The training loop with every invariant checked at every iteration; returns contacts."""
    brain = new_brain(scenario, seed_streams(seed)[0])
    world = new_world(scenario.curriculum[0], scenario)
    innate, contacts = 0, 0
    for i in range(iterations):
        obs = world.sense()
        check_observation(obs.distance, obs.hue, obs.contact)
        turn = brain.step(obs.distance, obs.hue, obs.contact, innate, learn=True)
        check_brain(brain, turn, scenario.brain)
        step = world.step(turn)
        innate = int(step.behaviour)
        contacts += innate != 0
        if i % 100 == 99:
            fresh = new_brain(scenario, seed_streams(seed + 1)[0])
            fresh.load_state_dict(brain.state_dict())  # raises if a value left its range
        if i % 150 == 149 and not world.alive.any():
            world.reset()
    return contacts


@settings(
    max_examples=EPISODES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(seed=st.integers(0, 2**32 - 1))
def test_long_random_episodes_keep_every_invariant(seed: int) -> None:
    scenario = random_scenario(seed, ITERATIONS)
    assume(scenario is not None)  # no valid start pose or brain (1 seed in 6-7): draw another
    TOTAL["contacts"] += run_episode(scenario, seed, ITERATIONS)
    TOTAL["episodes"] += 1
    TOTAL["iterations"] += ITERATIONS


@pytest.fixture(scope="module", autouse=True)
def _figures() -> Iterator[None]:
    yield
    record("numerics", **TOTAL)


# --------------------------------------------------------------------------- the guards


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("where", ["distance", "hue", "contact"])
def test_non_finite_input_is_refused_and_changes_nothing(bad: float, where: str) -> None:
    brain = Brain(BrainParams(), 67, 15.0, np.random.default_rng(0))
    inputs = {"distance": np.full(67, 0.3), "hue": np.full(67, 0.6), "contact": np.zeros(67)}
    inputs["contact"][30] = 1.0
    before = brain.state_dict()
    inputs[where][12] = bad
    with pytest.raises(ValueError, match="finite"):
        brain.step(inputs["distance"], inputs["hue"], inputs["contact"], -1)
    after = brain.state_dict()
    assert all(np.array_equal(before[k], after[k]) for k in before)


def test_eq7_with_no_active_actuator_turns_zero() -> None:
    # (7) divides by sum_p y_p; with every y_p = 0 the guard returns no turn, not 0/0.
    directions = np.linspace(-15, 15, 11)
    assert eq.eq7_read_out(np.zeros(11), directions, 15.0) == 0.0
    tiny = np.full(11, 5e-324)  # the smallest positive double: the sum is still > 0
    turn = eq.eq7_read_out(tiny, directions, 15.0)
    assert np.isfinite(turn) and abs(turn) <= 15.0
    one = np.zeros(11)
    one[-1] = 1e-300
    assert eq.eq7_read_out(one, directions, 15.0) == pytest.approx(15.0, abs=1e-12)


def test_zero_and_maximal_inputs_keep_the_brain_finite() -> None:
    # Touching everything (distance 0), seeing nothing (NO_HUE), saturated weights and slopes.
    for params in (
        BrainParams(eta=1.0, gain=10.0, loss=1.0, alpha=100.0, tanh_slope=100.0, phi_ar=0.0),
        BrainParams(preset="literal", e_max=3.0, e0=3.0, m0=1e6),
    ):
        brain = Brain(params, 67, 180.0, np.random.default_rng(1))
        zero, nothing = np.zeros(67), np.full(67, NO_HUE)
        for i in range(300):
            contact = np.zeros(67)
            contact[i % 67] = 1.0
            hue = nothing if i % 2 else np.full(67, (i % 7) / 6)
            turn = brain.step(zero, hue, contact, (-1, 1, 0)[i % 3] if i % 3 != 2 else 0)
            check_brain(brain, turn, params)
        Brain(params, 67, 180.0, np.random.default_rng(2)).load_state_dict(brain.state_dict())


def test_association_and_activity_are_clipped_at_the_extremes() -> None:
    s = np.array([-1e300, 0.0, 1.1, 1e300])
    out = eq.eq5_association_output(s, 100.0, 1.1)  # (5)
    assert np.all(np.isfinite(out)) and out.min() == 0.0 and out.max() == 1.0
    e = np.array([[2.0, 2.0], [0.0, 1e-300]])
    eq.eq3_activity_update(e, np.array([0, 1]), 10.0, 1.0, 2.0)  # (3)
    assert np.all(np.isfinite(e)) and e.min() >= 0.0 and e.max() <= 2.0


def test_world_refuses_a_non_finite_turn() -> None:
    scenario = None
    for seed in range(50):
        scenario = random_scenario(seed)
        if scenario is not None:
            break
    assert scenario is not None
    world = new_world(scenario.curriculum[0], scenario)
    pose = world.pose
    for bad in (np.nan, np.inf):
        with pytest.raises(ValueError, match="finite"):
            world.step(bad)
    assert np.array_equal(world.pose, pose)
