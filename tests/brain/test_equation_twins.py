"""Each equation's compiled form (`colornav.brain.equations`, `..._jit`) against its NumPy form,
bit for bit, on random inputs: the kernels inline these, so they must be the same definition."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colornav.brain import equations as eq
from colornav.jit import HAVE_NUMBA

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

SEEDS = st.integers(min_value=0, max_value=2**32 - 1)


def _shapes(rng: np.random.Generator) -> tuple[int, int, int]:
    return int(rng.integers(1, 12)), int(rng.integers(1, 9)), int(rng.integers(1, 7))


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS)
def test_distances_and_winners_2_4(seed: int) -> None:
    rng = np.random.default_rng(seed)
    q, n, m = _shapes(rng)
    w, x = rng.random((q, n, m)), rng.random((q, m))
    if n > 1:
        w[:, -1] = w[:, 0]  # exact ties: the lowest index wins in both
    accept = rng.uniform(0.0, 1.0, (q, n))
    silent = rng.random(q) < 0.3
    d2 = eq.squared_distances(w, x)
    thresh = accept * accept
    for c in range(q):
        for j in range(n):
            assert eq.squared_distance_jit(w, x, c, j) == d2[c, j]
    pi = [eq.eq2_eq4_winner_jit(w, x, c, thresh, False) for c in range(q)]
    assert pi == eq.eq2_pi_winners(w, x).tolist()
    ci = [eq.eq2_eq4_winner_jit(w, x, c, thresh, True) for c in range(q)]
    ci = [-1 if silent[c] else v for c, v in enumerate(ci)]
    assert ci == eq.eq4_ci_winners(w, x, silent, accept).tolist()


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS)
def test_activity_3(seed: int) -> None:
    rng = np.random.default_rng(seed)
    q, n, _ = _shapes(rng)
    e = rng.uniform(0.0, 2.0, (q, n))
    winners = rng.integers(0, n, q)
    a, b = e.copy(), e.copy()
    eq.eq3_activity_update(a, winners, 0.028, 0.013, 2.0)
    eq.eq3_activity_update_jit(b, winners, 0.028, 0.013, 2.0)
    assert np.array_equal(a, b)


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS)
def test_association_5(seed: int) -> None:
    rng = np.random.default_rng(seed)
    q, n, _ = _shapes(rng)
    u, w_ci = rng.random(q), rng.random((q, n))
    ci_win = np.where(rng.random(q) < 0.3, -1, rng.integers(0, n, q))
    sums = eq.eq5_association_sums(u, w_ci, ci_win)
    out = eq.eq5_association_output(sums, 1.3, 0.75)
    for c in range(q):
        s = eq.eq5_association_sum_jit(float(u[c]), w_ci, c, int(ci_win[c]))
        assert s == sums[c]
        assert eq.eq5_association_output_jit(s, 1.3, 0.75) == out[c]


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS)
def test_actuator_6_7(seed: int) -> None:
    rng = np.random.default_rng(seed)
    r, n_in = int(rng.integers(1, 12)), int(rng.integers(1, 30))
    w = rng.random((r, n_in))
    inputs = np.where(rng.random(n_in) < 0.5, 0.0, rng.random(n_in))
    directions = np.linspace(-15.0, 15.0, r)
    want = eq.eq6_actuator_activations(w, inputs, 2.5, np.empty(r))
    got = eq.eq6_actuator_activations_jit(w, inputs, 2.5, np.empty(r))
    assert np.array_equal(got, want)
    assert eq.eq7_read_out_jit(got, directions, 15.0) == eq.eq7_read_out(want, directions, 15.0)
    zero = np.zeros(r)
    assert eq.eq7_read_out_jit(zero, directions, 15.0) == eq.eq7_read_out(zero, directions, 15.0)


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS)
def test_ci_learning_winner_11(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rows, n = int(rng.integers(1, 8)), int(rng.integers(1, 9))
    d, m = rng.random((rows, n)), rng.uniform(0.0, 1.0, (rows, n))
    for plain in (False, True):
        want = eq.eq11_ci_learning_winners(d, m, plain).tolist()
        assert [eq.eq11_ci_learning_winner_jit(d, i, m, i, plain) for i in range(rows)] == want


@settings(max_examples=50, deadline=None)
@given(seed=SEEDS)
def test_element_wise_formulas_9_10_12_13_14(seed: int) -> None:
    """One function each: the NumPy result on arrays is the compiled result on each element."""
    rng = np.random.default_rng(seed)
    a, b, c = rng.random(16), rng.random(16), rng.random(16)
    eta = float(rng.random())
    cases = [
        (eq.eq9_prototype_step(a, b, c), eq.eq9_prototype_step_jit, lambda i: (a[i], b[i], c[i])),
        (eq.eq10_potential_step(a, b, c), eq.eq10_potential_step_jit, lambda i: (a[i], b[i], c[i])),
        (
            eq.eq12_ci_prototype_step(a, b, eta),
            eq.eq12_ci_prototype_step_jit,
            lambda i: (a[i], b[i], eta),
        ),
        (eq.eq13_association_step(a, eta), eq.eq13_association_step_jit, lambda i: (a[i], eta)),
        (
            eq.eq14_actuator_step(a, eta, b, c),
            eq.eq14_actuator_step_jit,
            lambda i: (a[i], eta, b[i], c[i]),
        ),
    ]
    for want, twin, args in cases:
        assert [twin(*(float(v) for v in args(i))) for i in range(16)] == want.tolist()
