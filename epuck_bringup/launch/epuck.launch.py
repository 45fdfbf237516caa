"""The e-puck system: the simulator and the controller nodes, as `python -m epuck_bringup`
starts them (every node from the system table, `epuck_bringup.system.SYSTEM`).

    ros2 launch epuck_bringup epuck.launch.py
    ros2 launch epuck_bringup epuck.launch.py world:=my_world.yml seed:=3 rtf:=0 lockstep:=true
    ros2 launch epuck_bringup epuck.launch.py reflex:=false seek_weight:=0.1     # the report's rule
    ros2 launch epuck_bringup epuck.launch.py namespace:=/robot1 params_file:=my_params.yaml

`ros2 launch epuck_bringup epuck.launch.py --show-args` lists the arguments.  What only
the launcher does (a report and metrics, stopping at the target, respawning nodes with
back-off, recording, the live view) stays `python -m epuck_bringup`'s.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from epuck_bringup.launch_nodes import arguments, nodes

LAUNCH = "epuck"


def launch_setup(context):
    values = {a.name: LaunchConfiguration(a.name).perform(context) for a in arguments(LAUNCH)}
    return [Node(**n) for n in nodes(LAUNCH, values)]


def generate_launch_description():
    return LaunchDescription([DeclareLaunchArgument(a.name, default_value=a.default, description=a.description)
                              for a in arguments(LAUNCH)] + [OpaqueFunction(function=launch_setup)])
