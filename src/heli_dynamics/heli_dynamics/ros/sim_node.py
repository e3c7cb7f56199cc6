"""``sim`` node: flies the X-Cell 60 and publishes odom, imu/data and /clock in sim time.

A thin ROS shell over :class:`heli_dynamics.simulator.Simulator` and the run-time logic
of :mod:`heli_dynamics.runtime`. Topics and services (relative names, so a namespace
moves them):

* publishes ``odom`` (nav_msgs/Odometry, ground truth), ``imu/data`` (sensor_msgs/Imu,
  REP 145, from the IMU model), the sensors ``gps/fix`` (sensor_msgs/NavSatFix), ``gps/vel``
  (geometry_msgs/TwistWithCovarianceStamped), ``baro`` (sensor_msgs/FluidPressure),
  ``mag`` (sensor_msgs/MagneticField), ``altimeter`` (sensor_msgs/Range), the servos'
  ``actuators`` (heli_msgs/Actuators), ``air_data`` (heli_msgs/AirData: the true wind,
  turbulence and atmosphere), ``/tf`` and ``/tf_static``, ``robot_description`` and
  ``rotor_disc`` (:mod:`.frame_outputs`),
  ``/clock`` (rosgraph_msgs/Clock) and, once a wall second, ``/diagnostics``
  (diagnostic_msgs/DiagnosticArray: the flight mode and the vortex ring state);
* subscribes ``cmd_sticks`` (heli_msgs/StickCommand) and ``joy`` (sensor_msgs/Joy);
* serves ``~/reset`` (heli_msgs/Reset), ``~/step`` (heli_msgs/Step, lockstep mode),
  ``~/pause`` (std_srvs/SetBool), ``~/gust`` (heli_msgs/Gust, a 1-cosine gust; at most
  air.MAX_GUSTS at once, adding to at most MAX_WIND per earth axis) and ``~/clear_gusts``
  (std_srvs/Trigger), each with the suite's service policy (heli_ros.services).

Parameters are declared with descriptions and ranges (``ros2 param describe``); a YAML
file such as ``config/sim.yaml`` sets them with ``--ros-args --params-file``. Those that
shape the vehicle or the timing are read-only; ``command_timeout``, ``on_timeout``,
``joy_axes``, ``joy_scales``, the air's (wind and turbulence, runtime.AIR_SETTINGS),
``gps_dropout``, ``real_time_factor`` and the rates of runtime.RUN_TIME_RATES take effect
when set at run time, and a bad value is refused with
the reason. ``sensor_noise`` false makes every sensor read the truth; ``servo_dynamics``
false flies the commands directly.
"""
from __future__ import annotations

import gc
import math

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, Joy
from std_msgs.msg import Header
from std_srvs.srv import SetBool, Trigger

from heli_msgs.msg import AirData, StickCommand
from heli_msgs.srv import Gust, Reset, Step
from heli_msgs_py.cdr import AirDataBytes, ClockBytes, OdometryBytes
from heli_msgs_py.condition import condition_fields
from heli_msgs_py.frames import flu_to_frd
from heli_msgs_py.messages import (
    sticks_from_joy,
    sticks_from_msg,
)
from heli_ros.entry import spin
from heli_ros.parameters import declare
from heli_ros.services import serve

from .. import runtime, simulator, turbulence
from ..actuators import Servos, ServoSpec
from ..air import MAX_WIND, PROFILES
from ..condition import FlightCondition
from ..model import XCellModel
from ..params import ParameterError, load_params
from ..sensors.suite import DEFAULT_DATE, DEFAULT_ORIGIN_DEG, SensorSuite, config_from_settings
from .frame_outputs import STREAM_DEPTH, FrameOutputs
from .sensor_outputs import SensorOutputs

