"""Trim: the equilibrium of the X-Cell 60 model at a flight condition.

Unknowns and the equations they balance (the residuals reported are all of them):

* hover and body velocities: delta_coll, delta_ped, delta_lat, delta_long, phi,
  theta, a1s, b1s balance u_dot, v_dot, w_dot, p_dot, q_dot, r_dot, a1s_dot, b1s_dot;
* airspeed: the same plus the angle of attack alpha (u = V cos a cos b,
  v = V sin b, w = V sin a cos b) against the flight-path angle; body rates are
  the turn rate resolved in body axes, so phi_dot = theta_dot = 0 and psi_dot = turn rate;
* with the governor, the integrator omega_i against Omega_dot (Omega = Omega_nom).

Trim never raises for an unreachable condition: it returns a failed
:class:`TrimResult` that names the reason, within a bounded number of model calls and
a wall-time budget. A condition outside the envelope of :mod:`.condition` is refused
before any model call.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import root

from . import labels
from .condition import AIRSPEED, HOVER, FlightCondition
from .model import XCellModel
from .physics.rotor import InflowError

#: Largest equation residual (state-derivative units) accepted as a trim.
RESIDUAL_TOL = 1e-9
#: Cap on model evaluations of one solver attempt.
MAX_EVALUATIONS = 600
#: Speed steps of the continuation from hover, used when a direct solve fails [m/s].
CONTINUATION_STEP = 4.0
#: Wall time [s] one trim may take after its first model evaluation (which may compile
#: the model: 3.5 s after a build); a hover trim takes about 0.3 ms, a 20 m/s one 10 ms.
TIME_BUDGET = 2.0

RESIDUAL_NAMES = ('u_dot', 'v_dot', 'w_dot', 'p_dot', 'q_dot', 'r_dot', 'phi_dot', 'theta_dot',
                  'psi_dot', 'a1s_dot', 'b1s_dot')


class _OutOfTime(Exception):
    """The trim's time budget ran out."""


