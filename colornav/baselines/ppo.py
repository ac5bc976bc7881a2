"""The `ppo` baseline: Stable-Baselines3 PPO trained through `ColorNavEnv`, an optional extra.

Install with `pip install "colornav[rl]"` (on a CPU-only machine install `torch==2.13.0` first,
which is the CPU build; plain `pip install torch` may pull a CUDA build of several GB).

What PPO sees is exactly the Gymnasium environment: the (count, 3) observation, the reward
(+1 capture, -1 collision, 0 per step by default), episodes walking the curriculum. Its action is
rescaled to [-1, 1] (`gymnasium.wrappers.RescaleAction`, as SB3 recommends for Gaussian
policies): -1 is a full right turn of `max_turn` degrees, +1 a full left turn. The learning curve
counts the contacts of PPO's own training experience (its stochastic policy, as it learns), step
by step through a callback, and training stops after exactly `steps` environment steps.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from colornav.baselines.curves import CurveRecorder
from colornav.envs.colornav_env import ColorNavEnv
from colornav.scenario import Scenario

INSTALL_HINT = (
    "--agent ppo needs the optional 'rl' extra (Stable-Baselines3 and torch): "
    'pip install torch==2.13.0 && pip install "colornav[rl]"'
)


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
) -> list[dict[str, Any]]:
    """Train PPO from scratch for `steps` steps; return its learning curve (CurveRecorder rows).

    `ppo_kwargs` go to `stable_baselines3.PPO` (e.g. {"n_steps": 1024, "ent_coef": 0.01}); the
    defaults are SB3's. `seed` seeds PPO (torch, its action sampling) and the environment.
    """
    sb3 = require_sb3()
    from gymnasium.wrappers import RescaleAction
    from stable_baselines3.common.callbacks import BaseCallback

    recorder = CurveRecorder("ppo", seed, window)

    class _Record(BaseCallback):
        """Count every environment step; stop training after exactly `steps`."""

        def _on_step(self) -> bool:
            info = self.locals["infos"][0]
            recorder.add(info, float(self.locals["rewards"][0]), bool(self.locals["dones"][0]))
            return recorder.steps < steps

    one = np.ones(1, dtype=np.float32)
    env = RescaleAction(ColorNavEnv(scenario, stage=stage, reward=reward), -one, one)
    kwargs: dict[str, Any] = {"verbose": 0, "device": "cpu", **dict(ppo_kwargs or {})}
    model = sb3.PPO("MlpPolicy", env, seed=seed, **kwargs)
    model.learn(total_timesteps=steps, callback=_Record())
    recorder.flush()
    env.close()
    return recorder.rows
