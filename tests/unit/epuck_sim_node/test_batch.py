"""A batch of worlds reads what each world reads alone: the same IR readings and images,
bit for bit, with the noise drawn in the same order (batch.py)."""
import numpy as np
import pytest

from epuck_gym.worlds import TRAINING_SEED, world_set
from epuck_sim_node.batch import Batch
from epuck_sim_node.world import SimSettings, World


def _worlds(seeds, noisy_camera=False):
    ws = world_set(None, TRAINING_SEED, None)
    configs = [ws.config(k) for k in range(len(seeds))]
    if noisy_camera:
        configs = [c if k % 2 else type(c)(**{**c.__dict__, "camera_noise": 4.0}) for k, c in enumerate(configs)]
    return configs


def _drive(worlds, steps, rng):
    for _ in range(steps):
        for w in worlds:
            w.set_wheel_speeds(*rng.uniform(-6.28, 6.28, 2))
            w.step()


@pytest.mark.parametrize("noisy_camera", [False, True])
def test_batch_reads_what_each_world_reads_alone(noisy_camera):
    seeds = list(range(7))
    configs = _worlds(seeds, noisy_camera)
    alone = [World(c, seed=s) for c, s in zip(configs, seeds)]
    batched = [World(c, seed=s) for c, s in zip(configs, seeds)]
    batch = Batch()
    rng_a, rng_b = np.random.default_rng(3), np.random.default_rng(3)
    for frame in range(40):
        readings, images = batch.sense(batched)
        for k, w in enumerate(alone):
            ir, image = w.read_ir(), w.camera_image()
            assert np.array_equal(ir.raw, readings[k].raw), (frame, k)
            assert np.array_equal(ir.range, readings[k].range), (frame, k)
            assert np.array_equal(image, images[k]), (frame, k)
        _drive(alone, 3, rng_a)
        _drive(batched, 3, rng_b)
        assert [w.pose for w in alone] == [w.pose for w in batched]


def test_batch_refuses_the_reference_engine():
    config = _worlds([0])[0]
    with pytest.raises(ValueError, match="compiled"):
        Batch.check([World(config, settings=SimSettings(engine="reference"))])
