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

from .condition import MAX_SPEED
from .jit import hot
from .labels import ATTITUDE, POSITION_NED, QUAT_W, VELOCITY
from .model import DENSITY, still_air
from .params import HeliParams
from .physics.atmosphere import isa
from .physics.rigid_body import dcm_from_quaternion, rotate
from .turbulence import MIN_AIRSPEED, CosineGust, Dryden, dryden_step, intensity

#: Wind height profiles: constant, or MIL-F-8785C's logarithmic law
#: u(h) = W20 ln(h/z0) / ln(20 ft/z0) with z0 = 0.15 ft (flight phase C, near the ground).
PROFILES = ('constant', 'log')
REFERENCE_HEIGHT = 20 * 0.3048
ROUGHNESS = 0.15 * 0.3048
#: Index of the down position z_d in the quaternion layout.
Z_INDEX = POSITION_NED.start + 2
#: Largest steady wind speed [m/s]: the trim envelope's largest speed.
MAX_WIND = MAX_SPEED
#: Most gusts active at once (each costs the step ~10 us of Python: 2,000 slowed the sim
#: from 26 to 0.19 times real time).
MAX_GUSTS = 8
#: Earth axes' names, for messages.
NED_AXES = ('north', 'east', 'down')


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


#: Layout of the per-step air record :func:`sample_air` writes (``Air.record``): the
#: vectors of :class:`AirData`, then its scalars.
RECORD_VECTORS = {'wind': slice(0, 3), 'turbulence': slice(3, 6),
                  'turbulence_rates': slice(6, 9), 'air_velocity': slice(9, 12)}
RECORD_SCALARS = {'density': 12, 'pressure': 13, 'temperature': 14, 'height': 15}


@hot
def sample_air(state, wind_speed, wind_from, log_profile, dryden, noise, dt, sigma_w, span,
               field_elevation, temperature_offset, vector, record) -> float:
    """Fill the model's ``air`` vector (wind NED, turbulence rates and density; its ground
    entry is kept) and the air ``record`` for the step that starts at
    quaternion-layout ``state``; Dryden turbulence when ``sigma_w`` > 0 (filter state
    ``dryden``, 6 unit normals ``noise``). Returns the airspeed over the steady wind [m/s].
    The record's layout is :data:`RECORD_VECTORS` and :data:`RECORD_SCALARS`."""
    dcm = dcm_from_quaternion(state[QUAT_W], state[QUAT_W + 1], state[QUAT_W + 2],
                              state[QUAT_W + 3])
    height = -state[Z_INDEX]
    speed = wind_speed
    if log_profile:
        speed *= math.log(max(height, ROUGHNESS) / ROUGHNESS) / math.log(REFERENCE_HEIGHT / ROUGHNESS)
    steady = (-speed * math.cos(wind_from), -speed * math.sin(wind_from), 0.0)
    ground = rotate(dcm, state[0], state[1], state[2])
    rel = (ground[0] - steady[0], ground[1] - steady[1], ground[2] - steady[2])
    airspeed = math.sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2])
    gust = (0.0, 0.0, 0.0)
    rates = (0.0, 0.0, 0.0)
    if sigma_w > 0.0:
        u_g, v_g, w_g, p_g, q_g, r_g = dryden_step(dryden, noise, dt, airspeed, height, sigma_w,
                                                   span)
        horizontal = math.hypot(rel[0], rel[1])
        track = (math.atan2(rel[1], rel[0]) if horizontal > MIN_AIRSPEED
                 else math.atan2(dcm[1][0], dcm[0][0]))
        c, s = math.cos(track), math.sin(track)
        gust = (c * u_g - s * v_g, s * u_g + c * v_g, w_g)
        # the rates are about the same turbulence axes: into NED as the gust, then body
        ned = (c * p_g - s * q_g, s * p_g + c * q_g, r_g)
        rates = (dcm[0][0] * ned[0] + dcm[1][0] * ned[1] + dcm[2][0] * ned[2],
                 dcm[0][1] * ned[0] + dcm[1][1] * ned[1] + dcm[2][1] * ned[2],
                 dcm[0][2] * ned[0] + dcm[1][2] * ned[1] + dcm[2][2] * ned[2])
    for k in range(3):
        vector[k] = steady[k] + gust[k]
        vector[3 + k] = rates[k]
        record[k], record[3 + k], record[6 + k] = steady[k], gust[k], rates[k]
    dw = (ground[0] - vector[0], ground[1] - vector[1], ground[2] - vector[2])
    for k in range(3):   # dcm^T (ground - wind)
        record[9 + k] = dcm[0][k] * dw[0] + dcm[1][k] * dw[1] + dcm[2][k] * dw[2]
    temperature, pressure, density = isa(field_elevation + height, temperature_offset)
    record[12], record[13], record[14], record[15] = density, pressure, temperature, height
    vector[DENSITY] = density
    return airspeed