class _Budget:
    """A wall-time budget [s] that starts at the first model evaluation's end."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.deadline = math.inf

    def check(self) -> None:
        """Start the clock the first time; _OutOfTime once the budget is spent."""
        now = time.monotonic()
        if self.deadline == math.inf:
            self.deadline = now + self.seconds
        elif now > self.deadline:
            raise _OutOfTime


@dataclass
class TrimResult:
    """Outcome of a trim. Unpacks as ``x, u = result`` (python-control style).

    ``state`` is the Euler-layout state (position zero), ``inputs`` the four stick
    inputs [rad]; ``residuals`` maps each equation to its residual; ``quantities``
    the rotor quantities the paper tabulates in eqs. (22)-(30) (SI units, rad).
    """

    success: bool
    message: str
    condition: FlightCondition
    state: np.ndarray
    inputs: np.ndarray
    residuals: dict = field(default_factory=dict)
    quantities: dict = field(default_factory=dict)
    evaluations: int = 0

    def __iter__(self):
        yield self.state
        yield self.inputs

    @property
    def max_residual(self) -> float:
        """Largest absolute residual, inf when none was computed."""
        return max((abs(v) for v in self.residuals.values()), default=math.inf)


class _Problem:
    """Maps the trim unknowns to a state and inputs, and to the residual vector."""

    def __init__(self, model: XCellModel, cond: FlightCondition, budget: _Budget | None = None):
        self.model = model
        self.cond = cond
        self.budget = budget or _Budget(math.inf)
        self.with_alpha = cond.kind == AIRSPEED and cond.airspeed > 0.0
        self.n = 8 + int(self.with_alpha) + int(model.governor)
        self.evaluations = 0

    def unpack(self, z):
        """State (Euler layout) and inputs for unknowns z."""
        model, cond = self.model, self.cond
        x = np.zeros(model.n_states)
        inputs = np.array(z[:4], dtype=float)
        phi, theta, a1s, b1s = z[4:8]
        if cond.kind == AIRSPEED:
            alpha = z[8] if self.with_alpha else 0.0
            speed, beta = cond.airspeed, cond.sideslip
            uvw = (speed * math.cos(alpha) * math.cos(beta), speed * math.sin(beta),
                   speed * math.sin(alpha) * math.cos(beta))
            turn = cond.turn_rate
            pqr = (-turn * math.sin(theta), turn * math.sin(phi) * math.cos(theta),
                   turn * math.cos(phi) * math.cos(theta))
        elif cond.kind == HOVER:
            uvw, pqr = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        else:
            uvw, pqr = (cond.u, cond.v, cond.w), (0.0, 0.0, 0.0)
        x[0:3], x[3:6] = uvw, pqr
        x[labels.PHI], x[labels.THETA] = phi, theta
        x[labels.A1S], x[labels.B1S] = a1s, b1s
        if model.governor:
            x[labels.OMEGA] = model.params.Omega_nom
            x[labels.OMEGA_I] = z[-1]
        return x, inputs

    def flight_path_residual(self, xdot) -> float:
        """Climb rate over airspeed minus sin(gamma), from the state derivative."""
        return -xdot[labels.Z_D] / self.cond.airspeed - math.sin(self.cond.flight_path_angle)

    def all_residuals(self, x, inputs) -> dict:
        """Every equation's residual at (x, inputs)."""
        xdot = self.model.derivatives(x, inputs)
        values = list(xdot[:11])
        values[labels.PSI] -= self.cond.turn_rate if self.cond.kind == AIRSPEED else 0.0
        res = dict(zip(RESIDUAL_NAMES, values))
        if self.model.governor:
            res['Omega_dot'] = xdot[labels.OMEGA]
        if self.with_alpha:
            res['flight_path'] = self.flight_path_residual(xdot)
        return res

    def __call__(self, z):
        self.evaluations += 1
        x, inputs = self.unpack(z)
        xdot = self.model.derivatives(x, inputs)
        self.budget.check()
        out = [xdot[i] for i in (0, 1, 2, 3, 4, 5, labels.A1S, labels.B1S)]
        if self.with_alpha:
            out.append(self.flight_path_residual(xdot))
        if self.model.governor:
            out.append(xdot[labels.OMEGA])
        return np.array(out)

    def first_guess(self):
        """Unknowns near hover, with pitch and alpha from the speed and climb."""
        p, cond = self.model.params, self.cond
        if cond.kind == AIRSPEED:
            speed_u = cond.airspeed * math.cos(cond.flight_path_angle)
        else:
            speed_u = cond.u
        drag = 0.5 * p.rho * p.S_x * speed_u * abs(speed_u)
        z = [0.6 * p.coll_max, 0.6 * p.ped_max - p.pedal_offset + 0.1, 0.0, 0.0,
             0.05, -math.atan2(drag, p.weight), 0.0, 0.0]
        if self.with_alpha:
            z.append(-cond.flight_path_angle + z[5])
        if self.model.governor:
            z.append(0.2 / p.K_i)
        return np.array(z)


def _solve(problem: _Problem, z0):
    """One hybrid-Powell solve from z0; returns the unknowns (or None on a math failure)."""
    try:
        sol = root(problem, z0, method='hybr',
                   options={'xtol': 1e-14, 'maxfev': MAX_EVALUATIONS})
    except (InflowError, ValueError, OverflowError, ZeroDivisionError):
        return None
    if not np.all(np.isfinite(sol.x)):
        return None
    return sol.x


def _scaled(cond: FlightCondition, fraction: float) -> FlightCondition:
    """The condition with its speed scaled (for continuation), angles kept."""
    if cond.kind == AIRSPEED:
        return FlightCondition.steady(cond.airspeed * fraction, cond.flight_path_angle,
                                      cond.sideslip, cond.turn_rate * fraction)
    return FlightCondition.body_velocity(cond.u * fraction, cond.v * fraction, cond.w * fraction)


def find_trim(model: XCellModel, condition: FlightCondition, guess=None,
              budget: float = TIME_BUDGET) -> TrimResult:
    """Trim ``model`` at ``condition``; ``guess`` optionally seeds the unknowns; ``budget``
    is the wall time [s] it may take.

    Never raises for an unreachable or malformed condition: returns a failed
    :class:`TrimResult` whose message names the reason.
    """
    empty = TrimResult(False, '', condition, np.full(model.n_states, np.nan), np.full(4, np.nan))
    try:
        condition.validate()
    except ValueError as err:
        empty.message = f'malformed flight condition: {err}'
        return empty
    outside = condition.outside_envelope()
    if outside:
        empty.message = f'no trim at {condition.describe()}: {outside}'
        return empty
    problem = _Problem(model, condition, _Budget(budget))
    try:
        return _search(problem, guess)
    except _OutOfTime:
        empty.message = (f'no trim at {condition.describe()}: the time budget of {budget:g} s '
                         f'ran out after {problem.evaluations} model evaluations')
        empty.evaluations = problem.evaluations
        return empty


