"""Learning curves of one agent and seed: contacts counted in windows of experience, and the
summary numbers read off them (final rates, experience needed to reach a target rate).

A *window* is `window` consecutive steps of experience, whatever episodes they span (episodes
end early when every target is captured, so counting by steps keeps agents comparable). Rates
are per 1000 iterations of the window: `1000 * count / iterations`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

CURVE_COLUMNS = (
    "agent",
    "seed",
    "window",  # 0-based window index
    "step",  # steps of experience at the end of the window
    "iterations",  # steps the window covers (the last one may be shorter)
    "collisions",
    "captures",
    "episodes",  # episodes that ended inside the window
    "reward",  # sum of the environment's rewards in the window
    "collisions_per_1000",
    "captures_per_1000",
)
FINAL_FRACTION = 0.2  # "final" rates: the last 20% of each seed's experience


@dataclass
class CurveRecorder:
    """Counts one step at a time; `rows` holds a dict per finished window."""

    agent: str
    seed: int
    window: int
    rows: list[dict[str, Any]] = field(default_factory=list)
    steps: int = 0
    _n: int = 0
    _collisions: int = 0
    _captures: int = 0
    _episodes: int = 0
    _reward: float = 0.0

    def add(self, info: Mapping[str, Any], reward: float, episode_over: bool) -> None:
        self.steps += 1
        self._n += 1
        self._collisions += int(bool(info["collision"]))
        self._captures += int(int(info["captured"]) >= 0)
        self._episodes += int(episode_over)
        self._reward += float(reward)
        if self._n == self.window:
            self.flush()

    def flush(self) -> None:
        """Close the current window (no-op when empty): call once more after the last step."""
        if self._n == 0:
            return
        n = self._n
        self.rows.append(
            {
                "agent": self.agent,
                "seed": self.seed,
                "window": len(self.rows),
                "step": self.steps,
                "iterations": n,
                "collisions": self._collisions,
                "captures": self._captures,
                "episodes": self._episodes,
                "reward": self._reward,
                "collisions_per_1000": 1000.0 * self._collisions / n,
                "captures_per_1000": 1000.0 * self._captures / n,
            }
        )
        self._n = self._collisions = self._captures = self._episodes = 0
        self._reward = 0.0


@dataclass(frozen=True)
class Targets:
    """What 'reached' means: over `windows` consecutive windows, a collision rate at or below
    `collisions` and (separately) a capture rate at or above `captures`.

    Several windows, not one: a single window's count is noisy (a random walk that collides 12
    times per 1000 iterations on average has a window with at most 5 about once in 50), so the
    first lucky window would say little about what an agent has learnt.
    """

    collisions: float = 5.0  # per 1000 iterations
    captures: float = 5.0  # per 1000 iterations
    windows: int = 5  # consecutive windows the rate is measured over


def first_reaching(
    rows: Sequence[Mapping[str, Any]], what: str, ok: Callable[[float], bool], windows: int = 1
) -> int | None:
    """Experience (`step`) at the end of the first run of `windows` consecutive windows whose
    pooled rate of `what` per 1000 iterations satisfies `ok`; None if there is none."""
    for end in range(windows, len(rows) + 1):
        span = rows[end - windows : end]
        its = sum(int(r["iterations"]) for r in span)
        if its and ok(1000.0 * sum(int(r[what]) for r in span) / its):
            return int(rows[end - 1]["step"])
    return None


def final_rate(rows: Sequence[Mapping[str, Any]], what: str) -> float:
    """Count per 1000 iterations over the last FINAL_FRACTION of the experience."""
    total = int(rows[-1]["step"]) if rows else 0
    start = total - max(1, math.ceil(FINAL_FRACTION * total))
    tail = [r for r in rows if int(r["step"]) > start]
    its = sum(int(r["iterations"]) for r in tail)
    return 1000.0 * sum(int(r[what]) for r in tail) / its if its else math.nan


def rate_after(rows: Sequence[Mapping[str, Any]], what: str, step: int | None) -> float | None:
    """Count of `what` per 1000 iterations over the experience after `step` (the level held
    once a target was reached); None when `step` is None or no experience follows it."""
    if step is None:
        return None
    tail = [r for r in rows if int(r["step"]) > step]
    its = sum(int(r["iterations"]) for r in tail)
    return 1000.0 * sum(int(r[what]) for r in tail) / its if its else None


def seed_summary(
    rows: Sequence[Mapping[str, Any]], targets: Targets, has_targets: bool
) -> dict[str, Any]:
    """One agent x seed: totals, final rates and the experience to reach each target rate."""
    steps = int(rows[-1]["step"]) if rows else 0
    to_collision = first_reaching(
        rows, "collisions", lambda v: v <= targets.collisions, targets.windows
    )
    # Without attractive objects there is nothing to reach; None, never 0.
    to_capture = (
        first_reaching(rows, "captures", lambda v: v >= targets.captures, targets.windows)
        if has_targets
        else None
    )
    return {
        "steps": steps,
        "collisions": sum(int(r["collisions"]) for r in rows),
        "captures": sum(int(r["captures"]) for r in rows),
        "episodes": sum(int(r["episodes"]) for r in rows),
        "final_collisions_per_1000": final_rate(rows, "collisions"),
        "final_captures_per_1000": final_rate(rows, "captures"),
        "steps_to_collision_target": to_collision,
        "steps_to_capture_target": to_capture,
        # The level held afterwards: the same rate over all experience after reaching it.
        "collisions_after_collision_target": rate_after(rows, "collisions", to_collision),
        "captures_after_capture_target": rate_after(rows, "captures", to_capture),
    }
