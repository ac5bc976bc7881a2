"""Innate repertoire: the contact reflexes and the direction they teach the actuator network.

Section III-D: on a contact the innate repertoire 'generates one of the innate behaviors
(attraction or repulsion)' and 'coherently activates neurons' of the actuator network. The
paper does not say which turn that is; here attraction turns towards the contact sensor's
direction and repulsion turns fully away from it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def clearance_side(distance: FloatArray) -> float:
    """+1 (left) if the left half of the sensors sees at least as much free space, else -1.

    Used only to break the tie of a head-on contact, where 'away' has no side.
    """
    n = distance.size
    right = float(distance[: n // 2].mean()) if n > 1 else 0.0
    left = float(distance[(n + 1) // 2 :].mean()) if n > 1 else 0.0
    return 1.0 if left >= right else -1.0


def attraction_turn(contact_angle: float, magnitude: float) -> float:
    """Attractive reflex: turn towards the contact direction, at most `magnitude` degrees."""
    return min(max(contact_angle, -magnitude), magnitude)


def repulsion_direction(
    contact_angle: float,
    distance: FloatArray,
    held_dir: float,
    since_last: int,
    hold: int,
) -> float:
    """Sign (+1 left, -1 right) of the repulsive reflex.

    Away from the contact side; a head-on contact turns towards the clearer side. Hysteresis
    (finding 3 of shared/model-findings.md): while the previous repulsive contact is at most
    `hold` iterations old, the direction chosen at the start of the contact run is kept, so a
    robot in a corner does not flip between the two walls.
    """
    if held_dir != 0.0 and since_last <= hold:
        return held_dir
    if contact_angle > 0.0:
        return -1.0
    if contact_angle < 0.0:
        return 1.0
    return clearance_side(distance)


def teaching_targets(
    behaviour: int,
    column_angles: FloatArray,
    contact_angle: float,
    reflex_turn: float,
    magnitude: float,
    attract_target: str,
    repel_target: str,
) -> FloatArray:
    """Target direction (degrees) the innate repertoire teaches for each credited column.

    `column_angles` are the credited columns' directions, `reflex_turn` the turn executed now.
    Attraction: `contact` = the reflex turn for every column; `column` = towards each column's
    own direction (clipped to the turn range). Repulsion: `reflex` = the executed reflex turn;
    `away_from_contact` = fully away from the contact side; `away_from_column` = fully away
    from each column's own side. A column (or contact) straight ahead takes the reflex side.
    """
    n = column_angles.size
    if behaviour > 0:
        if attract_target == "contact":
            return np.full(n, reflex_turn)
        return np.clip(column_angles, -magnitude, magnitude)
    fallback = np.sign(reflex_turn) * magnitude
    if repel_target == "reflex":
        return np.full(n, reflex_turn)
    if repel_target == "away_from_contact":
        side = -np.sign(contact_angle) * magnitude if contact_angle != 0.0 else fallback
        return np.full(n, side)
    away = -np.sign(column_angles) * magnitude
    return np.where(column_angles == 0.0, fallback, away)
