"""One comparison folder from several `colornav baseline` folders of the same comparison.

A long comparison is best run as one process per seed (or per agent and seed), a few at a time;
`merge_baselines` then joins their curves into one folder that `baseline-summary` and
`plot-baselines` read like any other. Nothing is recomputed: the curves are copied, and the
summary is computed from them as `run_baselines` would.

The folders must be complete and agree on everything that decides a number: the scenario
(its hash), steps, window, stage, reward, targets, `ppo_kwargs` and the setting of each PPO agent.
Each (agent, seed) may come from one folder only. Agents may have different seeds (an agent
whose runs did not all finish); meta.json's `agent_seeds` then says which, and `seeds` is their
union. The code that ran may differ between folders: meta.json keeps every folder's `git`,
`environment` and `seconds` under `sources`.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

from colornav.baselines.curves import CURVE_COLUMNS
from colornav.baselines.summary import CURVES, summarise, write_csv
from colornav.run import rundir
from colornav.store import atomic

# What must be equal in every folder for their curves to belong to one comparison.
MUST_AGREE = (
    "scenario",
    "scenario_hash",
    "steps",
    "window",
    "stage",
    "reward",
    "targets",
    "has_targets",
    "ppo_kwargs",
)


def _read(folder: Path) -> tuple[dict[str, Any], list[dict[str, str]]]:
    if not rundir.is_complete(folder):
        raise rundir.RunDirError(f"{folder}: not a complete baseline folder (no {rundir.DONE})")
    meta = rundir.read_json(folder / rundir.META)
    if meta.get("kind") != "baseline":
        raise rundir.RunDirError(f"{folder}: not a baseline folder (meta.json kind)")
    return meta, rundir.read_csv(folder / CURVES)


def merge_baselines(folders: Sequence[Path], out_dir: Path, *, command: str | None = None) -> Path:
    """Write and return one baseline folder (under `out_dir`) holding every folder's curves.

    Raises RunDirError naming the first folder that is incomplete, disagrees with the first
    one (MUST_AGREE, or a PPO agent's setting) or repeats an (agent, seed) already seen.
    """
    if not folders:
        raise rundir.RunDirError("merge: no folders given")
    metas: list[dict[str, Any]] = []
    rows: list[dict[str, str]] = []
    agent_seeds: dict[str, list[int]] = {}
    ppo_settings: dict[str, Any] = {}
    for folder in map(Path, folders):
        meta, curves = _read(folder)
        first = metas[0] if metas else meta
        for key in MUST_AGREE:
            if meta.get(key) != first.get(key):
                raise rundir.RunDirError(
                    f"{folder}: meta.json {key} {meta.get(key)!r} differs from "
                    f"{folders[0]}'s {first.get(key)!r}"
                )
        for agent, setting in (meta.get("ppo_settings") or {}).items():
            if ppo_settings.setdefault(agent, setting) != setting:
                raise rundir.RunDirError(f"{folder}: a different setting for agent '{agent}'")
        for agent in meta["agents"]:
            have = agent_seeds.setdefault(agent, [])
            for seed in map(int, meta["seeds"]):
                if seed in have:
                    raise rundir.RunDirError(f"{folder}: {agent} seed {seed} is in two folders")
                have.append(seed)
        metas.append(meta)
        rows.extend(curves)

    base = Path(out_dir)
    base.mkdir(parents=True, exist_ok=True)
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    stem = f"baseline_{rundir.safe_name(metas[0]['scenario'])}_merged_{stamp}"
    tmp = base / f".{stem}.{os.getpid()}.tmp"
    tmp.mkdir()
    try:
        shutil.copyfile(Path(folders[0]) / rundir.CONFIG, tmp / rundir.CONFIG)
        text = (command or "colornav.baselines.merge.merge_baselines()") + "\n"
        atomic.atomic_write_text(tmp / rundir.COMMAND, text)
        write_csv(tmp / CURVES, CURVE_COLUMNS, rows)
        seconds: dict[str, dict[str, float]] = {}
        for meta in metas:
            for agent, by_seed in meta.get("seconds", {}).items():
                seconds.setdefault(agent, {}).update(by_seed)
        merged = {
            "kind": "baseline",
            **{key: metas[0].get(key) for key in MUST_AGREE},
            "agents": list(agent_seeds),
            "seeds": sorted({s for seeds in agent_seeds.values() for s in seeds}),
            "agent_seeds": {a: sorted(s) for a, s in agent_seeds.items()},
            "ppo_settings": ppo_settings,
            "seconds": seconds,
            "merged_from": [str(f) for f in folders],
            "sources": [
                {
                    "folder": str(f),
                    "agents": m["agents"],
                    "seeds": m["seeds"],
                    "git": m.get("git"),
                    "environment": m.get("environment"),
                    "command": (Path(f) / rundir.COMMAND).read_text().strip(),
                    "started": m.get("started"),
                    "ended": m.get("ended"),
                }
                for f, m in zip(folders, metas, strict=True)
            ],
            "started": rundir.timestamp(),
            "status": "complete",
        }
        rundir.write_meta(tmp, merged)
        summarise(tmp)
        rundir.mark_complete(tmp)
        final = base / stem
        n = 1
        while final.exists():
            n += 1
            final = base / f"{stem}-{n}"
        os.rename(tmp, final)  # the folder appears whole under its final name
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final
