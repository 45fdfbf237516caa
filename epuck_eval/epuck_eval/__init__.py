"""epuck_eval: measuring controllers, without ROS: the fast path's controllers and episodes,
the world families, shortest paths and SPL, `python -m epuck_eval.evaluate`, two runs
compared episode by episode (`python -m epuck_eval.compare`), and the run figure."""
