"""The bare airframe's attitude responses from its linear model (issue 41): roll attitude
to lateral cyclic, pitch attitude to longitudinal cyclic, heading to pedal, each
``C (j omega I - A)^-1 b`` of the model's A and the input's column of B, and their
ADS-33 bandwidth and phase delay (:mod:`.bandwidth`).

The bare airframe is a rate response type (an attitude integrates the rate the stick
commands). Its responses are taken at :data:`OMEGA` [rad/s] from each axis's
:data:`LOWEST` frequency (above the phugoids, whose phase swings would otherwise set the
low end) to 150 rad/s, below the rotor's 1/rev (167 rad/s) the linear model does not
resolve. A
response whose command moves its attitude the other way (negative gain at low frequency)
is taken with the sign that moves it the same way, as a pilot's stick is rigged.
"""
from __future__ import annotations

import numpy as np

from .bandwidth import RATE, Bandwidth, attitude_bandwidth, unwrapped_phase_deg

#: The frequencies of the responses [rad/s].
OMEGA = np.logspace(np.log10(0.3), np.log10(150.0), 800)
#: Axis -> (attitude state, input) as the linear models name them.
AXES = {'roll': ('phi', 'delta_lat'), 'pitch': ('theta', 'delta_long'),
        'yaw': ('psi', 'delta_ped')}
#: Axis -> the lowest frequency [rad/s] of its response: roll and pitch from 1 rad/s, above
#: the phugoids (0.17-0.34 rad/s: at 10 m/s the pitch phase crosses -180 deg at 0.34 rad/s
#: in the phugoid, a crossing the criterion is not about; ADS-33's full-size boundaries,
#: 1-4 rad/s, Froude-scale to 3-12 rad/s for the X-Cell); the heading from 0.3 rad/s, below
#: its yaw mode (1 rad/s at hover), which is its bandwidth.
LOWEST = {'roll': 1.0, 'pitch': 1.0, 'yaw': 0.3}


def response(a, b, state_names, input_names, output: str, command: str, omega=OMEGA):
    """``output``'s frequency response to ``command`` (complex, per unit input) at ``omega``."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    i, j = list(state_names).index(output), list(input_names).index(command)
    n = len(a)
    return np.array([np.linalg.solve(1j * w * np.eye(n) - a, b[:, j])[i] for w in omega])


def axis_figures(lin, axis: str, omega=OMEGA) -> Bandwidth:
    """The bandwidth and phase delay of one axis of the linear model ``lin`` (a
    :class:`heli_linearizer.linearize.LinearModel` of a form holding its attitude)."""
    output, command = AXES[axis]
    omega = np.asarray(omega)[np.asarray(omega) >= LOWEST[axis]]
    g = response(lin.a, lin.b, lin.state_names, lin.input_names, output, command, omega)
    if unwrapped_phase_deg(g)[0] < -180.0:
        g = -g
    return attitude_bandwidth(omega, g, RATE)


def airframe_figures(lin, omega=OMEGA) -> dict:
    """Axis -> :class:`Bandwidth` of every axis of :data:`AXES`."""
    return {axis: axis_figures(lin, axis, omega) for axis in AXES}
