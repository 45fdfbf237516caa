"""epuck_gym: the EpuckSeek-v0 environment, the distance field its reward follows, and the
fitness providers that evolve the controller's networks (no ROS)."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import epuck_gym  # noqa: F401  (registers EpuckSeek-v0)
from ann_core import serialize
from ann_core.network import generate
from epuck_eval.controllers import AnnController
from epuck_eval.shortest_path import DistanceField, shortest_path_length
from epuck_common import epuck
from epuck_control.networks import packaged
from epuck_gym.env import EpuckSeekEnv, Reward
from epuck_gym.fitness import AVOID, OPTIONS, SEEK, behaviour_change, binary_patterns
from epuck_sim_node.world import World
from epuck_sim_node.world_config import default_world_path
from safeio.yamlfile import read_yaml


@pytest.mark.parametrize("observation", ["sensors", "report", "learned"])
def test_the_environment_passes_gymnasiums_checker(observation):
    env = gym.make("EpuckSeek-v0", observation=observation, families=["open-6", "corridor"], world_count=4)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    if observation == "report":
        assert obs.shape == (11,) and set(np.unique(obs)) <= {0.0, 1.0}
    elif observation == "learned":                   # what the learned controller's layers read
        from epuck_eval.controllers import LearnedController
        frame = env.unwrapped._frame
        ir, cam = LearnedController(env.unwrapped.target_color or "green").inputs(frame.ir.range, frame.image)
        assert obs.shape == (14,) and np.allclose(obs, np.concatenate([ir, cam[:8]]), atol=1e-6)
    else:
        assert obs["camera"].shape == (epuck.CAMERA_HEIGHT, epuck.CAMERA_WIDTH, 3)
        assert obs["ir"].max() <= epuck.IR_MAX_RANGE
    assert env.action_space.high.tolist() == [pytest.approx(epuck.MAX_WHEEL_SPEED)] * 2


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs, r, info["distance_m"]))
        if term or trunc:
            break
    return out


def test_reset_with_a_seed_repeats_the_episode_exactly():
    env = EpuckSeekEnv(observation="report")
    actions = np.random.default_rng(0).uniform(-6.28, 6.28, (120, 2))
    a, b = rollout(env, 7, actions), rollout(env, 7, actions)
    assert np.array_equal(a[0], b[0])
    assert all(np.array_equal(x[0], y[0]) and x[1] == y[1] and x[2] == y[2] for x, y in zip(a[1:], b[1:]))
    worlds = {EpuckSeekEnv().reset(seed=s)[1]["world"] for s in range(8)}
    assert len(worlds) > 1                                  # the seed picks the world too


def test_the_return_of_an_episode_that_reaches_the_target_is_what_the_reward_says():
    """Progress telescopes: sum of 10 (d_prev - d) is 10 d_start when the episode ends at
    the target, so the return is 10 d_start + 10 - 0.01 steps - collisions."""
    env = EpuckSeekEnv(families=["open-2"], budget_s=60.0)
    obs, info = env.reset(seed=2, options={"world": 0})
    d_start = info["distance_m"]
    controller = AnnController(target_color="green")
    total, term, trunc = 0.0, False, False
    while not (term or trunc):
        f = env._frame                                      # the frame the observation came from
        v, w = controller.command(f.time_ns, f.ir.range, f.image)
        obs, r, term, trunc, info = env.step(np.array(epuck.wheels_from_twist(v, w), dtype=np.float32))
        total += r
    assert term and info["reached"] and info["distance_m"] == 0.0
    expected = 10 * d_start + 10 - 0.01 * info["steps"] - info["collisions"]
    assert total == pytest.approx(expected, abs=1e-9)
    assert d_start > 0.1


def test_an_episode_is_truncated_at_its_budget():
    env = EpuckSeekEnv(budget_s=1.0)
    env.reset(seed=0)
    for k in range(1, 100):
        _, _, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))       # standing still
        if term or trunc:
            break
    assert trunc and not term and info["steps"] == round(1.0 / 0.064)


def test_world_files_can_replace_the_families(tmp_path):
    env = EpuckSeekEnv(worlds=[str(default_world_path())], reward=Reward(step=0.0))
    _, info = env.reset(seed=0)
    assert info["world"] == str(default_world_path())
    _, r, *_ = env.step(np.zeros(2, dtype=np.float32))
    assert r == pytest.approx(0.0, abs=1e-12)              # standing still: no progress, no step cost
    with pytest.raises(ValueError, match="unknown family 'nosuch'"):
        EpuckSeekEnv(families=["nosuch"])


def test_the_distance_field_at_the_start_is_the_shortest_path_length():
    from epuck_gym.worlds import world_set
    ws = world_set(["behind", "corridor", "open-10"])
    for k in range(3):
        world = World(ws.config(k), seed=0)
        x, y, _ = world.config.robots[0].pose
        assert DistanceField(world)(x, y) == pytest.approx(shortest_path_length(world), rel=1e-9)


def test_the_fitness_of_the_reports_network_beats_a_network_that_only_spins():
    net = serialize.load(packaged("avoidance"))
    blind = generate(net.spec)
    for link in blind.links.values():
        link.W[:] = 0.0
    blind.links["hidden_output"].W[:, -1] = (1.0, -1.0)       # bias only: left wheel on, right back
    options = dict(OPTIONS, families=["open-2"], budget_s=20.0)
    good = [AVOID(net, k, options) for k in range(2)]
    bad = [AVOID(blind, k, options) for k in range(2)]
    assert all(steps > 0 for _, steps in good + bad)
    assert sum(s for s, _ in good) > sum(s for s, _ in bad)


def test_an_episode_in_both_controllers_scores_their_mean_and_the_reflex_is_what_differs():
    """open-10 worlds: without the reflex the report's networks collide in some of them."""
    net = serialize.load(packaged("avoidance"))
    base = dict(OPTIONS, families=["open-10"], budget_s=30.0)
    scores = {}
    for k in range(6):
        for controllers in (["full"], ["no-reflex"], ["full", "no-reflex"]):
            scores[k, tuple(controllers)] = AVOID(net, k, dict(base, controllers=controllers))
    for k in range(6):
        (full, n_full), (bare, n_bare), (both, n_both) = (scores[k, c] for c in
                                                          (("full",), ("no-reflex",), ("full", "no-reflex")))
        assert both == pytest.approx((full + bare) / 2) and n_both == n_full + n_bare
    assert any(scores[k, ("full",)] != scores[k, ("no-reflex",)] for k in range(6))
    # a near-contact penalty only ever lowers a score, and lowers it where the robot came close
    near = [AVOID(net, k, dict(base, controllers=["no-reflex"], near_penalty=10.0))[0] for k in range(6)]
    assert all(n <= scores[k, ("no-reflex",)][0] for k, n in enumerate(near))
    assert any(n < scores[k, ("no-reflex",)][0] for k, n in enumerate(near))