class Air:
    """Steady wind, turbulence and gusts over flat ground at z_d = 0 for one vehicle."""

    def __init__(self, params: HeliParams, wind: SteadyWind | None = None,
                 sigma_w: float = 0.0, seed: int = 0):
        self.params = params
        self.wind = wind or SteadyWind()
        self.gusts: list[CosineGust] = []
        self.set_turbulence(sigma_w, seed)
        self.vector = still_air(0.0)
        self.record = np.full(16, math.nan)
        self._calm = np.zeros(8)

    def configure(self, settings: dict) -> None:
        """Apply the run-time air settings of :data:`.runtime.AIR_SETTINGS` (all of them,
        checked by :func:`.runtime.setting_error`); the turbulence restarts from its seed."""
        self.wind = SteadyWind(float(settings['wind_speed']),
                               math.radians(settings['wind_from_deg']), settings['wind_profile'])
        self.set_turbulence(intensity(settings['turbulence'], float(settings['turbulence_sigma'])),
                            int(settings['turbulence_seed']))

    def set_turbulence(self, sigma_w: float, seed: int) -> None:
        """Dryden turbulence of intensity sigma_w [m/s] (0: none) from ``seed``, restarted."""
        self._turbulence_setting = (sigma_w, seed)
        self.turbulence = Dryden(sigma_w, 2.0 * self.params.R_mr, seed) if sigma_w > 0 else None

    def restart(self) -> None:
        """Clear the air's transient state: no gusts, the turbulence from its seed again
        (the steady wind and the settings stay)."""
        self.gusts = []
        self.set_turbulence(*self._turbulence_setting)

    def clear_gusts(self) -> int:
        """End every active gust at once; returns how many there were."""
        count, self.gusts = len(self.gusts), []
        return count

    def add_gust(self, amplitude_body, length, hold: float, attitude) -> None:
        """A 1-cosine gust of per-axis ``amplitude_body`` [m/s] (body FRD at its start, then
        fixed in earth axes) and ``length`` [m] (each > 0), holding for ``hold`` [m].

        ValueError when a value is out of range, when MAX_GUSTS are active, or when the
        active gusts' amplitudes and this one's would add to more than MAX_WIND on an earth
        axis (the sum of their magnitudes per axis: every gust at its peak at once)."""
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
        if len(self.gusts) >= MAX_GUSTS:
            raise ValueError(f'{MAX_GUSTS} gusts are active, the most at once: wait for one to '
                             'pass or clear them (~/clear_gusts)')
        ned = np.array(dcm_from_quaternion(*attitude)) @ amplitude
        total = np.abs(ned) + sum((np.abs(g.amplitude) for g in self.gusts), np.zeros(3))
        worst = int(np.argmax(total))
        if total[worst] > MAX_WIND:
            raise ValueError(f'gusts would add to {total[worst]:.1f} m/s on the {NED_AXES[worst]} '
                             f'axis with the {len(self.gusts)} active, beyond {MAX_WIND:g} m/s')
        self.gusts.append(CosineGust(ned, length, hold))

    def sample(self, state, dt: float) -> np.ndarray:
        """The ``air`` vector for the step that starts at quaternion-layout ``state``."""
        p, wind, turbulence = self.params, self.wind, self.turbulence
        sigma_w = 0.0 if turbulence is None else turbulence.sigma_w
        dryden = self._calm if turbulence is None else turbulence.state
        noise = self._calm if turbulence is None else turbulence.next_noise()
        airspeed = sample_air(state, wind.speed, wind.from_direction, wind.profile == 'log',
                              dryden, noise, dt, sigma_w, 2.0 * p.R_mr, p.field_elevation,
                              p.temperature_offset, self.vector, self.record)
        if self.gusts:
            for item in self.gusts:
                gust = item.step(dt, airspeed)
                self.vector[0:3] += gust
                self.record[RECORD_VECTORS['turbulence']] += gust
            self.gusts = [item for item in self.gusts if not item.over]
            dcm = np.array(dcm_from_quaternion(*state[ATTITUDE]))
            self.record[RECORD_VECTORS['air_velocity']] = dcm.T @ (dcm @ state[VELOCITY]
                                                                   - self.vector[0:3])
        return self.vector

    @property
    def data(self) -> AirData:
        """The air of the last sampled step."""
        r, v, s = self.record, RECORD_VECTORS, RECORD_SCALARS
        return AirData(r[v['wind']].copy(), r[v['turbulence']].copy(),
                       r[v['turbulence_rates']].copy(), r[v['air_velocity']].copy(),
                       float(r[s['density']]), float(r[s['pressure']]),
                       float(r[s['temperature']]), float(r[s['height']]))
