"""A recorded flight as numpy arrays in the paper's axes (reads any rosbag2 bag, no rclpy).

``odom`` gives the states u v w p q r phi theta psi (body FRD, attitude of FRD in NED)
and the NED position, at the odometry header stamps (sim time); ``cmd_sticks`` gives
the four inputs in the model's order at their header stamps (the bag's log time when a
command carries no stamp). Bags are MCAP or sqlite3, directories or single files.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader

from heli_dynamics.labels import MEASURED
from heli_dynamics.states import measured_states
from heli_msgs_py.messages import STICK_FIELDS, odometry_state

from .bag_types import typestore


class BagError(Exception):
    """The bag cannot be read, or lacks what a flight log needs."""


@dataclass
class FlightLog:
    """States at the odometry times and sticks at the command times, SI units and radians."""

    time: np.ndarray                 # [s] (N,)
    states: np.ndarray               # (N, 9) in labels.MEASURED order
    position: np.ndarray             # [m] (N, 3) north, east, down
    stick_time: np.ndarray           # [s] (M,)
    sticks: np.ndarray               # [rad] (M, 4) delta_coll delta_ped delta_lat delta_long
    parameter_set: str | None = None  # from a recorded modal_report, if any
    counts: dict = field(default_factory=dict)  # messages per topic

    def state(self, name: str) -> np.ndarray:
        """One state's time history."""
        return self.states[:, MEASURED.index(name)]


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def odometry_row(msg) -> tuple:
    """(u v w p q r phi theta psi, NED position) of a nav_msgs/Odometry from the sim."""
    velocity, rates, attitude, position = odometry_state(msg)
    return measured_states(velocity, rates, attitude), position


def read_flight(bag, odom_topic: str = '/odom', sticks_topic: str = '/cmd_sticks') -> FlightLog:
    """Read a flight from the bag at ``bag``; BagError says what is missing or damaged."""
    path = Path(bag)
    if not path.exists():
        raise BagError(f'{path} does not exist')
    if path.is_dir() and not (path / 'metadata.yaml').exists():
        raise BagError(f'{path} has no metadata.yaml: the recorder was killed; '
                       f'run `heli reindex {path}` to recover it')
    time, states, position, stick_time, sticks = [], [], [], [], []
    parameter_set = None
    try:
        with AnyReader([path], default_typestore=typestore()) as reader:
            counts = {c.topic: c.msgcount for c in reader.connections}
            for conn, log_time, raw in reader.messages():
                if conn.topic not in (odom_topic, sticks_topic, '/modal_report'):
                    continue
                msg: Any = reader.deserialize(raw, conn.msgtype)
                if conn.topic == odom_topic:
                    row, pos = odometry_row(msg)
                    time.append(_seconds(msg.header.stamp))
                    states.append(row)
                    position.append(pos)
                elif conn.topic == sticks_topic:
                    stamp = _seconds(msg.header.stamp)
                    stick_time.append(stamp if stamp > 0 else log_time * 1e-9)
                    sticks.append([getattr(msg, name) for name in STICK_FIELDS])
                else:
                    parameter_set = msg.model.condition.parameter_set or parameter_set
    except Exception as err:
        raise BagError(f'cannot read {path}: {err}') from err
    if not time:
        raise BagError(f'{path} has no {odom_topic} messages')
    order = np.argsort(stick_time, kind='stable')
    return FlightLog(np.array(time), np.array(states), np.array(position),
                     np.array(stick_time)[order], np.array(sticks).reshape(-1, 4)[order],
                     parameter_set, counts)
