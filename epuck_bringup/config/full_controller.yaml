# The full controller, as `python -m epuck_bringup` and epuck.launch.py run it: the arbiter's
# safety reflex with a second of the avoidance layer's caution memory, and the seek layer at
# weight 0.6 in the fusion.  For nodes started one by one:
#   ros2 run arbiter_node arbiter_node --ros-args --params-file full_controller.yaml
# `/**/` matches the node in any namespace.
/**/avoid_node:
  ros__parameters:
    caution_memory: 1.0
/**/arbiter_node:
  ros__parameters:
    reflex: true
    seek_weight: 0.6
    wander_layer: true
