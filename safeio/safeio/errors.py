"""The one error type: bad input, reported as a single line.

Every problem with an input file (script, case, network, world) is raised as `InputError`, which
knows the file, the YAML path of the field (`links.input_hidden.pre`) and, where the
loader could find it, the line.  The command line prints `str(err)` and exits 2.
"""
from __future__ import annotations

import difflib
import sys
from typing import Iterable


class InputError(Exception):
    """Bad input: one line naming the file, the field and the line."""

    def __init__(self, message: str, *, file: str | None = None, path: str = "",
                 line: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.path = path
        self.line = line

    def __str__(self) -> str:
        where = self.file or "<input>"
        if self.line is not None:
            where += f":{self.line}"
        field = f" {self.path}:" if self.path else ""
        return one_line(f"{where}:{field} {self.message}")


def check_each(files, describe) -> int:
    """`check FILE...` for any kind of file: "FILE: ok, <describe(FILE)>" on stdout, or the
    file's one-line error on stderr; exit code 0, or 2 when any file is bad."""
    code = 0
    for path in files:
        try:
            print(f"{path}: ok, {describe(path)}")
        except InputError as err:
            print(f"error: {err}", file=sys.stderr)
            code = 2
    return code


def one_line(text: str) -> str:
    """The text on one line: control characters (a newline in a key, say) written as escapes."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """' (did you mean 'x'?)' for the nearest choice, or '' when nothing is near."""
    near = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean '{near[0]}'?)" if near else ""
