"""epuck_viz: the Foxglove live view (`python -m epuck_viz.live_view`): its scene, its
layout, and a protocol client to check it."""
