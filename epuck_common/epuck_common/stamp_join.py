"""Parts of one sensor frame that arrive separately, joined by their stamp (no ROS here).

Every message of a frame carries the frame's stamp: the six IR ranges that avoid_node
needs, the two suggestions that the arbiter fuses.  `StampJoin` collects the parts by
stamp and forgets frames that can no longer complete: those older than a frame that did,
and, past `pending` frames waiting, the oldest (a part that never came).
"""
from __future__ import annotations

from typing import Any, Hashable


class StampJoin:
    def __init__(self, parts: int, pending: int = 8) -> None:
        self.parts = parts          # how many parts make a complete frame
        self.pending = pending      # frames kept waiting at most
        self._frames: dict[int, dict[Hashable, Any]] = {}     # stamp ns -> {part: value}

    def add(self, t: int, part: Hashable, value: Any) -> dict[Hashable, Any]:
        """Add one part of frame `t`; returns what frame `t` has so far."""
        frame = self._frames.setdefault(t, {})
        frame[part] = value
        while len(self._frames) > self.pending:
            del self._frames[min(self._frames)]
        return frame

    def complete(self, frame: dict) -> bool:
        return len(frame) == self.parts

    def take(self, t: int) -> dict[Hashable, Any]:
        """Remove and return frame `t`, and forget every older one (they can't complete now)."""
        frame = self._frames.pop(t, {})
        for old in [s for s in self._frames if s < t]:
            del self._frames[old]
        return frame

    def forget_after(self, t: int) -> None:
        """Forget every frame newer than `t` (time went back to `t`)."""
        for newer in [s for s in self._frames if s > t]:
            del self._frames[newer]

    def __len__(self) -> int:
        return len(self._frames)
