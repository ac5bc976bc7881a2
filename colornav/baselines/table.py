"""The comparison table of a baseline run (a markdown table, as printed and as in the docs)."""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from typing import Any


def _rate(cell: Mapping[str, Any]) -> str:
    med, lo, hi = cell.get("median"), cell.get("min"), cell.get("max")
    if med is None:
        return "n/a"
    return f"{med:.1f} [{lo:.1f}-{hi:.1f}]" if lo != hi else f"{med:.1f}"


def _steps(cell: Mapping[str, Any], reached: int, seeds: int) -> str:
    med = cell.get("median")
    head = "not reached" if med is None else f"{med:,.0f}"
    return f"{head} ({reached}/{seeds})"


def format_table(summary: Mapping[str, Any]) -> str:
    """Markdown table of `summary.json`: final rates (median [lowest-highest seed]) and the
    experience needed to reach each target rate (median over seeds; seeds that reached it)."""
    t = summary["targets"]
    has_targets = bool(summary.get("has_targets"))
    head = [
        "agent",
        "seeds",
        "final collisions / 1000",
        "final captures / 1000",
        f"experience to <= {t['collisions_per_1000']:g} coll. / 1000",
        "coll. / 1000 after it",
    ]
    if has_targets:
        head.append(f"experience to >= {t['captures_per_1000']:g} capt. / 1000")
        head.append("capt. / 1000 after it")
    k = int(t.get("windows", 1))
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for agent in summary["agents"]:
        a = summary["by_agent"][agent]
        n = int(a["seeds"])
        cells = [
            agent,
            str(n),
            _rate(a["final_collisions_per_1000"]),
            _rate(a["final_captures_per_1000"]) if has_targets else "n/a (no targets)",
            _steps(a["steps_to_collision_target"], a["steps_to_collision_target_reached"], n),
            _rate(a.get("collisions_after_collision_target", {})),
        ]
        if has_targets:
            cells.append(
                _steps(a["steps_to_capture_target"], a["steps_to_capture_target_reached"], n)
            )
            cells.append(_rate(a.get("captures_after_capture_target", {})))
        lines.append("| " + " | ".join(cells) + " |")
    window = summary.get("window")
    lines.append("")
    lines.append(
        f"final: the last 20% of the experience; experience to a rate: the first {k} consecutive "
        f"windows of {window} it. at that rate (median over seeds; seeds that reached it); "
        "after it: the rate over the rest of the experience of the seeds that reached it"
    )
    return "\n".join(lines)


def format_blocks(summary: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], size: int) -> str:
    """Markdown table of collisions (and captures) per 1000 iterations in consecutive blocks
    of `size` steps of experience: per agent, the median over seeds of each seed's pooled rate."""
    has_targets = bool(summary.get("has_targets"))
    total = max(int(r["step"]) for r in rows)
    edges = list(range(0, total, size))
    head = ["agent"] + [f"{a / 1000:g}-{min(a + size, total) / 1000:g}k" for a in edges]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for agent in summary["agents"]:
        by_seed: dict[str, list[Mapping[str, Any]]] = {}
        for r in rows:
            if r["agent"] == agent:
                by_seed.setdefault(str(r["seed"]), []).append(r)
        cells = [agent]
        for a in edges:
            rates: dict[str, list[float]] = {"collisions": [], "captures": []}
            for curve in by_seed.values():
                inside = [r for r in curve if a < int(r["step"]) <= a + size]
                its = sum(int(r["iterations"]) for r in inside)
                for what, got in rates.items():
                    if its:
                        got.append(1000.0 * sum(int(r[what]) for r in inside) / its)
            cell = f"{statistics.median(rates['collisions']):.1f}" if rates["collisions"] else ""
            if has_targets and rates["captures"]:
                cell += f" / {statistics.median(rates['captures']):.1f}"
            cells.append(cell)
        lines.append("| " + " | ".join(cells) + " |")
    what = "collisions / captures" if has_targets else "collisions"
    lines.append("")
    lines.append(
        f"{what} per 1000 it. in blocks of {size} steps of experience (median over seeds; "
        "a window is counted in the block it ends in)"
    )
    return "\n".join(lines)
