"""The comparison runner behind `colornav baseline`: every agent, every seed, the same scenario
and the same amount of experience; one run folder with the learning curves and a summary.

Experience: each agent takes `steps` environment steps per seed in `ColorNavEnv(scenario,
stage)`, whose episodes walk the curriculum (each stage `repeat` times, then around again; an
episode ends early when every target is captured). Learning agents (`paper`, `ppo`) learn
throughout; nothing is reset between episodes but the world.

The run folder, written under a hidden temporary name and renamed into place when complete (so
a folder with the final name is always whole):

    config.yaml    the resolved scenario
    command.txt    the command line
    meta.json      agents, seeds, steps, window, stage, reward, targets, versions, timings
    curves.csv     one row per agent x seed x window (colornav.baselines.curves.CURVE_COLUMNS)
    summary.csv    one row per agent x seed (SUMMARY_COLUMNS)
    summary.json   per agent: median, min and max over seeds of every summary number
    DONE           written last
"""

from __future__ import annotations

import csv
import io
import math
import os
import shutil
import statistics
import time
from collections.abc import Callable, Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from colornav import runio
from colornav.baselines.agents import AGENTS, make_agent
from colornav.baselines.curves import CURVE_COLUMNS, CurveRecorder, Targets, seed_summary
from colornav.envs.colornav_env import ColorNavEnv, reward_weights
from colornav.scenario import Scenario

CURVES = "curves.csv"
SUMMARY_CSV = "summary.csv"
SUMMARY_JSON = "summary.json"
SUMMARY_COLUMNS = (
    "agent",
    "seed",
    "steps",
    "collisions",
    "captures",
    "episodes",
    "final_collisions_per_1000",
    "final_captures_per_1000",
    "steps_to_collision_target",
    "steps_to_capture_target",
    "seconds",
)
DEFAULT_STEPS = 20_000
DEFAULT_WINDOW = 1000


