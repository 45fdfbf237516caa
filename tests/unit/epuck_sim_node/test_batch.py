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


def test_the_robots_of_one_world_are_sensed_in_one_batch():
    """Simulation.frames() with several robots reads them in one batch: the frames of
    frame(0), frame(1), ... one by one, noise and other robots' discs included."""
    from epuck_sim_node.simulation import Simulation
    from epuck_sim_node.world_config import parse_world
    from safeio.yamlfile import parse_yaml
    robots = "\n".join(f"  - {{name: r{k}, pose: [{0.12 * (k % 3) - 0.12}, {0.12 * (k // 3)}, {k * 1.3}], "
                       f"target: t{k % 2}}}" for k in range(5))
    cfg = parse_world(parse_yaml("arena: {width: 1.0, height: 1.0}\ncamera_noise: 3.0\nblocks:\n"
                                 "  - {name: t0, pose: [0.35, 0.35, 0], size: [0.05, 0.05], color: green}\n"
                                 "  - {name: t1, pose: [-0.35, 0.35, 0], size: [0.05, 0.05], color: red}\n"
                                 f"robots:\n{robots}\n", "five.yml"))
    batched, alone = Simulation(cfg, seed=2), Simulation(cfg, seed=2)
    rng = np.random.default_rng(0)
    seen_robot = 0
    for frame in range(120):
        frames = batched.frames()
        for i, f in enumerate(frames):
            g = alone.frame(i)
            assert np.array_equal(f.ir.raw, g.ir.raw) and np.array_equal(f.image, g.image), (frame, i)
            assert f.target_distance == g.target_distance and f.odom == g.odom
        poses = np.array([r.pose[:2] for r in batched.world.robots])
        gaps = np.linalg.norm(poses[:, None] - poses[None], axis=-1) + np.eye(5)
        seen_robot += int(gaps.min() < 0.074 + 0.07)          # two robots within IR range
        for i in range(5):
            v, w = rng.uniform(-0.1, 0.13), rng.uniform(-3, 3)
            batched.command(v, w, robot=i)
            alone.command(v, w, robot=i)
        batched.step(), alone.step()
    assert seen_robot > 0                                   # the discs were in the IR's reach
