"""The reproduction's report: `report.md` (one section per claim) and `claims.json`.

`claims.json`: `{"claims": [...], "seeds", "seed_set", "seed_list", "protocol": {"path",
"sha256"}, "quick", "iterations_scale", "protocol_size", "git": {"commit", "dirty"},
"colornav_version"}`, and "size_note" when the stages were not at the protocol's length. Each
claim has issue 5's keys ("id", "statement", "metric", "value", "ci_low", "ci_high", "threshold",
"passed") and issue 15's: "direction", "verdict" (pass / fail / inconclusive by the interval;
"passed" is kept, true exactly when the verdict is pass), "nulls" and "references" (`{"name",
"label", "value", "ci_low", "ci_high", "verdict", "paired_test", "p"}`), and the protocol's
"group", "paper", "variant", "test" and "seeds". The literal preset's claims go into
`claims_literal.json`.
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

INTERPRET = {
    "1a": ("collisions fall as the paper's Fig. 6 a-c shows", "collisions do not fall enough"),
    "1b": ("the last pass is nearly collision-free", "the last pass still collides too often"),
    "1c": (
        "the robot keeps travelling, neither circling in place nor bouncing off walls",
        "little contact-free travel: the robot circles in place or bounces off the walls",
    ),
    "2": (
        "avoidance transfers to unseen rooms, and the robot still gets around in them",
        "avoidance does not transfer well enough, or the robot avoids by going nowhere",
    ),
    "3a": (
        "seeking appears after a few contacts with each target, as the paper reports",
        "most targets are not sought (the target steering the robot) within the training's "
        "contacts with them",
    ),
    "3b": (
        "once it sees a target the trained robot takes it well faster than the control",
        "a seen target is not taken 3x faster than by the control",
    ),
    "4": (
        "among identical discs the robot approaches the attractive hue, and follows the hue when "
        "the meanings are swapped at test time",
        "approach by hue alone is weaker than required (or the robot approaches no disc)",
    ),
    "5": (
        "the robot prefers the nearer target / reaches the lone far target",
        "the preference or the reach is not reliable enough",
    ),
    "6a": (
        "without the proximity in attraction the ablated brain still captures, but no longer "
        "the nearer target first (far image at least as large as the near one's)",
        "the nearer-first preference survives without the proximity in attraction",
    ),
    "6a-distance": (
        "without u's distance in attraction the preference is lost: the proximity code carries it",
        "the preference survives without u's distance in attraction: the nearer target's "
        "larger image (more columns see it) carries it, not the proximity code",
    ),
    "6b": (
        "without colour learning the robot still approaches discs, of either hue alike",
        "discrimination survives without colour learning, or the ablated robot approaches no "
        "disc (nothing to judge)",
    ),
    # issue 15, item 5: every held-out claim ("heldout-...")
    "heldout": (
        "the behaviour appears in the held-out world too, not only after the shipped curriculum",
        "the behaviour does not appear reliably enough in the held-out world",
    ),
}


def _fmt(x: float | None) -> str:
    if x is None or not math.isfinite(x):
        return "inf" if x is not None and x > 0 else "n/a"
    return f"{x:.3g}"


def _base(cid: str) -> str:
    return cid.split("-")[0]


def claims_json(claims: list[Claim], meta: dict[str, Any]) -> dict[str, Any]:
    git = meta.get("git") or {}
    return {
        "claims": [c.public() for c in claims],
        "seeds": int(meta["seeds"]),
        "seed_set": meta.get("seed_set"),
        "seed_list": meta.get("seed_list"),
        "protocol": meta.get("protocol"),
        # The stage lengths against the protocol's: anything but 1 (--quick, --iterations-scale)
        # is not the protocol's size, and says so here as well as in the report.
        "quick": bool(meta.get("quick")),
        "iterations_scale": float(meta.get("iterations_scale", 1.0)),
        "protocol_size": _scale(meta) == 1.0,
        **({"size_note": _size_note(meta)} if _scale(meta) != 1.0 else {}),
        "git": {"commit": git.get("commit"), "dirty": git.get("dirty")},
        "colornav_version": __version__,
    }


def _scale(meta: dict[str, Any]) -> float:
    """Every stage's length against the protocol's (older folders' meta: from --quick alone)."""
    return float(meta.get("scale", 0.1 if meta.get("quick") else 1.0))


def _size_note(meta: dict[str, Any]) -> str:
    """Why a run at another scale is no reproduction, for claims.json and the report."""
    how = " ".join([*(["--quick"] if meta.get("quick") else []), *_scale_flag(meta)])
    return (
        f"{'quick mode, ' if meta.get('quick') else ''}not the protocol's size: every stage at "
        f"{_scale(meta):g} of its length ({how}; the spatial tests at full length); a smoke "
        "test, not a reproduction"
    )


def _scale_flag(meta: dict[str, Any]) -> list[str]:
    scale = float(meta.get("iterations_scale", 1.0))
    return [] if scale == 1.0 else [f"--iterations-scale {scale:g}"]


MARK = {"pass": "PASS", "fail": "**FAIL**", "inconclusive": "*inconclusive*"}


def _ci(x: Any) -> str:
    return f"{_fmt(x.value)} [{_fmt(x.ci_low)}, {_fmt(x.ci_high)}]"


def _nulls_cell(c: Claim) -> str:
    """The nulls in one table cell grouped by verdict, those that pass first and in bold (the
    metric cannot tell them apart): with six or seven nulls a claim's row stays readable."""
    groups = []
    for verdict_ in ("pass", "inconclusive", "fail"):
        names = [f"{n.name} {_ci(n)}" for n in c.nulls if n.verdict == verdict_]
        if names:
            text = f"{verdict_}: {'; '.join(names)}"
            groups.append(f"**{text}**" if verdict_ == "pass" else text)
    return " · ".join(groups) if groups else "-"


def _row(c: Claim) -> str:
    return (
        f"| {c.id} | {_ci(c)} | {c.direction} {_fmt(c.threshold)} | {MARK[c.verdict]} | "
        f"{_nulls_cell(c)} |"
    )


def _section(c: Claim, figs: dict[str, Any], seeds: int) -> list[str]:
    good, bad = INTERPRET.get(c.id, INTERPRET.get(_base(c.id), ("holds", "does not hold")))
    lines = [
        f"### Claim {c.id}: {c.verdict.upper()}",
        "",
        f"*Paper:* {c.info.get('paper', '')}",
        "",
        f"*Claim:* {c.statement}.",
        "",
        f"*Metric:* {c.metric}; {seeds} seeds.",
        "",
        f"*Result:* **{_fmt(c.value)}** (95% bootstrap interval {_fmt(c.ci_low)} to "
        f"{_fmt(c.ci_high)}), threshold {c.direction} {_fmt(c.threshold)}: "
        f"**{c.verdict.upper()}** (pass: the whole interval on the claim's side; fail: wholly "
        "on the other side; otherwise inconclusive).",
        "",
    ]
    ablation = any(r.name == "main" for r in c.references)  # null_passes' reading
    for kind, rows in (("Null", c.nulls), ("Reference", c.references)):
        for n in rows:
            warn = ""
            if kind == "Null" and n.verdict == "pass":
                warn = (
                    " (an ablation claim passes when the ability is gone: a null at chance "
                    "passes it)"
                    if ablation
                    else " — **a null passes: this metric cannot tell the ability apart**"
                )
            lines.append(
                f"- {kind} `{n.name}` ({n.label}): {_ci(n)}, {n.verdict}; paired "
                f"{n.test} p = {_fmt(n.p)}{warn}"
            )
    if c.nulls or c.references:
        lines.append("")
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
            "is inconclusive"
        )
    elif c.verdict == "inconclusive":
        verdict = (
            "the interval straddles the threshold: more seeds, or a sharper metric, are "
            f"needed (point estimate: {good if c.value_side() else bad})"
        )
    else:
        verdict = good if c.passed else bad
    if null_passes(c):
        verdict += (
            "; but a null that lacks the ability meets the threshold too, so the metric does "
            "not measure the named ability"
        )
    lines += ["", f"*Interpretation:* {verdict}.", ""]
    fig = figs.get(c.id) or figs.get(_base(c.id))
    if fig:
        lines += [f"![claim {c.id}]({fig})", ""]
    scene = {"1": "corridors", "3": "targets", "4": "targets", "5": "spatial"}.get(c.id[0])
    traj = figs.get("trajectories", {}).get(scene or "")
    if traj:
        lines += [
            f"Trajectories of the median seed ({figs.get('median_seed')}): ![{scene}]({traj})",
            "",
        ]
    return lines


