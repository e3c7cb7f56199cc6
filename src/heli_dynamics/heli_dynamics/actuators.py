"""Servo dynamics of the swashplate and tail channels, with a transport delay, a slew
limit and the travel limits (ROS-free).

Gavrilets' X-Cell servos ([G15] section 15.5): the three swashplate servos (collective,
lateral, longitudinal)

    H(s) = (s/104 + 1)/(s/33 + 1) * wn^2/(s^2 + 2 zeta wn s + wn^2), wn = 36 rad/s, zeta = 0.5

and the tail servo a second-order lag at 7 Hz (44 rad/s), zeta = 0.6; all of unit DC
gain. Each channel is realized as the lead-lag into the second-order lag, so its first
state is the achieved position:

    swashplate: x = (delta, delta_dot, lead), lead' = -p lead + c,
                r = (p/z) c + (p/z)(z - p) lead,  delta'' = wn^2 (r - delta) - 2 zeta wn delta'
    tail:       x = (delta, delta_dot),          delta'' = wn^2 (c - delta) - 2 zeta wn delta'

A command c passes the transport delay, then the slew limit (the reference moves no faster
than full travel in ``travel_time``), then the dynamics, discretized exactly (zero-order
hold) at the physics step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import labels
from .integrate import discretize
from .jit import hot


@dataclass(frozen=True)
class ServoSpec:
    """Servo parameters; [G15] section 15.5 unless marked."""

    zero: float = 104.0           # rad/s, lead-lag zero (printed T_z = 104)
    pole: float = 33.0            # rad/s, lead-lag pole (printed T_p = 33)
    wn: float = 36.0              # rad/s, swashplate servos
    zeta: float = 0.5
    tail_wn: float = 2.0 * math.pi * 7.0   # rad/s, tail servo (7 Hz)
    tail_zeta: float = 0.6
    #: Transport delay [s]: one frame of 50 Hz analog PWM (realism-reference section 5).
    delay: float = 0.02
    #: Time for full travel, -limit to +limit [s]: 120 deg of servo arm at 0.10 s/60 deg,
    #: a digital hobby servo (ArduPilot's default is 0.14 s/60 deg).
    travel_time: float = 0.2

    def __post_init__(self):
        values = (self.zero, self.pole, self.wn, self.zeta, self.tail_wn, self.tail_zeta,
                  self.travel_time)
        if not all(math.isfinite(v) and v > 0.0 for v in values):
            raise ValueError(f'servo parameters must be positive numbers, got {values}')
        if not (math.isfinite(self.delay) and 0.0 <= self.delay <= 1.0):
            raise ValueError(f'servo delay must be 0 to 1 s, got {self.delay}')


#: Input channels that are swashplate servos (the others: the tail).
SWASHPLATE = (labels.COLL, labels.LAT, labels.LONG)
#: The servo states' suffixes per channel kind, and their units.
SWASHPLATE_STATES = (('servo', 'rad'), ('servo_rate', 'rad/s'), ('servo_lead', 'rad s'))
TAIL_STATES = (('servo', 'rad'), ('servo_rate', 'rad/s'))


def channel_model(spec: ServoSpec, channel: int) -> tuple[np.ndarray, np.ndarray]:
    """Continuous (A, B) of one channel's realization; its output is the first state."""
    if channel in SWASHPLATE:
        z, p, wn, zeta = spec.zero, spec.pole, spec.wn, spec.zeta
        k = p / z
        a = np.array([[0.0, 1.0, 0.0],
                      [-wn * wn, -2.0 * zeta * wn, wn * wn * k * (z - p)],
                      [0.0, 0.0, -p]])
        b = np.array([0.0, wn * wn * k, 1.0])
        return a, b
    wn, zeta = spec.tail_wn, spec.tail_zeta
    return np.array([[0.0, 1.0], [-wn * wn, -2.0 * zeta * wn]]), np.array([0.0, wn * wn])


def bank(spec: ServoSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple, tuple]:
    """All four channels in input order (eq. 47): block-diagonal A, B (commands in),
    C (positions out), and the state names and units (e.g. ``delta_coll_servo``)."""
    blocks = [channel_model(spec, ch) for ch in range(len(labels.INPUTS))]
    n = sum(a.shape[0] for a, _ in blocks)
    a_all, b_all = np.zeros((n, n)), np.zeros((n, len(blocks)))
    c_all = np.zeros((len(blocks), n))
    names, units, start = [], [], 0
    for ch, (a, b) in enumerate(blocks):
        size = a.shape[0]
        a_all[start:start + size, start:start + size] = a
        b_all[start:start + size, ch] = b
        c_all[ch, start] = 1.0
        suffixes = SWASHPLATE_STATES if ch in SWASHPLATE else TAIL_STATES
        names += [f'{labels.INPUTS[ch]}_{suffix}' for suffix, _ in suffixes]
        units += [unit for _, unit in suffixes]
        start += size
    return a_all, b_all, c_all, tuple(names), tuple(units)


