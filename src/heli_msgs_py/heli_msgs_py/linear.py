"""Linear models and modes <-> heli_msgs LinearModel, Mode (no rclpy)."""
from __future__ import annotations

import math

from .arrays import from_flat, to_flat


def fill_linear_model(msg, lin):
    """Fill a heli_msgs/LinearModel from a LinearModel-like object (a, b, names, units, trim)."""
    msg.form = lin.form
    msg.state_names, msg.state_units = list(lin.state_names), list(lin.state_units)
    msg.input_names, msg.input_units = list(lin.input_names), list(lin.input_units)
    msg.n_states, msg.n_inputs = len(lin.state_names), len(lin.input_names)
    msg.a, msg.b = to_flat(lin.a), to_flat(lin.b)
    msg.x_trim = [float(v) for v in lin.x_trim]
    msg.u_trim = [float(v) for v in lin.u_trim]
    if getattr(lin, 'e', None) is not None:
        msg.disturbance_names = list(lin.disturbance_names)
        msg.disturbance_units = list(lin.disturbance_units)
        msg.n_disturbances = len(lin.disturbance_names)
        msg.e = to_flat(lin.e)
    return msg


def matrices_of(msg):
    """(A, B) numpy arrays of a heli_msgs/LinearModel."""
    return (from_flat(msg.a, msg.n_states, msg.n_states),
            from_flat(msg.b, msg.n_states, msg.n_inputs))


def disturbance_matrix_of(msg):
    """E of a heli_msgs/LinearModel (n_states x n_disturbances)."""
    return from_flat(msg.e, msg.n_states, msg.n_disturbances)


def fill_mode(msg, mode):
    """Fill a heli_msgs/Mode from a heli_linearizer Mode."""
    msg.name = mode.name
    msg.real, msg.imag = float(mode.eigenvalue.real), float(abs(mode.eigenvalue.imag))
    msg.damping_ratio = float(mode.damping_ratio)
    msg.natural_frequency = float(mode.natural_frequency)
    for field in ('time_constant', 'period', 'time_to_half', 'time_to_double'):
        setattr(msg, field, float(getattr(mode, field)))
    msg.dominant_states = list(mode.dominant_states)
    msg.shape_magnitude = [float(v) for v in mode.shape_magnitude]
    msg.shape_phase = [float(v) for v in mode.shape_phase]
    return msg


def mode_summary(mode) -> str:
    """One human line for a mode: name, eigenvalue, damping, frequency, time to half/double."""
    lam = mode.eigenvalue
    eig = f'{lam.real:.4g} +- {abs(lam.imag):.4g}i' if lam.imag else f'{lam.real:.4g}'
    if math.isfinite(mode.time_to_half):
        when = f'half in {mode.time_to_half:.3g} s'
    elif math.isfinite(mode.time_to_double):
        when = f'UNSTABLE, doubles in {mode.time_to_double:.3g} s'
    else:
        when = 'neutral'
    return (f'{mode.name}: lambda {eig} 1/s, zeta {mode.damping_ratio:.3g}, '
            f'wn {mode.natural_frequency:.4g} rad/s, {when}')
