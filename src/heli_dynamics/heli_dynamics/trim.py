"""Trim: the equilibrium of the X-Cell 60 model at a flight condition.

Unknowns and the equations they balance (the residuals reported are all of them):

* delta_coll, delta_ped, delta_lat, delta_long, phi, theta, a1s, b1s balance u_dot,
  v_dot, w_dot, p_dot, q_dot, r_dot, a1s_dot, b1s_dot, for every kind of condition:
  the velocity through the air is fixed in earth axes at a fixed heading (airspeed,
  ground velocity, hover) or in body axes (body velocity), so the attitude alone turns
  the body around it. That holds at any flight-path angle (vertical climb and descent)
  and any sideslip (sideways and rearward flight). Body rates are the turn rate resolved
  in body axes, so phi_dot = theta_dot = 0 and psi_dot = turn rate;
* with the governor, the integrator omega_i against Omega_dot (Omega = Omega_nom).

The state's velocities are over the ground: the velocity through the air plus the
condition's wind. At an ``altitude`` above the ground the trim feels the ground effect
and the density there; at altitude 0 it is out of ground effect at the field elevation.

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
from .condition import AIRSPEED, BODY_VELOCITY, GROUND_VELOCITY, HOVER, FlightCondition
from .model import XCellModel, still_air
from .physics.atmosphere import isa
from .physics.rigid_body import dcm_from_euler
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
#: Horizontal air speed [m/s] below which the heading is north instead of along the flight.
HEADING_SPEED = 1e-6
#: Largest roll or pitch [rad] of a trim (80 deg): a root beyond it is not the physical
#: branch (in steep descent the solver can find one upside down, with negative thrust).
MAX_ATTITUDE = 1.4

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

    ``state`` is the Euler-layout state (north and east zero, down at minus the
    condition's altitude), ``inputs`` the four stick inputs [rad], ``air`` the model's
    air vector it holds in (:data:`~.model.AIR_FIELDS`); ``residuals`` maps each equation
    to its residual; ``quantities`` the rotor quantities the paper tabulates in eqs.
    (22)-(30) (SI units, rad).
    """

    success: bool
    message: str
    condition: FlightCondition
    state: np.ndarray
    inputs: np.ndarray
    residuals: dict = field(default_factory=dict)
    quantities: dict = field(default_factory=dict)
    evaluations: int = 0
    air: np.ndarray = field(default_factory=still_air)
    #: The main rotor is inside Johnson's vortex ring boundary at the trim (whether that
    #: descent is unstable is the linear model's to say: its Z_w or heave eigenvalue).
    vortex_ring: bool = False

    def __iter__(self):
        yield self.state
        yield self.inputs

    @property
    def max_residual(self) -> float:
        """Largest absolute residual, inf when none was computed."""
        return max((abs(v) for v in self.residuals.values()), default=math.inf)


class _Problem:
    """Maps the trim unknowns to a state and inputs, and to the residual vector.

    The condition fixes the velocity through the air, either in earth axes (``airspeed``,
    ``ground_velocity``, ``hover``: the heading is fixed, the attitude turns the body
    around that velocity) or in body axes (``body_velocity``); ``scale`` multiplies that
    velocity and the turn rate (the continuation from hover).
    """

    def __init__(self, model: XCellModel, cond: FlightCondition, budget: _Budget | None = None,
                 scale: float = 1.0):
        self.model = model
        self.cond = cond
        self.budget = budget or _Budget(math.inf)
        self.n = 8 + int(model.governor)
        self.evaluations = 0
        self.turn = cond.turn_rate * scale if cond.kind == AIRSPEED else 0.0
        p = model.params
        self.air = still_air(0.0 if cond.altitude > 0.0 else math.inf,
                             isa(p.field_elevation + cond.altitude, p.temperature_offset)[2])
        self.air[0:3] = cond.wind
        self.z_d = -cond.altitude
        self.body_air = None
        if cond.kind == BODY_VELOCITY:
            self.body_air = np.array([cond.u, cond.v, cond.w]) * scale
            self.psi = 0.0
            return
        if cond.kind == AIRSPEED:
            gamma, track = cond.flight_path_angle, cond.sideslip
            v_air = cond.airspeed * np.array([math.cos(gamma) * math.cos(track),
                                              math.cos(gamma) * math.sin(track),
                                              -math.sin(gamma)])
            self.psi = 0.0
        else:
            ground = (np.zeros(3) if cond.kind == HOVER
                      else np.array([cond.v_n, cond.v_e, cond.v_d]))
            v_air = ground - np.array(cond.wind)
            horizontal = math.hypot(v_air[0], v_air[1])
            slip = cond.sideslip if cond.kind == GROUND_VELOCITY else 0.0
            self.psi = (math.atan2(v_air[1], v_air[0]) - slip if horizontal > HEADING_SPEED
                        else 0.0)
        self.v_air = v_air * scale

    def unpack(self, z):
        """State (Euler layout) and inputs for unknowns z."""
        model = self.model
        x = np.zeros(model.n_states)
        inputs = np.array(z[:4], dtype=float)
        phi, theta, a1s, b1s = z[4:8]
        dcm = np.array(dcm_from_euler(phi, theta, self.psi))
        wind_body = dcm.T @ self.air[0:3]
        air_body = self.body_air if self.body_air is not None else dcm.T @ self.v_air
        turn = self.turn
        x[labels.VELOCITY] = air_body + wind_body
        x[labels.RATES] = (-turn * math.sin(theta), turn * math.sin(phi) * math.cos(theta),
                           turn * math.cos(phi) * math.cos(theta))
        x[labels.PHI], x[labels.THETA], x[labels.PSI] = phi, theta, self.psi
        x[labels.A1S], x[labels.B1S] = a1s, b1s
        x[labels.Z_D] = self.z_d
        if model.governor:
            x[labels.OMEGA] = model.params.Omega_nom
            x[labels.OMEGA_I] = z[-1]
        return x, inputs

    def all_residuals(self, x, inputs) -> dict:
        """Every equation's residual at (x, inputs)."""
        xdot = self.model.derivatives(x, inputs, self.air)
        values = list(xdot[:11])
        values[labels.PSI] -= self.turn
        res = dict(zip(RESIDUAL_NAMES, values))
        if self.model.governor:
            res['Omega_dot'] = xdot[labels.OMEGA]
        return res

    def __call__(self, z):
        self.evaluations += 1
        x, inputs = self.unpack(z)
        xdot = self.model.derivatives(x, inputs, self.air)
        self.budget.check()
        out = [xdot[i] for i in (0, 1, 2, 3, 4, 5, labels.A1S, labels.B1S)]
        if self.model.governor:
            out.append(xdot[labels.OMEGA])
        return np.array(out)

    def first_guess(self):
        """Unknowns near hover, with the pitch from the drag of the forward air speed."""
        p = self.model.params
        if self.body_air is not None:
            speed_u = self.body_air[0]
        else:
            speed_u = math.cos(self.psi) * self.v_air[0] + math.sin(self.psi) * self.v_air[1]
        drag = 0.5 * p.rho * p.S_x * speed_u * abs(speed_u)
        z = [0.6 * p.coll_max, 0.6 * p.ped_max - p.pedal_offset + 0.1, 0.0, 0.0,
             0.05, -math.atan2(drag, p.weight), 0.0, 0.0]
        if self.model.governor:
            z.append(0.2 / p.K_i)
        return np.array(z)

    def with_scale(self, scale: float) -> '_Problem':
        """The same problem with the air velocity and turn rate scaled (continuation)."""
        return _Problem(self.model, self.cond, self.budget, scale)


