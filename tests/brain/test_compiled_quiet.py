"""The brain's compiled quiet iteration (colornav/brain/compiled_quiet.py) against NumPy.

Whole brains stepped side by side over every option value are in test_fastpath_brain.py (they
run the quiet kernel on every innate == 0 step); here: which options the kernel may run, the
actuator twin, and the cases that must hand the iteration back to NumPy unchanged.
"""

from __future__ import annotations

import copy
import pickle
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colornav.brain import Brain, BrainParams
from colornav.brain import compiled_kept as ck
from colornav.brain import compiled_quiet as cq
from colornav.brain import equations as eq
from colornav.jit import ENV_VAR, HAVE_NUMBA

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")


def _brains(params: BrainParams, seed: int) -> tuple[Brain, Brain]:
    pair = []
    for kernel in ("numba", "numpy"):
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv(ENV_VAR, kernel)
            pair.append(Brain(params, 67, 15.0, np.random.default_rng(seed)))
    return pair[0], pair[1]


def test_every_brain_field_is_classified() -> None:
    """A new BrainParams field must be declared quiet-safe (with its values) or learning-only."""
    fields = set(BrainParams.model_fields)
    assert not fields - set(cq.QUIET_OPTIONS) - cq.LEARNING_ONLY
    assert not (set(cq.QUIET_OPTIONS) | cq.LEARNING_ONLY) - fields  # no stale names
    assert not set(cq.QUIET_OPTIONS) & cq.LEARNING_ONLY


@pytest.mark.parametrize(
    ("overrides", "quiet"),
    [
        ({}, True),
        ({"preset": "literal"}, True),
        ({"ci_fill": "seen"}, False),
        ({"ablation": "proximity_ar"}, True),
        ({"ablation": "colour", "ar_rr": "independent", "ci_silent": "centre_empty"}, True),
    ],
)
def test_the_kernel_runs_only_whitelisted_options(overrides: dict[str, Any], quiet: bool) -> None:
    params = BrainParams.model_validate(overrides)
    assert cq.quiet_supported(params) is quiet
    fast, ref = _brains(params, 0)
    assert fast.quiet_kernel is quiet and not ref.quiet_kernel


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), r=st.integers(1, 15), n=st.integers(1, 60))
def test_actuator_twin_is_the_reference(seed: int, r: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.0, 1.0, (r, n))
    x = np.where(rng.random(n) < 0.6, 0.0, rng.uniform(0.0, 1.0, n))
    slope = float(rng.uniform(0.1, 5.0))
    directions = np.sort(rng.uniform(-15.0, 15.0, r))
    y = np.empty(r)
    turn = cq.actuator_turn(w, x, slope, directions, 15.0, y)
    want = eq.eq6_actuator_activations(w, x, slope, np.empty(w.shape[0]))
    assert np.array_equal(y, want)
    assert turn == eq.eq7_read_out(want, directions, 15.0)


