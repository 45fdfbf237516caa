"""The odometry's noise and its covariance, against the spread of many noisy runs."""
from __future__ import annotations

import numpy as np
import pytest

from epuck_sim_node import odometry
from epuck_sim_node.world import SimSettings, World
from epuck_sim_node.world_config import WorldConfig

K = 1e-4


def arc_world(seed: int, k: float = K) -> World:
    config = WorldConfig(file="test", arena_width=3.0, arena_height=3.0, robot_pose=(-0.5, -0.3, 0.7))
    w = World(config, seed=seed, settings=SimSettings(ir_noise=False, camera_noise=False, odometry_noise=k))
    w.set_wheel_speeds(4.0, 6.0)                  # an arc to the left
    return w


def run(w: World, frames: int) -> World:
    for _ in range(frames):
        w.step()
    return w


def test_the_covariance_is_the_spread_of_the_odometry_over_seeds():
    worlds = [run(arc_world(seed), 24) for seed in range(160)]
    poses = np.array([w.robots[0].odometry_pose() for w in worlds])       # (160, 3), odom frame
    spread = np.cov(poses.T)
    predicted = np.mean([w.robots[0].odom_cov for w in worlds], axis=0)
    for i in range(3):
        assert spread[i, i] == pytest.approx(predicted[i, i], rel=0.3)
    assert np.corrcoef(poses.T)[0, 2] * predicted[0, 2] > 0            # the x-yaw coupling's sign
    truth = np.array(worlds[0].robots[0].pose) - np.array([-0.5, -0.3, 0.7])
    assert np.linalg.norm(poses[:, :2].mean(axis=0)) == pytest.approx(np.linalg.norm(truth[:2]), rel=0.01)


def test_no_noise_is_the_exact_odometry_and_a_zero_covariance():
    exact, noisy = run(arc_world(3, k=0.0), 24), run(arc_world(3), 24)
    r = exact.robots[0]
    assert not r.odom_cov.any() and r.odom_twist_cov == (0.0, 0.0, 0.0)
    assert r.odom_twist == pytest.approx((5.0 * 0.02, 2.0 * 0.02 / 0.052))   # the wheels' twist, exactly
    assert noisy.robots[0].odom != r.odom and noisy.robots[0].pose == r.pose   # the body drives the same


def test_a_robot_standing_still_gains_no_uncertainty():
    w = arc_world(1)
    w.set_wheel_speeds(0.0, 0.0)
    run(w, 20)
    assert not w.robots[0].odom_cov.any()


def test_the_six_by_six_matrices_put_x_y_yaw_and_v_omega_where_ros_reads_them():
    P = np.array([[1.0, 0.1, 0.2], [0.1, 2.0, 0.3], [0.2, 0.3, 3.0]])
    m = np.array(odometry.pose_covariance_6x6(P)).reshape(6, 6)
    assert m[0, 0] == 1.0 and m[1, 1] == 2.0 and m[5, 5] == 3.0 and m[0, 5] == m[5, 0] == 0.2
    assert np.allclose(m, m.T) and np.all(np.linalg.eigvalsh(m) > 0)
    t = np.array(odometry.twist_covariance_6x6(4.0, 5.0, 0.5)).reshape(6, 6)
    assert t[0, 0] == 4.0 and t[5, 5] == 5.0 and t[0, 5] == 0.5 and np.all(np.linalg.eigvalsh(t) > 0)


def test_propagate_is_the_jacobians_product():
    """P's six entries after a frame are F P F^T + G Q G^T of the matrices (numpy as oracle)."""
    from epuck_sim_node.odometry import B, as_matrix, propagate
    rng = np.random.default_rng(5)
    for _ in range(50):
        A = rng.normal(size=(3, 3)) * 1e-3
        P = A @ A.T
        yaw, dl, dr, k = rng.uniform(-3, 3), rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), 1e-6
        ds, dth = (dr + dl) / 2, (dr - dl) / B
        m = yaw + dth / 2
        c, s = np.cos(m), np.sin(m)
        F = np.array([[1.0, 0.0, -ds * s], [0.0, 1.0, ds * c], [0.0, 0.0, 1.0]])
        h = ds / (2 * B)
        G = np.array([[c / 2 - h * s, c / 2 + h * s], [s / 2 + h * c, s / 2 - h * c], [1 / B, -1 / B]])
        expected = F @ P @ F.T + G @ np.diag([k * abs(dr), k * abs(dl)]) @ G.T
        six = (P[0, 0], P[0, 1], P[0, 2], P[1, 1], P[1, 2], P[2, 2])
        assert np.allclose(as_matrix(propagate(six, yaw, dl, dr, k)), expected, rtol=1e-12, atol=1e-20)
