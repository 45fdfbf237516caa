"""The LaunchDescription of one of this package's launch files, from launch_nodes' plan:
its arguments declared, its nodes made once the arguments' values are known (an
OpaqueFunction).  Only the launch files import this module: it needs ros2's `launch` and
`launch_ros` packages, which no wheel on PyPI gives."""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from epuck_bringup.launch_nodes import arguments, nodes


def describe(launch_file: str) -> LaunchDescription:
    """`launch_file`: "epuck" or "controller" (launch_nodes.ARGUMENTS)."""
    def setup(context):
        values = {a.name: LaunchConfiguration(a.name).perform(context) for a in arguments(launch_file)}
        return [Node(**n) for n in nodes(launch_file, values)]

    return LaunchDescription([DeclareLaunchArgument(a.name, default_value=a.default, description=a.description)
                              for a in arguments(launch_file)] + [OpaqueFunction(function=setup)])
