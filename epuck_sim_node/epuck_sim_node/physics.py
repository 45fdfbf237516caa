"""The physics sub-steps through Chipmunk's C functions, for the compiled engine.

pymunk wraps each `Space.step` and each body property in Python (an assertion, a lock, the
queues of shapes added or removed during a step, post-step callbacks): some 5 us of a
6 us sub-step, eight sub-steps a frame.  The world adds nothing during a step and has no
post-step callbacks, so the same C calls made directly give the same numbers, bit for
bit (tests/unit/epuck_sim_node/test_compiled.py runs both engines side by side).
"""
from __future__ import annotations

import math

from pymunk._chipmunk import lib


def direct_ok(space) -> bool:
    """Nothing is queued that `Space.step` would do besides the C step (bodies to check
    once, shapes to add or remove later, post-step callbacks): the direct calls are the same."""
    return not (getattr(space, "_bodies_to_check", True) or getattr(space, "_add_later", True)
                or getattr(space, "_remove_later", True) or getattr(space, "_post_step_callbacks", True))


def substeps(space, robots, n: int, dt: float) -> None:
    """`n` sub-steps of `dt`: each robot's control body driven along its heading (as
    Robot.drive), then the space stepped."""
    handle = space._space
    controls = [(r, r.control._body) for r in robots]
    for _ in range(n):
        for robot, control in controls:
            v, omega = robot.twist
            heading = lib.cpBodyGetAngle(control)
            lib.cpBodySetVelocity(control, (v * math.cos(heading), v * math.sin(heading)))
            lib.cpBodySetAngularVelocity(control, omega)
            robot.integrate_odometry(dt)
        lib.cpSpaceStep(handle, dt)
