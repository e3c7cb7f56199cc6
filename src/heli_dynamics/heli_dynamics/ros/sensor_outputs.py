"""The sim node's sensor and actuator topics: gps/fix, gps/vel, baro, mag, altimeter and
actuators, and imu/data's bytes (published with the node's truth topics), each filled (or
serialized, :mod:`heli_msgs_py.cdr`) from the
:class:`~heli_dynamics.sensors.suite.SensorSuite` and published when due."""
from __future__ import annotations

from builtin_interfaces.msg import Time
from geometry_msgs.msg import TwistWithCovarianceStamped
from sensor_msgs.msg import FluidPressure, MagneticField, NavSatFix, Range

from heli_msgs.msg import Actuators
from heli_msgs_py.cdr import ActuatorsBytes, ImuBytes, MagneticBytes, PressureBytes, RangeBytes
from heli_msgs_py.sensors import covariance3, fill_gps_velocity, fill_navsat

from .. import labels
from .frame_outputs import STREAM_DEPTH

#: Output name -> (message type, topic) of the topics published here.
TOPICS = {'gps': (NavSatFix, 'gps/fix'), 'gps_vel': (TwistWithCovarianceStamped, 'gps/vel'),
          'baro': (FluidPressure, 'baro'), 'mag': (MagneticField, 'mag'),
          'altimeter': (Range, 'altimeter'), 'actuators': (Actuators, 'actuators')}


class SensorOutputs:
    """Publishers, reused messages and the variances they report, for one node."""

    def __init__(self, node, sim, suite, frames: dict):
        self.sim, self.suite, self.frames = sim, suite, frames
        self.pubs = {name: node.create_publisher(kind, topic, STREAM_DEPTH)
                     for name, (kind, topic) in TOPICS.items()}
        self.messages = {name: TOPICS[name][0]() for name in ('gps', 'gps_vel')}
        self.imu_bytes = ImuBytes(frames['imu'])
        self.writers = {'baro': PressureBytes(frames['baro']), 'mag': MagneticBytes(frames['mag']),
                        'altimeter': RangeBytes(frames['altimeter'], Range),
                        'actuators': ActuatorsBytes(labels.INPUTS)}
        self.report(suite.noisy)

    def report(self, noisy: bool) -> None:
        """Report the configured noise's variances (``noisy``) or the truth's."""
        config = self.suite.config
        if noisy:
            gyro, accel, attitude = config.imu.variances(config.periods['imu'])
            self.imu_covariances = (covariance3(attitude), covariance3(gyro), covariance3(accel))
        else:
            self.imu_covariances = None
        self.gps_variances = ((config.gps.position_variance(), config.gps.velocity_variance())
                              if noisy else (None, None))
        self.baro_variance = config.baro.variance() if noisy else None
        self.mag_variance = config.mag.variance(config.periods['mag']) if noisy else None
        self.range_variance = config.altimeter.noise ** 2 if noisy else None

    def imu_bytes_at(self, sec: int, nanosec: int) -> bytes:
        """imu/data from the IMU model (noise and covariances as configured), serialized
        (:class:`heli_msgs_py.cdr.ImuBytes`)."""
        rates, accel, attitude = self.suite.read_imu()
        return self.imu_bytes.write(sec, nanosec, attitude, rates, accel, self.imu_covariances)

    def due_fix(self, due: set):
        """Take a GNSS fix when one is due, and return the fix whose latency is over now
        (or None): called every physics step, since latency and rate are independent."""
        if 'gps' in due:
            self.suite.measure_gps()
        return self.suite.release_gps()

    def publish(self, due: set, fix, sec: int, nanosec: int) -> None:
        """Publish the sensors due now at the stamp (``sec``, ``nanosec``), and the GNSS
        ``fix`` of :meth:`due_fix` if any."""
        suite, frames, messages, pubs = self.suite, self.frames, self.messages, self.pubs
        if fix is not None:
            stamp = Time(sec=sec, nanosec=nanosec)
            position_var, velocity_var = self.gps_variances
            pubs['gps'].publish(fill_navsat(messages['gps'], fix, position_var, stamp,
                                            frames['gps']))
            pubs['gps_vel'].publish(fill_gps_velocity(messages['gps_vel'], fix, velocity_var,
                                                      stamp, frames['gps']))
        writers = self.writers
        if 'baro' in due:
            pubs['baro'].publish(writers['baro'].write(sec, nanosec, suite.read_baro(),
                                                       self.baro_variance))
        if 'mag' in due:
            pubs['mag'].publish(writers['mag'].write(sec, nanosec, suite.read_mag(),
                                                     self.mag_variance))
        if 'altimeter' in due:
            pubs['altimeter'].publish(writers['altimeter'].write(
                sec, nanosec, suite.read_altimeter(), suite.config.altimeter,
                self.range_variance))
        if 'actuators' in due:
            sim = self.sim
            pubs['actuators'].publish(writers['actuators'].write(
                sec, nanosec, sim.commands, sim.inputs, sim.servos is not None))