def null_passes(c: Claim) -> bool:
    """Whether a null meets the claim's threshold: the metric cannot tell the ability apart.

    Not for an ablation claim (the intact `main` brain is among its references): it passes when
    the ability is gone, so a null passing it is the expected reading of chance.
    """
    if any(r.name == "main" for r in c.references):
        return False
    return any(n.verdict == "pass" for n in c.nulls)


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
    git = rundir.git_revision() or {}
    meta = {**meta, "git": git}
    atomic.atomic_write_json(out / "claims.json", claims_json(claims["main"], meta))
    if "literal" in claims:
        atomic.atomic_write_json(out / "claims_literal.json", claims_json(claims["literal"], meta))
    main = claims["main"]
    counts = {v: sum(c.verdict == v for c in main) for v in ("pass", "inconclusive", "fail")}
    broken = [c.id for c in main if null_passes(c)]
    proto = meta.get("protocol") or {}
    lines = [
        "# colornav reproduction report",
        "",
        f"colornav {__version__}, git {git.get('commit', 'unknown')}"
        f"{' (dirty)' if git.get('dirty') else ''}; written {rundir.timestamp()}.",
        f"Command: `colornav reproduce --seeds {meta.get('seeds_arg', seeds)}"
        f"{' --quick' if meta['quick'] else ''}"
        f"{''.join(' ' + f for f in _scale_flag(meta))}"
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
        f"Seeds: {meta.get('seed_set', seeds)} ({seeds} seeds: "
        f"{_seed_span(meta.get('seed_list') or [])}); protocol `{proto.get('path')}` "
        f"(sha256 {str(proto.get('sha256'))[:12]}).",
        "",
        f"**{counts['pass']} of {len(main)} claims pass, {counts['inconclusive']} are "
        f"inconclusive, {counts['fail']} fail** for the {meta['preset']} brain (by the 95% "
        "interval).",
        "",
    ]
    if broken:
        lines += [
            f"**A null passes in {len(broken)} claim(s): {', '.join(broken)}.** A brain that "
            "lacks the ability meets the threshold: these metrics cannot tell the ability "
            "apart, whatever the trained brain's verdict.",
            "",
        ]
    if meta.get("seed_set", "confirmation") != "confirmation":
        lines += [
            f"**Development run** (seeds {meta.get('seed_set')}): not the protocol's "
            "confirmation seeds; verdicts to choose by, not to report.",
            "",
        ]
    if _scale(meta) != 1.0:
        note = _size_note(meta)
        lines += [f"**{note[0].upper()}{note[1:]}.**", ""]
    if meta["failed"]:
        lines += ["**Failed jobs:** " + "; ".join(meta["failed"]), ""]
    lines += [
        "| claim | median [95% CI] | threshold | verdict | nulls [95% CI] |",
        "|---|---|---|---|---|",
    ]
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
                    f"| {c.id} | {_fmt(c.value)} {MARK[c.verdict]} | {_ci(lc)} {MARK[lc.verdict]} |"
                )
    lines += ["", "## Setup", ""] + _setup(specs, meta)
    lines += ["", "## Claims", ""]
    for c in main:
        lines += _section(c, figures, seeds)
    lines += _figure_sections(figures)
    path = out / "report.md"
    atomic.atomic_write_text(path, "\n".join(lines) + "\n")
    return path


