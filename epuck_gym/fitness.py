"""Fitness providers for ann_core's training-evolution tasks: a candidate network in one
slot of the full controller (avoidance, or seek), the other layers from their files,
driven through episodes of the ROS-free simulator.

Registered (pyproject entry points, group ann_core.fitness) as `epuck-avoid` and
`epuck-seek`.  Episode k runs world k of the world set (the families in turn, from
`world_seed`: never the worlds `evaluate` measures on by default) with noise seed k, for
at most `budget_s` s; validation episode k (ann_core's episode VALIDATION + k) runs world
k of `validation_families` from `world_seed + 1`.  Each scores

    spl_weight * SPL + success_weight * S - collision_penalty * collisions
        + progress_weight * (1 - d_end / d_start)

S = 1 when the target was reached, SPL = S * L / max(P, L) as `evaluate` measures it,
d the shortest collision-free path from the robot to the target (start and end of the
episode), so a failed episode still tells near from far.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

OPTIONS = {
    "families": ["open-2", "open-6", "open-10", "colors", "behind", "facing-wall", "corridor", "movable"],
    # where validation episodes (ann_core's `validation:`) come from: every family in turn,
    # as `evaluate --family all` weighs them, other worlds than the training ones
    "validation_families": ["open-2", "open-6", "open-10", "arena-2m", "colors", "behind", "facing-wall",
                            "corridor", "movable"],
    "worlds": [],                 # world files, folders or globs instead of families
    "world_seed": 1000,
    "budget_s": 60.0,
    "avoid_network": "",          # the other slots' networks ("": the shipped ones)
    "seek_network": "",
    "wander_network": "",
    "spl_weight": 1.0,
    "success_weight": 0.5,
    "collision_penalty": 0.2,
    "progress_weight": 0.5,
}


@lru_cache(maxsize=8)
def _worlds(families: tuple, seed: int, files: tuple):
    from .worlds import world_set
    return world_set(families if not files else None, seed, files or None)


@lru_cache(maxsize=16)
def _network(path: str, what: str):
    from avoid_node.layer import INPUTS as AVOID_INPUTS
    from epuck_common.networks import load_layer_network, packaged
    from seek_node.preprocess import SECTORS
    from wander_node.layer import INPUTS as WANDER_INPUTS
    sizes = {"avoidance": (len(AVOID_INPUTS), 2), "seek": (SECTORS, 2), "wander": (len(WANDER_INPUTS), 2)}[what]
    return load_layer_network(path or packaged(what), *sizes, what)


@dataclass(frozen=True)
class ControllerFitness:
    """The full controller (avoid, seek, wander, arbiter) with the candidate in `slot`."""
    slot: str                                 # "avoidance" or "seek"
    options: dict = field(default_factory=lambda: dict(OPTIONS))

    @property
    def summary(self) -> str:
        return (f"the candidate as the {self.slot} network of the full controller, scored on simulator "
                f"episodes (epuck_gym/fitness.py)")

    def check(self, options: dict) -> str | None:
        from .worlds import check
        problem = check(tuple(options["families"]), tuple(options["worlds"]))
        if problem:
            return f"{'worlds' if options['worlds'] else 'families'}: {problem}"
        problem = check(tuple(options["validation_families"]), ())
        if problem:
            return f"validation_families: {problem}"
        if options["budget_s"] <= 0:
            return "budget_s: must be positive"
        for key, what in (("avoid_network", "avoidance"), ("seek_network", "seek"), ("wander_network", "wander")):
            if options[key]:
                try:
                    _network(options[key], what)
                except Exception as err:          # InputError and OSError: the file's own words
                    return f"{key}: {err}"
        if options["worlds"]:
            try:
                _worlds((), options["world_seed"], tuple(options["worlds"]))
            except Exception as err:
                return f"worlds: {err}"
        return None

    def __call__(self, net, episode: int, options: dict) -> tuple[float, int]:
        from epuck_bringup.controllers import AnnController
        from epuck_bringup.episode import run_fast
        from epuck_bringup.evaluate import spl
        from epuck_bringup.system import target_color

        from ann_core.evolution import VALIDATION
        if episode >= VALIDATION:
            worlds = _worlds(tuple(options["validation_families"]), int(options["world_seed"]) + 1, ())
            episode -= VALIDATION
        else:
            worlds = _worlds(tuple(options["families"]), int(options["world_seed"]), tuple(options["worlds"]))
        cfg = worlds.config(episode)
        color = target_color(cfg, cfg.robots[0]) or "green"
        # the full controller as the launcher runs it, its networks the cached ones but the candidate's
        controller = AnnController(
            net if self.slot == "avoidance" else _network(options["avoid_network"], "avoidance"),
            net if self.slot == "seek" else _network(options["seek_network"], "seek"), color,
            wander_network=_network(options["wander_network"], "wander"))
        out = run_fast(cfg, episode, controller, float(options["budget_s"]))
        distance = worlds.distance(episode)
        d_start = distance(*cfg.robots[0].pose[:2])
        _, x, y, _ = out.trajectory[-1]
        d_end = 0.0 if out.reached_target else distance(x, y)
        progress = 1.0 - d_end / d_start if d_start > 0 and math.isfinite(d_start) and math.isfinite(d_end) else 0.0
        s = float(out.reached_target)
        score = (options["spl_weight"] * spl(out.reached_target, d_start, out.path_length_m)
                 + options["success_weight"] * s - options["collision_penalty"] * out.collisions
                 + options["progress_weight"] * max(-1.0, progress))
        return score, len(out.trajectory) - 1


AVOID = ControllerFitness("avoidance")
SEEK = ControllerFitness("seek")
