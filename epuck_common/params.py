"""Declaring a described, typed parameter in one call (read once, at start)."""
from __future__ import annotations

from rcl_interfaces.msg import ParameterDescriptor


def declare(node, name: str, default, description: str):
    """Declare `name` with a typed default and a description; return its value."""
    return node.declare_parameter(name, default, ParameterDescriptor(description=description)).value
