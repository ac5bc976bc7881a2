"""Nulls that are not the paper's brain: a random walk and a hue-blind reactive avoider (issue 15).

A protocol variant with `agent: random` or `agent: avoider` (scenarios/reproduce/protocol.yaml)
has one of these drive the robot instead of a brain, through the same passes, worlds and tallies
(`colornav.reproduce.protocol.run_pass`), so a claim's metric is measured on it exactly as on a
brain. Neither learns: their training passes are the same loop with nothing to learn, so a
training claim (1a-1c, 3a) that passes for them measures something no learning is needed for.

- **random** (`RandomWalk`): every iteration an independent turn drawn uniformly from
  [-max_turn, +max_turn] (the robot's whole turning range), whatever it senses: what no
  information at all gives. It is `colornav.baselines.agents.RandomAgent`, drawing from its own
  stream of the seed (`SeedSequence([seed, 1])`, as `colornav baseline --agent random`), apart
  from the brain's and the world's.
- **avoider** (`HueBlindAvoider`): `colornav.baselines.braitenberg.BraitenbergAgent` told that
  every object it sees is repulsive (one repulsive class, so the hue read by any ray decides
  nothing): it turns away from near readings, weighted by proximity, and turns fully away from
  the touched side on any contact. It avoids everything without learning and seeks nothing; a
  capture is an accident of its path.

Both act on what `World.sense` returns and the last step's contact, as a brain does.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from colornav.baselines.agents import RandomAgent
from colornav.baselines.braitenberg import BraitenbergAgent
from colornav.reproduce import nullloop
from colornav.run.driver import Trace
from colornav.scenario import ClassSpec, RobotSpec
from colornav.world.arena import Observation, StepResult, World

AGENTS = ("brain", "random", "avoider")
"""What a protocol variant's `agent` may say; `brain` (the default) is the paper's brain."""

RANDOM_STREAM = 1
"""The random walk's stream of a seed, `SeedSequence([seed, RANDOM_STREAM])`: the one
`colornav baseline --agent random` uses, apart from `seed_streams(seed)` (brain, world)."""


class NullAgent(Protocol):
    """A driver that is not a brain: one turn (degrees, + = left) per iteration."""

    name: str
    senses: bool  # False: `turn` ignores `obs` (the loop may pass None and skip the sweep)

    def turn(self, obs: Observation | None, innate: int) -> float:
        """The turn for `obs` (this iteration's sweep) and `innate`, the last step's contact
        code (+1 attractive, -1 repulsive, 0 none)."""
        ...


_NOTHING = np.empty((0, 2), dtype=np.float32)  # RandomAgent.act reads no observation


class RandomWalk:
    """Independent turns, uniform on [-max_turn, max_turn] (see the module docstring)."""

    name = "random"
    senses = False

    def __init__(self, max_turn: float, seed: int) -> None:
        rng = np.random.default_rng(np.random.SeedSequence([seed, RANDOM_STREAM]))
        self._agent = RandomAgent(max_turn, rng)

    def turn(self, obs: Observation | None, innate: int) -> float:
        return self._agent.act(_NOTHING, {})

    def turns(self, n: int) -> np.ndarray:
        """The next `n` turns at once: the very doubles of `n` calls of `turn` (one vector draw
        of `Generator.uniform` gives the values of as many scalar draws, in order)."""
        a = self._agent
        return np.asarray(a.rng.uniform(-a.max_turn, a.max_turn, size=n), dtype=np.float64)

    def trace(self, world: World, iterations: int) -> Trace:
        """A pass in `world` (already reset), as `protocol.agent_trace` records it step by step,
        with the quiet iterations in compiled calls (`colornav.reproduce.nullloop`)."""
        tr = Trace.empty(iterations)
        tr.turns[:] = self.turns(iterations)

        def contact(i: int, step: StepResult) -> None:
            tr.contacts.append((i, step))
            tr.collisions += int(step.collision)
            tr.captures += int(step.captured >= 0)

        nullloop.run_turns(world, tr.turns, tr.poses, tr.moved, tr.behaviour, contact)
        tr.n = iterations
        return tr


class HueBlindAvoider:
    """Braitenberg's avoider with every object read as repulsive (see the module docstring)."""

    name = "avoider"
    senses = True

    def __init__(self, robot: RobotSpec) -> None:
        # One class: `hue_codes` gives every seen hue the code of the nearest class, so all
        # objects read -1 whatever their hue. The seek gain never acts (nothing reads +1).
        one = {"object": ClassSpec(hue=0.0, behaviour="repulsive")}
        self._agent = BraitenbergAgent(one, robot)

    def turn(self, obs: Observation | None, innate: int) -> float:
        """`BraitenbergAgent.turn` with every seen object repulsive, in fewer array operations
        (tests/reproduce/test_nulls.py checks it against that call): a ray that sees nothing
        reads distance 1, so its p**e is 0 and the hue mask drops out."""
        assert obs is not None  # senses = True: the loop always sweeps for it
        a, g = self._agent, self._agent.gains
        if innate != 0:
            # Any contact reads as a bump: whether it was a target is not the avoider's to know.
            touched = np.flatnonzero(obs.contact > 0.0)
            if touched.size:
                return -a.max_turn if a.theta[touched[0]] > 0.0 else a.max_turn
        p = (1.0 - obs.distance) ** g.exponent
        n = p.size
        turn = a.max_turn * (-g.avoid * float(p @ a._sin) / n + g.front_bias * float(p.sum()) / n)
        return float(min(max(turn, -a.max_turn), a.max_turn)) if math.isfinite(turn) else 0.0

    def trace(self, world: World, iterations: int) -> Trace:
        """A pass in `world` (already reset), as `protocol.agent_trace` records it step by step,
        with the quiet iterations in compiled calls (`nullloop.avoid_walk`: this `turn`)."""
        a, g = self._agent, self._agent.gains
        gains = (a.max_turn, float(g.avoid), float(g.front_bias), float(g.exponent), a._sin)
        tr = Trace.empty(iterations)

        def contact(i: int, step: StepResult) -> None:
            tr.contacts.append((i, step))
            tr.collisions += int(step.collision)
            tr.captures += int(step.captured >= 0)

        nullloop.run_avoider(world, self.turn, gains, tr, iterations, contact)
        tr.n = iterations
        return tr


def make_null_agent(kind: str, robot: RobotSpec, seed: int) -> NullAgent:
    """A fresh agent of `kind` (`random` or `avoider`) for `robot`; `seed` fixes its randomness."""
    if kind == "random":
        return RandomWalk(robot.max_turn, seed)
    if kind == "avoider":
        return HueBlindAvoider(robot)
    raise ValueError(f"agent: unknown '{kind}' (one of {', '.join(AGENTS[1:])})")
