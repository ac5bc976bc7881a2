"""Winners a compiled span keeps from one quiet iteration to the next, and why they are exact.

With the weights fixed (learning off; in a learning pass, the CI weights between two
contacts), a column's winner (2) / (4) is a function of its input window alone, so a span
(`colornav.run.fastloop`, through `compiled_quiet.reason_kept`) can skip a search whose answer
it already knows:

- CI (4): the same input as the search kept (`same_input`, compared with `==`: a signed zero
  gives the same squared distances) has the same winner. Hues are per object, so a window
  that keeps seeing the same objects repeats its CI input exactly.
- PI (2), while no PI weight moves (no every-iteration map step (9)): an all-1.0 window
  (nothing in range) has one winner; and an input x near the input a of the last search keeps
  a's winner b. With E_j(x) the exact squared distance to neuron j, the triangle inequality
  gives sqrt E_b(x) <= sqrt E_b(a) + |x - a| and sqrt E_j(x) >= sqrt E_j(a) - |x - a|. The
  search at a computed every E_j(a) to a relative error below (m + 1) 2^-53 (m rounded
  differences squared, summed in order: 1e-14 for windows of up to 80 sensors), its winner b
  and the next smallest distance. While 2 |x - a| stays below the gap between those two
  square roots, less a margin of REL (relative) and ABS (squares that underflow) far above
  every rounding involved, every distance computed at x is larger than b's, so the search
  at x, first minimum first, would return b: the same winner, bit for bit. `reach_sq` turns
  the gap into a bound on |x - a|^2 once per search; `moved_sq` is |x - a|^2 as computed.

The kept winners are dropped (`forget`) after a contact iteration and never outlive a span.
tests/brain/test_compiled_kept.py checks the shortcut against the search near the bound and
on ties.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from colornav.brain import equations as eq
from colornav.jit import jit_inline

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

JIT_DEPENDS = ("colornav.brain.equations",)

NOT_KEPT = -3
"""A kept winner's value when nothing is kept."""
REL = 1e-12
"""Relative margin of `reach_sq`: a hundred times every rounding of the distances it bounds."""
ABS = 1e-150
"""Absolute margin of `reach_sq`: squares below the smallest normal double lose their relative
precision, by far less than this."""


class Kept(NamedTuple):
    """The winners kept for q columns of m sensors (`kept_empty`); zero-size: none kept."""

    far_win: IntArray  # (q,) PI winner of an all-1.0 window; NOT_KEPT: unknown
    pi_x: FloatArray  # (q, m) the PI input of the last search
    pi_win: IntArray  # (q,) its winner; NOT_KEPT: none
    pi_reach: FloatArray  # (q,) `reach_sq` of that search: how far the input may move
    ci_x: FloatArray  # (q, m) the CI input ci_win was found for
    ci_win: IntArray  # (q,) CI winner (4) of ci_x; NOT_KEPT: none kept


@jit_inline
def kept_empty(q: int, m: int, keep: bool) -> Kept:
    """A `Kept` for q columns of m sensors with nothing kept yet; zero-size when not `keep`."""
    if not keep:
        q = 0
    none = np.full(q, NOT_KEPT, np.int64)
    return Kept(
        none, np.empty((q, m)), none.copy(), np.empty(q), np.empty((q, m)), none.copy()
    )  # fmt: skip


@jit_inline
def forget(kept: Kept) -> None:
    """Drop every kept winner (the weights may have moved: after a contact iteration)."""
    kept.far_win[:] = NOT_KEPT
    kept.pi_win[:] = NOT_KEPT
    kept.ci_win[:] = NOT_KEPT


@jit_inline
def all_far(x: FloatArray, c: int) -> bool:
    """Row c of x is all 1.0 (nothing in range)."""
    for k in range(x.shape[1]):
        if x[c, k] != 1.0:
            return False
    return True


@jit_inline
def same_input(x: FloatArray, kept: FloatArray, c: int) -> bool:
    """Row c of x equals the kept row (==: a signed zero gives the same squared distances)."""
    for k in range(x.shape[1]):
        if x[c, k] != kept[c, k]:
            return False
    return True


@jit_inline
def pi_search(w: FloatArray, x: FloatArray, c: int) -> tuple[int, float, float]:
    """`equations.eq2_eq4_winner_jit(w, x, c, _, False)` (the same sums, the same first
    minimum, -2 on a NaN, -1 when no distance is below inf), with the winner's squared
    distance and the next smallest one (equal to it on a tie)."""
    best = -1
    bv = np.inf
    second = np.inf
    for j in range(w.shape[1]):
        acc = eq.squared_distance_jit(w, x, c, j)
        if acc != acc:
            return -2, bv, second
        second = min(second, max(acc, bv))  # the smallest but one, without a branch
        if acc < bv:
            bv = acc
            best = j
    return best, bv, second


@jit_inline
def reach_sq(best: float, second: float) -> float:
    """A bound on |x - a|^2 below which the winner of a search at a (squared distances `best`
    and `second`, its smallest two) stays x's winner (module docstring); -1: none. Each step
    rounds towards the safe side by far more than its own rounding."""
    b, s = math.sqrt(best), math.sqrt(second)
    gap = s * (1.0 - REL) - b * (1.0 + REL) - ABS - 1e-15 * s  # 1e-15 s: the subtraction's
    half = gap / (2.0 * (1.0 + REL) * (1.0 + REL)) - ABS
    if not half > 0.0:  # no gap (a tie), or NaN from inf - inf
        return -1.0
    return half * half * (1.0 - REL)


@jit_inline
def moved_sq(x: FloatArray, kept: FloatArray, c: int) -> float:
    """|x[c] - kept[c]|^2 as computed (its rounding is inside `reach_sq`'s margin)."""
    s = 0.0
    for k in range(x.shape[1]):
        d = x[c, k] - kept[c, k]
        s += d * d
    return s
