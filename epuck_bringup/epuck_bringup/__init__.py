"""epuck_bringup: the whole robot as one command (`python -m epuck_bringup`, or
`ros2 launch epuck_bringup epuck.launch.py`): the system table, the launcher and its
monitor, the in-process runner, several hosts, and replaying a recorded run through the
controller nodes."""
