"""The paper's equations (1)-(14), each defined once, numbered and with its formula.

Shapes: q columns, l neurons per column, m sensors per column window, r actuator neurons.

Every other module of the brain calls these: the NumPy reference (`network`, `repertoires`,
`actuator`) and the compiled kernels (`compiled`, `compiled_learn`, `compiled_quiet`), which
numba inlines. Three kinds of definition:

- an element-wise formula (eqs. 5, 9, 10, 12, 13, 14) is one function, valid on NumPy arrays
  and on floats alike; its `_jit` name is the same function compiled for the kernels (numba
  evaluates the same operations in the same order on each element, so the bits agree);
- a loop that NumPy vectorises and numba runs element by element (eqs. 2/4 distances, 3, 6, 7,
  11) has its two forms side by side, the compiled one named `..._jit`, with one signature
  (or, for a per-column kernel form, the column index `c` added) and a test that they agree
  (tests/brain/test_compiled.py, tests/brain/test_compiled_quiet.py);
- an output that is a gather (eqs. 1, 4) keeps its full NumPy form here; the network and the
  kernels use the winner-only shortcut that eq. (5)'s sums document.

Bit-identity: no fastmath, no fused multiply-add, the same order of operations in both forms.
Distances are summed over the window left to right (`squared_distances`); learning's winner (8)
and the CI radii (11)-(12) keep NumPy's `einsum` order (`squared_distances_einsum`), which the
compiled learning rules reproduce through a near-tie rule (`compiled.learning_winner`).
"""

from __future__ import annotations

import math
from typing import TypeVar, overload

import numpy as np
from numpy.typing import NDArray

from colornav.jit import jit, jit_inline

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]
Value = TypeVar("Value", FloatArray, float)
"""An element-wise formula's operands: arrays (NumPy) or floats (inside a kernel)."""


# -- distances of (2), (4), (8), (11) ----------------------------------------------------------
def squared_distances(w: FloatArray, x: FloatArray) -> FloatArray:
    """(q, l) squared distances ||x^k - w_j^k||^2 of eqs. (2) and (4), summed over the window
    left to right with one rounding per product and per sum: the order `squared_distance_jit`
    repeats, so the reasoning's winners agree bit for bit without a near-tie rule."""
    diff = w - x[:, None, :]
    sq = diff * diff
    acc = sq[:, :, 0].copy()
    for k in range(1, sq.shape[2]):
        acc += sq[:, :, k]
    out: FloatArray = acc
    return out


@jit_inline
def squared_distance_jit(w: FloatArray, x: FloatArray, c: int, j: int) -> float:
    """`squared_distances(w, x)[c, j]`: neuron j of column c, in the same order."""
    acc = 0.0
    for k in range(x.shape[1]):
        d = w[c, j, k] - x[c, k]
        acc += d * d
    return acc


def squared_distances_einsum(w: FloatArray, x: FloatArray) -> FloatArray:
    """`squared_distances` summed by `np.einsum` (a CPU-dependent order): the distances of
    learning's winner (8) and of the CI radii (11)-(12), kept so that learning gives the bits
    it always gave."""
    diff = w - x[:, None, :]
    out: FloatArray = np.einsum("qlm,qlm->ql", diff, diff)
    return out


# -- (1) ---------------------------------------------------------------------------------------
def eq1_pi_outputs(u: FloatArray, winners: IntArray) -> FloatArray:
    """Eq. (1): y_j = u_j for the column's winner j = i, 0 for its other neurons; (q, l)."""
    y = np.zeros_like(u)
    cols = np.arange(u.shape[0])
    y[cols, winners] = u[cols, winners]
    return y


# -- (2) and (4): winners --------------------------------------------------------------------
def eq2_pi_winners(w: FloatArray, x: FloatArray) -> IntArray:
    """Eq. (2): i = argmin_j ||x^k - w_j^k|| in each column (ties: the lowest index); (q,)."""
    win: IntArray = np.argmin(squared_distances(w, x), axis=1)
    return win


