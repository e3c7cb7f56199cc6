"""A FlightLog written in each format the identification reads, with that format's own
tools: rosbag2 (MCAP or sqlite3, rosbags' writer, as ``ros2 bag record`` lays it out),
PX4 ULog (pyulog's writer) and ArduPilot DataFlash (pymavlink's message packer, the one
its mavextract and mavmerge tools write .bin files with)."""
from __future__ import annotations

import struct

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer

from heli_dynamics.labels import INPUTS
from heli_dynamics.physics.rigid_body import dcm_from_euler
from heli_flight_test.bag_types import typestore
from heli_msgs_py.frames import enu_flu_attitude, frd_to_flu, ned_to_enu

ORDER = {'collective': 0, 'pedal': 1, 'lateral': 2, 'longitudinal': 3}


def _quaternion(phi, theta, psi) -> tuple:
    """(w, x, y, z) of FRD in NED from Z-Y-X Euler angles."""
    cr, sr = np.cos(phi / 2), np.sin(phi / 2)
    cp, sp = np.cos(theta / 2), np.sin(theta / 2)
    cy, sy = np.cos(psi / 2), np.sin(psi / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def write_bag(log, path, storage: str = 'mcap', imu: bool = True) -> None:
    """odom, imu/data (the log's rates as the gyro's), actuators and cmd_sticks."""
    ts = typestore()
    t = ts.types
    plugin = StoragePlugin.MCAP if storage == 'mcap' else StoragePlugin.SQLITE3
    with Writer(path, version=9, storage_plugin=plugin) as writer:
        conns = {name: writer.add_connection(topic, kind, typestore=ts) for name, topic, kind in (
            ('odom', '/odom', 'nav_msgs/msg/Odometry'), ('imu', '/imu/data', 'sensor_msgs/msg/Imu'),
            ('act', '/actuators', 'heli_msgs/msg/Actuators'),
            ('sticks', '/cmd_sticks', 'heli_msgs/msg/StickCommand'))}

        def header(time):
            sec = int(np.floor(time))
            stamp = t['builtin_interfaces/msg/Time'](sec, int(round((time - sec) * 1e9)))
            return t['std_msgs/msg/Header'](stamp, 'world')

        vec = t['geometry_msgs/msg/Vector3']
        for k, time in enumerate(log.time):
            s = log.states[k]
            v, w = frd_to_flu(s[0:3]), frd_to_flu(s[3:6])
            qw, qx, qy, qz = enu_flu_attitude(*_quaternion(*s[6:9]))
            q = t['geometry_msgs/msg/Quaternion'](qx, qy, qz, qw)
            e = ned_to_enu(log.position[k])
            pose = t['geometry_msgs/msg/PoseWithCovariance'](
                t['geometry_msgs/msg/Pose'](t['geometry_msgs/msg/Point'](*e), q), np.zeros(36))
            twist = t['geometry_msgs/msg/TwistWithCovariance'](
                t['geometry_msgs/msg/Twist'](vec(*v), vec(*w)), np.zeros(36))
            odom = t['nav_msgs/msg/Odometry'](header(time), 'base_link', pose, twist)
            stamp = int(round(time * 1e9))
            writer.write(conns['odom'], stamp, ts.serialize_cdr(odom, odom.__msgtype__))
            if imu:
                msg = t['sensor_msgs/msg/Imu'](header(time), q, np.zeros(9), vec(*w),
                                               np.zeros(9), vec(0.0, 0.0, 9.81), np.zeros(9))
                writer.write(conns['imu'], stamp, ts.serialize_cdr(msg, msg.__msgtype__))
            act = t['heli_msgs/msg/Actuators'](header(time), list(INPUTS),
                                               log.sticks[k].astype(float),
                                               log.actuators[k].astype(float), True)
            writer.write(conns['act'], stamp, ts.serialize_cdr(act, act.__msgtype__))
            fields = ('collective', 'longitudinal', 'lateral', 'pedal')   # the .msg order
            sticks = t['heli_msgs/msg/StickCommand'](
                header(time), *(float(log.sticks[k][ORDER[f]]) for f in fields))
            writer.write(conns['sticks'], stamp, ts.serialize_cdr(sticks, sticks.__msgtype__))


#: The servo outputs the log files carry: angle [rad] = SCALE * (output - CENTER).
PWM_CENTER, PWM_SCALE = 1500.0, 0.0005        # rad per us
NORMALIZED_SCALE = 0.3                          # rad per unit of [-1, 1]


def ned_velocity(log) -> np.ndarray:
    """The log's body velocities in NED."""
    return np.array([np.asarray(dcm_from_euler(*s[6:9])) @ s[0:3] for s in log.states])


def write_ulog(log, path) -> None:
    """vehicle_angular_velocity, vehicle_attitude, vehicle_local_position and
    actuator_servos (normalized outputs), through pyulog's writer."""
    from pyulog import ULog
    quaternion = np.array([_quaternion(*s[6:9]) for s in log.states])
    velocity = ned_velocity(log)
    stamp = (log.time * 1e6).astype(np.uint64) + np.uint64(1_000_000)
    topics = {
        'vehicle_angular_velocity': [('float', 3, 'xyz', log.states[:, 3:6])],
        'vehicle_attitude': [('float', 4, 'q', quaternion)],
        'vehicle_local_position': [('float', 0, name, column) for name, column in zip(
            ('x', 'y', 'z', 'vx', 'vy', 'vz'), np.hstack([log.position, velocity]).T)],
        'actuator_servos': [('float', 4, 'control', log.actuators / NORMALIZED_SCALE)],
    }
    ulog = ULog(None)
    ulog._start_timestamp = int(stamp[0])
    for msg_id, (name, fields) in enumerate(topics.items()):
        text = f'{name}:uint64_t timestamp;' + ''.join(
            f'{kind}[{n}] {field};' if n else f'{kind} {field};' for kind, n, field, _ in fields)
        ulog._message_formats[name] = ULog.MessageFormat(text.encode(), None)
        subscription = ULog._MessageAddLogged(struct.pack('<BH', 0, msg_id) + name.encode(), None,
                                              ulog._message_formats)
        array = np.zeros(len(stamp), dtype=subscription.dtype)
        array['timestamp'] = stamp
        for _, n, field, data in fields:
            for k in range(max(n, 1)):
                array[f'{field}[{k}]' if n else field] = data[:, k] if n else data
        subscription.buffer = bytearray(array.tobytes())
        ulog._data_list.append(ULog.Data(subscription))
    ulog.write_ulog(str(path))


def write_dataflash(log, path) -> None:
    """IMU (gyro), ATT (degrees), XKF1 (NED velocity and position) and RCOU (servo PWM on
    C1-C4 in the model's input order), as FMT-described binary messages."""
    from pymavlink.DFReader import DFFormat, DFMessage
    velocity = ned_velocity(log)
    fmt_fmt = DFFormat(0x80, 'FMT', 89, 'BBnNZ', 'Type,Length,Name,Format,Columns')
    kinds = {'IMU': ('QBfff', 'TimeUS,I,GyrX,GyrY,GyrZ'), 'ATT': ('Qfff', 'TimeUS,Roll,Pitch,Yaw'),
             'XKF1': ('QBffffff', 'TimeUS,C,VN,VE,VD,PN,PE,PD'),
             'RCOU': ('QHHHH', 'TimeUS,C1,C2,C3,C4')}
    out = bytearray()
    formats = {}
    for k, (name, (codes, columns)) in enumerate(kinds.items()):
        fmt = DFFormat(0x81 + k, name, 3 + struct.calcsize('<' + ''.join(
            {'Q': 'Q', 'B': 'B', 'f': 'f', 'H': 'H'}[c] for c in codes)), codes, columns)
        formats[name] = fmt
        out += DFMessage(fmt_fmt, [fmt.type, fmt.len, name, codes, columns], False, None).get_msgbuf()
    for k, time in enumerate(log.time):
        us = int(time * 1e6) + 1_000_000
        s = log.states[k]
        pwm = np.clip(np.round(PWM_CENTER + log.actuators[k] / PWM_SCALE), 0, 65535).astype(int)
        for name, values in (('IMU', [us, 0, *s[3:6]]), ('ATT', [us, *np.degrees(s[6:9])]),
                             ('XKF1', [us, 0, *velocity[k], *log.position[k]]),
                             ('RCOU', [us, *pwm])):
            out += DFMessage(formats[name], values, False, None).get_msgbuf()
    with open(path, 'wb') as handle:
        handle.write(out)
