"""Compiled (numba) twins of the brain's contact learning rules (8)-(14).

Each returns what its NumPy function in `repertoires` / `actuator` returns and leaves the same
arrays behind, bit for bit, calling the same equations (`colornav.brain.equations`, inlined);
`Brain._learn` calls them when the kernel is numba, and tests/brain/test_compiled.py checks them
against the NumPy functions.

- `pi_learn` (8)-(10): the winners are decided by `compiled.learning_winner` (a near-tie falls
  back to NumPy before anything changes); the updates (9), (10) element by element.
- `ci_learn` (11)-(12): the distances are NumPy's own (`equations.squared_distances_einsum` on
  the same rows, as `repertoires.ci_learn` computes them), because the acceptance radii store
  them; the masked argmin (11) and the update (12) are compiled. The "after" radius (a NumPy
  sum) stays NumPy.
- `association_learn` (13) and `actuator_learn` (14): element by element.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from colornav.brain import actuator as act
from colornav.brain import compiled
from colornav.brain import equations as eq
from colornav.brain import repertoires as rep
from colornav.jit import jit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

JIT_DEPENDS = ("colornav.brain.equations", "colornav.brain.compiled")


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
        wi = compiled.learning_winner(w, x, cols[i], d2, memo)  # (8)
        if wi < 0:
            return False
        win[i] = wi
    for i in range(cols.size):
        c = cols[i]
        for j in range(n):
            g = eta * h[win[i], j]
            for k in range(w.shape[2]):
                w[c, j, k] = eq.eq9_prototype_step_jit(w[c, j, k], x[c, k], g)
            u[c, j] = eq.eq10_potential_step_jit(u[c, j], g, e_before[c, j])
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
        win[i] = eq.eq11_ci_learning_winner_jit(d, i, m, cols[i], plain_if_none)
        if win[i] == -2:
            return False
    for i in range(cols.size):
        c, b = cols[i], win[i]
        if b < 0:
            continue
        for k in range(w.shape[2]):
            w[c, b, k] = eq.eq12_ci_prototype_step_jit(w[c, b, k], x[c, k], eta)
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
    d = np.sqrt(eq.squared_distances_einsum(w[cols], x[cols]))  # (11): NumPy's, stored as m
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
            w[c, b] = eq.eq13_association_step_jit(w[c, b], eta)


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
            w[j, col] = eq.eq14_actuator_step_jit(w[j, col], eta, y[i, j], x[i])
    return True


def actuator_learn(
    w: FloatArray, inputs: IntArray, x: FloatArray, y: FloatArray, eta: float
) -> None:
    """`actuator.actuator_learn`, eq. (14)."""
    if inputs.size and not _actuator_learn(w, inputs, x, y, eta):
        act.actuator_learn(w, inputs, x, y, eta)
