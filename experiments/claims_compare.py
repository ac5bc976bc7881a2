"""Two `colornav reproduce` runs' claims side by side: which verdicts went up or down.

Usage: python experiments/claims_compare.py BEFORE/claims.json AFTER/claims.json
           [--names defaults,variant]
One Markdown row per claim of BEFORE (value [95% interval] verdict on each side, and "up" or
"**down**" where the verdict changed: fail < inconclusive < pass), then the tally of verdicts.
Used by issue 16's gate "no verdict downgraded" (docs/notebook/lifelong-learning.md).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

RANK = {"fail": 0, "inconclusive": 1, "pass": 2}


def _num(x: float | None) -> str:
    return "inf" if x is None else f"{x:.3g}"  # claims.json writes inf as null


def cell(c: dict[str, Any]) -> str:
    return f"{_num(c['value'])} [{_num(c['ci_low'])}, {_num(c['ci_high'])}] {c['verdict']}"


def compare(before: list[dict[str, Any]], after: list[dict[str, Any]]) -> tuple[list[str], dict]:
    """(Markdown rows, {"up": [...], "down": [...], "tally": {...}})."""
    b_ids = {c["id"]: c for c in before}
    a_ids = {c["id"]: c for c in after}
    rows, up, down = [], [], []
    tally = {k: [0, 0] for k in RANK}
    for cid, cb in b_ids.items():
        ca = a_ids.get(cid)
        tally[cb["verdict"]][0] += 1
        change = ""
        if ca is not None:
            tally[ca["verdict"]][1] += 1
            if RANK[ca["verdict"]] < RANK[cb["verdict"]]:
                change = "**down**"
                down.append(cid)
            elif RANK[ca["verdict"]] > RANK[cb["verdict"]]:
                change = "up"
                up.append(cid)
        rows.append(f"| {cid} | {cell(cb)} | {cell(ca) if ca else '-'} | {change} |")
    return rows, {"up": up, "down": down, "tally": tally}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--names", default="before,after")
    a = ap.parse_args()
    nb, na = a.names.split(",", 1)
    rows, s = compare(
        json.loads(a.before.read_text())["claims"], json.loads(a.after.read_text())["claims"]
    )
    print(f"| claim | {nb} | {na} | change |\n|---|---|---|---|")
    print("\n".join(rows))
    t = s["tally"]
    print(
        f"\n{nb}: {t['pass'][0]} pass, {t['inconclusive'][0]} inconclusive, {t['fail'][0]} fail; "
        f"{na}: {t['pass'][1]} pass, {t['inconclusive'][1]} inconclusive, {t['fail'][1]} fail; "
        f"up: {', '.join(s['up']) or 'none'}; down: {', '.join(s['down']) or 'none'}"
    )


if __name__ == "__main__":
    main()