def run_online(
    env: ColorNavEnv, agent_name: str, seed: int, steps: int, window: int
) -> list[dict[str, Any]]:
    """`steps` steps of a stepped agent (paper, random, braitenberg); its curve rows."""
    agent = make_agent(agent_name, env, seed)
    rec = CurveRecorder(agent_name, seed, window)
    obs, info = env.reset(seed=seed)
    for _ in range(steps):
        action = np.array([agent.act(obs, info)], dtype=np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        rec.add(info, reward, terminated or truncated)
        if terminated or truncated:
            obs, info = env.reset()
    rec.flush()
    return rec.rows


def has_targets(scenario: Scenario, stage: str | None) -> bool:
    """Whether the episodes played contain any attractive object (else captures mean nothing)."""
    stages = [scenario.stage(stage)] if stage is not None else scenario.curriculum
    names = [o.class_ for st in stages for o in st.world.objects]
    names += [st.world.walls for st in stages if st.world.walls is not None]
    return any(scenario.classes[n].behaviour == "attractive" for n in names)


def _aggregate(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Median / min / max over seeds of every number. For steps_to_*, a seed that never reached
    the target counts as infinite in the median (None when that is the median) and is left out
    of min / max; `<key>_reached` says how many seeds reached it."""
    out: dict[str, Any] = {"seeds": len(rows)}
    for key in SUMMARY_COLUMNS[2:]:
        vals = [r[key] for r in rows]
        if key.startswith("steps_to_"):
            reached = [float(v) for v in vals if v is not None]
            out[f"{key}_reached"] = len(reached)
            inf = [math.inf if v is None else float(v) for v in vals]
            med = statistics.median(inf) if inf else math.inf
            out[key] = {
                "median": None if math.isinf(med) else med,
                "min": min(reached) if reached else None,
                "max": max(reached) if reached else None,
            }
            continue
        finite = [float(v) for v in vals if v is not None and not math.isnan(float(v))]
        out[key] = {
            "median": statistics.median(finite) if finite else None,
            "min": min(finite) if finite else None,
            "max": max(finite) if finite else None,
        }
    return out


def _claim_name(base: Path, stem: str) -> Path:
    for n in range(1, 1000):
        candidate = base / (stem if n == 1 else f"{stem}-{n}")
        if not candidate.exists():
            return candidate
    raise runio.RunDirError(f"{base}: cannot find a free folder name for {stem}")


def run_baselines(
    scenario: Scenario,
    agents: Sequence[str],
    seeds: Sequence[int],
    steps: int = DEFAULT_STEPS,
    window: int = DEFAULT_WINDOW,
    out_dir: Path = Path("results/baselines"),
    *,
    stage: str | None = None,
    reward: Mapping[str, float] | None = None,
    targets: Targets | None = None,
    ppo_kwargs: Mapping[str, Any] | None = None,
    command: str | None = None,
    log: Callable[[str], None] | None = None,
) -> Path:
    """Run every agent for every seed; write and return the run folder (under `out_dir`).

    Raises ValueError for bad arguments and `ppo.MissingExtra` (before anything is run) when
    "ppo" is asked for without Stable-Baselines3.
    """
    unknown = [a for a in agents if a not in AGENTS]
    if unknown or not agents:
        what = "unknown " + ", ".join(repr(a) for a in unknown) if unknown else "none given"
        raise ValueError(f"--agent: {what}; choose from {', '.join(AGENTS)}")
    if steps < 1 or window < 1:
        raise ValueError(f"steps and window must be >= 1 (got {steps}, {window})")
    if not seeds:
        raise ValueError("seeds: at least one")
    agents = list(dict.fromkeys(agents))  # once each, in the order given
    weights = reward_weights(reward)
    targets = targets or Targets()
    if stage is not None:
        scenario.stage(stage)  # UnknownStageError before any work
    if "ppo" in agents:
        from colornav.baselines.ppo import check_ppo_kwargs

        check_ppo_kwargs(ppo_kwargs or {})  # also MissingExtra without Stable-Baselines3
    from colornav.scenario import dump_scenario_yaml, scenario_hash

    base = Path(out_dir)
    base.mkdir(parents=True, exist_ok=True)
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    stem = f"baseline_{runio.safe_name(scenario.name)}_{'-'.join(agents)}_{stamp}"
    # A hidden name while incomplete; os.mkdir (not mkdtemp) so the folder gets the usual mode.
    tmp = _claim_name(base, f".{stem}.{os.getpid()}.tmp")
    tmp.mkdir()
    try:
        started = runio.timestamp()
        runio.atomic_write_text(tmp / runio.CONFIG, dump_scenario_yaml(scenario))
        runio.atomic_write_text(
            tmp / runio.COMMAND, (command or "colornav.baselines.run_baselines()") + "\n"
        )
        curve_rows: list[dict[str, Any]] = []
        summary_rows: list[dict[str, Any]] = []
        with_targets = has_targets(scenario, stage)
        for agent in agents:
            for seed in seeds:
                t0 = time.perf_counter()
                if agent == "ppo":
                    from colornav.baselines.ppo import run_ppo

                    rows = run_ppo(
                        scenario,
                        seed,
                        steps,
                        window,
                        stage=stage,
                        reward=weights,
                        ppo_kwargs=ppo_kwargs,
                    )
                else:
                    env = ColorNavEnv(scenario, stage=stage, reward=weights)
                    rows = run_online(env, agent, seed, steps, window)
                seconds = time.perf_counter() - t0
                curve_rows.extend(rows)
                s = seed_summary(rows, targets, with_targets)
                summary_rows.append({"agent": agent, "seed": seed, **s, "seconds": seconds})
                if log is not None:
                    log(f"{agent} seed {seed}: {steps} steps in {seconds:.1f} s")
        _write_csv(tmp / CURVES, CURVE_COLUMNS, curve_rows)
        _write_csv(tmp / SUMMARY_CSV, SUMMARY_COLUMNS, summary_rows)
        by_agent = {a: _aggregate([r for r in summary_rows if r["agent"] == a]) for a in agents}
        settings = {
            "scenario": scenario.name,
            "agents": agents,
            "seeds": list(seeds),
            "steps": steps,
            "window": window,
            "stage": stage,
            "reward": weights,
            "targets": {
                "collisions_per_1000": targets.collisions,
                "captures_per_1000": targets.captures,
            },
            "has_targets": with_targets,
        }
        runio.atomic_write_json(tmp / SUMMARY_JSON, {**settings, "by_agent": by_agent})
        runio.write_meta(
            tmp,
            {
                "kind": "baseline",
                "scenario_hash": scenario_hash(scenario),
                **settings,
                "ppo_kwargs": dict(ppo_kwargs or {}),
                "environment": {**runio.environment(), **_rl_versions()},
                "git": runio.git_revision(),
                "started": started,
                "ended": runio.timestamp(),
                "status": "complete",
            },
        )
        runio.mark_complete(tmp)
        final = _claim_name(base, stem)
        os.rename(tmp, final)  # atomic: the folder appears whole under its final name
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final


def _rl_versions() -> dict[str, str | None]:
    from importlib import metadata

    out: dict[str, str | None] = {}
    for dist in ("gymnasium", "stable-baselines3", "torch"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    return out


def _cell(value: Any) -> str:
    if value is None:
        return ""  # a target never reached, a rate over no iterations
    return runio.format_cell(value)


def _write_csv(path: Path, columns: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    w.writerows([_cell(r[c]) for c in columns] for r in rows)
    runio.atomic_write_text(path, buf.getvalue())
