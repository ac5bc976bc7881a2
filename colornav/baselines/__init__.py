"""Baselines for the paper's brain on the same scenarios: `paper` (the brain, learning online as
in `colornav train`), `random`, `braitenberg` (hand-wired, told the hue meanings), `ppo` and
`ppo-tuned` (Stable-Baselines3 through `colornav.envs.ColorNavEnv`, the optional `rl` extra).

`run_baselines(...)` (colornav.baselines.compare) writes one comparison folder; `colornav
baseline` is its command; `merge_baselines(...)` (`colornav baseline-merge`) joins several.
Submodules are imported on first use, so `colornav --help` stays fast.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "AGENTS": "colornav.baselines.agents",
    "make_agent": "colornav.baselines.agents",
    "BraitenbergAgent": "colornav.baselines.braitenberg",
    "CurveRecorder": "colornav.baselines.curves",
    "Targets": "colornav.baselines.curves",
    "run_online": "colornav.baselines.compare",
    "run_baselines": "colornav.baselines.compare",
    "run_ppo": "colornav.baselines.ppo",
    "PPO_SETTINGS": "colornav.baselines.ppo",
    "merge_baselines": "colornav.baselines.merge",
    "format_table": "colornav.baselines.table",
    "format_blocks": "colornav.baselines.table",
    "summarise": "colornav.baselines.summary",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'colornav.baselines' has no attribute '{name}'")
    return getattr(importlib.import_module(module), name)
