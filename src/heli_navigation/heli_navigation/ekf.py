"""An error-state extended Kalman filter over position, velocity, attitude and the IMU's
biases, as an autopilot's navigation filter runs it (PX4 EKF2, ArduPilot EKF3: the notes'
section 1-2), ROS-free.

Nominal state: position and velocity NED [m, m/s] about the GNSS origin (the sim's NED
frame), the attitude quaternion body FRD -> NED, the gyro and accelerometer biases
[rad/s, m/s^2]. Error state (15): dp, dv, dtheta (a small rotation in body axes,
``q_true = q (x) [1, dtheta / 2]``), d bias_gyro, d bias_accel.

* **Predict** with each IMU sample: strapdown integration of the bias-corrected rates and
  specific force, the covariance through ``F = I + A dt`` with the IMU's white noise and
  bias walks as process noise (:mod:`.spec`). A sample with NaN or at the sensor's range
  is replaced by the last good one (and counted); time that does not move forward is
  refused (and counted); a gap longer than ``max_step`` is integrated as ``max_step``.
* **Correct** with GNSS horizontal position and velocity (N, E, D), the barometer's
  height and the magnetometer's heading: scalar updates in Joseph form, each behind an
  innovation gate (the test ratio ``y^2 / (gate^2 S)`` above 1 is rejected and counted). A
  fix is measured ``latency`` before it arrives: its innovation is taken against the state
  buffered at its measurement time, and the correction applied now (the delayed
  innovation, current-state approximation; PX4 instead runs the whole filter on a delayed
  horizon and predicts to now with an output filter).
* **Height** comes from the barometer, as PX4's default height reference
  (``EKF2_HGT_MODE`` 0, barometric; ``EKF2_HGT_REF`` in later releases): the pressure read
  is taken to a height above the field through the ISA at the field's elevation and
  temperature offset (the altimeter setting, known to the pilot); the GNSS height, whose
  drift is larger (1.5 m against the barometer's 1 m, docs/sensors.md), is not fused. With
  both fused as white noise the estimate took on a first fix's 5 m error and flew the hold
  into the ground from 5 m.
* **Faults.** Without GNSS the filter dead-reckons and says so; after ``no_aid_timeout``
  the horizontal solution is no longer valid. A fix that jumps (a 50 m glitch) fails the
  gate; positions that keep failing it for ``no_aid_timeout`` (while the velocity may
  still be fused) reset position and velocity to GNSS (ArduPilot's glitch reset, PX4's
  reset on fusion time-out).

Initial alignment: roll and pitch from the first IMU sample's specific force (the vehicle
steady), heading from the first magnetometer sample, the height from the last barometer
reading, horizontal position and velocity from the first fix; until then the status is
``aligning``.
"""
from __future__ import annotations

import collections
import math

import numpy as np
import pymap3d

from heli_dynamics.physics.atmosphere import isa
from heli_dynamics.physics.rigid_body import dcm_from_quaternion, euler_from_quaternion, quaternion_from_euler

from .kernels import N_ERROR, inject, predict, scalar_update
from .spec import FilterSpec

#: Error-state slices.
P, V, THETA, BG, BA = (slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15))
#: Seconds of nominal states kept for fusing a delayed measurement.
HISTORY = 1.0
#: A GNSS fusion within this long [s] counts as aided (a few fix periods at 5 Hz).
AIDED_WITHIN = 1.0
#: Statuses, in the order a flight meets them.
ALIGNING, AIDED, DEAD_RECKONING, NO_HORIZONTAL = ('aligning', 'aided', 'dead reckoning',
                                                   'no horizontal solution')


def level_attitude(force) -> tuple:
    """(roll, pitch) [rad] of a steady vehicle from its specific force, body FRD."""
    fx, fy, fz = force
    return math.atan2(-fy, -fz), math.atan2(fx, math.hypot(fy, fz))


def magnetic_heading(field_body, roll: float, pitch: float, declination: float) -> float:
    """Heading from north [rad] of a body-frame field at the given tilt, corrected by the
    field's declination [rad]."""
    mx, my, mz = field_body
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    north = mx * cp + (my * sr + mz * cr) * sp
    east = my * cr - mz * sr
    return math.remainder(math.atan2(-east, north) + declination, 2.0 * math.pi)


