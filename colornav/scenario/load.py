"""Scenario files: loading, includes, validation with file:line messages (the public API).

    s = load_scenario("scenarios/corridors.yaml")     # or parse_scenario(text, source)
    s.stage("wide-ring").world.objects[0].kind        # -> "polygon"

Every failure is a `ScenarioError` whose `problems` are lines `FILE:LINE: field.path: message`.
The language is documented in docs/scenarios.md; the models live in `colornav.scenario.schema`,
the YAML reader in `colornav.scenario.yamlsafe`, dumping and `--set` overrides in
`colornav.scenario.edit`.
"""

from __future__ import annotations

import os
import stat
import typing
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any

from pydantic import BaseModel, ValidationError

from colornav.brain.params import BrainParams
from colornav.scenario.errors import (
    Lines,
    Where,
    cap,
    describe,
    finish,
    locate,
    pydantic_problem,
)
from colornav.scenario.schema import (
    MAX_STAGES,
    ClassSpec,
    Path,
    RobotSpec,
    Scenario,
    ScenarioError,
    StageSpec,
    curriculum_problems,
    scenario_problems,
)
from colornav.scenario.yamlsafe import MAX_BYTES, MAX_NODES, read_yaml

MAX_INCLUDE_DEPTH = 8
# What an include (or any scenario file) may not be: kernel and device trees hold no scenarios,
# and reading them leaks the machine's state into problem lines (`/proc/self/status`: "unknown
# key 'CapBnd'") or never ends (`/dev/zero`). Only regular files are read, through a descriptor
# opened without blocking (a FIFO swapped in after the check cannot hang the read).
FORBIDDEN_ROOTS = ("/proc", "/sys", "/dev")
MAX_SHOWN_PATH = 40  # characters of a user-written include path shown in a problem line


@dataclass
class _Doc:
    data: Any
    lines: Lines = field(default_factory=dict)


@dataclass
class _Budget:
    """What one scenario may still read, over the top file and all its includes together: a
    1 KB file including a 384 KB polygon 50 times must meet the same 5 MB / 1,000,000-value
    limits as one file (polygon vertices are values, so their total is bounded too)."""

    bytes_left: int = MAX_BYTES
    values_left: int = MAX_NODES
    includes: bool = True  # False: an include is refused (text that must be self-contained)
    # A file included again is charged again but not read nor validated again: (its validated
    # doc, the bytes and values it cost with its own includes, the include chain it came by).
    done: dict[str, tuple[_Doc, int, int, str]] = field(default_factory=dict)

    def charge(self, n_bytes: int, n_values: int) -> str | None:
        """Spend a file's share; why the scenario is then too big, or None."""
        if n_bytes > self.bytes_left:
            return f"the scenario with its includes is larger than {MAX_BYTES // (1024 * 1024)} MB"
        if n_values > self.values_left:
            return f"the scenario with its includes has more than {MAX_NODES} values"
        self.bytes_left -= n_bytes
        self.values_left -= n_values
        return None


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read, resolve includes in, and validate one scenario file."""
    p = FsPath(path)
    if "\0" in str(p):
        raise ScenarioError([f"{_shown(str(p))}: the file name contains a NUL byte"])
    doc = _read_file(p, str(p), (_identity(p),), via="", budget=_Budget())
    return validate_data(doc.data, doc.lines, str(p))


def parse_scenario(
    text: str,
    source: str = "<string>",
    base_dir: str | os.PathLike[str] | None = None,
    *,
    includes: bool = True,
) -> Scenario:
    """Validate scenario YAML `text`; `source` names it in messages, includes resolve from
    `base_dir` (default: the folder of `source` if that is a file, else the current folder).

    `includes=False` for text that must be self-contained (the scenario inside a checkpoint, which
    colornav writes with its includes inlined): an include there would read the reader's files."""
    if base_dir is None:
        base = FsPath(source).parent if FsPath(source).is_file() else FsPath(".")
    else:
        base = FsPath(base_dir)
    doc = _read_text(text, source, base, (), via="", budget=_Budget(includes=includes))
    return validate_data(doc.data, doc.lines, source)


