"""A world's targets as the seek layer sees them: the colour each robot seeks, and the
check that every target is a colour the seek layer can see."""
from __future__ import annotations

from epuck_control.color import TARGET_COLORS, color_problem
from epuck_sim_node.world_config import color_name
from safeio.errors import InputError


def target_color(config, robot) -> str | None:
    """What a robot's seek node seeks: its target block's colour, by name if seek_node
    knows the name, else as 'r,g,b'; None without a target."""
    block = config.block(robot.target) if robot.target else None
    if block is None:
        return None
    name = color_name(block.color)
    return name if name in TARGET_COLORS else ",".join(f"{c:g}" for c in block.color)


def check_targets(path, config) -> None:
    """InputError naming the world file when a robot's target block has a colour that the
    seek layer cannot seek (black, white or grey: it needs channels it has and channels it
    lacks; seek_node's own check)."""
    for robot in config.robots:
        color = target_color(config, robot)
        problem = color_problem(color) if color else None
        if problem:
            raise InputError(f"{robot.target!r} is coloured {color}, which the seek layer cannot seek: {problem}",
                             file=str(path), path="target")
