"""N X-Cells flown together: each its own state, servos, air (turbulence from its own
seed) and inflow warm starts, all advanced by the sim's compiled vehicle step
(:func:`heli_dynamics.vehicle.fly_steps`) in one compiled call over the fleet.

A vehicle flies until an episode ends; a step that meets the ground or passes the sim's
divergence limits (or is not finite) is not taken, and the vehicle is marked crashed
there. Axes NED/FRD, SI, the quaternion layout of :mod:`heli_dynamics.labels`.
"""
from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numba.typed import List

from heli_dynamics import labels
from heli_dynamics.actuators import NO_SERVOS, Servos, ServoSpec
from heli_dynamics.air import Air, SteadyWind
from heli_dynamics.condition import FlightCondition
from heli_dynamics.jit import ENABLED, entry, hot
from heli_dynamics.model import XCellModel
from heli_dynamics.params import HeliParams, load_params
from heli_dynamics.simulator import Simulator
from heli_dynamics.trim import TrimResult
from heli_dynamics.turbulence import intensity
from heli_dynamics.vehicle import RAN, fly_steps

from .config import EnvConfig
from .randomize import Randomization, load_spec

#: Actions of turbulence drawn at once per vehicle.
NOISE_ACTIONS = 64


@hot
def fly_fleet(params, states, commands, inputs, inflows, servos, airs, noise, dt: float,
              steps: int, done, events) -> None:
    """Each vehicle ``i`` (parameters ``params[i]``) flies ``steps`` steps of ``dt`` [s]
    holding ``commands[i]`` (:func:`~heli_dynamics.vehicle.fly_steps`) in the turbulence
    of ``noise[i]`` (unit normals, a row per step or one row for all); ``done[i]`` takes
    the steps it took and ``events[i]`` how its run ended."""
    for i in range(len(states)):
        done[i] = 0
        events[i] = fly_steps(params[i], states[i], commands[i], inputs[i], inflows[i],
                              servos[i], airs[i], noise[i], dt, steps, done[i:i + 1])[0]


def _typed(items):
    """A numba typed list of ``items`` (the Python list itself without numba)."""
    return List(items) if ENABLED else list(items)


class HoverTrim(NamedTuple):
    """The vehicle of an EnvConfig and its hover trim."""

    model: XCellModel        # the X-Cell, the gavrilets set
    wind: SteadyWind
    trim: TrimResult         # Euler layout
    state: np.ndarray        # the trim's quaternion-layout state at the altitude
    inputs: np.ndarray       # the trim's sticks [rad]


def hover_trim(config: EnvConfig, nominal: HeliParams | None = None) -> HoverTrim:
    """The hover trim of the nominal vehicle (``nominal``, else the ``randomize`` spec's
    set, else the X-Cell's gavrilets set) at ``config.altitude`` in its wind (nose into
    it), as the sim trims; ValueError where there is none."""
    if nominal is None:
        nominal = (load_spec(config.randomize).params if config.randomize
                   else load_params('gavrilets'))
    assert nominal is not None
    model = XCellModel(nominal)
    wind = SteadyWind(config.wind_speed, math.radians(config.wind_from_deg))
    sim = Simulator(model, 1.0 / config.physics_rate, Air(model.params, wind))
    trim = sim.reset(FlightCondition.hover(), config.altitude)
    if not trim.success:
        raise ValueError(f'no hover trim at {config.altitude:g} m in this wind: {trim.message}')
    return HoverTrim(model, wind, trim, sim.state.copy(), sim.trim_inputs.copy())


