"""The brain's compiled contact iteration (colornav/brain/compiled_contact.py) against NumPy.

Two brains of one seed, one with the compiled kernels (quiet and contact), one the NumPy
reference (COLORNAV_KERNEL=numpy), are stepped through the same observations, contacts
frequent, learning on and off, over the values of every contact option the kernels take: after
every step their states and traces are identical. Whole passes (eval and lifelong-style runs)
are compared in tests/run/test_contact_spans.py.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams
from colornav.brain import compiled_contact as cc
from colornav.brain import compiled_quiet as cq
from colornav.jit import ENV_VAR, HAVE_NUMBA

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

N_SENSORS = 67
HUES = (0.1, 0.35, 0.6, 0.85)


def _brains(params: BrainParams, seed: int) -> tuple[Brain, Brain]:
    pair = []
    for kernel in ("numba", "numpy"):
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv(ENV_VAR, kernel)
            pair.append(Brain(params, N_SENSORS, 15.0, np.random.default_rng(seed)))
    return pair[0], pair[1]


def _observations(seed: int, steps: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, int]]:
    """Walls and targets in patches of one hue each; a contact every few steps (sometimes
    head-on, at the centre sensor), runs of repulsive contacts, captures."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(steps):
        distance = np.ones(N_SENSORS)
        hue = np.full(N_SENSORS, -1.0)
        for _ in range(int(rng.integers(0, 4))):
            a = int(rng.integers(0, N_SENSORS - 8))
            b = a + int(rng.integers(3, 12))
            distance[a:b] = rng.uniform(0.0, 1.0)
            hue[a:b] = HUES[int(rng.integers(0, len(HUES)))]
        contact = np.zeros(N_SENSORS)
        innate = 0
        if rng.uniform() < 0.35:
            s = N_SENSORS // 2 if rng.uniform() < 0.1 else int(rng.integers(0, N_SENSORS))
            contact[s] = 1.0
            innate = 1 if rng.uniform() < 0.3 else -1
            distance[s] = 0.0
            hue[s] = HUES[int(rng.integers(0, len(HUES)))]
        out.append((distance, hue, contact, innate))
    return out


def _same_brains(fast: Brain, ref: Brain) -> None:
    a, b = fast.state_dict(), ref.state_dict()
    assert a.keys() == b.keys()
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    la, lb = fast.last, ref.last
    assert la is not None and lb is not None
    for field in (
        "pi_winner",
        "ci_winner",
        "ar",
        "rr",
        "actuator",
        "learned_turn",
        "turn",
        "reflex",
        "contact_column",
        "learning_columns",
    ):
        assert np.array_equal(getattr(la, field), getattr(lb, field)), field


OPTIONS: list[dict[str, Any]] = [
    {},
    {"preset": "literal"},
    {"preset": "lifelong"},
    {"pi_learning": "hue", "repel_credit": "all_active", "attract_credit": "contact"},
    {"pi_learning": "near", "repel_credit": "near", "repel_target": "away_from_column"},
    {"repel_target": "reflex", "attract_target": "contact", "actuator_inputs": "reasoning"},
    {"colour_learning": "contact", "ci_empty": "argmin", "contact_run_lessons": 0},
    {"surprise_turn": 0.5, "u_depression": 0.3},
    {"attract_pi_rate": 0.25, "u_depression": 0.3},
    {"attract_pi_rate": 0.0, "contact_run_lessons": 1},
    {"contact_width": 0.25, "u_depression": 0.3},
    {"rr_budget": 0.6, "colour_learning": "contact"},
    {"contact_width": 0.1, "rr_budget": 0.5, "attract_pi_rate": 0.0, "surprise_turn": 0.5},
    {"consolidation_contacts": 3, "contact_width": 0.15, "u_depression": 0.5, "surprise_turn": 0.5},
    {"consolidation_contacts": 5, "contact_run_lessons": 1, "attract_pi_rate": 0.0},
    {"consolidation_contacts": 4, "consolidation_scope": "gates", "contact_width": 0.15}
    | {"u_depression": 0.5, "surprise_turn": 0.5, "contact_run_lessons": 1},
    {"capture_input": "current", "pi_map_rate": 0.05, "reflex_hold": 3},
    {"ablation": "proximity_flat"},
    {"ablation": "proximity_frozen", "ci_reasoning": "argmin"},
    {"ablation": "proximity_ar", "ar_rr": "independent"},
    {"ablation": "colour", "ci_silent": "centre_empty"},
]


