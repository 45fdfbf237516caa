"""epuck_control: the controller's logic, without ROS: the IR and colour preprocessing, the
avoidance, seek and wander layers, the caution's sweep, the arbiter with its fusion and
reflex, the networks they load, and the full controller's settings.  The node packages are
thin adapters over these classes."""
