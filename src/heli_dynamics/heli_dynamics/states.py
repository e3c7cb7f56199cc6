"""Conversions between the state layouts of :mod:`.labels` (SI units, rad)."""
from __future__ import annotations

import numpy as np

from . import labels
from .physics.rigid_body import euler_from_quaternion, quaternion_from_euler


def quaternion_state(euler_state, altitude: float) -> np.ndarray:
    """Quaternion-layout state from an Euler-layout one (a trim), at ``altitude`` [m] above
    the ground; the Euler state's position is replaced."""
    x = np.asarray(euler_state, dtype=float)
    q = quaternion_from_euler(x[labels.PHI], x[labels.THETA], x[labels.PSI])
    return np.concatenate([x[labels.VELOCITY], x[labels.RATES], q,
                           x[labels.A1S:labels.B1S + 1], [0.0, 0.0, -altitude],
                           x[labels.OMEGA:]])


def measured_states(velocity, rates, attitude) -> np.ndarray:
    """The :data:`~.labels.MEASURED` states from body velocity [m/s] and rates [rad/s] (FRD)
    and the attitude quaternion body -> NED, e.g. of an odometry message."""
    return np.concatenate([velocity, rates, euler_from_quaternion(*attitude)])
