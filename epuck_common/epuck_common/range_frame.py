"""The six front IR ranges of one sensor frame, and any other parts a layer node needs, each
from its own topic, joined by their stamp: what avoid_node and wander_node both read."""
from __future__ import annotations

import math
from typing import Any, Callable, Hashable

import numpy as np
from sensor_msgs.msg import Range

from epuck_common import qos, topics
from epuck_common.cdr import raw_subscription
from epuck_common.conversions import stamp_ns
from epuck_common.stamp_join import StampJoin


class RangeFrame:
    """Subscribes `node` to the Range topics of `names` (in that order); with `extras` more
    parts that the node hands in through `offer`.  Once per complete frame calls
    `on_frame(stamp, t_ns, ranges (len(names),) in m, parts {extra: value})`."""

    def __init__(self, node, names: tuple[str, ...], extras: tuple[Hashable, ...],
                 on_frame: Callable[[Any, int, np.ndarray, dict], None]) -> None:
        self.node, self.names, self.on_frame = node, names, on_frame
        self.join = StampJoin(parts=len(names) + len(extras))
        for i, name in enumerate(names):
            raw_subscription(node, Range, topics.IR[name], lambda m, i=i: self._on_range(i, m),
                             qos.SENSOR_SUBSCRIBE, event_callbacks=qos.no_event_handlers_sub())

    def _on_range(self, index: int, msg) -> None:
        if math.isnan(msg.range):
            self.node.get_logger().warn(f"NaN range on {topics.IR[self.names[index]]}; frame skipped",
                                        throttle_duration_sec=2.0)
            return
        self.offer(msg.header.stamp, index, msg.range)

    def offer(self, stamp, part: Hashable, value: Any) -> None:
        """One part of the frame of `stamp`: a range (its index) or one of the extras."""
        t = stamp_ns(stamp)
        if not self.join.complete(self.join.add(t, part, value)):
            return
        frame = self.join.take(t)
        ranges = np.array([frame.pop(i) for i in range(len(self.names))])
        self.on_frame(stamp, t, ranges, frame)
