"""Gymnasium environments. Importing this package registers `colornav/ColorNav-v0`:

    import gymnasium as gym
    import colornav.envs  # noqa: F401  (registers the id)
    env = gym.make("colornav/ColorNav-v0", scenario="scenarios/targets.yaml")

No `max_episode_steps` is registered: an episode's length is its stage's `iterations`, which the
environment itself truncates at (stages of one curriculum may differ).
"""

import gymnasium

from colornav.envs.colornav_env import DEFAULT_REWARD, ColorNavEnv

ENV_ID = "colornav/ColorNav-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="colornav.envs.colornav_env:ColorNavEnv")

__all__ = ["DEFAULT_REWARD", "ENV_ID", "ColorNavEnv"]
