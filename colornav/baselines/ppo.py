"""The `ppo` baseline: Stable-Baselines3 PPO trained through `ColorNavEnv`, an optional extra.

Install with `pip install "colornav[rl]"` (on a CPU-only machine install `torch==2.13.0` first,
which is the CPU build; plain `pip install torch` may pull a CUDA build of several GB).

What PPO sees is exactly the Gymnasium environment: the (count, 3) observation, the reward
(+1 capture, -1 collision, 0 per step by default), episodes walking the curriculum. Its action is
rescaled to [-1, 1] (`gymnasium.wrappers.RescaleAction`, as SB3 recommends for Gaussian
policies): -1 is a full right turn of `max_turn` degrees, +1 a full left turn. The learning curve
counts the contacts of PPO's own training experience (its stochastic policy, as it learns), step
by step through a callback, and training stops after exactly `steps` environment steps.

Two settings, two agents (`PPO_SETTINGS`), so that the comparison is fair to PPO as well:

- `ppo`: SB3's default hyper-parameters, raw observations;
- `ppo-tuned`: one setting from rl-baselines3-zoo practice for small continuous-control tasks,
  fixed before any result of it was seen (docs/baselines.md says why each value): rollouts of
  1024 steps (updates twice as often as the default 2048), minibatches of 64, 10 epochs,
  gamma 0.995, GAE lambda 0.95, entropy bonus 0.01, learning rate 3e-4, and observations
  normalised by running mean and variance (`VecNormalize`, rewards left as they are).

`ppo_kwargs` (`colornav baseline --ppo KEY=VALUE`) go to `stable_baselines3.PPO` over either
setting.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np

from colornav.baselines.curves import CurveRecorder
from colornav.envs.colornav_env import ColorNavEnv
from colornav.scenario import Scenario

INSTALL_HINT = (
    "--agent ppo needs the optional 'rl' extra (Stable-Baselines3 and torch): "
    'pip install torch==2.13.0 && pip install "colornav[rl]"'
)


class PpoSetting(NamedTuple):
    """One PPO agent: its arguments to `stable_baselines3.PPO` and whether observations are
    normalised (`VecNormalize(norm_obs=True, norm_reward=False)`)."""

    kwargs: Mapping[str, Any]
    normalize: bool


PPO_SETTINGS: Mapping[str, PpoSetting] = MappingProxyType(
    {
        "ppo": PpoSetting(MappingProxyType({}), normalize=False),  # SB3's defaults
        "ppo-tuned": PpoSetting(
            MappingProxyType(
                {
                    "n_steps": 1024,
                    "batch_size": 64,
                    "n_epochs": 10,
                    "gamma": 0.995,
                    "gae_lambda": 0.95,
                    "ent_coef": 0.01,
                    "learning_rate": 3e-4,
                }
            ),
            normalize=True,
        ),
    }
)


def ppo_setting(agent: str) -> dict[str, Any]:
    """The setting of PPO agent `agent` as plain data (meta.json records it)."""
    s = PPO_SETTINGS[agent]
    return {"kwargs": dict(s.kwargs), "normalize_observations": s.normalize}


class MissingExtra(Exception):
    """Stable-Baselines3 (or torch) is not installed; the message is the install hint."""


def require_sb3() -> Any:
    """The `stable_baselines3` module, or MissingExtra with the install hint."""
    try:
        import stable_baselines3
    except ImportError:
        raise MissingExtra(INSTALL_HINT) from None
    return stable_baselines3


def check_ppo_kwargs(ppo_kwargs: Mapping[str, Any]) -> None:
    """ValueError naming a key that `stable_baselines3.PPO` does not take (before any run)."""
    import inspect

    sb3 = require_sb3()
    params = inspect.signature(sb3.PPO.__init__).parameters
    reserved = {"self", "policy", "env", "seed"}
    for key in ppo_kwargs:
        if key in reserved or key not in params:
            valid = ", ".join(p for p in params if p not in reserved)
            raise ValueError(f"--ppo {key}: not a PPO argument; PPO takes: {valid}")


def run_ppo(
    scenario: Scenario,
    seed: int,
    steps: int,
    window: int,
    *,
    stage: str | None = None,
    reward: Mapping[str, float] | None = None,
    ppo_kwargs: Mapping[str, Any] | None = None,
    agent: str = "ppo",
) -> list[dict[str, Any]]:
    """Train PPO agent `agent` (a key of PPO_SETTINGS) from scratch for `steps` steps; return
    its learning curve (CurveRecorder rows).

    `ppo_kwargs` go to `stable_baselines3.PPO` over the agent's setting (e.g. {"n_steps": 1024,
    "ent_coef": 0.01}). `seed` seeds PPO (torch, its action sampling) and the environment.
    """
    if agent not in PPO_SETTINGS:
        raise ValueError(
            f"agent: unknown PPO agent '{agent}'; choose from {', '.join(PPO_SETTINGS)}"
        )
    setting = PPO_SETTINGS[agent]
    sb3 = require_sb3()
    from gymnasium.wrappers import RescaleAction
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize

    recorder = CurveRecorder(agent, seed, window)

    class _Record(BaseCallback):
        """Count every environment step; stop training after exactly `steps`."""

        def _on_step(self) -> bool:
            info = self.locals["infos"][0]
            # The environment's own reward (VecNormalize here scales observations only).
            recorder.add(info, float(self.locals["rewards"][0]), bool(self.locals["dones"][0]))
            return recorder.steps < steps

    one = np.ones(1, dtype=np.float32)
    env = RescaleAction(ColorNavEnv(scenario, stage=stage, reward=reward), -one, one)
    learner_env: Any = env
    if setting.normalize:
        # SB3 would wrap the env in a DummyVecEnv itself; VecNormalize needs it done here.
        vec: VecEnv = DummyVecEnv([lambda: env])
        learner_env = VecNormalize(vec, norm_obs=True, norm_reward=False)
    kwargs: dict[str, Any] = {
        "verbose": 0,
        "device": "cpu",
        **dict(setting.kwargs),
        **dict(ppo_kwargs or {}),
    }
    model = sb3.PPO("MlpPolicy", learner_env, seed=seed, **kwargs)
    model.learn(total_timesteps=steps, callback=_Record())
    recorder.flush()
    env.close()
    return recorder.rows
