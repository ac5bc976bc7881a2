"""`colornav audit`: what each model decision (docs/model.md, D1-D32) does to the outcomes.

Every decision whose default departs from the paper's literal reading owns fields of
`BrainParams` that `PRESETS["literal"]` sets (`DECISIONS` maps each decision to its fields; the
test suite fails when a literal field has no decision). For each such decision two brains are
run over the seeds, as ordinary reproduce jobs through the sweep engine:

- **left out**: the default brain with the decision's fields at their literal values, compared
  with the default brain (the reproduction's `main` variant);
- **added alone**: the literal brain with the decision's fields at their default values,
  compared with the literal brain (the reproduction's `literal` variant).

Each comparison is paired by seed (`colornav.reproduce.outcomes.paired`: Wilcoxon signed-rank,
median difference with a bootstrap interval) on the fixed outcomes of
`colornav.reproduce.outcomes.OUTCOMES`. A decision with no field of its own, or whose literal
value equals its default, is listed as not auditable; one whose toggles change nothing
detectable in either direction is a candidate to drop.

OUT holds `runs/` (the jobs: resumable, shared with `colornav reproduce` for the two baselines),
`audit.json` (every number, per seed too), `audit.csv`, `audit.md`, `command.txt`, `config.json`.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import time
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from colornav.brain.params import PRESETS, BrainParams, preset_params
from colornav.reproduce.outcomes import (
    MIN_SEEDS,
    NAMES,
    OUTCOMES,
    Paired,
    Sweep,
    detected,
    fmt,
    json_safe,
    paired,
    run_variants,
    same_behaviour,
    series,
    write_run_files,
)
from colornav.reproduce.plan import load_protocol, resolve_seeds
from colornav.reproduce.study import Variant, variants
from colornav.store import atomic


class Decision(NamedTuple):
    id: str
    title: str
    fields: tuple[str, ...]  # the BrainParams fields it decides that PRESETS["literal"] sets
    mechanism: bool  # changes the paper's mechanism (a rule added or replaced), not a value


# docs/model.md's decisions table. `mechanism`: the table's "yes" rows, plus D26 (issue 15: a
# lower attraction threshold makes attraction act from afar, which the paper's single phi does
# not). D10 and D23 share pi_map_rate: D23 is the current decision (D10 is superseded).
DECISIONS: tuple[Decision, ...] = (
    Decision("D1", "column wiring", (), False),
    Decision("D2", "distance normalisation", (), False),
    Decision("D3", "'nothing seen' hue", ("no_hue_value",), False),
    Decision("D4", "actuator directions", ("directions",), True),
    Decision("D5", "(7) with every y_j = 0", (), False),
    Decision("D6", "silent CI columns", ("ci_silent",), True),
    Decision("D7", "CI winner in reasoning: accepted", ("ci_reasoning",), True),
    Decision("D8", "acceptance details of (11)-(12)", (), False),
    Decision("D9", "u(0) = 0", ("u0",), False),
    Decision("D10", "PI map self-organisation (superseded by D23)", (), False),
    Decision("D11", "credit assignment of (14)", ("repel_credit", "attract_credit"), True),
    Decision("D12", "teacher directions of (14)", ("attract_target", "repel_target"), False),
    Decision("D13", "reflex hysteresis (dropped: the default is the paper's)", (), False),
    Decision("D14", "AR/RR outputs entering (14)", ("actuator_inputs",), False),
    Decision("D15", "initial actuator weights", ("actuator_init_max",), False),
    Decision("D16", "separate AR and RR thresholds (values: D25, D26)", (), False),
    Decision("D17", "colour learning beyond the contact column", ("colour_learning",), True),
    Decision("D18", "numerical guards", (), False),
    Decision("D19", "ablation switch (off by default)", (), False),
    Decision("D20", "CI input of unseen sensors (off by default)", (), False),
    Decision("D21", "corridor curriculum (a scenario)", (), False),
    Decision("D22", "attractive contact learns from the previous input", ("capture_input",), False),
    Decision("D23", "PI map only at contacts", ("pi_map_rate",), False),
    Decision("D24", "RR inhibits its column's AR", ("ar_rr",), True),
    Decision("D25", "RR threshold phi_rr", ("phi_rr",), False),
    Decision("D26", "AR threshold phi_ar", ("phi_ar",), True),
    Decision("D27", "(number never assigned)", (), False),
    Decision("D28", "claim 6a's ablations (a measurement)", (), False),
    Decision("D29", "synaptic budget (off by default)", (), False),
    Decision("D30", "lessons per run of repulsive contacts", ("contact_run_lessons",), True),
    Decision("D31", "surprise-gated learning (off by default)", (), False),
    Decision("D32", "heterosynaptic depression of u (off by default)", (), False),
)
DIRECTIONS = ("left_out", "added")
QUIET = (
    "identical behaviour",
    "identical outcomes",
    "none detected",
)  # candidates to drop  # left out of the default / added alone to literal


def field_map() -> dict[str, str]:
    """{literal field: decision id}; raises if a field is claimed twice."""
    out: dict[str, str] = {}
    for d in DECISIONS:
        for f in d.fields:
            if f in out:
                raise ValueError(f"{f} is decided by both {out[f]} and {d.id}")
            out[f] = d.id
    return out


def uncovered() -> list[str]:
    """Fields that PRESETS["literal"] sets but no decision owns (must be empty)."""
    owned = field_map()
    return [f for f in PRESETS["literal"] if f not in owned]


def toggles(d: Decision) -> dict[str, dict[str, Any]]:
    """{direction: brain block} of a decision: its fields at literal values on the default,
    at default values on the literal; a direction that resolves to its baseline is left out."""
    lit, dflt = PRESETS["literal"], BrainParams.model_fields
    blocks = {
        "left_out": {"preset": "default", **{f: lit[f] for f in d.fields}},
        "added": {"preset": "literal", **{f: dflt[f].default for f in d.fields}},
    }
    out = {}
    for direction, block in blocks.items():
        preset = str(block["preset"])
        fields = {k: v for k, v in block.items() if k != "preset"}
        if fields and preset_params(preset, **fields) != preset_params(preset):
            out[direction] = block
    return out


def _variants(which: list[Decision], protocol: Path | None) -> tuple[list[Variant], dict[str, Any]]:
    plan = load_protocol(protocol) if protocol is not None else load_protocol()
    base = {v.name: v for v in variants("default", None, plan)}
    if "main" not in base or "literal" not in base:
        raise ValueError(f"{plan.path}: the audit needs the variants main and literal")
    main, literal = base["main"], base["literal"]
    out = [main, literal]
    for d in which:
        for direction, block in toggles(d).items():
            v = literal if direction == "added" else main
            out.append(
                dataclasses.replace(
                    v,
                    name=f"audit-{d.id}-{direction}",
                    label=f"{d.id} {direction.replace('_', ' ')}",
                    brain=block,
                )
            )
    return out, {"path": plan.path, "sha256": plan.sha256, "plan": plan}


def select(only: str | None) -> list[Decision]:
    """The decisions named in `only` ("D17,D24"; None: all)."""
    if not only:
        return list(DECISIONS)
    ids = [s.strip().upper() for s in only.split(",") if s.strip()]
    known = {d.id: d for d in DECISIONS}
    bad = [i for i in ids if i not in known]
    if bad:
        raise ValueError(f"--only {only}: unknown decision {bad[0]} (D1..D32)")
    return [known[i] for i in ids]


def _verdict(cmp: dict[str, dict[str, Paired]], same: dict[str, bool]) -> str:
    if not cmp:
        return "not auditable"
    if all(same.values()):
        return "identical behaviour"  # every pass of every seed, not only the outcomes
    if all(p.identical for per in cmp.values() for p in per.values()):
        return "identical outcomes"
    hits = sorted({o for per in cmp.values() for o, p in per.items() if detected(p)})
    if hits:
        return "effect: " + ", ".join(hits)
    # below MIN_SEEDS pairs `detected` is False whatever the differences: "none detected"
    # would list every decision as a candidate to drop
    if any(p.n < MIN_SEEDS for per in cmp.values() for p in per.values() if not p.identical):
        return f"too few seeds (< {MIN_SEEDS})"
    return "none detected"


def audit(
    seeds: str = "6",
    out: Path = Path("results/audit"),
    quick: bool = False,
    how: Sweep = Sweep(),
    only: str | None = None,
    protocol: Path | None = None,
    command: str = "colornav audit",
) -> Path:
    """Run (or resume) the decision audit; returns OUT/audit.md."""
    missing = uncovered()
    if missing:  # a new literal field needs its row in DECISIONS (and in docs/model.md)
        raise ValueError(f"PRESETS['literal'] field {missing[0]} belongs to no decision")
    which = select(only)
    vs, proto = _variants(which, protocol)
    label, seed_list = resolve_seeds(str(seeds), proto.pop("plan"))
    out.mkdir(parents=True, exist_ok=True)
    write_run_files(
        out,
        command,
        {
            "tool": "audit",
            "seeds": seed_list,
            "seed_set": label,
            "quick": quick,
            "decisions": [d.id for d in which],
            "protocol": proto,
        },
    )
    t0 = time.perf_counter()
    table, info = run_variants(vs, seed_list, out, quick, how)
    wall = time.perf_counter() - t0
    rows: list[dict[str, Any]] = []
    for d in which:
        cmp: dict[str, dict[str, Paired]] = {}
        same: dict[str, bool] = {}
        for direction in toggles(d):
            base = "literal" if direction == "added" else "main"
            mine = table.get(f"audit-{d.id}-{direction}", {})
            same[direction] = same_behaviour(table.get(base, {}), mine, seed_list)
            cmp[direction] = {
                o: paired(series(table.get(base, {}), seed_list, o), series(mine, seed_list, o))
                for o in NAMES
            }
        rows.append(
            {
                "id": d.id,
                "title": d.title,
                "fields": list(d.fields),
                "mechanism": d.mechanism,
                "verdict": _verdict(cmp, same),
                "identical_behaviour": same,
                "comparisons": {
                    k: {o: p._asdict() for o, p in per.items()} for k, per in cmp.items()
                },
            }
        )
    per_seed = {name: {str(s): vals for s, vals in sorted(t.items())} for name, t in table.items()}
    data = {
        "seeds": seed_list,
        "seed_set": label,
        "quick": quick,
        "outcomes": [dataclasses.asdict(o) for o in OUTCOMES],
        "decisions": rows,
        "per_seed": per_seed,
        "wall_s": wall,
        **info,
    }
    atomic.atomic_write_json(out / "audit.json", json_safe(data))
    atomic.atomic_write_text(out / "audit.csv", _csv(rows))
    path = out / "audit.md"
    atomic.atomic_write_text(path, audit_markdown(data))
    return path


def _csv(rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    keys = ["n", "base", "other", "diff", "ci_low", "ci_high", "p", "identical"]
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["decision", "mechanism", "direction", "outcome", *keys])
    for r in rows:
        for direction, per in r["comparisons"].items():
            for o, p in per.items():
                w.writerow([r["id"], r["mechanism"], direction, o, *(p[k] for k in keys)])
    return buf.getvalue()


def _cell(p: dict[str, Any]) -> str:
    if p["identical"]:
        return "="
    star = " **\\***" if detected(Paired(**p)) else ""
    return f"{fmt(p['diff'])} [{fmt(p['ci_low'])}, {fmt(p['ci_high'])}] p={fmt(p['p'])}{star}"


def audit_markdown(data: dict[str, Any]) -> str:
    """The audit's tables: one row per decision and direction, one column per outcome."""
    seeds = data["seeds"]
    lines = [
        "# Decision audit",
        "",
        f"Seeds: {data['seed_set']} ({len(seeds)} seed{'s' * (len(seeds) != 1)}: "
        f"{', '.join(map(str, seeds))})"
        + ("; **quick mode** (stages at a tenth of their length)" if data["quick"] else "")
        + f". {data['computed_jobs']} of {data['jobs']} jobs computed now, "
        f"{data['wall_s']:.0f} s wall; median CPU per job "
        f"{fmt(data.get('cpu_s_per_job_median', float('nan')))} s, "
        f"{data.get('cpu_s_total', float('nan')):.0f} CPU s over the "
        f"{data.get('cpu_s_measured_jobs', 0)} jobs that record it.",
        "",
        "Each cell: the median over seeds of the per-seed difference (toggled brain minus its "
        "baseline) with its 95% percentile bootstrap interval and the Wilcoxon signed-rank p; "
        "**\\*** marks an interval that excludes 0; `=` every seed identical. "
        "*left out*: the default brain with the decision's fields at their literal values, "
        "against the default. *added*: the literal brain with the decision's fields at their "
        "default values, against the literal brain. **M**: the decision changes the paper's "
        "mechanism (a rule added or replaced), not only a value.",
        "",
    ]
    outs = data["outcomes"]
    head = "| D | decision | fields | M | direction | " + " | ".join(o["label"] for o in outs)
    lines += [head + " | verdict |", "|" + "---|" * (6 + len(outs))]
    for r in data["decisions"]:
        if not r["comparisons"]:
            continue
        for direction, per in r["comparisons"].items():
            cells = " | ".join(_cell(per[o["name"]]) for o in outs)
            lines.append(
                f"| {r['id']} | {r['title']} | {', '.join(f'`{f}`' for f in r['fields'])} | "
                f"{'**M**' if r['mechanism'] else ''} | {direction.replace('_', ' ')} | "
                f"{cells} | {r['verdict']} |"
            )
    base = data["per_seed"]
    lines += ["", "Baselines (median over seeds):", ""]
    for name in ("main", "literal"):
        if name in base:
            vals = [base[name][str(s)] for s in seeds if str(s) in base[name]]
            med = {o["name"]: _median([v[o["name"]] for v in vals]) for o in outs}
            lines.append(
                f"- `{name}`: " + "; ".join(f"{o['label']} {fmt(med[o['name']])}" for o in outs)
            )
    none = [r for r in data["decisions"] if r["verdict"] in QUIET]
    na = [r for r in data["decisions"] if r["verdict"] == "not auditable"]
    few = [r for r in data["decisions"] if r["verdict"].startswith("too few seeds")]
    lines += [
        "",
        "**Candidates to drop** (no interval excludes 0, on these four outcomes, in either "
        "direction, on these seeds; check the claims they were adopted for first): "
        + (", ".join(f"{r['id']} ({r['verdict']})" for r in none) or "none"),
        "",
        *(
            [
                f"**Too few seeds** (fewer than {MIN_SEEDS} paired seeds: no interval can call "
                "an effect, so none is a candidate to drop): " + ", ".join(r["id"] for r in few),
                "",
            ]
            if few
            else []
        ),
        "**Not auditable** (no field of their own, or the same value in both presets): "
        + (", ".join(r["id"] for r in na) or "none among the decisions run"),
        "",
    ]
    if data["failed"]:
        lines += ["**Failed jobs:**", *[f"- {f}" for f in data["failed"]], ""]
    return "\n".join(lines)


def _median(xs: list[float]) -> float:
    v = np.asarray([x for x in xs if x == x], dtype=np.float64)
    return float(np.median(v)) if v.size else float("nan")
