"""Fixed geometry of the network: which sensors each column sees, and the actuator directions.

The paper's Fig. 3 wires each neuron to sensors drawn from an unspecified 'probability
distribution'; the winner competition of eq. (2) only compares like with like when every neuron
of a column sees the same input vector, so a column is a window of `window` neighbouring sensors.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

IntArray = NDArray[np.int64]
FloatArray = NDArray[np.float64]


def sensor_angles_deg(n_sensors: int, fov: float) -> FloatArray:
    """Relative angle of each sensor (degrees): index 0 rightmost (-fov/2), last leftmost."""
    if n_sensors == 1:
        return np.zeros(1)
    return -fov / 2.0 + np.arange(n_sensors, dtype=np.float64) * (fov / (n_sensors - 1))


def column_centres(n_sensors: int, columns: int) -> IntArray:
    """Centre sensor of each column, evenly spread from the rightmost to the leftmost sensor."""
    if columns == 1:
        return np.array([(n_sensors - 1) // 2], dtype=np.int64)
    centres: IntArray = np.rint(np.arange(columns) * ((n_sensors - 1) / (columns - 1)))
    return centres.astype(np.int64)


def column_windows(n_sensors: int, columns: int, window: int) -> IntArray:
    """(columns, window) sensor indices of each column: `window` neighbours around its centre.

    Windows at the ends are shifted inwards rather than clipped, so every window holds `window`
    distinct sensors.
    """
    if window > n_sensors:
        raise ValueError(f"brain.window = {window} exceeds the {n_sensors} sensors")
    centres = column_centres(n_sensors, columns)
    start = np.clip(centres - (window - 1) // 2, 0, n_sensors - window)
    return (start[:, None] + np.arange(window)[None, :]).astype(np.int64)


def sensor_to_column(n_sensors: int, columns: int) -> IntArray:
    """(n_sensors,) column whose centre is nearest each sensor (ties: the right-hand column)."""
    centres = column_centres(n_sensors, columns)
    gaps = np.abs(np.arange(n_sensors)[:, None] - centres[None, :])
    nearest: IntArray = np.argmin(gaps, axis=1)
    return nearest.astype(np.int64)


def actuator_directions(actuators: int, max_turn: float, kind: str) -> FloatArray:
    """Direction value w_j (degrees) of each first-layer actuator neuron (eq. 7).

    `paper` is the literal w_j = 15(2j - r)/r, j = 1..r, scaled to max_turn: it runs from
    max_turn(2 - r)/r to +max_turn, biased to the left. `even` spreads r values symmetrically
    over [-max_turn, max_turn] (r = 1 gives 0).
    """
    r = actuators
    if kind == "paper":
        j = np.arange(1, r + 1)
        return max_turn * (2.0 * j - r) / r
    if kind == "even":
        if r == 1:
            return np.zeros(1)
        return np.linspace(-max_turn, max_turn, r)
    raise ValueError(f"unknown actuator direction set {kind!r}")


def neighbourhood(neurons: int, width: float = 1.0) -> FloatArray:
    """(l, l) neighbourhood h(i, j) = exp(-(i - j)^2 / (width l)) of eqs. (9)-(10): width 1 is
    the paper's h; a width below 1 is the contact lessons' narrower h_c (D47, `contact_width`).

    Eq. (9) at contacts with the paper's h moves every prototype of the column towards the
    contact pattern (h = 0.47 three neurons away with l = 12), and only contacts move the map,
    so the map collapses onto contact patterns and u stops carrying distance. With a narrow
    h_c only the winner and its close neighbours learn; far prototypes keep covering far views.
    (width * l is exact for width 1, so h_c at width 1 is h bit for bit.)
    """
    idx = np.arange(neurons, dtype=np.float64)
    return np.exp(-((idx[:, None] - idx[None, :]) ** 2) / (width * neurons))
