"""Each equation (1)-(14) of paper section III against a value worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams
from colornav.brain import actuator as act
from colornav.brain import equations as eq
from colornav.brain import repertoires as rep
from colornav.brain.wiring import (
    actuator_directions,
    column_centres,
    column_windows,
    neighbourhood,
    sensor_to_column,
)


def test_eq1_pi_output_is_u_of_the_winner_only() -> None:
    # u = [0.2, 0.5, 0.9], winner 1 -> y = [0, 0.5, 0].
    u = np.array([[0.2, 0.5, 0.9]])
    assert eq.eq1_pi_outputs(u, np.array([1])).tolist() == [[0.0, 0.5, 0.0]]


def test_eq2_winner_is_nearest_prototype() -> None:
    # x = (0.5, 0.5); squared distances to (0,0), (1,1), (0.4,0.5) are 0.5, 0.5, 0.01 -> 2.
    w = np.array([[[0.0, 0.0], [1.0, 1.0], [0.4, 0.5]]])
    x = np.array([[0.5, 0.5]])
    assert eq.eq2_pi_winners(w, x).tolist() == [2]
    # A tie (0.5 vs 0.5) goes to the lower index.
    assert eq.eq2_pi_winners(w[:, :2], x).tolist() == [0]


def test_eq3_degree_of_activity() -> None:
    # gain 0.028, loss 0.013, winner 1:
    # e0 = 0.06 * (1 - 0.013) = 0.05922; e1 = 1.0 * 1.028 = 1.028; e2 = 2.0 * 0.987 = 1.974.
    e = np.array([[0.06, 1.0, 2.0]])
    eq.eq3_activity_update(e, np.array([1]), 0.028, 0.013, 2.0)
    assert e == pytest.approx(np.array([[0.05922, 1.028, 1.974]]))
    # The winner at the bound: 2.0 * 1.028 = 2.056, clipped to e_max = 2.
    e = np.array([[0.5, 2.0]])
    eq.eq3_activity_update(e, np.array([1]), 0.028, 0.013, 2.0)
    assert e == pytest.approx(np.array([[0.5 * 0.987, 2.0]]))


def test_eq3_runs_every_step_in_the_brain() -> None:
    # Without contact only eq. (3) changes e: winners x1.028, the others x0.987.
    b = Brain(BrainParams(), 9, 15.0, np.random.default_rng(0))
    before = b.pi_e
    d, h = np.full(9, 0.5), np.full(9, 0.3)
    b.step(d, h, np.zeros(9), 0)
    win = b.last.pi_winner  # type: ignore[union-attr]
    expect = before * 0.987
    expect[np.arange(25), win] = before[np.arange(25), win] * 1.028
    assert b.pi_e == pytest.approx(expect)


def test_eq4_ci_output_one_hot_and_acceptance_reasoning() -> None:
    # Winners [2, -1] with l = 3 -> rows [0, 0, 1] and [0, 0, 0] (silent column).
    assert eq.eq4_ci_outputs(np.array([2, -1]), 3).tolist() == [[0, 0, 1], [0, 0, 0]]
    # x = (0.9, 0.9): neuron 1 at (1, 1) is nearest (0.1414) but its m = 0.1 rejects it, so with
    # acceptance the winner is neuron 0 (distance 1.27 < 50); plain argmin (eq. 2) says 1.
    w = np.array([[[0.0, 0.0], [1.0, 1.0]]])
    x = np.array([[0.9, 0.9]])
    quiet = np.array([False])
    assert eq.eq4_ci_winners(w, x, quiet).tolist() == [1]
    assert eq.eq4_ci_winners(w, x, quiet, np.array([[50.0, 0.1]])).tolist() == [0]
    assert eq.eq4_ci_winners(w, x, quiet, np.array([[0.5, 0.1]])).tolist() == [-1]
    assert eq.eq4_ci_winners(w, x, np.array([True])).tolist() == [-1]


def test_eq5_piecewise_linear_output() -> None:
    # alpha 1.3, phi 1.1: s <= 1.1 -> 0; s = 1.5 -> 1.3 * 0.4 = 0.52; s >= 1.1 + 1/1.3 -> 1.
    s = np.array([1.0, 1.1, 1.5, 1.1 + 1 / 1.3, 2.0])
    assert eq.eq5_association_output(s, 1.3, 1.1) == pytest.approx([0, 0, 0.52, 1, 1])
    # s = x.w with PI weights 1 and CI weights w_ci: u_winner 0.6 + w_ci[winner 1] 0.7 = 1.3;
    # a silent CI column contributes nothing: 0.6.
    w_ci = np.array([[0.1, 0.7, 0.2], [0.1, 0.7, 0.2]])
    s2 = eq.eq5_association_sums(np.array([0.6, 0.6]), w_ci, np.array([1, -1]))
    assert s2 == pytest.approx([1.3, 0.6])


def test_eq6_actuator_tanh_of_weighted_sum() -> None:
    # a = w @ x = [0.1 + 0.1, 0.5] -> tanh(2.5 * 0.2) = tanh(0.5), tanh(1.25).
    w = np.array([[0.1, 0.2], [0.5, 0.0]])
    y = eq.eq6_actuator_activations(w, np.array([1.0, 0.5]), 2.5, np.empty(w.shape[0]))
    assert y == pytest.approx([math.tanh(0.5), math.tanh(1.25)])
    assert y == pytest.approx([0.462117, 0.848284], abs=1e-6)


def test_eq7_read_out_and_directions() -> None:
    # y = [0.5, 0.25, 0.25], w_j = [-15, 0, 15]: (-7.5 + 0 + 3.75) / 1.0 = -3.75.
    dirs = np.array([-15.0, 0.0, 15.0])
    assert eq.eq7_read_out(np.array([0.5, 0.25, 0.25]), dirs, 15.0) == pytest.approx(-3.75)
    # All inputs 0: the paper's ratio is 0/0; the choice is no turn.
    assert eq.eq7_read_out(np.zeros(3), dirs, 15.0) == 0.0
    # Literal w_j = 15(2j - r)/r, r = 3: j = 1, 2, 3 -> -5, 5, 15 (lopsided); even: -15, 0, 15.
    assert actuator_directions(3, 15.0, "paper") == pytest.approx([-5, 5, 15])
    assert actuator_directions(3, 15.0, "even") == pytest.approx([-15, 0, 15])
    assert actuator_directions(11, 15.0, "even")[5] == 0.0


def test_eq8_to_10_pi_learning() -> None:
    # l = 3, m = 1, eta = 0.5; h(i, j) = exp(-(i - j)^2 / 3): 1, 0.716531, 0.263597.
    h = neighbourhood(3)
    assert h[0] == pytest.approx([1.0, math.exp(-1 / 3), math.exp(-4 / 3)])
    w = np.array([[[0.0], [0.5], [1.0]]])
    u = np.array([[0.0, 0.5, 1.0]])
    e = np.array([[7.0, 7.0, 7.0]])  # after eq. (3); eq. (10) must use e(n) below
    e_before = np.array([[0.3, 0.6, 0.9]])
    x = np.array([[0.1]])
    win = rep.pi_learn(w, u, e, e_before, x, np.array([0]), 0.5, h)
    # (8): nearest to 0.1 is neuron 0.
    assert win.tolist() == [0]
    # (9): 0 + 0.5*1*0.1 = 0.05; 0.5 + 0.5*0.716531*(-0.4) = 0.356694;
    #      1 + 0.5*0.263597*(-0.9) = 0.881381.
    assert w[0, :, 0] == pytest.approx([0.05, 0.356694, 0.881381], abs=1e-6)
    # (10): u0 = 0 + 0.5*1*1*0.3/3 = 0.05; u1 = 0.5 + 0.5*0.716531*0.5*0.6/3 = 0.535827;
    #       u2 = 1 (1 - u = 0); e = 1 everywhere in the column.
    assert u[0] == pytest.approx([0.05, 0.535827, 1.0], abs=1e-6)
    assert e.tolist() == [[1.0, 1.0, 1.0]]


def test_eq9_map_update_at_small_rate() -> None:
    # rate 0.1, winner 1 of 2 neurons (h(1,0) = exp(-1/2) = 0.606531), x = 1:
    # w0 = 0 + 0.1*0.606531*1 = 0.0606531; w1 = 0.5 + 0.1*1*0.5 = 0.55.
    w = np.array([[[0.0], [0.5]]])
    rep.pi_map_update(w, np.array([[1.0]]), np.array([1]), 0.1, neighbourhood(2))
    assert w[0, :, 0] == pytest.approx([0.0606531, 0.55], abs=1e-7)


def test_eq11_12_ci_learning() -> None:
    # x = (0.8, 0.8); distances to (0,0), (0.5,0.5), (0.9,0.9): 1.1314, 0.4243, 0.1414.
    # m = [50, 50, 0.1] rejects neuron 2, so the winner (11) is neuron 1.
    # (12): w1 = 0.5 + 0.5*(0.8 - 0.5) = 0.65; m1 = 0.3*sqrt(2) = 0.424264 (before) or
    #       0.15*sqrt(2) = 0.212132 (after the update).
    for mode, m_expect in (("before", 0.3 * math.sqrt(2)), ("after", 0.15 * math.sqrt(2))):
        w = np.array([[[0.0, 0.0], [0.5, 0.5], [0.9, 0.9]]])
        m = np.array([[50.0, 50.0, 0.1]])
        win = rep.ci_learn(w, m, np.array([[0.8, 0.8]]), np.array([0]), 0.5, mode, "skip")
        assert win.tolist() == [1]
        assert w[0, 1] == pytest.approx([0.65, 0.65])
        assert w[0, 0].tolist() == [0.0, 0.0] and w[0, 2].tolist() == [0.9, 0.9]
        assert m[0] == pytest.approx([50.0, m_expect, 0.1])


def test_eq11_empty_acceptance() -> None:
    # Every m = 0.01 rejects x: "skip" learns nothing; "argmin" trains the nearest (neuron 1).
    w = np.array([[[0.0, 0.0], [0.9, 0.9]]])
    m = np.array([[0.01, 0.01]])
    x = np.array([[0.8, 0.8]])
    assert rep.ci_learn(w, m, x, np.array([0]), 0.5, "before", "skip").tolist() == [-1]
    assert w[0, 1].tolist() == [0.9, 0.9] and m[0].tolist() == [0.01, 0.01]
    assert rep.ci_learn(w, m, x, np.array([0]), 0.5, "before", "argmin").tolist() == [1]
    # w1 = 0.9 + 0.5*(0.8 - 0.9) = 0.85; m1 = 0.1*sqrt(2).
    assert w[0, 1] == pytest.approx([0.85, 0.85])
    assert m[0, 1] == pytest.approx(0.1 * math.sqrt(2))


def test_eq13_association_learning() -> None:
    # x one-hot at CI winner 1, eta 0.4: w1 = 0.5 + 0.4*1*(1 - 0.5) = 0.7; others keep
    # (x = 0 there). Column 1 has no CI winner (-1): unchanged.
    w = np.array([[0.1, 0.5, 0.0], [0.2, 0.2, 0.2]])
    rep.association_learn(w, np.array([0, 1]), np.array([1, -1]), 0.4)
    assert w == pytest.approx(np.array([[0.1, 0.7, 0.0], [0.2, 0.2, 0.2]]))
    # Same as the paper's vector form w + eta x (1 - w) with x = [0, 1, 0].
    x = np.array([0.0, 1.0, 0.0])
    w0 = np.array([0.1, 0.5, 0.0])
    assert w[0] == pytest.approx(w0 + 0.4 * x * (1 - w0))


def test_eq14_actuator_learning_and_teacher() -> None:
    # w = 0.2 everywhere; credited input 2 with x = 0.5, teacher y = [1, 0.5], eta 0.4:
    # w[0,2] = 0.2 + 0.4*1*0.5*0.8 = 0.36; w[1,2] = 0.2 + 0.4*0.5*0.5*0.8 = 0.28.
    w = np.full((2, 3), 0.2)
    act.actuator_learn(w, np.array([2]), np.array([0.5]), np.array([[1.0, 0.5]]), 0.4)
    assert w == pytest.approx(np.array([[0.2, 0.2, 0.36], [0.2, 0.2, 0.28]]))
    dirs = np.array([-15.0, 0.0, 15.0])
    # One-hot at the neuron nearest -12 degrees: [1, 0, 0].
    assert act.teacher(dirs, np.array([-12.0]), "onehot", 5.0).tolist() == [[1, 0, 0]]
    # Bump of width 5 around 0: exp(-225/50) = 0.011109 at +-15.
    y = act.teacher(dirs, np.array([0.0]), "bump", 5.0)
    assert y[0] == pytest.approx([0.011109, 1.0, 0.011109], abs=1e-6)


def test_wiring_windows_and_contact_columns() -> None:
    # 67 sensors, 25 columns: centres k*66/24 rounded, symmetric about sensor 33.
    c = column_centres(67, 25)
    assert c[0] == 0 and c[12] == 33 and c[24] == 66
    assert (c + c[::-1] == 66).all()
    win = column_windows(67, 25, 5)
    assert win[0].tolist() == [0, 1, 2, 3, 4]  # shifted inwards at the edge
    assert win[12].tolist() == [31, 32, 33, 34, 35]
    assert win[24].tolist() == [62, 63, 64, 65, 66]
    s2c = sensor_to_column(67, 25)
    assert s2c[0] == 0 and s2c[33] == 12 and s2c[66] == 24
    with pytest.raises(ValueError, match="window"):
        column_windows(3, 2, 5)
