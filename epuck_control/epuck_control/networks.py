"""Loading a controller layer's trained network, with the shape the layer needs."""
from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

from ann_core import serialize
from ann_core.network import Ann
from safeio.yamlfile import read_yaml


def packaged(name: str) -> str:
    """Path of a network shipped with ann_core (`avoidance`, `seek`, `learn_xor`)."""
    return str(Path(str(resources.files("ann_core"))) / "networks" / f"{name}.net.yml")


def load_layer_network(path: str, inputs: int, outputs: int, what: str) -> Ann:
    """Load a network file and check it takes `inputs` values and gives `outputs`."""
    net = serialize.load(path)
    if net.input.size != inputs or net.output.size != outputs:
        field = f"layers.{net.spec.input_layer if net.input.size != inputs else net.spec.output_layer}.size"
        raise read_yaml(path).error(field, f"the network is {net.input.size}-in {net.output.size}-out, "
                                           f"the {what} layer needs {inputs} inputs and {outputs} outputs")
    return net


def suggestion_of(outputs) -> tuple[float, float]:
    """A layer network's two outputs as its (left, right) suggestion; ValueError when they
    are not finite (a layer never suggests NaN or infinity)."""
    left, right = float(outputs[0]), float(outputs[1])
    if not (math.isfinite(left) and math.isfinite(right)):
        raise ValueError(f"the network gave a non-finite output ({left}, {right})")
    return left, right
