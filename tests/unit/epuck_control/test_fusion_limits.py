"""Faults at run time, one by one: narrow images, huge suggestions, a reset, a node stuck
in a callback."""
from __future__ import annotations

import math


from epuck_control.fusion import Fusion
from epuck_common import epuck


def test_huge_finite_suggestions_give_a_finite_command_within_the_limits():
    f = Fusion()
    for a, s in [((1e308, 1e308), (1e308, -1e308)), ((-1e308, 1e308), (0.0, 0.0)), ((5e-324, 0.0), (1e300, 1e300))]:
        v, w = f.twist(a, s)
        left, right = epuck.wheels_from_twist(v, w)
        assert math.isfinite(v) and math.isfinite(w)
        assert max(abs(left), abs(right)) <= epuck.MAX_WHEEL_SPEED + 1e-9
