"""A FlightLog written in the autopilots' formats with those formats' own tools: PX4
ULog (pyulog's writer) and ArduPilot DataFlash (pymavlink's message packer, the one its
mavextract and mavmerge tools write .bin files with). The rosbag2 writer is the
product's (heli_tools.identify.rehearse.write_bag, rosbags' writer)."""
from __future__ import annotations

import struct

import numpy as np

from heli_dynamics.physics.rigid_body import dcm_from_euler, quaternion_from_euler

ORDER = {'collective': 0, 'pedal': 1, 'lateral': 2, 'longitudinal': 3}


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
    attitude = np.array([quaternion_from_euler(*s[6:9]) for s in log.states])
    velocity = ned_velocity(log)
    stamp = (log.time * 1e6).astype(np.uint64) + np.uint64(1_000_000)
    topics = {
        'vehicle_angular_velocity': [('float', 3, 'xyz', log.states[:, 3:6])],
        'vehicle_attitude': [('float', 4, 'q', attitude)],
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
