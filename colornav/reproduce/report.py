"""The reproduction's report: `report.md` (one section per claim) and `claims.json`.

`claims.json` follows issue 5 exactly: `{"claims": [{"id", "statement", "metric", "value",
"ci_low", "ci_high", "threshold", "passed"}], "seeds", "colornav_version"}`; the literal
preset's claims go into `claims_literal.json` with the same schema.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from colornav import __version__
from colornav.reproduce.claims import APPROACH_RADII, TURN_MIN, Claim
from colornav.run import rundir
from colornav.store import atomic

PAPER = {
    "1": '"After several collisions (Fig. 6 (a)), the robot develops a more efficient trajectory '
    "(Fig. 6 (b)) where it drives suitably the vehicle inside large corridors ... Fig. 6(c) shows "
    'a trajectory with only two collisions."',
    "2": '"... evidence the generalization capacity for navigation in distinct environments."',
    "3": '"The robot needs touching two or three times each target until it reactively seeks '
    'them."',
    "4": '"... it learns to discriminate distinct classes of objects (attractive and '
    'repulsive)"; no colour is special.',
    "5": '"The trajectory exhibited at Fig. 7 (b) indicates that the robot behavior prioritises '
    'the closest object ... (d) ... indicates the preference for the closest object."',
    "6": '"... neuron models with inner dynamics provide the learning of spatial proximity '
    'concept, which makes possible ... prioritising the attractive closest objects."',
}

INTERPRET = {
    "1a": ("collisions fall as the paper's Fig. 6 a-c shows", "collisions do not fall enough"),
    "1b": ("the last pass is nearly collision-free", "the last pass still collides too often"),
    "1c": (
        "the robot keeps travelling, it does not avoid walls by circling",
        "coverage shrinks: the robot settles into a small loop",
    ),
    "2": ("avoidance transfers to unseen rooms", "avoidance does not transfer well enough"),
    "3a": (
        "seeking appears after a few contacts, as the paper reports",
        "seeking needs more contacts than the paper's two or three",
    ),
    "3b": (
        "the trained robot collects targets well above the control's rate",
        "captures do not reach 3x the control's",
    ),
    "4": (
        "the robot learned which hue to seek and which to avoid",
        "hue discrimination is weaker than required",
    ),
    "5": (
        "the robot prefers the nearer target / reaches the lone far target",
        "the preference or the reach is not reliable enough",
    ),
    "6a": (
        "without proximity learning claim 5 no longer holds (see the far-alone shares: a brain "
        "that reaches nothing has lost the seeking, not only the preference)",
        "the preference survives without proximity learning",
    ),
    "6a-distance": (
        "without u's distance in attraction the preference is lost: the proximity code carries it",
        "the preference survives without u's distance in attraction: the nearer target's "
        "larger image (more columns see it) carries it, not the proximity code",
    ),
    "6b": (
        "without colour learning discrimination is gone",
        "discrimination survives without colour learning",
    ),
}


def _fmt(x: float | None) -> str:
    if x is None or not math.isfinite(x):
        return "inf" if x is not None and x > 0 else "n/a"
    return f"{x:.3g}"


def _base(cid: str) -> str:
    return cid.split("-")[0]


def claims_json(claims: list[Claim], seeds: int) -> dict[str, Any]:

    return {
        "claims": [c.public() for c in claims],
        "seeds": seeds,
        "colornav_version": __version__,
    }


def _row(c: Claim) -> str:
    mark = "PASS" if c.passed else "**FAIL**"
    return (
        f"| {c.id} | {_fmt(c.value)} [{_fmt(c.ci_low)}, {_fmt(c.ci_high)}] | {c.direction} "
        f"{_fmt(c.threshold)} | {mark} |"
    )


def _section(c: Claim, figs: dict[str, Any], seeds: int) -> list[str]:
    good, bad = INTERPRET.get(c.id, INTERPRET.get(_base(c.id), ("holds", "does not hold")))
    lines = [
        f"### Claim {c.id}: {'PASS' if c.passed else 'FAIL'}",
        "",
        f"*Paper:* {PAPER.get(_base(c.id)[0], '')}",
        "",
        f"*Claim:* {c.statement}.",
        "",
        f"*Metric:* {c.metric}; {seeds} seeds.",
        "",
        f"*Result:* **{_fmt(c.value)}** (95% bootstrap interval {_fmt(c.ci_low)} to "
        f"{_fmt(c.ci_high)}), threshold {c.direction} {_fmt(c.threshold)}: "
        f"**{'PASS' if c.passed else 'FAIL'}**.",
        "",
    ]
    for k, v in c.extra.items():
        if isinstance(v, list) and v and isinstance(v[0], float):
            lines.append(
                f"- {k}: median {_fmt(float(np.median(v)))} (per seed: "
                f"{', '.join(_fmt(x) for x in v)})"
            )
        elif isinstance(v, dict):
            for kk, vv in v.items():
                lines.append(f"- {k} {kk}: share {_fmt(float(np.mean(vv)))}")
    lines.append(f"- per seed: {', '.join(_fmt(x) for x in c.per_seed)}")
    if math.isnan(c.value):
        verdict = (
            "not measurable: no seed produced the events this metric needs (for 6a: the "
            "ablated brain captured nothing in the two-target arrangements), so the claim "
            "counts as failed"
        )
    else:
        verdict = good if c.passed else bad
    lines += ["", f"*Interpretation:* {verdict}.", ""]
    fig = figs.get(c.id) or figs.get(_base(c.id))
    if fig:
        lines += [f"![claim {c.id}]({fig})", ""]
    scene = {"1": "corridors", "3": "targets", "4": "targets", "5": "spatial"}.get(c.id[0])
    traj = figs.get("trajectories", {}).get(scene or "")
    if traj:
        lines += [f"Trajectories of seed 0: ![{scene}]({traj})", ""]
    return lines


def write_report(
    out: Path,
    claims: dict[str, list[Claim]],
    records: dict[str, list[dict[str, Any]]],
    specs: dict[str, Any],
    figures: dict[str, Any],
    meta: dict[str, Any],
) -> Path:
    """Write claims.json, claims_literal.json and report.md into `out`; return report.md."""

    seeds = int(meta["seeds"])
    atomic.atomic_write_json(out / "claims.json", claims_json(claims["main"], seeds))
    if "literal" in claims:
        atomic.atomic_write_json(out / "claims_literal.json", claims_json(claims["literal"], seeds))
    git = rundir.git_revision() or {}
    main = claims["main"]
    passed = sum(c.passed for c in main)
    lines = [
        "# colornav reproduction report",
        "",
        f"colornav {__version__}, git {git.get('commit', 'unknown')}"
        f"{' (dirty)' if git.get('dirty') else ''}; written {rundir.timestamp()}.",
        f"Command: `colornav reproduce --seeds {seeds}{' --quick' if meta['quick'] else ''}"
        f"{'' if meta['preset'] == 'default' else ' --preset ' + meta['preset']}"
        f"{''.join(f' --set brain.{k}={v}' for k, v in meta.get('brain', {}).items())}`. "
        f"Wall time {meta['wall_s']:.0f} s for {meta['computed_jobs']} of {meta['jobs']} jobs "
        f"computed now (the others reused from an earlier run); {meta['cpu_s']:.0f} s of "
        "job time in all."
        + (
            f" The last run that computed jobs ({meta['last_compute']['at']}) took "
            f"{meta['last_compute']['wall_s']:.0f} s wall for "
            f"{meta['last_compute']['computed_jobs']} jobs."
            if meta.get("last_compute") and not meta["computed_jobs"]
            else ""
        ),
        "",
        f"**{passed} of {len(main)} claims pass** for the {meta['preset']} brain.",
        "",
    ]
    if meta["quick"]:
        lines += [
            "**Quick mode: every stage at a tenth of its length. The numbers below are a "
            "smoke test, not a reproduction.**",
            "",
        ]
    if meta["failed"]:
        lines += ["**Failed jobs:** " + "; ".join(meta["failed"]), ""]
    lines += ["| claim | median [95% CI] | threshold | verdict |", "|---|---|---|---|"]
    lines += [_row(c) for c in main]
    if "literal" in claims:
        lines += [
            "",
            "The literal preset (the paper's values, `--preset literal`) beside it:",
            "",
            "| claim | default | literal |",
            "|---|---|---|",
        ]
        lit = {c.id: c for c in claims["literal"]}
        for c in main:
            lc = lit.get(c.id)
            if lc is not None:
                lines.append(
                    f"| {c.id} | {_fmt(c.value)} {'PASS' if c.passed else 'FAIL'} | "
                    f"{_fmt(lc.value)} [{_fmt(lc.ci_low)}, {_fmt(lc.ci_high)}] "
                    f"{'PASS' if lc.passed else 'FAIL'} |"
                )
    lines += ["", "## Setup", ""] + _setup(specs, meta)
    lines += ["", "## Claims", ""]
    for c in main:
        lines += _section(c, figures, seeds)
    if "trajectories" in figures:
        lines += ["## Trajectories (seed 0)", ""]
        for key in ("corridors", "targets", "spatial", "spatial-control"):
            if key in figures["trajectories"]:
                lines += [f"![{key}]({figures['trajectories'][key]})", ""]
    path = out / "report.md"
    atomic.atomic_write_text(path, "\n".join(lines) + "\n")
    return path


def _setup(specs: dict[str, Any], meta: dict[str, Any]) -> list[str]:
    lines = [
        "- **Protocol** (per variant and seed, `colornav.reproduce.protocol`): a fresh brain (the "
        "same initial weights `colornav train` uses for that seed) learns online through the "
        "training curriculum, pass after pass. Then it is tested with learning off, one pass "
        "per test stage.",
        "- **Control**: the untrained brain of the same seed (the weights training starts "
        "from), tested with learning off: only the innate reflexes act (with u(0) = 0 its AR "
        "and RR never fire, so it drives straight between contacts).",
        "- **Contacts** are contact episodes: collisions (repulsive) and captures (attractive; a "
        "touched target is collected at once). Ratios of counts use one pseudo-event on each "
        "side, (a + 1) / (b + 1), which shrinks them towards 1 (conservative); in claims 4 "
        "and 6b a seed whose brain touches nothing in the test counts as 1 x the control (no "
        "evidence either way). With u(0) = 0 "
        "(default preset) the control "
        "is the same for every seed: its random initial weights never act (AR and RR stay "
        "below threshold), so only the trained brain varies over seeds.",
        f"- **Reactive capture**: in the contact-free stretch before the capture (after the "
        f"reflex turn following the previous contact), the final run of iterations with the "
        f"target within sensor range; the robot was at least {APPROACH_RADII:g} robot radii "
        f"from the target's surface in it, and its heading turned towards the target by at "
        f"least {TURN_MIN:g} degrees in total (each turn signed by the target's side), counting "
        "only iterations in which an AR neuron of a column looking towards the target (within "
        "12 degrees of its bearing) was active, so that turns made to avoid walls are not "
        "taken for seeking. "
        "'Attractive contacts before seeking' counts captures before the first reactive one.",
        "- **Intervals**: median over seeds (share of seeds for claim 5, of (seed, "
        "arrangement) pairs for 6a) with a 95% "
        "percentile bootstrap interval over seeds (4000 resamples, seeded Generator).",
        f"- **Stage repeats in training**: {meta['repeats']} (others as in the scenario files).",
        "- **Variants**: " + "; ".join(f"`{k}`: {v}" for k, v in meta["variants"].items()),
    ]
    for name, spec in specs.items():
        lines.append(
            f"- `{name}` brain block: `{spec['brain']}`; tests: {', '.join(spec['tests'])}"
        )
    return lines