def _figure_sections(figures: dict[str, Any]) -> list[str]:
    """Learning curves, the median seed's trajectories and the six-seed gallery."""
    lines: list[str] = []
    if "learning_curves" in figures:
        lines += [
            "## Learning curves",
            "",
            "Collisions and captures per 1000 iterations in each training pass (learning on): "
            "the median over seeds, the interquartile band and the 5-95% band of seeds.",
            "",
            f"![learning curves]({figures['learning_curves']})",
            "",
        ]
    if "trajectories" in figures:
        lines += [
            f"## Trajectories (median seed {figures.get('median_seed')})",
            "",
            "The median seed of the main variant when the seeds are ordered by the last "
            "corridor pass's collisions per 1000 iterations, then by the targets test's "
            "captures (`colornav.reproduce.figures.rank_seeds`).",
            "",
        ]
        for key in ("corridors", "targets", "spatial", "spatial-control"):
            if key in figures["trajectories"]:
                lines += [f"![{key}]({figures['trajectories'][key]})", ""]
    if "lifelong" in figures:
        lines += [
            "## Lifelong learning",
            "",
            "A fresh brain learning on throughout walks the lifelong world's curriculum again "
            "and again (claims L1-L3); beside it the untrained control and the brain after the "
            "protocol's training, both learning off, the random walk and the Braitenberg "
            "reference (`colornav.reproduce.lifelong`: the agents that do not learn are "
            "assembled from one walk of the curriculum, exact for the deterministic ones; the "
            "random walk's reuse of its passes understates its pass-to-pass variation).",
            "",
            f"![lifelong]({figures['lifelong']})",
            "",
        ]
    gallery = figures.get("gallery") or {}
    if gallery:
        lines += [
            "## Gallery: six seeds, best to worst",
            "",
            "Six seeds spread evenly over the same order (best and worst included), so that "
            "no single seed stands for the run.",
            "",
        ]
        for key in ("gallery-corridors", "gallery-targets"):
            if key in gallery:
                lines += [f"![{key}]({gallery[key]})", ""]
    return lines


