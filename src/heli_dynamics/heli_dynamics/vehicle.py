"""The vehicle's compiled step: servos, air and the model's RK4 step together, on named
bundles (:class:`~.actuators.ServoBank`, :class:`~.air.AirBank`), and runs of it between
events. The Simulator (and so the sim node), the campaigns' closed loop and the batched
learning environments all advance the vehicle through :func:`fly_steps`.

A step: the servos move toward the held commands (their positions of now are flown), the
air is sampled at the step's start, and the state takes one RK4 step with the quaternion
renormalized, each inflow solve started from the rotor's last root (the vehicle's
``inflow``: NaN at a start, :func:`.model.component_loads`). A run stops before
accepting a step whose new state is not finite, reaches the ground descending, or is
past the divergence limits: the caller decides what that step means (a touchdown, a
stop, a ground strike). Axes NED/FRD, SI.
"""
from __future__ import annotations

import math

import numpy as np

from .actuators import servo_step
from .air import air_step
from .jit import hot
from .labels import QUAT_W, QUAT_X_N
from .model import flight_rk4
from .physics.rigid_body import dcm_from_quaternion

#: Largest speed [m/s] and body rate [rad/s] before the state counts as diverged.
MAX_SPEED_LIMIT, MAX_RATE_LIMIT = 100.0, 50.0
#: How a run of :func:`fly_steps` ended: every step taken, or stopped at a step whose new
#: state is not finite, touches the ground descending, or is past a divergence limit.
RAN, NOT_FINITE, GROUND, TOO_FAST, TOO_FAST_TURNING = range(5)


@hot
def checked_step(p, x, inputs, air, inflow, dt: float):
    """One RK4 step of the quaternion layout in ``air`` with the quaternion renormalized
    and the inflow solves warm-started from ``inflow`` (updated); also whether the new
    state is finite, its speed [m/s] and its largest body rate [rad/s]."""
    new = flight_rk4(p, x, inputs, (air, inflow), dt)
    norm = math.sqrt(new[QUAT_W] ** 2 + new[QUAT_W + 1] ** 2 + new[QUAT_W + 2] ** 2
                     + new[QUAT_W + 3] ** 2)
    for k in range(QUAT_W, QUAT_W + 4):
        new[k] /= norm
    speed = math.sqrt(new[0] ** 2 + new[1] ** 2 + new[2] ** 2)
    rate = max(abs(new[3]), abs(new[4]), abs(new[5]))
    return new, bool(np.all(np.isfinite(new))), speed, rate


@hot
def descent_rate(x) -> float:
    """Downward earth-frame speed [m/s] of quaternion-layout state ``x``."""
    dcm = dcm_from_quaternion(x[QUAT_W], x[QUAT_W + 1], x[QUAT_W + 2], x[QUAT_W + 3])
    return dcm[2][0] * x[0] + dcm[2][1] * x[1] + dcm[2][2] * x[2]


@hot
def fly_steps(p, x, commands, inputs, inflow, servos, air, noise, dt: float, steps: int, done):
    """Advance ``x`` in place by up to ``steps`` steps of ``dt`` [s] with the stick
    ``commands`` held; ``inputs`` takes what the model flies (the servos' positions, or
    the commands without servos), ``inflow`` the rotors' last inflow roots (main, tail;
    NaN: none yet), ``noise`` the turbulence's unit normals (row k for step
    k, or one row for all) and ``done[0]`` the steps taken, as they are taken (so an
    ArithmeticError leaves them counted). Returns (how it ended, the new state of the
    step it stopped at (``x`` when every step ran), its speed [m/s], its largest rate)."""
    for k in range(steps):
        if servos.on:
            servo_step(servos, commands, inputs)
        else:
            inputs[:] = commands
        air_step(air, x, noise[k % len(noise)], dt)
        new, finite, speed, rate = checked_step(p, x, inputs, air.vector, inflow, dt)
        if not finite:
            return NOT_FINITE, new, speed, rate
        if new[QUAT_X_N + 2] >= 0.0 and descent_rate(new) > 0.0:
            return GROUND, new, speed, rate
        if speed > MAX_SPEED_LIMIT:
            return TOO_FAST, new, speed, rate
        if rate > MAX_RATE_LIMIT:
            return TOO_FAST_TURNING, new, speed, rate
        x[:] = new
        done[0] += 1
    return RAN, x, 0.0, 0.0
