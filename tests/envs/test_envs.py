"""ColorNavEnv: Gymnasium API conformance, spaces, rewards, episode ends, determinism, render."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import colornav.envs
from colornav.conventions import NO_HUE
from colornav.envs import ENV_ID, ColorNavEnv
from colornav.scenario import load_scenario, parse_scenario
from colornav.world.arena import StepResult
from tests.helpers import ROOT, SCENARIOS

TINY = ROOT / "scenarios" / "tiny.yaml"

# Two stages: a corridor with two targets straight ahead, then an empty box (no targets).
TWO_STAGES = """
name: two
classes:
  rock: {hue: 0.1, behaviour: repulsive}
  gem: {hue: 0.9, behaviour: attractive}
robot: {sensors: {count: 9}}
curriculum:
  - name: gems
    iterations: 120
    repeat: 2
    start: {x: 2, y: 2.5, heading: 0}
    world:
      size: [20, 5]
      walls: rock
      objects:
        - {id: g1, class: gem, circle: {center: [8, 2.5], radius: 0.5}}
        - {id: g2, class: gem, circle: {center: [14, 2.5], radius: 0.5}}
  - name: box
    iterations: 50
    start: {x: 2, y: 2.5, heading: 0}
    world:
      size: [10, 5]
      walls: rock
      objects: []
