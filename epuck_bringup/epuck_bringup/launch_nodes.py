"""What the launch files start, without the `launch` package: their arguments (mirroring
`python -m epuck_bringup`'s options) and one `launch_ros.actions.Node` keyword set per row
of the system table.  The launch files only map these onto launch actions, so all of it
is tested without a ROS install.

Two launch files: `epuck` (the simulator and the controller) and `controller` (the
controller alone, for the e-puck in Webots or the real one, whose topics differ a little:
`ROBOTS`)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from epuck_bringup.system import CONTROLLERS, RunOptions, system_for
from epuck_common import topics
from epuck_control.settings import REFLEX, SEEK_WEIGHT
from epuck_eval.targets import target_color
from epuck_sim_node.world import MAX_SEED
from epuck_sim_node.world_config import load_world
from safeio.errors import InputError


@dataclass(frozen=True)
class LaunchArg:
    name: str
    default: str            # as `ros2 launch ... name:=value` gives it: a string
    description: str


@dataclass(frozen=True)
class Robot:
    """How another e-puck's driver differs from the simulator (../reference: epuck.md)."""
    image: str              # the camera topic the seek and wander layers read
    cmd_vel_stamped: bool
    sim_time: bool


ROBOTS = {
    "sim": Robot(topics.CAMERA_IMAGE, False, True),
    "webots": Robot("camera/image_color", True, True),        # webots_ros2_epuck on Jazzy
    "real": Robot("image_raw", False, False),                  # epuck_ros2
}

SIMULATOR_ARGS = (
    LaunchArg("world", "", "world file (empty: the packaged default world)"),
    LaunchArg("seed", "0", "the simulator's noise and layout seed"),
    LaunchArg("rtf", "1.0", "real-time factor, 0 for as fast as possible"),
    LaunchArg("lockstep", "false", "the simulator waits for each frame's command"),
    LaunchArg("free_run", "false", "at rtf 0: do not wait for commands"),
)
CONTROLLER_ARGS = (
    LaunchArg("namespace", "", "run every node in this namespace, e.g. /robot1"),
    LaunchArg("controller", "full", f"the controller: {' or '.join(CONTROLLERS)} (networks learned from the world)"),
    LaunchArg("reflex", "true" if REFLEX else "false", "the arbiter's safety reflex (false: the report's rule)"),
    LaunchArg("seek_weight", repr(SEEK_WEIGHT), "the seek layer's weight in the fusion (the report's: 0.1)"),
    LaunchArg("target_color", "", "the colour the seek layer drives to (empty: the world's target block's)"),
    LaunchArg("params_file", "", "a ROS 2 parameter file for the nodes (the arguments here win over it)"),
)
ROBOT_ARGS = (
    LaunchArg("robot", "webots", f"whose topics: {', '.join(ROBOTS)}"),
    LaunchArg("use_sim_time", "", "the nodes run on /clock (empty: the robot's default)"),
    LaunchArg("cmd_vel_stamped", "", "cmd_vel as TwistStamped (empty: the robot's default)"),
)
ARGUMENTS = {"epuck": SIMULATOR_ARGS + CONTROLLER_ARGS + (LaunchArg("cmd_vel_stamped", "false",
                                                                    "cmd_vel as geometry_msgs/TwistStamped"),),
             "controller": CONTROLLER_ARGS + ROBOT_ARGS}


def arguments(launch_file: str) -> tuple[LaunchArg, ...]:
    return ARGUMENTS[launch_file]


def _bool(name: str, text: str) -> bool:
    if text.lower() in ("true", "1", "yes"):
        return True
    if text.lower() in ("false", "0", "no"):
        return False
    raise InputError("must be true or false", file=f"{name}:={text}")


def _number(name: str, text: str, low: float, high: float, kind: type = float):
    try:
        value = kind(text)
    except ValueError:
        raise InputError(f"must be {'an integer' if kind is int else 'a number'}", file=f"{name}:={text}") from None
    if not (math.isfinite(value) and low <= value <= high):
        raise InputError(f"must be in {low:g}..{high:g}", file=f"{name}:={text}")
    return value


def _file(name: str, text: str) -> str | None:
    if text and not Path(text).is_file():
        raise InputError("no such file", file=f"{name}:={text}")
    return str(Path(text).resolve()) if text else None


def run_options(v: dict[str, str], robot: Robot) -> RunOptions:
    """The run the arguments ask for (InputError naming the argument otherwise)."""
    stamped = v.get("cmd_vel_stamped") or ("true" if robot.cmd_vel_stamped else "false")
    return RunOptions(world=_file("world", v.get("world", "")), seed=_number("seed", v.get("seed", "0"), 0, MAX_SEED, int),
                      rtf=_number("rtf", v.get("rtf", "1.0"), 0.0, 1000.0),
                      lockstep=_bool("lockstep", v.get("lockstep", "false")),
                      free_run=_bool("free_run", v.get("free_run", "false")),
                      cmd_vel_stamped=_bool("cmd_vel_stamped", stamped),
                      reflex=_bool("reflex", v.get("reflex", "true" if REFLEX else "false")),
                      seek_weight=_number("seek_weight", v.get("seek_weight", repr(SEEK_WEIGHT)), 0.0, 10.0),
                      controller=_choice("controller", v.get("controller", "full"), CONTROLLERS))


def _choice(name: str, text: str, choices: tuple[str, ...]) -> str:
    if text not in choices:
        raise InputError(f"must be one of {', '.join(choices)}", file=f"{name}:={text}")
    return text


def nodes(launch_file: str, v: dict[str, str]) -> list[dict[str, Any]]:
    """The nodes `launch_file` starts for the argument values `v`: one keyword set of
    `launch_ros.actions.Node` per row of the system table (without the simulator for
    another robot), with the run's parameters."""
    name = v.get("robot", "sim") if launch_file == "controller" else "sim"
    if name not in ROBOTS:
        raise InputError(f"must be one of {', '.join(ROBOTS)}", file=f"robot:={name}")
    robot = ROBOTS[name]
    run = run_options(v, robot)
    sim_time = _bool("use_sim_time", v.get("use_sim_time") or ("true" if robot.sim_time else "false"))
    params_file = _file("params_file", v.get("params_file", ""))
    color = v.get("target_color") or (world_target(run.world) if name == "sim" else None)
    image = [] if robot.image == topics.CAMERA_IMAGE else [(topics.CAMERA_IMAGE, robot.image)]
    out = []
    for spec in system_for(run):
        if spec.name == "epuck_sim" and name != "sim":
            continue
        params = {**spec.parameters(run), **(spec.robot_params(color) if spec.per_robot and color else {})}
        if spec.sim_time:
            params["use_sim_time"] = sim_time
        out.append({"package": spec.package, "executable": spec.package, "name": spec.name,
                    "namespace": v.get("namespace", ""), "output": "screen",
                    "parameters": ([params_file] if params_file else []) + [params],
                    "remappings": image if spec.per_robot else []})
    return out


def world_target(world: str | None) -> str | None:
    """The colour of the (first) robot's target block in the world the simulator will load."""
    config = load_world(world)
    return target_color(config, config.robots[0]) if config.robots else None
