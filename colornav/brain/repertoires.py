"""PI, CI, AR and RR learning rules (8)-(13), vectorised over the learning columns (NumPy).

Each rule composes the equations of `colornav.brain.equations` (where the reasoning (1)-(5) is
too) for the columns that learn. Shapes: q columns, l neurons per column, m sensors per column
window. The rules update their array arguments in place (the brain owns pre-allocated state
arrays); `colornav.brain.compiled_learn` holds their compiled twins.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from colornav.brain import equations as eq

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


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
    """PI learning in columns `cols`, in place; returns their winners.

    (8) winner i by argmin; (9) w_j += eta h(i, j)(x - w_j) for every neuron j;
    (10) u_j += eta h(i, j)(1 - u_j) e_j(n) / 3 with e_j(n) = `e_before` (the degree of
    activity before this iteration's eq. (3) update), then e_j(n+1) = 1 for the whole column.
    """
    wc, xc = w[cols], x[cols]
    win = eq.eq8_pi_learning_winners(wc, xc)
    g = eta * h[win]  # (c, l)
    w[cols] = eq.eq9_prototype_step(wc, xc[:, None, :], g[:, :, None])
    u[cols] = eq.eq10_potential_step(u[cols], g, e_before[cols])
    e[cols] = 1.0
    return win


def pi_map_update(
    w: FloatArray, x: FloatArray, winners: IntArray, rate: float | FloatArray, h: FloatArray
) -> None:
    """Eq. (9) at a small `rate` (a float, or one per column) in every column, in place: the
    self-ordering of the PI map (`compiled.map_update` is its twin)."""
    g = h[winners] * np.reshape(rate, (-1, 1))
    w[...] = eq.eq9_prototype_step(w, x[:, None, :], g[:, :, None])


def ci_learn(
    w: FloatArray,
    m: FloatArray,
    x: FloatArray,
    cols: IntArray,
    eta: float,
    distance: str,
    empty: str,
) -> IntArray:
    """CI learning (11)-(12) in columns `cols`, in place; returns winners (-1: no learning).

    (11) winner = argmin over neurons whose distance is below their acceptance m; with none
    accepting, `empty` = "skip" leaves the column untouched and "argmin" uses the plain argmin.
    (12) w_i += eta (x - w_i); m_i = ||x - w_i|| measured `distance` = "before" or "after" the
    weight update.
    """
    if cols.size == 0:
        return np.zeros(0, dtype=np.int64)
    wc, xc = w[cols], x[cols]
    d = np.sqrt(eq.squared_distances_einsum(wc, xc))  # (c, l)
    win = eq.eq11_ci_learning_winners(d, m[cols], empty == "argmin")
    ok = win >= 0
    kc, ki = cols[ok], win[ok]
    d_before = d[np.flatnonzero(ok), ki]
    w[kc, ki] = eq.eq12_ci_prototype_step(w[kc, ki], x[kc], eta)
    if distance == "before":
        m[kc, ki] = d_before
    else:
        m[kc, ki] = np.sqrt(np.sum((x[kc] - w[kc, ki]) ** 2, axis=1))
    return win


def association_learn(w: FloatArray, cols: IntArray, ci_win: IntArray, eta: float) -> None:
    """Eq. (13) in place: w_k += eta x (1 - w_k) for AR or RR neuron k in `cols`.

    x is column k's CI output after its learning, one-hot at the CI winner, so only the weight
    from that winner moves (by eta (1 - w)); columns with winner -1 are skipped.
    """
    ok = ci_win >= 0
    kc, ki = cols[ok], ci_win[ok]
    w[kc, ki] = eq.eq13_association_step(w[kc, ki], eta)
