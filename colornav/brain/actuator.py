"""Actuator network: first-layer activations (6), read-out (7), learning (14), teacher signal."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def actuator_activations(w: FloatArray, inputs: FloatArray, slope: float) -> FloatArray:
    """Eq. (6): y_j = tanh(slope * sum_i w_ji x_i) over the 2q AR then RR outputs; w is (r, 2q).

    The sum runs over i in index order (one rounding per product and per addition) and tanh is
    libm's (`math.tanh`): a fixed order the compiled step (`colornav.brain.compiled_quiet`)
    repeats bit for bit, where a BLAS product and `np.tanh` round in CPU-dependent ways. Zero
    inputs are skipped: adding w * 0 = +0 leaves every partial sum as it is.
    """
    s = np.zeros(w.shape[0])
    for i in np.flatnonzero(inputs):
        s += w[:, i] * inputs[i]
    return np.array([math.tanh(slope * v) for v in s.tolist()])


def read_out(y: FloatArray, directions: FloatArray, max_turn: float) -> float:
    """Eq. (7): turn = sum_j w_j y_j / sum_p y_p, with w_j the neurons' direction values.

    The paper leaves sum_p y_p = 0 undefined: no active neuron means no turn (0). The result
    is a weighted mean of directions in [-max_turn, max_turn]; the clip only guards rounding.
    """
    # Both sums in index order, as the compiled step sums them (np.sum and a dot product
    # reassociate in CPU-dependent ways).
    total = 0.0
    weighted = 0.0
    for d, v in zip(directions.tolist(), y.tolist(), strict=True):
        total += v
        weighted += d * v
    if not total > 0.0:
        return 0.0
    turn = weighted / total
    return min(max(turn, -max_turn), max_turn)


def teacher(directions: FloatArray, targets: FloatArray, kind: str, width: float) -> FloatArray:
    """(c, r) actuator activations the innate repertoire imposes for each target direction.

    `onehot`: 1 at the direction neuron nearest each target (ties: the lower index), 0 elsewhere.
    `bump`: exp(-(w_j - target)^2 / (2 width^2)), a Gaussian over the direction values.
    """
    gaps = directions[None, :] - targets[:, None]
    if kind == "onehot":
        y = np.zeros_like(gaps)
        y[np.arange(targets.size), np.argmin(np.abs(gaps), axis=1)] = 1.0
        return y
    if kind == "bump":
        return np.exp(-(gaps * gaps) / (2.0 * width * width))
    raise ValueError(f"unknown teacher kind {kind!r}")


def actuator_learn(
    w: FloatArray, inputs: IntArray, x: FloatArray, y: FloatArray, eta: float
) -> None:
    """Eq. (14) in place: w_ji += eta y_j x_i (1 - w_ji) for each credited input i.

    `inputs` (c,) distinct input indices into the 2q AR/RR inputs, `x` (c,) their outputs, `y`
    (c, r) the teacher activation for each credited input.
    """
    if inputs.size == 0:
        return
    wi = w[:, inputs]
    w[:, inputs] = wi + eta * y.T * x[None, :] * (1.0 - wi)


def scale_to_budget(w: FloatArray, q: int, budget: float) -> None:
    """Synaptic scaling after eq. (14), in place (D29): per actuator neuron j, the weights from
    the AR inputs (0..q-1) and those from the RR inputs (q..2q-1) are each scaled by one factor
    so that they sum to at most `budget`; a sum already within it is left unchanged.

    Eq. (14) only ever raises weights, so every column taught a direction adds to the same
    neuron's input; the scaling keeps the relative weights (what each column was taught) and
    bounds the total, so eq. (6) stays graded when many columns are active.
    """
    for lo, hi in ((0, q), (q, 2 * q)):
        block = w[:, lo:hi]
        total = block.sum(axis=1)
        over = total > budget
        if over.any():
            block[over] *= (budget / total[over])[:, None]
