"""The controllers as plain objects of one sensor frame (no ROS), for the evaluation.

`AnnController` is the controller nodes' own classes put together - `AvoidanceLayer`,
`SeekLayer`, `Arbiter` - with nothing computed here: a frame's stamp, eight ranges and
camera image in, the Twist (v, omega) out.

`BraitenbergController` is a hand-written reactive baseline on the same sensors, with no
learning, so the networks have something honest to beat.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ann_core.network import Ann
from epuck_common import epuck
from epuck_control import learned
from epuck_control.arbiter import Arbiter, ArbiterConfig
from epuck_control.avoid import FRONT, AvoidanceLayer
from epuck_control.color import DEFAULT_THRESHOLD as V_THRESHOLD
from epuck_control.color import color_weights, parse_color, sector_values
from epuck_control.fusion import Fusion
from epuck_control.reflex import ReflexConfig
from epuck_control.seek import SeekLayer
from epuck_control.settings import REFLEX, SEEK_WEIGHT
from epuck_control.sweep import REFLEX_MEMORY, Sweep
from epuck_control.wander import WanderLayer


def _layer(cls, network, *args, **kwargs):
    """A layer of `network`: an Ann, or a file (None: the shipped one)."""
    return cls(network, *args, **kwargs) if isinstance(network, Ann) else cls.from_file(network, *args, **kwargs)


class AnnController:
    name = "ann"
    wander_layer = True
    uses_odometry = True           # command() takes the frame's odometry pose (the caution's memory)

    def __init__(self, avoid_network: str | Ann | None = None, seek_network: str | Ann | None = None,
                 target_color: str = "green", arbiter: ArbiterConfig | None = None,
                 wander_network: str | Ann | None = None, reflex: bool = REFLEX,
                 seek_weight: float = SEEK_WEIGHT) -> None:
        # each network a file (None: the shipped one) or an Ann already loaded (the evolution's
        # candidates).  The reflex as the launcher switches it on: the arbiter's reflex, and the
        # caution remembering a second of ray points (epuck_control/sweep.py)
        self.avoid = _layer(AvoidanceLayer, avoid_network, sweep=Sweep(memory=REFLEX_MEMORY if reflex else 0.0))
        self.seek = _layer(SeekLayer, seek_network, target_color)
        self.wander = _layer(WanderLayer, wander_network, target_color) if self.wander_layer else None
        self.arbiter = Arbiter(arbiter or ArbiterConfig(fusion=Fusion(seek_weight=seek_weight),
                                                        wander=self.wander_layer, reflex=ReflexConfig(enabled=reflex)))

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray,
                odom: tuple[float, float, float] | None = None) -> tuple[float, float]:
        """The command answering the frame at `t` ns: every layer, then the arbiter."""
        self.arbiter.seek(t, self.seek.suggest_all(rgb))
        if self.wander is not None:
            self.arbiter.wander(t, self.wander.suggest(t, rgb, np.asarray(ranges)[FRONT]))
        twist = self.arbiter.avoid(t, self.avoid.suggest_all(ranges, t, odom, with_caution=self.arbiter.config.reflex.enabled), now=t)
        assert twist is not None, "a frame with every suggestion is always answered"
        return twist


class NoWanderController(AnnController):
    """The ablation: the report's two layers (no wander layer)."""
    name = "no-wander"
    wander_layer = False


@dataclass(frozen=True)
class BraitenbergController:
    """Obstacles push the wheel on their side forward (turning away); the target colour
    slows the wheel on its side (turning toward it)."""
    name = "braitenberg"
    # weight of each sensor's near-ness, ps5 ps6 ps7 ps0 ps1 ps2 (left to right): the left
    # three push the left wheel forward, the right three the right wheel
    avoid_gain: tuple[float, ...] = (0.6, 1.0, 1.6, 1.6, 1.0, 0.6)
    seek_gain: float = 0.5
    target_color: str = "green"

    def __post_init__(self) -> None:
        object.__setattr__(self, "_weights", color_weights(parse_color(self.target_color)))

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray) -> tuple[float, float]:
        r = np.asarray(ranges, dtype=float)[FRONT]
        near = np.where(np.isfinite(r), 1.0 - np.clip(r, 0.0, epuck.IR_MAX_RANGE) / epuck.IR_MAX_RANGE, 0.0)
        g = np.array(self.avoid_gain)
        push_left = float(near[:3] @ g[:3])        # obstacles on the left speed up the left wheel
        push_right = float(near[3:] @ g[3:])
        left, right = 1.0 + push_left - push_right, 1.0 + push_right - push_left
        if push_left + push_right < 1e-9:
            v = sector_values(rgb, self._weights)
            seen = v > V_THRESHOLD
            if seen.any():
                side = float((np.flatnonzero(seen).mean() - 2.0) / 2.0)   # -1 left .. +1 right
                left, right = 1.0 + self.seek_gain * side, 1.0 - self.seek_gain * side
        m = max(abs(left), abs(right))
        return epuck.twist_from_wheels(left / m * epuck.MAX_WHEEL_SPEED, right / m * epuck.MAX_WHEEL_SPEED)


