"""wander_node: layer 3 (the report's further work), looking around now and then."""
