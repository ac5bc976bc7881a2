"""Lifelong-learning extensions of the brain (issue 16): surprise-gated lessons, u depression,
attraction that spares the PI map (attract_pi_rate, D46), the contact lessons' narrow
neighbourhood (contact_width, D47), RR's budget (rr_budget, D48) and metaplasticity
(consolidation_contacts, D49)."""

from __future__ import annotations

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams
from colornav.store.npz import CheckpointError

N = 67
WALL = 0.667
MAX_TURN = 15.0


def pressed(sensor: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A wall filling the view at distance 0.05, touched at `sensor`."""
    contact = np.zeros(N)
    contact[sensor] = 1.0
    return np.full(N, 0.05), np.full(N, WALL), contact


def steered(p: BrainParams, side: float) -> Brain:
    """A brain whose actuator turns the learned turn (eq. 7) to `side` (+1 left, -1 right) at
    full strength whenever RR of any column is active, so its pre-contact turn is known."""
    b = Brain(p, N, MAX_TURN, np.random.default_rng(0))
    state = b.state_dict()
    act = np.zeros_like(state["act_w"])
    j = int(np.argmax(b.directions)) if side > 0 else int(np.argmin(b.directions))
    act[j, p.columns :] = 1.0  # every RR input drives the extreme neuron of that side
    state["act_w"] = act
    state["rr_w"] = np.ones_like(state["rr_w"])
    state["pi_u"] = np.ones_like(state["pi_u"])
    b.load_state_dict(state)
    return b


def lesson(b: Brain, sensor: int) -> dict[str, np.ndarray]:
    """The weights after one quiet iteration (the wall in view) and a contact at `sensor`."""
    d, h, _ = pressed(sensor)
    b.step(d, h, np.zeros(N), 0)
    b.step(*pressed(sensor), -1)
    return b.state_dict()


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_surprise_gate_scales_every_rule_like_a_smaller_eta(side: float) -> None:
    # A contact on the right (sensor 10) makes the reflex turn left (+1). A brain that was
    # already turning left at full max_turn (side +1: a = 1, g = 0) learns nothing; one that was
    # turning right, towards the wall (side -1: a = -1, g = 1), takes the full lesson of eta.
    gated = steered(BrainParams(surprise_turn=1.0), side)
    d, h, _ = pressed(10)
    learned = gated.step(d, h, np.zeros(N), 0)
    assert learned == pytest.approx(side * MAX_TURN)
    turn = gated.step(*pressed(10), -1)
    away = learned * np.sign(turn) / MAX_TURN  # +1: was turning away, -1: towards
    g = min(max(1.0 - away / 1.0, 0.0), 1.0)
    plain = steered(BrainParams(eta=0.4 * g if g > 0 else 0.4), side)
    ref = lesson(plain, 10) if g > 0 else None
    got = gated.state_dict()
    for key in ("pi_w", "pi_u", "ci_w", "ci_m", "rr_w", "act_w"):
        if g == 1.0:
            assert ref is not None
            np.testing.assert_array_equal(got[key], ref[key], err_msg=key)
        else:
            assert g == 0.0
            untouched = steered(BrainParams(surprise_turn=1.0), side).state_dict()
            np.testing.assert_array_equal(got[key], untouched[key], err_msg=key)


def test_surprise_gate_half_lesson_equals_half_eta() -> None:
    # Hand-worked: learned turn 7.5 deg away (a = 0.5) with surprise_turn 1 gives g = 0.5, so the
    # lesson is the one of eta 0.2. Set the learned turn through the checkpointed state.
    p = BrainParams(surprise_turn=1.0)
    gated = Brain(p, N, MAX_TURN, np.random.default_rng(3))
    plain = Brain(BrainParams(eta=0.2), N, MAX_TURN, np.random.default_rng(3))
    state = gated.state_dict()
    # The reflex for a contact at sensor 10 (right side) turns left: +1.
    state["learned_turn"] = np.array(7.5)
    gated.load_state_dict(state)
    turn = gated.step(*pressed(10), -1)
    assert turn > 0
    plain.step(*pressed(10), -1)
    a, b = gated.state_dict(), plain.state_dict()
    for key in ("pi_w", "pi_u", "pi_e", "ci_w", "ci_m", "rr_w", "act_w"):
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def test_surprise_gate_off_by_default_and_in_literal() -> None:
    assert BrainParams(preset="literal").surprise_turn == 0.0
    assert (
        "learned_turn"
        not in Brain(
            BrainParams(surprise_turn=0.0), N, MAX_TURN, np.random.default_rng(0)
        ).state_dict()
    )


def test_learned_turn_is_checkpointed() -> None:
    p = BrainParams(surprise_turn=0.5)
    a = steered(p, 1.0)
    d, h, _ = pressed(10)
    a.step(d, h, np.zeros(N), 0)
    b = Brain(p, N, MAX_TURN, np.random.default_rng(9))
    b.load_state_dict(a.state_dict())
    assert float(b.state_dict()["learned_turn"]) == pytest.approx(MAX_TURN)
    a.step(*pressed(10), -1)
    b.step(*pressed(10), -1)
    for k, v in a.state_dict().items():
        np.testing.assert_array_equal(v, b.state_dict()[k], err_msg=k)


def test_u_depression_hand_worked() -> None:
    # u0 = 0.5, e before the contact = e0 = 0.06 for every neuron; after eq. (10)
    # u' = 0.5 + eta h (1 - 0.5) 0.06 / 3, then u'' = u' - eta kappa (1 - h) u'.
    kappa, eta = 0.5, 0.4
    p = BrainParams(u0=0.5, u_depression=kappa, eta=eta, pi_learning="contact")
    b = Brain(p, N, MAX_TURN, np.random.default_rng(0))
    b.step(*pressed(33), -1)
    trace = b.last
    assert trace is not None
    col = trace.contact_column
    w = b.pi_weights[col]
    # the PI winner of the contact column: the prototype nearest the contact window (all 0.05)
    x = np.full(p.window, 0.05)
    before = Brain(BrainParams(u0=0.5, eta=eta), N, MAX_TURN, np.random.default_rng(0))
    i = int(np.argmin(((before.pi_weights[col] - x) ** 2).sum(axis=1)))
    hrow = np.exp(-((np.arange(p.neurons) - i) ** 2) / p.neurons)
    u1 = 0.5 + eta * hrow * 0.5 * 0.06 / 3.0
    u2 = u1 - eta * kappa * (1.0 - hrow) * u1
    np.testing.assert_allclose(b.pi_u[col], u2, rtol=0, atol=1e-15)
    assert w.shape == (p.neurons, p.window)
    # other columns are untouched
    others = np.delete(np.arange(p.columns), col)
    np.testing.assert_array_equal(b.pi_u[others], 0.5)


def test_attract_pi_rate_hand_worked() -> None:
    # D46: an attractive contact at sensor 33 (the whole view a target at distance 0.05) with
    # attract_pi_rate r = 0.5 and eta = 0.4. PI (8)-(10) runs at eta r = 0.2 in the contact
    # column: winner i = the prototype nearest the window (all 0.05), h(i, j) = exp(-(j-i)^2 / l),
    # w_j' = w_j + 0.2 h (0.05 - w_j), u_j' = 0.5 + 0.2 h (1 - 0.5) e0 / 3 with e0 = 0.06, e' = 1;
    # AR (13) at the full eta: its weight from the CI winner w' = w + 0.4 (1 - w).
    eta, r = 0.4, 0.5
    kw = {"u0": 0.5, "eta": eta, "capture_input": "current"}
    p = BrainParams(attract_pi_rate=r, **kw)
    b = Brain(p, N, MAX_TURN, np.random.default_rng(0))
    before = Brain(BrainParams(**kw), N, MAX_TURN, np.random.default_rng(0))
    b.step(*pressed(33), 1)
    trace = b.last
    assert trace is not None
    col = trace.contact_column
    x = np.full(p.window, 0.05)
    w0 = before.pi_weights[col]
    i = int(np.argmin(((w0 - x) ** 2).sum(axis=1)))
    hrow = np.exp(-((np.arange(p.neurons) - i) ** 2) / p.neurons)
    g = eta * r * hrow
    np.testing.assert_allclose(b.pi_weights[col], w0 + g[:, None] * (x - w0), rtol=0, atol=1e-15)
    np.testing.assert_allclose(b.pi_u[col], 0.5 + g * 0.5 * 0.06 / 3.0, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(b.pi_e[col], 1.0)
    moved = np.flatnonzero(b.ar_weights[col] != before.ar_weights[col])
    assert moved.size == 1
    k = int(moved[0])
    a0 = before.ar_weights[col, k]
    assert b.ar_weights[col, k] == pytest.approx(a0 + eta * (1.0 - a0), abs=1e-15)


def test_attract_pi_rate_zero_leaves_the_map_and_u_and_spares_repulsion() -> None:
    kw = {"u0": 0.5, "capture_input": "current"}
    spared = Brain(BrainParams(attract_pi_rate=0.0, **kw), N, MAX_TURN, np.random.default_rng(1))
    plain = Brain(BrainParams(**kw), N, MAX_TURN, np.random.default_rng(1))
    w, u = spared.pi_weights, spared.pi_u
    spared.step(*pressed(20), 1)  # attraction: PI untouched (e reset by (10) all the same)
    np.testing.assert_array_equal(spared.pi_weights, w)
    np.testing.assert_array_equal(spared.pi_u, u)
    assert not np.array_equal(spared.ar_weights, plain.ar_weights)  # AR learnt at eta
    # a repulsive contact teaches PI at the full eta, as without the option
    a = Brain(BrainParams(attract_pi_rate=0.0, **kw), N, MAX_TURN, np.random.default_rng(2))
    c = Brain(BrainParams(**kw), N, MAX_TURN, np.random.default_rng(2))
    a.step(*pressed(20), -1)
    c.step(*pressed(20), -1)
    for key, v in c.state_dict().items():
        np.testing.assert_array_equal(a.state_dict()[key], v, err_msg=key)


def test_attract_pi_rate_off_by_default_and_in_literal() -> None:
    assert BrainParams().attract_pi_rate == 1.0
    assert BrainParams(preset="literal").attract_pi_rate == 1.0


def test_contact_width_hand_worked() -> None:
    # D47: a repulsive contact at sensor 33 (the whole view a wall at distance 0.05) with
    # contact_width s = 0.25, eta = 0.4, l = 12. PI (8)-(10) in the contact column uses
    # h_c(i, j) = exp(-(j - i)^2 / (0.25 * 12)) = exp(-(j - i)^2 / 3): one neuron away
    # exp(-1/3) = 0.7165, three away exp(-3) = 0.0498 (the paper's h: exp(-9/12) = 0.472).
    # w_j' = w_j + 0.4 h_c (0.05 - w_j), u_j' = 0.5 + 0.4 h_c (1 - 0.5) e0 / 3, e0 = 0.06.
    eta, s = 0.4, 0.25
    kw = {"u0": 0.5, "eta": eta}
    b = Brain(BrainParams(contact_width=s, **kw), N, MAX_TURN, np.random.default_rng(0))
    before = Brain(BrainParams(**kw), N, MAX_TURN, np.random.default_rng(0))
    b.step(*pressed(33), -1)
    trace = b.last
    assert trace is not None
    col = trace.contact_column
    x = np.full(b.params.window, 0.05)
    w0 = before.pi_weights[col]
    i = int(np.argmin(((w0 - x) ** 2).sum(axis=1)))
    hrow = np.exp(-((np.arange(12) - i) ** 2) / 3.0)
    j3 = i + 3 if i + 3 < 12 else i - 3
    assert hrow[j3] == pytest.approx(0.0498, abs=1e-4)
    g = eta * hrow
    np.testing.assert_allclose(b.pi_weights[col], w0 + g[:, None] * (x - w0), rtol=0, atol=1e-15)
    np.testing.assert_allclose(b.pi_u[col], 0.5 + g * 0.5 * 0.06 / 3.0, rtol=0, atol=1e-15)
    # the winner moves by eta as with the paper's h; a neuron 3 away by 0.4 * 0.0498 only
    np.testing.assert_allclose(b.pi_weights[col, i], w0[i] + eta * (x - w0[i]), atol=1e-15)


def test_contact_width_one_is_the_paper_neighbourhood() -> None:
    from colornav.brain.wiring import neighbourhood

    idx = np.arange(12, dtype=np.float64)
    i, j = idx[:, None], idx[None, :]
    # width 1: the paper's h(i, j) = exp(-(i - j)^2 / l), bit for bit
    np.testing.assert_array_equal(neighbourhood(12, 1.0), np.exp(-((i - j) ** 2) / 12))
    assert neighbourhood(12, 0.25)[0, 1] == pytest.approx(np.exp(-1.0 / 3.0), abs=1e-15)


def test_rr_budget_hand_worked() -> None:
    # D48: one column's RR weights (0.5, 0.3, 0.2, 0, ...) with budget 0.6. A repulsive lesson
    # on the first neuron at eta 0.4 (eq. 13): 0.5 + 0.4 (1 - 0.5) = 0.7; the sum is
    # 0.7 + 0.3 + 0.2 = 1.2 > 0.6, so every weight is scaled by 0.6 / 1.2 = 0.5:
    # (0.35, 0.15, 0.1, 0, ...): the row sums to the budget, and the potentiated weight's share
    # rose (0.5 / 1.0 -> 0.35 / 0.6) while the others fell by half.
    from colornav.brain import equations as eq

    w = np.zeros((2, 12))
    w[0, :3] = 0.5, 0.3, 0.2
    w[1, :] = 0.01  # another column, within its budget: untouched
    w[0, 0] = eq.eq13_association_step(w[0, 0], 0.4)
    for scale in (eq.eq13_rr_budget_row, eq.eq13_rr_budget_row_jit):
        v = w.copy()
        scale(v, 0, 0.6)
        scale(v, 1, 0.6)
        np.testing.assert_allclose(v[0, :3], [0.35, 0.15, 0.1], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(v[0, 3:], 0.0)
        assert v[0].sum() == pytest.approx(0.6, abs=1e-15)
        np.testing.assert_array_equal(v[1], w[1])


def test_rr_budget_in_a_repulsive_contact_and_not_in_an_attractive_one() -> None:
    kw = {"u0": 0.5, "capture_input": "current"}
    b = Brain(BrainParams(rr_budget=0.6, **kw), N, MAX_TURN, np.random.default_rng(3))
    state = b.state_dict()
    state["rr_w"] = np.full_like(state["rr_w"], 0.2)  # 12 x 0.2 = 2.4: over the budget
    state["ar_w"] = np.full_like(state["ar_w"], 0.2)
    b.load_state_dict(state)
    b.step(*pressed(20), 1)  # attraction: AR learns, RR and its budget untouched
    np.testing.assert_array_equal(b.state_dict()["rr_w"], 0.2)
    assert b.state_dict()["ar_w"].sum(axis=1).max() > 2.4
    b.step(*pressed(20), -1)
    rr = b.state_dict()["rr_w"]
    learnt = np.flatnonzero(np.abs(rr.sum(axis=1) - 2.4) > 1e-12)
    assert learnt.size >= 1  # the contact column (and, colour_learning hue, its hue's columns)
    np.testing.assert_allclose(rr[learnt].sum(axis=1), 0.6, rtol=0, atol=1e-12)
    for c in learnt:  # the potentiated weight is the largest: 0.2 + 0.4 (1 - 0.2) = 0.52 scaled
        k = int(np.argmax(rr[c]))
        assert rr[c, k] == pytest.approx(0.52 * 0.6 / (0.52 + 11 * 0.2), abs=1e-12)


def test_contact_width_and_rr_budget_off_by_default_and_in_literal() -> None:
    for p in (BrainParams(), BrainParams(preset="literal")):
        assert p.contact_width == 1.0
        assert p.rr_budget == 0.0


def test_consolidation_equations_hand_worked() -> None:
    # D49: experience m = min(n / N, 1): 3 contacts of N = 4 give 0.75, 10 give 1, 0 give 0.
    # A protective value b = 0.2 whose paper value is a = 1 (a gate): a + m (b - a) at
    # m = 0.75 is 1 + 0.75 (0.2 - 1) = 0.4; at m = 0 the paper's 1, at m = 1 b itself.
    from colornav.brain import equations as eq

    for exp_f, cons_f in (
        (eq.d49_experience, eq.d49_consolidated),
        (eq.d49_experience_jit, eq.d49_consolidated_jit),
    ):
        assert exp_f(3, 4) == 0.75
        assert exp_f(10, 4) == 1.0
        assert exp_f(0, 4) == 0.0
        assert cons_f(1.0, 0.2, 0.75) == pytest.approx(0.4, abs=1e-15)
        assert cons_f(1.0, 0.2, 0.0) == 1.0
        assert cons_f(1.0, 0.2, 1.0) == pytest.approx(0.2, abs=1e-15)
    h, hc = np.array([1.0, 0.5]), np.array([1.0, 0.1])
    np.testing.assert_allclose(eq.d49_consolidated(h, hc, 0.5), [1.0, 0.3], rtol=0, atol=1e-15)


PROTECTIVE = {
    "contact_width": 0.25,
    "u_depression": 0.5,
    "surprise_turn": 0.5,
    "contact_run_lessons": 1,
    "attract_pi_rate": 0.0,
}


def test_consolidation_naive_column_learns_by_the_papers_rules() -> None:
    # A naive column (m = 0) takes the lesson of a brain without any protective option, bit for
    # bit, and its count of contacts becomes 1; no other column's count moves.
    kw = {"u0": 0.5, "eta": 0.4}
    b = Brain(
        BrainParams(consolidation_contacts=4, **PROTECTIVE, **kw),
        N,
        MAX_TURN,
        np.random.default_rng(0),
    )
    plain = Brain(BrainParams(**kw), N, MAX_TURN, np.random.default_rng(0))
    b.step(*pressed(33), -1)
    plain.step(*pressed(33), -1)
    got, ref = b.state_dict(), plain.state_dict()
    for key in ("pi_w", "pi_u", "pi_e", "ci_w", "ci_m", "rr_w", "act_w"):
        np.testing.assert_array_equal(got[key], ref[key], err_msg=key)
    trace = b.last
    assert trace is not None
    count = np.zeros(b.params.columns, dtype=np.int64)
    count[trace.contact_column] = 1
    np.testing.assert_array_equal(got["experience"], count)


def test_consolidation_half_experienced_column_hand_worked() -> None:
    # N = 2 and a column with one contact so far: m = 0.5. With contact_width 0.25 (h_c =
    # exp(-(j - i)^2 / 3)) and u_depression 0.5, PI learning uses h_m = h + 0.5 (h_c - h),
    # h = exp(-(j - i)^2 / 12), and the depression kappa_m = 0 + 0.5 * 0.5 = 0.25:
    # u' = 0.5 + 0.4 h_m (1 - 0.5) 0.06 / 3, u'' = u' - 0.4 * 0.25 (1 - h_m) u'.
    eta = 0.4
    kw = {"u0": 0.5, "eta": eta, "contact_width": 0.25, "u_depression": 0.5}
    p = BrainParams(consolidation_contacts=2, **kw)
    probe = Brain(p, N, MAX_TURN, np.random.default_rng(0))
    probe.step(*pressed(33), -1)
    trace = probe.last
    assert trace is not None
    col = trace.contact_column
    b = Brain(p, N, MAX_TURN, np.random.default_rng(0))
    state = b.state_dict()
    state["experience"][col] = 1
    b.load_state_dict(state)
    x = np.full(p.window, 0.05)
    w0 = b.pi_weights[col]
    i = int(np.argmin(((w0 - x) ** 2).sum(axis=1)))
    b.step(*pressed(33), -1)
    d2 = (np.arange(12) - i) ** 2
    hm = np.exp(-d2 / 12.0) + 0.5 * (np.exp(-d2 / 3.0) - np.exp(-d2 / 12.0))
    g = eta * hm
    u1 = 0.5 + g * 0.5 * 0.06 / 3.0
    np.testing.assert_allclose(b.pi_weights[col], w0 + g[:, None] * (x - w0), rtol=0, atol=1e-15)
    np.testing.assert_allclose(b.pi_u[col], u1 - eta * 0.25 * (1.0 - hm) * u1, rtol=0, atol=1e-15)
    assert b.state_dict()["experience"][col] == 2


def test_consolidation_run_lessons_scaled_by_experience() -> None:
    # contact_run_lessons 1: the second contact of a run teaches nothing once experienced; a
    # column of experience m teaches it at eta (1 - m): with N = 4 and 3 contacts so far
    # (m = 0.75) the second contact's lesson is that of eta 0.4 * 0.25 = 0.1.
    kw = {"u0": 0.5, "contact_run_lessons": 1}
    p = BrainParams(consolidation_contacts=4, **kw)
    b = Brain(p, N, MAX_TURN, np.random.default_rng(5))
    plain = Brain(BrainParams(eta=0.1), N, MAX_TURN, np.random.default_rng(5))
    b.step(*pressed(33), -1)  # the run's first contact (m = 0: the paper's lesson)
    trace = b.last
    assert trace is not None
    col = trace.contact_column
    state = b.state_dict()
    state["experience"][col] = 3
    b.load_state_dict(state)
    ref = state.copy()
    del ref["experience"]  # the rest, the run so far included (run_length, reflex_since)
    plain.load_state_dict(ref)
    b.step(*pressed(33), -1)
    plain.step(*pressed(33), -1)
    for key in ("pi_w", "pi_u", "ci_w", "ci_m", "rr_w", "act_w"):
        np.testing.assert_array_equal(b.state_dict()[key], plain.state_dict()[key], err_msg=key)


def test_consolidation_off_by_default_and_in_literal_and_checkpointed() -> None:
    for p in (BrainParams(), BrainParams(preset="literal")):
        assert p.consolidation_contacts == 0
        assert "experience" not in Brain(p, N, MAX_TURN, np.random.default_rng(0)).state_dict()
    p = BrainParams(consolidation_contacts=3, **PROTECTIVE)
    a = Brain(p, N, MAX_TURN, np.random.default_rng(4))
    for sensor in (33, 10, 33, 50):
        a.step(*pressed(sensor), -1)
        a.step(np.ones(N), np.full(N, -1.0), np.zeros(N), 0)
    b = Brain(p, N, MAX_TURN, np.random.default_rng(8))
    b.load_state_dict(a.state_dict())
    assert a.state_dict()["experience"].sum() == 4
    for sensor in (20, 33):
        a.step(*pressed(sensor), -1)
        b.step(*pressed(sensor), -1)
    for k, v in a.state_dict().items():
        np.testing.assert_array_equal(v, b.state_dict()[k], err_msg=k)
    bad = a.state_dict()
    bad["experience"][0] = -1
    with pytest.raises(CheckpointError):
        b.load_state_dict(bad)


def test_consolidation_scope_gates_leaves_the_maps_options_at_full_strength() -> None:
    # consolidation_scope "gates": a naive column (m = 0) learns in the narrow neighbourhood
    # with u depression at full strength, i.e. as a brain with those options and no D49.
    kw = {"u0": 0.5, "contact_width": 0.25, "u_depression": 0.5}
    p = BrainParams(consolidation_contacts=4, consolidation_scope="gates", **kw)
    b = Brain(p, N, MAX_TURN, np.random.default_rng(0))
    ref = Brain(BrainParams(**kw), N, MAX_TURN, np.random.default_rng(0))
    b.step(*pressed(33), -1)
    ref.step(*pressed(33), -1)
    for key in ("pi_w", "pi_u", "pi_e", "ci_w", "ci_m", "rr_w", "act_w"):
        np.testing.assert_array_equal(b.state_dict()[key], ref.state_dict()[key], err_msg=key)
    every = Brain(
        BrainParams(consolidation_contacts=4, **kw), N, MAX_TURN, np.random.default_rng(0)
    )
    every.step(*pressed(33), -1)  # scope "all": the paper's h, no depression, for m = 0
    assert not np.array_equal(every.pi_u, b.pi_u)


def test_lifelong_preset_is_the_studys_v5_and_yields_to_explicit_fields() -> None:
    # round 5's near miss V5 (docs/notebook/lifelong-learning.md, rounds 6-7): five options
    v5 = {
        "contact_width": 0.15,
        "contact_run_lessons": 3,
        "surprise_turn": 0.5,
        "u_depression": 0.25,
        "attract_pi_rate": 0.0,
    }
    p = BrainParams(preset="lifelong")
    default = BrainParams()
    for k, v in v5.items():
        assert getattr(p, k) == v, k
        assert getattr(default, k) != v, k  # each is a change from the defaults
    rest = set(BrainParams.model_fields) - set(v5) - {"preset"}
    assert all(getattr(p, k) == getattr(default, k) for k in rest)
    assert BrainParams(preset="lifelong", u_depression=0.5).u_depression == 0.5
    # the literal preset keeps every lifelong option off
    lit = BrainParams(preset="literal")
    assert (lit.contact_width, lit.surprise_turn, lit.u_depression) == (1.0, 0.0, 0.0)
    assert lit.attract_pi_rate == 1.0
