"""Probe a brain configuration on the reproduction protocol; print per-claim medians.

Usage: .venv/bin/python experiments/probe.py [--seeds 6] [--swapped] [brain.key=value ...]
Runs colornav.reproduce.protocol.run_protocol (corridors -> targets training, tests transfer /
targets / spatial, each trained vs the untrained control) on 2 processes and prints the medians
of colornav.reproduce.claims.seed_metrics over seeds. Used for the numbers cited in docs/model.md.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from colornav.reproduce.claims import seed_metrics
from colornav.reproduce.protocol import run_protocol
from colornav.scenario import apply_overrides, load_scenario, parse_override

ROOT = Path(__file__).resolve().parents[1] / "scenarios"


def spec(brain: dict, swapped: bool, scale: dict) -> dict:
    if swapped:
        sw = load_scenario(ROOT / "swapped.yaml")
        train = [sw]
        tests = {"targets": _stage_only(sw, "targets")}
    else:
        train = [load_scenario(ROOT / "corridors.yaml"), load_scenario(ROOT / "targets.yaml")]
        tests = {
            "transfer": _once(load_scenario(ROOT / "transfer.yaml")),
            "targets": _once(load_scenario(ROOT / "targets.yaml")),
            "spatial": load_scenario(ROOT / "spatial.yaml"),
        }
    train = [_scale(s, scale) for s in train]
    return {"brain": brain, "train": train, "tests": tests}


def _scale(s, scale):
    ov = {}
    for i, st in enumerate(s.curriculum):
        if st.name in scale:
            ov[f"curriculum[{i}].repeat"] = scale[st.name]
    return apply_overrides(s, ov) if ov else s


def _once(s):
    return apply_overrides(s, {f"curriculum[{i}].repeat": 1 for i in range(len(s.curriculum))})


def _stage_only(s, name):
    d = s.model_dump(by_alias=True, exclude_none=True)
    d["curriculum"] = [c for c in d["curriculum"] if c["name"] == name]
    return _once(type(s).model_validate(d))


def job(args):
    sp, seed = args
    with tempfile.TemporaryDirectory() as tmp:
        rec = run_protocol(sp, seed, Path(tmp), lambda *a: False)
    return seed_metrics(rec)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--swapped", action="store_true")
    ap.add_argument("--repeat", action="append", default=[], help="STAGE=N")
    ap.add_argument("sets", nargs="*")
    a = ap.parse_args()
    brain = {k.removeprefix("brain."): v for k, v in map(parse_override, a.sets)}
    scale = {k: int(v) for k, v in (s.split("=") for s in a.repeat)}
    sp = spec(brain, a.swapped, scale)
    t0 = time.time()
    with Pool(2) as pool:
        ms = pool.map(job, [(sp, s) for s in range(a.seeds)])
    print(f"# brain {brain} swapped={a.swapped} seeds={a.seeds} wall {time.time() - t0:.0f}s")
    keys = [k for k, v in ms[0].items() if isinstance(v, float)]
    for k in keys:
        v = np.array([m[k] for m in ms])
        print(f"{k:40s} median {np.median(v):8.3f}   per-seed {np.round(v, 2).tolist()}")
    for k in ("corridor_collisions_per_1000", "corridor_coverage"):
        if k in ms[0]:
            print(k, np.round(np.median(np.array([m[k] for m in ms]), axis=0), 2).tolist())
    if "spatial" in ms[0]:
        for k in ms[0]["spatial"]:
            if not k.startswith("kind"):
                print(f"spatial {k:30s} share {np.mean([m['spatial'][k] for m in ms]):.2f}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