"""


@pytest.fixture(scope="module")
def two() -> object:
    return parse_scenario(TWO_STAGES, "two.yaml")


def straight(env: ColorNavEnv) -> np.ndarray:
    return np.zeros(1, dtype=np.float32)


def test_check_env_passes_with_only_the_degrees_recommendation() -> None:
    # Made through the registry so that check_env can also try the other render modes.
    env = gym.make(ENV_ID, scenario=str(TINY), render_mode="rgb_array").unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    # The action is in degrees by contract, so check_env's advice to normalise the action space
    # is expected; every other warning would be a defect.
    other = [str(w.message) for w in caught if "symmetric and normalized" not in str(w.message)]
    assert other == []


def test_registered_id_makes_the_env() -> None:
    assert colornav.envs.ENV_ID in gym.registry
    env = gym.make(ENV_ID, scenario=str(TINY))
    assert isinstance(env.unwrapped, ColorNavEnv)
    obs, info = env.reset(seed=3)
    assert obs.shape == (67, 3) and obs.dtype == np.float32
    assert env.observation_space.contains(obs)
    env.close()


def test_spaces_follow_the_scenario(two: object) -> None:
    env = ColorNavEnv(two)
    assert env.observation_space.shape == (9, 3)
    assert env.action_space.shape == (1,)
    assert env.action_space.low[0] == -15.0 and env.action_space.high[0] == 15.0
    low = env.observation_space.low
    assert np.all(low[:, 0] == 0) and np.all(low[:, 1] == NO_HUE) and np.all(low[:, 2] == 0)
    assert np.all(env.observation_space.high == 1)


def test_observation_is_the_worlds_sense() -> None:
    env = ColorNavEnv(TINY)
    obs, _ = env.reset(seed=0)
    assert env.world is not None and env.last_observation is not None
    o = env.world.sense()
    np.testing.assert_array_equal(obs[:, 0], o.distance.astype(np.float32))
    np.testing.assert_array_equal(obs[:, 1], o.hue.astype(np.float32))
    np.testing.assert_array_equal(obs[:, 2], o.contact.astype(np.float32))
    # Nothing seen: distance exactly 1 and hue exactly NO_HUE (never a real hue).
    nothing = obs[:, 0] == 1.0
    assert nothing.any() and np.all(obs[nothing, 1] == NO_HUE)
    assert np.all(obs[~nothing, 1] >= 0)


def test_captures_reward_and_termination(two: object) -> None:
    env = ColorNavEnv(two, stage="gems")
    obs, info = env.reset(seed=0)
    assert info["targets_left"] == 2 and info["behaviour"] == 0
    rewards, captured_ids, t = [], [], 0
    terminated = truncated = False
    while not (terminated or truncated):
        obs, r, terminated, truncated, info = env.step(straight(env))
        rewards.append(r)
        t += 1
        if info["captured"] >= 0:
            assert info["class"] == "gem" and info["behaviour"] == 1 and r == 1.0
            captured_ids.append(info["object"])
    assert terminated and not truncated
    assert captured_ids == ["g1", "g2"] and info["targets_left"] == 0
    assert sum(rewards) == 2.0 and t < 120
    with pytest.raises(RuntimeError, match="reset"):
        env.step(straight(env))


def test_collision_reward_and_truncation_without_targets(two: object) -> None:
    env = ColorNavEnv(two, stage="box", reward={"collision": -2.5, "step": -0.01})
    env.reset(seed=0)
    total, collisions, steps = 0.0, 0, 0
    while True:
        _, r, terminated, truncated, info = env.step(straight(env))
        steps += 1
        total += r
        collisions += info["collision"]
        assert not terminated  # no targets: never terminated
        if truncated:
            break
    assert steps == 50
    # Straight at the far wall: blocked, touching it from then on, one contact episode.
    assert collisions == 1 and info["class"] == "rock" and info["object"] == "<walls>"
    assert total == pytest.approx(-2.5 - 0.01 * 50)


def test_episodes_walk_the_curriculum_and_seed_restarts_it(two: object) -> None:
    env = ColorNavEnv(two)
    names = []
    for k in range(5):
        _, info = env.reset(seed=7 if k == 0 else None)
        names.append(info["stage"])
        assert info["episode_index"] == k
    assert names == ["gems", "gems", "box", "gems", "gems"]
    _, info = env.reset(seed=7)
    assert info["stage"] == "gems" and info["episode_index"] == 0
    _, info = env.reset(options={"stage": "box"})
    assert info["stage"] == "box"
    _, info = env.reset()
    assert info["stage"] == "gems"  # the options stage did not move the walk on


def test_reset_restores_the_stage(two: object) -> None:
    env = ColorNavEnv(two, stage="gems")
    first, _ = env.reset(seed=0)
    start = env.world.pose if env.world else None
    for _ in range(40):
        _, _, terminated, _, _ = env.step(np.array([3.0], dtype=np.float32))
        if terminated:
            break
    again, info = env.reset()
    np.testing.assert_array_equal(first, again)
    assert env.world is not None and start is not None
    np.testing.assert_array_equal(env.world.pose, start)
    assert info["targets_left"] == 2 and bool(env.world.alive.all())


def test_same_seed_same_rollout() -> None:
    def rollout(seed: int) -> list[tuple[bytes, float, bool, bool]]:
        env = ColorNavEnv(TINY)
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        out = []
        for _ in range(150):
            obs, r, te, tr, _ = env.step(env.action_space.sample())
            out.append((obs.tobytes(), r, te, tr))
            if te or tr:
                obs, _ = env.reset()
        return out

    a, b = rollout(5), rollout(5)
    assert a == b
    assert rollout(6) != a  # different actions, different rollout (the test can fail)


def test_bad_arguments_are_refused(two: object) -> None:
    with pytest.raises(ValueError, match="reward: unknown key 'bonus'"):
        ColorNavEnv(two, reward={"bonus": 1.0})
    with pytest.raises(ValueError, match="render_mode"):
        ColorNavEnv(two, render_mode="human")
    with pytest.raises(KeyError, match="no stage 'nope'"):
        ColorNavEnv(two, stage="nope")
    env = ColorNavEnv(two)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(straight(env))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="one finite turn"):
        env.step(np.array([np.nan], dtype=np.float32))


def test_out_of_range_actions_are_clipped(two: object) -> None:
    a, b = ColorNavEnv(two), ColorNavEnv(two)
    a.reset(seed=0)
    b.reset(seed=0)
    oa = a.step(np.array([90.0], dtype=np.float32))[0]
    ob = b.step(np.array([15.0], dtype=np.float32))[0]
    np.testing.assert_array_equal(oa, ob)


def test_render_rgb_array(two: object) -> None:
    env = ColorNavEnv(two, render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img is not None and img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.shape[1] == 600 and img.std() > 0  # a real drawing, not a blank frame
    env.step(np.array([15.0], dtype=np.float32))
    moved = env.render()
    assert moved is not None and moved.shape == img.shape and not np.array_equal(moved, img)


def test_render_without_mode_warns_and_returns_none(two: object) -> None:
    env = ColorNavEnv(two)
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None


@pytest.mark.parametrize(("source", "steps"), [("two", 1500), ("targets", 4000)])
def test_drive_gives_the_paper_agents_steps(two: object, source: str, steps: int) -> None:
    """`ColorNavEnv.drive` (the brain through colornav.run.driver, compiled spans) against the
    paper agent stepped through `step`: every step's result, reward and ends, the same brain."""
    from colornav.baselines.agents import PaperAgent

    scenario = two if source == "two" else ROOT / "scenarios" / "targets.yaml"
    stepped, driven = ColorNavEnv(scenario), ColorNavEnv(scenario)  # type: ignore[arg-type]
    a, b = PaperAgent(stepped, 3), PaperAgent(driven, 3)
    obs, info = stepped.reset(seed=0)
    driven.reset(seed=0)
    mine: list[tuple[object, float, bool, bool]] = []
    theirs: list[tuple[object, float, bool, bool]] = []
    while len(theirs) < steps:
        obs, reward, terminated, truncated, info = stepped.step(
            np.array([a.act(obs, info)], dtype=np.float64)
        )
        result = StepResult(*(info[k] for k in StepResult.__slots__))
        theirs.append((result, reward, terminated, truncated))
        if terminated or truncated:
            obs, info = stepped.reset()
    while len(mine) < steps:
        out = driven.drive(b.brain, min(steps - len(mine), 700))  # cut mid-episode too
        mine += out
        if out[-1][2] or out[-1][3]:
            driven.reset()
    assert mine == theirs
    assert any(r.captured >= 0 for r, *_ in mine)
    if source == "two":
        assert any(t for *_, t, _ in mine)  # an episode ended on its last capture
    assert np.array_equal(driven.last_observation.distance, stepped.last_observation.distance)
    for k, v in a.brain.state_dict().items():
        np.testing.assert_array_equal(v, b.brain.state_dict()[k], err_msg=k)


