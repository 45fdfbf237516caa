"""Safe YAML reading that remembers where each field stands.

The data comes from `yaml.safe_load` (no Python objects are ever constructed from
tags).  Line numbers come from `yaml.compose` with the SafeLoader, which only builds
the node tree and executes nothing; we walk that tree once and record the line of
every mapping key and sequence item under its dotted path (`links.input_hidden.pre`,
`tasks.0.input.3`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import InputError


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


def _index(node: yaml.Node, prefix: str, lines: dict[str, int]) -> None:
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            path = f"{prefix}.{key.value}" if prefix else str(key.value)
            lines[path] = key.start_mark.line + 1
            _index(value, path, lines)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            path = f"{prefix}.{i}" if prefix else str(i)
            lines[path] = item.start_mark.line + 1
            _index(item, path, lines)


def parse_yaml(text: str, file: str) -> Source:
    """Parse YAML text; a syntax error becomes an InputError with its line."""
    try:
        data = yaml.safe_load(text)
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "invalid YAML"
        raise InputError(f"invalid YAML: {problem}", file=file, line=line) from None
    except yaml.YAMLError as exc:
        raise InputError(f"invalid YAML: {exc}", file=file) from None
    lines: dict[str, int] = {}
    if root is not None:
        _index(root, "", lines)
    return Source(file=file, data=data, lines=lines)


def read_yaml(path: str | Path) -> Source:
    """Read and parse a YAML file; a missing or unreadable file is an InputError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read: {exc}", file=str(path)) from None
    return parse_yaml(text, str(path))
