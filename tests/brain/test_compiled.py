"""The brain's compiled twins (colornav/brain/compiled*.py) against its NumPy code: whole brains
stepped side by side, each kernel on random inputs, and the near-ties that must fall back."""

from __future__ import annotations

from typing import Any, Literal, get_args, get_origin

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from colornav.brain import Brain, BrainParams, compiled, preset_params
from colornav.brain import actuator as act
from colornav.brain import compiled_contact as cc
from colornav.brain import compiled_learn as cl
from colornav.brain import compiled_quiet as cq
from colornav.brain import equations as eq
from colornav.brain import repertoires as rep
from colornav.conventions import NO_HUE
from colornav.jit import ENV_VAR, HAVE_NUMBA

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

SEEDS = st.integers(min_value=0, max_value=2**32 - 1)
VARIANTS: list[dict[str, Any]] = [
    {},
    {"preset": "literal"},
    {"ci_reasoning": "argmin", "ci_silent": "centre_empty", "pi_map_rate": 0.0},
    {"ci_silent": "never", "pi_learning": "hue", "ci_empty": "argmin", "window": 1},
    {"columns": 7, "neurons": 3, "window": 9, "ci_acceptance_distance": "after", "eta": 1.0},
]


def brains(params: BrainParams, n: int, seed: int) -> tuple[Brain, Brain]:
    """(compiled, NumPy) brains with the same initial weights."""
    pair = []
    for kernel in ("numba", "numpy"):
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv(ENV_VAR, kernel)
            pair.append(Brain(params, n, 15.0, np.random.default_rng(seed), fov=180.0))
    return pair[0], pair[1]


def same_brains(a: Brain, b: Brain) -> None:
    sa, sb = a.state_dict(), b.state_dict()
    for key in sa:
        assert np.array_equal(sa[key], sb[key]), key
    ta, tb = a.last, b.last
    assert ta is not None and tb is not None
    for field in ta.__dataclass_fields__:
        assert np.array_equal(getattr(ta, field), getattr(tb, field)), field


def observation(rng: np.random.Generator, n: int, hues: np.ndarray) -> tuple[np.ndarray, ...]:
    """Distances in [0, 1] (some exactly 1: nothing seen), hues from a few classes or NO_HUE."""
    distance = np.where(rng.random(n) < 0.3, 1.0, rng.random(n))
    hue = np.where(distance < 1.0, rng.choice(hues, n), NO_HUE)
    return distance, hue


@pytest.mark.parametrize("variant", range(len(VARIANTS)))
@settings(max_examples=6, deadline=None)
@given(seed=SEEDS)
def test_compiled_and_numpy_brains_step_identically(variant: int, seed: int) -> None:
    raw = dict(VARIANTS[variant])
    params = preset_params(raw.pop("preset", "default"), **raw)
    rng = np.random.default_rng(seed)
    n = int(rng.integers(params.window, 80))
    fast, ref = brains(params, n, seed)
    assert fast._compiled and not ref._compiled
    hues = rng.uniform(0.0, 1.0, 3)
    # Slowly drifting inputs with frequent contacts: the converged CI neurons and the exact
    # ties of the real loop appear within a few hundred steps.
    distance, hue = observation(rng, n, hues)
    for _ in range(300):
        if rng.random() < 0.3:
            distance, hue = observation(rng, n, hues)
        contact = np.zeros(n)
        innate = int(rng.choice([0, 0, 0, 1, -1]))
        if innate:
            contact[int(rng.integers(n))] = 1.0
        learn = bool(rng.random() < 0.9)
        assert fast.step(distance, hue, contact, innate, learn) == ref.step(
            distance, hue, contact, innate, learn
        )
        same_brains(fast, ref)


