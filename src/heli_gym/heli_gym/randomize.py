"""Domain randomization: each episode's vehicle drawn from a campaign spec's
distributions (:mod:`heli_control.campaign.spec`): the parameters of its set (mass,
inertias, K_beta, tau_e, ...), the CG height (``cg_down``), the servos (``servo_wn`` ...),
the wind and the turbulence intensity, each episode's draw from its own random stream
(so ``reset(seed=...)`` repeats it bit for bit).

Only the spec's ``parameter_set`` (the nominal vehicle) and ``uncertain`` are used; its
runs, flight, controller, air and requirements are a campaign's and are left aside. Each
drawn vehicle starts in its own hover trim (in its own wind); the actions stay about the
nominal vehicle's trim, as a policy that does not know the draw must fly it.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from heli_control.campaign.sections import SERVO_FIELDS, drawn_servos, drawn_wind, run_params
from heli_control.campaign.spec import CampaignSpec, load
from heli_dynamics.actuators import ServoSpec
from heli_dynamics.air import Air, SteadyWind
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import HeliParams
from heli_dynamics.simulator import Simulator

#: Draws trimmed when a spec is taken: one that cannot be trimmed refuses the spec.
CHECK_DRAWS = 32


class Vehicle(NamedTuple):
    """One episode's vehicle: the model, its servos, air and trim."""

    model: XCellModel
    servo_spec: ServoSpec
    wind: SteadyWind
    sigma_w: float | None     # [m/s] the turbulence intensity drawn, None: the env's
    state: np.ndarray         # its hover trim (quaternion layout) at the altitude
    inputs: np.ndarray        # its trim sticks [rad]
    draw: dict                # the values drawn, by the spec's names


def load_spec(path: str) -> CampaignSpec:
    """The checked campaign spec at ``path``; ValueError with the reason."""
    try:
        return load(path)
    except ValueError as err:            # SpecError is one
        raise ValueError(f'randomize: {err}') from None


class Randomization:
    """The distributions of the campaign spec at ``path``, flown at ``altitude`` [m] with
    the physics step ``dt`` [s] and the env's ``wind``; ValueError with the reason when
    the spec cannot be read or checked, asks for servos the env does not fly, or a draw
    cannot be trimmed."""

    def __init__(self, path: str, altitude: float, dt: float, wind: SteadyWind, servos: bool):
        self.spec = load_spec(path)
        names = [d.name for d in self.spec.uncertain]
        if not servos and any(name in SERVO_FIELDS for name in names):
            raise ValueError('randomize: the spec draws the servos, the env flies without them')
        self.altitude, self.dt, self.wind = altitude, dt, wind
        check = np.random.default_rng(np.random.SeedSequence([self.spec.seed, 0x5EED]))
        for _ in range(CHECK_DRAWS):
            self.vehicle(check)

    @property
    def nominal(self) -> HeliParams:
        """The spec's parameter set, before any draw."""
        assert self.spec.params is not None
        return self.spec.params

    def vehicle(self, rng: np.random.Generator) -> Vehicle:
        """The next vehicle of ``rng``'s stream, trimmed; ValueError when it cannot be."""
        draw = {d.name: d.draw(rng) for d in self.spec.uncertain}
        model = XCellModel(run_params(self.nominal, draw))
        servo_spec = drawn_servos(ServoSpec(), draw)
        wind = drawn_wind(self.wind, draw)
        sim = Simulator(model, self.dt, Air(model.params, wind))
        trim = sim.reset(FlightCondition.hover(), self.altitude)
        if not trim.success:
            shown = ', '.join(f'{k} = {v:.6g}' for k, v in draw.items())
            raise ValueError(f'randomize: a vehicle of the spec cannot be flown ({shown}): '
                             f'no hover trim: {trim.message}')
        return Vehicle(model, servo_spec, wind, draw.get('turbulence_sigma'),
                       sim.state.copy(), sim.trim_inputs.copy(), draw)