class NavigationFilter:
    """The filter; times in seconds of the sensors' clock (see the module doc)."""

    def __init__(self, spec: FilterSpec, origin, field_ned, field_elevation: float = 0.0,
                 temperature_offset: float = 0.0, gravity: float = 9.80665):
        self.spec, self.origin, self.g = spec, origin, gravity
        self.declination = math.atan2(field_ned[1], field_ned[0])
        self.density = isa(field_elevation, temperature_offset)[2]
        self.position = np.zeros(3)
        self.velocity = np.zeros(3)
        self.attitude = np.array([1.0, 0.0, 0.0, 0.0])
        self.gyro_bias = np.zeros(3)
        self.accel_bias = np.zeros(3)
        self.covariance = np.zeros((N_ERROR, N_ERROR))
        self.time = -math.inf               # of the last IMU sample taken [s]
        self.tilt: tuple | None = None       # roll, pitch of the first IMU sample
        self.heading: float | None = None    # of the first magnetometer sample
        self.aligned = False
        self.pressure: float | None = None   # the last barometer reading [Pa]
        self.field_elevation, self.temperature_offset = field_elevation, temperature_offset
        self.last_good = (np.zeros(3), np.zeros(3))
        self.history: collections.deque = collections.deque()
        self.last_gnss_fused = -math.inf      # position or velocity
        self.last_position_fused = -math.inf
        self.counts: collections.Counter = collections.Counter()
        self._noise = np.array([spec.accel_noise, spec.gyro_noise, spec.gyro_bias_walk,
                                spec.accel_bias_walk])
        self.ratios: dict = {}                # the latest test ratio of each measurement

    # -- what it says -------------------------------------------------------------------

    def status(self) -> str:
        """aligning, aided, dead reckoning or no horizontal solution."""
        if not self.aligned:
            return ALIGNING
        since = self.time - self.last_gnss_fused
        if since <= AIDED_WITHIN:
            return AIDED
        return DEAD_RECKONING if since <= self.spec.no_aid_timeout else NO_HORIZONTAL

    def euler(self) -> tuple:
        """(roll, pitch, heading) [rad] of the estimate."""
        return euler_from_quaternion(*self.attitude)

    def body_velocity(self) -> np.ndarray:
        """The estimated velocity in body axes FRD [m/s]."""
        return np.array(dcm_from_quaternion(*self.attitude)).T @ self.velocity

    def rates(self) -> np.ndarray:
        """The body rates [rad/s, FRD]: the last good gyro sample less its bias estimate."""
        return self.last_good[0] - self.gyro_bias

    # -- predict ------------------------------------------------------------------------

    def imu(self, time: float, gyro, accel) -> None:
        """One IMU sample at ``time`` [s]: rates [rad/s] and specific force [m/s^2], FRD."""
        gyro, accel = np.asarray(gyro, dtype=float), np.asarray(accel, dtype=float)
        if not math.isfinite(time) or time <= self.time:
            self.counts['time refused'] += 1
            return
        if not (np.all(np.isfinite(gyro)) and np.all(np.isfinite(accel))
                and np.all(np.abs(gyro) < self.spec.gyro_range)
                and np.all(np.abs(accel) < self.spec.accel_range)):
            self.counts['imu sample replaced'] += 1
            gyro, accel = self.last_good
        else:
            self.last_good = (gyro, accel)
        if self.tilt is None:
            self.tilt = level_attitude(accel)
        if not self.aligned:
            self.time = time
            return
        dt = time - self.time
        if dt > self.spec.max_step:
            self.counts['imu gap'] += 1
            dt = self.spec.max_step
        self.time = time
        self._predict(gyro - self.gyro_bias, accel - self.accel_bias, dt)
        self.history.append((time, self.position.copy(), self.velocity.copy()))
        while self.history and self.history[0][0] < time - HISTORY:
            self.history.popleft()

    def _predict(self, rate, force, dt: float) -> None:
        predict(self.position, self.velocity, self.attitude, self.covariance, rate, force, dt,
                self.g, self._noise)

    # -- align --------------------------------------------------------------------------

    def _align(self, position, velocity, tilt: tuple, heading: float) -> None:
        self.attitude = np.array(quaternion_from_euler(*tilt, heading))
        self.position, self.velocity = np.array(position), np.array(velocity)
        s = self.spec
        height_sigma = s.gps_position[2]
        if self.pressure is not None:
            self.position[2] = -self.baro_height(self.pressure)
            height_sigma = s.baro_pressure / (self.density * self.g)
        sigma = np.concatenate([s.gps_position[:2], [height_sigma], s.gps_velocity,
                                [math.radians(2.0)] * 2 + [s.heading * 3.0],
                                [s.gyro_bias] * 3, [s.accel_bias] * 3])
        self.covariance = np.diag(sigma ** 2)
        self.aligned = True
        self.counts['aligned'] += 1

    # -- correct ------------------------------------------------------------------------

    def _scalar(self, row: np.ndarray, innovation: float, variance: float) -> None:
        """One scalar update (Joseph form) and the reset of the error into the nominal
        state."""
        error = scalar_update(self.covariance, np.asarray(row, dtype=float), float(innovation),
                              float(variance))
        inject(self.position, self.velocity, self.attitude, self.gyro_bias, self.accel_bias,
               error)

    def _gated(self, name: str, rows, innovations, variances, gate: float) -> bool:
        """Fuse the scalar measurements if all pass the gate (each test ratio
        ``y^2 / (gate^2 S)`` at most 1); record the largest ratio; count a rejection."""
        # Python floats: a hostile value's square is inf (refused), not an overflow warning;
        # a NaN innovation is refused too (NaN > 1 would be false)
        ratios = [float(y) * float(y) / (gate * gate * float(row @ self.covariance @ row + r))
                  for row, y, r in zip(rows, innovations, variances)]
        worst = math.inf if any(math.isnan(r) for r in ratios) else max(ratios)
        self.ratios[name] = worst
        if not worst <= 1.0:
            self.counts[f'{name} rejected'] += 1
            return False
        for row, y, r in zip(rows, innovations, variances):
            self._scalar(row, y, r)
        self.counts[f'{name} fused'] += 1
        return True

    def _buffered(self, time: float) -> tuple:
        """(position, velocity) of the nominal state nearest ``time`` in the history (the
        current one when the history does not reach back to it)."""
        if not self.history or time < self.history[0][0] - 0.01:
            return self.position, self.velocity
        nearest = min(self.history, key=lambda entry: abs(entry[0] - time))
        return nearest[1], nearest[2]

    def gnss(self, fix) -> None:
        """A delivered GNSS fix (:class:`heli_dynamics.sensors.gnss.GnssFix`)."""
        if not fix.fix or not all(math.isfinite(v) for v in (fix.latitude, fix.longitude,
                                                               fix.height, *fix.velocity_ned)):
            self.counts['gnss without a fix'] += 1
            return
        o = self.origin
        position = np.array(pymap3d.geodetic2ned(fix.latitude, fix.longitude, fix.height,
                                                 o.latitude, o.longitude, o.height, deg=False))
        velocity = np.array(fix.velocity_ned, dtype=float)
        if not self.aligned:
            if self.tilt is not None and self.heading is not None:
                self._align(position, velocity, self.tilt, self.heading)
                self.last_gnss_fused = self.last_position_fused = max(self.time, fix.time)
            return
        then_position, then_velocity = self._buffered(fix.time)
        s = self.spec
        eye = np.eye(N_ERROR)
        fused = self._gated('gnss position', eye[P][:2], (position - then_position)[:2],
                            s.gps_position[:2] ** 2, s.position_gate)
        fused_v = self._gated('gnss velocity', eye[V], velocity - then_velocity,
                              s.gps_velocity ** 2, s.velocity_gate)
        if fused or fused_v:
            self.last_gnss_fused = self.time
        if fused:
            self.last_position_fused = self.time
        elif self.time - self.last_position_fused > s.no_aid_timeout:
            self._reset_to(position, velocity, fix.time)

    def _reset_to(self, position, velocity, measured: float) -> None:
        """Position and velocity set to a fix (measured at ``measured`` [s]) that the gate
        has refused for too long, carried on to now at its velocity."""
        self.position = np.array(position) + np.array(velocity) * max(self.time - measured, 0.0)
        self.velocity = np.array(velocity)
        s = self.spec
        self.covariance[P, :] = self.covariance[:, P] = 0.0
        self.covariance[V, :] = self.covariance[:, V] = 0.0
        self.covariance[P, P] = np.diag(s.gps_position ** 2)
        self.covariance[V, V] = np.diag(s.gps_velocity ** 2)
        self.history.clear()
        self.last_gnss_fused = self.last_position_fused = self.time
        self.counts['reset to gnss'] += 1

    def baro_height(self, pressure: float) -> float:
        """Height above the field [m] of a static pressure [Pa] in the ISA at the field's
        elevation and temperature offset (Newton's method on the model's atmosphere)."""
        height = 0.0
        for _ in range(4):
            _, p, rho = isa(self.field_elevation + height, self.temperature_offset)
            height += (p - pressure) / (rho * self.g)
        return height

    def baro(self, time: float, pressure: float) -> None:
        """A static pressure [Pa]: the height above the field (:meth:`baro_height`)."""
        if not math.isfinite(pressure) or not 1e3 < pressure < 2e5:
            self.counts['baro sample refused'] += 1
            return
        self.pressure = pressure
        if not self.aligned:
            return
        row = np.zeros(N_ERROR)
        row[2] = -1.0
        sigma = self.spec.baro_pressure / (self.density * self.g)
        self._gated('baro', [row], [self.baro_height(pressure) + float(self.position[2])],
                    [sigma ** 2], self.spec.height_gate)

    def mag(self, time: float, field_body) -> None:
        """A magnetometer sample [T, body FRD]: its heading, tilt-compensated with the
        estimate's roll and pitch."""
        field_body = np.asarray(field_body, dtype=float)
        if not np.all(np.isfinite(field_body)) or not np.any(field_body):
            self.counts['mag sample refused'] += 1
            return
        if not self.aligned:
            if self.tilt is not None:
                roll, pitch = self.tilt
                self.heading = magnetic_heading(field_body, roll, pitch, self.declination)
            return
        roll, pitch, heading = self.euler()
        measured = magnetic_heading(field_body, roll, pitch, self.declination)
        row = np.zeros(N_ERROR)
        row[THETA] = np.array(dcm_from_quaternion(*self.attitude))[2]
        self._gated('heading', [row], [math.remainder(measured - heading, 2.0 * math.pi)],
                    [self.spec.heading ** 2], self.spec.heading_gate)