def validate_data(data: Any, lines: Lines | None = None, source: str = "<data>") -> Scenario:
    """Validate already-parsed data (a dict as in YAML); `lines` maps paths to where they were
    written. Raises ScenarioError with every problem found."""
    scenario, records = check_data(data, lines or {}, source)
    if scenario is None or records:
        raise ScenarioError(finish(records))
    return scenario


Record = tuple[Where, Path, str]


def check_data(data: Any, lines: Lines, source: str) -> tuple[Scenario | None, list[Record]]:
    """(the scenario or None, every problem as (where, path as written, message))."""
    if not isinstance(data, dict):
        what = {list: "a list", str: "a string", bool: "true/false", type(None): "null"}.get(
            type(data), "a number"
        )
        where, _ = locate((), lines, source)
        msg = f"the document must be a mapping (name, classes, curriculum), got {what}"
        return None, [(where, (), msg)]
    records: list[Record] = []
    for path, msg in _lax_number_problems(BrainParams, data.get("brain"), ("brain",)):
        records.append((*locate(path, lines, source), msg))
    try:
        scenario = Scenario.model_validate(data, context={"defer_checks": True, "from_file": True})
    except ValidationError as exc:
        bad: set[Path] = set()
        for err in exc.errors(include_url=False):
            line_path, shown, msg = pydantic_problem(err)
            bad.add(tuple(err["loc"][:2]))
            where, local = locate(line_path, lines, source)
            cut = len(line_path) - len(shown)
            records.append((where, local[: len(local) - cut] if cut else local, msg))
        for path, msg in _partial_problems(data, bad):
            records.append((*locate(path, lines, source), msg))
        return None, records
    for path, msg in scenario_problems(scenario):
        records.append((*locate(path, lines, source), msg))
    return scenario, records


def _partial_problems(data: dict[str, Any], bad: set[Path]) -> list[tuple[Path, str]]:
    """Cross-field problems of the stages that validated, when something else did not, so that
    one run of `validate` reports as much as it can. Uses the robot radius and the classes only
    where those validated too."""
    cur = data.get("curriculum")
    if not isinstance(cur, list):
        return []
    ctx = {"defer_checks": True, "from_file": True}
    radius: float | None = None
    classes: dict[str, ClassSpec] | None = None
    if not any(p[:1] == ("robot",) for p in bad):
        radius = RobotSpec.model_validate(data.get("robot", {}), context=ctx).radius
    if not any(p[:1] == ("classes",) for p in bad) and isinstance(data.get("classes"), dict):
        classes = {k: ClassSpec.model_validate(v, context=ctx) for k, v in data["classes"].items()}
    good = [
        (i, StageSpec.model_validate(item, context=ctx))
        for i, item in enumerate(cur)
        if ("curriculum", i) not in bad and ("curriculum",) not in bad
    ]
    return curriculum_problems(good, radius, classes)


def _lax_number_problems(model: type[BaseModel], data: Any, at: Path) -> list[tuple[Path, str]]:
    """Booleans and strings given for numeric fields of a model that validates laxly.

    `BrainParams` belongs to the brain module and is not strict; in a file `eta: "0.2"` or
    `columns: true` is still a mistake, so it is refused here, where the file is read.
    """
    if not isinstance(data, dict):
        return []
    out = []
    for name, f in model.model_fields.items():
        key = f.alias or name
        value = data.get(key)
        ann = f.annotation
        numeric = ann in (int, float) or set(typing.get_args(ann)) & {int, float}
        if numeric and isinstance(value, bool | str):
            word = "an integer" if ann is int else "a number"
            out.append(
                (
                    at + (key,),
                    f"expected {word}, got {value!r}".replace("True", "true").replace(
                        "False", "false"
                    ),
                )
            )
    return out


def _identity(p: FsPath) -> str:
    try:
        return str(p.resolve())
    except (OSError, RuntimeError):  # a symlink loop (RuntimeError before Python 3.13)
        return os.path.abspath(p)


def _shown(text: str) -> str:
    """A user-written path as shown in a problem line (a 1 MB include path is not echoed)."""
    return text if len(text) <= MAX_SHOWN_PATH else text[: MAX_SHOWN_PATH - 3] + "..."


def _forbidden(p: FsPath) -> bool:
    resolved = _identity(p)
    return any(resolved == r or resolved.startswith(r + os.sep) for r in FORBIDDEN_ROOTS)


