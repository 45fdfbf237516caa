"""epuck_tools: the tools around a run: rosbag2 reading and writing, recording
(`python -m epuck_tools.record`), a recorded run as frames and its comparison, the topic
tap, and the graph inspection (`python -m epuck_tools.graph`)."""
