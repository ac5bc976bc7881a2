"""Invariants of the brain under arbitrary stimuli (hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from colornav.brain import Brain, BrainParams, preset_params
from colornav.brain import equations as eq
from colornav.brain import repertoires as rep

N = 13  # sensors; small so that hypothesis explores many episodes quickly
SMALL = {"columns": 5, "neurons": 4, "window": 3, "actuators": 5}

unit = st.floats(0.0, 1.0, allow_nan=False)
hue_value = st.one_of(st.just(-1.0), unit)


@st.composite
def episodes(draw: st.DrawFn) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, int, bool]]:
    steps = []
    for _ in range(draw(st.integers(1, 25))):
        dist = np.array(draw(st.lists(unit, min_size=N, max_size=N)))
        hue = np.array(draw(st.lists(hue_value, min_size=N, max_size=N)))
        innate = draw(st.sampled_from([0, 0, -1, 1]))
        contact = np.zeros(N)
        if innate:
            contact[draw(st.integers(0, N - 1))] = 1.0
        steps.append((dist, hue, contact, innate, draw(st.booleans())))
    return steps


configs = st.sampled_from(
    [
        BrainParams(**SMALL),
        preset_params("literal", **SMALL),
        BrainParams(**SMALL, eta=1.0, ci_reasoning="accepted", ci_silent="never"),
        BrainParams(
            **SMALL, repel_credit="all_active", attract_credit="contact", teacher="bump", e0=1.9
        ),
        BrainParams(**SMALL, colour_learning="contact", pi_learning="hue", ci_empty="argmin"),
    ]
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(episodes(), configs, st.integers(0, 2**32 - 1))
def test_invariants_hold_on_every_step(steps, params, seed) -> None:  # type: ignore[no-untyped-def]
    max_turn = 15.0
    b = Brain(params, N, max_turn, np.random.default_rng(seed))
    for dist, hue, contact, innate, learn in steps:
        m_before = b.ci_acceptance
        turn = b.step(dist, hue, contact, innate, learn)
        t = b.last
        assert t is not None
        assert -max_turn <= turn <= max_turn and np.isfinite(turn)
        assert 0.0 <= b.pi_e.min() and b.pi_e.max() <= params.e_max
        for out in (t.ar, t.rr, t.actuator):
            assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
        for w in (b.ar_weights, b.rr_weights, b.actuator_weights, b.pi_u):
            # (13), (14), (10) move towards 1 and never past it (1.0 itself only by rounding).
            assert np.all(np.isfinite(w)) and w.min() >= 0.0 and w.max() <= 1.0
        for arr in (b.pi_weights, b.ci_weights, b.ci_acceptance):
            assert np.all(np.isfinite(arr))
        # (12): acceptance radii only ever shrink.
        assert np.all(b.ci_acceptance <= m_before)
        # The reflex acts exactly on contact iterations; otherwise the learned turn is executed.
        assert t.reflex == (innate != 0)
        if not t.reflex:
            assert turn == t.learned_turn


@settings(max_examples=40, deadline=None)
@given(
    st.integers(1, 6),
    st.integers(1, 7),
    st.integers(1, 4),
    st.integers(0, 2**32 - 1),
)
def test_winner_is_argmin_of_distance(q: int, n: int, m: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    w = rng.uniform(0, 1, (q, n, m))
    x = rng.uniform(0, 1, (q, m))
    win = eq.eq2_pi_winners(w, x)
    for k in range(q):
        d = [float(np.linalg.norm(x[k] - w[k, j])) for j in range(n)]
        assert d[win[k]] == min(d)
    ci = eq.eq4_ci_winners(w, x, np.zeros(q, dtype=bool))
    assert ci.tolist() == win.tolist()


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.01, 1.0))
def test_ci_acceptance_shrinks_to_the_winner_distance(seed: int, eta: float) -> None:
    # (12): the winner's new m is its distance to x, which (11) required to be below its old m.
    rng = np.random.default_rng(seed)
    w = rng.uniform(0, 1, (3, 4, 2))
    m = rng.uniform(0.2, 2.0, (3, 4))
    x = rng.uniform(0, 1, (3, 2))
    d = np.linalg.norm(w - x[:, None, :], axis=2)
    m0 = m.copy()
    win = rep.ci_learn(w, m, x, np.arange(3), eta, "before", "skip")
    for k in range(3):
        if win[k] < 0:
            assert np.all(d[k] >= m0[k]) and np.array_equal(m[k], m0[k])
        else:
            assert m[k, win[k]] == d[k, win[k]] < m0[k, win[k]]


def test_no_nan_on_degenerate_inputs() -> None:
    # Zero distances everywhere, nothing seen, all-zero actuator inputs, repeated contacts.
    for params in (BrainParams(), preset_params("literal")):
        b = Brain(params, 67, 15.0, np.random.default_rng(1))
        z = np.zeros(67)
        assert b.step(np.ones(67), np.full(67, -1.0), z, 0) == 0.0  # nothing seen: no turn
        for i in range(60):
            c = np.zeros(67)
            c[i % 67] = 1.0
            t = b.step(z, np.full(67, 0.5), c, -1 if i % 3 else 1)
            assert np.isfinite(t)
        for arr in b.state_dict().values():
            assert np.all(np.isfinite(arr))