class Fleet:
    """``n`` vehicles of the X-Cell (the gavrilets set) in the air of ``config``, trimmed
    in hover at ``config.altitude`` (nose into the wind), each restarted by :meth:`start`;
    with ``config.randomize``, each episode's vehicle drawn from the spec
    (:mod:`.randomize`)."""

    def __init__(self, config: EnvConfig, n: int):
        self.config, self.n = config, n
        self.dt = 1.0 / config.physics_rate
        wind = SteadyWind(config.wind_speed, math.radians(config.wind_from_deg))
        self.randomization = (Randomization(config.randomize, config.altitude, self.dt,
                                            wind, config.servos)
                              if config.randomize else None)
        self.model, self.wind, _, self.trim_state, self.trim_inputs = hover_trim(
            config, self.randomization.nominal if self.randomization else None)
        self.limits = np.array(self.model.input_limits)
        self.sigma_w = intensity(config.turbulence)
        #: Whether any vehicle can fly in turbulence (the noise block is drawn).
        self.turbulent = self.sigma_w > 0.0 or (self.randomization is not None and any(
            d.name == 'turbulence_sigma' for d in self.randomization.spec.uncertain))
        self.airs = [Air(self.model.params, self.wind) for _ in range(n)]
        self.servos = [Servos(ServoSpec(), self.dt, self.limits) if config.servos else None
                       for _ in range(n)]
        self.states = np.tile(self.trim_state, (n, 1))
        self.commands = np.tile(self.trim_inputs, (n, 1))
        self.inputs = self.commands.copy()
        self.inflows = np.full((n, 2), np.nan)
        self.crashed = np.zeros(n, dtype=bool)
        self._done = np.zeros(n, dtype=np.int64)
        self._events = np.zeros(n, dtype=np.int64)
        self._rows = [_typed(list(a)) for a in (self.states, self.commands, self.inputs,
                                                 self.inflows)]
        self.models = [self.model] * n      # each vehicle's (with randomize, its draw's)
        self._params = _typed([self.model.hot_params] * n)
        self._servo_banks = _typed([NO_SERVOS if s is None else s.bank for s in self.servos])
        self._air_banks = _typed([air.bank for air in self.airs])
        # the turbulence's unit normals: a block of NOISE_ACTIONS actions per vehicle, each
        # vehicle's rows taken in order from its Dryden stream (the same normals however
        # it is cut), the fleet's cursor common
        rows = NOISE_ACTIONS * config.control_every if self.turbulent else 1
        self._noise = np.zeros((n, rows, 6))
        self._cursor = 0
        self._fly: Any = None      # fly_fleet's compiled code for these argument types

    def start(self, i: int, rng: np.random.Generator) -> None:
        """Vehicle ``i`` at its trim (with ``randomize``, a new vehicle drawn from ``rng``
        first), moved by the configured start offsets drawn from ``rng``, with new
        turbulence seeded from ``rng``, its servos at rest at its trim sticks."""
        c = self.config
        trim_state, trim_inputs, sigma_w = self.trim_state, self.trim_inputs, self.sigma_w
        if self.randomization is not None:
            vehicle = self.randomization.vehicle(rng)
            trim_state, trim_inputs = vehicle.state, vehicle.inputs
            sigma_w = sigma_w if vehicle.sigma_w is None else vehicle.sigma_w
            self.models[i] = vehicle.model
            self._params[i] = vehicle.model.hot_params
            self.airs[i] = Air(vehicle.model.params, vehicle.wind)
            if c.servos:
                drawn = Servos(vehicle.servo_spec, self.dt, self.limits)
                self.servos[i] = drawn
                self._servo_banks[i] = drawn.bank
        air = self.airs[i]
        air.set_turbulence(sigma_w, int(rng.integers(2**31)))
        air.clear_gusts()
        if self.turbulent:
            self._take_noise(i, self._cursor)
        self._air_banks[i] = air.bank
        state = trim_state.copy()
        state[labels.POSITION_NED] += c.start_position_sigma * rng.standard_normal(3)
        state[labels.VELOCITY] += c.start_velocity_sigma * rng.standard_normal(3)
        self.states[i] = state
        self.commands[i] = self.inputs[i] = trim_inputs
        self.inflows[i] = np.nan
        servos = self.servos[i]
        if servos is not None:
            servos.reset(trim_inputs)
        self.crashed[i] = False

    def _take_noise(self, i: int, start: int) -> None:
        """Rows ``start`` on of vehicle ``i``'s block, the next of its Dryden stream (zeros
        for a vehicle in calm air)."""
        rest = self._noise[i, start:]
        turbulence = self.airs[i].turbulence
        if turbulence is None:
            rest[:] = 0.0
            return
        rest[:] = turbulence.upcoming(len(rest))
        turbulence.skip(len(rest))

    def hold(self, sticks) -> None:
        """Hold ``sticks`` [rad] (n x 4, input order) from the next step."""
        self.commands[:] = sticks

    def advance(self) -> None:
        """Every vehicle not crashed flies one control step; a step that the vehicle
        cannot take (the ground, past the limits) marks it crashed."""
        steps = self.config.control_every
        noise = self._noise
        if self.turbulent:
            if self._cursor == noise.shape[1]:
                for i in range(self.n):
                    self._take_noise(i, 0)
                self._cursor = 0
            noise = np.ascontiguousarray(noise[:, self._cursor:self._cursor + steps])
            self._cursor += steps
        states, commands, inputs, inflows = self._rows
        args = (self._params, states, commands, inputs, inflows, self._servo_banks,
                self._air_banks, noise, self.dt, steps, self._done, self._events)
        if self._fly is None:
            self._fly = entry(fly_fleet, *args)
        self._fly(*args)
        self.crashed |= self._events != RAN
