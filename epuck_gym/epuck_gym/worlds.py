"""The worlds an environment or an evolution draws its episodes from (no ROS here).

Either generated families (epuck_eval.families, from `seed`) or world files (files,
folders, globs).  World k is of family `families[k mod F]`, so any count of episodes takes
the families in turn; a family named twice in the list comes up twice as often, each
time with a world of its own.  Worlds are built
once per process and kept, with their shortest-path distance fields (the progress reward
and SPL's L).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from epuck_eval.evaluate import world_paths
from epuck_eval.families import FAMILIES, generate, to_yaml
from epuck_eval.shortest_path import DistanceField
from epuck_eval.targets import check_targets
from epuck_sim_node.world import World
from epuck_sim_node.world_config import WorldConfig, load_world, parse_world
from safeio.yamlfile import parse_yaml

# The families an evolution trains on by default: every family but the 2 m arena (its long
# episodes cost the most and teach nothing the 1 m ones do not)
TRAINING_FAMILIES = ("open-2", "open-6", "open-10", "colors", "behind", "facing-wall", "corridor", "movable")
# Seeds of generated training worlds start here, far from evaluate's default (0, 1, ...):
# the worlds an evolution learns on are never the ones it is measured on
TRAINING_SEED = 1000


@dataclass(frozen=True)
class WorldSet:
    families: tuple[str, ...] = TRAINING_FAMILIES
    seed: int = TRAINING_SEED
    files: tuple[str, ...] = ()          # world files instead of families

    def __len__(self) -> int:
        """How many different worlds there are before they repeat (files), or 0: unbounded."""
        return len(self.files)

    def config(self, k: int) -> WorldConfig:
        return _config(self, k)

    def family_world(self, k: int) -> tuple[str, int]:
        """World k as (family, index of the world in that family)."""
        F = len(self.families)
        family = self.families[k % F]
        per_round = self.families.count(family)
        before = self.families[:k % F].count(family)          # earlier places of the same family
        return family, (k // F) * per_round + before

    def label(self, k: int) -> str:
        if self.files:
            return self.files[k % len(self.files)]
        family, i = self.family_world(k)
        return f"{family}_{self.seed}_{i:03d}"

    def distance(self, k: int):
        """World k's DistanceField (epuck_eval.shortest_path)."""
        return _distance(self, k)


def check(families=(), files=()) -> str | None:
    """What is wrong with a choice of worlds, or None."""
    for name in families:
        if name not in FAMILIES:
            return f"unknown family '{name}' (one of {', '.join(FAMILIES)})"
    if not families and not files:
        return "no worlds: give families or world files"
    return None


def world_set(families=None, seed: int = TRAINING_SEED, files=None) -> WorldSet:
    """A WorldSet from families or world files/folders/globs (InputError for bad files)."""
    if files:
        paths = tuple(str(p) for p in world_paths(list(files)))
        for p in paths:                  # refuse a bad file now, with its one-line error
            check_targets(p, load_world(p))
        return WorldSet(families=(), seed=seed, files=paths)
    return WorldSet(families=tuple(families or TRAINING_FAMILIES), seed=seed)


@lru_cache(maxsize=256)
def _config(ws: WorldSet, k: int) -> WorldConfig:
    if ws.files:
        return load_world(ws.files[k % len(ws.files)])
    family, i = ws.family_world(k)
    return parse_world(parse_yaml(to_yaml(generate(family, ws.seed, i)), ws.label(k) + ".yml"))


@lru_cache(maxsize=256)
def _distance(ws: WorldSet, k: int):
    return DistanceField(World(_config(ws, k), seed=0))
