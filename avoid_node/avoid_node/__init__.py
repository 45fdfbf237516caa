"""avoid_node: layer 1 of the report's controller, obstacle avoidance from six IR sensors."""
