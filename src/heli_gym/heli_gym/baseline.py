"""heli_control's LQR hold as a policy of the environments' observation: the classical
baseline a learned policy is compared with on the same flights.

The hold is designed at the env's own hover trim (``with_servos`` form when the env flies
servos, as hover_hold does; the full model without), at the control rate. It flies in the
target's frame: the target at the origin with heading 0, the vehicle where the
observation puts it (its position and attitude relative to the target), so the law sees
exactly what the env measures, and the target as still (the velocity error is the body
velocity). A target step of Setpoint-v0 moves the frame under the law: the position
error it flies on is clipped to MAX_POSITION_ERROR, a carrot that far towards the target
(fed the whole step at once, without the reference shaping hover_hold's setpoints get, it
saturated and tilted past the crash limit in calm air). Track-v0 is refused: a target
moving at speed needs its velocity as the law's reference, with the feed-forward of the
trims along the path, which the hold law does not have (fed the error alone it pitched
past 30 deg within 0.5 s of the start in every episode tried).
"""
from __future__ import annotations

import numpy as np

from heli_control.controller import HoldController
from heli_control.lqr import design
from heli_dynamics.physics.rigid_body import dcm_from_quaternion
from heli_dynamics.states import measured_states
from heli_linearizer.linearize import in_form, linearize

from .config import EnvConfig
from .fleet import hover_trim

#: [m] The largest position error the law is fed (a target farther off is flown towards
#: at the speed this error asks for).
MAX_POSITION_ERROR = 2.0


class LqrPolicy:
    """The hold of one vehicle of ``config``; :meth:`reset` at each episode's start."""

    def __init__(self, config: EnvConfig):
        if config.task == 'track':
            raise ValueError('the LQR baseline flies the hover and setpoint tasks, not track '
                             '(the hold law has no reference for a moving target)')
        model, _, trim, _, self.trim_inputs = hover_trim(config)
        lin = in_form(linearize(model, trim), 'with_servos' if config.servos else 'full')
        self.dt = 1.0 / config.control_rate
        self.design = design(0.0, lin.a, lin.b, lin.state_names, lin.x_trim, lin.u_trim,
                             model.input_limits, self.dt)
        self.limits = np.array(model.input_limits)
        self.reset()

    def reset(self) -> None:
        """A new episode: the integrators and the reference start again."""
        self.law = HoldController([self.design], self.limits, self.dt)
        self.law.set_position(np.zeros(3), 0.0)

    def act(self, observation) -> np.ndarray:
        """The action (4 in [-1, 1]) for one observation (13, :mod:`.episodes`)."""
        obs = np.asarray(observation, dtype=float)
        attitude = obs[9:13] / np.linalg.norm(obs[9:13])
        position = np.asarray(dcm_from_quaternion(*attitude)) @ obs[0:3]
        distance = np.linalg.norm(position)
        if distance > MAX_POSITION_ERROR:
            position *= MAX_POSITION_ERROR / distance
        sticks = self.law.update(measured_states(obs[3:6], obs[6:9], attitude), position)
        return np.clip((sticks - self.trim_inputs) / self.limits, -1.0, 1.0).astype(np.float32)
