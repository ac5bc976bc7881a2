"""The reproduction's pre-registered protocol as data (issue 15): scenarios/reproduce/protocol.yaml.

The file says, before anything is run, what `colornav reproduce` tests and how:

- `seeds`: the **tuning** set (for choosing anything: defaults, thresholds, metrics) and the
  **confirmation** set (never looked at while choosing; what `colornav reproduce` runs by
  default), each as `"START:STOP"` (Python's half-open range);
- `bootstrap`: resamples, the Generator's seed and the confidence of every interval;
- `repeats`: passes per training stage; `variants`: brain configurations with their training
  worlds and test worlds (`inherit: true` starts from the main brain, so `--set` and `--preset`
  reach the ablations too);
- `claims`: per claim the paper's words, the statement, the metric (a name from `METRICS`), the
  variant it is measured on, its test world, the threshold and direction, and the **nulls**
  (variants, or the untrained `control`, that lack the ability: a metric passing for one of them
  cannot tell the ability apart) and **references** (brains that have it, beside an ablation
  claim).

It is read through the project's safe YAML reader (`colornav.scenario.yamlsafe`) and validated by
pydantic; every problem is one line `FILE:LINE: field: message` (`ProtocolError`).
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path as FsPath
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from colornav.scenario.schema import fmt_path
from colornav.scenario.yamlsafe import read_yaml
from colornav.sweep import SeedsError, parse_seeds

PROTOCOL = FsPath(__file__).resolve().parents[2] / "scenarios" / "reproduce" / "protocol.yaml"
CONTROL = "control"  # the reserved null: the untrained brain of each seed, learning off
TRAINING = "training"  # a claim measured on the training passes rather than on a test world

# Each metric: what part of a job's record it reads ("training" or a test role) and how its
# per-seed values are summarised ("median" of values, "share" of 0/1 seeds, "pooled" share of
# 0/1 outcomes with a seed's outcomes resampled together). `claimset.METRICS` computes them.
METRIC_NEEDS: dict[str, tuple[str, str]] = {
    "last_over_first": (TRAINING, "median"),
    "last_pass_collisions": (TRAINING, "median"),
    "coverage_ratio": (TRAINING, "median"),
    "contacts_before_seeking": (TRAINING, "median"),
    "transfer_ratio": ("transfer", "median"),
    "capture_ratio": ("targets", "median"),
    "discrimination_ratio": ("targets", "median"),
    "nearest_first": ("spatial", "share"),
    "alone_captured": ("spatial", "share"),
    "nearest_first_pairs": ("spatial", "pooled"),
    "nearest_first_captured_pairs": ("spatial", "pooled"),
    "lifelong_worst_after_first": ("lifelong", "median"),
    "lifelong_last_vs_random": ("lifelong", "median"),
    "lifelong_captures_vs_random": ("lifelong", "median"),
    # issue 15, item 5: the held-out worlds (colornav.reproduce.metrics_heldout)
    "heldout_collision_ratio": ("heldout", "median"),
    "heldout_capture_ratio": ("heldout", "median"),
    "heldout_seek_speed": ("heldout", "median"),
    "heldout_collision_vs_walk": ("heldout", "median"),  # issue 15, held-out avoidance (D44)
    # issue 15, motion (colornav.reproduce.metrics_motion)
    "last_pass_travel": (TRAINING, "median"),
    "transfer_ratio_covered": ("transfer", "median"),
    "contacts_per_target": (TRAINING, "median"),
    "seek_speed": ("targets", "median"),
    # issue 15, hue (colornav.reproduce.metrics_hue)
    "hue_contrast": ("hue", "median"),
    "hue_contrast_ablated": ("hue", "median"),
    "hue_contrast_swapped": ("hue-swapped", "median"),
    "nearest_first_angle": ("angle", "pooled"),
    "nearest_first_angle_captured": ("angle", "pooled"),
}
PER_STAGE = {
    "nearest_first",
    "alone_captured",
    "nearest_first_angle",
}  # one claim per spatial stage of that kind

_NAME = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
_RANGE = re.compile(r"^\s*(\d+)\s*:\s*(\d+)\s*$")


class ProtocolError(ValueError):
    """An invalid protocol file; `problems` holds one `FILE:LINE: field: message` per problem."""

    def __init__(self, problems: list[str]) -> None:
        self.problems = problems
        super().__init__("\n".join(problems))


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SeedSets(_Model):
    tuning: str = Field(pattern=_RANGE.pattern)
    confirmation: str = Field(pattern=_RANGE.pattern)
    # confirmation sets of earlier confirmation runs: once a default changed after one, its
    # seeds have been looked at, so the next confirmation must not reuse them
    retired: list[str] = Field(default_factory=list)


class BootstrapSpec(_Model):
    resamples: int = Field(ge=100, le=1_000_000)
    seed: int = Field(ge=0)
    confidence: float = Field(gt=0.0, lt=1.0)


class LifelongSpec(_Model):
    """The lifelong test's length (colornav.reproduce.lifelong): `iterations` in `bins` parts,
    on at most the first `seeds` seeds of the seed set (it is the longest job)."""

    iterations: int = Field(ge=1, le=100_000_000)
    bins: int = Field(ge=2, le=1000)
    seeds: int | None = Field(None, ge=1)


class RecolourSpec(_Model):
    """A test world's hues taken from a training scenario by behaviour (`hueworld.recolour`);
    `swap`: the objects' classes take the other behaviour's hue (meanings swapped at test time)."""

    from_: str = Field(alias="from", min_length=1)
    swap: bool = False


class VariantSpec(_Model):
    label: str = Field(min_length=1)
    brain: dict[str, Any] = Field(default_factory=dict)
    inherit: bool = True  # start from the main brain (preset and --set), then apply `brain`
    skip_when_preset: str | None = None  # e.g. literal: not run beside itself
    train: list[str] = Field(min_length=1)
    tests: dict[str, str] = Field(default_factory=dict)
    test_stage: dict[str, str] = Field(default_factory=dict)
    lifelong: LifelongSpec | None = None  # required with a `lifelong` test
    # who drives: the brain (default) or a null agent that is not one (random walk, hue-blind
    # avoider: colornav.reproduce.null_agents); an agent has no brain block of its own
    agent: Literal["brain", "random", "avoider"] = "brain"
    recolour: dict[str, RecolourSpec] = Field(default_factory=dict)  # test role -> its hues


class ClaimSpec(_Model):
    id: str = Field(pattern=_NAME)
    group: str = Field(pattern=_NAME)  # the paper's claim it belongs to ("1" .. "6")
    paper: str = ""
    statement: str = Field(min_length=1)
    metric: str
    description: str = Field(min_length=1)
    variant: str
    test: str
    threshold: float
    direction: Literal["<=", ">="]
    nulls: list[str] = Field(default_factory=list)
    references: list[str] = Field(default_factory=list)


class Protocol(_Model):
    version: Literal[1]
    seeds: SeedSets
    bootstrap: BootstrapSpec
    repeats: dict[str, int]
    variants: dict[str, VariantSpec]
    side_by_side: str | None = None  # claims of `main` re-evaluated on this variant
    claims: list[ClaimSpec] = Field(min_length=1)


class LoadedProtocol(BaseModel):
    """A validated protocol with where it came from and its hash (claims.json records both)."""

    model_config = ConfigDict(frozen=True)
    spec: Protocol
    path: str
    sha256: str

    def seed_set(self, name: str) -> list[int]:
        text = getattr(self.spec.seeds, name)
        m = _RANGE.match(text)
        assert m is not None  # the pattern was validated
        return list(range(int(m.group(1)), int(m.group(2))))


Problems = list[tuple[tuple[str | int, ...], str]]


def _cross_problems(p: Protocol) -> Problems:
    """Problems that relate fields: names that must exist, metrics that need a test world."""
    out = _seed_problems(p)
    if "main" not in p.variants:
        out.append((("variants",), "a variant named 'main' is required"))
    if p.side_by_side is not None and p.side_by_side not in p.variants:
        out.append((("side_by_side",), f"unknown variant '{p.side_by_side}'"))
    for name, v in p.variants.items():
        if ("lifelong" in v.tests) != (v.lifelong is not None):
            msg = "a 'lifelong' test and a 'lifelong' block go together"
            out.append((("variants", name, "lifelong"), msg))
        if v.agent != "brain" and v.brain:
            msg = f"agent '{v.agent}' drives instead of a brain: it takes no brain block"
            out.append((("variants", name, "brain"), msg))
    main = p.variants.get("main")
    if main is not None and main.agent != "brain":
        out.append((("variants", "main", "agent"), "the main variant is the brain"))
    if p.side_by_side in p.variants and p.variants[p.side_by_side].agent != "brain":
        out.append((("side_by_side",), f"variant '{p.side_by_side}' is not a brain"))
    seen: set[str] = set()
    for i, c_ in enumerate(p.claims):
        where = ("claims", i)
        if c_.id in seen:
            out.append((where + ("id",), f"duplicate claim id '{c_.id}'"))
        seen.add(c_.id)
        out.extend(_claim_problems(p, c_, where))
    return out


def _seed_problems(p: Protocol) -> Problems:
    """The seed sets: non-empty, tuning and confirmation apart, no retired seed reused."""
    out: Problems = []
    tuning, confirmation = (_RANGE.match(t) for t in (p.seeds.tuning, p.seeds.confirmation))
    assert tuning is not None and confirmation is not None
    a, b = int(tuning.group(1)), int(tuning.group(2))
    c, d = int(confirmation.group(1)), int(confirmation.group(2))
    if a >= b:
        out.append((("seeds", "tuning"), "empty range"))
    if c >= d:
        out.append((("seeds", "confirmation"), "empty range"))
    if max(a, c) < min(b, d):
        out.append((("seeds", "confirmation"), "overlaps the tuning seeds"))
    for i, text in enumerate(p.seeds.retired):
        m = _RANGE.match(text)
        if m is None:
            out.append((("seeds", "retired", i), "expected START:STOP"))
        elif max(int(m.group(1)), c) < min(int(m.group(2)), d):
            msg = "the confirmation set reuses these retired seeds: take fresh ones"
            out.append((("seeds", "retired", i), msg))
    return out


def _claim_problems(p: Protocol, c_: ClaimSpec, where: tuple[str | int, ...]) -> Problems:
    """One claim's metric, test world, variant, nulls and references."""
    out: Problems = []
    if c_.metric not in METRIC_NEEDS:
        known = ", ".join(sorted(METRIC_NEEDS))
        out.append((where + ("metric",), f"unknown metric '{c_.metric}' (one of {known})"))
        return out
    need = METRIC_NEEDS[c_.metric][0]
    if c_.test != need:
        out.append((where + ("test",), f"metric '{c_.metric}' is measured on '{need}'"))
    for key, names in (("variant", [c_.variant]), ("nulls", c_.nulls)):
        for k, name in enumerate(names):
            at = where + ((key,) if key == "variant" else (key, k))
            if name == CONTROL and key == "nulls":
                if need == TRAINING:
                    out.append((at, "the control does not train: no training metric"))
                continue
            v = p.variants.get(name)
            if v is None:
                out.append((at, f"unknown variant '{name}'"))
            elif need != TRAINING and need not in v.tests:
                out.append((at, f"variant '{name}' has no '{need}' test"))
    for k, name in enumerate(c_.references):
        v = p.variants.get(name)
        if v is None or (need != TRAINING and need not in v.tests):
            out.append((where + ("references", k), f"unknown variant or no '{need}' test"))
    return out


