"""When the simulator steps, resends a frame, or stops the wheels (no ROS here).

Two decisions, both plain logic with the clocks passed in:
- *lockstep*: after a frame goes out, step only once the command answering it has
  arrived (a Twist received after the frame, or a TwistStamped carrying its stamp); send
  the frame again every `resend_period` wall s while waiting (a controller that joined
  late missed it), and step anyway after `lockstep_timeout` wall s;
- *command watchdog*, as the Webots driver: no command for `cmd_timeout` s of sim time
  and the wheels stop.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

from epuck_common import epuck


@dataclass(frozen=True)
class StepperConfig:
    lockstep: bool = False
    lockstep_timeout: float = 1.0           # wall s to wait for a frame's command
    resend_period: float = 0.2              # wall s between resends of an unanswered frame
    cmd_timeout: float = epuck.COMMAND_TIMEOUT   # sim s without a command before the wheels stop


class Action(enum.Enum):
    WAIT = "wait"               # the frame's answer is on its way
    RESEND = "resend"           # send the frame again, then wait
    STEP = "step"
    STEP_LATE = "step late"     # lockstep gave up waiting: step anyway (and warn)


class Stepper:
    def __init__(self, config: StepperConfig = StepperConfig()) -> None:
        self.config = config
        self.restart()

    def restart(self) -> None:
        self._last_cmd_ns: int | None = None       # sim time of the newest command
        self._awaiting_since: float | None = None  # wall time the unanswered frame went out
        self._last_sent = 0.0                      # wall time the frame was last sent

    @property
    def commanded(self) -> bool:
        """A command has arrived since the start (or the last restart)."""
        return self._last_cmd_ns is not None

    @property
    def awaiting(self) -> bool:
        return self._awaiting_since is not None

    def frame_sent(self, wall: float) -> None:
        if self.config.lockstep:
            self._awaiting_since = wall
        self._last_sent = wall

    def resent(self, wall: float) -> None:
        self._last_sent = wall

    def resumed(self, wall: float) -> None:
        """After a pause the waiting frame gets its full time again."""
        if self._awaiting_since is not None:
            self._awaiting_since = wall

    def command(self, frame_ns: int, stamp_ns: int | None) -> bool:
        """A command arrived while the frame at `frame_ns` is out (`stamp_ns`: its stamp, if
        stamped).  True when it answers that frame's lockstep wait."""
        self._last_cmd_ns = frame_ns
        if self._awaiting_since is not None and (stamp_ns is None or stamp_ns == frame_ns):
            self._awaiting_since = None
            return True
        return False

    def resend_due(self, wall: float) -> bool:
        """The frame has gone unsent for `resend_period` (used while paused, too)."""
        return wall - self._last_sent > self.config.resend_period

    def next_action(self, wall: float) -> Action:
        if self._awaiting_since is None:
            return Action.STEP
        if wall - self._awaiting_since >= self.config.lockstep_timeout:
            return Action.STEP_LATE
        if self.resend_due(wall):
            return Action.RESEND
        return Action.WAIT

    def wheels_stop(self, time_ns: int) -> bool:
        """True when the command watchdog stops the wheels for the step from `time_ns`."""
        return self._last_cmd_ns is None or time_ns - self._last_cmd_ns > self.config.cmd_timeout * 1e9


class Steppers:
    """One Stepper per robot, deciding together: a frame goes out to every robot at once,
    and the world steps when every robot's command is in (or one waited too long)."""

    def __init__(self, config: StepperConfig = StepperConfig(), robots: int = 1) -> None:
        self.config = config
        self.each = [Stepper(config) for _ in range(robots)]

    def restart(self) -> None:
        for s in self.each:
            s.restart()

    @property
    def commanded(self) -> bool:
        return any(s.commanded for s in self.each)

    @property
    def awaiting(self) -> bool:
        return any(s.awaiting for s in self.each)

    def frame_sent(self, wall: float) -> None:
        for s in self.each:
            s.frame_sent(wall)

    def resent(self, wall: float) -> None:
        for s in self.each:
            s.resent(wall)

    def resumed(self, wall: float) -> None:
        for s in self.each:
            s.resumed(wall)

    def command(self, frame_ns: int, stamp_ns: int | None, robot: int = 0) -> bool:
        """True when this command completes the frame: every robot has answered it."""
        return self.each[robot].command(frame_ns, stamp_ns) and not self.awaiting

    def resend_due(self, wall: float) -> bool:
        return self.each[0].resend_due(wall)

    def next_action(self, wall: float) -> Action:
        actions = {s.next_action(wall) for s in self.each}
        for action in (Action.STEP_LATE, Action.RESEND, Action.WAIT):
            if action in actions:
                return action
        return Action.STEP

    def wheels_stop(self, time_ns: int, robot: int = 0) -> bool:
        return self.each[robot].wheels_stop(time_ns)