@pytest.mark.parametrize("overrides", OPTIONS)
@pytest.mark.parametrize("learn", [True, False])
def test_contact_steps_are_the_reference(
    overrides: dict[str, Any], learn: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    params = BrainParams.model_validate(overrides)
    assert cc.contact_supported(params)
    fast, ref = _brains(params, 3)
    assert fast._contact_fast and not ref._contact_fast
    ran = []
    real = cc.apply

    def counting(*args: Any) -> int:
        status = real(*args)
        ran.append(status)
        return int(status)

    monkeypatch.setattr(cc, "apply", counting)
    for distance, hue, contact, innate in _observations(7, 400):
        ta = fast.step(distance.copy(), hue.copy(), contact.copy(), innate, learn=learn)
        tb = ref.step(distance, hue, contact, innate, learn=learn)
        assert ta == tb
        _same_brains(fast, ref)
    # the compiled contact step ran (not only its NumPy fallback)
    assert ran.count(cc.OK) > 50


@pytest.mark.parametrize(
    ("overrides", "supported"),
    [
        ({}, True),
        ({"teacher": "bump"}, False),  # np.exp
        ({"actuator_budget": 3.0}, False),  # np.sum
        ({"ci_acceptance_distance": "after"}, False),
        ({"ci_fill": "seen"}, False),  # not even the quiet kernel
        ({"surprise_turn": 0.4, "u_depression": 0.2}, True),
    ],
)
def test_the_contact_kernel_runs_only_whitelisted_options(
    overrides: dict[str, Any], supported: bool
) -> None:
    params = BrainParams.model_validate(overrides)
    assert cc.contact_supported(params) is supported
    assert _brains(params, 0)[0]._contact_fast is supported


def test_every_contact_field_is_classified() -> None:
    """A new contact-only field must be listed (with the values the kernels take)."""
    assert set(cc.CONTACT_OPTIONS) == set(cq.LEARNING_ONLY)


def test_a_missing_contact_flag_changes_nothing_and_numpy_raises() -> None:
    """A contact flag missing: the kernels hand back before any change; the NumPy step raises
    as before."""
    params = BrainParams()
    fast, ref = _brains(params, 1)
    distance, hue = np.linspace(0.2, 0.9, N_SENSORS), np.full(N_SENSORS, 0.35)
    before = {k: v.copy() for k, v in fast.state_dict().items()}
    quiet = fast.quiet_args(True)
    scalars = (0.0, 10, 0, 5, 0.0)
    obs = (distance, hue, np.zeros(N_SENSORS))
    assert cc.decide(obs, -1, True, scalars, quiet, fast._cwiring, fast._cbuf_args) == cc.FALLBACK
    for key, value in fast.state_dict().items():
        assert np.array_equal(value, before[key]), key
    with pytest.raises(ValueError, match="no contact sensor"):
        fast.step(distance, hue, np.zeros(N_SENSORS), -1)


@pytest.mark.parametrize("left", [True, False])
def test_a_head_on_contact_is_compiled_as_numpy_decides_it(left: bool) -> None:
    """A head-on repulsive contact (centre sensor): `clearance_side_jit` picks NumPy's side."""
    params = BrainParams()
    fast, ref = _brains(params, 1)
    distance, hue = np.linspace(0.2, 0.9, N_SENSORS), np.full(N_SENSORS, 0.35)
    if not left:
        distance = distance[::-1].copy()
    contact = np.zeros(N_SENSORS)
    contact[N_SENSORS // 2] = 1.0
    quiet = fast.quiet_args(True)
    scalars = (0.0, 10, 0, 5, 0.0)
    obs = (distance, hue, contact)
    assert cc.decide(obs, -1, True, scalars, quiet, fast._cwiring, fast._cbuf_args) == cc.OK
    turn = fast.step(distance, hue, contact, -1)
    assert turn == ref.step(distance, hue, contact, -1)
    assert (turn > 0.0) is left  # towards the clearer (left: higher indices) side
    _same_brains(fast, ref)


def test_clearance_side_jit_is_numpys() -> None:
    """NumPy's pairwise summation repeated: the same means to the bit, so the same side, on
    arrays built to tie or nearly tie, every length up to the block limit."""
    from colornav.brain import innate

    rng = np.random.default_rng(3)
    mean_jit = cc._pairwise_mean
    for n in range(1, 2 * cc.PAIRWISE_BLOCK + 2):
        for _ in range(20):
            d = rng.uniform(0.0, 1.0, n) ** rng.uniform(0.2, 4.0)
            if rng.random() < 0.3:
                d[(n + 1) // 2 :] = d[: n // 2][::-1]  # mirrored: the halves' sums in other orders
            assert cc.clearance_side_jit(d) == innate.clearance_side(d), n
            for lo, hi in ((0, n // 2), ((n + 1) // 2, n)):
                if 0 < hi - lo <= cc.PAIRWISE_BLOCK:
                    assert mean_jit(d, lo, hi) == float(d[lo:hi].mean()), (n, lo, hi)
    assert cc.clearance_side_jit(np.ones(2 * cc.PAIRWISE_BLOCK + 2)) == 0.0  # NumPy decides


def test_every_ablation_has_a_contact_kernel_code() -> None:
    # a new ablation value must be classified for the compiled contact step (hue_blind: as
    # "none", its hue being mapped before the kernel; merge of issue 15's nulls with issue 16)
    from typing import get_args

    from colornav.brain import compiled_contact
    from colornav.brain.params import BrainParams

    values = set(get_args(BrainParams.model_fields["ablation"].annotation))
    assert values == set(compiled_contact.ABLATIONS)
