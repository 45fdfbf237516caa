"""Safe YAML reading that remembers where each field stands, with bounded cost.

The document is composed once with PyYAML's SafeLoader (which builds a node tree and
executes nothing: no Python object is ever constructed from a tag), checked, then
constructed into plain data from that same tree.  While composing, the loader counts
aliases and nesting depth; before anything walks the tree, its size *with aliases
expanded* is counted against a budget, so an alias bomb ("billion laughs"), a deeply
nested or a self-referring document is refused with one line instead of eating memory
or the stack.  The line of every mapping key and sequence item is recorded under its
dotted path (`links.input_hidden.pre`, `tasks.0.input.3`).

Limits (each refused with an InputError naming the file and, where known, the line):
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import InputError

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


class _BoundedLoader(yaml.SafeLoader):
    """SafeLoader that refuses too many aliases and too deep a nesting while composing."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                mark = self.peek_event().start_mark
                raise _Refused(f"more than {MAX_ALIASES} aliases", mark.line + 1)
        self._depth += 1
        if self._depth > MAX_DEPTH:
            mark = self.peek_event().start_mark
            raise _Refused(f"nested more than {MAX_DEPTH} levels deep", mark.line + 1)
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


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


def parse_yaml(text: str, file: str) -> Source:
    """Parse YAML text once; a syntax error or a refused document is an InputError."""
    if len(text) > MAX_FILE_BYTES:
        raise InputError(f"larger than {MAX_FILE_BYTES // (1024 * 1024)} MiB", file=file)
    loader = _BoundedLoader(text)
    try:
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
        raise InputError(f"invalid YAML: {exc}", file=file) from None
    except RecursionError:
        raise InputError("nested too deeply", file=file) from None
    finally:
        loader.dispose()
    lines: dict[str, int] = {}
    if root is not None:
        _index(root, "", lines, set())
    return Source(file=file, data=data, lines=lines)


def read_yaml(path: str | Path) -> Source:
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
    return parse_yaml(text, str(path))
