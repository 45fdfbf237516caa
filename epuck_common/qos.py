"""QoS profiles (REP 2003): drivers publish reliable, consumers subscribe best effort."""
from rclpy.qos import QoSProfile, qos_profile_sensor_data

# Publisher side of sensor topics: the default profile (reliable, keep last 10).
SENSOR_PUBLISH = QoSProfile(depth=10)
# Subscriber side of sensor topics: best effort, small depth. Compatible with the above.
SENSOR_SUBSCRIBE = qos_profile_sensor_data
# Commands and everything else: reliable, keep last 10.
COMMAND = QoSProfile(depth=10)
# /clock as rclpy's own TimeSource subscribes to it.
CLOCK = QoSProfile(depth=1)
