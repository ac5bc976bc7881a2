"""The env's spaces (issue 17): a one-line observation_space repr and normalised actions."""

from __future__ import annotations

import numpy as np
from gymnasium.utils.env_checker import check_env

from colornav.envs import ColorNavEnv
from tests.helpers import ROOT

TINY = ROOT / "scenarios" / "tiny.yaml"


def test_observation_space_repr_is_one_line() -> None:
    env = ColorNavEnv(TINY)
    text = repr(env.observation_space)
    assert text == "Box(distance/hue/contact in [0/-1/0]..[1/1/1], (67, 3), float32)"
    assert env.observation_space.contains(env.reset(seed=0)[0])


def test_normalized_actions_are_turns_in_units_of_max_turn() -> None:
    plain, unit = ColorNavEnv(TINY), ColorNavEnv(TINY, normalized_actions=True)
    assert (unit.action_space.low[0], unit.action_space.high[0]) == (-1.0, 1.0)
    plain.reset(seed=0)
    unit.reset(seed=0)
    for a in (0.5, -1.0, 1.0, 3.0):  # 3.0 is clipped to max_turn, like 45 degrees
        p = plain.step(np.array([a * plain.max_turn]))
        u = unit.step(np.array([a], dtype=np.float32))
        assert np.array_equal(p[0], u[0]) and p[1:4] == u[1:4]
        assert np.array_equal(plain.world.pose, unit.world.pose)  # type: ignore[union-attr]
    check_env(ColorNavEnv(TINY, normalized_actions=True), skip_render_check=True)
