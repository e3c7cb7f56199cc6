"""The flight, controller, air and actuator sections of a campaign spec, and the uncertain
quantities that are not parameters of the set (servos, wind, turbulence, the CG height).

Every value is SI, angles in degrees only where the key says ``_deg``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from heli_dynamics.actuators import ServoSpec
from heli_dynamics.air import MAX_WIND, PROFILES, SteadyWind
from heli_dynamics.condition import MAX_ALTITUDE
from heli_dynamics.params import HeliParams
from heli_dynamics.turbulence import LEVELS, MAX_SIGMA, intensity

from ..closed_loop import Flight, Setpoint
from .checks import SpecError, choice, mapping, number, shown

#: Longest flight [s] and fastest physics rate [Hz] a spec may ask for.
MAX_DURATION = 600.0
MAX_PHYSICS_RATE = 1000.0
MAX_SETPOINTS = 100
#: Farthest setpoint offset [m] from the start, per axis.
MAX_OFFSET = 1000.0
#: The controllers a spec can fly.
CONTROLLERS = ('lqr_hold', 'open_loop')
#: What the controller flies on: the truth, or the navigation filter's estimate of the
#: sim's sensors (heli_control.navigated).
NAVIGATION = ('truth', 'estimate')
#: Uncertain quantities beyond the set's parameters: (low, high, low excluded, unit).
EXTRA_UNCERTAIN = {
    'servo_wn': (0.0, 1e3, True, 'rad/s'),
    'servo_zeta': (0.0, 5.0, True, '-'),
    'servo_tail_wn': (0.0, 1e3, True, 'rad/s'),
    'servo_tail_zeta': (0.0, 5.0, True, '-'),
    'servo_delay': (0.0, 1.0, False, 's'),
    'servo_travel_time': (0.0, 10.0, True, 's'),
    'wind_speed': (0.0, MAX_WIND, False, 'm/s'),
    'wind_from_deg': (0.0, 360.0, False, 'deg'),
    'turbulence_sigma': (0.0, MAX_SIGMA, False, 'm/s'),
    # the CG lower than the set's by this [m]: every vertical arm measured from it grows
    'cg_down': (-0.1, 0.1, False, 'm'),
}
#: The ServoSpec field each servo quantity sets.
SERVO_FIELDS = {'servo_wn': 'wn', 'servo_zeta': 'zeta', 'servo_tail_wn': 'tail_wn',
                'servo_tail_zeta': 'tail_zeta', 'servo_delay': 'delay',
                'servo_travel_time': 'travel_time'}
#: The parameters measured upwards from the CG, which cg_down lengthens.
VERTICAL_ARMS = ('h_mr', 'h_tr')


@dataclass(frozen=True)
class FlightSpec:
    """The flight every run flies (before its draws), and how its metrics are taken:
    the hold error over ``hold_window`` [s], the settling to within ``settle_band`` [m]."""

    flight: Flight
    hold_window: tuple
    settle_band: float
    controller: str
    navigation: str = 'truth'
    gps_outage: tuple = ()          # (start, end) [s]: no GNSS fix then (navigation estimate)


def _setpoint(k: int, entry, duration: float) -> Setpoint:
    where = f'flight.setpoints[{k}]'
    entry = mapping(where, entry, ('time', 'north', 'east', 'down', 'heading_deg'))
    if 'time' not in entry:
        raise SpecError(f'{where} needs a time [s]')
    time = number(f'{where}.time', entry['time'], 0.0, duration)
    offset = tuple(number(f'{where}.{axis}', entry.get(axis, 0.0), -MAX_OFFSET, MAX_OFFSET)
                   for axis in ('north', 'east', 'down'))
    heading = number(f'{where}.heading_deg', entry.get('heading_deg', 0.0), -360.0, 360.0)
    return Setpoint(time, offset, math.radians(heading))


def _servos(section) -> ServoSpec | None:
    keys = ('servo_dynamics',) + tuple(f'servo_{f.name}' for f in fields(ServoSpec))
    section = mapping('actuators', section, keys)
    on = section.get('servo_dynamics', True)
    if not isinstance(on, bool):
        raise SpecError(f'actuators.servo_dynamics must be true or false, got {shown(on)}')
    values = {name: number(f'actuators.servo_{name}', section[f'servo_{name}'])
              for name in (f.name for f in fields(ServoSpec)) if f'servo_{name}' in section}
    if not on:
        if values:
            raise SpecError('actuators: servo values given with servo_dynamics false')
        return None
    try:
        return ServoSpec(**values)
    except ValueError as err:
        raise SpecError(f'actuators: {err}') from err


def _air(section) -> tuple[SteadyWind, float]:
    section = mapping('air', section, ('wind_speed', 'wind_from_deg', 'wind_profile',
                                       'turbulence', 'turbulence_sigma'))
    speed = number('air.wind_speed', section.get('wind_speed', 0.0), 0.0, MAX_WIND)
    direction = number('air.wind_from_deg', section.get('wind_from_deg', 0.0), 0.0, 360.0)
    profile = choice('air.wind_profile', section.get('wind_profile', 'constant'), PROFILES)
    level = choice('air.turbulence', section.get('turbulence', 'none'), tuple(LEVELS))
    sigma = number('air.turbulence_sigma', section.get('turbulence_sigma', 0.0), 0.0, MAX_SIGMA)
    return SteadyWind(speed, math.radians(direction), profile), intensity(level, sigma)


def flight_spec(document: dict) -> FlightSpec:
    """The FlightSpec of the spec's ``flight``, ``controller``, ``air`` and ``actuators``
    sections (each optional: the defaults are a 30-s hover hold at 10 m, a 2 m step north
    at 10 s, the servos on, calm air)."""
    section = mapping('flight', document.get('flight'),
                      ('duration', 'altitude', 'physics_rate', 'control_rate', 'setpoints',
                       'hold_window', 'settle_band'))
    duration = number('flight.duration', section.get('duration', 30.0), 0.0, MAX_DURATION,
                      low_open=True)
    altitude = number('flight.altitude', section.get('altitude', 10.0), 0.0, MAX_ALTITUDE,
                      low_open=True)
    physics = number('flight.physics_rate', section.get('physics_rate', 100.0), 0.0,
                     MAX_PHYSICS_RATE, low_open=True)
    control = number('flight.control_rate', section.get('control_rate', 50.0), 0.0, physics,
                     low_open=True)
    every = round(physics / control)
    if abs(every * control - physics) > 1e-9 * physics:
        raise SpecError(f'flight.control_rate {control:g} Hz must divide the physics rate '
                        f'{physics:g} Hz')
    raw = section.get('setpoints', [{'time': 10.0, 'north': 2.0}])
    if not isinstance(raw, list) or len(raw) > MAX_SETPOINTS:
        raise SpecError(f'flight.setpoints must be a list of at most {MAX_SETPOINTS}')
    setpoints = tuple(_setpoint(k, entry, duration) for k, entry in enumerate(raw))
    if any(b.time < a.time for a, b in zip(setpoints, setpoints[1:])):
        raise SpecError('flight.setpoints must be in time order')
    first = setpoints[0].time if setpoints else duration
    window = section.get('hold_window', [min(2.0, first), first])
    if not isinstance(window, list) or len(window) != 2:
        raise SpecError(f'flight.hold_window must be [start, end] in s, got {shown(window)}')
    start, end = (number('flight.hold_window', t, 0.0, duration) for t in window)
    if not start < end:
        raise SpecError(f'flight.hold_window: start must be before end, got {shown(window)}')
    band = number('flight.settle_band', section.get('settle_band', 0.1), 0.0, MAX_OFFSET,
                  low_open=True)
    controller = mapping('controller', document.get('controller'),
                         ('type', 'max_speed', 'max_accel', 'navigation', 'gps_outage'))
    kind = choice('controller.type', controller.get('type', 'lqr_hold'), CONTROLLERS)
    navigation = choice('controller.navigation', controller.get('navigation', 'truth'),
                        NAVIGATION)
    if navigation == 'estimate' and kind == 'open_loop':
        raise SpecError('controller.navigation: estimate needs a controller to fly on it '
                        '(controller.type open_loop flies none)')
    outage = controller.get('gps_outage', [])
    if outage and navigation != 'estimate':
        raise SpecError('controller.gps_outage needs controller.navigation: estimate (the '
                        'truth has no GNSS to lose)')
    if not isinstance(outage, list) or len(outage) not in (0, 2):
        raise SpecError(f'controller.gps_outage must be [start, end] in s, got {shown(outage)}')
    outage = tuple(number('controller.gps_outage', t, 0.0, duration) for t in outage)
    if outage and not outage[0] < outage[1]:
        raise SpecError(f'controller.gps_outage: start must be before end, got {shown(outage)}')
    max_speed = number('controller.max_speed', controller.get('max_speed', 2.5), 0.0, 20.0,
                       low_open=True)
    max_accel = number('controller.max_accel', controller.get('max_accel', 1.0), 0.0, 10.0,
                       low_open=True)
    wind, sigma_w = _air(document.get('air'))
    flight = Flight(duration, altitude, physics, control, setpoints,
                    _servos(document.get('actuators')), wind, sigma_w, 0, max_speed, max_accel)
    return FlightSpec(flight, (start, end), band, kind, navigation, outage)


def drawn_wind(wind: SteadyWind, draw: dict) -> SteadyWind:
    """``wind`` with a run's ``wind_speed`` and ``wind_from_deg`` draws, where drawn."""
    if 'wind_speed' not in draw and 'wind_from_deg' not in draw:
        return wind
    return SteadyWind(draw.get('wind_speed', wind.speed),
                      math.radians(draw['wind_from_deg']) if 'wind_from_deg' in draw
                      else wind.from_direction, wind.profile)