# -- kernels on their own ----------------------------------------------------------------------
@settings(max_examples=50, deadline=None)
@given(seed=SEEDS, q=st.integers(1, 30), n=st.integers(1, 15), m=st.integers(1, 9))
def test_associate_matches_the_numpy_reasoning(seed: int, q: int, n: int, m: int) -> None:
    rng = np.random.default_rng(seed)
    pi_w, ci_w = rng.random((q, n, m)), rng.random((q, n, m))
    x_d, x_h = rng.random((q, m)), rng.random((q, m))
    # Ties the kernel must settle exactly: duplicated neurons and inputs equal to a prototype.
    if n > 1:
        pi_w[:, 1] = pi_w[:, 0]
        ci_w[:, -1] = ci_w[:, 0]
    x_h[0] = ci_w[0, 0]
    u, accept = rng.random((q, n)), rng.uniform(0.0, 1.5, (q, n))
    accept[0, 0] = 0.0
    ar_w, rr_w = rng.random((q, n)), rng.random((q, n))
    silent = rng.random(q) < 0.3
    fpar = np.zeros(9)
    fpar[cq.F_ALPHA], fpar[cq.F_PHI_AR], fpar[cq.F_PHI_RR] = 1.3, 1.1, 0.9
    for acc in (accept, None):
        no_act, no_prev = np.zeros((1, 2 * q)), np.zeros(1)  # not read by the reasoning
        state = cq.QuietState(pi_w, u, u, ci_w, accept, ar_w, rr_w, no_act, no_prev, no_prev)
        got = cq.associate(state, x_d, x_h, silent, fpar, acc is not None)
        assert got is not None
        pi_win, ci_win, ar, rr, both = got
        cols = np.arange(q)
        want_pi = eq.eq2_pi_winners(pi_w, x_d)
        want_ci = eq.eq4_ci_winners(ci_w, x_h, silent, acc)
        pi_out = u[cols, want_pi]
        want_ar = eq.eq5_association_output(
            eq.eq5_association_sums(pi_out, ar_w, want_ci), 1.3, 1.1
        )
        want_rr = eq.eq5_association_output(
            eq.eq5_association_sums(pi_out, rr_w, want_ci), 1.3, 0.9
        )
        assert np.array_equal(pi_win, want_pi) and np.array_equal(ci_win, want_ci)
        assert np.array_equal(ar, want_ar) and np.array_equal(rr, want_rr)
        assert np.array_equal(both, np.concatenate((want_ar, want_rr)))


