"""Compiled (numba) kernels of the brain's step-by-step path, beside the NumPy reference.

The equations are `colornav.brain.equations` (NumPy forms and their inlined `_jit` twins); this
module holds what the Brain needs around them when the kernel is "numba" (`colornav.jit`:
$COLORNAV_KERNEL, default numba), each returning exactly what its NumPy counterpart returns:

- `column_inputs` (`Brain._inputs`) and `all_finite`: gathers and comparisons;
- `map_update`: eq. (9) at the map's rate in every column (`repertoires.pi_map_update`);
- `learning_winner`: eq. (8)'s winner for `compiled_learn.pi_learn`. NumPy sums its squared
  distances with `np.einsum` (`equations.squared_distances_einsum`), whose order (SIMD lanes,
  fused multiply-adds) depends on the CPU, so a compiled sum may differ from it in the last bits.
  Any order of summing m non-negative rounded products is within gamma_m = m u / (1 - m u)
  (u = 2**-53) of the exact sum, so whenever every comparison the winner depends on is decided by
  more than TIE_MARGIN times the values, einsum's values compare the same way and the winner is
  NumPy's. When one is not (a near-tie), it says so and the caller runs the NumPy rule: the
  result is NumPy's in every case.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from colornav.brain import equations as eq
from colornav.jit import jit, jit_inline

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

JIT_DEPENDS = ("colornav.brain.equations",)

SILENT_MODES = {"never": 0, "window_empty": 1, "centre_empty": 2}
"""`BrainParams.ci_silent` as the integer code `column_inputs` takes."""
EPS = 2.0**-52
TIE_MARGIN = 4.0 * EPS
"""Per summed term: a squared distance of m terms is within TIE_MARGIN * m * value of einsum's
(over 2x the worst-case rounding of both sums), plus TINY for subnormal values."""
TINY = 1e-300


@jit
def _finite(a: FloatArray) -> bool:
    for v in a:
        if not np.isfinite(v):
            return False
    return True


@jit
def all_finite(a: FloatArray, b: FloatArray, c: FloatArray) -> bool:
    """True when no entry of the three arrays is NaN or infinite."""
    return _finite(a) and _finite(b) and _finite(c)


def column_inputs(
    distance: FloatArray,
    hue: FloatArray,
    windows: IntArray,
    centres: IntArray,
    no_hue_value: float,
    mode: int,
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """`Brain._inputs`: each column's window of distances and hues (no_hue_value where nothing is
    seen), and the silent mask of `ci_silent` mode (see SILENT_MODES)."""
    q, m = windows.shape
    # Allocated here: a NumPy array handed back by numba costs more than one passed in.
    x_d, x_h, silent = np.empty((q, m)), np.empty((q, m)), np.empty(q, dtype=np.bool_)
    _column_inputs(distance, hue, windows, centres, no_hue_value, mode, x_d, x_h, silent)
    return x_d, x_h, silent


@jit
def _column_inputs(
    distance: FloatArray,
    hue: FloatArray,
    windows: IntArray,
    centres: IntArray,
    no_hue_value: float,
    mode: int,
    x_d: FloatArray,
    x_h: FloatArray,
    silent: BoolArray,
) -> None:
    q, m = windows.shape
    for c in range(q):
        seen_any = False
        for k in range(m):
            s = windows[c, k]
            x_d[c, k] = distance[s]
            h = hue[s]
            if h >= 0.0:
                x_h[c, k] = h
                seen_any = True
            else:
                x_h[c, k] = no_hue_value
        if mode == 0:
            silent[c] = False
        elif mode == 1:
            silent[c] = not seen_any
        else:
            silent[c] = not hue[centres[c]] >= 0.0


@jit_inline
def _same_row(w: FloatArray, c: int, i: int, j: int) -> bool:
    for k in range(w.shape[2]):
        if w[c, i, k] != w[c, j, k]:
            return False
    return True


@jit_inline
def _one_step(w: FloatArray, x: FloatArray, c: int, j: int) -> bool:
    """`_order_exact`'s common case: every non-zero |d| is one and the same power of two (a
    neuron one ulp from its input in every component), or none is non-zero. Its squares are
    equal powers of two and every partial sum a small multiple of one: exact in any order."""
    step = 0.0
    for k in range(x.shape[1]):
        d = abs(w[c, j, k] - x[c, k])
        if d == 0.0:
            continue
        if step == 0.0:
            step = d
        elif d != step:
            return False
    if step == 0.0:
        return True
    return 2.0**-500 < step < 2.0**500 and math.frexp(step)[0] == 0.5


@jit_inline
def _order_exact(w: FloatArray, x: FloatArray, c: int, j: int) -> bool:
    """True when every summation order (fused or not) of neuron j's squared distance gives the
    same bits: at most one term is non-zero, or every square d*d is exact (d has at most 26
    significant bits) and every partial sum is a multiple of the smallest term's last bit below
    2**53 of those bits. The second is the converged neuron one rounding step from its input
    (each d one ulp), a frequent near-tie."""
    if _one_step(w, x, c, j):
        return True
    g = np.inf
    total = 0.0
    terms = 0
    inexact = False
    for k in range(x.shape[1]):
        d = w[c, j, k] - x[c, k]
        if d == 0.0:
            continue
        terms += 1
        if not 2.0**-500 < abs(d) < 2.0**500:
            inexact = True
            continue
        big = d * 134217729.0  # 2**27 + 1: Veltkamp's split, hi keeps 26 bits
        if d - (big - (big - d)) != 0.0:
            inexact = True
            continue
        t = d * d
        mant, ex = math.frexp(t)
        sig = int(mant * 2.0**53)  # the 53-bit significand as an integer, t = sig * 2**(ex-53)
        low = math.frexp(float(sig & -sig))[1] - 1  # its trailing zero bits
        g = min(g, math.ldexp(1.0, ex - 53 + low))  # the value of t's last set bit
        total += t
    if terms <= 1:
        return True
    return not inexact and total < 2.0**53 * g


@jit
def learning_winner(w: FloatArray, x: FloatArray, c: int, d2: FloatArray, memo: IntArray) -> int:
    """Eq. (8): the first argmin of the squared distances of column c's neurons to x[c] (as
    `equations.eq8_pi_learning_winners` decides it), -2 when a comparison it depends on is a
    near-tie: values closer than the worst-case rounding of two sums, unless both sums are the
    same in every order (`_order_exact`) or the prototypes are identical. `d2` and `memo` are
    scratch space of one entry per neuron."""
    n, m = w.shape[1], x.shape[1]
    k_tie = TIE_MARGIN * m
    best = -1
    bv = np.inf  # best and second-best sums
    sv = np.inf
    for j in range(n):
        memo[j] = -1
        acc = eq.squared_distance_jit(w, x, c, j)
        if acc != acc:
            return -2  # NaN: argmin would pick it; let NumPy decide
        d2[j] = acc
        if acc < bv:
            sv, bv, best = bv, acc, j
        elif acc < sv:
            sv = acc
    # Every rival is at least sv away; far enough apart for the largest possible rounding?
    if sv == np.inf or sv - bv > k_tie * (sv + bv) + 2.0 * TINY:
        return best
    return best if _rivals_exact(w, x, c, best, d2, memo) else -2


@jit_inline
def _rivals_exact(
    w: FloatArray, x: FloatArray, c: int, best: int, d2: FloatArray, memo: IntArray
) -> bool:
    """True when every neuron whose sum d2[j] is within rounding of the best's is identical to
    it or has, like it, a sum that is the same in every order (`_order_exact`, memoised)."""
    bv = d2[best]
    k_tie = TIE_MARGIN * x.shape[1]
    for j in range(w.shape[1]):
        v = d2[j]
        if j == best or v == np.inf or v - bv > k_tie * (v + bv) + 2.0 * TINY:
            continue
        if v == bv and _same_row(w, c, j, best):
            continue  # identical prototypes: equal sums in every order
        for i in (j, best):
            if memo[i] < 0:
                memo[i] = 1 if _order_exact(w, x, c, i) else 0
            if memo[i] == 0:
                return False
    return True


@jit
def map_update(
    w: FloatArray, x: FloatArray, h: FloatArray, rate: FloatArray, winners: IntArray
) -> None:
    """`repertoires.pi_map_update` with one rate per column, in place: eq. (9) with
    g = h[winner_c, j] * rate[c]."""
    q, n, m = w.shape
    for c in range(q):
        hw = winners[c]
        for j in range(n):
            g = h[hw, j] * rate[c]
            for k in range(m):
                w[c, j, k] = eq.eq9_prototype_step_jit(w[c, j, k], x[c, k], g)