def drawn_servos(servos: ServoSpec, draw: dict) -> ServoSpec:
    """``servos`` with a run's servo draws (:data:`SERVO_FIELDS`)."""
    values = {SERVO_FIELDS[k]: v for k, v in draw.items() if k in SERVO_FIELDS}
    return replace(servos, **values) if values else servos


def run_flight(template: Flight, draw: dict, turbulence_seed: int) -> Flight:
    """The flight of one run: the template with the run's servo, wind and turbulence draws
    (those of :data:`EXTRA_UNCERTAIN`) and its turbulence seed."""
    servos = drawn_servos(template.servos, draw) if template.servos else template.servos
    return replace(template, servos=servos, wind=drawn_wind(template.wind, draw),
                   sigma_w=draw.get('turbulence_sigma', template.sigma_w),
                   turbulence_seed=turbulence_seed)


def run_params(nominal: HeliParams, draw: dict) -> HeliParams:
    """The parameter set of one run: the nominal set with the run's parameter draws, and
    the vertical arms lengthened by its ``cg_down``."""
    values = {k: v for k, v in draw.items() if k not in EXTRA_UNCERTAIN}
    if 'cg_down' in draw:
        for arm in VERTICAL_ARMS:
            values[arm] = values.get(arm, getattr(nominal, arm)) + draw['cg_down']
    return replace(nominal, **values)
