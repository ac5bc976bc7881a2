"""The winners a compiled span keeps (colornav.brain.compiled_kept) are the searched ones."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from colornav.brain import compiled_kept as ck
from colornav.brain import equations as eq
from colornav.jit import HAVE_NUMBA

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")


def _search(w: np.ndarray, x: np.ndarray, c: int = 0) -> int:
    return int(eq.eq2_eq4_winner_jit(w, x, c, np.empty((1, 1)), False))


def test_pi_search_is_the_winner_search_with_its_two_smallest_distances() -> None:
    rng = np.random.default_rng(0)
    for _ in range(300):
        n = int(rng.integers(1, 14))
        w = rng.random((1, n, 5))
        if n > 2 and rng.random() < 0.3:
            w[0, n - 1] = w[0, 1]  # an exact tie: the second smallest equals the smallest
        x = rng.random((1, 5))
        win, best, second = ck.pi_search(w, x, 0)
        sums = sorted(_sums(w, x))
        assert win == _search(w, x)
        assert best == sums[0]
        assert second == (sums[1] if n > 1 else math.inf)
    w = np.ones((1, 3, 5))
    w[0, 1, 2] = np.nan
    assert ck.pi_search(w, np.zeros((1, 5)), 0)[0] == -2 == _search(w, np.zeros((1, 5)))


def _sums(w: np.ndarray, x: np.ndarray) -> list[float]:
    """Each neuron's squared distance summed in the search's order (left to right)."""
    out = []
    for j in range(w.shape[1]):
        acc = 0.0
        for k in range(x.shape[1]):
            d = float(w[0, j, k] - x[0, k])
            acc += d * d
        out.append(acc)
    return out


def test_reach_is_none_for_a_tie_and_a_single_neuron() -> None:
    assert ck.reach_sq(0.25, 0.25) == -1.0
    assert ck.reach_sq(0.25, math.inf) == -1.0  # kept out (inf - inf), never wrong
    assert ck.reach_sq(0.0, 1.0) > 0.0
    # the exact bound is (sqrt(second) - sqrt(best)) / 2, squared; the margin only shrinks it
    assert 0.25 * (1.0 - 1e-9) < ck.reach_sq(0.0, 1.0) < 0.25


@pytest.mark.parametrize("seed", range(4))
def test_an_input_within_reach_has_the_kept_winner(seed: int) -> None:
    """Inputs on the edge of the reach (and just inside it), in random directions, around
    random anchors, with prototypes drawn close together: the search returns the winner kept
    whenever moved_sq < reach_sq, which happens often here."""
    rng = np.random.default_rng(seed)
    reused = 0
    for _ in range(400):
        n = int(rng.integers(2, 13))
        centre = rng.random(5)
        w = (centre + rng.normal(0.0, 10.0 ** rng.uniform(-9, -1), (n, 5)))[None]
        a = (centre + rng.normal(0.0, 0.05, 5))[None]
        win, best, second = ck.pi_search(w, a, 0)
        reach = ck.reach_sq(best, second)
        if reach <= 0.0:
            continue
        for scale in (1.0, 1.0 - 1e-12, 0.999, 0.5, 1e-3):
            u = rng.normal(size=5)
            x = a + u / np.linalg.norm(u) * math.sqrt(reach) * scale
            if ck.moved_sq(x, a, 0) < reach:
                reused += 1
                assert _search(w, x) == win
    assert reused > 500


def test_kept_empty_and_forget() -> None:
    kept: Any = ck.kept_empty(4, 5, True)
    assert kept.pi_x.shape == (4, 5) and (kept.pi_win == ck.NOT_KEPT).all()
    kept.pi_win[:] = 1
    kept.ci_win[:] = 2
    kept.far_win[:] = 0
    ck.forget(kept)
    assert (kept.pi_win == ck.NOT_KEPT).all() and (kept.ci_win == ck.NOT_KEPT).all()
    assert (kept.far_win == ck.NOT_KEPT).all()
    assert ck.kept_empty(4, 5, False).pi_win.shape == (0,)
