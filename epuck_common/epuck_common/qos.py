"""QoS profiles (REP 2003): drivers publish reliable, consumers subscribe best effort."""
from rclpy.qos import QoSProfile, qos_profile_sensor_data

# Publishers of every topic, and readers of commands and suggestions: the default profile
# (reliable, volatile, keep last 10).
RELIABLE = QoSProfile(depth=10)
# Readers of sensor topics: best effort, small depth. Compatible with RELIABLE publishers.
SENSOR_SUBSCRIBE = qos_profile_sensor_data
# /clock as rclpy's own TimeSource subscribes to it.
CLOCK = QoSProfile(depth=1)


def no_event_handlers_pub():
    """Event callbacks for a publisher that can never be QoS-incompatible with a reader.

    Each endpoint's default QoS-event handlers (they log incompatible QoS or type) are
    waitables in every wait of the executor.  On the simulator's seventeen publishers and
    the six IR subscriptions they cost a third of a lockstep step, and they can never fire
    there: a reliable, volatile publisher suits any reader, a best-effort reader any writer.
    Readers where a mismatch can happen (`cmd_vel`, the suggestions) keep the defaults.
    """
    from rclpy.event_handler import PublisherEventCallbacks
    return PublisherEventCallbacks(use_default_callbacks=False)


def no_event_handlers_sub():
    """The same for a best-effort subscription, or a reader of our own reliable topics
    (see no_event_handlers_pub)."""
    from rclpy.event_handler import SubscriptionEventCallbacks
    return SubscriptionEventCallbacks(use_default_callbacks=False)
