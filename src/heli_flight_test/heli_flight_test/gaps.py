"""Gaps in a recorded topic (no ROS): stretches of log time in which a topic that arrives
steadily sent nothing, as when the recorder was stopped (SIGSTOP) or starved.

A topic's typical interval is the median of its last INTERVALS positive intervals; once
it has MIN_INTERVALS of them, an interval longer than GAP_FACTOR typical ones and
MIN_GAP seconds is a gap. Latched and rare topics (fewer intervals) are never judged.
"""
from __future__ import annotations

import statistics
from collections import deque
from dataclasses import dataclass, field

#: Intervals the typical one is the median of, and the fewest before judging.
INTERVALS = 32
MIN_INTERVALS = 8
#: A gap is longer than this many typical intervals, and than MIN_GAP [s].
GAP_FACTOR = 10.0
MIN_GAP = 1.0
#: Most gaps kept per topic (the count goes on).
MAX_KEPT = 100


@dataclass
class TopicGaps:
    """The gaps found in one topic: (start, end) [s of log time], and their count."""

    gaps: list = field(default_factory=list)
    count: int = 0
    seconds: float = 0.0
    _last: float | None = None
    _intervals: deque = field(default_factory=lambda: deque(maxlen=INTERVALS))

    def add(self, stamp: float) -> tuple | None:
        """Take the next message's log time [s]; the gap (start, end) it ends, or None."""
        last, self._last = self._last, stamp
        if last is None or stamp <= last:
            return None
        interval = stamp - last
        if len(self._intervals) >= MIN_INTERVALS:
            typical = statistics.median(self._intervals)
            if interval > max(GAP_FACTOR * typical, MIN_GAP):
                self.count += 1
                self.seconds += interval
                if len(self.gaps) < MAX_KEPT:
                    self.gaps.append((last, stamp))
                return last, stamp
        self._intervals.append(interval)
        return None