def _search(problem: _Problem, guess) -> TrimResult:
    """The direct solve, then the continuation in speed when that fails."""
    model, condition = problem.model, problem.cond
    z = None if guess is None else np.asarray(guess, dtype=float)
    if z is None or z.shape != (problem.n,):
        z = problem.first_guess()
    sol = _solve(problem, z)
    if not _converged(problem, sol) and condition.kind != HOVER and condition.speed > CONTINUATION_STEP:
        steps = int(math.ceil(condition.speed / CONTINUATION_STEP))
        z = problem.first_guess()
        for k in range(1, steps + 1):
            sub = _Problem(model, _scaled(condition, k / steps), problem.budget)
            if sub.n != problem.n:
                continue
            step = _solve(sub, z)
            problem.evaluations += sub.evaluations
            if step is None:
                break
            z = step
        sol = _solve(problem, z)
    return _result(problem, sol)


def _converged(problem: _Problem, z) -> bool:
    if z is None:
        return False
    return bool(np.max(np.abs(problem(z))) < RESIDUAL_TOL)


def _result(problem: _Problem, z) -> TrimResult:
    """Build the result, with the reason when the point is no usable trim."""
    model, cond = problem.model, problem.cond
    if z is None:
        return TrimResult(False, f'no trim at {cond.describe()}: the model could not be evaluated '
                          '(non-finite rotor inflow)', cond, np.full(model.n_states, np.nan),
                          np.full(4, np.nan), evaluations=problem.evaluations)
    x, inputs = problem.unpack(z)
    residuals = problem.all_residuals(x, inputs)
    loads = model.loads_at(x, inputs)
    quantities = _quantities(loads)
    worst = max(residuals, key=lambda k: abs(residuals[k]))
    reasons = []
    _, clipped = model.clip_inputs(inputs)
    for name in clipped:
        i = model.input_names.index(name)
        limit = model.input_limits[i]
        reasons.append(f'{name} = {inputs[i]:.4f} rad is beyond its limit of +-{limit:.4f} rad')
    if loads.main_rotor.limited:
        reasons.append('main rotor at its thrust limit C_T_max')
    if loads.tail_rotor.limited:
        reasons.append('tail rotor at its thrust limit C_T_max')
    if abs(residuals[worst]) >= RESIDUAL_TOL:
        reasons.append(f'no equilibrium found (largest residual {worst} = {residuals[worst]:.3g})')
    if abs(x[labels.PHI]) > 1.4 or abs(x[labels.THETA]) > 1.4:
        reasons.append('attitude beyond +-80 deg')
    if reasons:
        message = f'no trim at {cond.describe()}: ' + '; '.join(reasons)
        return TrimResult(False, message, cond, x, inputs, residuals, quantities, problem.evaluations)
    message = (f'trimmed at {cond.describe()}: T_MR {quantities["T_MR"]:.3f} N, '
               f'largest residual {abs(residuals[worst]):.1e}')
    return TrimResult(True, message, cond, x, inputs, residuals, quantities, problem.evaluations)


def _quantities(loads) -> dict:
    """The paper's tabulated rotor quantities from a model evaluation."""
    mr, tr = loads.main_rotor, loads.tail_rotor
    return {'T_MR': mr.thrust, 'C_T_MR': mr.c_t, 'Q_MR': mr.torque, 'C_Q_MR': mr.c_q,
            'w_i_MR': mr.induced_velocity, 'theta0_MR': mr.theta0,
            'T_TR': tr.thrust, 'C_T_TR': tr.c_t, 'Q_TR': tr.torque, 'C_Q_TR': tr.c_q,
            'v_i_TR': tr.induced_velocity, 'theta0_TR': tr.theta0}
