"""The step-by-step baseline agents: `paper` (colornav's brain, learning online as in `colornav
train`), `random` and `braitenberg`. Each turns one observation (and the step's info) into a turn
in degrees; `ppo` and `ppo-tuned` are trained by Stable-Baselines3 instead
(`colornav.baselines.ppo`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from colornav.baselines.braitenberg import BraitenbergAgent
from colornav.envs.colornav_env import ColorNavEnv
from colornav.run.driver import decide
from colornav.run.training import new_brain, seed_streams

AGENTS = ("paper", "random", "braitenberg", "ppo", "ppo-tuned")
STEPPED = ("paper", "random", "braitenberg")  # driven by `run_online`; PPO drives itself
PPO_AGENTS = ("ppo", "ppo-tuned")  # the keys of colornav.baselines.ppo.PPO_SETTINGS


class Agent(Protocol):
    name: str

    def act(self, obs: NDArray[np.float32], info: Mapping[str, Any]) -> float:
        """The turn (degrees, + = left) for the observation `reset`/`step` just returned."""
        ...


class RandomAgent:
    """Uniformly random turns in [-max_turn, max_turn]: what no information at all gives."""

    name = "random"

    def __init__(self, max_turn: float, rng: np.random.Generator) -> None:
        self.max_turn = float(max_turn)
        self.rng = rng

    def act(self, obs: NDArray[np.float32], info: Mapping[str, Any]) -> float:
        return float(self.rng.uniform(-self.max_turn, self.max_turn))


class PaperAgent:
    """The paper's brain, learning online from every contact, one brain across all episodes.

    It reads the environment's exact float64 observation (`env.last_observation`, the values
    `train` gives the brain) rather than the float32 copy, and its innate signal is the last
    step's `behaviour` (0 after a reset, as at the start of every pass of `train`). Its random
    initial weights come from the same seed stream as `colornav train --seed SEED`.
    """

    name = "paper"

    def __init__(self, env: ColorNavEnv, seed: int) -> None:
        self.env = env
        self.brain = new_brain(env.scenario, seed_streams(seed)[0])

    def act(self, obs: NDArray[np.float32], info: Mapping[str, Any]) -> float:
        o = self.env.last_observation
        if o is None:
            raise RuntimeError("PaperAgent.act: the environment has not been reset")
        innate = int(info.get("behaviour", 0))
        return float(decide(self.brain, o, innate, learn=True))  # the brain half of an iteration


def make_agent(name: str, env: ColorNavEnv, seed: int) -> Agent:
    """A fresh agent of kind `name` for `env`; `seed` fixes all its randomness."""
    if name == "paper":
        return PaperAgent(env, seed)
    if name == "random":
        # Its own stream, apart from the brain's and the world's streams of the same seed.
        rng = np.random.default_rng(np.random.SeedSequence([seed, 1]))
        return RandomAgent(env.max_turn, rng)
    if name == "braitenberg":
        return BraitenbergAgent(env.scenario.classes, env.scenario.robot)
    raise ValueError(f"agent: unknown '{name}'; stepped agents: {', '.join(STEPPED)}")
