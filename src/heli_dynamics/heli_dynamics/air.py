"""The air the simulated vehicle flies in: steady wind with a height profile, Dryden
turbulence, 1-cosine gusts and the ISA atmosphere, sampled once per physics step.

Each step :func:`air_step` (through :meth:`Air.sample`, or a compiled loop) gives the
model's ``air`` vector (:data:`.model.AIR_FIELDS`) for the state at the step's start (held
over the step) and keeps :class:`AirData`, the true air data the sim publishes. The air's
settings and state are one :class:`AirBank`. Earth axes NED, body FRD, SI units.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .condition import MAX_SPEED
from .jit import hot
from .labels import POSITION_NED, QUAT_W
from .model import DENSITY, still_air
from .params import HeliParams
from .physics.atmosphere import isa
from .physics.rigid_body import dcm_from_quaternion, rotate
from .turbulence import MIN_AIRSPEED, Dryden, dryden_step, gusts_step, intensity

#: Wind height profiles: constant, or MIL-F-8785C's logarithmic law
#: u(h) = W20 ln(h/z0) / ln(20 ft/z0) with z0 = 0.15 ft (flight phase C, near the ground).
PROFILES = ('constant', 'log')
REFERENCE_HEIGHT = 20 * 0.3048
ROUGHNESS = 0.15 * 0.3048
#: Index of the down position z_d in the quaternion layout.
Z_INDEX = POSITION_NED.start + 2
#: Largest steady wind speed [m/s]: the trim envelope's largest speed.
MAX_WIND = MAX_SPEED
#: Most gusts active at once: the compiled step's arrays (issue 26: 2,000 Python gusts
#: slowed the sim from 26 to 0.19 times real time; compiled, each costs tens of ns).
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
def _air_velocity(dcm, ground, vector, record) -> None:
    """The air-relative velocity in body axes, dcm^T (ground velocity - wind), into the
    air record."""
    dw = (ground[0] - vector[0], ground[1] - vector[1], ground[2] - vector[2])
    for k in range(3):
        record[9 + k] = dcm[0][k] * dw[0] + dcm[1][k] * dw[1] + dcm[2][k] * dw[2]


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
    _air_velocity(dcm, ground, vector, record)
    temperature, pressure, density = isa(field_elevation + height, temperature_offset)
    record[12], record[13], record[14], record[15] = density, pressure, temperature, height
    vector[DENSITY] = density
    return airspeed


class AirBank(NamedTuple):
    """The air of one vehicle as the compiled step reads it (its settings, rebuilt when
    they change) and moves it (its arrays, changed in place)."""

    wind_speed: float            # [m/s] at the reference height
    wind_from: float             # [rad] clockwise from north
    log_profile: bool            # the wind's height profile is MIL-F-8785C's log law
    sigma_w: float               # [m/s] Dryden intensity, 0: no turbulence
    span: float                  # [m] 2 R, the turbulence's rotational scale
    field_elevation: float       # [m] of the ground above sea level
    temperature_offset: float    # [K] from the ISA
    dryden: np.ndarray           # the Dryden filter's 8 states
    vector: np.ndarray           # the model's air vector (:data:`.model.AIR_FIELDS`)
    record: np.ndarray           # the air record (:data:`RECORD_VECTORS`, RECORD_SCALARS)
    gust_amplitude: np.ndarray   # (MAX_GUSTS, 3) NED [m/s]
    gust_length: np.ndarray      # (MAX_GUSTS, 3) [m]
    gust_hold: np.ndarray        # (MAX_GUSTS,) [m]
    gust_distance: np.ndarray    # (MAX_GUSTS,) flown into each gust [m]
    gust_count: np.ndarray       # (1,) int: the first gust_count rows are active


@hot
def air_step(bank, state, noise, dt: float) -> None:
    """Fill ``bank.vector`` and ``bank.record`` for the step of ``dt`` [s] that starts at
    quaternion-layout ``state``: steady wind, Dryden turbulence (6 unit normals
    ``noise``), the active gusts (moved on, the passed ones dropped) and the ISA."""
    airspeed = sample_air(state, bank.wind_speed, bank.wind_from, bank.log_profile,
                          bank.dryden, noise, dt, bank.sigma_w, bank.span,
                          bank.field_elevation, bank.temperature_offset, bank.vector,
                          bank.record)
    count = bank.gust_count[0]
    if count:
        bank.gust_count[0] = gusts_step(bank.gust_amplitude, bank.gust_length, bank.gust_hold,
                                        bank.gust_distance, count, dt, airspeed, bank.vector,
                                        bank.record[3:6])
        dcm = dcm_from_quaternion(state[QUAT_W], state[QUAT_W + 1], state[QUAT_W + 2],
                                  state[QUAT_W + 3])
        _air_velocity(dcm, rotate(dcm, state[0], state[1], state[2]), bank.vector,
                      bank.record)


class Air:
    """Steady wind, turbulence and gusts over flat ground at z_d = 0 for one vehicle."""

    def __init__(self, params: HeliParams, wind: SteadyWind | None = None,
                 sigma_w: float = 0.0, seed: int = 0):
        self.params = params
        self.vector = still_air(0.0)
        self.record = np.full(16, math.nan)
        self._gusts = (np.zeros((MAX_GUSTS, 3)), np.ones((MAX_GUSTS, 3)), np.zeros(MAX_GUSTS),
                       np.zeros(MAX_GUSTS), np.zeros(1, dtype=np.int64))
        self._calm = np.zeros(8)
        self._wind = wind or SteadyWind()
        self.set_turbulence(sigma_w, seed)

    @property
    def wind(self) -> SteadyWind:
        """The steady wind."""
        return self._wind

    @wind.setter
    def wind(self, wind: SteadyWind) -> None:
        self._wind = wind
        self._build()

    def _build(self) -> None:
        """The bank of the current settings, over this air's arrays."""
        p, wind, turbulence = self.params, self._wind, self.turbulence
        self.bank = AirBank(
            float(wind.speed), float(wind.from_direction), wind.profile == 'log',
            0.0 if turbulence is None else turbulence.sigma_w, 2.0 * p.R_mr,
            float(p.field_elevation), float(p.temperature_offset),
            self._calm if turbulence is None else turbulence.state, self.vector, self.record,
            *self._gusts)

    def configure(self, settings: dict) -> None:
        """Apply the run-time air settings of :data:`.runtime.AIR_SETTINGS` (all of them,
        checked by :func:`.runtime.setting_error`); the turbulence restarts from its seed."""
        self._wind = SteadyWind(float(settings['wind_speed']),
                                math.radians(settings['wind_from_deg']), settings['wind_profile'])
        self.set_turbulence(intensity(settings['turbulence'], float(settings['turbulence_sigma'])),
                            int(settings['turbulence_seed']))

    def set_turbulence(self, sigma_w: float, seed: int) -> None:
        """Dryden turbulence of intensity sigma_w [m/s] (0: none) from ``seed``, restarted."""
        self._turbulence_setting = (sigma_w, seed)
        self.turbulence = Dryden(sigma_w, 2.0 * self.params.R_mr, seed) if sigma_w > 0 else None
        self._build()

    def restart(self) -> None:
        """Clear the air's transient state: no gusts, the turbulence from its seed again
        (the steady wind and the settings stay)."""
        self.clear_gusts()
        self.set_turbulence(*self._turbulence_setting)

    @property
    def active_gusts(self) -> int:
        """How many gusts are active."""
        return int(self._gusts[-1][0])

    def clear_gusts(self) -> int:
        """End every active gust at once; returns how many there were."""
        count = self.active_gusts
        self._gusts[-1][0] = 0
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
        count = self.active_gusts
        if count >= MAX_GUSTS:
            raise ValueError(f'{MAX_GUSTS} gusts are active, the most at once: wait for one to '
                             'pass or clear them (~/clear_gusts)')
        ned = np.array(dcm_from_quaternion(*attitude)) @ amplitude
        amplitudes, lengths, holds, distances, counter = self._gusts
        total = np.abs(ned) + np.abs(amplitudes[:count]).sum(axis=0)
        worst = int(np.argmax(total))
        if total[worst] > MAX_WIND:
            raise ValueError(f'gusts would add to {total[worst]:.1f} m/s on the {NED_AXES[worst]} '
                             f'axis with the {count} active, beyond {MAX_WIND:g} m/s')
        amplitudes[count], lengths[count], holds[count], distances[count] = ned, length, hold, 0.0
        counter[0] = count + 1

    def noise(self, steps: int) -> np.ndarray:
        """The turbulence's unit normals for the next ``steps`` steps, not yet taken (one
        row of zeros without turbulence); :meth:`took` takes those a loop used."""
        return self._calm[:6].reshape(1, 6) if self.turbulence is None else \
            self.turbulence.upcoming(steps)

    def took(self, steps: int) -> None:
        """``steps`` rows of :meth:`noise` were used."""
        if self.turbulence is not None:
            self.turbulence.skip(steps)

    def sample(self, state, dt: float) -> np.ndarray:
        """The ``air`` vector for the step that starts at quaternion-layout ``state``."""
        air_step(self.bank, state, self.noise(1)[0], dt)
        self.took(1)
        return self.vector

    @property
    def data(self) -> AirData:
        """The air of the last sampled step."""
        r, v, s = self.record, RECORD_VECTORS, RECORD_SCALARS
        return AirData(r[v['wind']].copy(), r[v['turbulence']].copy(),
                       r[v['turbulence_rates']].copy(), r[v['air_velocity']].copy(),
                       float(r[s['density']]), float(r[s['pressure']]),
                       float(r[s['temperature']]), float(r[s['height']]))
