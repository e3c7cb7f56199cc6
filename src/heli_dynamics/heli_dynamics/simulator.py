"""Fixed-step simulation of the X-Cell 60 over flat ground (ROS-free; the sim node wraps it).

State in the quaternion layout of :mod:`.labels` (NED earth axes, FRD body axes, SI).
The vehicle flies in the :class:`~.air.Air` it is given (wind, turbulence, gusts, the ISA
atmosphere at its altitude), sampled at the start of each step and held over it.
The ground is the plane z_d = 0: the main rotor feels it (ground effect), and a descent
through it ends the flight:

* below :data:`HARD_LANDING_SPEED` it is a touchdown: the vehicle comes to rest level
  at its heading and stays there until the rotor lifts more than its weight;
* at or above it is a hard landing: reported, and the integration stops until reset.

The integration also stops when the state stops being finite or leaves
:data:`MAX_SPEED_LIMIT` or :data:`MAX_RATE_LIMIT` (divergence). :meth:`Simulator.reset` always recovers.

With :class:`~.actuators.Servos` the stick inputs are servo commands: the model flies the
servos' achieved positions (:attr:`Simulator.inputs`), held over each step; without, it
flies the commands themselves.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import labels
from .actuators import NO_SERVOS, Servos
from .air import Air
from .condition import MAX_ALTITUDE, FlightCondition
from .jit import entry
from .labels import ATTITUDE, POSITION_NED, RATES, VELOCITY
from .model import XCellModel, force_and_vortex_ring
from .physics.rigid_body import dcm_from_quaternion, euler_from_quaternion, quaternion_from_euler
from .states import quaternion_state
from .trim import TrimResult, find_trim
from .vehicle import (
    GROUND,
    MAX_RATE_LIMIT,
    MAX_SPEED_LIMIT,
    NOT_FINITE,
    RAN,
    TOO_FAST,
    descent_rate,
    fly_steps,
)

#: Vertical speed at touchdown [m/s] at or above which a landing is hard (a crash).
HARD_LANDING_SPEED = 3.0
#: Index of the down position z_d in the quaternion layout.
Z_DOWN = POSITION_NED.start + 2

FLYING, LANDED, STOPPED = 'flying', 'landed', 'stopped'


@dataclass
class Status:
    """Where the simulation is: flying, landed (at rest on the ground) or stopped."""

    mode: str = FLYING
    message: str = ''
    touchdown_speed: float = 0.0   # [m/s] vertical speed of the last touchdown


class Simulator:
    """The nonlinear model integrated with RK4 at a fixed step ``dt`` [s], inputs held."""

    def __init__(self, model: XCellModel, dt: float, air: Air | None = None,
                 servos: Servos | None = None):
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f'physics step must be a positive number of seconds, got {dt}')
        self.model = model
        self.dt = float(dt)
        self.time = 0.0
        self.steps = 0
        self.state = np.zeros(len(model.quaternion_state_names))
        self.inputs = np.zeros(4)        # what the model flies [rad]
        self.commands = np.zeros(4)      # the stick commands [rad]
        self.trim_inputs = np.zeros(4)
        self.servos = servos
        self.status = Status()
        self.air = air or Air(model.params)
        self._summary_key = b''
        self._summary_now: tuple = ()
        self._done = np.zeros(1, dtype=np.int64)     # steps a compiled run has taken
        #: The rotors' last inflow roots (main, tail), the solves' warm starts; NaN: none.
        self.inflow = np.full(2, np.nan)
        self._compiled: dict = {}

    def reset(self, condition: FlightCondition = FlightCondition.hover(),
              altitude: float = 5.0) -> TrimResult:
        """Trim at ``condition`` in the sim's steady wind at ``altitude`` [m] (ground effect
        and density included; the condition's own wind and altitude are replaced) and start
        there; <= 0 starts at rest on the ground with the trim's stick positions and zero
        collective. The air's transient state is cleared (:meth:`.air.Air.restart`: no
        gusts, the turbulence from its seed). The time is not reset. ValueError for an
        altitude that is not finite or above :data:`MAX_ALTITUDE`."""
        if not (math.isfinite(altitude) and altitude <= MAX_ALTITUDE):
            raise ValueError(f'altitude must be a finite number of metres up to '
                             f'{MAX_ALTITUDE:g}, got {altitude}')
        height = max(altitude, 0.0)
        trim = find_trim(self.model, condition.with_air(self.air.wind.at(height), height))
        if not trim.success:
            return trim
        self.trim_inputs = np.array(trim.inputs, dtype=float)
        state = quaternion_state(trim.state, max(altitude, 0.0))
        self.status = Status()
        if altitude <= 0.0:
            self.trim_inputs[labels.COLL] = 0.0
            state = self._at_rest(state)
            self.status = Status(LANDED, 'at rest on the ground')
        self.state = state
        self.inputs = self.trim_inputs.copy()
        self.commands = self.trim_inputs.copy()
        if self.servos is not None:
            self.servos.reset(self.trim_inputs)
        self.air.restart()
        self.inflow[:] = np.nan
        self.air.sample(state, 0.0)     # the air data at the start (a zero step: no noise)
        return trim

    def set_inputs(self, inputs) -> None:
        """Hold these stick inputs [rad] from the next step (clip to the limits first):
        the servos' commands, or without servos what the model flies."""
        self.commands = np.array(inputs, dtype=float).reshape(4)
        if self.servos is None:
            self.inputs = self.commands.copy()

    def step(self, count: int = 1) -> None:
        """Advance ``count`` steps (time stands still when stopped)."""
        while count > 0 and self.status.mode != STOPPED:
            count -= self.run(count)

    def run(self, count: int) -> int:
        """Advance up to ``count`` steps, ending early after a step that changes the mode
        (a touchdown, a lift-off, a stop); returns the steps taken. Flying, the steps
        run in one compiled call (:func:`~.vehicle.fly_steps`)."""
        if self.status.mode == STOPPED or count <= 0:
            return 0
        if self.status.mode == LANDED:
            return self._landed_step()
        return self._fly(count, self.commands,
                         NO_SERVOS if self.servos is None else self.servos.bank)

    def _fly(self, count: int, commands, servos) -> int:
        """Up to ``count`` compiled steps flying ``commands`` through ``servos``, then the
        step it stopped at, if any (a stop, a touchdown, a state past a limit)."""
        done = self._done
        done[0] = 0
        args = (self.model.hot_params, self.state, commands, self.inputs, self.inflow, servos,
                self.air.bank, self.air.noise(count), self.dt, count, done)
        try:
            event, new, speed, rate = self._entry(fly_steps, servos is NO_SERVOS, args)(*args)
        except ArithmeticError as err:
            self.air.took(int(done[0]) + 1)
            self._advance_time(int(done[0]))
            self._stop(f'model evaluation failed: {err}')
            return int(done[0])
        taken = int(done[0])
        self.air.took(taken if event == RAN else taken + 1)
        self._advance_time(taken)
        if event == RAN:
            return taken
        if event == NOT_FINITE:
            self._stop('state is no longer finite')
            return taken
        self.state = self._touch_down(new) if event == GROUND else new
        self._advance_time(1)
        if event == TOO_FAST:
            self._stop(f'speed beyond {MAX_SPEED_LIMIT:g} m/s: diverged')
        elif event != GROUND:
            self._stop(f'body rate beyond {MAX_RATE_LIMIT:g} rad/s: diverged')
        return taken + 1

    def _entry(self, func, key, args):
        """:func:`.jit.entry` of ``func`` for ``args``, resolved once per ``key`` (the
        argument types the sim passes are fixed by construction, but for the servos)."""
        compiled = self._compiled.get((func, key))
        if compiled is None:
            compiled = self._compiled[func, key] = entry(func, *args)
        return compiled

    def _landed_step(self) -> int:
        """One step at rest on the ground: the servos move, and the vehicle stays unless
        the rotor lifts more than its weight; then it flies the step."""
        self.inputs[:] = self.commands if self.servos is None else self.servos.step(self.commands)
        if not self._lifts_off(self.state):
            self._advance_time(1)
            return 1
        self.status = Status(FLYING, 'lifted off')
        return self._fly(1, self.inputs.copy(), NO_SERVOS)

    def _advance_time(self, steps: int) -> None:
        self.steps += steps
        self.time = self.steps * self.dt

    def _touch_down(self, x) -> np.ndarray:
        speed = descent_rate(x)
        if speed >= HARD_LANDING_SPEED:
            self.status = Status(STOPPED, f'hard landing at {speed:.2f} m/s descent (limit '
                                 f'{HARD_LANDING_SPEED:g} m/s): stopped, reset to fly again', speed)
            x = x.copy()
            x[Z_DOWN] = 0.0
            return x
        self.status = Status(LANDED, f'touchdown at {speed:.2f} m/s descent', speed)
        return self._at_rest(x)

    def _at_rest(self, x) -> np.ndarray:
        """The state on the ground: level at its heading, no motion."""
        x = x.copy()
        _, _, psi = euler_from_quaternion(*x[ATTITUDE])
        x[VELOCITY] = 0.0
        x[RATES] = 0.0
        x[ATTITUDE] = quaternion_from_euler(0.0, 0.0, psi)
        x[Z_DOWN] = 0.0
        return x

    def _lifts_off(self, x) -> bool:
        """True when the rotor's upward earth-frame force exceeds the weight."""
        force = self.aero_force(x)
        dcm = dcm_from_quaternion(*x[ATTITUDE])
        upward = -float(np.dot(dcm[2], force))
        return upward > self.model.params.m * self.model.params.g

    def _summary(self, x=None) -> tuple:
        """(force X, Y, Z [N], main-rotor thrust [N], vortex ring) at quaternion-layout state
        ``x`` (default: now, computed once for the same state, inputs and air: the IMU and
        the air data ask at the same step) with the held inputs, in the air of the last step."""
        if x is not None:
            return force_and_vortex_ring(self.model.hot_params, x, self.inputs, self.air.vector)
        key = self.state.tobytes() + self.inputs.tobytes() + self.air.vector.tobytes()
        if key != self._summary_key:
            args = (self.model.hot_params, self.state, self.inputs, self.air.vector)
            self._summary_now = self._entry(force_and_vortex_ring, None, args)(*args)
            self._summary_key = key
        return self._summary_now

    def in_vortex_ring(self) -> bool:
        """True when the main rotor is now inside the vortex ring boundary."""
        return bool(self._summary()[4])

    def aero_force(self, x=None) -> np.ndarray:
        """Aerodynamic force in body FRD axes [N] (everything but gravity and the ground)."""
        return np.array(self._summary(x)[:3])

    def main_rotor_thrust(self) -> float:
        """Main-rotor thrust now [N]."""
        return float(self._summary()[3])

    def specific_force(self) -> np.ndarray:
        """What an accelerometer at the CG reads, body FRD [m/s^2]: non-gravitational force / m.
        At rest on the ground the ground carries the weight, so it reads -g along earth down."""
        m, g = self.model.params.m, self.model.params.g
        if self.status.mode == LANDED:
            dcm = dcm_from_quaternion(*self.state[ATTITUDE])
            return -g * np.asarray(dcm[2])
        return self.aero_force() / m

    @property
    def velocity(self) -> np.ndarray:
        """Body velocity u, v, w [m/s] (FRD) now."""
        return self.state[VELOCITY]

    @property
    def rates(self) -> np.ndarray:
        """Body rates p, q, r [rad/s] (FRD) now."""
        return self.state[RATES]

    @property
    def attitude(self) -> np.ndarray:
        """Attitude quaternion (w, x, y, z) body FRD -> NED now."""
        return self.state[ATTITUDE]

    @property
    def position(self) -> np.ndarray:
        """Position north, east, down [m] now (down 0 on the ground)."""
        return self.state[POSITION_NED]

    def _stop(self, message: str) -> None:
        self.status = Status(STOPPED, f'{message}; integration stopped, reset to fly again')
