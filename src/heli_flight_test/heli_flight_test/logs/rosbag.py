"""rosbag2 bags (MCAP or sqlite3) as flight logs: the suite's bags and bags of a real
vehicle recorded with ``ros2 bag record``. Inputs from ``actuators`` (the servo positions)
or ``cmd_sticks``; states from ``odom`` (nav_msgs/Odometry, REP 103: ENU world, FLU body),
with the body rates of ``imu/data`` (sensor_msgs/Imu) when the bag has it: the gyro
reading, not the odometry's estimate. A mapping's ``topics`` renames them."""
from __future__ import annotations

from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader

from heli_dynamics.labels import MEASURED
from heli_msgs_py.frames import flu_to_frd

from ..bag_types import typestore
from ..flight_log import FlightLog, read_flight

#: The suite's topics, by role.
TOPICS = {'odom': '/odom', 'sticks': '/cmd_sticks', 'actuators': '/actuators',
          'imu': '/imu/data', 'air': '/air_data'}


def gyro(path, topic: str) -> tuple:
    """(times [s], body rates FRD [rad/s]) of the Imu messages on ``topic``, empty if none."""
    times, rates = [], []
    with AnyReader([path], default_typestore=typestore()) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        if not connections:      # (an empty list would read every topic)
            return np.zeros(0), np.zeros((0, 3))
        for conn, _, raw in reader.messages(connections=connections):
            msg: Any = reader.deserialize(raw, conn.msgtype)
            w = msg.angular_velocity
            times.append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
            rates.append(flu_to_frd((w.x, w.y, w.z)))
    return np.array(times), np.array(rates).reshape(-1, 3)


def read(path, spec=None) -> FlightLog:
    """The flight in the bag at ``path``."""
    from . import LogError
    topics = dict(TOPICS, **(spec.topics_by_role if spec is not None else {}))
    log = read_flight(path, topics['odom'], topics['sticks'], topics['air'], topics['actuators'])
    try:
        times, rates = gyro(path, topics['imu'])
    except Exception as err:
        raise LogError(f'cannot read {topics["imu"]} of {path}: {err}') from err
    if len(times) >= 2:
        for k, name in enumerate(('p', 'q', 'r')):
            log.states[:, MEASURED.index(name)] = np.interp(log.time, times, rates[:, k])
    return log