def test_render_draws_objects_in_their_class_fill_and_the_robot() -> None:
    # the Pillow frame (issue 17 item 9): an object's inside is its class's fill colour, the
    # robot's heading half is dark, and the world's y axis points up
    from shapely.geometry import Polygon

    from colornav.envs.render import HEADER_PX, ROBOT_RGB, _rgb8, render_frame
    from colornav.plotting.scene import fill_colour

    env = ColorNavEnv(load_scenario(SCENARIOS / "corridors.yaml"), render_mode="rgb_array")
    env.reset(seed=0)
    world = env.world
    assert world is not None
    img = render_frame(world)
    w, h = world.size
    s = img.shape[1] / w
    k = next(i for i, g in enumerate(world.objects.geoms) if isinstance(g, Polygon))
    inside = world.objects.geoms[k].representative_point()
    row = round(HEADER_PX + (h - inside.y) * s)
    col = round(inside.x * s)
    assert tuple(img[row, col]) == _rgb8(fill_colour(float(world.objects.hues[k])))
    x, y, heading = world.pose
    ahead = (
        x + 0.5 * world.radius * np.cos(np.radians(heading)),
        y + 0.5 * world.radius * np.sin(np.radians(heading)),
    )
    r, c = round(HEADER_PX + (h - ahead[1]) * s), round(ahead[0] * s)
    assert tuple(img[r, c]) == ROBOT_RGB