def test_converged_neurons_are_decided_exactly_and_true_near_ties_fall_back() -> None:
    """Learning's winner (8) reproduces einsum's sums through a near-tie rule: a neuron one
    ulp from its input (every square and sum exact) is decided, a true near-tie falls back."""
    q, n, m = 2, 3, 5
    x = np.full((q, m), 0.333)
    w = np.tile(x[:, None, :], (1, n, 1))
    w[:, 0] += np.spacing(0.333)  # one ulp from the input in every component, above ...
    w[:, 1] -= np.spacing(0.333)  # ... and below: equal sums, decided as exact
    w[:, 2] += 0.5
    u, e, h = np.zeros((q, n)), np.ones((q, n)), np.eye(n)
    cols = np.arange(q, dtype=np.int64)
    win = np.empty(q, dtype=np.int64)
    assert cl._pi_learn(w.copy(), u.copy(), e.copy(), e, x, cols, 0.4, h, win)
    assert np.array_equal(win, eq.eq8_pi_learning_winners(w, x))
    # Two different prototypes whose distances differ by about one rounding: ambiguous.
    w2 = np.array([[[0.1, 0.2, 0.3], [0.3, 0.2, 0.1]]])
    x2 = np.array([[0.2, 0.2, 0.2 + 1e-17]])
    z, one = np.zeros((1, 2)), np.array([0], dtype=np.int64)
    assert not cl._pi_learn(w2, z.copy(), z.copy(), z, x2, one, 0.4, np.eye(2), win[:1])


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, q=st.integers(1, 30), n=st.integers(1, 15), m=st.integers(1, 9))
def test_activity_map_and_input_kernels_match_numpy(seed: int, q: int, n: int, m: int) -> None:
    rng = np.random.default_rng(seed)
    winners = rng.integers(0, n, q)
    e = rng.uniform(0.0, 2.0, (q, n))
    e_ref = e.copy()
    eq.eq3_activity_update_jit(e, winners, 0.028, 0.013, 2.0)
    eq.eq3_activity_update(e_ref, winners, 0.028, 0.013, 2.0)
    assert np.array_equal(e, e_ref)

    w, x, h, rate = rng.random((q, n, m)), rng.random((q, m)), rng.random((n, n)), rng.random(q)
    rate[rng.random(q) < 0.3] = 0.0
    w_ref = w.copy()
    compiled.map_update(w, x, h, rate, winners)
    w_ref += (h[winners] * rate[:, None])[:, :, None] * (x[:, None, :] - w_ref)
    assert np.array_equal(w, w_ref)

    sensors = int(rng.integers(m, 80))
    distance = rng.random(sensors)
    hue = np.where(rng.random(sensors) < 0.4, NO_HUE, rng.random(sensors))
    windows = rng.integers(0, sensors, (q, m))
    centres = windows[:, m // 2]
    seen = hue >= 0.0
    for mode, want in (
        ("never", np.zeros(q, dtype=bool)),
        ("window_empty", ~seen[windows].any(axis=1)),
        ("centre_empty", ~seen[centres]),
    ):
        x_d, x_h, silent = compiled.column_inputs(
            distance, hue, windows, centres, -0.5, compiled.SILENT_MODES[mode]
        )
        assert np.array_equal(x_d, distance[windows])
        assert np.array_equal(x_h, np.where(seen, hue, -0.5)[windows])
        assert np.array_equal(silent, want)

    bad = distance.copy()
    assert compiled.all_finite(distance, hue, bad)
    bad[-1] = np.nan
    assert not compiled.all_finite(distance, hue, bad)


def test_a_brain_decides_a_near_tie_without_falling_back(monkeypatch: pytest.MonkeyPatch) -> None:
    """The reasoning's distances are summed in a fixed order (`network.squared_distances`), so
    the compiled winners are NumPy's even within rounding of a tie: no NumPy fallback."""
    params = BrainParams()
    fast, ref = brains(params, 67, 1)
    state = fast.state_dict()
    distance, hue = np.full(67, 0.2), np.full(67, 0.5)
    cols = fast.column_windows
    # Column 0's PI neurons 0 and 1: mirror images around the input, distances within rounding.
    x = distance[cols[0]]
    delta = np.array([1.0, 2.0, 3.0, -3.0, -2.0])[: x.size] * 1e-3
    state["pi_w"][0, 0] = x + delta
    state["pi_w"][0, 1] = x - delta[::-1]
    for b in (fast, ref):
        b.load_state_dict(state)
    fallbacks = []
    real = cq.associate

    def counting(*args: Any) -> Any:
        got = real(*args)
        fallbacks.append(got is None)
        return got

    monkeypatch.setattr(cq, "associate", counting)
    real_decide = cc.decide

    def deciding(*args: Any) -> int:  # the contact step's reasoning (compiled_contact)
        status = int(real_decide(*args))
        fallbacks.append(status == cc.FALLBACK)
        return status

    monkeypatch.setattr(cc, "decide", deciding)
    contact = np.zeros(67)
    contact[30] = 1.0
    assert fast.step(distance, hue, contact, -1) == ref.step(distance, hue, contact, -1)
    same_brains(fast, ref)
    assert fast.step(distance, hue, np.zeros(67), 0) == ref.step(distance, hue, np.zeros(67), 0)
    same_brains(fast, ref)
    assert fallbacks and not any(fallbacks)


def test_converged_brains_stay_identical() -> None:
    """Many contacts with one hue pattern: CI prototypes converge to within an ulp of it and sit
    at their acceptance radius, the trained brain's common near-tie."""
    fast, ref = brains(BrainParams(), 67, 3)
    rng = np.random.default_rng(3)
    hue = np.full(67, 0.667)
    for i in range(900):
        distance = np.clip(0.3 + 0.05 * rng.standard_normal(67), 0.0, 1.0)
        contact = np.zeros(67)
        innate = -1 if i % 3 == 0 else 0
        if innate:
            contact[int(rng.integers(20, 47))] = 1.0
        assert fast.step(distance, hue, contact, innate) == ref.step(distance, hue, contact, innate)
        same_brains(fast, ref)
    gap = np.abs(fast.ci_weights - 0.667).max(axis=2)
    assert gap.min() <= 4 * np.spacing(0.667)  # the regime was reached


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, q=st.integers(1, 30), n=st.integers(1, 15), m=st.integers(1, 9))
def test_learning_kernels_match_numpy(seed: int, q: int, n: int, m: int) -> None:
    rng = np.random.default_rng(seed)
    cols = np.flatnonzero(rng.random(q) < 0.5).astype(np.int64)
    x = rng.random((q, m))
    h = rng.random((n, n))
    # (8)-(10)
    w, u, e, e0 = rng.random((q, n, m)), rng.random((q, n)), rng.random((q, n)), rng.random((q, n))
    got = [a.copy() for a in (w, u, e)]
    want = [a.copy() for a in (w, u, e)]
    win = cl.pi_learn(*got, e0, x, cols, 0.4, h)
    assert np.array_equal(win, rep.pi_learn(*want, e0, x, cols, 0.4, h))
    for a, b in zip(got, want, strict=True):
        assert np.array_equal(a, b)
    # (11)-(12), both empty rules and both radius rules
    for distance in ("before", "after"):
        for empty in ("skip", "argmin"):
            w, acc = rng.random((q, n, m)), rng.uniform(0.0, 1.5, (q, n))
            wa, ma, wb, mb = w.copy(), acc.copy(), w.copy(), acc.copy()
            got_win = cl.ci_learn(wa, ma, x, cols, 0.4, distance, empty)
            want_win = rep.ci_learn(wb, mb, x, cols, 0.4, distance, empty)
            assert np.array_equal(got_win, want_win)
            assert np.array_equal(wa, wb) and np.array_equal(ma, mb)
    # (13)
    w = rng.random((q, n))
    ci_win = np.where(rng.random(cols.size) < 0.3, -1, rng.integers(0, n, cols.size))
    wa, wb = w.copy(), w.copy()
    cl.association_learn(wa, cols, ci_win, 0.4)
    rep.association_learn(wb, cols, ci_win, 0.4)
    assert np.array_equal(wa, wb)
    # (14): distinct increasing inputs, and repeated ones (NumPy's own rule then)
    r = int(rng.integers(1, 12))
    w = rng.random((r, 2 * q))
    for inputs in (np.flatnonzero(rng.random(2 * q) < 0.5), rng.integers(0, 2 * q, 4)):
        inputs = inputs.astype(np.int64)
        xs, y = rng.random(inputs.size), rng.random((inputs.size, r))
        wa, wb = w.copy(), w.copy()
        cl.actuator_learn(wa, inputs, xs, y, 0.4)
        act.actuator_learn(wb, inputs, xs, y, 0.4)
        assert np.array_equal(wa, wb)


