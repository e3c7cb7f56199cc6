"""Dryden turbulence (MIL-F-8785C, low altitude) and the discrete 1-cosine gust.

Scale lengths and intensities at height h above the ground (in feet inside the
formulas, as the standard writes them; SI outside): L_w = h, L_u = L_v =
h / (0.177 + 0.000823 h)^1.2; sigma_w = 0.1 W20, sigma_u = sigma_v =
sigma_w / (0.177 + 0.000823 h)^0.4, with h clamped to 10 ... 1000 ft (below 10 ft as
JSBSim does; above 1000 ft the 1000 ft values are held: the X-Cell flies low).

The shaping filters are those of the standard, H_u = sigma_u sqrt(2 L_u / (pi V)) /
(1 + (L_u/V) s), H_v = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v/V) s) / (1 + (L_v/V) s)^2
(H_w alike), driven by white noise of unit one-sided spectrum (intensity pi), and
discretized exactly (Gauss-Markov, zero-order hold of the noise): the variance of every
u, v, w and p sample is the specification's at any step. q_g and r_g high-pass w_g and
v_g; their low-pass stage takes w_g and v_g as a first-order hold between samples, which
keeps their deviation within 0.1 % of the specification at 10 m/s and 0.7 % at 30 m/s for
steps up to the sim's 20 ms (docs/air.md). The rotational components follow 8785C with the span
b = 2 R: p_g from the first-order H_p, q_g = -(s/V)/(1 + (4b/(pi V)) s) w_g and
r_g = (s/V)/(1 + (3b/(pi V)) s) v_g, signed as Etkin's gust rates (the aerodynamic rates
are p - p_g, q - q_g, r - r_g; q_g = -dw_g/dx, r_g = dv_g/dx in a frozen field).

At hover the frozen-field speed V goes to zero and the filters' time constants L/V to
infinity; V is floored at :data:`MIN_AIRSPEED` (a design choice, see docs/air.md).
"""
from __future__ import annotations

import math

import numpy as np

from .jit import hot

FT = 0.3048
#: W20 (mean wind at 20 ft) of each turbulence level [m/s]: 15, 30 and 45 kt (JSBSim's
#: FGWinds table: light, moderate, severe; MIL-F-8785C Fig. 11).
LEVELS = {'none': 0.0, 'light': 15 * 0.514444, 'moderate': 30 * 0.514444,
          'severe': 45 * 0.514444}
#: Largest explicit sigma_w [m/s] (twice the severe level's 2.3 m/s).
MAX_SIGMA = 5.0
#: Frozen-field speed floor [m/s] (hover, see the module's docstring).
MIN_AIRSPEED = 1.0
#: Height range [m] of the low-altitude model (10 ft to 1000 ft).
HEIGHT_RANGE = (10 * FT, 1000 * FT)
#: Normal draws per step and steps drawn at once.
_DRAWS, _BLOCK = 6, 4096


@hot
def scales(height: float, sigma_w: float) -> tuple[float, float, float, float]:
    """(L_u, L_w [m], sigma_u, sigma_w [m/s]) at a height [m] (L_v = L_u, sigma_v = sigma_u)."""
    h = min(max(height, 10 * FT), 1000 * FT) / FT
    base_04 = (0.177 + 0.000823 * h) ** 0.4          # and base^1.2 = base_04^3
    return h / (base_04 * base_04 * base_04) * FT, h * FT, sigma_w / base_04, sigma_w


@hot
def _second_order_output(x1: float, x2: float) -> float:
    """The output sqrt(3) x1 + (1 - sqrt(3)) x2 of :func:`_second_order`'s states."""
    root3 = math.sqrt(3.0)
    return root3 * x1 + (1.0 - root3) * x2


@hot
def _second_order(x1: float, x2: float, tau: float, gain2: float, dt: float,
                  n1: float, n2: float) -> tuple[float, float, float]:
    """One exact step of x1' = (-x1 + K xi)/tau, x2' = (x1 - x2)/tau (intensity-pi noise,
    ``gain2`` = pi K^2); the new states and the output sqrt(3) x1 + (1 - sqrt(3)) x2,
    whose transfer from xi is K (1 + sqrt(3) tau s)/(1 + tau s)^2."""
    h = dt / tau
    e = math.exp(-h)
    e2 = e * e
    q11 = 0.5 * (1.0 - e2)
    q12 = 0.25 - 0.25 * e2 * (2.0 * h + 1.0)
    q22 = 0.25 - 0.25 * e2 * (2.0 * h * h + 2.0 * h + 1.0)
    c = gain2 / tau
    q11, q12, q22 = c * q11, c * q12, c * q22
    l11 = math.sqrt(max(q11, 0.0))
    l21 = q12 / l11 if l11 > 0.0 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    new1 = e * x1 + l11 * n1
    new2 = e * (h * x1 + x2) + l21 * n1 + l22 * n2
    return new1, new2, _second_order_output(new1, new2)