def eq4_ci_winners(
    w: FloatArray, x: FloatArray, silent: BoolArray, acceptance: FloatArray | None = None
) -> IntArray:
    """Eq. (4) winners (q,): argmin_j ||x^k - w_j^k|| as in (2), -1 for a silent column.

    With `acceptance` (ci_reasoning "accepted", D7) only neurons with ||x - w_j|| < m_j
    compete, and a column that none accepts has no winner (-1) either.
    """
    d2 = squared_distances(w, x)
    if acceptance is not None:
        d2 = np.where(d2 < acceptance * acceptance, d2, np.inf)
    win = np.argmin(d2, axis=1)
    return np.where(silent | np.isinf(d2[np.arange(d2.shape[0]), win]), -1, win)


@jit_inline
def eq2_eq4_winner_jit(
    w: FloatArray, x: FloatArray, c: int, thresh: FloatArray, use_thresh: bool
) -> int:
    """Column c's winner of eq. (2) (`use_thresh` False) or (4) before the silent rule: the
    first argmin of `squared_distance_jit`, among the neurons with a squared distance below
    thresh[c] when use_thresh; -1 when none is, -2 on a NaN (NumPy's argmin would pick it)."""
    best = -1
    bv = np.inf
    for j in range(w.shape[1]):
        acc = squared_distance_jit(w, x, c, j)
        if acc != acc:
            return -2
        if use_thresh and not acc < thresh[c, j]:
            continue  # not accepted: out of the competition, as np.where(.., inf) does
        if acc < bv:
            bv = acc
            best = j
    return best


def eq4_ci_outputs(winners: IntArray, neurons: int) -> FloatArray:
    """Eq. (4): (q, l) outputs, 1 at the winner and 0 elsewhere (all 0 for a silent column)."""
    y = np.zeros((winners.shape[0], neurons))
    has = winners >= 0
    y[np.flatnonzero(has), winners[has]] = 1.0
    return y


# -- (3) ---------------------------------------------------------------------------------------
def eq3_activity_update(
    e: FloatArray, winners: IntArray, gain: float, loss: float, e_max: float
) -> None:
    """Eq. (3), in place: e_i(n+1) = e_i(n)(1 + gain) for the winner i, e_j(n)(1 - loss) for
    the others.

    The paper states e in [0, 2] without saying how; the result is clipped to [0, e_max].
    """
    cols = np.arange(e.shape[0])
    win_e = e[cols, winners] * (1.0 + gain)
    e *= 1.0 - loss
    e[cols, winners] = np.minimum(win_e, e_max)
    np.maximum(e, 0.0, out=e)


@jit
def eq3_activity_update_jit(
    e: FloatArray, winners: IntArray, gain: float, loss: float, e_max: float
) -> None:
    """`eq3_activity_update`, column by column in the same order."""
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


# -- (5) ---------------------------------------------------------------------------------------
def eq5_association_sums(pi_out: FloatArray, w_ci: FloatArray, ci_win: IntArray) -> FloatArray:
    """s_k = x_k . w_k of eq. (5) for every AR (or RR) neuron k.

    The input x_k is column k's PI outputs (weights fixed at 1) followed by its CI outputs
    (weights w_ci[k]); with winner-only outputs (1), (4) this is u_winner + w_ci[k, ci_winner]
    (no CI term for a silent column). `pi_out` is the (q,) output of each column's PI winner.
    """
    cols = np.arange(w_ci.shape[0])
    ci_part = np.where(ci_win >= 0, w_ci[cols, np.maximum(ci_win, 0)], 0.0)
    return pi_out + ci_part


@jit_inline
def eq5_association_sum_jit(u: float, w_ci: FloatArray, c: int, ci_win: int) -> float:
    """`eq5_association_sums` of column c: its PI winner's output u plus w_ci[c, ci_win]."""
    return u + (w_ci[c, ci_win] if ci_win >= 0 else 0.0)


@overload
def eq5_association_output(s: FloatArray, alpha: float, phi: float) -> FloatArray: ...
@overload
def eq5_association_output(s: float, alpha: float, phi: float) -> float: ...
def eq5_association_output(s: FloatArray | float, alpha: float, phi: float) -> FloatArray | float:
    """Eq. (5): y = 0 for s < phi, alpha (s - phi) up to 1, 1 from phi + 1/alpha on; on arrays
    (NumPy) and floats (`eq5_association_output_jit`) alike."""
    return np.minimum(np.maximum(alpha * (s - phi), 0.0), 1.0)


