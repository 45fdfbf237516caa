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
from epuck_bringup.launch_file import describe


def generate_launch_description():
    return describe("epuck")
