"""IR ranges -> the avoidance network's inputs, as in the report (no ROS here).

The report thresholds the raw IR value: below 100 is 0, above is 1.  The simulator (like
the Webots driver) publishes ranges in metres, so each range is turned back into the raw
value it came from through the same lookup table; `+inf` (nothing within range, REP 117)
is 0 and `-inf` (too close to measure) is 1.  On the Webots table raw 100 is at 0.061 m.
"""
from __future__ import annotations

import numpy as np

from epuck_common import epuck

DEFAULT_THRESHOLD = 100.0     # raw IR units


def binary_inputs(ranges: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> np.ndarray:
    """(6,) ranges in m, left to right (ps5 ps6 ps7 ps0 ps1 ps2) -> (6,) of 0.0 / 1.0."""
    ranges = np.asarray(ranges, dtype=float)
    if np.isnan(ranges).any():
        raise ValueError("NaN range")
    # +inf (nothing in range) is 0 and -inf (too close) 1 whatever the threshold; finite
    # ranges outside the table read as its ends (np.interp clamps by itself).
    raw = epuck.ir_raw(np.where(ranges == -np.inf, 0.0, np.minimum(ranges, epuck.IR_MAX_RANGE)))
    near = (raw > threshold) & (ranges != np.inf)
    return (near | (ranges == -np.inf)).astype(float)
