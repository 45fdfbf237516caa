"""The launcher's monitor counts sim and wall time over the same span: after the simulator
restarts (its clock goes back), the run's wall time starts over with its sim time."""
import time

from nav_msgs.msg import Odometry

from epuck_bringup.monitor import RunMonitor
from epuck_common import qos, topics
from epuck_common.conversions import stamp


def test_after_a_restart_wall_and_sim_time_count_from_the_restart(add_node, wait_until):
    monitor = add_node(RunMonitor, world="w.yml", seed=0)
    probe = add_node("probe")
    truth = probe.create_publisher(Odometry, topics.SIM_GROUND_TRUTH, qos.RELIABLE)

    def frame(k: int) -> None:
        msg = Odometry()
        msg.header.stamp = stamp(k * 64_000_000)
        truth.publish(msg)

    for k in range(20):
        wait_until(lambda: monitor.last_ns is not None and monitor.last_ns >= k * 64_000_000, action=lambda: frame(k))
    time.sleep(0.5)                                   # wall time that belongs to the first run only
    restarted = time.monotonic()
    for k in range(5):
        wait_until(lambda: monitor.last_ns == k * 64_000_000, action=lambda: frame(k))
    out = monitor.finish()
    assert out.sim_time_s == 4 * 0.064 and len(out.trajectory) == 5
    assert out.wall_time_s <= time.monotonic() - restarted
