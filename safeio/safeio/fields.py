"""Typed field readers shared by the script, case, network and world parsers.

Each reader takes the Source (for the error's file and line), the dotted path of the
field and its raw value, and returns the typed value or raises one InputError.
"""
from __future__ import annotations

import math
from typing import Any, Iterable, Mapping

from safeio.errors import did_you_mean
from safeio.yamlfile import Source


def mapping(src: Source, path: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, dict):
        raise src.error(path, f"expected a mapping, got {_kind(value)}")
    return value


def check_keys(src: Source, path: str, value: Mapping[str, Any], allowed: Iterable[str]) -> None:
    allowed = list(allowed)
    for key in value:
        if key not in allowed:
            where = f"{path}.{key}" if path else str(key)
            raise src.error(where, f"unknown key '{key}'{did_you_mean(key, allowed)}")


def number(src: Source, path: str, value: Any, magnitude: float | None = None) -> float:
    """A finite number; with `magnitude`, at most that in absolute value."""
    # bool is an int in Python; `true` is never a number here.
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise src.error(path, f"expected a number, got {_kind(value)}")
    try:
        x = float(value)
    except OverflowError:                 # an int too large for a float
        raise src.error(path, "expected a finite number, got a huge one") from None
    if not math.isfinite(x):
        raise src.error(path, f"expected a finite number, got {value}")
    if magnitude is not None and abs(x) > magnitude:
        raise src.error(path, f"must be within +-{magnitude:g}, got {value:g}")
    return x


def positive_int(src: Source, path: str, value: Any, minimum: int = 1, maximum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise src.error(path, f"expected a whole number, got {_kind(value)}")
    if value < minimum:
        raise src.error(path, f"must be at least {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise src.error(path, f"must be at most {maximum:,}, got {value:,}")
    return value


def boolean(src: Source, path: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise src.error(path, f"expected true or false, got {_kind(value)}")
    return value


def text(src: Source, path: str, value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise src.error(path, f"expected a name, got {_kind(value)}")
    return value


def choice(src: Source, path: str, value: Any, choices: Iterable[str], what: str) -> str:
    choices = list(choices)
    name = text(src, path, value)
    if name not in choices:
        raise src.error(path, f"unknown {what} '{name}'{did_you_mean(name, choices)}; "
                              f"known: {', '.join(choices)}")
    return name


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"'{str(value).lower()}'"
    if isinstance(value, (int, float)):
        return f"the number {value}"
    if isinstance(value, str):
        return f"the text '{value}'" if len(value) < 40 else "a text"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__
