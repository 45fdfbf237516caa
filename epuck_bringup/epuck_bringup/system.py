"""The system in one table: which nodes, from which package, with which parameters.

The launcher (a process per node), the in-process runner (one executor) and the evaluation's
`--ros` path all build the system from `SYSTEM`; adding a layer is one row here.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from typing import Any, Callable

from epuck_common import topics
from epuck_control.settings import REFLEX, SEEK_WEIGHT
from epuck_control.sweep import REFLEX_MEMORY


# The controllers a run can have: the full one (the report's networks with the reflex, the
# caution, the wander layer, target-aware fusion) or the one learned from the world
# (epuck_gym.learn: the layers' and the fusion's networks, nothing hand-written).
CONTROLLERS = ("full", "learned")


def controller_problem(name: str) -> str | None:
    return None if name in CONTROLLERS else f"must be one of {', '.join(CONTROLLERS)}, got {name!r}"


@dataclass(frozen=True)
class RunOptions:
    """What a run is asked for: the launcher's options, the in-process runner's arguments."""
    world: str | None = None          # world file; None: the packaged default world
    seed: int = 0
    rtf: float = 1.0                  # real-time factor; 0: as fast as possible
    lockstep: bool = False
    free_run: bool = False            # at rtf 0: do not wait for commands
    cmd_vel_stamped: bool = False
    reflex: bool = REFLEX             # the arbiter's safety reflex (epuck_control/reflex.py)
    seek_weight: float = SEEK_WEIGHT  # the arbiter's seek_weight
    start_paused: bool = False        # the launcher starts the run once every node is up
    # Lockstep: wall s the simulator waits for a frame's answer.  Longer than the node's own
    # default (1 s): at start-up, discovery between freshly started processes can take 3 s
    # on a loaded machine, and a node that dies is restarted by the launcher anyway.
    lockstep_timeout: float = 10.0
    controller: str = "full"          # CONTROLLERS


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
    wanted: Callable[[RunOptions], bool] = lambda run: True   # started in this run
    output: str | None = None                        # the topic it publishes (per robot): it is up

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


def _learned(run: RunOptions) -> bool:
    return run.controller == "learned"


def _avoid(run: RunOptions) -> dict[str, Any]:
    if _learned(run):
        return {"layer": "learned", "caution_memory": 0.0}
    return {"caution_memory": REFLEX_MEMORY if run.reflex else 0.0}


def _arbiter(run: RunOptions) -> dict[str, Any]:
    p = {"cmd_vel_stamped": run.cmd_vel_stamped, "reflex": run.reflex and not _learned(run),
         "seek_weight": float(run.seek_weight)}
    return {**p, "fusion": "learned", "wander_layer": False} if _learned(run) else p


SYSTEM: tuple[NodeSpec, ...] = (
    NodeSpec("epuck_sim", "epuck_sim_node", "epuck_sim_node.sim_node:EpuckSimNode", False, _sim),
    NodeSpec("avoid_node", "avoid_node", "avoid_node.avoid_node:AvoidNode", True, _avoid, per_robot=True,
             output=topics.AVOID_SUGGESTION),
    NodeSpec("seek_node", "seek_node", "seek_node.seek_node:SeekNode", True,
             lambda run: {"layer": "learned"} if _learned(run) else {}, per_robot=True,
             robot_params=lambda color: {"target_color": color} if color else {}, output=topics.SEEK_SUGGESTION),
    NodeSpec("wander_node", "wander_node", "wander_node.wander_node:WanderNode", True, lambda run: {}, per_robot=True,
             robot_params=lambda color: {"target_color": color} if color else {},
             wanted=lambda run: not _learned(run), output=topics.WANDER_SUGGESTION),
    NodeSpec("arbiter_node", "arbiter_node", "arbiter_node.arbiter_node:ArbiterNode", True, _arbiter,
             per_robot=True, output=topics.CMD_VEL),
)


def system_for(run: RunOptions) -> tuple[NodeSpec, ...]:
    """The rows of SYSTEM this run starts (the learned controller has no wander layer)."""
    return tuple(spec for spec in SYSTEM if spec.wanted(run))


def outputs_for(run: RunOptions) -> tuple[str, ...]:
    """The topics the controller nodes of this run publish, each robot's (relative names)."""
    return tuple(spec.output for spec in system_for(run) if spec.output)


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
