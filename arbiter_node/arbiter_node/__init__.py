"""arbiter_node: component (2) of the report's figure 3, fusing the two layers into cmd_vel."""