def _read_at_most(fd: int, limit: int) -> bytes:
    chunks: list[bytes] = []
    left = limit
    while left > 0:
        chunk = os.read(fd, min(left, 1 << 20))
        if not chunk:
            break
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _read_file(p: FsPath, source: str, stack: tuple[str, ...], via: str, budget: _Budget) -> _Doc:
    def fail(msg: str) -> ScenarioError:
        return ScenarioError([f"{source}: {msg}" + (f" (included from {via})" if via else "")])

    if _forbidden(p):
        raise fail(f"refusing to read a file under {', '.join(FORBIDDEN_ROOTS)}")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(p, flags)
    except OSError as exc:
        raise fail(f"cannot read: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise fail("not a regular file")
        if info.st_size > MAX_BYTES:
            raise fail(
                f"file is larger than {MAX_BYTES // (1024 * 1024)} MB ({info.st_size} bytes)"
            )
        if info.st_size > budget.bytes_left:
            raise fail(budget.charge(info.st_size, 0) or "")
        raw = _read_at_most(fd, budget.bytes_left + 1)  # a file that grows is still bounded
    except OSError as exc:
        raise fail(f"cannot read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    problem = budget.charge(len(raw), 0)
    if problem is not None:
        raise fail(problem)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise fail(f"not UTF-8 text (byte {exc.start})") from None
    return _read_text(text, source, p.parent, stack, via, budget)


def _read_text(
    text: str, source: str, base: FsPath, stack: tuple[str, ...], via: str, budget: _Budget
) -> _Doc:
    tree = read_yaml(text)
    lines = {p: Where(source, ln, p, via) for p, ln in tree.lines.items()}
    if tree.problems:
        raise ScenarioError(
            finish([(Where(source, ln, p, via), p, m) for p, ln, m in tree.problems])
        )
    problem = budget.charge(0, tree.values)
    if problem is not None:
        raise ScenarioError([f"{source}: {problem}" + (f" (included from {via})" if via else "")])
    doc = _Doc(tree.data, lines)
    cur = doc.data.get("curriculum") if isinstance(doc.data, dict) else None
    if isinstance(cur, list) and any(isinstance(it, dict) and "include" in it for it in cur):
        if not budget.includes:
            raise ScenarioError([f"{source}: has an include, but must be self-contained"])
        _resolve_includes(doc, source, base, stack, via, budget)
    return doc


def _include(
    fpath: FsPath, target: str, base: FsPath, stack: tuple[str, ...], chain: str, budget: _Budget
) -> _Doc:
    """The validated doc of one include: read, or taken again from `budget.done` and charged."""
    ident = stack[-1]
    if ident in budget.done:
        doc, n_bytes, n_values, first = budget.done[ident]
        label = next(iter(doc.lines.values())).source if doc.lines else str(fpath)
        problem = budget.charge(n_bytes, n_values)
        if problem is not None:
            raise ScenarioError([f"{label}: {problem} (included from {chain})"])

        # Problem lines name this include, not the first one; the data is shared, not copied:
        # nothing downstream mutates a stage (validation reads it, overrides work on a dump).
        vias: dict[str, str] = {}
        lines: Lines = {}
        for p, w in doc.lines.items():
            if w.via.endswith(first):
                new = vias.setdefault(w.via, w.via[: len(w.via) - len(first)] + chain)
                w = Where(w.source, w.line, w.local, new)
            lines[p] = w
        return _Doc(doc.data, lines)
    label = str(fpath) if len(target) <= MAX_SHOWN_PATH else str(base / _shown(target))
    before = (budget.bytes_left, budget.values_left)
    sub = _read_file(fpath, label, stack, chain, budget)
    validate_data(sub.data, sub.lines, label)
    cost = (before[0] - budget.bytes_left, before[1] - budget.values_left)
    budget.done[ident] = (sub, *cost, chain)
    return sub


def _curriculum_lines(lines: Lines) -> tuple[dict[int, list[tuple[Path, Where]]], Lines]:
    """`lines` split: those of each curriculum item (by index, paths relative to the item), and
    the rest."""
    by_item: dict[int, list[tuple[Path, Where]]] = {}
    rest: Lines = {}
    for p, w in lines.items():
        if len(p) >= 2 and p[0] == "curriculum" and isinstance(p[1], int):
            by_item.setdefault(p[1], []).append((p[2:], w))
        else:
            rest[p] = w
    return by_item, rest


def _unknown_include_keys(
    item: dict[str, Any], here: Path, lines: Lines, source: str
) -> list[tuple[Where, Path, str]]:
    """A problem for each key of the include entry `item` (at `here`) other than `include`."""
    found: list[tuple[Where, Path, str]] = []
    for key in item:
        if key != "include":
            w, loc = locate(here + (key,), lines, source)
            msg = f"unknown key '{_shown(str(key))}': an include entry has only 'include: FILE'"
            found.append((w, loc[:-1], msg))
    return found


def _include_target_problem(target: Any) -> str | None:
    """Why an include entry's `include:` value is not a usable file path, or None."""
    if not isinstance(target, str) or not target.strip():
        return f"expected a file path, got {describe(target)}"
    if "\0" in target:
        return "the file path contains a NUL byte"
    return None


def _merge_included_classes(merged: dict[str, Any], sub: _Doc, kept: Lines) -> None:
    """Add the classes of the included `sub` that `merged` lacks, with their line numbers (the
    including file wins where both define a class)."""
    for name, spec in sub.data["classes"].items():
        if name not in merged:
            merged[name] = spec
            for sp, sw in sub.lines.items():
                if sp[:2] == ("classes", name):
                    kept[sp] = sw


def _resolve_includes(
    doc: _Doc, source: str, base: FsPath, stack: tuple[str, ...], via: str, budget: _Budget
) -> None:
    """Replace every `{include: FILE}` curriculum entry by FILE's (validated) curriculum.

    Classes the including file does not define are taken from the included one; where both define
    a class, the including file wins (so a file can reuse geometry with other colours).
    """
    data, lines = doc.data, doc.lines
    by_item, kept = _curriculum_lines(lines)
    classes = data.get("classes")
    merged_classes = dict(classes) if isinstance(classes, dict) else classes
    curriculum: list[Any] = []
    failed: list[str] = []
    local: list[tuple[Where, Path, str]] = []

    def add(item: Any, item_lines: list[tuple[Path, Where]]) -> None:
        n = len(curriculum)
        curriculum.append(item)
        for rest, w in item_lines:
            kept[("curriculum", n) + rest] = w

    for i, item in enumerate(data["curriculum"]):
        here: Path = ("curriculum", i)
        if not (isinstance(item, dict) and "include" in item):
            add(item, by_item.get(i, []))
            continue
        where, _ = locate(here + ("include",), lines, source)
        local.extend(_unknown_include_keys(item, here, lines, source))
        target = item["include"]
        problem = _include_target_problem(target)
        if problem is not None:
            local.append((where, where.local, problem))
            continue
        fpath = base / target
        ident = _identity(fpath)
        chain = f"{source}:{where.line}" + (f" via {via}" if via else "")
        if ident in stack:
            local.append(
                (
                    where,
                    where.local,
                    f"include cycle: '{_shown(target)}' is already being "
                    "included (a file may not include itself, directly or not)",
                )
            )
            continue
        if len(stack) >= MAX_INCLUDE_DEPTH:
            local.append((where, where.local, f"includes nested deeper than {MAX_INCLUDE_DEPTH}"))
            continue
        try:
            sub = _include(fpath, target, base, stack + (ident,), chain, budget)
        except ScenarioError as exc:
            failed.extend(exc.problems)
            if any("with its includes" in line for line in exc.problems):
                break  # the budget is spent: every further include would say the same
            continue
        sub_items, _ = _curriculum_lines(sub.lines)
        for k, stage in enumerate(sub.data["curriculum"]):
            add(stage, sub_items.get(k, []))
        if isinstance(merged_classes, dict):
            _merge_included_classes(merged_classes, sub, kept)
        if len(curriculum) > MAX_STAGES:
            local.append((where, where.local, f"more than {MAX_STAGES} stages after includes"))
            break
    if failed or local:
        raise ScenarioError(cap(failed + finish(local)))
    data["curriculum"] = curriculum
    if merged_classes is not None:
        data["classes"] = merged_classes
    doc.lines = kept


# Re-exported here so that `colornav.scenario` is the one import the other modules need.
