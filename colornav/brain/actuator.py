"""Actuator network: the teacher signal, learning (14) and its synaptic scaling (NumPy).

The activations (6) and the read-out (7) are in `colornav.brain.equations`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from colornav.brain import equations as eq

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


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
    w[:, inputs] = eq.eq14_actuator_step(wi, eta, y.T, x[None, :])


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
