"""A colornav brain as a Gymnasium agent: `load_agent("RUN/checkpoint.npz")`.

    import gymnasium as gym
    from colornav import load_agent
    agent = load_agent("results/my-run/checkpoint.npz", learn=False)
    env = gym.make("colornav/ColorNav-v0", scenario=agent.scenario, stage="wide-ring")
    obs, info = env.reset()
    while True:
        obs, reward, terminated, truncated, info = env.step([agent.act(obs, info)])
        if terminated or truncated:
            break

`act` is the brain half of one iteration of `colornav train` (colornav.run.driver.decide): the
innate signal is the last step's `info["behaviour"]`, and the sensors are the step's exact
float64 values, `info["observation"]` (the float32 `obs` rounds them; it is used only when the
info lacks them). Handed back as a Python float (not rounded to the action space's float32),
the turn is exactly the one `eval` gives the world, so a rollout of a stage counts what `colornav
eval` counts for it, up to the step where the episode terminates (tests/envs/test_agent.py).
"""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.brain import Brain
from colornav.run import rundir
from colornav.run.checkpoint import read_checkpoint
from colornav.run.driver import decide
from colornav.scenario import Scenario, load_scenario
from colornav.world.arena import Observation


class BrainAgent:
    """A colornav Brain turning from ColorNavEnv observations; learns only with `learn`."""

    name = "trained"

    def __init__(
        self, brain: Brain, scenario: Scenario, learn: bool = False, source: str = ""
    ) -> None:
        self.brain = brain
        self.scenario = scenario  # the scenario to run it in: the run's own unless given
        self.learn = learn
        self.source = source  # the checkpoint file it came from

    def act(self, obs: NDArray[np.float32], info: Mapping[str, Any]) -> float:
        """The turn (degrees, + = left) for the observation `reset`/`step` just returned."""
        exact = info.get("observation")
        # Without the env's exact values (a wrapper dropped them): the float32 copy.
        a = np.asarray(obs if exact is None else exact, dtype=np.float64)
        o = Observation(a[:, 0].copy(), a[:, 1].copy(), a[:, 2].copy())
        innate = int(info.get("behaviour", 0))
        return float(decide(self.brain, o, innate, learn=self.learn))


def load_agent(
    path: str | os.PathLike[str],
    learn: bool = False,
    scenario: Scenario | str | os.PathLike[str] | None = None,
) -> BrainAgent:
    """The brain of a checkpoint (a finished run's `checkpoint.npz`, a periodic one, or a run
    folder) as an agent for `colornav/ColorNav-v0`.

    `scenario` (a file or a Scenario) is the one to run it in; default the scenario inside the
    checkpoint (the run's own, as it ran). The agent's `scenario` attribute is that scenario, to
    give to `gym.make`. A bare brain file needs `scenario`. Raises CheckpointError (one line) for
    a file that is not a colornav checkpoint or does not fit the scenario's robot, RunDirError
    for an unfinished run folder.
    """
    file = Path(path)
    if file.is_dir():
        file = rundir.require_complete(file) / rundir.FINAL_CHECKPOINT
    target = load_scenario(scenario) if isinstance(scenario, str | os.PathLike) else scenario
    ck = read_checkpoint(file, target)
    run_in = target if target is not None else ck.scenario
    assert run_in is not None  # read_checkpoint refuses a bare brain without a scenario
    return BrainAgent(copy.deepcopy(ck.brain), run_in, learn, str(file))