def _seed_span(seeds: list[int]) -> str:
    if not seeds:
        return "none"
    if seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ", ".join(str(s) for s in seeds)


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
        "side, (a + 1) / (b + 1), which shrinks them towards 1 (conservative). Claims 4, "
        "4-inverted and 6b compare P(approach | in view) of the two classes of identical "
        "discs in hue-only.yaml (approached: touched after it was seen); a seed that "
        "approached none scores against the claim, so touching nothing can pass neither. "
        "With u(0) = 0 "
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
        "- **Motion metrics** (colornav/reproduce/metrics_motion.py): claim 1c's travel is the "
        "mean over windows of 20 robot radii driven of displacement / path length, 0 for a "
        "window holding a contact; claim 2 counts a seed whose brain visits fewer than half "
        "the control's cells as no better than the control; claim 3a counts per target the "
        "captures before its first sought one (from first sight, contact-free, a target "
        "straight driving would have missed, turned towards beyond the robot's habitual "
        "turn, and caused by the target: replayed without it, the same driver does not get "
        "to its place; a seed sought at its very first capture scores inf); claim 3b is "
        "the control's restricted mean time from first sight to capture over the trained "
        "brain's (Kaplan-Meier, uncaptured targets censored).",
        "- **Intervals and verdicts**: median over seeds (for 5, 6a and 6a-distance the "
        "pooled share of (seed, arrangement) outcomes, a seed's arrangements resampled "
        "together) with a 95% percentile bootstrap interval over seeds "
        "(`scipy.stats.bootstrap`, the protocol's resamples and seeded Generator). A claim "
        "passes when the whole interval lies on its side of the threshold, fails when it lies "
        "wholly on the other side, and is inconclusive otherwise.",
        "- **Nulls**: each claim's metric measured, with the same statistic and rule, on brains "
        "that lack the ability (the protocol's `nulls`: the untrained control, the ablations, "
        "the literal preset); paired by seed with the claim's values (Wilcoxon signed-rank; "
        "exact McNemar for 0/1 outcomes).",
        f"- **Stage repeats in training**: {meta['repeats']} (others as in the scenario files).",
        "- **Variants**: " + "; ".join(f"`{k}`: {v}" for k, v in meta["variants"].items()),
    ]
    for name, spec in specs.items():
        lines.append(
            f"- `{name}` brain block: `{spec['brain']}`; tests: {', '.join(spec['tests'])}"
        )
    return lines
