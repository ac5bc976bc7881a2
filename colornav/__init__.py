"""colornav: a reference reproduction of a contact-driven, colour-discriminating navigation
network.

The public API, importable from here (each name is loaded on first use, so `import colornav`
and `colornav --help` stay fast):

    from colornav import load_scenario, train, evaluate, compare, load_agent
    scenario = load_scenario("scenarios/corridors.yaml")
    run = train(scenario, seed=3, iterations_scale=0.1)       # a run folder (Path)
    result = evaluate(scenario, None, seed=3)                # eval's JSON object (untrained)
    agent = load_agent(run / "checkpoint.npz", learn=False)  # for colornav/ColorNav-v0

- scenarios: `load_scenario`, `parse_scenario`, `Scenario`, `ScenarioError`
- runs: `train`, `resume`, `evaluate`, `compare`
- Gymnasium: `ColorNavEnv`, `ENV_ID` ("colornav/ColorNav-v0", registered on import of
  colornav.envs), `load_agent`, `BrainAgent`
- sweeps: `parse_seeds`, `parse_set`, `build_jobs`, `run_jobs`, `SweepError`
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "load_scenario": "colornav.scenario",
    "parse_scenario": "colornav.scenario",
    "Scenario": "colornav.scenario",
    "ScenarioError": "colornav.scenario",
    "train": "colornav.run.training",
    "resume": "colornav.run.training",
    "evaluate": "colornav.run.evaluate",
    "compare": "colornav.run.compare",
    "ColorNavEnv": "colornav.envs",
    "ENV_ID": "colornav.envs",
    "load_agent": "colornav.envs.agent",
    "BrainAgent": "colornav.envs.agent",
    "parse_seeds": "colornav.sweep",
    "parse_set": "colornav.sweep",
    "build_jobs": "colornav.sweep",
    "run_jobs": "colornav.sweep",
    "SweepError": "colornav.sweep",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'colornav' has no attribute '{name}'")
    if module.startswith("colornav.envs"):
        importlib.import_module("colornav.envs")  # registers colornav/ColorNav-v0 for gym.make
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return sorted([*__all__, "__version__"])
