"""rosbag2 bags (MCAP or sqlite3) as flight logs: the suite's bags and bags of a real
vehicle recorded with ``ros2 bag record``. Inputs from ``actuators`` (the servo positions)
or ``cmd_sticks``; states from ``odom`` (nav_msgs/Odometry, REP 103: ENU world, FLU body),
with the body rates of ``imu/data`` (sensor_msgs/Imu) when the bag has it: the gyro
reading, not the odometry's estimate. A mapping's ``topics`` renames them."""
from __future__ import annotations

import numpy as np

from heli_dynamics.labels import MEASURED

from ..flight_log import FlightLog, read_flight

#: The suite's topics, by role.
TOPICS = {'odom': '/odom', 'sticks': '/cmd_sticks', 'actuators': '/actuators',
          'imu': '/imu/data', 'air': '/air_data'}


def read(path, spec=None) -> FlightLog:
    """The flight in the bag at ``path``."""
    topics = dict(TOPICS, **(spec.topics_by_role if spec is not None else {}))
    log = read_flight(path, topics['odom'], topics['sticks'], topics['air'], topics['actuators'],
                      topics['imu'])
    if len(log.gyro_time) >= 2:
        order = np.argsort(log.gyro_time, kind='stable')
        for k, name in enumerate(('p', 'q', 'r')):
            log.states[:, MEASURED.index(name)] = np.interp(log.time, log.gyro_time[order],
                                                            log.gyro[order, k])
    return log