#: Throttle of repeated warnings about bad commands [s of wall time].
WARN_PERIOD = 2.0
#: Parameters that take effect when set at run time (checked by runtime.setting_error).
RUN_TIME_SETTINGS = ('command_timeout', 'on_timeout', 'joy_axes', 'joy_scales',
                     'gps_dropout', 'sensor_noise', 'real_time_factor', *runtime.RUN_TIME_RATES,
                     *runtime.AIR_SETTINGS)
#: Published outputs with a rate parameter ``<name>_rate``: (topic, default rate [Hz]).
OUTPUT_RATES = {'odom': ('odom', 50.0), 'imu': ('imu/data', 100.0), 'clock': ('/clock', 100.0),
                'air_data': ('air_data', 50.0), 'gps': ('gps/fix and gps/vel', 5.0),
                'baro': ('baro', 50.0), 'mag': ('mag', 50.0), 'altimeter': ('altimeter', 20.0),
                'actuators': ('actuators', 50.0), 'rotor_disc': ('rotor_disc', 10.0)}
#: The sensors' mount frames (frame_id parameters ``<name>_frame``) and their defaults.
SENSOR_FRAMES = {'gps': 'gps_link', 'baro': 'baro_link', 'mag': 'mag_link',
                 'altimeter': 'altimeter_link'}
#: The settings of heli_dynamics.sensors.suite.config_from_settings.
SENSOR_SETTINGS = ('sensor_noise', 'sensor_seed', 'origin_latitude_deg', 'origin_longitude_deg',
                   'geoid_height', 'magnetic_date', 'mag_hard_iron')
#: Most physics steps one ~/step request may ask for (5000 s of sim time at 200 Hz).
MAX_STEPS = 1_000_000
#: Steps integrated between two chances for other callbacks (pause, parameters, sticks).
STEP_SLICE = 200
SIM_TIME_REFUSED = ('use_sim_time must stay false: the sim publishes /clock and keeps its '
                    'own time')


class _NextSpin:
    """Awaiting it hands control back to the executor until its next spin."""

    def __await__(self):
        yield


def seconds_nanoseconds(seconds: float) -> tuple[int, int]:
    """(sec, nanosec) of a builtin_interfaces/Time for a sim time [s]."""
    sec = int(math.floor(seconds))
    return sec, min(int(round((seconds - sec) * 1e9)), 999_999_999)


def stamp_of(seconds: float) -> Time:
    """builtin_interfaces/Time of a sim time [s]."""
    sec, nanosec = seconds_nanoseconds(seconds)
    return Time(sec=sec, nanosec=nanosec)


