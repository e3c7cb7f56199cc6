"""The trim envelope: where the model trims over speed x climb and speed x sideslip, and
why it does not elsewhere (the limit that stopped each failed trim)."""
from __future__ import annotations

import math

import numpy as np

from heli_dynamics.condition import FlightCondition
from heli_dynamics.trim import find_trim

#: Reason categories of an untrimmable point, by a phrase of the trim's message.
REASONS = (('beyond its limit', 'control limit'), ('thrust limit', 'thrust limit'),
           ('attitude beyond', 'attitude'), ('time budget', 'time budget'),
           ('no equilibrium', 'no equilibrium'), ('could not be evaluated', 'inflow'))


def reason_of(trim) -> str:
    """'trimmed', 'vortex ring state' (trimmed inside it) or the category of the failure;
    a failure names the control that ran out (``control limit: delta_coll``)."""
    if trim.success:
        return 'vortex ring state' if 'vortex ring state' in trim.message else 'trimmed'
    for phrase, category in REASONS:
        if phrase in trim.message:
            if category == 'control limit':
                name = trim.message.split(': ', 1)[1].split(' = ')[0]
                return f'{category}: {name}'
            return category
    return 'other'


def _point(model, condition, **where) -> dict:
    trim = find_trim(model, condition)
    return {**where, 'ok': bool(trim.success), 'reason': reason_of(trim),
            'message': trim.message}


def envelope_map(model, max_speed: float, speed_step: float, angle_step: float,
                 wind=(0.0, 0.0, 0.0), altitude: float = 0.0) -> dict:
    """Trims on two grids (airspeed [m/s] x climb [deg], sideslip 0; airspeed x sideslip
    [deg], level) in a steady wind NED [m/s] at a height [m] (0: out of ground effect),
    and the limits read off them."""
    speeds = np.arange(0.0, max_speed + 1e-9, speed_step)
    climbs = np.arange(-90.0, 90.0 + 1e-9, angle_step)
    slips = np.arange(-180.0, 180.0 + 1e-9, angle_step)

    def steady(speed, climb, slip):
        return FlightCondition.steady(float(speed), math.radians(climb),
                                      math.radians(slip)).with_air(wind, altitude)

    climb_map = [_point(model, steady(v, c, 0.0), speed=float(v), climb=float(c))
                 for c in climbs for v in speeds]
    slip_map = [_point(model, steady(v, 0.0, b), speed=float(v), sideslip=float(b))
                for b in slips for v in speeds]
    return {'speeds': speeds.tolist(), 'climbs': climbs.tolist(), 'sideslips': slips.tolist(),
            'wind': [float(w) for w in wind], 'altitude': float(altitude),
            'speed_climb': climb_map, 'speed_sideslip': slip_map,
            'limits': _limits(climb_map, slip_map)}


def _largest(points, **where) -> float | None:
    """The largest speed trimmed at the given grid coordinate, contiguous from 0."""
    best = None
    for point in sorted((p for p in points if all(p[k] == v for k, v in where.items())),
                        key=lambda p: p['speed']):
        if not point['ok']:
            break
        best = point['speed']
    return best


def _limits(climb_map, slip_map) -> dict:
    """Largest trimmed speeds forward, sideways (both sides), rearward; steepest climb and
    descent (the largest vertical speed, at climb +-90 deg)."""
    return {'forward': _largest(slip_map, sideslip=0.0),
            'sideways_right': _largest(slip_map, sideslip=90.0),
            'sideways_left': _largest(slip_map, sideslip=-90.0),
            'rearward': _largest(slip_map, sideslip=180.0),
            'vertical_climb': _largest(climb_map, climb=90.0),
            'vertical_descent': _largest(climb_map, climb=-90.0),
            'vortex_ring_points': sum(p['reason'] == 'vortex ring state'
                                      for p in climb_map + slip_map)}


def limits_text(result: dict) -> str:
    """The limits as human lines [m/s]."""
    names = {'forward': 'forward', 'sideways_right': 'sideways (right)',
             'sideways_left': 'sideways (left)', 'rearward': 'rearward',
             'vertical_climb': 'vertical climb', 'vertical_descent': 'vertical descent'}
    lines = [f'envelope of {result.get("params", "")} (grid up to {result["speeds"][-1]:g} m/s, '
             'largest trimmed speed contiguous from hover):']
    for key, label in names.items():
        value = result['limits'][key]
        lines.append(f'  {label:<18} {"none" if value is None else f"{value:g} m/s"}')
    lines.append(f'  points trimmed inside the vortex ring state: '
                 f'{result["limits"]["vortex_ring_points"]}')
    return '\n'.join(lines)
