"""seek_node: layer 2 of the report's controller, steering toward a colour in the camera image."""
