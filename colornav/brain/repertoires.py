"""PI, CI, AR and RR repertoires: reasoning (1)-(5) and learning (8)-(13), vectorised over columns.

Shapes: q columns, l neurons per column, m sensors per column window. Functions that learn
update their array arguments in place (the brain owns pre-allocated state arrays).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


def squared_distances(w: FloatArray, x: FloatArray) -> FloatArray:
    """(q, l) squared distances of the neurons' weights (q, l, m) to their column's x (q, m)."""
    diff = w - x[:, None, :]
    return np.einsum("qlm,qlm->ql", diff, diff)


def pi_winners(w: FloatArray, x: FloatArray) -> IntArray:
    """Eq. (2)/(8): winner of each column, argmin_j ||x^k - w_j^k|| (ties: lowest index)."""
    return np.argmin(squared_distances(w, x), axis=1)


def pi_outputs(u: FloatArray, winners: IntArray) -> FloatArray:
    """Eq. (1): (q, l) outputs, u of the winner and 0 elsewhere."""
    y = np.zeros_like(u)
    cols = np.arange(u.shape[0])
    y[cols, winners] = u[cols, winners]
    return y


def activity_update(
    e: FloatArray, winners: IntArray, gain: float, loss: float, e_max: float
) -> None:
    """Eq. (3), in place: the winner's e grows by gain*e, the others' shrink by loss*e.

    The paper states e in [0, 2] without saying how; the result is clipped to [0, e_max].
    """
    cols = np.arange(e.shape[0])
    win_e = e[cols, winners] * (1.0 + gain)
    e *= 1.0 - loss
    e[cols, winners] = np.minimum(win_e, e_max)
    np.maximum(e, 0.0, out=e)


def ci_winners(
    w: FloatArray,
    x: FloatArray,
    silent: BoolArray,
    acceptance: FloatArray | None = None,
) -> IntArray:
    """Eq. (4) winners (q,), -1 for a column with no winner (its outputs are all 0).

    With `acceptance` None the winner is the plain argmin of eq. (2); otherwise it is the argmin
    among neurons with ||x - w_j|| < m_j as in eq. (11), and a column none accepts is silent.
    """
    d2 = squared_distances(w, x)
    if acceptance is not None:
        d2 = np.where(d2 < acceptance * acceptance, d2, np.inf)
    win = np.argmin(d2, axis=1)
    none = np.isinf(d2[np.arange(d2.shape[0]), win])
    return np.where(silent | none, -1, win)


def ci_outputs(winners: IntArray, neurons: int) -> FloatArray:
    """Eq. (4): (q, l) outputs, 1 at the winner and 0 elsewhere (all 0 for a silent column)."""
    y = np.zeros((winners.shape[0], neurons))
    has = winners >= 0
    y[np.flatnonzero(has), winners[has]] = 1.0
    return y


def association_sums(pi_out: FloatArray, w_ci: FloatArray, ci_win: IntArray) -> FloatArray:
    """s_k = x_k . w_k of eq. (5) for every AR (or RR) neuron k.

    The input x_k is column k's PI outputs (weights fixed at 1) followed by its CI outputs
    (weights w_ci[k]); with one-hot/winner-only outputs this is u_winner + w_ci[k, ci_winner].
    `pi_out` is the (q,) output of each column's PI winner.
    """
    cols = np.arange(w_ci.shape[0])
    ci_part = np.where(ci_win >= 0, w_ci[cols, np.maximum(ci_win, 0)], 0.0)
    return pi_out + ci_part


def association_outputs(s: FloatArray, alpha: float, phi: float) -> FloatArray:
    """Eq. (5): 0 below phi, alpha(s - phi) on the ramp, 1 from phi + 1/alpha on."""
    return np.minimum(np.maximum(alpha * (s - phi), 0.0), 1.0)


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
    win = pi_winners(wc, xc)
    hw = h[win]  # (c, l)
    w[cols] = wc + eta * hw[:, :, None] * (xc[:, None, :] - wc)
    u[cols] += eta * hw * (1.0 - u[cols]) * e_before[cols] / 3.0
    e[cols] = 1.0
    return win


def pi_map_update(
    w: FloatArray, x: FloatArray, winners: IntArray, rate: float, h: FloatArray
) -> None:
    """Eq. (9) at a small `rate` in every column, in place (the self-ordering of the PI map)."""
    w += rate * h[winners][:, :, None] * (x[:, None, :] - w)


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
    d = np.sqrt(squared_distances(wc, xc))  # (c, l)
    masked = np.where(d < m[cols], d, np.inf)
    win = np.argmin(masked, axis=1)
    rows = np.arange(cols.size)
    none = np.isinf(masked[rows, win])
    if empty == "argmin":
        win = np.where(none, np.argmin(d, axis=1), win)
        none = np.zeros_like(none)
    ok = ~none
    kc, ki = cols[ok], win[ok]
    d_before = d[rows[ok], ki]
    w[kc, ki] += eta * (x[kc] - w[kc, ki])
    if distance == "before":
        m[kc, ki] = d_before
    else:
        m[kc, ki] = np.sqrt(np.sum((x[kc] - w[kc, ki]) ** 2, axis=1))
    return np.where(ok, win, -1)


def association_learn(w: FloatArray, cols: IntArray, ci_win: IntArray, eta: float) -> None:
    """Eq. (13) in place: w_k += eta x (1 - w_k) for AR or RR neuron k in `cols`.

    x is column k's CI output after its learning, one-hot at the CI winner, so only the weight
    from that winner moves (by eta (1 - w)); columns with winner -1 are skipped.
    """
    ok = ci_win >= 0
    kc, ki = cols[ok], ci_win[ok]
    w[kc, ki] += eta * (1.0 - w[kc, ki])