def _line(lines: dict[Any, int], path: tuple[str | int, ...]) -> int:
    for n in range(len(path), -1, -1):
        if path[:n] in lines:
            return lines[path[:n]]
    return 0


def parse_protocol(text: str, source: str) -> LoadedProtocol:
    """Validate protocol YAML `text` (named `source` in messages); raise ProtocolError."""
    tree = read_yaml(text)
    fmt = lambda path, line, msg: (  # noqa: E731
        f"{source}:{line}: {fmt_path(path) + ': ' if path else ''}{msg}"
    )
    if tree.problems:
        raise ProtocolError([fmt(p, line, m) for p, line, m in tree.problems])
    try:
        spec = Protocol.model_validate(tree.data)
    except ValidationError as exc:
        problems = []
        for err in exc.errors():
            loc = tuple(x for x in err["loc"] if isinstance(x, int | str))
            msg = "unknown key" if err["type"] == "extra_forbidden" else err["msg"]
            problems.append(fmt(loc, _line(tree.lines, loc), msg))
        raise ProtocolError(problems) from None
    cross = _cross_problems(spec)
    base = FsPath(source).parent
    if FsPath(source).is_file():  # worlds are named relative to the protocol file
        for name, v in spec.variants.items():
            worlds: list[tuple[tuple[str | int, ...], str]]
            worlds = [(("train", i), f) for i, f in enumerate(v.train)]
            worlds += [(("tests", role), f) for role, f in v.tests.items()]
            worlds += [(("recolour", role, "from"), r.from_) for role, r in v.recolour.items()]
            cross += [
                (("variants", name, "recolour", role), f"no test '{role}' to recolour")
                for role in v.recolour
                if role not in v.tests
            ]
            for at, f in worlds:
                if not (base / f).is_file():
                    cross.append((("variants", name, *at), f"no scenario file {f}"))
    if cross:
        raise ProtocolError([fmt(p, _line(tree.lines, p), m) for p, m in cross])
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
    return LoadedProtocol(spec=spec, path=source, sha256=digest)


