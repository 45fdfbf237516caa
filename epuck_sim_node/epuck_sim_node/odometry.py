"""The wheel odometry's noise and the covariance it carries (nav_msgs/Odometry's).

The e-puck counts its wheels' steps; what the count misses is slip.  As in Siegwart and
Nourbakhsh's model (Introduction to Autonomous Mobile Robots, 5.2.4), each wheel's travel
in a frame, Δs_l and Δs_r, is measured with a zero-mean error of variance k |Δs|,
independent between the wheels and between frames, so the error grows with the square
root of the distance driven (k = 1e-6 m: 1 mm after 1 m of one wheel, some 1.5 degrees
of heading after 1 m straight: a stepper-driven e-puck on a clean floor).  The pose
covariance P (x, y, yaw; 3 x 3) then grows by

    P <- F P F^T + G diag(k |Δs_r|, k |Δs_l|) G^T

with F = d(pose')/d(pose) and G = d(pose')/d(Δs_r, Δs_l) at the frame's mid heading.
The twist's covariance is the frame's own: v and omega from the two noisy travels.
(Collisions push the body as well; that error is not in P, as a real robot's is not.)
"""
from __future__ import annotations

import math

import numpy as np

from epuck_common import epuck

# m: variance of a wheel's measured travel per metre of it (k above)
DEFAULT_NOISE = 1e-6
B = epuck.AXLE_LENGTH


def noisy_travel(dl: float, dr: float, k: float, rng: np.random.Generator) -> tuple[float, float]:
    """The two wheels' travels (m) as measured: each off by N(0, k |Δs|)."""
    n = rng.standard_normal(2)
    return dl + math.sqrt(k * abs(dl)) * float(n[0]), dr + math.sqrt(k * abs(dr)) * float(n[1])


def propagate(P: tuple, yaw: float, dl: float, dr: float, k: float) -> tuple:
    """P after a frame that drove the wheels Δs_l, Δs_r from heading `yaw`; P as its six
    entries (xx, xy, xθ, yy, yθ, θθ) in plain floats (the simulator's every frame: numpy's
    3 x 3 products cost ten times the arithmetic)."""
    ds, dth = (dr + dl) / 2, (dr - dl) / B
    m = yaw + dth / 2
    c, s = math.cos(m), math.sin(m)
    a, b = -ds * s, ds * c                       # F = [[1, 0, a], [0, 1, b], [0, 0, 1]]
    xx, xy, xt, yy, yt, tt = P
    # F P F^T
    fx_t, fy_t = xt + a * tt, yt + b * tt
    nxx = xx + a * xt + a * fx_t
    nxy = xy + a * yt + b * fx_t
    nyy = yy + b * yt + b * fy_t
    # + G diag(k|Δs_r|, k|Δs_l|) G^T, G's columns d/dΔs_r and d/dΔs_l
    h = ds / (2 * B)
    gr = (c / 2 - h * s, s / 2 + h * c, 1 / B)
    gl = (c / 2 + h * s, s / 2 - h * c, -1 / B)
    qr, ql = k * abs(dr), k * abs(dl)
    return (nxx + qr * gr[0] * gr[0] + ql * gl[0] * gl[0], nxy + qr * gr[0] * gr[1] + ql * gl[0] * gl[1],
            fx_t + qr * gr[0] * gr[2] + ql * gl[0] * gl[2], nyy + qr * gr[1] * gr[1] + ql * gl[1] * gl[1],
            fy_t + qr * gr[1] * gr[2] + ql * gl[1] * gl[2], tt + qr * gr[2] * gr[2] + ql * gl[2] * gl[2])


def as_matrix(P: tuple) -> np.ndarray:
    """(3, 3) of P's six entries."""
    xx, xy, xt, yy, yt, tt = P
    return np.array([[xx, xy, xt], [xy, yy, yt], [xt, yt, tt]])


ZERO = (0.0,) * 6


def twist_covariance(dl: float, dr: float, k: float, period: float) -> tuple[float, float, float]:
    """(var v, var omega, cov(v, omega)) of the frame's twist, v = (Δs_r + Δs_l) / 2T,
    omega = (Δs_r - Δs_l) / (b T)."""
    vr, vl = k * abs(dr) / period ** 2, k * abs(dl) / period ** 2
    return (vr + vl) / 4, (vr + vl) / B ** 2, (vr - vl) / (2 * B)


PLANAR = (0, 1, 5)            # x, y, yaw among (x, y, z, roll, pitch, yaw)
KNOWN = 1e-9                  # the variance of what the floor fixes (z, roll, pitch; vy, vz, wx, wy)
_POSE_TEMPLATE = [KNOWN if i == j and i not in PLANAR else 0.0 for i in range(6) for j in range(6)]
_TWIST_TEMPLATE = [KNOWN if i == j and i not in (0, 5) else 0.0 for i in range(6) for j in range(6)]


def pose_covariance_6x6(P: np.ndarray) -> list[float]:
    """Odometry.pose.covariance (row-major 6 x 6: x, y, z, roll, pitch, yaw) of the planar
    P: z, roll and pitch are the floor's, known (a tiny variance keeps the matrix usable
    by a filter that inverts it).  Plain lists: the simulator writes it every frame."""
    out = list(_POSE_TEMPLATE)
    rows = np.asarray(P).tolist()
    for a, i in enumerate(PLANAR):
        for b, j in enumerate(PLANAR):
            out[6 * i + j] = rows[a][b]
    return out


def twist_covariance_6x6(var_v: float, var_w: float, cov_vw: float) -> list[float]:
    """Odometry.twist.covariance (vx, vy, vz, wx, wy, wz): the diff drive's vy, vz, wx, wy
    are 0 by construction (tiny variances)."""
    out = list(_TWIST_TEMPLATE)
    out[0], out[35], out[5], out[30] = var_v, var_w, cov_vw, cov_vw
    return out
