"""The air the simulated vehicle flies in: steady wind with a height profile, Dryden
turbulence, 1-cosine gusts and the ISA atmosphere, sampled once per physics step.

Each step :meth:`Air.sample` gives the model's ``air`` vector (:data:`.model.AIR_FIELDS`)
for the state at the step's start (held over the step) and keeps :class:`AirData`, the
true air data the sim publishes. Earth axes NED, body FRD, SI units.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .labels import ATTITUDE, POSITION_NED, VELOCITY
from .model import still_air
from .params import HeliParams
from .physics.atmosphere import isa
from .physics.rigid_body import dcm_from_quaternion
from .turbulence import MIN_AIRSPEED, CosineGust, Dryden, intensity

#: Wind height profiles: constant, or MIL-F-8785C's logarithmic law
#: u(h) = W20 ln(h/z0) / ln(20 ft/z0) with z0 = 0.15 ft (flight phase C, near the ground).
PROFILES = ('constant', 'log')
REFERENCE_HEIGHT = 20 * 0.3048
ROUGHNESS = 0.15 * 0.3048
#: Largest steady wind speed [m/s] (twice the X-Cell's top speed, as condition.MAX_SPEED).
MAX_WIND = 50.0


@dataclass(frozen=True)
class SteadyWind:
    """A steady horizontal wind of ``speed`` [m/s] blowing from ``from_direction`` [rad,
    clockwise from north], at the reference height 20 ft for the ``log`` profile."""

    speed: float = 0.0
    from_direction: float = 0.0
    profile: str = 'constant'

    def __post_init__(self):
        if not (math.isfinite(self.speed) and 0.0 <= self.speed <= MAX_WIND):
            raise ValueError(f'wind speed must be 0 to {MAX_WIND:g} m/s, got {self.speed}')
        if not math.isfinite(self.from_direction):
            raise ValueError(f'wind direction must be finite, got {self.from_direction}')
        if self.profile not in PROFILES:
            raise ValueError(f'wind profile must be one of {", ".join(PROFILES)}, '
                             f'got {self.profile!r}')

    def at(self, height: float) -> np.ndarray:
        """The wind NED [m/s] at a height [m] above the ground."""
        speed = self.speed
        if self.profile == 'log':
            speed *= (math.log(max(height, ROUGHNESS) / ROUGHNESS)
                      / math.log(REFERENCE_HEIGHT / ROUGHNESS))
        return -speed * np.array([math.cos(self.from_direction),
                                  math.sin(self.from_direction), 0.0])


@dataclass
class AirData:
    """The true air at the vehicle: steady wind and turbulence (Dryden plus gusts) NED
    [m/s], the turbulence's rotational components (body, rad/s), the air-relative
    velocity in body axes [m/s], the atmosphere and the height above the ground [m]."""

    wind: np.ndarray = field(default_factory=lambda: np.zeros(3))
    turbulence: np.ndarray = field(default_factory=lambda: np.zeros(3))
    turbulence_rates: np.ndarray = field(default_factory=lambda: np.zeros(3))
    air_velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    density: float = math.nan
    pressure: float = math.nan
    temperature: float = math.nan
    height: float = math.nan

    @property
    def airspeed(self) -> float:
        """Speed through the air [m/s]."""
        return float(np.linalg.norm(self.air_velocity))


class Air:
    """Steady wind, turbulence and gusts over flat ground at z_d = 0 for one vehicle."""

    def __init__(self, params: HeliParams, wind: SteadyWind | None = None,
                 sigma_w: float = 0.0, seed: int = 0):
        self.params = params
        self.wind = wind or SteadyWind()
        self.gusts: list[CosineGust] = []
        self.set_turbulence(sigma_w, seed)
        self.data = AirData()
        self.vector = still_air(0.0)

    def configure(self, settings: dict) -> None:
        """Apply the run-time air settings of :data:`.runtime.AIR_SETTINGS` (all of them,
        checked by :func:`.runtime.setting_error`); the turbulence restarts from its seed."""
        self.wind = SteadyWind(float(settings['wind_speed']),
                               math.radians(settings['wind_from_deg']), settings['wind_profile'])
        self.set_turbulence(intensity(settings['turbulence'], float(settings['turbulence_sigma'])),
                            int(settings['turbulence_seed']))

    def set_turbulence(self, sigma_w: float, seed: int) -> None:
        """Dryden turbulence of intensity sigma_w [m/s] (0: none) from ``seed``, restarted."""
        self.turbulence = Dryden(sigma_w, 2.0 * self.params.R_mr, seed) if sigma_w > 0 else None

    def add_gust(self, amplitude_body, length, hold: float, attitude) -> None:
        """A 1-cosine gust of per-axis ``amplitude_body`` [m/s] (body FRD at its start, then
        fixed in earth axes) and ``length`` [m] (each > 0), holding for ``hold`` [m]."""
        amplitude = np.asarray(amplitude_body, dtype=float)
        length = np.asarray(length, dtype=float)
        if amplitude.shape != (3,) or length.shape != (3,):
            raise ValueError('a gust needs 3 amplitudes and 3 lengths (u, v, w)')
        if not np.all(np.isfinite(amplitude)) or np.max(np.abs(amplitude)) > MAX_WIND:
            raise ValueError(f'gust amplitudes must be finite and within +-{MAX_WIND:g} m/s')
        if not (np.all(np.isfinite(length)) and np.all(length > 0.0) and np.all(length <= 1e4)):
            raise ValueError('gust lengths must be > 0 and at most 10000 m')
        if math.isnan(hold) or hold < 0.0:
            raise ValueError(f'gust hold must be >= 0 m (inf: it stays), got {hold}')
        dcm = np.array(dcm_from_quaternion(*attitude))
        self.gusts.append(CosineGust(dcm @ amplitude, length, hold))

    def sample(self, state, dt: float) -> np.ndarray:
        """The ``air`` vector for the step that starts at quaternion-layout ``state``."""
        p = self.params
        dcm = np.array(dcm_from_quaternion(*state[ATTITUDE]))
        z_d = float(state[POSITION_NED][2])
        height = -z_d
        steady = self.wind.at(height)
        ground_velocity = dcm @ state[VELOCITY]
        relative = ground_velocity - steady
        airspeed = float(np.linalg.norm(relative))
        gust = np.zeros(3)
        rates = np.zeros(3)
        if self.turbulence is not None:
            u_g, v_g, w_g, p_g, q_g, r_g = self.turbulence.step(dt, airspeed, height)
            horizontal = math.hypot(relative[0], relative[1])
            track = (math.atan2(relative[1], relative[0]) if horizontal > MIN_AIRSPEED
                     else math.atan2(dcm[1, 0], dcm[0, 0]))
            c, s = math.cos(track), math.sin(track)
            gust += (c * u_g - s * v_g, s * u_g + c * v_g, w_g)
            rates[:] = (p_g, q_g, r_g)
        for item in self.gusts:
            gust += item.step(dt, airspeed)
        self.gusts = [item for item in self.gusts if not item.over]
        wind = steady + gust
        vector = self.vector
        vector[0:3], vector[3:6] = wind, rates
        temperature, pressure, density = isa(p.field_elevation + height, p.temperature_offset)
        self.data = AirData(steady, gust, rates, dcm.T @ (ground_velocity - wind), density,
                            pressure, temperature, height)
        return vector