def test_the_behaviour_change_is_the_mean_squared_output_difference_over_every_binary_input():
    assert binary_patterns(2).tolist() == [[0, 0], [0, 1], [1, 0], [1, 1]]
    report = serialize.load(packaged("seek"))
    assert behaviour_change(report, report) == 0.0
    # the same network with every output shifted by 0.1 on one output: D = 0.1^2 on each pattern
    shifted = serialize.load(packaged("seek"))

    class Shifted:
        input = shifted.input

        def run(self, x):
            return shifted.run(x) + np.array([0.1, 0.0])
    assert behaviour_change(Shifted(), report) == pytest.approx(0.01)
    # two outputs, each 0.1 and 0.2 off: 0.01 + 0.04 per pattern
    Shifted.run = lambda self, x: shifted.run(x) + np.array([0.1, -0.2])
    assert behaviour_change(Shifted(), report) == pytest.approx(0.05)


def test_the_anchor_penalty_costs_each_episode_its_weight_times_the_behaviour_change():
    """The shipped evolved seek network against the report's, on two short episodes: the
    episodes themselves unchanged, the score lowered by exactly anchor_penalty x D."""
    evolved = serialize.load(packaged("evolved/seek"))
    d = behaviour_change(evolved, serialize.load(packaged("seek")))
    assert d > 0
    base = dict(OPTIONS, families=["open-2"], budget_s=10.0)
    for k in range(2):
        free, steps = SEEK(evolved, k, base)
        anchored, steps_anchored = SEEK(evolved, k, dict(base, anchor_penalty=3.0))
        assert steps_anchored == steps and anchored == pytest.approx(free - 3.0 * d)
        # anchored to itself, nothing to pay
        own = dict(base, anchor_penalty=3.0, anchor_network=packaged("evolved/seek"))
        assert SEEK(evolved, k, own)[0] == pytest.approx(free)


def test_the_shipped_evolved_networks_load_in_the_nodes_layers():
    from importlib import resources
    from epuck_control.avoid import AvoidanceLayer
    from epuck_control.seek import SeekLayer
    folder = resources.files("ann_core").joinpath("networks", "evolved")
    AvoidanceLayer.from_file(str(folder.joinpath("avoidance.net.yml")))
    SeekLayer.from_file(str(folder.joinpath("seek.net.yml")))
    for case in ("evolve_avoidance.yml", "evolve_seek.yml"):
        body = read_yaml(str(folder.joinpath(case))).data
        assert body["tasks"][0]["mode"] == "training-evolution"
    # the policy-gradient case the README measures: it loads, with the report's avoidance network
    from ann_core.case import load_case
    reinforce = load_case(str(folder.joinpath("reinforce_avoidance.yml")),
                          script=serialize.load(packaged("avoidance")).spec).tasks[0].evolution
    assert reinforce.method == "reinforce" and reinforce.noise == "nonzero-input"
    assert reinforce.options["controllers"] == ["no-reflex"]


def test_a_family_named_twice_comes_up_twice_as_often_with_worlds_of_its_own():
    from epuck_gym.worlds import world_set
    ws = world_set(["open-10", "corridor", "open-10"])
    labels = [ws.label(k) for k in range(9)]
    assert len(set(labels)) == 9
    assert sum(label.startswith("open-10") for label in labels) == 6
    assert labels[:3] == ["open-10_1000_000", "corridor_1000_000", "open-10_1000_001"]


def test_the_reference_engine_gives_the_same_episode():
    envs = [gym.make("EpuckSeek-v0", engine=e) for e in ("reference", "compiled")]
    check_env(envs[0].unwrapped)
    first = [env.reset(seed=4)[0] for env in envs]
    assert np.array_equal(first[0]["camera"], first[1]["camera"])
    rng = np.random.default_rng(0)
    for _ in range(60):
        action = rng.uniform(-6.0, 6.0, 2).astype(np.float32)
        steps = [env.step(action) for env in envs]
        (o_ref, r_ref, *_), (o_com, r_com, *_) = steps
        assert np.array_equal(o_ref["camera"], o_com["camera"]) and np.array_equal(o_ref["ir"], o_com["ir"])
        assert r_ref == r_com
    with pytest.raises(ValueError, match="engine must be one of"):
        EpuckSeekEnv(engine="fast")
