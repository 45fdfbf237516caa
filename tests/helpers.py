"""Small builders shared by the ann_core tests."""
from __future__ import annotations

import textwrap

from ann_core.script import ScriptSpec, parse_script
from safeio.yamlfile import parse_yaml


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