def _solve(problem: _Problem, z0):
    """One hybrid-Powell solve from z0; returns the unknowns (or None on a math failure)."""
    try:
        sol = root(problem, z0, method='hybr',
                   options={'xtol': 1e-14, 'maxfev': MAX_EVALUATIONS})
    except (InflowError, ValueError, OverflowError, ZeroDivisionError):
        return None
    if not np.all(np.isfinite(sol.x)):
        return None
    z = sol.x.copy()
    z[4:6] = np.remainder(z[4:6] + math.pi, 2.0 * math.pi) - math.pi   # phi, theta mod 2 pi
    return z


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
    condition = problem.cond
    z = None if guess is None else np.asarray(guess, dtype=float)
    if z is None or z.shape != (problem.n,):
        z = problem.first_guess()
    sol = _solve(problem, z)
    if not _converged(problem, sol) and condition.kind != HOVER and condition.speed > CONTINUATION_STEP:
        steps = int(math.ceil(condition.speed / CONTINUATION_STEP))
        z = problem.first_guess()
        for k in range(1, steps + 1):
            sub = problem.with_scale(k / steps)
            step = _solve(sub, z)
            problem.evaluations += sub.evaluations
            if step is None:
                break
            z = step
        sol = _solve(problem, z)
    return _result(problem, sol)


def _converged(problem: _Problem, z) -> bool:
    """A root within the attitude limit: one beyond it sends the search to the
    continuation from hover, which follows the physical branch."""
    if z is None or max(abs(z[4]), abs(z[5])) > MAX_ATTITUDE:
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
    loads = model.loads_at(x, inputs, problem.air)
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
    if abs(x[labels.PHI]) > MAX_ATTITUDE or abs(x[labels.THETA]) > MAX_ATTITUDE:
        reasons.append('attitude beyond +-80 deg')
    if reasons:
        message = f'no trim at {cond.describe()}: ' + '; '.join(reasons)
        return TrimResult(False, message, cond, x, inputs, residuals, quantities, problem.evaluations,
                          problem.air)
    message = (f'trimmed at {cond.describe()}: T_MR {quantities["T_MR"]:.3f} N, '
               f'largest residual {abs(residuals[worst]):.1e}')
    if loads.main_rotor.vortex_ring:
        message += '; the main rotor is in the vortex ring state (Johnson\'s boundary)'
    return TrimResult(True, message, cond, x, inputs, residuals, quantities, problem.evaluations,
                      problem.air, bool(loads.main_rotor.vortex_ring))


def _quantities(loads) -> dict:
    """The paper's tabulated rotor quantities from a model evaluation."""
    mr, tr = loads.main_rotor, loads.tail_rotor
    return {'T_MR': mr.thrust, 'C_T_MR': mr.c_t, 'Q_MR': mr.torque, 'C_Q_MR': mr.c_q,
            'w_i_MR': mr.induced_velocity, 'theta0_MR': mr.theta0,
            'T_TR': tr.thrust, 'C_T_TR': tr.c_t, 'Q_TR': tr.torque, 'C_Q_TR': tr.c_q,
            'v_i_TR': tr.induced_velocity, 'theta0_TR': tr.theta0}