eq5_association_output_jit = jit_inline(eq5_association_output)


# -- (6) and (7) -------------------------------------------------------------------------------
def eq6_actuator_activations(
    w: FloatArray, inputs: FloatArray, slope: float, y: FloatArray
) -> FloatArray:
    """Eq. (6) into y (returned): y_j = tanh(slope * sum_i w_ji x_i) over the 2q AR then RR
    outputs `inputs`; w is (r, 2q).

    The sum runs over i in index order (one rounding per product and per addition) and tanh is
    libm's (`math.tanh`): a fixed order `eq6_actuator_activations_jit` repeats bit for bit,
    where a BLAS product and `np.tanh` round in CPU-dependent ways. Zero inputs are skipped:
    adding w * 0 = +0 leaves every partial sum as it is.
    """
    s = np.zeros(w.shape[0])
    for i in np.flatnonzero(inputs):
        s += w[:, i] * inputs[i]
    y[:] = [math.tanh(slope * v) for v in s.tolist()]
    return y


@jit_inline
def eq6_actuator_activations_jit(
    w: FloatArray, inputs: FloatArray, slope: float, y: FloatArray
) -> FloatArray:
    """`eq6_actuator_activations`, in the same order."""
    r, n_in = w.shape
    for j in range(r):
        y[j] = 0.0
    for i in range(n_in):
        x = inputs[i]
        if x != 0.0:
            for j in range(r):
                y[j] += w[j, i] * x
    for j in range(r):
        y[j] = math.tanh(slope * y[j])
    return y


def eq7_read_out(y: FloatArray, directions: FloatArray, max_turn: float) -> float:
    """Eq. (7): turn = sum_j w_j y_j / sum_p y_p, with w_j the neurons' direction values.

    The paper leaves sum_p y_p = 0 undefined: no active neuron means no turn (0). The result
    is a weighted mean of directions in [-max_turn, max_turn]; the clip only guards rounding.
    Both sums run in index order, as `eq7_read_out_jit` sums them (np.sum and a dot product
    reassociate in CPU-dependent ways).
    """
    total = 0.0
    weighted = 0.0
    for d, v in zip(directions.tolist(), y.tolist(), strict=True):
        total += v
        weighted += d * v
    if not total > 0.0:
        return 0.0
    turn = weighted / total
    return min(max(turn, -max_turn), max_turn)


@jit_inline
def eq7_read_out_jit(y: FloatArray, directions: FloatArray, max_turn: float) -> float:
    """`eq7_read_out`, in the same order."""
    total = 0.0
    weighted = 0.0
    for j in range(y.size):
        total += y[j]
        weighted += directions[j] * y[j]
    if not total > 0.0:
        return 0.0
    turn = weighted / total
    return min(max(turn, -max_turn), max_turn)


# -- (8) to (10): PI learning ------------------------------------------------------------------
def eq8_pi_learning_winners(w: FloatArray, x: FloatArray) -> IntArray:
    """Eq. (8): the learning winner i = argmin_j ||x - w_j|| of each row (ties: the lowest
    index), from `squared_distances_einsum`; the compiled form is `compiled.learning_winner`."""
    win: IntArray = np.argmin(squared_distances_einsum(w, x), axis=1)
    return win


def eq9_prototype_step(w: Value, x: Value, g: Value) -> Value:
    """Eq. (9): w_j(n+1) = w_j + eta h(i, j) (x - w_j), with g = eta h(i, j) (or, for the
    map's every-iteration step, h(i, j) times its rate)."""
    return w + g * (x - w)


eq9_prototype_step_jit = jit_inline(eq9_prototype_step)


def eq10_potential_step(u: Value, g: Value, e: Value) -> Value:
    """Eq. (10): u_j(n+1) = u_j + eta h(i, j) (1 - u_j) e_j(n) / 3, with g = eta h(i, j) and e
    the degree of activity before this iteration's eq. (3) update."""
    return u + g * (1.0 - u) * e / 3.0


eq10_potential_step_jit = jit_inline(eq10_potential_step)


