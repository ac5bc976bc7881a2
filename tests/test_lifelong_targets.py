"""experiments/lifelong_targets.py: issue 16's targets judged by hand-worked records."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location(
    "lifelong_targets", ROOT / "experiments" / "lifelong_targets.py"
)
assert _spec is not None and _spec.loader is not None
lt: Any = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lt)


def record(label: str, collisions: list[list[float]], captures: list[list[float]]) -> dict:
    seeds = list(range(len(collisions)))
    rows = [
        {"seed": s, "collisions": c, "captures": k}
        for s, c, k in zip(seeds, collisions, captures, strict=True)
    ]
    return {"label": label, "scenario": "x.yaml", "seeds": seeds, "rows": rows}


def test_halving_statistic_by_hand() -> None:
    first = np.array([4.0, 6.0, 8.0])  # median 6 -> half is 3
    second = np.array([2.0, 3.0, 9.0])  # median 3
    # floor below half the first tenth: 3 / max(3, 1) = 1
    assert lt.halving(first, second, 1.0)[0] == pytest.approx(1.0)
    # floor above it (the brain is already at the final bound): 3 / max(3, 6) = 0.5
    assert lt.halving(first, second, 6.0)[0] == pytest.approx(0.5)
    point, low, high = lt.halving(first, second, 1.0)
    assert low <= point <= high


def test_scratch_targets_by_hand() -> None:
    rand = record("random", [[10.0, 10.0, 10.0]] * 5, [[0.5] * 3] * 5)
    # first tenth 3 (0.3x random), second 1.5: halved (plain 0.5), last 1.0 <= 0.2 x 10
    good = record("b", [[3.0, 1.5, 1.0]] * 5, [[1.0] * 3] * 5)
    rows = lt.judge(good, rand, "scratch")
    assert [v for *_, v in rows] == ["pass", "pass"]
    # first tenth 2, second 1.8: not halved (0.9), but 1.8 <= 0.2 x 10 = 2: met by the floor
    early = record("b", [[2.0, 1.8, 1.0]] * 5, [[1.0] * 3] * 5)
    assert lt.judge(early, rand, "scratch")[1][2] == "pass"
    # second tenth 2.5: neither half of 2 nor under the floor 2; last 3 > 2
    bad = record("b", [[2.0, 2.5, 3.0]] * 5, [[1.0] * 3] * 5)
    assert [v for *_, v in lt.judge(bad, rand, "scratch")] == ["fail", "fail"]


def test_curriculum_targets_by_hand() -> None:
    rand = record("random", [[11.0] * 4] * 4, [[0.2] * 4] * 4)
    # every later tenth 1.0 <= 2; last 1.0 <= 2.2; captures 0.4 >= 1.5 x 0.2 = 0.3
    ok = record("b", [[5.0, 1.0, 1.0, 1.0]] * 4, [[0.4] * 4] * 4)
    assert [v for *_, v in lt.judge(ok, rand, "curriculum")] == ["pass"] * 3
    # one later tenth at 3 in every seed fails the every-tenth target alone
    one = record("b", [[5.0, 1.0, 3.0, 1.0]] * 4, [[0.4] * 4] * 4)
    assert [v for *_, v in lt.judge(one, rand, "curriculum")] == ["fail", "pass", "pass"]
    # seeds that straddle the bound: inconclusive by the interval
    mixed = record("b", [[5.0, 1.0, 1.0, x] for x in (0.5, 1.0, 3.0, 4.0)], [[0.25] * 4] * 4)
    every, last, capt = (v for *_, v in lt.judge(mixed, rand, "curriculum"))
    assert every == "inconclusive" and last == "inconclusive" and capt == "fail"


def test_load_takes_the_last_record_with_the_label(tmp_path: Path) -> None:
    f = tmp_path / "r.jsonl"
    a = record("b", [[1.0]], [[0.0]])
    b = record("b", [[2.0]], [[0.0]])
    f.write_text(json.dumps(a) + "\n" + json.dumps(b) + "\n")
    assert lt.load(f, "b")["rows"][0]["collisions"] == [2.0]
    with pytest.raises(SystemExit):
        lt.load(f, "missing")
