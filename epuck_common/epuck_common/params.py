"""Declaring a node's parameters: typed, described, bounded, read once (no ROS logic here
beyond the declaration itself).

Users type numbers as they think of them: `-p threshold:=120` is an integer to ROS, so a
float parameter is declared with dynamic typing and an integer is taken as that float.
Every value is checked at start; a bad one stops the node with one line (an InputError,
exit code 2).  A parameter changed at run time either takes effect (those declared
`live`, through their check) or is refused with the reason (`successful=False`).
"""
from __future__ import annotations

import math
from typing import Any, Callable

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

from safeio.errors import InputError


def _kind(default: Any) -> type:
    return bool if isinstance(default, bool) else type(default)


class Params:
    def __init__(self, node) -> None:
        self.node = node
        self._checks: dict[str, tuple[type, Callable[[Any], str | None]]] = {}
        self._live: dict[str, Callable[[Any], None]] = {}

    def declare(self, name: str, default, description: str, *, low: float | None = None,
                high: float | None = None, above: float | None = None,
                check: Callable[[Any], str | None] | None = None,
                live: Callable[[Any], None] | None = None):
        """Declare `name` and return its checked value.  `low`/`high` bound it (inclusive),
        `above` from below (exclusive); `check(value)` returns a reason to refuse, or None;
        `live(value)` applies a change made at run time (without it, changes are refused)."""
        kind = _kind(default)
        descriptor = ParameterDescriptor(description=description, dynamic_typing=kind is float)
        try:
            value = self.node.declare_parameter(name, default, descriptor).value
        except (InvalidParameterTypeException, InvalidParameterValueException) as err:
            given = getattr(err, "parameter", None)
            raise InputError(f"expected {kind.__name__}" + (f", got {given.value!r}" if given is not None else ""),
                             file=f"{self.node.get_name()} parameters", path=name) from None

        def validate(v: Any) -> tuple[Any, str | None]:
            if kind is float and isinstance(v, int) and not isinstance(v, bool):
                v = float(v)
            if not isinstance(v, kind) or (kind is int and isinstance(v, bool)):
                return v, f"expected {kind.__name__}, got {type(v).__name__} {v!r}"
            if kind in (int, float):
                if not math.isfinite(v):
                    return v, f"must be a finite number, got {v}"
                if low is not None and v < low:
                    return v, f"must be at least {low:g}, got {v:g}"
                if high is not None and v > high:
                    return v, f"must be at most {high:g}, got {v:g}"
                if above is not None and v <= above:
                    return v, f"must be more than {above:g}, got {v:g}"
            return v, check(v) if check is not None else None

        value, problem = validate(value)
        if problem:
            raise InputError(problem, file=f"{self.node.get_name()} parameters", path=name)
        self._checks[name] = (kind, validate)
        if live is not None:
            self._live[name] = live
        return value

    def done(self) -> None:
        """From now on, changes at run time go through `live` or are refused."""
        self.node.add_on_set_parameters_callback(self._on_set)

    def _on_set(self, params) -> SetParametersResult:
        changes = []
        for p in params:
            if p.name not in self._checks:
                continue                                    # use_sim_time and rclpy's own
            if p.name not in self._live:
                return SetParametersResult(successful=False,
                                           reason=f"{p.name} is read at start: restart the node to change it")
            value, problem = self._checks[p.name][1](p.value)
            if problem:
                return SetParametersResult(successful=False, reason=f"{p.name}: {problem}")
            changes.append((self._live[p.name], value))
        for apply, value in changes:
            apply(value)
        return SetParametersResult(successful=True)
