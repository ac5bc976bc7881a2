"""The comparison table of a baseline run (a markdown table, as printed and as in the docs)."""

from __future__ import annotations

from collections.abc import Mapping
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
    ]
    if has_targets:
        head.append(f"experience to >= {t['captures_per_1000']:g} capt. / 1000")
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
        ]
        if has_targets:
            cells.append(
                _steps(a["steps_to_capture_target"], a["steps_to_capture_target_reached"], n)
            )
        lines.append("| " + " | ".join(cells) + " |")
    window = summary.get("window")
    lines.append("")
    lines.append(
        f"final: the last 20% of the experience; experience to a rate: the first {k} consecutive "
        f"windows of {window} it. at that rate (median over seeds; seeds that reached it)"
    )
    return "\n".join(lines)
