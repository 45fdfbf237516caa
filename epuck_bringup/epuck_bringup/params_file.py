"""ROS 2 parameter files as the launcher, the launch files and replay take them:
{node, /namespace/node or /**/node: {ros__parameters: {name: value}}}, checked before
anything starts (InputError naming the file, the field and the line)."""
from __future__ import annotations

from pathlib import Path

import yaml

from safeio import atomic
from safeio.yamlfile import read_yaml


def check_params_file(path: str) -> None:
    src = read_yaml(path)
    if not isinstance(src.data, dict) or not src.data:
        raise src.error("", "expected a mapping of node names to {ros__parameters: ...}")
    for node, body in src.data.items():
        if not isinstance(body, dict) or set(body) != {"ros__parameters"} or \
                not isinstance(body["ros__parameters"], dict):
            raise src.error(str(node), "expected ros__parameters: a mapping of parameter names to values")
        for name, value in body["ros__parameters"].items():
            if isinstance(value, dict):
                raise src.error(f"{node}.ros__parameters.{name}", "nested parameters are not used by these nodes")


def params_file_sets(path: str | None, name: str) -> bool:
    """True when a (checked) ROS 2 parameter file sets parameter `name` for some node."""
    if not path:
        return False
    return any(name in body["ros__parameters"] for body in read_yaml(path).data.values())


def in_any_namespace(path: str, folder: Path) -> str:
    """The (checked) parameter file the nodes of a namespaced run get: to rcl a key that is
    a bare node name (`arbiter_node:`) is that node in the root namespace, so under
    --namespace, or in a robot's namespace, it would reach no node.  Such keys are written
    as `/**/arbiter_node` (the node in any namespace) into a copy in `folder`; a file without
    them is passed as it is."""
    data = read_yaml(path).data
    if all(str(key).startswith("/") for key in data):
        return str(Path(path).resolve())
    moved = {key if str(key).startswith("/") else f"/**/{key}": body for key, body in data.items()}
    return str(atomic.write_text(Path(folder) / Path(path).name, yaml.safe_dump(moved, sort_keys=False)))
