"""The privileged expert (expert.py) drives to the target from the map and the true pose:
every family's worlds, without collisions; its field keeps to the middle of the free space."""
import numpy as np
import pytest

from epuck_common import epuck
from epuck_eval.expert import Expert
from epuck_eval.families import BASIC, HARD
from epuck_eval.shortest_path import DistanceField
from epuck_gym.worlds import world_set
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.world import World


def drive(sim, expert, steps=700):
    for _ in range(steps):
        if sim.world.target_reached(0):
            return True
        left, right = expert.wheels()
        sim.command(*epuck.twist_from_wheels(left * epuck.MAX_WHEEL_SPEED, right * epuck.MAX_WHEEL_SPEED))
        sim.step()
    return sim.world.target_reached(0)


@pytest.mark.parametrize("family", list(BASIC + HARD))
def test_the_expert_reaches_the_target_in_every_family(family):
    worlds = world_set((family,), 7000)
    for k in range(2):
        sim = Simulation(worlds.config(k), seed=k)
        assert drive(sim, Expert(sim.world), steps=1800 if family in HARD else 700), (family, k)
        assert sim.world.robots[0].collisions == 0, (family, k)


def test_its_field_prefers_clearance_and_answers_within_the_wheel_range():
    world = World(world_set(("corridor",), 7000).config(0), seed=0)
    plain, expert = DistanceField(world), Expert(world)
    free = np.isfinite(plain.field)
    # the same cells are reachable; each step costs at least its length, so the costs are no smaller
    assert np.array_equal(free, np.isfinite(expert.field.field))
    assert np.all(expert.field.field[free] >= plain.field[free] - 1e-12)
    rng = np.random.default_rng(0)
    for _ in range(50):
        left, right = expert.wheels((rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-3, 3)))
        assert -1.0 <= left <= 1.0 and -1.0 <= right <= 1.0