@hot
def _lowpass(x: float, before: float, after: float, tau: float, dt: float) -> float:
    """One exact step of x' = (y - x)/tau over ``dt`` with y going linearly from ``before``
    to ``after`` (first-order hold: a zero-order hold of the new sample costs q_g and r_g
    about half a step of gain, 5 % and 6.6 % of their deviation at dt = 0.02 s); a zero
    step (the air sampled at a reset) leaves x."""
    if dt <= 0.0:
        return x
    e = math.exp(-dt / tau)
    return e * x + (1.0 - e) * before + (after - before) * (1.0 - tau / dt * (1.0 - e))


@hot
def dryden_step(state, noise, dt: float, airspeed: float, height: float, sigma_w: float,
                span: float):
    """Advance the filter ``state`` (8 floats) one step of ``dt`` [s] at frozen-field
    speed ``airspeed`` [m/s] and ``height`` [m], with 6 unit normals ``noise``; returns
    (u_g, v_g, w_g [m/s], p_g, q_g, r_g [rad/s]) in the turbulence frame."""
    speed = max(airspeed, MIN_AIRSPEED)
    l_u, l_w, sigma_u, _ = scales(height, sigma_w)
    v_before = _second_order_output(state[1], state[2])
    w_before = _second_order_output(state[3], state[4])
    # u: first order, stationary variance sigma_u^2
    a = math.exp(-dt * speed / l_u)
    state[0] = a * state[0] + sigma_u * math.sqrt(1.0 - a * a) * noise[0]
    # v, w: second order with K^2 = sigma^2 L/(pi V), so pi K^2 = sigma^2 L / V
    state[1], state[2], v_g = _second_order(state[1], state[2], l_u / speed,
                                            sigma_u * sigma_u * l_u / speed, dt,
                                            noise[1], noise[2])
    state[3], state[4], w_g = _second_order(state[3], state[4], l_w / speed,
                                            sigma_w * sigma_w * l_w / speed, dt,
                                            noise[3], noise[4])
    # p: first order, tau_p = 4b/(pi V), variance pi K_p^2 / (2 tau_p)
    tau_p = 4.0 * span / (math.pi * speed)
    gain2 = sigma_w * sigma_w * 0.8 / speed * (math.pi / (4.0 * span * l_w * l_w)) ** (1.0 / 3.0)
    sigma_p = math.sqrt(math.pi * gain2 / (2.0 * tau_p))
    a = math.exp(-dt / tau_p)
    state[5] = a * state[5] + sigma_p * math.sqrt(1.0 - a * a) * noise[5]
    # q, r: (s/V)/(1 + tau s) of w_g and v_g, = (x - lowpass(x)) / (V tau); tau_q = tau_p
    tau_q, tau_r = tau_p, 3.0 * span / (math.pi * speed)
    state[6] = _lowpass(state[6], w_before, w_g, tau_q, dt)
    state[7] = _lowpass(state[7], v_before, v_g, tau_r, dt)
    q_g = -(w_g - state[6]) / (speed * tau_q)
    r_g = (v_g - state[7]) / (speed * tau_r)
    return state[0], v_g, w_g, state[5], q_g, r_g


