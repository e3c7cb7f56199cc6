"""The navigation filter fed with stamped sensor samples as a node receives them, and what
it publishes (ROS-free: the ``estimator`` node is a shell over this).

* **GNSS** arrives as two messages of one stamp (``gps/fix``: latitude, longitude, height;
  ``gps/vel``: velocity NED); they are paired by stamp (:mod:`.gnss_pair`) and fused as
  one fix measured :attr:`FilterSpec.gps_latency` before its stamp.
* **Time.** Stamps are seconds of the sensors' clock (``/clock``). A sample older than the
  filter's last is refused by the filter (counted). When ``/clock`` jumps back by more than
  :data:`RESTART_AFTER` (a sim started again, a bag played again) the filter restarts and
  aligns anew (counted; robot_localization resets on a time jump the same way), and
  samples stamped that far ahead of the clock (the earlier run's, still queued) are refused
  (counted). Without a ``/clock`` a sample that far behind the filter restarts it.
* **Out**: the estimate at the first IMU sample of each :attr:`publish_period` of the
  clock (periods counted from 0, as the sim decimates its topics: an estimate at 50 Hz
  carries the stamps of the sim's ``odom``), as (stamp, position NED, attitude
  FRD -> NED, body velocity FRD, body rates FRD) and the covariances in
  nav_msgs/Odometry's order (:mod:`.covariance`).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from heli_dynamics.physics.rigid_body import dcm_from_quaternion
from heli_dynamics.sensors.gnss import GnssFix

from .covariance import pose_covariance, twist_covariance
from .ekf import NavigationFilter
from .gnss_pair import GnssPairs

#: A sample this much [s] before the filter's time restarts it (smaller steps back are
#: refused sample by sample: a late or repeated message).
RESTART_AFTER = 1.0
#: Slack [s] on a period's start (stamps are whole nanoseconds of a decimated clock).
PERIOD_SLACK = 1e-6


class Estimate(NamedTuple):
    """One published estimate: stamp [s], position NED [m], attitude (w, x, y, z) FRD ->
    NED, body velocity and rates FRD [m/s, rad/s], and the 6x6 pose and twist covariances
    (row-major, ENU / FLU axes as nav_msgs/Odometry has them)."""

    time: float
    position: np.ndarray
    attitude: np.ndarray
    velocity_body: np.ndarray
    rates: np.ndarray
    pose_covariance: list
    twist_covariance: list


class Estimator:
    """One filter, made by ``make_filter()`` (again at each restart), and its bookkeeping."""

    def __init__(self, make_filter: Callable[[], NavigationFilter], publish_period: float):
        if not (math.isfinite(publish_period) and publish_period > 0.0):
            raise ValueError(f'the publish period must be positive, got {publish_period!r}')
        self.make_filter = make_filter
        self.publish_period = publish_period
        self.nav = make_filter()
        self.restarts = 0
        self.ahead = 0                 # samples refused: stamped ahead of the clock
        self.latest_clock = -math.inf
        self.last_period = -1          # the publish period of the last estimate given
        self.rates = np.zeros(3)
        self.imu_interval = 0.01      # between the last two IMU samples taken [s]
        self.pairs = GnssPairs(self.nav.spec.gps_latency)

    def clock(self, now: float) -> None:
        """The latest ``/clock`` [s]: far back from the one before, the filter restarts."""
        if not math.isfinite(now):
            return
        if now < self.latest_clock - RESTART_AFTER:
            self._restart()
        self.latest_clock = now

    def _restart(self) -> None:
        self.nav = self.make_filter()
        self.restarts += 1
        self.last_period = -1
        self.pairs.clear()

    def _check_time(self, stamp: float) -> bool:
        """Whether a sample stamped ``stamp`` is taken (see the module doc); restarts the
        filter on a sample far behind it when no clock is known."""
        if math.isfinite(self.latest_clock):
            if stamp > self.latest_clock + RESTART_AFTER:
                self.ahead += 1
                return False
        elif self.nav.time - stamp > RESTART_AFTER:
            self._restart()
        return True

    def imu(self, stamp: float, gyro_frd, accel_frd) -> Estimate | None:
        """An IMU sample [rad/s, m/s^2, FRD]; the estimate when one is due."""
        if not self._check_time(stamp):
            return None
        nav = self.nav
        before = nav.time
        nav.imu(stamp, gyro_frd, accel_frd)
        if nav.time == before or not nav.aligned:
            return None
        self.rates = nav.rates()
        if math.isfinite(before):
            self.imu_interval = nav.time - before
        period = math.floor((stamp + PERIOD_SLACK) / self.publish_period)
        if period <= self.last_period:
            return None
        self.last_period = period
        return self.estimate()

    def estimate(self) -> Estimate:
        """The filter's state now, in the body axes the odometry takes."""
        nav = self.nav
        c = np.array(dcm_from_quaternion(*nav.attitude))
        velocity_body = c.T @ nav.velocity
        rate_variance = nav.spec.gyro_noise ** 2 / max(self.imu_interval, 1e-4)
        return Estimate(nav.time, nav.position.copy(), nav.attitude.copy(), velocity_body,
                        self.rates.copy(), pose_covariance(nav.covariance, c, nav.spec.position_drift),
                        twist_covariance(nav.covariance, c, velocity_body, rate_variance))

    def gnss_fix(self, stamp: float, latitude: float, longitude: float, height: float,
                 fix: bool) -> None:
        """``gps/fix``: latitude, longitude [rad], ellipsoid height [m], whether it is a fix."""
        if self._check_time(stamp):
            self._fuse(self.pairs.add_position(stamp, latitude, longitude, height, fix))

    def gnss_velocity(self, stamp: float, velocity_ned) -> None:
        """``gps/vel``: velocity NED [m/s]."""
        if self._check_time(stamp):
            self._fuse(self.pairs.add_velocity(stamp, velocity_ned))

    def _fuse(self, fix: GnssFix | None) -> None:
        if fix is not None:
            self.nav.gnss(fix)

    def baro(self, stamp: float, pressure: float) -> None:
        """Static pressure [Pa]."""
        if self._check_time(stamp):
            self.nav.baro(stamp, pressure)

    def mag(self, stamp: float, field_frd) -> None:
        """Magnetic field [T, body FRD]."""
        if self._check_time(stamp):
            self.nav.mag(stamp, field_frd)
