"""Safe YAML reading that remembers where each field stands, with bounded cost.

First one pass over the parser's events counts nesting depth, aliases and values and
refuses the document early; then it is composed with PyYAML's safe loader (libyaml's when
available: a node tree, nothing executed, no Python object ever constructed from a tag),
its size *with aliases expanded* is counted against a budget, and it is constructed into
plain data from that tree.  So an alias bomb ("billion laughs"), a deeply nested, a
self-referring or a merely enormous document is refused with one line instead of eating
memory, time or the stack.  The line of every mapping key and sequence item is recorded under its
dotted path (`links.input_hidden.pre`, `tasks.0.input.3`).

Limits (each refused with an InputError naming the file and, where known, the line):
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from safeio.errors import InputError

MAX_FILE_BYTES = 4 * 1024 * 1024     # a file larger than this is not read
MAX_DEPTH = 64                       # nesting of mappings and sequences
MAX_ALIASES = 1000                   # `*name` references in one document
MAX_NODES = 1_000_000                # scalars, mappings and sequences, aliases expanded

__doc__ += (f"a file of at most {MAX_FILE_BYTES // (1024 * 1024)} MiB, nesting at most {MAX_DEPTH} deep, "
            f"at most {MAX_ALIASES} aliases, at most {MAX_NODES:,} nodes with aliases expanded.\n")


@dataclass
class Source:
    """A parsed YAML document plus the line of every path in it."""

    file: str
    data: Any
    lines: dict[str, int] = field(default_factory=dict)

    def line(self, path: str) -> int | None:
        """The line of `path`, or of its nearest ancestor that has one."""
        while True:
            if path in self.lines:
                return self.lines[path]
            if "." not in path:
                return self.lines.get(path)
            path = path.rsplit(".", 1)[0]

    def error(self, path: str, message: str) -> InputError:
        return InputError(message, file=self.file, path=path, line=self.line(path))


# libyaml's parser and composer when PyYAML has them (the safe ones; far faster), else PyYAML's.
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_OPEN = (yaml.MappingStartEvent, yaml.SequenceStartEvent)
_CLOSE = (yaml.MappingEndEvent, yaml.SequenceEndEvent)


def _scan(text: str, max_nodes: int) -> None:
    """One pass over the parser's events, before anything is built: nesting depth, alias
    count, aliases into their own anchor, and the number of values, each refused early."""
    depth = aliases = nodes = 0
    open_anchors: list[str | None] = []
    for ev in yaml.parse(text, Loader=_Loader):
        if isinstance(ev, _OPEN):
            depth += 1
            nodes += 1
            open_anchors.append(ev.anchor)
            if depth > MAX_DEPTH:
                raise _Refused(f"nested more than {MAX_DEPTH} levels deep", ev.start_mark.line + 1)
        elif isinstance(ev, _CLOSE):
            depth -= 1
            open_anchors.pop()
        elif isinstance(ev, yaml.ScalarEvent):
            nodes += 1
        elif isinstance(ev, yaml.AliasEvent):
            aliases += 1
            nodes += 1
            if ev.anchor in open_anchors:
                raise _Refused("an alias refers to a node that contains it", ev.start_mark.line + 1)
            if aliases > MAX_ALIASES:
                raise _Refused(f"more than {MAX_ALIASES} aliases", ev.start_mark.line + 1)
        if nodes > max_nodes:
            raise _Refused(f"more than {max_nodes:,} values", ev.start_mark.line + 1)


class _Refused(Exception):
    def __init__(self, message: str, line: int | None) -> None:
        self.message, self.line = message, line


def _check_size(root: yaml.Node) -> None:
    """Count the nodes of the tree with aliases expanded (memoised per node, so the count
    itself costs one visit per distinct node), refusing cycles and oversized documents."""
    sizes: dict[int, int] = {}
    on_path: set[int] = set()

    def size(node: yaml.Node) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in on_path:
            raise _Refused("an alias refers to a node that contains it", node.start_mark.line + 1)
        on_path.add(key)
        n = 1
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                n += size(k) + size(v)
        elif isinstance(node, yaml.SequenceNode):
            for item in node.value:
                n += size(item)
        on_path.discard(key)
        if n > MAX_NODES:
            raise _Refused(f"more than {MAX_NODES:,} nodes once aliases are expanded", node.start_mark.line + 1)
        sizes[key] = n
        return n
    size(root)


def _index(node: yaml.Node, prefix: str, lines: dict[str, int], seen: set[int]) -> None:
    """Record the line of every path, entering each node once: below a second reference to
    an anchored node, lines fall back to the reference's own."""
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            path = f"{prefix}.{key.value}" if prefix else str(key.value)
            lines[path] = key.start_mark.line + 1
            _index(value, path, lines, seen)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            path = f"{prefix}.{i}" if prefix else str(i)
            lines[path] = item.start_mark.line + 1
            _index(item, path, lines, seen)


def parse_yaml(text: str, file: str, max_nodes: int = MAX_NODES) -> Source:
    """Parse YAML text; a syntax error or a refused document is an InputError.  `max_nodes`
    bounds the values a kind of file may hold (and, aliases expanded, MAX_NODES)."""
    if len(text) > MAX_FILE_BYTES:
        raise InputError(f"larger than {MAX_FILE_BYTES // (1024 * 1024)} MiB", file=file)
    loader = None
    try:
        _scan(text, max_nodes)
        loader = _Loader(text)
        root = loader.get_single_node()
        if root is not None:
            _check_size(root)
        data = loader.construct_document(root) if root is not None else None
    except _Refused as exc:
        raise InputError(exc.message, file=file, line=exc.line) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "invalid YAML"
        raise InputError(f"invalid YAML: {problem}", file=file, line=line) from None
    except yaml.YAMLError as exc:
        raise InputError(f"invalid YAML: {' '.join(str(exc).split())}", file=file) from None
    except RecursionError:
        raise InputError("nested too deeply", file=file) from None
    finally:
        if loader is not None:
            loader.dispose()
    lines: dict[str, int] = {}
    if root is not None:
        _index(root, "", lines, set())
    return Source(file=file, data=data, lines=lines)


def read_yaml(path: str | Path, max_nodes: int = MAX_NODES) -> Source:
    """Read and parse a YAML file; a missing, unreadable or oversized file is an InputError."""
    path = Path(path)
    try:
        if path.is_dir():
            raise InputError("is a folder, not a file", file=str(path))
        with path.open("rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise InputError(f"larger than {MAX_FILE_BYTES // (1024 * 1024)} MiB", file=str(path))
        text = raw.decode("utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read: {exc}", file=str(path)) from None
    return parse_yaml(text, str(path), max_nodes)
