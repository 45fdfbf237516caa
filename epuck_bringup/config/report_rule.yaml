# The report's controller: two layers fused by wheel = A + 0.1 S + 0.01, no reflex, no caution
# memory, no wander layer ("A Neural Network Controller for Webots", section 3.2.1).
#   ros2 launch epuck_bringup epuck.launch.py params_file:=$(ros2 pkg prefix epuck_bringup)/share/epuck_bringup/config/report_rule.yaml reflex:=false seek_weight:=0.1
# `/**/` matches the node in any namespace.
/**/avoid_node:
  ros__parameters:
    caution_memory: 0.0
/**/arbiter_node:
  ros__parameters:
    reflex: false
    seek_weight: 0.1
    wander_layer: false
