"""Compiled (numba) twins of the brain's per-iteration steps that NumPy spends most time on.

The NumPy functions in `repertoires` and `network` stay the definition of the model; the Brain
calls these only when the kernel is "numba" (`colornav.jit`: $COLORNAV_KERNEL, default numba),
and tests/test_fastpath.py checks them against the NumPy path. Each returns exactly what its NumPy
counterpart returns, bit for bit:

- `column_inputs`, `activity_update` (3), `map_update` (9) and the association outputs (5) are
  gathers, comparisons and element-wise arithmetic: the same operations in the same order round
  the same way (no fastmath, no fused multiply-add).
- The winners of (2) and (4) compare squared distances. NumPy sums them with `np.einsum`, whose
  order (SIMD lanes, fused multiply-adds) depends on the CPU, so a compiled sum may differ from it
  in the last bits. Any order of summing m non-negative rounded products is within
  gamma_m = m u / (1 - m u) (u = 2**-53) of the exact sum, so whenever every comparison a winner
  depends on is decided by more than TIE_MARGIN times the values, einsum's values compare the same
  way and the winners are NumPy's. When one is not (a near-tie), `associate` returns None and the
  Brain runs the NumPy reasoning for that iteration: the result is NumPy's in every case.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from colornav.jit import jit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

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


@jit
def _same_row(w: FloatArray, c: int, i: int, j: int) -> bool:
    for k in range(w.shape[2]):
        if w[c, i, k] != w[c, j, k]:
            return False
    return True


@jit
def _order_exact(w: FloatArray, x: FloatArray, c: int, j: int) -> bool:
    """True when every summation order (fused or not) of neuron j's squared distance gives the
    same bits: at most one term is non-zero, or every square d*d is exact (d has at most 26
    significant bits) and every partial sum is a multiple of the smallest term's last bit below
    2**53 of those bits. The second is the converged neuron one rounding step from its input
    (each d one ulp), a frequent near-tie."""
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
        sig = int(mant * 2.0**53)
        zeros = 0
        while sig % 2 == 0:
            sig //= 2
            zeros += 1
        g = min(g, math.ldexp(1.0, ex - 53 + zeros))
        total += t
    if terms <= 1:
        return True
    return not inexact and total < 2.0**53 * g


@jit
def _sq(w: FloatArray, x: FloatArray, c: int, j: int) -> float:
    acc = 0.0
    for k in range(x.shape[1]):
        d = w[c, j, k] - x[c, k]
        acc += d * d
    return acc


@jit
def _near(w: FloatArray, x: FloatArray, c: int, i: int, j: int, a: float, b: float) -> bool:
    """Could einsum order neuron i's sum `a` and j's sum `b` differently from this order?"""
    if abs(a - b) > TIE_MARGIN * x.shape[1] * (a + b) + 2.0 * TINY:
        return False
    if a == b and _same_row(w, c, i, j):
        return False  # identical prototypes: equal sums in every order
    return not (_order_exact(w, x, c, i) and _order_exact(w, x, c, j))


@jit
def _winner(w: FloatArray, x: FloatArray, c: int, thresh: FloatArray, use_thresh: bool) -> int:
    """First argmin of the squared distances of column c's neurons to x[c] (among those below
    thresh[c] when use_thresh), -1 when none qualifies, -2 when a comparison it depends on is a
    near-tie (see `_near`; thresholds are compared as the sum of a neuron with itself)."""
    n, m = w.shape[1], x.shape[1]
    best = -1
    bv = np.inf  # best and second-best sums among the qualifying neurons
    sv = np.inf
    edge = False  # some sum lies within rounding of its threshold
    for j in range(n):
        acc = 0.0
        for k in range(m):
            d = w[c, j, k] - x[c, k]
            acc += d * d
        if acc != acc:
            return -2  # NaN: argmin would pick it; let NumPy decide
        if use_thresh:
            t = thresh[c, j]
            if abs(acc - t) <= TIE_MARGIN * m * acc + TINY:
                edge = True
            if not acc < t:
                continue
        if acc < bv:
            sv, bv, best = bv, acc, j
        elif acc < sv:
            sv = acc
    if edge:
        for j in range(n):
            v = _sq(w, x, c, j)
            if abs(v - thresh[c, j]) <= TIE_MARGIN * m * v + TINY and not _order_exact(w, x, c, j):
                return -2
    if best < 0:
        return -1
    # Every rival is at least sv away; far enough apart for the largest possible rounding?
    if sv == np.inf or sv - bv > TIE_MARGIN * m * (sv + bv) + 2.0 * TINY:
        return best
    for j in range(n):
        if j == best:
            continue
        v = _sq(w, x, c, j)
        if use_thresh and not v < thresh[c, j]:
            continue
        if _near(w, x, c, j, best, v, bv):
            return -2
    return best


@jit
def _associate(
    pi_w: FloatArray,
    x_d: FloatArray,
    pi_u: FloatArray,
    ci_w: FloatArray,
    x_h: FloatArray,
    silent: BoolArray,
    accept: FloatArray,
    use_accept: bool,
    ar_w: FloatArray,
    rr_w: FloatArray,
    alpha: float,
    phi_ar: float,
    phi_rr: float,
    pi_win: IntArray,
    ci_win: IntArray,
    out: FloatArray,
) -> bool:
    q = pi_w.shape[0]
    thresh = np.empty((q, ci_w.shape[1]))
    if use_accept:
        for c in range(q):
            for j in range(ci_w.shape[1]):
                thresh[c, j] = accept[c, j] * accept[c, j]
    for c in range(q):
        pw = _winner(pi_w, x_d, c, thresh, False)  # (2)
        cw = _winner(ci_w, x_h, c, thresh, use_accept)  # (4)
        if pw == -2 or cw == -2:
            return False
        if silent[c]:
            cw = -1
        pi_win[c] = pw
        ci_win[c] = cw
        u = pi_u[c, pw]  # (1)
        ca = ar_w[c, cw] if cw >= 0 else 0.0
        cr = rr_w[c, cw] if cw >= 0 else 0.0
        out[c] = min(max(alpha * ((u + ca) - phi_ar), 0.0), 1.0)  # (5)
        out[q + c] = min(max(alpha * ((u + cr) - phi_rr), 0.0), 1.0)  # (5)
    return True


def associate(
    pi_w: FloatArray,
    x_d: FloatArray,
    pi_u: FloatArray,
    ci_w: FloatArray,
    x_h: FloatArray,
    silent: BoolArray,
    accept: FloatArray | None,
    ar_w: FloatArray,
    rr_w: FloatArray,
    alpha: float,
    phi_ar: float,
    phi_rr: float,
) -> tuple[IntArray, IntArray, FloatArray, FloatArray, FloatArray] | None:
    """Reasoning (1)-(5) as `Brain._reason` computes it: (pi_win, ci_win, ar, rr, ar then rr), or
    None on a near-tie (the caller then runs the NumPy reasoning). `accept` is the CI acceptance
    radii when they gate the CI winner (ci_reasoning = "accepted"), else None."""
    q = pi_w.shape[0]
    pi_win, ci_win, out = np.empty(q, dtype=np.int64), np.empty(q, dtype=np.int64), np.empty(2 * q)
    ok = _associate(
        pi_w,
        x_d,
        pi_u,
        ci_w,
        x_h,
        silent,
        pi_u if accept is None else accept,
        accept is not None,
        ar_w,
        rr_w,
        alpha,
        phi_ar,
        phi_rr,
        pi_win,
        ci_win,
        out,
    )
    if not ok:
        return None
    return pi_win, ci_win, out[:q], out[q:], out


@jit
def activity_update(
    e: FloatArray, winners: IntArray, gain: float, loss: float, e_max: float
) -> None:
    """`repertoires.activity_update`, eq. (3), in place."""
    q, n = e.shape
    up = 1.0 + gain
    down = 1.0 - loss
    for c in range(q):
        w = winners[c]
        win_e = e[c, w] * up
        for j in range(n):
            e[c, j] *= down
        e[c, w] = min(win_e, e_max)
        for j in range(n):
            e[c, j] = max(e[c, j], 0.0)


@jit
def map_update(
    w: FloatArray, x: FloatArray, h: FloatArray, rate: FloatArray, winners: IntArray
) -> None:
    """The Brain's every-iteration eq. (9) step, in place:
    w[c, j] += h[winner_c, j] * rate[c] * (x[c] - w[c, j])."""
    q, n, m = w.shape
    for c in range(q):
        hw = winners[c]
        for j in range(n):
            g = h[hw, j] * rate[c]
            for k in range(m):
                w[c, j, k] += g * (x[c, k] - w[c, j, k])
