"""Safe, bounded YAML reading that remembers where every value came from.

PyYAML's `safe_load` throws the node marks away and expands aliases without limit. Here the document
is *composed* with a `SafeLoader` subclass (no Python object is ever built from a tag), then turned
into plain dicts/lists/scalars by our own walker, which

- accepts only the core tags (null, bool, int, float, str, seq, map and the `<<` merge key); any
  other tag, `!!python/object...` included, is a problem, never a constructor call;
- refuses alias bombs: the expanded size of every node is computed on the node graph (linear in
  the document) *before* anything is expanded, and a document expanding past `MAX_NODES` is refused;
- refuses recursive aliases, nesting deeper than `MAX_DEPTH`, duplicate keys, non-string keys;
- records, for every path (a tuple of keys and list indices), the 1-based line where it starts.

Problems are collected as `(path, line, message)`; the caller formats them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import yaml
from yaml.events import AliasEvent, MappingStartEvent, ScalarEvent, SequenceStartEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

MAX_BYTES = 5 * 1024 * 1024  # a scenario is a few KB; 5 MB leaves room for huge polygons
MAX_NODES = 1_000_000  # expanded nodes (after aliases) in one document
MAX_DEPTH = 64  # nesting levels; the schema needs fewer than 10
MAX_NUMBER_CHARS = 100  # a number literal's length: every bound of the schema needs under 25
SHOWN = 20  # characters of a value quoted in a problem line (user text is never echoed whole)

Path = tuple[str | int, ...]

_CORE = "tag:yaml.org,2002:"
_SCALAR_TAGS = {_CORE + t for t in ("null", "bool", "int", "float", "str")}
_SEQ_TAG = _CORE + "seq"
_MAP_TAG = _CORE + "map"
_MERGE_TAG = _CORE + "merge"
_NULL_WORDS = ("", "~", "null", "Null", "NULL")


# libyaml's C scanner/parser when PyYAML has it: the pure-Python one needs ~8 s and ~1 GB for a
# 5 MB file, the C one a tenth of that. Both build the same nodes (same tags, same marks).
_SafeBase: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_NODE_EVENTS = (ScalarEvent, SequenceStartEvent, MappingStartEvent, AliasEvent)


class _Loader(_SafeBase):  # type: ignore[valid-type,misc]
    """SafeLoader without the implicit timestamp resolver: `2024-01-01` stays a string."""


_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != _CORE + "timestamp"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}


@dataclass
class YamlTree:
    """The plain data of one document, its line map and the problems found while reading it."""

    data: Any = None
    lines: dict[Path, int] = field(default_factory=dict)
    problems: list[tuple[Path, int, str]] = field(default_factory=list)
    values: int = 0  # values after aliases: a scenario's includes share one budget of MAX_NODES


def short_tag(tag: str) -> str:
    """`tag:yaml.org,2002:python/object` -> `!!python/object` (how the user wrote it)."""
    return "!!" + tag[len(_CORE) :] if tag.startswith(_CORE) else tag


def read_yaml(text: str, *, value: bool = False) -> YamlTree:
    """Parse one YAML document from `text` into plain data plus a path -> line map.

    Never raises for bad input: every problem is returned in `tree.problems` (and `tree.data` is
    None when the document could not be read at all). With `value=True` the text is one value (a
    `--set` override), for which `null` is fine; otherwise an empty document is a problem.
    """
    tree = YamlTree()
    if len(text.encode("utf-8", errors="replace")) > MAX_BYTES:
        tree.problems.append(((), 0, f"file is larger than {MAX_BYTES // (1024 * 1024)} MB"))
        return tree
    too_many = _node_count_line(text)
    if too_many is not None:
        tree.problems.append(
            ((), too_many, f"document has more than {MAX_NODES} values; refusing to read it")
        )
        return tree
    loader = _Loader(text)
    try:
        root = loader.get_single_node()
    except yaml.composer.ComposerError as exc:
        line = _mark_line(exc.problem_mark)
        if "single document" in str(exc.context) or "another document" in str(exc.problem):
            msg = "more than one YAML document (---); a scenario is one document"
        else:
            msg = f"YAML error: {exc.problem}"
        tree.problems.append(((), line, msg))
        return tree
    except yaml.MarkedYAMLError as exc:
        line = _mark_line(exc.problem_mark or exc.context_mark)
        what = exc.problem or exc.context or "malformed YAML"
        if "maximum nesting depth" in what:  # libyaml's own limit (1000), far past ours
            tree.problems.append(((), line, f"YAML nested too deeply (limit {MAX_DEPTH} levels)"))
            return tree
        tree.problems.append(((), line, syntax_message(what, exc.problem_mark, text)))
        return tree
    except yaml.YAMLError as exc:  # e.g. a reader error on control characters
        tree.problems.append(((), 0, f"YAML error: {exc}"))
        return tree
    except RecursionError:
        tree.problems.append(((), 0, f"YAML nested too deeply (limit {MAX_DEPTH} levels)"))
        return tree
    finally:
        loader.dispose()
    if not value and (
        root is None or (isinstance(root, ScalarNode) and root.tag == _CORE + "null")
    ):
        tree.problems.append(((), 1, "empty file: expected a mapping (name, classes, curriculum)"))
        return tree
    if root is None:
        return tree
    sizes: dict[int, int] = {}
    try:
        total = _expanded_size(root, sizes, set(), 0)
    except _Refused as exc:
        tree.problems.append(((), exc.line, exc.message))
        return tree
    if total > MAX_NODES:
        tree.problems.append(
            (
                (),
                _node_line(root),
                f"document expands to more than {MAX_NODES} values after "
                "aliases (alias bomb?); refusing to expand it",
            )
        )
        return tree
    tree.values = total
    tree.data = _Walker(loader, tree).value(root, ())
    return tree


def _node_count_line(text: str) -> int | None:
    """The line of value number MAX_NODES + 1 (aliases counted once), or None if there is none.

    Counted on the parser's event stream, which holds one event at a time: a flat 5 MB list of
    tiny values (millions of nodes) is refused before a single node is built. Syntax errors are
    left to the composing pass, which reports them with their line.
    """
    loader = _Loader(text)
    n = 0
    try:
        while loader.check_event():
            event = loader.get_event()
            if isinstance(event, _NODE_EVENTS):
                n += 1
                if n > MAX_NODES:
                    return _mark_line(event.start_mark)
    except (yaml.YAMLError, RecursionError):
        return None
    finally:
        loader.dispose()
    return None


class _Refused(Exception):
    def __init__(self, line: int, message: str) -> None:
        super().__init__(message)
        self.line = line
        self.message = message


INDENT_SIGNS = (
    "expected key",
    "block end",
    "expected ':'",
    "mapping values are not allowed",
    "expected <block",
)
"""Parser complaints whose usual cause is a line indented one step too far or too little."""


def syntax_message(what: str, mark: Any, text: str) -> str:
    """A YAML syntax error with its column and, where the cause is the usual one, a hint: a tab
    in the indentation (YAML indents with spaces only) or an indentation that does not line up."""
    msg = f"YAML syntax error: {what}"
    if mark is None:
        return msg
    msg += f" (column {int(mark.column) + 1})"
    lines = text.splitlines()
    here = lines[mark.line] if 0 <= mark.line < len(lines) else ""
    indent = here[: len(here) - len(here.lstrip(" \t"))]
    if "\t" in what or "\t" in indent or "'\\t'" in what:
        return msg + "; a tab: YAML indents with spaces only"
    if "expected ',' or" in what:
        return msg + "; a '{' or '[' left open?"
    if any(sign in what for sign in INDENT_SIGNS):
        return msg + "; check the indentation (the keys of one mapping start in one column)"
    return msg


def _mark_line(mark: Any) -> int:
    return int(mark.line) + 1 if mark is not None else 0


def _node_line(node: Node) -> int:
    return _mark_line(node.start_mark)


def _expanded_size(node: Node, sizes: dict[int, int], active: set[int], depth: int) -> int:
    """Number of values `node` becomes once every alias is expanded (memoised on node identity).

    Aliases share node objects in the composed graph, so this is linear in the document even for a
    billion-laughs bomb; `active` holds the nodes on the current path, to catch recursive aliases.
    Sizes saturate just past MAX_NODES so the arithmetic stays small.
    """
    key = id(node)
    if key in sizes:
        return sizes[key]
    if key in active:
        raise _Refused(_node_line(node), "recursive YAML alias (a node contains itself)")
    if depth > MAX_DEPTH:
        raise _Refused(_node_line(node), f"YAML nested too deeply (limit {MAX_DEPTH} levels)")
    active.add(key)
    total = 1
    if isinstance(node, SequenceNode):
        for child in node.value:
            total = min(total + _expanded_size(child, sizes, active, depth + 1), MAX_NODES + 1)
    elif isinstance(node, MappingNode):
        for k, v in node.value:
            total += _expanded_size(k, sizes, active, depth + 1)
            total = min(total + _expanded_size(v, sizes, active, depth + 1), MAX_NODES + 1)
    active.discard(key)
    sizes[key] = total
    return total


def _describe(value: Any) -> str:
    text = repr(value) if not isinstance(value, int) or abs(value) < 10**40 else "a huge integer"
    return text if len(text) <= 40 else text[:37] + "..."


def _quoted(text: str) -> str:
    """User text as shown in a problem line: its first SHOWN characters, quoted."""
    return repr(text[:SHOWN])


class _Walker:
    """Turns a composed, size-checked node graph into plain data, filling the tree's line map."""

    def __init__(self, loader: _Loader, tree: YamlTree) -> None:
        self.loader = loader
        self.tree = tree

    def problem(self, path: Path, node: Node, message: str) -> None:
        self.tree.problems.append((path, _node_line(node), message))

    def value(self, node: Node, path: Path) -> Any:
        self.tree.lines.setdefault(path, _node_line(node))
        if isinstance(node, ScalarNode):
            return self.scalar(node, path)
        if isinstance(node, SequenceNode):
            if node.tag != _SEQ_TAG:
                self.problem(path, node, f"unsupported YAML tag '{short_tag(node.tag)}'")
                return None
            return [self.value(child, path + (i,)) for i, child in enumerate(node.value)]
        if isinstance(node, MappingNode):
            if node.tag != _MAP_TAG:
                self.problem(path, node, f"unsupported YAML tag '{short_tag(node.tag)}'")
                return None
            return self.mapping(node, path)
        self.problem(path, node, "unsupported YAML node")
        return None

    def scalar(self, node: ScalarNode, path: Path) -> Any:
        if node.tag not in _SCALAR_TAGS:
            self.problem(path, node, f"unsupported YAML tag '{short_tag(node.tag)}'")
            return None
        problem = _scalar_problem(node)
        if problem is None:
            try:
                return self.loader.construct_object(node)
            # PyYAML's constructors assume the resolver chose the tag: an explicit tag on text
            # it does not fit (`!!bool maybe`, `!!int ''`, a sexagesimal float of 3,000 groups)
            # raises whatever the conversion raises.
            except (ValueError, OverflowError, KeyError, IndexError, yaml.YAMLError):
                problem = f"cannot read {_quoted(node.value)} as {short_tag(node.tag)}"
        self.problem(path, node, problem)
        return None

    def mapping(self, node: MappingNode, path: Path) -> dict[str, Any]:
        # Merge keys first, so that explicit keys (which win, as YAML says) also own the lines.
        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE_TAG:
                for key, value in self.merge(value_node, path).items():
                    out.setdefault(key, value)
        seen: dict[str, int] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE_TAG:
                continue
            if not isinstance(key_node, ScalarNode) or key_node.tag not in _SCALAR_TAGS:
                self.problem(path, key_node, "mapping keys must be plain strings")
                continue
            key_problem = _scalar_problem(key_node)
            if key_problem is not None:
                self.problem(path, key_node, f"key: {key_problem}")
                continue
            key = self.scalar(key_node, path)
            if not isinstance(key, str):
                self.problem(
                    path,
                    key_node,
                    f"key {_describe(key)} is not a string (quote it if you mean text)",
                )
                continue
            if key in seen:
                self.problem(
                    path + (key,),
                    key_node,
                    f"duplicate key {_quoted(key)} (first at line {seen[key]})",
                )
                continue
            seen[key] = _node_line(key_node)
            if key in out:  # overriding a merged value: forget where the merged one came from
                self._forget(path + (key,))
            self.tree.lines[path + (key,)] = _node_line(key_node)
            out[key] = self.value(value_node, path + (key,))
        return out

    def _forget(self, prefix: Path) -> None:
        n = len(prefix)
        for key_path in [p for p in self.tree.lines if p[:n] == prefix]:
            del self.tree.lines[key_path]

    def merge(self, node: Node, path: Path) -> dict[str, Any]:
        """The mappings of a `<<:` key (one mapping, or a list of them; earlier ones win)."""
        sources = node.value if isinstance(node, SequenceNode) else [node]
        result: dict[str, Any] = {}
        for src in reversed(sources):
            if not isinstance(src, MappingNode):
                self.problem(path, src, "'<<' (merge) needs a mapping or a list of mappings")
                continue
            data = self.value(src, path)
            if isinstance(data, dict):
                result.update(data)
        return result


def _scalar_problem(node: ScalarNode) -> str | None:
    """Why a core-tagged scalar cannot be read, found before PyYAML's constructor sees it.

    Numbers are bounded by length: Python refuses to print an int of more than 4,300 digits and a
    hex int of 3,600 digits converts but cannot be shown, so every later message about it would
    fail; no documented bound needs more than 25 characters. `!!null` takes only null's spellings.
    """
    tag, text = node.tag, node.value
    if tag in (_CORE + "int", _CORE + "float") and len(text) > MAX_NUMBER_CHARS:
        return (
            f"cannot read {_quoted(text)} as {short_tag(tag)}: {len(text):,} characters long "
            f"(a number has at most {MAX_NUMBER_CHARS})"
        )
    if tag == _CORE + "null" and text not in _NULL_WORDS:
        return f"cannot read {_quoted(text)} as !!null"
    return None
