"""`ColorNavEnv`: a colornav scenario as a Gymnasium environment (registered as
`colornav/ColorNav-v0`), so standard RL learners train on exactly the worlds the paper's brain
learns in. The simulation is `colornav.world.World`, unchanged; this module only translates
between its arrays and Gymnasium's spaces, rewards and episode ends.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from colornav.brain import Brain
from colornav.conventions import NO_HUE
from colornav.run.driver import Driver
from colornav.scenario import Scenario, StageSpec, load_scenario
from colornav.world.arena import Observation, StepResult, World

DEFAULT_REWARD: dict[str, float] = {"capture": 1.0, "collision": -1.0, "step": 0.0}
DRIVE_CHUNK = 4096  # iterations per Driver.run in `drive`


def reward_weights(reward: Mapping[str, float] | None) -> dict[str, float]:
    """DEFAULT_REWARD updated by `reward`; ValueError naming an unknown key or a bad value."""
    out = dict(DEFAULT_REWARD)
    for key, value in (reward or {}).items():
        if key not in DEFAULT_REWARD:
            raise ValueError(
                f"reward: unknown key '{key}'; valid keys: {', '.join(DEFAULT_REWARD)}"
            )
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"reward.{key}: expected a number, got {value!r}") from None
        if not math.isfinite(v):
            raise ValueError(f"reward.{key}: must be finite, got {value!r}")
        out[key] = v
    return out


class SensorBox(spaces.Box[np.float32]):
    """The observation space: a Box whose repr is one line (columns' bounds and the shape)
    instead of its 67 x 3 bound arrays."""

    def __repr__(self) -> str:
        lo = "/".join(f"{v:g}" for v in self.low[0])
        hi = "/".join(f"{v:g}" for v in self.high[0])
        return f"Box(distance/hue/contact in [{lo}]..[{hi}], {self.shape}, {self.dtype})"


class ColorNavEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
    """
    ## Description

    The disc robot of a colornav scenario in one stage of its curriculum: it moves forward at
    the robot's constant `speed` every step, and the agent chooses how much it turns first. Objects
    belong to classes with a hue and a behaviour: touching a repulsive object stops the robot (a
    collision, counted once per contact episode), touching an attractive one captures it (the
    object disappears for the rest of the episode). The dynamics are `colornav.world.World`'s,
    exactly as in `colornav train`.

    ## Action Space

    A `Box(-max_turn, max_turn, (1,), float32)`: the heading change in degrees before the move,
    positive = counter-clockwise = left. `max_turn` is the scenario's `robot.max_turn` (15 in the
    shipped scenarios). Values outside the box are clipped, as the world clips turns. With
    `normalized_actions=True` it is `Box(-1, 1, (1,), float32)`, the turn in units of
    `max_turn` (what most RL learners expect; a colornav brain's turns are degrees: leave it off
    for `load_agent` and the `paper` baseline).

    ## Observation Space

    A `Box` of shape `(count, 3)`, float32, one row per sensor (`robot.sensors.count`, 67 in the
    shipped scenarios). Row `i` looks at `-fov/2 + i * fov/(count-1)` degrees from the heading:
    row 0 is the rightmost ray, row `count-1` the leftmost.

    | Col | Observation | Min | Max | Meaning                                                  |
    |-----|-------------|-----|-----|----------------------------------------------------------|
    | 0   | distance    | 0   | 1   | (hit - radius) / range from the robot's rim; 1 = nothing |
    | 1   | hue         | -1  | 1   | hue in [0, 1] of the object seen; -1 = nothing seen      |
    | 2   | contact     | 0   | 1   | 1 at the sensor nearest the last step's contact point    |

    **Note:** the hue column's low bound is -1, not 0: it carries colornav's `NO_HUE` (-1) where a
    ray sees nothing (distance is then 1). Mapping "nothing" to 0 instead would make it the same
    value as a real hue 0 (red) at the edge of range; -1 keeps the observation lossless and
    identical to what the paper's brain is given. Every real hue is in [0, 1].

    ## Rewards

    Per step: `reward["capture"]` (default +1) if an attractive object was captured,
    plus `reward["collision"]` (default -1) if a contact episode with a repulsive object began,
    plus `reward["step"]` (default 0) every step. The scenario file has no reward block; pass
    `reward={...}` to the constructor (or to `gymnasium.make`) to change the weights.

    ## Starting State

    The stage as written in the scenario: its start pose (x, y, heading), every object present,
    no contact (unless the start pose already touches something, which the observation shows).
    The world has no randomness: the same sequence of actions always gives the same rollout.

    ## Episode End

    1. Termination: every attractive object of the stage has been captured. A stage without
       attractive objects never terminates.
    2. Truncation: the stage's `iterations` steps have been taken (and it did not terminate).

    ## Stages

    With `stage=NAME` every episode plays that stage. With `stage=None` (default) episodes walk
    through the curriculum as `colornav train` does: each stage `repeat` times, in order, then
    from the start again. `reset(seed=...)` with a seed starts that walk over at the first
    stage (so the same seed gives the same episodes); `reset(options={"stage": NAME})` plays
    NAME for that one episode without moving the walk on. `self.np_random` is seeded as
    Gymnasium prescribes; the dynamics draw nothing from it.

    ## Info

    Both `reset` and `step` return the same keys: `stage`, `episode_index` (0-based count of resets
    since the last seed), `iteration` (steps taken in the episode), `targets_left`, the
    `StepResult` fields of the step (`contact_obj`, `contact_sensor`, `behaviour` (+1 attractive,
    -1 repulsive, 0 none), `collision`, `captured`, `moved`), the contact's `object` id and
    `class` name (None without contact), and `observation`: the exact float64 values, shape
    `(count, 3)` as the observation's, that the returned float32 observation rounds: what a
    colornav brain is given (`colornav.load_agent`). After `reset` they describe "no step yet".

    ## Driving a brain

    `drive(brain, steps)` runs up to `steps` steps of the episode with a colornav `Brain` turning
    (innate signal: the last step's `behaviour`), exactly as stepping it through `step` would, but
    through `colornav.run.driver`: quiet iterations in compiled spans. It returns
    `(StepResult, reward, terminated, truncated)` per step and stops at the episode's end.

    ## Arguments

    ```python
    >>> import gymnasium as gym
    >>> import colornav.envs
    >>> env = gym.make("colornav/ColorNav-v0", scenario="scenarios/tiny.yaml")
    >>> obs, info = env.reset(seed=0)
    >>> obs.shape
    (67, 3)

    ```

    | Parameter     | Type                | Default  | Description                                 |
    |---------------|---------------------|----------|---------------------------------------------|
    | `scenario`    | path or `Scenario`  | required | the scenario file, or a loaded scenario     |
    | `stage`       | str or None         | None     | play only this stage (see Stages)           |
    | `render_mode` | "rgb_array" or None | None     | `render()` returns an (H, W, 3) uint8 image |
    | `reward`      | dict or None        | None     | `capture`, `collision`, `step` (Rewards)    |
    | `normalized_actions` | bool | False | actions in [-1, 1] x max_turn (Action Space) |

    ## Version History

    * v0: initial version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        scenario: Scenario | str | os.PathLike[str],
        stage: str | None = None,
        render_mode: str | None = None,
        reward: Mapping[str, float] | None = None,
        normalized_actions: bool = False,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode: {render_mode!r} is not supported; "
                f"use one of {self.metadata['render_modes']} or None"
            )
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        sc = self.scenario
        self.render_mode = render_mode
        self.reward_weights = reward_weights(reward)
        self.fixed_stage = stage
        if stage is not None:
            self._schedule = [self._stage_index(stage)]
        else:
            self._schedule = [i for i, st in enumerate(sc.curriculum) for _ in range(st.repeat)]
        self.max_turn = float(sc.robot.max_turn)
        n = int(sc.robot.sensors.count)
        low = np.tile(np.array([0.0, NO_HUE, 0.0], dtype=np.float32), (n, 1))
        self.observation_space = SensorBox(low=low, high=np.ones((n, 3), np.float32))
        self.normalized_actions = bool(normalized_actions)
        bound = 1.0 if self.normalized_actions else self.max_turn
        self.action_space = spaces.Box(low=-bound, high=bound, shape=(1,), dtype=np.float32)
        self._worlds: dict[int, World] = {}
        self._drivers: dict[int, Driver] = {}  # `drive`'s, one per stage's world
        self._behaviour = 0  # the last step's behaviour: the paper agent's next innate signal
        self._walk = 0  # position in the stage walk of the next reset
        self.episode = -1
        self.stage_index = -1
        self.world: World | None = None
        self.iteration = 0
        self._done = True
        self._targets: NDArray[np.int64] = np.zeros(0, dtype=np.int64)
        self.last_observation: Observation | None = None
        """The float64 `World.sense()` behind the last observation returned (exact values)."""
        self._exact: NDArray[np.float64] = np.zeros((n, 3))  # the same, stacked: info's

    # -- Gymnasium API -------------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self._walk, self.episode = 0, -1
        chosen = (options or {}).get("stage")
        if chosen is not None:
            index = self._stage_index(str(chosen))
        else:
            index = self._schedule[self._walk % len(self._schedule)]
            self._walk += 1
        self.episode += 1
        self.stage_index = index
        world = self._worlds.get(index)
        if world is None:
            world = World(self.current_stage, self.scenario.classes, self.scenario.robot)
            self._worlds[index] = world
        world.reset()
        self.world = world
        self._targets = np.flatnonzero(world.objects.behaviours > 0)
        self.iteration = 0
        self._behaviour = 0
        self._done = False
        return self._observe(), self._info(None)

    def step(
        self, action: NDArray[np.floating[Any]]
    ) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """One iteration. `action` is the action space's float32, or float64 (used as it is:
        the `paper` baseline hands over the brain's exact turn, as `train` does)."""
        if self.world is None or self._done:
            raise RuntimeError(
                "ColorNavEnv.step: the episode is over (or never began); call reset()"
            )
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.size != 1 or not math.isfinite(float(a[0])):
            raise ValueError(f"action: expected one finite turn in degrees, got {action!r}")
        turn = float(a[0]) * self.max_turn if self.normalized_actions else float(a[0])
        turn = min(max(turn, -self.max_turn), self.max_turn)
        result = self.world.step(turn)
        left = self.targets_left
        reward, terminated, truncated = self._rules(result, left)
        return self._observe(), reward, terminated, truncated, self._info(result, left)

    def drive(
        self, brain: Brain, steps: int, learn: bool = True
    ) -> list[tuple[StepResult, float, bool, bool]]:
        """Up to `steps` steps of this episode with `brain` turning, as `step(brain's turn)`
        would run them (the paper agent's loop: innate = the last step's behaviour), through
        `colornav.run.driver`: quiet iterations in compiled spans. Stops at the episode's end.
        Returns (StepResult, reward, terminated, truncated) per step; `last_observation` is
        then the next observation, as after `step`."""
        if self.world is None or self._done:
            raise RuntimeError(
                "ColorNavEnv.drive: the episode is over (or never began); call reset()"
            )
        driver = self._drivers.get(self.stage_index)
        if driver is None or driver.brain is not brain or driver.learn != learn:
            driver = Driver(brain, self.world, learn, DRIVE_CHUNK)
            self._drivers[self.stage_index] = driver
        driver.innate = self._behaviour
        steps = min(steps, self.current_stage.iterations - self.iteration)
        left = self.targets_left

        def halt() -> bool:  # every target captured: the episode terminates after this step
            return self._targets.size > 0 and self.targets_left == 0

        out: list[tuple[StepResult, float, bool, bool]] = []
        while len(out) < steps and not self._done:
            tr = driver.run(min(steps - len(out), DRIVE_CHUNK), halt)
            contacts = dict(tr.contacts)
            for i in range(tr.n):
                result = contacts.get(i) or StepResult(-1, -1, 0, False, -1, float(tr.moved[i]))
                left -= int(result.captured >= 0)
                out.append((result, *self._rules(result, left)))
        self._behaviour = driver.innate
        self._observe()
        return out

    def render(self) -> NDArray[np.uint8] | None:
        """The scene at the current pose as an (H, W, 3) uint8 frame, 600 pixels wide: the
        objects, rays and robot of `colornav show`, drawn with Pillow (`colornav.envs.render`;
        fast enough for `RecordVideo`), without its legend and axes."""
        if self.render_mode is None:
            gym.logger.warn(
                "You are calling render method without specifying any render mode. "
                'Create the env with render_mode="rgb_array".'
            )
            return None
        if self.world is None:
            raise RuntimeError("ColorNavEnv.render: call reset() first")
        # lazy: its colours come from colornav.plotting.scene (matplotlib: ~0.7 s, once)
        from colornav.envs.render import render_frame

        return render_frame(self.world, f"{self.current_stage.name}: iteration {self.iteration}")

    # -- helpers -------------------------------------------------------------------------------
    def _stage_index(self, name: str) -> int:
        """Curriculum index of stage `name`; UnknownStageError (lists the valid names) if none."""
        target = self.scenario.stage(name)
        return next(i for i, st in enumerate(self.scenario.curriculum) if st is target)

    @property
    def current_stage(self) -> StageSpec:
        if self.stage_index < 0:
            raise RuntimeError("ColorNavEnv: call reset() first")
        return self.scenario.curriculum[self.stage_index]

    def _rules(self, result: StepResult, left: int) -> tuple[float, bool, bool]:
        """The episode's rules for one step that ended in `result` with `left` targets alive:
        (reward, terminated, truncated)."""
        self.iteration += 1
        self._behaviour = int(result.behaviour)
        w = self.reward_weights
        reward = w["step"]
        if result.captured >= 0:
            reward += w["capture"]
        if result.collision:
            reward += w["collision"]
        terminated = self._targets.size > 0 and left == 0
        truncated = not terminated and self.iteration >= self.current_stage.iterations
        self._done = terminated or truncated
        return float(reward), terminated, truncated

    @property
    def targets_left(self) -> int:
        """Attractive objects of the current episode not yet captured."""
        assert self.world is not None
        return int(np.count_nonzero(self.world.alive[self._targets]))

    def _observe(self) -> NDArray[np.float32]:
        assert self.world is not None
        o = self.world.sense()
        self.last_observation = o
        self._exact = np.stack([o.distance, o.hue, o.contact], axis=1)
        return self._exact.astype(np.float32)

    def _info(self, r: StepResult | None, left: int | None = None) -> dict[str, Any]:
        assert self.world is not None
        r = r if r is not None else StepResult(-1, -1, 0, False, -1, 0.0)
        objs = self.world.objects
        return {
            "stage": self.current_stage.name,
            "episode_index": self.episode,
            "iteration": self.iteration,
            "targets_left": self.targets_left if left is None else left,
            "contact_obj": r.contact_obj,
            "contact_sensor": r.contact_sensor,
            "behaviour": r.behaviour,
            "collision": r.collision,
            "captured": r.captured,
            "moved": r.moved,
            "object": objs.ids[r.contact_obj] if r.contact_obj >= 0 else None,
            "class": objs.classes[r.contact_obj] if r.contact_obj >= 0 else None,
            "observation": self._exact,
        }
