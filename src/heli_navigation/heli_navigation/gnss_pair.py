"""A GNSS fix from the two messages a receiver's driver publishes for it, ``gps/fix``
(NavSatFix: latitude, longitude, height) and ``gps/vel`` (velocity), paired by their
stamp, measured ``latency`` before it (PX4's ``EKF2_GPS_DELAY``: a receiver stamps a fix
when it arrives)."""
from __future__ import annotations

from heli_dynamics.sensors.gnss import GnssFix

#: Stamps of a pair may differ by this much [s] (the sim stamps both in one step).
PAIR_WITHIN = 1e-6


class GnssPairs:
    """The halves received so far; each ``add_*`` returns the fix they complete, or None."""

    def __init__(self, latency: float):
        self.latency = latency
        self._position: tuple | None = None   # (stamp, latitude, longitude, height, fix)
        self._velocity: tuple | None = None   # (stamp, velocity NED)

    def clear(self) -> None:
        """Forget the halves waiting."""
        self._position = self._velocity = None

    def add_position(self, stamp: float, latitude: float, longitude: float, height: float,
                     fix: bool) -> GnssFix | None:
        """``gps/fix``: latitude, longitude [rad], ellipsoid height [m], whether it is one."""
        self._position = (stamp, latitude, longitude, height, fix)
        return self._pair()

    def add_velocity(self, stamp: float, velocity_ned) -> GnssFix | None:
        """``gps/vel``: velocity NED [m/s]."""
        self._velocity = (stamp, tuple(float(v) for v in velocity_ned))
        return self._pair()

    def _pair(self) -> GnssFix | None:
        if self._position is None or self._velocity is None:
            return None
        if abs(self._position[0] - self._velocity[0]) > PAIR_WITHIN:
            return None
        (stamp, latitude, longitude, height, fix), velocity = self._position, self._velocity[1]
        self.clear()
        return GnssFix(stamp - self.latency, fix, latitude, longitude, height, velocity)
