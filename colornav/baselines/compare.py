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
    meta.json      agents, seeds, steps, window, iterations_scale, stage, reward, targets,
                   versions, timings
    curves.csv     one row per agent x seed x window (colornav.baselines.curves.CURVE_COLUMNS)
    summary.csv    one row per agent x seed (colornav.baselines.summary, from curves.csv)
    summary.json   per agent: median, min and max over seeds of every summary number
    DONE           written last
"""

from __future__ import annotations

import copy
import os
import shutil
import time
from collections.abc import Callable, Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from colornav.baselines.agents import AGENTS, PPO_AGENTS, Agent, PaperAgent, make_agent
from colornav.baselines.curves import CURVE_COLUMNS, CurveRecorder, Targets
from colornav.baselines.summary import CURVES, summarise, targets_dict, write_csv
from colornav.brain import Brain
from colornav.envs.agent import BrainAgent
from colornav.envs.colornav_env import ColorNavEnv, reward_weights
from colornav.run import rundir
from colornav.run.context import scale_iterations
from colornav.scenario import Scenario, dump_scenario_yaml, scenario_hash
from colornav.store import atomic

TRAINED = "trained"  # the agent of `run_baselines(trained=...)`: a checkpoint's brain
DEFAULT_STEPS = 20_000
DEFAULT_WINDOW = 1000


def run_online(
    env: ColorNavEnv, agent_name: str, seed: int, steps: int, window: int
) -> list[dict[str, Any]]:
    """`steps` steps of a stepped agent (paper, random, braitenberg); its curve rows."""
    agent = make_agent(agent_name, env, seed)
    if isinstance(agent, PaperAgent):
        return run_paper(env, agent, seed, steps, window)
    return run_agent(env, agent, seed, steps, window)


def run_agent(
    env: ColorNavEnv, agent: Agent, seed: int, steps: int, window: int
) -> list[dict[str, Any]]:
    """`steps` steps of `agent` from `env.reset(seed=seed)`, resetting at every episode end."""
    rec = CurveRecorder(agent.name, seed, window)
    obs, info = env.reset(seed=seed)
    for _ in range(steps):
        # float64, not the action space's float32: rounding the turn would make the paper
        # agent drift away from `train`, which hands the brain's float64 turn to the world.
        action = np.array([agent.act(obs, info)], dtype=np.float64)
        obs, reward, terminated, truncated, info = env.step(action)
        rec.add(info, reward, terminated or truncated)
        if terminated or truncated:
            obs, info = env.reset()
    rec.flush()
    return rec.rows


def run_paper(
    env: ColorNavEnv, agent: PaperAgent, seed: int, steps: int, window: int
) -> list[dict[str, Any]]:
    """`run_agent` for the paper agent, its quiet iterations in compiled spans
    (`ColorNavEnv.drive`, colornav.run.driver): the same rows and the same learned brain."""
    return run_brain(env, agent.brain, True, CurveRecorder(agent.name, seed, window), seed, steps)


def run_brain(
    env: ColorNavEnv, brain: Brain, learn: bool, rec: CurveRecorder, seed: int, steps: int
) -> list[dict[str, Any]]:
    """`steps` steps of a colornav brain from `env.reset(seed=seed)` through `env.drive`."""
    env.reset(seed=seed)
    done = 0
    while done < steps:
        outcomes = env.drive(brain, steps - done, learn=learn)
        for result, reward, terminated, truncated in outcomes:
            info = {"collision": result.collision, "captured": result.captured}
            rec.add(info, reward, terminated or truncated)
        done += len(outcomes)
        if outcomes[-1][2] or outcomes[-1][3]:  # the episode ended: the next one
            env.reset()
    rec.flush()
    return rec.rows


def has_targets(scenario: Scenario, stage: str | None) -> bool:
    """Whether the episodes played contain any attractive object (else captures mean nothing)."""
    stages = [scenario.stage(stage)] if stage is not None else scenario.curriculum
    names = [o.class_ for st in stages for o in st.world.objects]
    names += [st.world.walls for st in stages if st.world.walls is not None]
    return any(scenario.classes[n].behaviour == "attractive" for n in names)


def _claim_name(base: Path, stem: str) -> Path:
    for n in range(1, 1000):
        candidate = base / (stem if n == 1 else f"{stem}-{n}")
        if not candidate.exists():
            return candidate
    raise rundir.RunDirError(f"{base}: cannot find a free folder name for {stem}")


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
    trained: BrainAgent | None = None,
    iterations_scale: float = 1.0,
) -> Path:
    """Run every agent for every seed; write and return the run folder (under `out_dir`).

    `iterations_scale` multiplies every stage's iterations (the episodes' lengths) first, as
    `colornav train --iterations-scale` does; config.yaml is the scaled scenario and meta.json
    records the factor.

    With `trained` (colornav.load_agent) the agent "trained" is that brain, learning or not as
    the agent says, a fresh copy for every seed: it joins the comparison (add it to `agents`).
    Raises ValueError for bad arguments and `ppo.MissingExtra` (before anything is run) when
    "ppo" is asked for without Stable-Baselines3.
    """
    known = (*AGENTS, TRAINED) if trained is not None else AGENTS
    unknown = [a for a in agents if a not in known]
    if unknown or not agents:
        what = "unknown " + ", ".join(repr(a) for a in unknown) if unknown else "none given"
        raise ValueError(f"--agent: {what}; choose from {', '.join(known)}")
    if steps < 1 or window < 1:
        raise ValueError(f"steps and window must be >= 1 (got {steps}, {window})")
    if not seeds:
        raise ValueError("seeds: at least one")
    agents = list(dict.fromkeys(agents))  # once each, in the order given
    scenario = scale_iterations(scenario, iterations_scale)  # ValueError if not finite > 0
    weights = reward_weights(reward)
    targets = targets or Targets()
    if stage is not None:
        scenario.stage(stage)  # UnknownStageError before any work
    ppo_settings: dict[str, Any] = {}
    if any(a in PPO_AGENTS for a in agents):
        # lazy: torch (the optional rl extra): seconds of start-up
        from colornav.baselines.ppo import check_ppo_kwargs, ppo_setting

        check_ppo_kwargs(ppo_kwargs or {})  # also MissingExtra without Stable-Baselines3
        ppo_settings = {a: ppo_setting(a) for a in agents if a in PPO_AGENTS}

    base = Path(out_dir)
    base.mkdir(parents=True, exist_ok=True)
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    stem = f"baseline_{rundir.safe_name(scenario.name)}_{'-'.join(agents)}_{stamp}"
    # A hidden name while incomplete; os.mkdir (not mkdtemp) so the folder gets the usual mode.
    tmp = _claim_name(base, f".{stem}.{os.getpid()}.tmp")
    tmp.mkdir()
    try:
        started = rundir.timestamp()
        revision = rundir.git_revision()  # of the code that runs, not of what is there at the end
        atomic.atomic_write_text(tmp / rundir.CONFIG, dump_scenario_yaml(scenario))
        atomic.atomic_write_text(
            tmp / rundir.COMMAND, (command or "colornav.baselines.run_baselines()") + "\n"
        )
        curve_rows: list[dict[str, Any]] = []
        seconds: dict[str, dict[str, float]] = {}
        for agent in agents:
            for seed in seeds:
                t0 = time.perf_counter()
                if agent in PPO_AGENTS:
                    # lazy: torch (the optional rl extra): seconds of start-up
                    from colornav.baselines.ppo import run_ppo

                    rows = run_ppo(
                        scenario,
                        seed,
                        steps,
                        window,
                        stage=stage,
                        reward=weights,
                        ppo_kwargs=ppo_kwargs,
                        agent=agent,
                    )
                elif agent == TRAINED and trained is not None:
                    env = ColorNavEnv(scenario, stage=stage, reward=weights)
                    rec = CurveRecorder(TRAINED, seed, window)
                    brain = copy.deepcopy(trained.brain)
                    rows = run_brain(env, brain, trained.learn, rec, seed, steps)
                else:
                    env = ColorNavEnv(scenario, stage=stage, reward=weights)
                    rows = run_online(env, agent, seed, steps, window)
                took = time.perf_counter() - t0
                seconds.setdefault(agent, {})[str(seed)] = took
                curve_rows.extend(rows)
                if log is not None:
                    log(f"{agent} seed {seed}: {steps} steps in {took:.1f} s")
        write_csv(tmp / CURVES, CURVE_COLUMNS, curve_rows)
        rundir.write_meta(
            tmp,
            {
                "kind": "baseline",
                "scenario": scenario.name,
                "scenario_hash": scenario_hash(scenario),
                "agents": agents,
                "seeds": list(seeds),
                "steps": steps,
                "window": window,
                "iterations_scale": iterations_scale,
                "stage": stage,
                "reward": weights,
                "targets": targets_dict(targets),
                "has_targets": has_targets(scenario, stage),
                "ppo_kwargs": dict(ppo_kwargs or {}),
                "ppo_settings": ppo_settings,  # each PPO agent's own setting, before ppo_kwargs
                "trained": None if trained is None else trained_meta(trained),
                "seconds": seconds,
                "environment": {**rundir.environment(), **_rl_versions()},
                "git": revision,
                "started": started,
                "ended": rundir.timestamp(),
                "status": "complete",
            },
        )
        summarise(tmp)
        rundir.mark_complete(tmp)
        final = _claim_name(base, stem)
        os.rename(tmp, final)  # atomic: the folder appears whole under its final name
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final


def trained_meta(agent: BrainAgent) -> dict[str, Any]:
    """meta.json's record of the trained agent: its checkpoint and whether it learnt."""
    return {"checkpoint": agent.source, "learn": agent.learn}


def _rl_versions() -> dict[str, str | None]:
    from importlib import metadata

    out: dict[str, str | None] = {}
    for dist in ("gymnasium", "stable-baselines3", "torch"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    return out
