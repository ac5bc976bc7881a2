"""Compiled (numba) twins of the brain's contact learning rules (8)-(14), as in `compiled`.

Each returns what its NumPy function in `repertoires` / `actuator` returns and leaves the same
arrays behind, bit for bit; `Brain._learn` calls them when the kernel is numba, and
tests/test_fastpath_brain.py checks them against the NumPy functions.

- `pi_learn` (8)-(10): the winners are decided as in `compiled.associate` (a near-tie falls back
  to NumPy before anything changes); the updates are element-wise in NumPy's order.
- `ci_learn` (11)-(12): the distances are NumPy's own (`repertoires.squared_distances` on the
  same rows, as `repertoires.ci_learn` computes them), because the acceptance radii store them;
  the masked argmin and the update are compiled. The "after" radius (a NumPy sum) stays NumPy.
- `association_learn` (13) and `actuator_learn` (14): element-wise.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from colornav.brain import actuator as act
from colornav.brain import compiled
from colornav.brain import repertoires as rep
from colornav.jit import jit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

JIT_DEPENDS = ("colornav.brain.compiled",)


@jit
def _pi_learn(
    w: FloatArray,
    u: FloatArray,
    e: FloatArray,
    e_before: FloatArray,
    x: FloatArray,
    cols: IntArray,
    eta: float,
    h: FloatArray,
    win: IntArray,
) -> bool:
    n = w.shape[1]
    d2 = np.empty(n)
    memo = np.empty(n, dtype=np.int64)
    for i in range(cols.size):  # every winner first: a near-tie must leave the state untouched
        wi = compiled._winner(w, x, cols[i], d2.reshape(1, n), False, d2, memo)  # (8)
        if wi < 0:
            return False
        win[i] = wi
    for i in range(cols.size):
        c = cols[i]
        for j in range(n):
            g = eta * h[win[i], j]
            for k in range(w.shape[2]):
                w[c, j, k] = w[c, j, k] + g * (x[c, k] - w[c, j, k])  # (9)
            u[c, j] = u[c, j] + g * (1.0 - u[c, j]) * e_before[c, j] / 3.0  # (10)
            e[c, j] = 1.0
    return True


def pi_learn(
    w: FloatArray,
    u: FloatArray,
    e: FloatArray,
    e_before: FloatArray,
    x: FloatArray,
    cols: IntArray,
    eta: float,
    h: FloatArray,
) -> IntArray:
    """`repertoires.pi_learn`."""
    win = np.empty(cols.size, dtype=np.int64)
    if not _pi_learn(w, u, e, e_before, x, cols, eta, h, win):
        return rep.pi_learn(w, u, e, e_before, x, cols, eta, h)
    return win


@jit
def _ci_learn(
    w: FloatArray,
    m: FloatArray,
    x: FloatArray,
    cols: IntArray,
    eta: float,
    plain_if_none: bool,
    d: FloatArray,
    win: IntArray,
) -> bool:
    for i in range(cols.size):  # decide first (NaN: let NumPy decide, nothing changed yet)
        c = cols[i]
        best = -1
        bv = np.inf
        first = 0  # plain argmin, for `empty` = "argmin"
        for j in range(d.shape[1]):
            v = d[i, j]
            if v != v:
                return False
            if v < d[i, first]:
                first = j
            if v < m[c, j] and v < bv:
                best, bv = j, v
        if best < 0 and plain_if_none:
            best = first
        win[i] = best
    for i in range(cols.size):
        c, b = cols[i], win[i]
        if b < 0:
            continue
        for k in range(w.shape[2]):
            w[c, b, k] = w[c, b, k] + eta * (x[c, k] - w[c, b, k])  # (12)
        m[c, b] = d[i, b]
    return True


def ci_learn(
    w: FloatArray,
    m: FloatArray,
    x: FloatArray,
    cols: IntArray,
    eta: float,
    distance: str,
    empty: str,
) -> IntArray:
    """`repertoires.ci_learn`."""
    if cols.size == 0 or distance != "before":
        return rep.ci_learn(w, m, x, cols, eta, distance, empty)
    d = np.sqrt(rep.squared_distances(w[cols], x[cols]))  # (11): NumPy's values, stored as m
    win = np.empty(cols.size, dtype=np.int64)
    if not _ci_learn(w, m, x, cols, eta, empty == "argmin", d, win):
        return rep.ci_learn(w, m, x, cols, eta, distance, empty)
    return win


@jit
def association_learn(w: FloatArray, cols: IntArray, ci_win: IntArray, eta: float) -> None:
    """`repertoires.association_learn`, eq. (13)."""
    for i in range(cols.size):
        if ci_win[i] >= 0:
            c, b = cols[i], ci_win[i]
            w[c, b] = w[c, b] + eta * (1.0 - w[c, b])


@jit
def _actuator_learn(
    w: FloatArray, inputs: IntArray, x: FloatArray, y: FloatArray, eta: float
) -> bool:
    for i in range(1, inputs.size):
        if not inputs[i] > inputs[i - 1]:
            return False  # not strictly increasing: maybe repeated (NumPy's last write wins)
    for i in range(inputs.size):
        col = inputs[i]
        for j in range(w.shape[0]):
            w[j, col] = w[j, col] + eta * y[i, j] * x[i] * (1.0 - w[j, col])
    return True


def actuator_learn(
    w: FloatArray, inputs: IntArray, x: FloatArray, y: FloatArray, eta: float
) -> None:
    """`actuator.actuator_learn`, eq. (14)."""
    if inputs.size and not _actuator_learn(w, inputs, x, y, eta):
        act.actuator_learn(w, inputs, x, y, eta)