class SimNode(Node):
    """Publishes the simulated vehicle and takes stick commands."""

    def __init__(self, **node_options):
        super().__init__('sim', **node_options)
        self._declare_parameters()
        gp = self.get_parameter
        try:
            model = XCellModel(load_params(gp('parameter_set').value))
        except ParameterError as err:
            raise SystemExit(f'sim: {err}') from err
        for name in RUN_TIME_SETTINGS:
            error = runtime.setting_error(name, gp(name).value)
            if error:
                raise SystemExit(f'sim: {error}')
        if gp('use_sim_time').value:
            raise SystemExit(f'sim: {SIM_TIME_REFUSED}')
        physics_rate = gp('physics_rate').value
        servos = None
        if gp('servo_dynamics').value:
            try:
                servos = Servos(ServoSpec(delay=gp('servo_delay').value,
                                          travel_time=gp('servo_travel_time').value),
                                1.0 / physics_rate, model.input_limits)
            except ValueError as err:
                raise SystemExit(f'sim: {err}') from err
        self.sim = simulator.Simulator(model, 1.0 / physics_rate, servos=servos)
        self.air_settings = {name: gp(name).value for name in runtime.AIR_SETTINGS}
        self.sim.air.configure(self.air_settings)
        trim = self.sim.reset(self._initial_condition(), gp('initial_altitude').value)
        if not trim.success:
            raise SystemExit(f'sim: cannot start: {trim.message}')
        self.lockstep = gp('lockstep').value
        self._command_stamp = Time()     # header stamp of the last cmd_sticks taken
        self.paused = False
        prefix = gp('frame_prefix').value
        error = runtime.frame_prefix_error(prefix)
        if error:
            raise SystemExit(f'sim: {error}')
        self.frames = {name: prefix + gp(f'{name}_frame').value
                       for name in ('odom', 'base', 'imu', *SENSOR_FRAMES)}
        self.publish_clock = gp('publish_clock').value
        self.vortex_ring = False
        self.pacer = runtime.Pacer(gp('real_time_factor').value, self.sim.dt)
        self.decimator = runtime.Decimator(physics_rate, {
            name: gp(f'{name}_rate').value for name in OUTPUT_RATES})
        periods = {name: self.decimator.every[name] / physics_rate
                   for name in ('imu', 'gps', 'baro', 'mag')}
        try:
            config = config_from_settings({name: gp(name).value for name in SENSOR_SETTINGS},
                                          periods)
            self.sensors = SensorSuite(self.sim, config)
        except ValueError as err:
            raise SystemExit(f'sim: {err}') from err
        self.sensors.gps.dropout = gp('gps_dropout').value
        self.timeout = runtime.CommandTimeout(gp('command_timeout').value,
                                              gp('on_timeout').value, self.sim.time)
        self.joy = {name: list(gp(name).value) for name in ('joy_axes', 'joy_scales')}
        self.rate_meter = runtime.RateMeter(self.sim.time)
        self.achieved = 0.0     # the real-time factor of the last status second
        self.add_on_set_parameters_callback(self.on_set_parameters)

        self.odom_pub = self.create_publisher(Odometry, 'odom', STREAM_DEPTH)
        self.imu_pub = self.create_publisher(Imu, 'imu/data', STREAM_DEPTH)
        # one clock owner among many vehicles: the others have no /clock publisher at all
        self.clock_pub = (self.create_publisher(Clock, '/clock', STREAM_DEPTH) if self.publish_clock
                          else None)
        self.air_pub = self.create_publisher(AirData, 'air_data', STREAM_DEPTH)
        # one message of each kind, refilled (every field) for each publish: publish
        # serializes it at once, and building a message costs ~30 us
        self.clock_bytes = ClockBytes()
        self.air_bytes = AirDataBytes(self.frames['odom'], self.frames['base'])
        self.odom_bytes = OdometryBytes(self.frames['odom'], self.frames['base'])
        self.outputs = SensorOutputs(self, self.sim, self.sensors, self.frames)
        self.tree = FrameOutputs(self, self.sim, prefix, stamp_of(self.sim.time))
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(StickCommand, 'cmd_sticks', self.on_sticks, 10)
        self.create_subscription(Joy, 'joy', self.on_joy, 10)
        serve(self, Reset, '~/reset', self.on_reset)
        # its own group: while a long request runs in slices, the others are served
        serve(self, Step, '~/step', self.on_step, MutuallyExclusiveCallbackGroup())
        self._wake = self.create_guard_condition(lambda: None)
        serve(self, SetBool, '~/pause', self.on_pause)
        serve(self, Gust, '~/gust', self.on_gust)
        serve(self, Trigger, '~/clear_gusts', self.on_clear_gusts)
        self.create_timer(0.005, self.on_timer)
        self.create_timer(1.0, self.on_status)
        self.vortex_ring = self.sim.in_vortex_ring()   # compiled here, not mid-flight
        self._publish()
        # Everything made so far (modules, rclpy, numpy, the compiled model) lives as long
        # as the node: out of the collector's reach, a full collection no longer walks it.
        # Its pauses had doubled the odometry's interval jitter at real time (2 to 5 ms
        # std, docs/performance.md) once the messages became bytes.
        gc.freeze()
        self.pacer.resync(self.sim.time)   # the clock starts once everything is ready
        rtf = self.pacer.rtf
        mode = 'lockstep' if self.lockstep else (
            'as fast as possible' if rtf == 0 else f'real-time factor {rtf:g}')
        self.get_logger().info(f'{trim.message}; physics step {self.sim.dt * 1e3:g} ms, {mode}')

    def _declare_parameters(self) -> None:
        def fixed(name, value, text, **options):
            declare(self, name, value, text, read_only=True, **options)

        fixed('parameter_set', 'gavrilets', 'paper, gavrilets or the path of a YAML parameter file')
        fixed('initial_condition', 'hover', 'hover, body_velocity or airspeed')
        fixed('initial_u', 0.0, 'body_velocity: u [m/s]')
        fixed('initial_v', 0.0, 'body_velocity: v [m/s]')
        fixed('initial_w', 0.0, 'body_velocity: w [m/s]')
        fixed('initial_airspeed', 0.0, 'airspeed: speed [m/s]', float_range=(0.0, 60.0))
        fixed('initial_climb_deg', 0.0, 'airspeed: flight-path angle [deg]',
              float_range=(-45.0, 45.0))
        fixed('initial_altitude', 5.0, 'start altitude above the ground [m]; 0 = at rest on it',
              float_range=(0.0, simulator.MAX_ALTITUDE))
        fixed('physics_rate', 200.0, 'integration rate [Hz] (RK4, fixed step)',
              float_range=(50.0, 5000.0))
        for name, (topic, rate) in OUTPUT_RATES.items():
            tunable = f'{name}_rate' in runtime.RUN_TIME_RATES
            declare(self, f'{name}_rate', rate, f'{topic} publish rate [Hz of sim time]'
                    + ('' if tunable else ' (the noise is discretized at it: fixed)'),
                    read_only=not tunable, float_range=runtime.RATE_RANGE)
        declare(self, 'real_time_factor', 1.0, 'sim seconds per wall second; 0 = as fast as '
                'possible', float_range=(0.0, runtime.MAX_REAL_TIME_FACTOR))
        fixed('lockstep', False, 'advance only on ~/step calls (deterministic tests)')
        fixed('odom_frame', 'odom', 'frame_id of odom (ENU world, REP 105)')
        fixed('base_frame', 'base_link', 'child_frame_id of odom (FLU body at the CG)')
        fixed('imu_frame', 'imu_link', 'frame_id of imu/data (FLU, at the CG)')
        fixed('frame_prefix', '', 'prefix of every frame (e.g. heli1/ for many vehicles)')
        fixed('publish_clock', True, 'publish /clock (false for all but one of many vehicles)')
        for name, frame in SENSOR_FRAMES.items():
            fixed(f'{name}_frame', frame, f'frame_id of the {name} topics (FLU, at the CG)')
        declare(self, 'sensor_noise', True, 'sensor noise, biases and errors on (false: every '
                'sensor reads the truth)')
        fixed('sensor_seed', 0, 'seed of the sensor noise (same seed, same readings)',
              integer_range=(0, runtime.MAX_SEED))
        fixed('origin_latitude_deg', DEFAULT_ORIGIN_DEG[0], 'latitude of the NED origin [deg, '
              'WGS-84]', float_range=(-90.0, 90.0))
        fixed('origin_longitude_deg', DEFAULT_ORIGIN_DEG[1], 'longitude of the NED origin '
              '[deg, WGS-84]', float_range=(-180.0, 180.0))
        fixed('geoid_height', 0.0, 'geoid above the WGS-84 ellipsoid at the origin [m]: '
              'gps/fix altitude = field elevation + this + height', float_range=(-200.0, 200.0))
        fixed('magnetic_date', DEFAULT_DATE.isoformat(), 'date of the IGRF-14 field (YYYY-MM-DD)')
        fixed('mag_hard_iron', [0.0, 0.0, 0.0], 'magnetometer hard-iron offset x, y, z [T, FLU]')
        fixed('servo_dynamics', True, 'servo transfer functions, delay and slew limit between '
              'cmd_sticks and the swashplate (false: the commands act at once)')
        fixed('servo_delay', ServoSpec.delay, 'servo transport delay [s]', float_range=(0.0, 1.0))
        fixed('servo_travel_time', ServoSpec.travel_time, 'servo time for full travel [s] (slew '
              'limit)', float_range=(0.01, 10.0))
        declare(self, 'gps_dropout', False, 'GNSS without a fix (NO_FIX, NaN position) while true')
        declare(self, 'command_timeout', 0.5,
                'sim seconds without cmd_sticks/joy before on_timeout acts; 0 = never',
                float_range=runtime.COMMAND_TIMEOUT_RANGE)
        declare(self, 'on_timeout', runtime.HOLD_TRIM,
                'hold_trim (return to the trim sticks) or hold_last')
        declare(self, 'joy_axes', [1, 0, 3, 4],
                'Joy axis index for collective, pedal, lateral, longitudinal (-1: none)',
                integer_range=(-1, runtime.MAX_JOY_AXIS))
        declare(self, 'joy_scales', [1.0, -1.0, -1.0, -1.0],
                'fraction of each control limit per unit Joy axis (sign sets direction)')
        declare(self, 'wind_speed', 0.0, 'steady wind speed [m/s] (at 20 ft for the log profile)',
                float_range=(0.0, MAX_WIND))
        declare(self, 'wind_from_deg', 0.0, 'direction the wind blows from [deg, clockwise '
                'from north]', float_range=(0.0, 360.0))
        declare(self, 'wind_profile', 'constant', 'wind height profile: ' + ', '.join(PROFILES))
        declare(self, 'turbulence', 'none', 'Dryden turbulence (MIL-F-8785C): '
                + ', '.join(turbulence.LEVELS))
        declare(self, 'turbulence_sigma', 0.0, 'vertical turbulence intensity sigma_w [m/s]; '
                '0 = from the turbulence level', float_range=(0.0, turbulence.MAX_SIGMA))
        declare(self, 'turbulence_seed', 0, 'seed of the turbulence (same seed, same air)',
                integer_range=(0, runtime.MAX_SEED))

    def _initial_condition(self) -> FlightCondition:
        gp = self.get_parameter
        kind = gp('initial_condition').value
        if kind == 'hover':
            return FlightCondition.hover()
        if kind == 'body_velocity':
            return FlightCondition.body_velocity(gp('initial_u').value, gp('initial_v').value,
                                                 gp('initial_w').value)
        if kind == 'airspeed':
            return FlightCondition.steady(gp('initial_airspeed').value,
                                          math.radians(gp('initial_climb_deg').value))
        raise SystemExit(f'sim: initial_condition must be hover, body_velocity or airspeed, '
                         f'got {kind!r}')

    def on_set_parameters(self, parameters) -> SetParametersResult:
        """Check and apply the run-time settings; a bad value is refused with the reason."""
        errors = [runtime.setting_error(p.name, p.value) for p in parameters
                  if p.name in RUN_TIME_SETTINGS]
        errors = [e for e in errors if e]
        if any(p.name == 'use_sim_time' and p.value for p in parameters):
            errors.append(SIM_TIME_REFUSED)
        if errors:
            return SetParametersResult(successful=False, reason='; '.join(errors))
        air = {p.name: p.value for p in parameters if p.name in runtime.AIR_SETTINGS}
        if air:
            self.air_settings.update(air)
            self.sim.air.configure(self.air_settings)
        for p in parameters:
            if p.name == 'command_timeout':
                self.timeout.timeout = float(p.value)
            elif p.name == 'on_timeout':
                self.timeout.policy = p.value
            elif p.name in self.joy:
                self.joy[p.name] = list(p.value)
            elif p.name == 'gps_dropout':
                self.sensors.gps.dropout = bool(p.value)
            elif p.name == 'sensor_noise':
                self.sensors.noisy = bool(p.value)
                self.outputs.report(self.sensors.noisy)
            elif p.name == 'real_time_factor':
                self.pacer.rtf = float(p.value)
                self.pacer.resync(self.sim.time)
            elif p.name in runtime.RUN_TIME_RATES:
                self.decimator.set_rate(p.name.removesuffix('_rate'), float(p.value))
        return SetParametersResult(successful=True)

    # commands -----------------------------------------------------------------------------
    def _accept(self, sticks) -> None:
        clipped, names = self.sim.model.clip_inputs(sticks)
        if names:
            self.get_logger().warning(
                f'stick command beyond the control limits, clamped: {", ".join(names)}',
                throttle_duration_sec=WARN_PERIOD)
        self.timeout.command(self.sim.time)
        self.sim.set_inputs(clipped)

    def on_sticks(self, msg) -> None:
        """cmd_sticks: validate (finite), clamp to the limits, hold from the next step."""
        try:
            self._accept(sticks_from_msg(msg))
            self._command_stamp = msg.header.stamp
        except (ValueError, TypeError) as err:
            self.get_logger().warning(f'rejected stick command, keeping the last valid one: {err}',
                                      throttle_duration_sec=WARN_PERIOD)

    def on_joy(self, msg) -> None:
        """joy: map axes to sticks about the trim (parameters joy_axes, joy_scales)."""
        try:
            sticks = sticks_from_joy(msg.axes, self.joy['joy_axes'], self.joy['joy_scales'],
                                     self.sim.trim_inputs, self.sim.model.input_limits)
            self._accept(sticks)
        except (ValueError, TypeError) as err:
            self.get_logger().warning(f'rejected joy message, keeping the last valid command: '
                                      f'{err}', throttle_duration_sec=WARN_PERIOD)

    # integration --------------------------------------------------------------------------
    def advance(self, steps: int) -> None:
        """Integrate ``steps`` steps, publishing at the configured rates: compiled runs
        (:meth:`.simulator.Simulator.run`) up to the next event, an output due, a GNSS
        fix released or the command time-out, or a change of the flight mode."""
        sim = self.sim
        while steps > 0 and sim.status.mode != simulator.STOPPED:
            if self.timeout.expired(sim.time) == runtime.HOLD_TRIM:
                sim.set_inputs(sim.trim_inputs)
            before = sim.status.mode
            steps -= sim.run(min(steps, self._steps_to_event()))
            if sim.status.mode != before:
                # one call site per severity: rclpy refuses a second severity at a call
                # site (ValueError), which once turned a hard landing after a lift-off
                # into an "integration error"
                event = f't={sim.time:.3f} s: {sim.status.message}'
                if sim.status.mode == simulator.STOPPED:
                    self.get_logger().error(event)
                else:
                    self.get_logger().info(event)
            self._publish()

    def _steps_to_event(self) -> int:
        """Physics steps from now to the next step at which Python has work: an output
        due, a GNSS fix whose latency ends, the command time-out acting."""
        step, dt = self.sim.steps, self.sim.dt
        nearest = self.decimator.steps_to_next(step)
        gps, timeout = self.sensors.gps, self.timeout
        for near, holds in ((gps.next_release(), gps.due_by),
                            (timeout.expiry(), timeout.expires_by)):
            if near is not None and near < (step + nearest) * dt:
                nearest = runtime.first_step_after(step, dt, near, holds) - step
        return nearest

    def _publish(self) -> None:
        due = self.decimator.due(self.sim.steps)
        fix = self.outputs.due_fix(due)
        if not due and fix is None:
            return
        sim = self.sim
        sec, nanosec = seconds_nanoseconds(sim.time)
        if 'clock' in due and self.clock_pub is not None:
            self.clock_pub.publish(self.clock_bytes.write(sec, nanosec))
        if 'odom' in due:
            self.odom_pub.publish(self.odom_bytes.write(sec, nanosec, sim.position,
                                                        sim.attitude, sim.velocity, sim.rates))
            self.tree.publish_pose(self.odom_bytes.transform(sec, nanosec))
        if 'rotor_disc' in due:
            self.tree.publish_marker(sec, nanosec)
        if 'imu' in due:
            self.imu_pub.publish(self.outputs.imu_bytes_at(sec, nanosec))
        if 'air_data' in due:
            self.vortex_ring = sim.in_vortex_ring()
            self.air_pub.publish(self.air_bytes.write(sec, nanosec, sim.air.data,
                                                      self.vortex_ring))
        self.outputs.publish(due, fix, sec, nanosec)

    def on_timer(self) -> None:
        """Free-running modes: follow the wall clock times the real-time factor, or run flat out."""
        if self.lockstep or self.paused or self.sim.status.mode == simulator.STOPPED:
            return
        try:
            for count in self.pacer.chunks(self.sim.time):
                if self.sim.status.mode == simulator.STOPPED:
                    break
                self.advance(count)
            if self.pacer.lagged:
                self.get_logger().warning(
                    f'real-time factor {self.pacer.rtf:g} not achieved ({self.pacer.lagged:.2f} s '
                    'of sim time behind): running as fast as it can',
                    throttle_duration_sec=WARN_PERIOD)
        except Exception as err:  # noqa: BLE001 - no callback exception may kill the node
            self.get_logger().error(f'integration error, stopped: {err!r}')
            self.sim.status = simulator.Status(simulator.STOPPED, f'integration error: {err!r}')

    def on_status(self) -> None:
        """Once a wall second: the status line of :func:`heli_dynamics.runtime.status_line`."""
        try:
            thrust = self.sim.main_rotor_thrust()
        except ArithmeticError:
            thrust = math.nan
        self.achieved = self.rate_meter.read(self.sim.time)
        self.get_logger().info(runtime.status_line(
            self.sim.time, self.achieved, self.sim.position, self.sim.attitude, thrust,
            self.sim.status.mode, self._short_of()))
        self.diagnostics_pub.publish(self._diagnostics())

    def _short_of(self) -> float | None:
        """The real-time factor asked for when the sim, free-running, falls short of it."""
        free = not (self.lockstep or self.paused or self.pacer.flat_out)
        return self.pacer.rtf if free and self.pacer.short else None

    def _diagnostics(self) -> DiagnosticArray:
        """The sim's flight mode, the main rotor's vortex ring state and the pacing as
        diagnostics."""
        pacing = DiagnosticStatus(name=f'{self.get_name()}: pacing', hardware_id='xcell60',
                                  level=DiagnosticStatus.OK, message='lockstep' if self.lockstep
                                  else f'real-time factor {self.achieved:.2f}')
        short_of = self._short_of()
        if short_of is not None:
            pacing.level = DiagnosticStatus.WARN
            pacing.message = (f'real-time factor {short_of:g} asked, {self.achieved:.2f} '
                              'achieved: running as fast as it can')
        pacing.values = [KeyValue(key='real_time_factor', value=f'{self.pacer.rtf:g}'),
                         KeyValue(key='real_time_factor_achieved', value=f'{self.achieved:.3f}')]
        status = DiagnosticStatus(name=f'{self.get_name()}: rotor', hardware_id='xcell60')
        if self.sim.status.mode == simulator.STOPPED:
            status.level, status.message = DiagnosticStatus.ERROR, self.sim.status.message
        elif self.vortex_ring:
            status.level = DiagnosticStatus.WARN
            status.message = 'main rotor in the vortex ring state'
        else:
            status.level, status.message = DiagnosticStatus.OK, self.sim.status.mode
        status.values = [KeyValue(key='mode', value=self.sim.status.mode),
                         KeyValue(key='vortex_ring_state', value=str(self.vortex_ring).lower()),
                         KeyValue(key='height_above_ground',
                                  value=f'{self.sim.air.data.height:.3f}')]
        return DiagnosticArray(header=Header(stamp=stamp_of(self.sim.time)),
                               status=[status, pacing])

    # services -----------------------------------------------------------------------------
    def on_reset(self, request, response):
        """Trim at the requested condition and altitude; recovers from a stop."""
        try:
            condition = FlightCondition.from_fields(condition_fields(request.condition))
            trim = self.sim.reset(condition, request.altitude)
        except (ValueError, TypeError, ArithmeticError) as err:
            response.success, response.message = False, f'malformed request: {err}'
            return response
        response.success, response.message = bool(trim.success), trim.message
        if trim.success:
            response.message += '; the air restarted: no gusts, the turbulence from its seed'
            self.sensors.gps.reset()
            response.u_trim = [float(v) for v in self.sim.trim_inputs]
            self.timeout.command(self.sim.time)
            self.pacer.resync(self.sim.time)
            self._publish()
        return response

    async def on_step(self, request, response):
        """Lockstep: advance the requested number of steps (at most MAX_STEPS; 0 answers the
        time only, after the callbacks that were ready before it), in slices of
        STEP_SLICE between which pause, parameters, sticks and signals are served; answer
        with the sim time and the stamp of the last stick command taken (a lockstep
        controller's client steps once its answer is in). Pausing ends a running request
        early."""
        steps = int(request.steps)
        if not self.lockstep:
            response.success, response.message = False, 'not in lockstep mode (parameter lockstep)'
        elif self.sim.status.mode == simulator.STOPPED:
            response.success, response.message = False, self.sim.status.message
        elif not 0 <= steps <= MAX_STEPS:
            response.success = False
            response.message = f'steps must be 0 to {MAX_STEPS}, got {steps}'
        elif steps == 0:     # Step.srv: 0 only reports the time
            response.success, response.message = True, 'ok'
        elif self.paused:
            response.success, response.message = False, 'paused: resume with ~/pause false'
        else:
            done = 0
            try:
                while (done < steps and not self.paused
                       and self.sim.status.mode != simulator.STOPPED):
                    count = min(STEP_SLICE, steps - done)
                    self.advance(count)
                    done += count
                    if done < steps:
                        self._wake.trigger()
                        await _NextSpin()
                response.success = done == steps and self.sim.status.mode != simulator.STOPPED
                response.message = (f'paused after {done} of {steps} steps' if self.paused
                                    else self.sim.status.message or 'ok')
            except Exception as err:  # noqa: BLE001 - answer instead of dying
                response.success, response.message = False, f'integration error: {err!r}'
        response.stamp = stamp_of(self.sim.time)
        response.command_stamp = self._command_stamp
        return response

    def on_gust(self, request, response):
        """Start a 1-cosine gust: amplitude and length per body axis (FLU), hold distance."""
        try:
            self.sim.air.add_gust(flu_to_frd(request.amplitude), list(request.length),
                                  float(request.hold), self.sim.attitude)
        except (ValueError, TypeError) as err:
            response.success, response.message = False, f'gust refused: {err}'
            return response
        response.success = True
        response.message = f'gust started ({self.sim.air.active_gusts} active)'
        return response

    def on_clear_gusts(self, request, response):
        """End every active gust at once."""
        response.success = True
        response.message = f'{self.sim.air.clear_gusts()} gusts cleared'
        return response

    def on_pause(self, request, response):
        """Pause (data=true) or resume (false) the integration; in lockstep, pausing ends
        a running ~/step request and refuses new ones until resumed."""
        self.paused = bool(request.data)
        if not self.paused:
            self.pacer.resync(self.sim.time)
        response.success, response.message = True, 'paused' if self.paused else 'running'
        return response


def main(args=None):
    """Run the node until Ctrl-C or a shutdown request."""
    return spin(SimNode, args)
