"""epuck_sim_node: a pymunk e-puck simulator that stands in for Webots.

`world` (plain Python) holds the physics, sensors and camera; `sim_node` wraps it as a
ROS 2 node.  Start it with `python -m epuck_sim_node`.
"""
