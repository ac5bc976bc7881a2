"""actuator_budget (D29): synaptic scaling of the actuator weights after eq. (14)."""

from __future__ import annotations

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams
from colornav.brain import actuator as act
from colornav.brain import equations as eq
from colornav.brain.wiring import actuator_directions

N, Q, R = 67, 25, 11
WALL = 0.667


def test_scaling_bounds_each_half_and_keeps_the_ratios() -> None:
    rng = np.random.default_rng(1)
    w = rng.uniform(0.0, 0.9, (R, 2 * Q))
    w[3] = 0.01  # a neuron whose sums are within the budget: untouched
    before = w.copy()
    act.scale_to_budget(w, Q, 1.0)
    for half in (slice(0, Q), slice(Q, 2 * Q)):
        sums = w[:, half].sum(axis=1)
        assert np.all(sums <= 1.0 + 1e-12)
        over = before[:, half].sum(axis=1) > 1.0
        np.testing.assert_allclose(sums[over], 1.0)
        # one factor per neuron and half: what each column was taught keeps its proportion
        ratio = w[:, half] / before[:, half]
        np.testing.assert_allclose(ratio, ratio[:, :1] * np.ones((1, Q)))
    np.testing.assert_array_equal(w[3], before[3])


def test_a_bounded_sum_keeps_the_nearer_side_winning_in_eq7() -> None:
    # Six left columns taught to turn right (neuron 0), six right columns to turn left (10),
    # as eq. (14) leaves them after many contacts: weights near 1, RR near the wall on the left
    # twice that on the right. Unbounded, both extremes saturate in eq. (6) and eq. (7) gives
    # (almost) no turn; with the budget the sums stay graded and the robot turns right.
    d = actuator_directions(R, 15.0, "even")
    w = np.zeros((R, 2 * Q))
    left, right = np.arange(19, 25), np.arange(0, 6)
    w[0, Q + left] = 0.9
    w[R - 1, Q + right] = 0.9
    x = np.zeros(2 * Q)
    x[Q + left] = 0.6
    x[Q + right] = 0.3
    free = eq.eq7_read_out(eq.eq6_actuator_activations(w, x, 2.5, np.empty(w.shape[0])), d, 15.0)
    act.scale_to_budget(w, Q, 1.0)
    bounded = eq.eq7_read_out(eq.eq6_actuator_activations(w, x, 2.5, np.empty(w.shape[0])), d, 15.0)
    assert abs(free) < 0.1
    assert bounded < -2.0


def _train(budget: float) -> Brain:
    """Repulsive contacts (one per run), 12 rounds at sensors all over the right half."""
    b = Brain(BrainParams(actuator_budget=budget), N, 15.0, np.random.default_rng(0))
    for _ in range(12):
        for s in range(0, 33, 2):
            contact = np.zeros(N)
            contact[s] = 1.0
            b.step(np.full(N, 0.05), np.full(N, WALL), contact, -1)
            b.step(np.ones(N), np.full(N, -1.0), np.zeros(N), 0)  # ends the contact run
    return b


@pytest.mark.parametrize("budget", [0.5, 1.0])
def test_brain_keeps_every_neuron_within_the_budget(budget: float) -> None:
    w = _train(budget).actuator_weights
    assert np.all(w[:, :Q].sum(axis=1) <= budget + 1e-12)
    assert np.all(w[:, Q:].sum(axis=1) <= budget + 1e-12)
    assert w[R - 1, Q:].sum() == pytest.approx(budget)  # the left-turn neuron was taught


def test_default_is_the_papers_unbounded_rule() -> None:
    assert BrainParams(preset="literal").actuator_budget == 0.0
    w = _train(0.0).actuator_weights
    assert w[R - 1, Q:].sum() > 2.0  # eq. (14) alone: every taught column adds to the sum
