"""The system in one table: which nodes, from which package, with which parameters.

The launcher (a process per node), the in-process runner (one executor) and the evaluation's
`--ros` path all build the system from `SYSTEM`; adding a layer is one row here.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from typing import Any, Callable


from avoid_node.sweep import REFLEX_MEMORY

# The full controller as the launcher, the in-process runner and the evaluation run it (run
# alone, each node keeps the report's rule): the arbiter's safety reflex, with a second of
# the caution's memory, and the seek layer at weight 0.6 in the fusion (README, "The full
# controller"); `--no-reflex --seek-weight 0.1` gives the report's fusion back.
REFLEX = True
SEEK_WEIGHT = 0.6


def seek_weight_problem(weight: float) -> str | None:
    """Why `weight` cannot be the arbiter's seek_weight, or None (launcher and evaluate)."""
    from arbiter_node.fusion import MAX_SEEK_WEIGHT
    if math.isfinite(weight) and 0.0 <= weight <= MAX_SEEK_WEIGHT:
        return None
    return f"must be a number in 0..{MAX_SEEK_WEIGHT:g} (the arbiter's seek_weight), got {weight}"


@dataclass(frozen=True)
class RunOptions:
    """What a run is asked for: the launcher's options, the in-process runner's arguments."""
    world: str | None = None          # world file; None: the packaged default world
    seed: int = 0
    rtf: float = 1.0                  # real-time factor; 0: as fast as possible
    lockstep: bool = False
    free_run: bool = False            # at rtf 0: do not wait for commands
    cmd_vel_stamped: bool = False
    reflex: bool = REFLEX             # the arbiter's safety reflex (arbiter_node/reflex.py)
    seek_weight: float = SEEK_WEIGHT  # the arbiter's seek_weight
    start_paused: bool = False        # the launcher starts the run once every node is up
    # Lockstep: wall s the simulator waits for a frame's answer.  Longer than the node's own
    # default (1 s): at start-up, discovery between freshly started processes can take 3 s
    # on a loaded machine, and a node that dies is restarted by the launcher anyway.
    lockstep_timeout: float = 10.0


@dataclass(frozen=True)
class NodeSpec:
    name: str                                        # the node's name in the graph
    package: str                                     # started as `python -m <package>`
    node_class: str                                  # "module:Class", a Node taking **kwargs
    sim_time: bool                                   # runs on the simulator's /clock
    params: Callable[[RunOptions], dict[str, Any]]   # its parameters for a run
    per_robot: bool = False                          # one per robot, in the robot's namespace
    # its parameters for one robot of a world with several: (target colour) -> params
    robot_params: Callable[[str | None], dict[str, Any]] = lambda color: {}

    def parameters(self, run: RunOptions) -> dict[str, Any]:
        p = dict(self.params(run))
        if self.sim_time:
            p["use_sim_time"] = True
        return p

    def load(self) -> type:
        module, cls = self.node_class.split(":")
        return getattr(importlib.import_module(module), cls)


def _sim(run: RunOptions) -> dict[str, Any]:
    p = {"seed": run.seed, "real_time_factor": float(run.rtf), "lockstep": run.lockstep,
         "free_run": run.free_run, "lockstep_timeout": run.lockstep_timeout, "start_paused": run.start_paused, "cmd_vel_stamped": run.cmd_vel_stamped}
    if run.world:
        p["world"] = str(run.world)
    return p


SYSTEM: tuple[NodeSpec, ...] = (
    NodeSpec("epuck_sim", "epuck_sim_node", "epuck_sim_node.sim_node:EpuckSimNode", False, _sim),
    NodeSpec("avoid_node", "avoid_node", "avoid_node.avoid_node:AvoidNode", True,
             lambda run: {"caution_memory": REFLEX_MEMORY if run.reflex else 0.0}, per_robot=True),
    NodeSpec("seek_node", "seek_node", "seek_node.seek_node:SeekNode", True, lambda run: {}, per_robot=True,
             robot_params=lambda color: {"target_color": color} if color else {}),
    NodeSpec("wander_node", "wander_node", "wander_node.wander_node:WanderNode", True, lambda run: {}, per_robot=True,
             robot_params=lambda color: {"target_color": color} if color else {}),
    NodeSpec("arbiter_node", "arbiter_node", "arbiter_node.arbiter_node:ArbiterNode", True,
             lambda run: {"cmd_vel_stamped": run.cmd_vel_stamped, "reflex": run.reflex,
                          "seek_weight": float(run.seek_weight)},
             per_robot=True),
)


def target_color(config, robot) -> str | None:
    """What a robot's seek node seeks: its target block's colour, by name if seek_node
    knows the name, else as 'r,g,b'; None without a target."""
    from epuck_sim_node.world_config import color_name
    from seek_node.preprocess import TARGET_COLORS
    block = config.block(robot.target) if robot.target else None
    if block is None:
        return None
    name = color_name(block.color)
    return name if name in TARGET_COLORS else ",".join(f"{c:g}" for c in block.color)


def check_targets(path, config) -> None:
    """InputError naming the world file when a robot's target block has a colour that the
    seek layer cannot seek (black, white or grey: it needs channels it has and channels it
    lacks; seek_node's own check)."""
    from safeio.errors import InputError
    from seek_node.preprocess import color_problem
    for robot in config.robots:
        color = target_color(config, robot)
        problem = color_problem(color) if color else None
        if problem:
            raise InputError(f"{robot.target!r} is coloured {color}, which the seek layer cannot seek: {problem}",
                             file=str(path), path="target")


def yaml_value(value: Any) -> str:
    """A parameter value as `-p name:=VALUE` wants it: rcl reads VALUE as YAML, so a string
    is single-quoted (any file name then stays a string: `123`, `a b`, `x#y`, `it's`)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else {math.inf: ".inf", -math.inf: "-.inf"}.get(value, ".nan")
    if isinstance(value, int):
        return str(value)
    return "'" + str(value).replace("'", "''") + "'"


def ros_args(spec: NodeSpec, run: RunOptions, namespace: str = "", params_file: str | None = None,
             extra: dict[str, Any] | None = None) -> list[str]:
    """`--ros-args [--params-file F] -p k:=v ... [-r __ns:=NS]` for one node of a run (a
    `-p` wins over the file, as in ROS 2); `extra`: more parameters (a robot's own)."""
    args = ["--ros-args"] + (["--params-file", params_file] if params_file else [])
    for name, value in {**spec.parameters(run), **(extra or {})}.items():
        args += ["-p", f"{name}:={yaml_value(value)}"]
    if namespace:
        args += ["-r", f"__ns:={namespace}"]
    return args
