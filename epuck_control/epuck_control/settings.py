"""The full controller's settings: what the nodes (their parameters' defaults), the
launcher, the in-process runner, the evaluation and the evolution run unless told otherwise.

The full controller adds to the report's rule the arbiter's safety reflex, with a second of
the avoidance layer's caution memory (`sweep.REFLEX_MEMORY`), and the seek layer at weight
0.6 in the fusion (docs/controller.md); `--no-reflex --seek-weight 0.1` (the launcher) or
epuck_bringup's config/report_rule.yaml (nodes started one by one) gives the report's back.
The plain classes (Fusion, ReflexConfig, Sweep) keep the report's values as their defaults.
"""
from __future__ import annotations

import math

from epuck_control.fusion import MAX_SEEK_WEIGHT

REFLEX = True
SEEK_WEIGHT = 0.6


def seek_weight_problem(weight: float) -> str | None:
    """Why `weight` cannot be the arbiter's seek_weight, or None (launcher and evaluate)."""
    if math.isfinite(weight) and 0.0 <= weight <= MAX_SEEK_WEIGHT:
        return None
    return f"must be a number in 0..{MAX_SEEK_WEIGHT:g} (the arbiter's seek_weight), got {weight}"
