"""How much time a recording has covered, when the clock it follows may jump (no ROS).

The recorder stamps messages with sim time from ``/clock``, which anyone can publish. A
foreign message far ahead (or behind) must not end a ``--duration`` recording early:
only steps forward of at most MAX_CLOCK_STEP count as time passing; a bigger step, or
one back, is a jump, counted apart and reported.
"""
from __future__ import annotations

#: Largest forward step [s] between two consecutive message times taken as time passing.
MAX_CLOCK_STEP = 5.0


class RecordedTime:
    """Seconds of clock time a recording covered, with the jumps left out."""

    def __init__(self):
        self.last_ns: int | None = None
        self.seconds = 0.0
        self.jumps = 0

    def advance(self, stamp_ns: int) -> float | None:
        """Take the time of the next message [ns]; the step [s] when it was a jump, else None."""
        last, self.last_ns = self.last_ns, stamp_ns
        if last is None:
            return None
        step = (stamp_ns - last) * 1e-9
        if 0.0 <= step <= MAX_CLOCK_STEP:
            self.seconds += step
            return None
        self.jumps += 1
        return step
