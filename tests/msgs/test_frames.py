"""NED/FRD -> ENU/FLU conversions against absolute references (REP 103, 105, 145)."""
import math

import numpy as np
import pytest

from heli_dynamics.physics.rigid_body import quaternion_from_euler
from heli_msgs_py.frames import attitude_ned_frd_to_enu_flu, frd_to_flu, ned_to_enu


def _rotate(q, v):
    w, x, y, z = q
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    return r @ np.asarray(v, dtype=float)


def test_positions_and_body_vectors():
    assert ned_to_enu([1.0, 2.0, 3.0]).tolist() == [2.0, 1.0, -3.0]   # 1 m north, 2 east, 3 down
    assert frd_to_flu([1.0, 2.0, 3.0]).tolist() == [1.0, -2.0, -3.0]


def test_level_heading_north_is_yaw_90_deg_in_enu():
    q = attitude_ned_frd_to_enu_flu(quaternion_from_euler(0.0, 0.0, 0.0))
    # REP 103: yaw is measured from east, counter-clockwise; north is +90 deg
    assert q == pytest.approx([math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)], abs=1e-12)


@pytest.mark.parametrize('phi, theta, psi', [(0.3, 0.0, 0.0), (0.0, 0.4, 0.0), (0.2, -0.3, 1.1)])
def test_body_axes_point_where_the_euler_angles_say(phi, theta, psi):
    q = attitude_ned_frd_to_enu_flu(quaternion_from_euler(phi, theta, psi))
    # nose (FLU +x) in ENU: pitch up theta lifts it, heading psi turns it clockwise from north
    nose = _rotate(q, [1.0, 0.0, 0.0])
    expected = [math.cos(theta) * math.sin(psi), math.cos(theta) * math.cos(psi), math.sin(theta)]
    assert nose == pytest.approx(expected, abs=1e-12)
    # roll right phi (right wing down) tips the left axis (FLU +y) up by sin(phi) cos(theta)
    left = _rotate(q, [0.0, 1.0, 0.0])
    assert left[2] == pytest.approx(math.sin(phi) * math.cos(theta), abs=1e-12)
