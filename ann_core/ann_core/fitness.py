"""Fitness functions for the evolution task mode, found by name in a fixed registry.

ann_core knows nothing of robots or simulators: whoever can score a network registers a
*fitness provider* under a name, and a case file names it (`fitness: NAME`).  A provider
is an object with

    options: dict            the options a case may set (`options: {...}`), with defaults
    __call__(net, episode, options) -> float | (float, steps)
                             the score of one episode (higher is better) of `net`, episode
                             `episode` (0, 1, ...: the same index means the same episode for
                             every candidate), and how many environment steps it took

The registry is ann_core's own providers (`rows`, below) and the entry points of the
group `ann_core.fitness` that installed packages declare (this project's `epuck_gym`
declares `epuck-avoid` and `epuck-seek`): a name is looked up, never imported from the
case file.  A provider must be importable by name in a fresh process: episodes run in
worker processes, or on other machines.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from importlib import metadata
from typing import Any, Mapping

import numpy as np

GROUP = "ann_core.fitness"


@dataclass(frozen=True)
class RowsFitness:
    """Minus the total squared error on the task's own input/output rows (one episode: all
    rows), so a supervised case can be solved by evolution too, with no simulator."""
    options: dict = field(default_factory=dict)

    def __call__(self, net, episode: int, options: Mapping[str, Any]) -> tuple[float, int]:
        inputs, outputs = np.asarray(options["input"], float), np.asarray(options["output"], float)
        net.reset()
        actual = np.vstack([net.run(x) for x in inputs])
        return -float(np.sum((outputs - actual) ** 2)), len(inputs)


BUILTIN = {"rows": RowsFitness()}


def names() -> list[str]:
    """Every registered provider name."""
    return sorted(set(BUILTIN) | {ep.name for ep in metadata.entry_points(group=GROUP)})


def resolve(name: str):
    """The provider registered as `name`; KeyError when there is none."""
    if name in BUILTIN:
        return BUILTIN[name]
    for ep in metadata.entry_points(group=GROUP):
        if ep.name == name:
            return ep.load()
    raise KeyError(name)


@lru_cache(maxsize=None)
def provider(name: str):
    """`resolve(name)`, looked up once per process: the workers call it for every episode."""
    return resolve(name)


def score_and_steps(value) -> tuple[float, int]:
    """A provider's answer as (score, environment steps)."""
    if isinstance(value, tuple):
        return float(value[0]), int(value[1])
    return float(value), 0
