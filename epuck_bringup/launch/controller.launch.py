"""The controller alone (avoid, seek, wander and arbiter nodes) for another robot: the
e-puck in Webots (webots_ros2_epuck) or the real one (epuck_ros2).  Each reads the IR
ranges `ps0`..`ps7` and a camera image and publishes `cmd_vel`, like the simulator's.

    ros2 launch epuck_bringup controller.launch.py robot:=webots     # /camera/image_color, TwistStamped, sim time
    ros2 launch epuck_bringup controller.launch.py robot:=real       # image_raw, Twist, wall time

`use_sim_time:=` and `cmd_vel_stamped:=` override the robot's defaults; `namespace`,
`reflex`, `seek_weight`, `target_color` and `params_file` are epuck.launch.py's.
"""
from epuck_bringup.launch_file import describe


def generate_launch_description():
    return describe("controller")
