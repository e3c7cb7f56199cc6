"""Modal analysis of a linear model: eigenvalues, damping, time scales, mode shapes and names.

Mode shapes are the eigenvectors after the paper's normalization (eqs. 64-65):
velocities divided by the tip speed Omega R, angular rates by Omega, angles and
flapping left in radians. Departure from the paper: eq. (65) prints p_hat = p / R,
which has units of 1/(m s) and is not what eq. (64) does for q; here p_hat = p / Omega
like q_hat and r_hat. The rotor speed Omega (governor) is divided by Omega_nom and
its integrator omega_i is left in radians.

Names and ``dominant_states`` come from participation factors |l_i r_i| (left and right
eigenvectors), by the rules of :func:`name_mode`. Departure from the paper, which reads
dominance off the normalized shape: in the coupled 11-state model the heading
psi = r / lambda dominates the normalized shape of every slow mode (the heave mode of the
hover trim has psi = 1 against w_hat = 0.07), while participation factors do not depend
on the state scaling and single out w. Until issue 25 the names came from participation
but ``dominant_states`` from the shape, so the heave, yaw and lateral phugoid modes showed
psi first. The normalized shapes are still reported and plotted, as the paper's Tables
12, 13 and 16 do.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

#: A state counts as dominant when its participation is at least this fraction of the largest.
DOMINANT_FRACTION = 0.3
#: Participation of the flapping states that makes a rotor-fuselage mode; also the share
#: of r that makes an oscillatory sway mode a dutch roll.
FLAPPING_SHARE = 0.25
#: Name of a mode by the state that participates most (after the rotor-fuselage test).
#: Mode names of the servo states of each input (the ``with_servos`` form), and the share of
#: one channel's servo states that makes a servo mode.
SERVO_MODES = {'delta_coll': 'collective servo', 'delta_ped': 'tail servo',
               'delta_lat': 'lateral cyclic servo', 'delta_long': 'longitudinal cyclic servo'}
SERVO_SHARE = 0.5
_BY_STATE = {'psi': 'heading', 'Omega': 'rotor speed', 'omega_i': 'rotor speed', 'w': 'heave',
             'u': 'phugoid', 'theta': 'phugoid', 'q': 'pitch subsidence', 'p': 'roll subsidence'}


@dataclass(frozen=True)
class Mode:
    """One real eigenvalue or complex pair of a linear model, SI units, times in s."""

    name: str
    eigenvalue: complex
    damping_ratio: float         # -real / |lambda|, negative when unstable (MATLAB damp)
    natural_frequency: float     # |lambda| [rad/s]
    time_constant: float         # -1 / real [s] for real modes, nan otherwise
    period: float                # 2 pi / imag [s] for oscillatory modes, nan otherwise
    time_to_half: float          # ln 2 / -real [s] when stable, nan otherwise
    time_to_double: float        # ln 2 / real [s] when unstable, nan otherwise
    dominant_states: tuple       # names, largest first
    state_names: tuple
    shape: np.ndarray            # normalized eigenvector, largest entry 1 with phase 0
    participation: np.ndarray    # participation factor per state, summing to 1

    @property
    def oscillatory(self) -> bool:
        """True for a complex pair."""
        return self.eigenvalue.imag != 0.0

    @property
    def shape_magnitude(self) -> np.ndarray:
        """|shape| per state (largest 1)."""
        return np.abs(self.shape)

    @property
    def shape_phase(self) -> np.ndarray:
        """Phase of each shape entry relative to the largest [rad]."""
        return np.angle(self.shape)


def normalization(state_names, omega: float, radius: float) -> np.ndarray:
    """Divisor of each state for the eqs. (64)-(65) normalization (see module doc)."""
    scale = {'u': omega * radius, 'v': omega * radius, 'w': omega * radius,
             'p': omega, 'q': omega, 'r': omega, 'Omega': omega}
    return np.array([scale.get(name, 1.0) for name in state_names])


def name_mode(eigenvalue: complex, participation: dict) -> str:
    """Name a mode from its eigenvalue and the participation factor of each state.

    Rules, in order: the servo states of one input together >= 0.5 -> that servo (e.g.
    ``collective servo``); a1s and b1s together >= 0.25 -> pitch or roll rotor-fuselage (the
    larger flapping angle decides); otherwise by the state of largest participation:
    psi heading, Omega/omega_i rotor speed, w heave, u or theta phugoid, q pitch
    subsidence, p roll subsidence, r dutch roll (oscillatory) or yaw, phi lateral phugoid
    (oscillatory) or spiral, v dutch roll (oscillatory with r >= 0.25), lateral phugoid
    (oscillatory) or sway subsidence.
    """
    share = participation.get
    servos: dict = {}
    for name, value in participation.items():
        channel, servo, _ = name.partition('_servo')
        if servo:
            servos[channel] = servos.get(channel, 0.0) + value
    if servos:
        channel = max(servos, key=lambda name: servos[name])
        if servos[channel] >= SERVO_SHARE:
            return SERVO_MODES.get(channel, f'{channel} servo')
    a1s, b1s = share('a1s', 0.0), share('b1s', 0.0)
    if a1s + b1s >= FLAPPING_SHARE:
        return 'pitch rotor-fuselage' if a1s >= b1s else 'roll rotor-fuselage'
    lead = max(participation, key=lambda name: participation[name])
    oscillatory = eigenvalue.imag != 0.0
    if lead == 'r':
        return 'dutch roll' if oscillatory else 'yaw'
    if lead == 'phi':
        return 'lateral phugoid' if oscillatory else 'spiral'
    if lead == 'v':
        if oscillatory:
            return 'dutch roll' if share('r', 0.0) >= FLAPPING_SHARE else 'lateral phugoid'
        return 'sway subsidence'
    return _BY_STATE.get(lead, f'{lead} mode')


def participation_factors(left, right) -> np.ndarray:
    """|l_i r_i| per state for one mode, summing to 1 (independent of the state scaling)."""
    factors = np.abs(np.conj(left) * right)
    return factors / (factors.sum() or 1.0)


def make_mode(eigenvalue: complex, right, left, state_names, omega: float,
              radius: float) -> Mode:
    """A :class:`Mode` from one eigenvalue with its right and left eigenvectors."""
    shape = np.asarray(right, dtype=complex) / normalization(state_names, omega, radius)
    k = int(np.argmax(np.abs(shape)))
    shape = shape / shape[k]
    factors = participation_factors(left, right)
    lam = complex(eigenvalue)
    wn = abs(lam)
    real = lam.real
    order = np.argsort(-factors, kind='stable')
    nan = math.nan
    return Mode(name=name_mode(lam, dict(zip(state_names, factors))), eigenvalue=lam,
                damping_ratio=-real / wn if wn > 0 else -1.0, natural_frequency=wn,
                time_constant=-1.0 / real if lam.imag == 0.0 and real != 0.0 else nan,
                period=2.0 * math.pi / abs(lam.imag) if lam.imag != 0.0 else nan,
                time_to_half=math.log(2.0) / -real if real < 0.0 else nan,
                time_to_double=math.log(2.0) / real if real > 0.0 else nan,
                dominant_states=tuple(state_names[i] for i in order
                                      if factors[i] >= DOMINANT_FRACTION * factors[order[0]]),
                state_names=tuple(state_names), shape=shape, participation=factors)


def modal_analysis(a, state_names, omega: float, radius: float) -> list[Mode]:
    """Modes of the state matrix ``a`` (one per real eigenvalue or complex pair), sorted by
    natural frequency; ``omega`` [rad/s] and ``radius`` [m] set the eqs. (64)-(65) normalization."""
    values, left, right = scipy.linalg.eig(np.asarray(a, dtype=float), left=True, right=True)
    modes = []
    for k, lam in enumerate(values):
        if lam.imag < 0:
            continue
        if abs(lam.imag) < 1e-12 * max(1.0, abs(lam)):
            lam = complex(lam.real, 0.0)
        modes.append(make_mode(lam, right[:, k], left[:, k], state_names, omega, radius))
    return sorted(modes, key=lambda m: (m.natural_frequency, m.eigenvalue.imag))


def modes_of(lin, params) -> list[Mode]:
    """Modes of a :class:`~heli_linearizer.linearize.LinearModel` with the rotor speed and
    radius of ``params``."""
    return modal_analysis(lin.a, lin.state_names, params.Omega_nom, params.R_mr)


def mode_record(mode: Mode) -> dict:
    """JSON-ready dict of a mode (nan becomes None)."""
    def num(value):
        return None if value is None or not math.isfinite(value) else float(value)
    return {'name': mode.name,
            'eigenvalue': [float(mode.eigenvalue.real), float(mode.eigenvalue.imag)],
            'damping': float(mode.damping_ratio),
            'natural_frequency': float(mode.natural_frequency),
            'time_constant': num(mode.time_constant), 'period': num(mode.period),
            'time_to_half': num(mode.time_to_half), 'time_to_double': num(mode.time_to_double),
            'dominant_states': list(mode.dominant_states),
            'participation': dict(zip(mode.state_names, map(float, mode.participation))),
            'shape': {n: [float(abs(s)), float(np.angle(s))]
                      for n, s in zip(mode.state_names, mode.shape)}}