class Dryden:
    """Seeded Dryden turbulence: the same seed and inputs give bit-identical series."""

    def __init__(self, sigma_w: float, span: float, seed: int):
        if not (math.isfinite(sigma_w) and sigma_w >= 0.0):
            raise ValueError(f'turbulence intensity must be a number >= 0 m/s, got {sigma_w}')
        self.sigma_w, self.span = float(sigma_w), float(span)
        self._rng = np.random.default_rng(seed)
        self._noise = np.empty((0, _DRAWS))
        self._next = 0
        self.state = np.zeros(8)

    def upcoming(self, steps: int) -> np.ndarray:
        """The next ``steps`` steps' unit normals (steps x 6, a view), not yet taken: the
        stream is the same however it is cut (:meth:`skip` takes them)."""
        if len(self._noise) - self._next < steps:
            fresh = self._rng.standard_normal((max(_BLOCK, steps), _DRAWS))
            self._noise = np.concatenate([self._noise[self._next:], fresh])
            self._next = 0
        return self._noise[self._next:self._next + steps]

    def skip(self, steps: int) -> None:
        """Take ``steps`` rows of :meth:`upcoming` (a compiled loop used them)."""
        self._next += steps

    def next_noise(self) -> np.ndarray:
        """The next step's 6 unit normals (drawn in blocks of 4096 steps)."""
        noise = self.upcoming(1)[0]
        self.skip(1)
        return noise

    def draws(self, steps: int) -> np.ndarray:
        """The next ``steps`` steps' unit normals at once (steps x 6), the same stream as
        ``steps`` calls of :meth:`next_noise`: for a compiled loop that steps the filter."""
        out = self.upcoming(steps).copy()
        self.skip(steps)
        return out

    def step(self, dt: float, airspeed: float, height: float) -> tuple:
        """One sample (u_g, v_g, w_g [m/s], p_g, q_g, r_g [rad/s]) after ``dt`` [s]."""
        return dryden_step(self.state, self.next_noise(), dt, airspeed, height, self.sigma_w,
                           self.span)


def intensity(level: str, sigma: float = 0.0) -> float:
    """sigma_w [m/s] of a level of :data:`LEVELS`, or ``sigma`` when that is > 0."""
    if level not in LEVELS:
        raise ValueError(f'turbulence must be one of {", ".join(LEVELS)}, got {level!r}')
    if not (math.isfinite(sigma) and sigma >= 0.0):
        raise ValueError(f'turbulence_sigma must be a number >= 0 m/s, got {sigma}')
    return sigma if sigma > 0.0 else 0.1 * LEVELS[level]


def dryden_psd(component: str, omega, airspeed: float, height: float, sigma_w: float):
    """One-sided PSD [(m/s)^2/(rad/s)] of the u, v or w component at angular frequencies
    ``omega`` [rad/s] (MIL-F-8785C), for the tests and the docs."""
    l_u, l_w, sigma_u, _ = scales(height, sigma_w)
    omega = np.asarray(omega, dtype=float)
    if component == 'u':
        x = l_u * omega / airspeed
        return sigma_u ** 2 * 2 * l_u / (math.pi * airspeed) / (1 + x * x)
    length, sigma = (l_u, sigma_u) if component == 'v' else (l_w, sigma_w)
    x = length * omega / airspeed
    return sigma ** 2 * length / (math.pi * airspeed) * (1 + 3 * x * x) / (1 + x * x) ** 2


@hot
def cosine_gust_shape(x: float, d: float, hold: float) -> float:
    """The discrete 1-cosine gust of MIL-F-8785C as a fraction of its amplitude, after
    flying ``x`` [m] into it: (1/2)(1 - cos(pi x/d)) up to the length ``d`` [m], 1 for
    ``hold`` [m] (inf: it stays, the standard's shape), then back down the same way."""
    if x < d:
        return 0.5 * (1.0 - math.cos(math.pi * x / d))
    x -= d
    if x <= hold:
        return 1.0
    x -= hold
    return 0.5 * (1.0 + math.cos(math.pi * x / d)) if x < d else 0.0


@hot
def gusts_step(amplitude, length, hold, distance, count: int, dt: float, airspeed: float,
               wind, turbulence) -> int:
    """Advance the first ``count`` gusts (rows of ``amplitude`` NED [m/s] and ``length``
    [m] per axis, ``hold`` [m], ``distance`` flown [m]) by ``dt`` [s] at ``airspeed``
    (floored at MIN_AIRSPEED); add each gust's velocity NED to the first three entries of
    ``wind`` and of ``turbulence``, gust by gust, and drop the gusts that have passed (the
    rest keep their order). Returns the new count."""
    kept = 0
    for i in range(count):
        distance[i] += max(airspeed, MIN_AIRSPEED) * dt
        for k in range(3):
            gust = amplitude[i, k] * cosine_gust_shape(distance[i], length[i, k], hold[i])
            wind[k] += gust
            turbulence[k] += gust
        longest = max(length[i, 0], length[i, 1], length[i, 2])
        if distance[i] < 2.0 * longest + hold[i]:      # not passed: keep it
            amplitude[kept], length[kept] = amplitude[i], length[i]
            hold[kept], distance[kept] = hold[i], distance[i]
            kept += 1
    return kept
