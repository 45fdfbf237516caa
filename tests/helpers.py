"""Small builders shared by the tests without ROS: ann_core scripts, the backends, a camera image."""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ann_core.case import load_case
from ann_core.evolution import evolve
from ann_core.network import generate
from ann_core.script import ScriptSpec, parse_script
from epuck_common import epuck
from safeio.yamlfile import parse_yaml

W, H = epuck.CAMERA_WIDTH, epuck.CAMERA_HEIGHT


def script(text: str, file: str = "test-script.yml") -> ScriptSpec:
    return parse_script(parse_yaml(textwrap.dedent(text), file))


def two_layer(pre_size: int, post_size: int, connection: str, extra: str = "",
              bias: bool = False) -> ScriptSpec:
    return script(f"""
        layers:
          a: {{size: {pre_size}, bias_node: {str(bias).lower()}}}
          b: {{size: {post_size}}}
        links:
          ab: {{pre: a, post: b, connection_type: {connection}, weights: 1.0 {extra}}}
        order: [a, b]
    """)


def on_every_backend(run) -> list:
    """`run(backend)` in this process, on two local worker processes and on a local Ray of
    2 CPUs (loopback only): the three answers, in that order."""
    from ann_core.backends import LocalBackend, RayBackend
    answers = [run(LocalBackend(1))]
    for make in (lambda: LocalBackend(2), lambda: RayBackend(workers=2)):
        backend = make()
        try:
            answers.append(run(backend))
        finally:
            backend.close()
    return answers


def image_for(row, encoding="rgb8"):
    """A camera image with a green block filling the middle columns of each active sector."""
    rgb = np.empty((H, W, 3), dtype=np.uint8)
    rgb[: H // 2] = (140, 178, 229)              # background
    rgb[H // 2:] = (217, 217, 204)               # floor
    for k, part in enumerate(np.array_split(np.arange(W), 5)):
        if row[k] > 0.5:
            cols = part[1:-1]
            rgb[14:26, cols[0]:cols[-1] + 1] = (26, 204, 26)
    channels = {"rgb8": [0, 1, 2], "bgr8": [2, 1, 0], "rgba8": [0, 1, 2, None], "bgra8": [2, 1, 0, None]}[encoding]
    planes = [rgb[:, :, c] if c is not None else np.full((H, W), 255, np.uint8) for c in channels]
    return np.stack(planes, axis=2).tobytes(), len(channels) * W


# ---- evolution and REINFORCE cases on the `rows` fitness (no simulator) ----

XOR_ROWS = """
    input: ['0 0', '0 1', '1 0', '1 1']
    output: ['0', '1', '1', '0']
"""


def xor_evolution_case(folder: Path, generations: int = 12, population: int = 8, extra: str = "") -> Path:
    path = folder / f"xor_evolve_{generations}.yml"
    path.write_text(textwrap.dedent(f"""
        script: learn_xor
        tasks:
          - mode: training-evolution
            fitness: rows
            generations: {generations}
            population: {population}
            sigma: 1.0
            seed: 3
        """) + textwrap.indent(textwrap.dedent(XOR_ROWS), "    ") + extra)
    return path


INPUT = ['0 0', '0 1', '1 0', '1 1']
OR = ['0', '1', '1', '1']


def or_reinforce_case(folder: Path, generations: int = 20, population: int = 8, output=OR, extra: str = "") -> Path:
    path = folder / f"or_reinforce_{generations}.yml"
    path.write_text(textwrap.dedent(f"""
        script: learn_xor
        tasks:
          - mode: training-reinforce
            fitness: rows
            generations: {generations}
            population: {population}
            sigma: 0.1
            learning_rate: 0.1
            seed: 3
            input: {INPUT}
            output: {list(output)}
        """) + extra)
    return path


def evolve_case(case_path: Path, backend):
    """The case's first task (training-evolution or -reinforce) run from a network of seed
    0: (the network kept, the run's state)."""
    case = load_case(case_path)
    net = generate(case.script, seed=0)
    return net, evolve(net, case.tasks[0], backend)


# ---- worlds and readings several tests share ----

# Two robots face each other in the middle of a 1 m arena, each with a target of its own.
FACING = """\
arena: {width: 1.0, height: 1.0}
blocks:
  - {name: green, pose: [0.4, 0.4], color: green}
  - {name: red, pose: [-0.4, 0.4], color: red}
robots:
  - {name: left, pose: [-0.05, 0.0, 0.0], color: brown, target: green}
  - {name: right, pose: [0.05, 0.0, 3.14159265], color: [0.3, 0.3, 0.6], target: red}
"""

FREE = np.full(6, np.inf)                            # ps5 ps6 ps7 ps0 ps1 ps2: nothing within range


def front_ranges(**near: float) -> np.ndarray:
    """(6,) front ranges, left to right, with the named sensors at these distances (m)."""
    from epuck_control.avoid import INPUTS
    r = FREE.copy()
    for name, d in near.items():
        r[INPUTS.index(name)] = d
    return r