class NoSeekController(AnnController):
    """The ablation: the ann controller with its camera image blank (the seek layer sees
    nothing, so it stays quiet)."""
    name = "no-seek"

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray,
                odom: tuple[float, float, float] | None = None) -> tuple[float, float]:
        return super().command(t, ranges, np.zeros_like(rgb), odom)


class AvoidOnlyController(AnnController):
    """The ablation: the avoidance layer alone (every other layer's suggestion is 0)."""
    name = "avoid-only"
    wander_layer = False

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray,
                odom: tuple[float, float, float] | None = None) -> tuple[float, float]:
        self.arbiter.seek(t, (0.0, 0.0))
        twist = self.arbiter.avoid(t, self.avoid.suggest_all(ranges, t, odom, with_caution=self.arbiter.config.reflex.enabled), now=t)
        assert twist is not None
        return twist


class LearnedController:
    """The learned controller (epuck_control/learned.py) from the nodes' own classes: the
    learned avoid and seek layers, the arbiter with the learned fusion (no reflex, no wander
    layer): every decision a network's; the watchdog and the speed clamp stay.  `networks`:
    a folder with avoid.net.yml, seek.net.yml and fusion.net.yml (default: the shipped
    ones), or a dict of loaded Anns (the learner's)."""
    name = "learned"

    def __init__(self, target_color: str = "green", networks: str | dict | None = None) -> None:
        nets = networks if isinstance(networks, dict) else {
            k: learned.load(k, str(Path(networks) / f"{k}.net.yml") if networks else None) for k in learned.SIZES}
        self.avoid = learned.LearnedAvoid(nets["avoid"])
        self.seek = learned.LearnedSeek(nets["seek"], target_color)
        self.fusion = learned.LearnedFusion(nets["fusion"])
        self.arbiter = Arbiter(learned_config(), learned=self.fusion)

    def set_target(self, target_color: str) -> None:
        self.seek.set_target(target_color)

    def restart(self) -> None:
        self.seek.restart()
        self.arbiter = Arbiter(learned_config(), learned=self.fusion)

    def inputs(self, ranges: np.ndarray, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """What the layers' networks read of a frame: (6,) nearness, (17,) column shares and
        the seek layer's memory (which moves on: once a frame)."""
        return self.avoid.inputs(np.asarray(ranges)[FRONT]), self.seek.inputs(rgb)

    def wheels_of(self, ir: np.ndarray, cam: np.ndarray) -> tuple[float, float]:
        """The wheels (-1..1) of a frame's inputs, as the arbiter fuses them."""
        return self.fusion.wheels(self.avoid.answer(ir), self.seek.answer(cam))

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray) -> tuple[float, float]:
        """The command answering the frame at `t` ns: both layers, then the arbiter."""
        self.arbiter.seek(t, self.seek.suggest(rgb, t))
        twist = self.arbiter.avoid(t, self.avoid.suggest(np.asarray(ranges)[FRONT]), now=t)
        assert twist is not None, "a frame with both suggestions is always answered"
        return twist


def learned_config() -> ArbiterConfig:
    """The arbiter of the learned controller: its fusion learned (no wander layer, no reflex)."""
    return ArbiterConfig(wander=False, reflex=ReflexConfig(enabled=False))


CONTROLLERS = {"ann": AnnController, "learned": LearnedController, "braitenberg": BraitenbergController, "no-seek": NoSeekController,
               "no-wander": NoWanderController, "avoid-only": AvoidOnlyController}
CONTROLLER_NAMES = tuple(CONTROLLERS)


def make(name: str, target_color: str | None = None, avoid_network: str | None = None,
         seek_network: str | None = None, wander_network: str | None = None, reflex: bool = REFLEX,
         seek_weight: float = SEEK_WEIGHT, learned_networks: str | None = None):
    """A controller by name, seeking `target_color` (default: green), the ann ones with
    these network files (default: the shipped ones), with `reflex` the arbiter's safety
    reflex, and `seek_weight` for the seek layer in the fusion; the learned one with the
    networks of the folder `learned_networks` (default: the shipped ones)."""
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller '{name}' ({' or '.join(CONTROLLERS)})")
    kwargs = {"target_color": target_color} if target_color else {}
    if CONTROLLERS[name] is LearnedController:
        kwargs["networks"] = learned_networks
    if issubclass(CONTROLLERS[name], AnnController):
        kwargs.update(avoid_network=avoid_network, seek_network=seek_network, wander_network=wander_network,
                      reflex=reflex, seek_weight=seek_weight)
    return CONTROLLERS[name](**kwargs)
