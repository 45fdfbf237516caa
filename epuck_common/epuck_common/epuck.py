"""Facts about the e-puck, from the Webots model and the e-puck drivers.

Units are SI (REP 103): metres, radians, seconds; body frame x forward, y left, z up.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BODY_RADIUS = 0.037          # m
BODY_HEIGHT = 0.045          # m
BODY_MASS = 0.15             # kg (v1)
WHEEL_RADIUS = 0.020         # m
AXLE_LENGTH = 0.052          # m, wheel centre to wheel centre
MAX_WHEEL_SPEED = 6.28       # rad/s (v1): about 0.126 m/s at the rim
CONTROL_PERIOD = 0.064       # s, the real driver's publishing period
COMMAND_TIMEOUT = 0.5        # s without a command and the wheels stop (Webots driver)


@dataclass(frozen=True)
class IrSensor:
    name: str
    x: float                  # m, body frame
    y: float
    heading: float            # rad, from body x, counter-clockwise


IR_SENSORS = (
    IrSensor("ps0", 0.030, -0.010, np.deg2rad(-17.2)),
    IrSensor("ps1", 0.022, -0.025, np.deg2rad(-45.9)),
    IrSensor("ps2", 0.000, -0.031, np.deg2rad(-90.0)),
    IrSensor("ps3", -0.030, -0.015, np.deg2rad(-151.5)),
    IrSensor("ps4", -0.030, 0.015, np.deg2rad(151.2)),
    IrSensor("ps5", 0.000, 0.031, np.deg2rad(90.0)),
    IrSensor("ps6", 0.022, 0.025, np.deg2rad(45.8)),
    IrSensor("ps7", 0.030, 0.010, np.deg2rad(17.1)),
)
IR_NAMES = tuple(s.name for s in IR_SENSORS)
# The six forward-most sensors, left to right: the avoidance layer's inputs.
FRONT_SIX = ("ps5", "ps6", "ps7", "ps0", "ps1", "ps2")
IR_APERTURE = 0.1            # rad, one ray each
IR_HEIGHT = 0.033            # m above the floor (the Webots e-puck: ps0 at 0.03 -0.01 0.033)

# Webots lookup table: distance (m) -> raw value, Gaussian noise std as a fraction of it.
IR_TABLE_DISTANCE = np.array([0.000, 0.005, 0.010, 0.015, 0.020, 0.030, 0.040, 0.050, 0.060, 0.070])
IR_TABLE_RAW = np.array([4095.0, 2133.33, 1465.73, 601.46, 383.84, 234.93, 158.03, 120.0, 104.09, 67.19])
IR_TABLE_NOISE = np.array([0.002, 0.003, 0.007, 0.0406, 0.01472, 0.0241, 0.0287, 0.04225, 0.03065, 0.04897])
IR_MAX_RANGE = float(IR_TABLE_DISTANCE[-1])

CAMERA_WIDTH = 52
CAMERA_HEIGHT = 39
CAMERA_FOV = 0.84            # rad, horizontal
CAMERA_POSITION = (0.03, 0.0, 0.028)   # m, body frame, looking along +x
CAMERA_NEAR = 0.0055         # m


def ir_raw(distance: np.ndarray | float) -> np.ndarray:
    """Noise-free raw IR value at a distance (m), linear between table rows."""
    return np.interp(distance, IR_TABLE_DISTANCE, IR_TABLE_RAW)


def ir_noise_fraction(distance: np.ndarray | float) -> np.ndarray:
    return np.interp(distance, IR_TABLE_DISTANCE, IR_TABLE_NOISE)


def ir_distance(raw: np.ndarray | float) -> np.ndarray:
    """The table read backwards: raw value -> distance (m), clipped to the table's range.

    The raw values fall monotonically with distance, so np.interp on the reversed table
    inverts the forward interpolation exactly.
    """
    return np.interp(raw, IR_TABLE_RAW[::-1], IR_TABLE_DISTANCE[::-1])


def wheels_from_twist(v: float, omega: float) -> tuple[float, float]:
    """(left, right) wheel speeds in rad/s for linear v (m/s) and angular omega (rad/s)."""
    return ((v - omega * AXLE_LENGTH / 2) / WHEEL_RADIUS,
            (v + omega * AXLE_LENGTH / 2) / WHEEL_RADIUS)


def twist_from_wheels(left: float, right: float) -> tuple[float, float]:
    """(v, omega) for wheel speeds in rad/s: the inverse of wheels_from_twist."""
    return ((right + left) * WHEEL_RADIUS / 2, (right - left) * WHEEL_RADIUS / AXLE_LENGTH)
