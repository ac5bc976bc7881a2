"""A hand-wired reactive controller in the manner of Braitenberg's vehicles: an upper reference
for what reactivity alone can do when the hue meanings are known in advance.

It is given what the paper's brain has to learn: the meaning of every hue, from the scenario's
`classes` (each seen hue is read as the behaviour of the class whose hue is nearest on the hue
circle). Nothing is tied to a particular colour or geometry. Its wiring, per iteration:

- Repulsive rays inhibit turning towards themselves (vehicle 3b, "explorer"): a ray at angle
  theta seeing a repulsive object at proximity p = 1 - distance pushes the heading away by
  `-avoid * p**e * sin(theta)` (e = `exponent`), averaged over the rays, plus a small left bias
  `front_bias * p**e` so that a wall straight ahead (where the sine terms cancel) still turns
  the robot.
- Attractive rays excite turning towards themselves (vehicle 2b, "aggressor"): the robot steers
  at the nearest attractive ray's angle, with gain `seek`.
- Contact with a repulsive object (the contact sensor of the last step) overrides both: turn
  by the full `max_turn` away from the touched side until free.

The turn is clipped to +-max_turn. The gains are dimensionless (fractions of max_turn, in the
robot's own sensor units), so the same controller fits any robot and any arena.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.scenario import ClassSpec, RobotSpec
from colornav.world.sensors import sensor_offsets


@dataclass(frozen=True)
class BraitenbergGains:
    avoid: float = 12.0  # repulsive push, in max_turn per unit of mean p**e * sin(theta)
    front_bias: float = 0.5  # left bias per unit of mean p**e (breaks the head-on symmetry)
    seek: float = 1.0  # turn = seek * angle of the nearest attractive ray (degrees)
    exponent: float = 1.5  # proximity exponent: near objects count much more than far ones


def hue_codes(
    hue: NDArray[np.floating[Any]], classes: Mapping[str, ClassSpec]
) -> NDArray[np.int64]:
    """Behaviour code (+1 / -1) of the class with the nearest hue (on the circle); 0 = nothing."""
    class_hues = np.array([c.hue for c in classes.values()], dtype=np.float64)
    class_codes = np.array([c.code for c in classes.values()], dtype=np.int64)
    h = np.asarray(hue, dtype=np.float64)
    d = np.abs(h[:, None] - class_hues[None, :])
    d = np.minimum(d, 1.0 - d)  # hue is circular: 0.98 is next to 0.02
    codes = class_codes[np.argmin(d, axis=1)]
    return np.where(h >= 0.0, codes, 0)


class BraitenbergAgent:
    """Reactive: the turn depends on the current observation and last contact only."""

    name = "braitenberg"

    def __init__(
        self,
        classes: Mapping[str, ClassSpec],
        robot: RobotSpec,
        gains: BraitenbergGains | None = None,
    ) -> None:
        self.classes = dict(classes)
        self.max_turn = float(robot.max_turn)
        self.gains = gains or BraitenbergGains()
        self.theta = sensor_offsets(robot.sensors.count, robot.sensors.fov)  # rad, 0 = rightmost
        self._sin = np.sin(self.theta)
        self._deg = np.degrees(self.theta)

    def turn(
        self,
        distance: NDArray[np.floating[Any]],
        hue: NDArray[np.floating[Any]],
        contact_sensor: int,
        behaviour: int,
    ) -> float:
        """Turn in degrees (+ = left) for one observation and the last step's contact."""
        g, mt = self.gains, self.max_turn
        if behaviour < 0 and contact_sensor >= 0:
            # Touching an obstacle: full turn away from the touched side (left if dead ahead).
            return -mt if self.theta[contact_sensor] > 0.0 else mt
        codes = hue_codes(hue, self.classes)
        p = (1.0 - np.asarray(distance, dtype=np.float64)) ** g.exponent
        rep = np.where(codes < 0, p, 0.0)
        turn = mt * (
            -g.avoid * float(np.mean(rep * self._sin)) + g.front_bias * float(np.mean(rep))
        )
        att = np.flatnonzero(codes > 0)
        if att.size:
            nearest = att[np.argmin(np.asarray(distance)[att])]
            turn += g.seek * float(self._deg[nearest])
        return float(min(max(turn, -mt), mt)) if math.isfinite(turn) else 0.0

    def act(self, obs: NDArray[np.float32], info: Mapping[str, Any]) -> float:
        return self.turn(
            obs[:, 0], obs[:, 1], int(info.get("contact_sensor", -1)), int(info.get("behaviour", 0))
        )