def _observation(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    distance = np.where(rng.random(67) < 0.3, 1.0, rng.random(67))
    hue = np.where(distance < 1.0, rng.choice([0.05, 0.333], 67), -1.0)
    return distance, hue, np.zeros(67)


def test_near_ties_are_decided_as_numpy_decides() -> None:
    """Mirrored PI neurons (distances equal up to rounding) and identical CI neurons: the fixed
    summation order gives both kernels the same bits, so no iteration needs a fallback."""
    fast, ref = _brains(BrainParams(pi_map_rate=0.01), 1)
    distance, hue, contact = np.full(67, 0.2), np.full(67, 0.5), np.zeros(67)
    state = fast.state_dict()
    x = distance[fast.column_windows[0]]
    delta = np.array([1.0, 2.0, 3.0, -3.0, -2.0]) * 1e-3
    state["pi_w"][0, 0] = x + delta
    state["pi_w"][0, 1] = x - delta[::-1]
    state["ci_w"][1, 3] = state["ci_w"][1, 7] = 0.5 + np.spacing(0.5)  # an exact tie
    for b in (fast, ref):
        b.load_state_dict(state)
    assert np.isfinite(cq.quiet_step(distance, hue, contact, *fast.quiet_args(True)))
    for b in (fast, ref):
        b.load_state_dict(state)
    for _ in range(3):
        assert fast.step(distance, hue, contact, 0) == ref.step(distance, hue, contact, 0)
        for key, value in fast.state_dict().items():
            assert np.array_equal(value, ref.state_dict()[key]), key
        ta, tb = fast.last, ref.last
        assert ta is not None and tb is not None
        assert np.array_equal(ta.pi_winner, tb.pi_winner)
        assert np.array_equal(ta.ci_winner, tb.ci_winner)
    assert tb.ci_winner[1] in (3, -1)  # the lower index of the exact tie, if accepted


def test_a_nan_distance_returns_nan_and_changes_nothing() -> None:
    """Not reachable through the API (inputs and checkpoints are checked): the kernel leaves a
    NaN distance to the reference's argmin instead of guessing."""
    fast, _ = _brains(BrainParams(pi_map_rate=0.01), 2)
    distance, hue, contact = _observation(2)
    fast._pi_w[4, 2, 0] = np.nan
    before = fast.state_dict()
    assert np.isnan(cq.quiet_step(distance, hue, contact, *fast.quiet_args(True)))
    for key, value in fast.state_dict().items():
        assert np.array_equal(value, before[key], equal_nan=True), key


def test_a_silent_column_skips_its_ci_search_with_the_reference_bits() -> None:
    """A silent column's CI winner is -1 whatever its CI distances (the reference's
    eq4_ci_winners overwrites them): the kernel skips that search, so a NaN CI prototype of a
    silent column no longer hands the iteration to NumPy, and the outcome is NumPy's."""
    fast, ref = _brains(BrainParams(), 3)
    distance, hue, contact = _observation(3)
    window = fast.column_windows[5]
    distance[window], hue[window] = 1.0, -1.0  # column 5 sees nothing: silent (window_empty)
    nonsilent = next(c for c in range(25) if (hue[fast.column_windows[c]] >= 0.0).any())
    probe = copy.deepcopy(fast)  # quiet_step changes the state it is given
    probe._ci_w[nonsilent, 4, 0] = np.nan  # a column with colour input still falls back
    assert np.isnan(cq.quiet_step(distance, hue, contact, *probe.quiet_args(False)))
    for b in (fast, ref):
        b._ci_w[5, 4, 0] = np.nan
    probe = copy.deepcopy(fast)
    assert np.isfinite(cq.quiet_step(distance, hue, contact, *probe.quiet_args(False)))
    for _ in range(3):
        assert fast.step(distance, hue, contact, 0) == ref.step(distance, hue, contact, 0)
        ta, tb = fast.last, ref.last
        assert ta is not None and tb is not None
        assert ta.ci_winner[5] == tb.ci_winner[5] == -1
        assert np.array_equal(ta.pi_winner, tb.pi_winner)
        assert np.array_equal(ta.ci_winner, tb.ci_winner)
        for key, value in fast.state_dict().items():
            assert np.array_equal(value, ref.state_dict()[key], equal_nan=True), key


def test_a_non_finite_input_is_refused_as_before() -> None:
    fast, _ = _brains(BrainParams(), 2)
    distance, hue, contact = _observation(2)
    hue[3] = np.nan
    assert np.isnan(cq.quiet_step(distance, hue, contact, *fast.quiet_args(True)))
    with pytest.raises(ValueError, match="finite"):
        fast.step(distance, hue, contact, 0)


def test_last_and_last_ar_after_quiet_steps() -> None:
    fast, ref = _brains(BrainParams(phi_ar=0.0, phi_rr=0.3, actuator_init_max=0.5), 3)
    for seed in range(20):
        obs = _observation(seed)
        assert fast.step(*obs, 0) == ref.step(*obs, 0)
        ta, tb = fast.last, ref.last
        assert ta is not None and tb is not None
        for field in ta.__dataclass_fields__:
            assert np.array_equal(getattr(ta, field), getattr(tb, field)), field
        ar = fast.last_ar()
        assert ar is not None and np.array_equal(ar, tb.ar)
    assert (tb.ar > 0).any() and tb.turn != 0.0  # the actuator was exercised
    fast.load_state_dict(fast.state_dict())
    assert fast.last is None and fast.last_ar() is None


def test_a_copied_or_pickled_brain_keeps_its_last_trace() -> None:
    """The last quiet step's trace lives in the brain's buffers; copies carry it along."""
    fast, _ = _brains(BrainParams(phi_ar=0.0, actuator_init_max=0.5), 4)
    fast.step(*_observation(4), 0)
    want = fast.last
    assert want is not None
    for other in (copy.deepcopy(fast), pickle.loads(pickle.dumps(fast))):
        got = other.last
        assert got is not None
        for field in want.__dataclass_fields__:
            assert np.array_equal(getattr(got, field), getattr(want, field)), field


def _kept_walk() -> Any:
    """A compiled loop of quiet iterations sharing one `Kept` (as fastloop's spans do), the
    winners of each iteration into rows of pi and ci; `forget_at` drops what is kept before
    that iteration. Returns the kept winners as they were just before."""
    from numba import njit

    from colornav.jit import _compile_module

    _compile_module(cq.__name__)  # the module's kernels as numba dispatchers, for njit to call

    @njit(cache=False)
    def walk(d, h, c, wiring, state, buf, pi, ci, forget_at):  # type: ignore[no-untyped-def]
        wr, st, b = cq.quiet_groups(wiring, state, buf)
        kept = ck.kept_empty(st.pi_w.shape[0], wr.windows.shape[1], True)
        before = kept.far_win.copy(), kept.ci_win.copy()
        for t in range(d.shape[0]):
            if t == forget_at:
                before = kept.far_win.copy(), kept.ci_win.copy()
                ck.forget(kept)
            cq.quiet_core(d[t], h[t], c, wr, st, b, kept)
            pi[t, :] = b.pi_win
            ci[t, :] = b.ci_win
        return before

    return walk


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"ci_reasoning": "accepted", "ci_silent": "window_empty"},
        {"ci_silent": "centre_empty", "no_hue_value": 0.0},
    ],
)
def test_winners_kept_between_quiet_iterations_are_the_searched_ones(
    overrides: dict[str, Any],
) -> None:
    """With learning off a span keeps each column's CI winner for the input it was found for and
    the PI winner of an all-far window: iterations that repeat a window (the same hues at other
    distances, nothing in range, one column changed at a time) get the reference's winners,
    iteration by iteration, and the kept ones are really reused."""
    fast, ref = _brains(BrainParams(**overrides), 5)
    base_d, base_h, contact = _observation(5)
    rows_d, rows_h = [], []
    rng = np.random.default_rng(6)
    for t in range(12):
        d, h = base_d.copy(), base_h.copy()
        if t % 3 == 1:  # the same hues, other distances: only the CI inputs repeat
            seen = d < 1.0
            d[seen] = rng.random(int(seen.sum())) * 0.99
        if t % 4 == 2:  # one column's window changes hue
            w = fast.column_windows[t]
            d[w], h[w] = 0.5, 0.75
        if t in (7, 8):  # nothing in range anywhere
            d[:], h[:] = 1.0, -1.0
        rows_d.append(d)
        rows_h.append(h)
    d_all, h_all = np.array(rows_d), np.array(rows_h)
    pi = np.empty((12, 25), dtype=np.int64)
    ci = np.empty((12, 25), dtype=np.int64)
    probe = copy.deepcopy(fast)
    pi_far, ci_kept = _kept_walk()(d_all, h_all, contact, *probe.quiet_args(False), pi, ci, 10)
    assert (pi_far >= 0).any() and (ci_kept >= -1).any()  # something was kept
    for t in range(12):
        ref.step(d_all[t], h_all[t], contact, 0, learn=False)
        got = ref.last
        assert got is not None
        assert np.array_equal(pi[t], got.pi_winner), t
        assert np.array_equal(ci[t], got.ci_winner), t