class ServoBank(NamedTuple):
    """The four servos as the compiled step moves them: ``on`` False flies the commands
    themselves (the arrays are then empty). Discretized (Ad, Bd), C, the state and the
    slew-limited reference (moved in place), the delay line (a ring of the last commands,
    the oldest at ``slot[0]``), the travel limits [rad] and the slew per step [rad]."""

    on: bool
    ad: np.ndarray
    bd: np.ndarray
    c: np.ndarray
    state: np.ndarray
    reference: np.ndarray
    line: np.ndarray
    slot: np.ndarray        # (1,) int
    limits: np.ndarray
    max_step: np.ndarray


#: The bank of a vehicle without servo dynamics.
NO_SERVOS = ServoBank(False, np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0),
                      np.zeros(0), np.zeros((0, 0)), np.zeros(1, dtype=np.int64), np.zeros(0),
                      np.zeros(0))


@hot
def servo_step(bank, command, positions) -> None:
    """One servo step in place (see :meth:`Servos.step`): ``positions`` [rad] takes the
    positions held over it. Plain loops: the bank is 10 states, too small for the
    products' library calls."""
    ad, bd, c, state, reference, line = (bank.ad, bank.bd, bank.c, bank.state, bank.reference,
                                         bank.line)
    n, m = bd.shape
    for i in range(m):
        positions[i] = 0.0
        for j in range(n):
            positions[i] += c[i, j] * state[j]
    slot = bank.slot[0]
    for k in range(m):
        delayed = min(max(command[k], -bank.limits[k]), bank.limits[k])
        if line.shape[0]:
            delayed, line[slot, k] = line[slot, k], delayed
        reference[k] += min(max(delayed - reference[k], -bank.max_step[k]), bank.max_step[k])
    new = np.empty(n)
    for i in range(n):
        new[i] = 0.0
        for j in range(n):
            new[i] += ad[i, j] * state[j]
        for j in range(m):
            new[i] += bd[i, j] * reference[j]
    state[:] = new
    if line.shape[0]:
        bank.slot[0] = (slot + 1) % line.shape[0]


def steady_state(a: np.ndarray, b: np.ndarray, command) -> np.ndarray:
    """The servo states at rest at ``command`` (0 = A x + B c)."""
    return np.linalg.solve(a, -b @ np.asarray(command, dtype=float))


class Servos:
    """The four servos stepped at ``dt`` [s]; the travel limits are ``limits`` [rad]."""

    def __init__(self, spec: ServoSpec, dt: float, limits):
        self.spec, self.dt = spec, float(dt)
        self.limits = np.asarray(limits, dtype=float)
        a, b, self.c, self.state_names, self.state_units = bank(spec)
        self._a, self._b = a, b
        self._ad, self._bd = (np.ascontiguousarray(x) for x in discretize(a, b, self.dt))
        self._max_step = 2.0 * self.limits / spec.travel_time * self.dt
        delay_steps = int(round(spec.delay / self.dt))
        self.state = np.zeros(a.shape[0])
        self.reference = np.zeros(b.shape[1])
        self.bank = ServoBank(True, self._ad, self._bd, self.c, self.state, self.reference,
                              np.zeros((delay_steps, b.shape[1])), np.zeros(1, dtype=np.int64),
                              self.limits, self._max_step)
        self.reset(np.zeros(b.shape[1]))

    def reset(self, position) -> None:
        """At rest at ``position`` [rad] (input order), the delay line full of it."""
        position = np.clip(np.asarray(position, dtype=float), -self.limits, self.limits)
        self.state[:] = steady_state(self._a, self._b, position)
        self.reference[:] = position
        self.bank.line[:] = position
        self.bank.slot[0] = 0

    @property
    def position(self) -> np.ndarray:
        """Achieved positions [rad] in input order."""
        return self.c @ self.state

    def step(self, command) -> np.ndarray:
        """Hold the positions of now over one step while the servos move toward
        ``command`` [rad] (clamped to the travel, delayed, slew limited); returns those
        positions."""
        positions = np.empty(len(self.reference))
        servo_step(self.bank, np.asarray(command, dtype=float), positions)
        return positions
