"""The arbiter as plain logic: pairing, staleness, resynchronisation and the watchdog.

The clock is passed in (sim time in ns, as the node reads it), so the same class runs in
the node, in the evaluation's fast path and in unit tests without ROS.

Pairing: suggestions of one sensor frame carry the frame's stamp.  A frame's command is
due as soon as both have arrived; when the seek layer is stale (nothing from it for
`seek_timeout` s of stamps, or nothing at all for that long since the first frame), on the
avoidance suggestion alone (S = 0).  Each frame is answered once.

Time going backwards (a simulator reset, a replayed bag): an avoidance suggestion older
than the last frame answered means a new run; the arbiter forgets the old one and says so.
(Avoidance suggestions arrive in stamp order.  A seek suggestion older than the last frame
answered may be a late one or the first of a new run: it is kept, and forgotten with the
frames that can no longer complete.)

Safety beyond the report: when no avoidance suggestion has arrived for `avoid_timeout` s
(by the clock, whatever the stamps say), the robot must not drive: `watchdog()` says
stop, and the arbiter drives on as soon as the layer is back.

The safety reflex (reflex.py, off unless `reflex.enabled`): the avoidance suggestion may
carry a third value, the caution C, and a fourth, C_out, its part outside the camera's view
(epuck_control/sweep.py); the fused command then loses forward speed as an obstacle comes into
the robot's way, and turns one held way.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

from epuck_common import epuck
from epuck_common.stamp_join import StampJoin
from epuck_control.fusion import Fusion, inhibition
from epuck_control.reflex import Reflex, ReflexConfig

NO_SEEK = (0.0, 0.0)
NO_WANDER = (0.0, 0.0)
AVOID, SEEK, WANDER = "avoid", "seek", "wander"


@dataclass(frozen=True)
class ArbiterConfig:
    fusion: Fusion = field(default_factory=Fusion)
    avoid_timeout: float = 0.5      # s without an avoidance suggestion before the robot stops
    seek_timeout: float = 0.5       # s of stamps without a seek suggestion: drive on avoidance alone
    wander: bool = True             # layer 3 is part of the controller: wait for its suggestion too
    wander_timeout: float = 0.5     # s of stamps without a wander suggestion: drive on without it
    # s of stamps the seek layer may hold the avoidance layer back in one go: the target is
    # reached within about a second of filling the view, so an inhibition that lasts is a
    # block of a look-alike colour the robot is pushing against
    inhibit_limit: float = 3.0
    reflex: ReflexConfig = field(default_factory=ReflexConfig)


def replaced(config, path: tuple[str, ...], value):
    """`config` (nested frozen dataclasses) with the field at `path` (outer name first) set to
    `value`: `replaced(c, ("fusion", "seek_weight"), 0.3)`."""
    inner = value if len(path) == 1 else replaced(getattr(config, path[0]), path[1:], value)
    return dataclasses.replace(config, **{path[0]: inner})


class Arbiter:
    """`learned`: a LearnedFusion (learned.py) that turns the two suggestions into the wheels
    instead of the report's rule (the learned controller); the watchdog and the speed clamp
    stay."""

    def __init__(self, config: ArbiterConfig = ArbiterConfig(), log: Callable[[str, str], None] = lambda level, text: None,
                 learned=None) -> None:
        self.config = config
        self.learned = learned
        self.log = log                     # log(level, text), level "info" or "warn": the node's logger
        self.stopped = False               # the watchdog is holding the robot
        self._heard_ns: int | None = None  # clock time of the newest avoidance suggestion
        self._join = StampJoin(parts=3 if config.wander else 2)
        self._reflex = Reflex(config.reflex)
        self._start_run()

    def reconfigure(self, config: ArbiterConfig) -> None:
        """Weights, timeouts and the reflex changed while running: from the next frame on.
        Whether the wander layer is paired is fixed (the join's parts)."""
        if config.wander != self.config.wander:
            raise ValueError("the wander layer's pairing is fixed at start")
        self.config = config
        self._reflex.config = config.reflex

    def _start_run(self) -> None:
        self._first_ns: int | None = None        # stamp of the first avoidance suggestion
        self._last_seek_ns: int | None = None    # stamp of the newest seek suggestion
        self._last_wander_ns: int | None = None  # stamp of the newest wander suggestion
        self._last_sent_ns: int | None = None    # stamp of the last frame answered
        self._inhibited_since: int | None = None # stamp since which the seek layer inhibits avoidance
        self._reflex.restart()

    # ---- inputs: each returns the frame's (v, omega) when it is due, else None -------
    def avoid(self, t: int, values: tuple, now: int) -> tuple[float, float] | None:
        """values: (A1, A2), (A1, A2, C) or (A1, A2, C, C_out): C the caution, C_out its part
        out of the camera's view (reflex.py)."""
        if self._last_sent_ns is not None and t < self._last_sent_ns:
            self.log("info", f"stamps went back from {self._last_sent_ns * 1e-9:.3f} s to {t * 1e-9:.3f} s: "
                     f"a new run, pairing starts over")
            self._join.forget_after(t)           # the old run's; the new run's seek parts stay
            self._start_run()
        self._heard_ns = now
        if self.stopped:
            self.stopped = False
            self.log("info", "the avoidance layer is back: driving on")
        if self._first_ns is None:
            self._first_ns = t
        return self._offer(t, AVOID, values)

    def seek(self, t: int, values: tuple) -> tuple[float, float] | None:
        """values: (S1, S2) or (S1, S2, I), I the avoidance inhibition (fusion.py)."""
        self._last_seek_ns = t if self._last_seek_ns is None else max(t, self._last_seek_ns)
        return self._offer(t, SEEK, values)

    def wander(self, t: int, values: tuple[float, float]) -> tuple[float, float] | None:
        if not self.config.wander:
            return None
        self._last_wander_ns = t if self._last_wander_ns is None else max(t, self._last_wander_ns)
        return self._offer(t, WANDER, values)

    def watchdog(self, now: int) -> bool:
        """True when the robot must be stopped: the avoidance layer has been silent too long
        (a layer never heard from gets its timeout counted from clock 0)."""
        since = self._heard_ns if self._heard_ns is not None else 0
        if now - since <= self.config.avoid_timeout * 1e9:
            return False
        if not self.stopped:
            self.stopped = True
            what = ("no avoidance suggestion yet" if self._heard_ns is None else
                    f"no avoidance suggestion for {(now - self._heard_ns) * 1e-9:.2f} s")
            self.log("warn", f"{what} (timeout {self.config.avoid_timeout:g} s): stopping the robot")
        return True

    # ---- pairing ----------------------------------------------------------------------
    def _stale(self, t: int, last: int | None, timeout: float) -> bool:
        # A layer never heard from gets the same grace, counted from the first frame: so
        # the first frames of a run wait for it too, and a run is the same every time.
        last = last if last is not None else self._first_ns
        return t - last > timeout * 1e9

    def _seek_stale(self, t: int) -> bool:
        return self._stale(t, self._last_seek_ns, self.config.seek_timeout)

    def _offer(self, t: int, part: str, values) -> tuple[float, float] | None:
        frame = self._join.add(t, part, values)
        if self._last_sent_ns is not None and t <= self._last_sent_ns:
            return None                              # answered already (or older)
        if AVOID not in frame:
            return None
        if SEEK not in frame and not self._seek_stale(t):
            return None                              # the seek layer's answer is on its way
        if (self.config.wander and WANDER not in frame
                and not self._stale(t, self._last_wander_ns, self.config.wander_timeout)):
            return None                              # ... the wander layer's
        self._join.take(t)
        self._last_sent_ns = t
        avoid, seek = frame[AVOID], self._limited(t, frame.get(SEEK, NO_SEEK))
        fusion = self.config.fusion
        if self.learned is not None:
            wheels = self.learned.wheels(tuple(avoid[:2]), tuple(seek[:2]))
        else:
            wheels = fusion.unit_wheels(avoid, seek, frame.get(WANDER, NO_WANDER))
        if self.config.reflex.enabled:
            # the target holds back the caution of what the camera sees, not of what it cannot
            caution = float(avoid[2]) if len(avoid) > 2 else 0.0
            out_of_view = float(avoid[3]) if len(avoid) > 3 else 0.0
            wheels = self._reflex(t, wheels, max((1.0 - inhibition(seek)) * caution, out_of_view))
        return epuck.twist_from_wheels(wheels[0] * fusion.max_wheel_speed, wheels[1] * fusion.max_wheel_speed)

    def _limited(self, t: int, seek: tuple) -> tuple:
        """The seek suggestion with its inhibition dropped once it has lasted inhibit_limit."""
        if len(seek) < 3 or seek[2] < 0.5:
            self._inhibited_since = None
            return seek
        if self._inhibited_since is None:
            self._inhibited_since = t
        if t - self._inhibited_since > self.config.inhibit_limit * 1e9:
            return (seek[0], seek[1], 0.0)
        return seek
