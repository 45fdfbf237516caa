"""What every epuck-ann package shares: the e-puck's numbers, topic names, frame ids, QoS.

Each lives in one module so no node scatters literals: `epuck` (robot facts, no ROS),
`topics`, `frames` (names, no ROS), `qos` (rclpy QoS profiles).
"""
