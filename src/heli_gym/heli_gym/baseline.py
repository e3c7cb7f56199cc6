"""heli_control's LQR hold as a policy of the environments' observation: the classical
baseline a learned policy is compared with on the same flights.

The hold is designed at the env's own hover trim (``with_servos`` form when the env flies
servos, as hover_hold does; the full model without), at the control rate. It flies in the
target's frame: the target at the origin with heading 0, the vehicle where the
observation puts it (its position and attitude relative to the target), so the law sees
exactly what the env measures, and the target as still (the velocity error is the body
velocity). That is Hover-v0. Setpoint-v0 and Track-v0 are refused for now: a target step
moves the frame under the law, which then sees the whole step at once, without the
reference shaping its own setpoints get (it saturates and tilts past the crash limit in
calm air), and a moving target needs its velocity in the law's reference.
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


class LqrPolicy:
    """The hold of one vehicle of ``config``; :meth:`reset` at each episode's start."""

    def __init__(self, config: EnvConfig):
        if config.task != 'hover':
            raise ValueError(f'the LQR baseline flies the hover task for now, not {config.task}')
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
        sticks = self.law.update(measured_states(obs[3:6], obs[6:9], attitude), position)
        return np.clip((sticks - self.trim_inputs) / self.limits, -1.0, 1.0).astype(np.float32)
