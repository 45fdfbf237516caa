"""Fitness providers for ann_core's training-evolution tasks: a candidate network in one
slot of the full controller (avoidance, or seek), the other layers from their files,
driven through episodes of the ROS-free simulator.  `controllers` names the controllers
each episode is run in, its score their mean: "full" is the launcher's (wander layer, seek
weight `seek_weight`, the arbiter's safety reflex), "no-reflex" the same without the
reflex, where every collision is the networks' own doing (with the reflex nearly none are
left to see); both, and the networks are scored for the launcher's controller and for
avoiding obstacles themselves.

Registered (pyproject entry points, group ann_core.fitness) as `epuck-avoid` and
`epuck-seek`.  Episode k runs world k of the world set (the families in turn, from
`world_seed`: never the worlds `evaluate` measures on by default) with noise seed k, for
at most `budget_s` s; validation episode k (ann_core's episode VALIDATION + k) runs world
k of `validation_families` from `world_seed + 1`.  Each scores

    spl_weight * SPL + success_weight * S - collision_penalty * collisions
        + progress_weight * (1 - d_end / d_start) - near_penalty * t_near
        - anchor_penalty * D

S = 1 when the target was reached, SPL = S * L / max(P, L) as `evaluate` measures it,
d the shortest collision-free path from the robot to the target (start and end of the
episode), so a failed episode still tells near from far; t_near the seconds in which some
IR sensor read nearer than `near_m` (the last centimetre before a contact; Floreano and
Mondada's evolved avoidance penalised the strongest proximity reading in the same spirit).
Off by default: measured on the avoidance case's training worlds, the episodes that come
that near are the ones that collide, so it is no denser a signal than the collisions.

D is how far the candidate's behaviour has moved from the anchor network's (`anchor_network`,
by default the slot's shipped network, where `make evolve` starts): the mean over every
input pattern the layer can see (its inputs are thresholded to 0 or 1: 2^6 patterns for
the avoidance layer, 2^5 for seek) of the squared difference of the two networks' outputs.
Why: a handful of patterns make up most frames (no obstacle seen: 58 % of the avoidance
layer's; one side sensor: 24 %), the rest are the wall ends, corners and gaps of 0.1-1 %
of the frames where the rare collisions and failures happen.  Episodes select a candidate's
outputs on the common patterns and cannot see the rare ones, on which CMA-ES's steps then
drift freely; the anchor keeps the start's behaviour where the episodes say nothing, so a
change has to pay for itself in episodes.  0 (off) by default.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from ann_core.episodes import VALIDATION
from epuck_common.epuck import CONTROL_PERIOD as CONTROL_PERIOD_S
from epuck_control import learned
from epuck_control.avoid import INPUTS as AVOID_INPUTS
from epuck_control.color import DEFAULT_COLOR, SECTORS
from epuck_control.networks import load_layer_network, packaged
from epuck_control.settings import REFLEX, SEEK_WEIGHT
from epuck_control.wander import INPUTS as WANDER_INPUTS
from epuck_eval.controllers import AnnController, LearnedController
from epuck_eval.episode import run_fast
from epuck_eval.evaluate import spl
from epuck_eval.families import BASIC
from epuck_eval.targets import target_color
from epuck_gym.worlds import TRAINING_FAMILIES, check, world_set

OPTIONS = {
    "families": list(TRAINING_FAMILIES),
    # where validation episodes (ann_core's `validation:`) come from: every family in turn,
    # as `evaluate --family all` weighs them, other worlds than the training ones
    "validation_families": list(BASIC),
    "worlds": [],                 # world files, folders or globs instead of families
    "world_seed": 1000,
    "budget_s": 60.0,
    "avoid_network": "",          # the other slots' networks ("": the shipped ones)
    "seek_network": "",
    "wander_network": "",
    "controllers": ["full"],      # each episode in each of these ("full", "no-reflex"), scored by their mean
    "seek_weight": SEEK_WEIGHT,   # the arbiter's weight of the seek layer (the report's: 0.1)
    "spl_weight": 1.0,
    "success_weight": 0.5,
    "collision_penalty": 0.2,
    "progress_weight": 0.5,
    "near_penalty": 0.0,          # per second with some IR range below near_m
    "near_m": 0.01,
    "anchor_penalty": 0.0,        # per unit of D, the mean squared output change from the anchor
    "anchor_network": "",         # "": the slot's shipped network
}


# a controller's name -> the arbiter's reflex on or off in it
CONTROLLERS = {"full": REFLEX, "no-reflex": False}


@lru_cache(maxsize=8)
def _worlds(families: tuple, seed: int, files: tuple):
    return world_set(families if not files else None, seed, files or None)


@lru_cache(maxsize=16)
def _network(path: str, what: str):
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
        problem = check(tuple(options["families"]), tuple(options["worlds"]))
        if problem:
            return f"{'worlds' if options['worlds'] else 'families'}: {problem}"
        problem = check(tuple(options["validation_families"]), ())
        if problem:
            return f"validation_families: {problem}"
        if options["budget_s"] <= 0:
            return "budget_s: must be positive"
        if options["near_penalty"] < 0 or options["near_m"] <= 0:
            return "near_penalty: must not be negative, near_m positive"
        if not 0.0 <= options["anchor_penalty"] <= 1e6:
            return "anchor_penalty: must be a number in 0..1e6"
        unknown = [c for c in options["controllers"] if c not in CONTROLLERS]
        if unknown or len(set(options["controllers"])) != len(options["controllers"]):
            return f"controllers: expected distinct names from {', '.join(CONTROLLERS)}, got {options['controllers']}"
        if not 0.0 <= options["seek_weight"] <= 10.0:
            return "seek_weight: must be between 0 and 10"
        for key, what in (("avoid_network", "avoidance"), ("seek_network", "seek"), ("wander_network", "wander"),
                          ("anchor_network", self.slot)):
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
        """The episode's score in each of the option's controllers, their mean; the steps of all."""
        runs = [self._run(net, episode, options, CONTROLLERS[c]) for c in options["controllers"]]
        return sum(score for score, _ in runs) / len(runs), sum(steps for _, steps in runs)

    def _run(self, net, episode: int, options: dict, reflex: bool) -> tuple[float, int]:

        if episode >= VALIDATION:
            worlds = _worlds(tuple(options["validation_families"]), int(options["world_seed"]) + 1, ())
            episode -= VALIDATION
        else:
            worlds = _worlds(tuple(options["families"]), int(options["world_seed"]), tuple(options["worlds"]))
        cfg = worlds.config(episode)
        color = target_color(cfg, cfg.robots[0]) or DEFAULT_COLOR
        # the full controller as the launcher runs it (with or without the reflex), its networks
        # the cached ones but the candidate's
        controller = AnnController(
            net if self.slot == "avoidance" else _network(options["avoid_network"], "avoidance"),
            net if self.slot == "seek" else _network(options["seek_network"], "seek"), color,
            wander_network=_network(options["wander_network"], "wander"),
            reflex=reflex, seek_weight=float(options["seek_weight"]))
        # the near-contact count only when it is scored: it reads every frame's ranges
        watch = NearWatch(controller, float(options["near_m"])) if options["near_penalty"] > 0 else None
        out = run_fast(cfg, episode, watch or controller, float(options["budget_s"]))
        near_s = watch.near_frames * CONTROL_PERIOD_S if watch else 0.0
        score = episode_score(out, cfg, worlds.distance(episode), options) - options["near_penalty"] * near_s
        if options["anchor_penalty"] > 0:
            score -= options["anchor_penalty"] * behaviour_change(net, _anchor_outputs(options["anchor_network"], self.slot))
        return score, len(out.trajectory) - 1


def episode_score(out, cfg, distance, options: dict) -> float:
    """spl_weight SPL + success_weight S - collision_penalty collisions + progress_weight
    progress of one run (`distance`: its world's DistanceField)."""
    d_start = distance(*cfg.robots[0].pose[:2])
    _, x, y, _ = out.trajectory[-1]
    d_end = 0.0 if out.reached_target else distance(x, y)
    progress = 1.0 - d_end / d_start if d_start > 0 and math.isfinite(d_start) and math.isfinite(d_end) else 0.0
    return (options["spl_weight"] * spl(out.reached_target, d_start, out.path_length_m)
            + options["success_weight"] * float(out.reached_target) - options["collision_penalty"] * out.collisions
            + options["progress_weight"] * max(-1.0, progress))


LEARNED_OPTIONS = {
    "families": list(TRAINING_FAMILIES),
    "validation_families": list(BASIC),
    "world_seed": 3000,           # neither make learn's worlds (1000, 1500) nor evaluate's
    "budget_s": 40.0,
    "networks": "",               # the folder of the other two learned networks ("": the shipped ones)
    "spl_weight": 1.0,
    "success_weight": 0.5,
    "collision_penalty": 0.5,
    "progress_weight": 0.5,
}


@dataclass(frozen=True)
class LearnedFitness:
    """The learned controller (epuck_control/learned.py) with the candidate as its `slot`
    network (avoid, seek or fusion), the other two from `networks`: CMA-ES started from the
    imitation's result (`python -m epuck_gym.learn --evolve G`)."""
    slot: str
    options: dict = field(default_factory=lambda: dict(LEARNED_OPTIONS))

    @property
    def summary(self) -> str:
        return f"the candidate as the learned controller's {self.slot} network, scored on simulator episodes"

    def check(self, options: dict) -> str | None:
        problem = check(tuple(options["families"]), ()) or check(tuple(options["validation_families"]), ())
        if problem:
            return f"families: {problem}"
        if options["budget_s"] <= 0:
            return "budget_s: must be positive"
        try:
            _learned_networks(options["networks"])
        except Exception as err:                  # InputError and OSError: the file's own words
            return f"networks: {err}"
        return None

    def __call__(self, net, episode: int, options: dict) -> tuple[float, int]:
        if episode >= VALIDATION:
            worlds = _worlds(tuple(options["validation_families"]), int(options["world_seed"]) + 1, ())
            episode -= VALIDATION
        else:
            worlds = _worlds(tuple(options["families"]), int(options["world_seed"]), ())
        cfg = worlds.config(episode)
        nets = {**_learned_networks(options["networks"]), self.slot: net}
        controller = LearnedController(target_color(cfg, cfg.robots[0]) or DEFAULT_COLOR, networks=nets)
        out = run_fast(cfg, episode, controller, float(options["budget_s"]))
        return episode_score(out, cfg, worlds.distance(episode), options), len(out.trajectory) - 1


@lru_cache(maxsize=4)
def _learned_networks(folder: str) -> dict:
    return {name: learned.load(name, str(Path(folder) / f"{name}.net.yml") if folder else None)
            for name in learned.SIZES}


def binary_patterns(n: int) -> np.ndarray:
    """(2^n, n): every input a layer with n thresholded inputs can see."""
    return ((np.arange(2 ** n)[:, None] >> np.arange(n)[::-1]) & 1).astype(float)


def pattern_outputs(net) -> np.ndarray:
    """(2^n, outputs): the network's outputs on every binary input pattern, in
    `binary_patterns` order."""
    return np.array([net.run(p) for p in binary_patterns(net.input.size)])


@lru_cache(maxsize=8)
def _anchor_outputs(path: str, slot: str) -> np.ndarray:
    return pattern_outputs(_network(path, slot))


def behaviour_change(net, anchor) -> float:
    """D: the mean over every binary input pattern of the squared difference of the two
    networks' outputs (summed over the outputs); `anchor` a network or its
    `pattern_outputs` (the anchor of a run is the same for every episode)."""
    reference = anchor if isinstance(anchor, np.ndarray) else pattern_outputs(anchor)
    diff = pattern_outputs(net) - reference                              # (2^n, outputs)
    return float((diff ** 2).sum(axis=1).mean())


class NearWatch:
    """A controller passed through, counting the frames in which some IR sensor reads
    nearer than `near_m`."""
    uses_odometry = True

    def __init__(self, controller, near_m: float) -> None:
        self.controller, self.near_m, self.near_frames = controller, near_m, 0

    def command(self, t, ranges, rgb, odom=None):
        if ranges.min() < self.near_m:
            self.near_frames += 1
        return self.controller.command(t, ranges, rgb, odom)


AVOID = ControllerFitness("avoidance")
SEEK = ControllerFitness("seek")
LEARNED_FUSION = LearnedFitness("fusion")