def test_pi_learning_on_a_near_tie_is_numpys() -> None:
    x = np.array([[0.2, 0.2, 0.2]])
    w = np.array([[[0.1, 0.2, 0.3], [0.3, 0.2, 0.1 + 1e-17], [0.9, 0.9, 0.9]]])
    u, e, e0, h = np.full((1, 3), 0.5), np.ones((1, 3)), np.ones((1, 3)), np.eye(3)
    cols = np.array([0], dtype=np.int64)
    got = [a.copy() for a in (w, u, e)]
    want = [a.copy() for a in (w, u, e)]
    win_out = np.empty(1, dtype=np.int64)
    assert not cl._pi_learn(*[a.copy() for a in (w, u, e)], e0, x, cols, 0.4, h, win_out)
    assert np.array_equal(
        cl.pi_learn(*got, e0, x, cols, 0.4, h), rep.pi_learn(*want, e0, x, cols, 0.4, h)
    )
    for a, b in zip(got, want, strict=True):
        assert np.array_equal(a, b)


def _option_variants() -> list[tuple[str, Any]]:
    """Every value of every choice field of BrainParams (new options are covered as they come)."""
    out = []
    for name, field in BrainParams.model_fields.items():
        if get_origin(field.annotation) is Literal:
            out += [(name, value) for value in get_args(field.annotation)]
    return out


@pytest.mark.parametrize(("name", "value"), _option_variants())
def test_every_brain_option_steps_identically(name: str, value: Any) -> None:
    try:
        params = BrainParams.model_validate({name: value})
    except ValidationError:
        pytest.skip(f"{name}={value!r} needs other fields")
    fast, ref = brains(params, 67, 5)
    rng = np.random.default_rng(5)
    hues = np.array([0.05, 0.333, 0.667])
    distance, hue = observation(rng, 67, hues)
    for _ in range(80):
        if rng.random() < 0.3:
            distance, hue = observation(rng, 67, hues)
        contact = np.zeros(67)
        innate = int(rng.choice([0, 0, 1, -1]))
        if innate:
            contact[int(rng.integers(67))] = 1.0
        assert fast.step(distance, hue, contact, innate) == ref.step(distance, hue, contact, innate)
        same_brains(fast, ref)
