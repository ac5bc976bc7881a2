"""Markdown tables from `lifelong_probe.py --json` records (issue 16's study pages).

Usage: python experiments/lifelong_tables.py FILE.jsonl [--per-seed] [--short OLD->NEW ...]
One row per record: collisions per 1000 in each tenth (median over its seeds), captures per 1000
in the last tenth (median), and how many seeds end above 5 collisions per 1000. `--per-seed`
adds each seed's collisions per tenth under its row. `--short OLD->NEW` replaces text in the labels.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from statistics import median


def table(records: list[dict], per_seed: bool, short: list[tuple[str, str]]) -> str:
    tenths = max(len(r["rows"][0]["collisions"]) for r in records)
    step = records[0]["tenth"] // 1000
    head = [f"{i * step}-{(i + 1) * step}k" for i in range(tenths)]
    out = [
        "| brain (seeds) | " + " | ".join(head) + " | captures / 1000, last tenth | "
        "seeds over 5 / 1000 in their last tenth |",
        "|---" * (tenths + 3) + "|",
    ]
    for r in records:
        label = r["label"].replace("brain.", "")
        for a, b in short:
            label = label.replace(a, b)
        rows = r["rows"]
        seeds = [row["seed"] for row in rows]
        span = f"{min(seeds)}-{max(seeds)}"
        coll = [median(row["collisions"][i] for row in rows) for i in range(tenths)]
        capt = median(row["captures"][-1] for row in rows)
        over = sum(row["collisions"][-1] > 5 for row in rows)
        cells = [f"{c:.1f}" for c in coll]
        out.append(
            f"| {label} ({span}) | " + " | ".join(cells) + f" | {capt:.2f} | {over} of "
            f"{len(rows)} |"
        )
        if per_seed:
            for row in rows:
                cells = [f"{c:.1f}" for c in row["collisions"]]
                out.append(
                    f"| &nbsp; seed {row['seed']} | " + " | ".join(cells) + f" | "
                    f"{row['captures'][-1]:.2f} | |"
                )
    return "\n".join(out)


def main() -> None:
    args = sys.argv[1:]
    per_seed = "--per-seed" in args
    short: list[tuple[str, str]] = []
    files = []
    it = iter(args)
    for a in it:
        if a == "--short":
            old, new = next(it).split("->", 1)
            short.append((old, new))
        elif a != "--per-seed":
            files.append(a)
    records = [json.loads(line) for f in files for line in Path(f).read_text().splitlines()]
    print(table(records, per_seed, short))


if __name__ == "__main__":
    main()
