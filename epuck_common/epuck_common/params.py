"""Declaring a node's parameters: typed, described, bounded, read once (no ROS logic here
beyond the declaration itself).

Users type numbers as they think of them: `-p threshold:=120` is an integer to ROS, so a
float parameter is declared with dynamic typing and an integer is taken as that float.
Every value is checked at start; a bad one stops the node with one line (an InputError,
exit code 2).  What `ros2 param describe` shows comes from the declaration: the
description, the bounds (FloatingPointRange / IntegerRange) and `read_only` for every
parameter that is read only at start.  A parameter changed at run time either takes effect
(those declared `live`, through their check, from the next frame) or is refused with the
reason (`successful=False`); setting a read-only one to the value it has succeeds, so that
`ros2 param load` of a node's own `ros2 param dump` goes through.
"""
from __future__ import annotations

import math
from typing import Any, Callable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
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
        # Declared with the description only, so that a bad value is refused by our check's
        # words below; the full descriptor (bounds, read-only) is set once it passed.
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
        full = describe(kind, description, low, high, above, read_only=live is None)
        full.type = self.node.get_parameter(name).type_.value
        self.node.set_descriptor(name, full)
        self._checks[name] = (kind, validate)
        if live is not None:
            self._live[name] = live
        return value

    def make_live(self, name: str, live: Callable[[Any], None]) -> None:
        """`name`, declared before, takes changes at run time through `live` (as if declared
        with it): for a node whose parameters map onto its logic's fields in a table."""
        self._live[name] = live
        descriptor = self.node.describe_parameter(name)
        descriptor.read_only = False
        self.node.set_descriptor(name, descriptor)

    def done(self) -> None:
        """From now on, changes at run time go through `live` or are refused; a read-only
        parameter set to its own value is let through (rclpy itself refuses every set of a
        read-only parameter)."""
        self.node.add_on_set_parameters_callback(self._on_set)
        node = self.node
        set_each, set_atomically = node.set_parameters, node.set_parameters_atomically

        def set_parameters(parameters):
            return [_read_only_result(node, p) or set_each([p])[0] for p in parameters]

        def set_parameters_atomically(parameters):
            results = [(p, _read_only_result(node, p)) for p in parameters]
            refused = next((r for _, r in results if r is not None and not r.successful), None)
            rest = [p for p, r in results if r is None]
            return refused or (set_atomically(rest) if rest else SetParametersResult(successful=True))

        # on the instance: the parameter services call node.set_parameters_atomically
        node.set_parameters, node.set_parameters_atomically = set_parameters, set_parameters_atomically

    def _on_set(self, params) -> SetParametersResult:
        changes = []
        for p in params:
            if p.name not in self._live:
                continue                                    # use_sim_time and rclpy's own
            value, problem = self._checks[p.name][1](p.value)
            if problem:
                return SetParametersResult(successful=False, reason=f"{p.name}: {problem}")
            changes.append((self._live[p.name], value))
        for apply, value in changes:
            apply(value)
        return SetParametersResult(successful=True)


def _read_only_result(node, p) -> SetParametersResult | None:
    """For a read-only parameter of `node`: success when `p` sets it to its own value (the
    number as a float equals it), else the refusal with the reason; None for the others."""
    if not node.has_parameter(p.name) or not node.describe_parameter(p.name).read_only:
        return None
    now = node.get_parameter(p.name).value
    same = p.value == now and type(p.value) is type(now) or (
        isinstance(now, float) and isinstance(p.value, int) and not isinstance(p.value, bool) and p.value == now)
    return SetParametersResult(successful=True) if same else SetParametersResult(
        successful=False, reason=f"{p.name} is read at start (read-only): restart the node to change it")


BIG = 2 ** 63 - 1


def describe(kind: type, description: str, low: float | None, high: float | None, above: float | None,
             read_only: bool) -> ParameterDescriptor:
    """The descriptor `ros2 param describe` shows: the bounds as a range (an exclusive lower
    bound as the range's start, said in additional_constraints), read-only when read at start."""
    d = ParameterDescriptor(description=description, dynamic_typing=kind is float, read_only=read_only)
    start = low if low is not None else above
    if kind is float and (start is not None or high is not None):
        d.floating_point_range = [FloatingPointRange(from_value=float("-inf") if start is None else float(start),
                                                     to_value=float("inf") if high is None else float(high))]
    elif kind is int and (start is not None or high is not None):
        d.integer_range = [IntegerRange(from_value=-BIG if start is None else int(start),
                                        to_value=BIG if high is None else int(high), step=1)]
    if above is not None:
        d.additional_constraints = f"more than {above:g}"
    return d