# -- (11) and (12): CI learning ----------------------------------------------------------------
def eq11_ci_learning_winners(d: FloatArray, m: FloatArray, plain_if_none: bool) -> IntArray:
    """Eq. (11) for rows of distances d (c, l) and acceptance radii m (c, l): the winner is the
    argmin over the neurons with d < m; a row none accepts gets -1, or with `plain_if_none`
    (ci_empty "argmin") the plain argmin."""
    masked = np.where(d < m, d, np.inf)
    win = np.argmin(masked, axis=1)
    none = np.isinf(masked[np.arange(d.shape[0]), win])
    out: IntArray = np.where(none, np.argmin(d, axis=1) if plain_if_none else -1, win)
    return out


@jit_inline
def eq11_ci_learning_winner_jit(
    d: FloatArray, i: int, m: FloatArray, c: int, plain_if_none: bool
) -> int:
    """`eq11_ci_learning_winners` of row i (radii row c of m); -2 on a NaN (NumPy decides)."""
    best = -1
    bv = np.inf
    first = 0  # the plain argmin, for plain_if_none
    for j in range(d.shape[1]):
        v = d[i, j]
        if v != v:
            return -2
        if v < d[i, first]:
            first = j
        if v < m[c, j] and v < bv:
            best, bv = j, v
    if best < 0 and plain_if_none:
        return first
    return best


def eq12_ci_prototype_step(w: Value, x: Value, eta: float) -> Value:
    """Eq. (12): w_i(n+1) = w_i + eta (x - w_i) for the CI winner i (its acceptance radius
    m_i = ||x - w_i|| is set by `repertoires.ci_learn`)."""
    return w + eta * (x - w)


eq12_ci_prototype_step_jit = jit_inline(eq12_ci_prototype_step)


# -- (13) and (14) -----------------------------------------------------------------------------
def eq13_association_step(w: Value, eta: float) -> Value:
    """Eq. (13): w_k(n+1) = w_k + eta x (1 - w_k) for the weight from the CI winner (x = 1)."""
    return w + eta * (1.0 - w)


eq13_association_step_jit = jit_inline(eq13_association_step)


def eq13_rr_budget_row(w: FloatArray, c: int, budget: float) -> None:
    """RR's heterosynaptic normalisation after eq. (13) (D48, `rr_budget`), column c in place:
    S = sum_k w_ck (left to right); if S > budget, w_ck <- w_ck * (budget / S) for every k.

    Eq. (13) only ever raises a weight towards 1, and eq. (5) then fires RR wherever
    u_winner > phi_rr - w: a saturated weight compares u against phi_rr - 1 at any distance.
    With the column's weights sharing one budget, potentiating the winner's weight depresses the
    others, and a lone repulsive hue's weight tends to `budget` (the others to 0), so RR needs
    u_winner > phi_rr - budget. The sum runs left to right in NumPy and numba alike (np.sum's
    pairwise order is not repeated by a loop), so both paths give the same bits.
    """
    total = 0.0
    for k in range(w.shape[1]):
        total += w[c, k]
    if total > budget:
        factor = budget / total
        for k in range(w.shape[1]):
            w[c, k] = w[c, k] * factor


eq13_rr_budget_row_jit = jit_inline(eq13_rr_budget_row)


def eq14_actuator_step(w: Value, eta: float, y: Value, x: Value) -> Value:
    """Eq. (14): w_ji(n+1) = w_ji + eta y_j x_i (1 - w_ji), y the teacher's activation of
    actuator neuron j, x the credited input i's output."""
    return w + eta * y * x * (1.0 - w)


eq14_actuator_step_jit = jit_inline(eq14_actuator_step)


def d49_experience(count: int, contacts: int) -> float:
    """A column's experience (D49, `consolidation_contacts`): m = min(n / N, 1) for its n
    contacts learnt from so far and N = consolidation_contacts > 0; 0 while naive, 1 once it
    has learnt from N contacts."""
    return min(count / contacts, 1.0)


d49_experience_jit = jit_inline(d49_experience)


def d49_consolidated(paper: Value, protective: Value, m: float) -> Value:
    """A protective option's value for a column of experience m (D49): v = a + m (b - a), the
    paper's value a (no gate, no depression, the paper's h) while naive (m = 0), the option's
    value b once experienced (m = 1), linear between. Elementwise for arrays (h)."""
    return paper + m * (protective - paper)


d49_consolidated_jit = jit_inline(d49_consolidated)