def load_protocol(path: str | FsPath = PROTOCOL) -> LoadedProtocol:
    """Read and validate a protocol file (default: the shipped one)."""
    p = FsPath(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ProtocolError([f"{p}: cannot read: {exc}"]) from None
    return parse_protocol(text, str(p))


def resolve_seeds(
    text: str, protocol: LoadedProtocol, option: str = "--seeds"
) -> tuple[str, list[int]]:
    """(label, seeds) of a `--seeds` value.

    `tuning` / `confirmation`: the protocol's sets; `N`: the first N seeds of the tuning set (for
    development and the CI smoke run: never confirmation seeds); anything else (`A:B`, a comma
    list `0,3,7` or `0:5,9`) as every command reads it (`colornav.sweep.parse_seeds`). Raises
    ValueError (`colornav.sweep.SeedsError`), one line naming `option`.
    """
    t = text.strip()
    if t in ("tuning", "confirmation"):
        return t, protocol.seed_set(t)
    if t.isdigit():
        n = int(t) if len(t) < 7 else 0  # a huge N is refused like 0, without a huge int
        tuning = protocol.seed_set("tuning")
        if not 1 <= n <= len(tuning):
            raise SeedsError(f"{option} {t[:40]}: N must be 1..{len(tuning)} (the tuning set)")
        return f"tuning[:{n}]", tuning[:n]
    if not t or not t[0].isdigit():  # a misspelt set name: list the names too
        raise SeedsError(
            f"{option} {t[:40]}: expected tuning, confirmation, N, A:B or a list like 0,3,7"
        )
    seeds = parse_seeds(t, option)
    return ("confirmation" if seeds == protocol.seed_set("confirmation") else t), seeds
