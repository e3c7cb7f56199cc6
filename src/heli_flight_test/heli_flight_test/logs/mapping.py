"""The YAML mapping from a log's fields to the model's inputs and states.

    inputs:                       # each model input from one field
      delta_lat: {topic: RCOU, field: C1, unit: pwm, center: 1500, scale: 0.00087}
      ...                         # angle [rad] = scale * (value - center)
    rates:    {topic: IMU, fields: [GyrX, GyrY, GyrZ], unit: rad/s}       # body FRD
    attitude: {topic: ATT, fields: [Roll, Pitch, Yaw], unit: deg}        # or 4 fields, quaternion (w x y z)
    velocity: {topic: XKF1, fields: [VN, VE, VD], unit: m/s, frame: ned}  # or frame: body
    position: {topic: XKF1, fields: [PN, PE, PD], unit: m}               # NED, optional
    topics: {odom: /odom, imu: /imu/data, actuators: /actuators, sticks: /cmd_sticks}  # bags only

Input units: ``rad`` and ``deg`` (swashplate angles; ``scale`` defaults to 1 and
``center`` to 0), ``normalized`` and ``pwm`` (servo outputs; ``scale`` [rad per unit]
required, ``center`` the output at zero angle). A unit that does not fit its quantity
(``m/s`` for rates, say) is refused with the reason. Times are the log's own (ULog's
``timestamp``, DataFlash's ``TimeUS``, both microseconds); the states are put on the rates'
times.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from heli_dynamics import strict_yaml
from heli_dynamics.labels import INPUTS
from heli_dynamics.physics.rigid_body import dcm_from_euler, euler_from_quaternion

from ..flight_log import FlightLog

#: Largest mapping file [bytes].
MAX_MAPPING_BYTES = 16 * 1024
#: Units each quantity may have, and their factor to SI (None: needs ``scale``).
INPUT_UNITS = {'rad': 1.0, 'deg': math.pi / 180.0, 'normalized': None, 'pwm': None}
STATE_UNITS = {'rates': {'rad/s': 1.0, 'deg/s': math.pi / 180.0},
               'attitude': {'rad': 1.0, 'deg': math.pi / 180.0, 'quaternion': 1.0},
               'velocity': {'m/s': 1.0},
               'position': {'m': 1.0}}
REQUIRED = ('rates', 'attitude', 'velocity')
ROLES = ('odom', 'imu', 'actuators', 'sticks', 'air')


def _error(message: str):
    from . import LogError
    return LogError(f'mapping: {message}')


@dataclass(frozen=True)
class Mapping:
    """A checked mapping: per input (topic, field, scale, center), per state group
    (topic, fields, factor, unit, frame), and bag topics by role."""

    inputs: dict
    states: dict
    topics_by_role: dict = field(default_factory=dict)

    @property
    def topics(self) -> dict:
        """Topic -> the fields read from it."""
        wanted: dict = {}
        for topic, name, _, _ in self.inputs.values():
            wanted.setdefault(topic, set()).add(name)
        for topic, names, _, _, _ in self.states.values():
            wanted.setdefault(topic, set()).update(names)
        return wanted


def _text(where: str, value) -> str:
    if not isinstance(value, str) or not value or len(value) > 64 or not value.isprintable():
        raise _error(f'{where} must be a name of 1 to 64 printable characters')
    return value


def _number(where: str, value, default=None) -> float:
    if value is None and default is not None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _error(f'{where} must be a finite number')
    return float(value)


def _entry(where: str, value, keys) -> dict:
    if not isinstance(value, dict):
        raise _error(f'{where} must be a mapping')
    extra = set(value) - set(keys)
    if extra:
        raise _error(f'{where} has unknown keys (known: {", ".join(keys)})')
    return value


def _input(name: str, value) -> tuple:
    entry = _entry(f'inputs.{name}', value, ('topic', 'field', 'unit', 'scale', 'center'))
    unit = entry.get('unit')
    if unit not in INPUT_UNITS:
        raise _error(f'inputs.{name}.unit must be one of {", ".join(INPUT_UNITS)} (a '
                     'swashplate angle or a servo output)')
    factor = INPUT_UNITS[unit]
    if factor is None and 'scale' not in entry:
        raise _error(f'inputs.{name}: a {unit} input needs scale, its angle per unit [rad]')
    scale = _number(f'inputs.{name}.scale', entry.get('scale'), 1.0) * (factor or 1.0)
    if scale == 0.0:
        raise _error(f'inputs.{name}.scale must not be 0')
    return (_text(f'inputs.{name}.topic', entry.get('topic')),
            _text(f'inputs.{name}.field', entry.get('field')), scale,
            _number(f'inputs.{name}.center', entry.get('center'), 0.0))


def _state(group: str, value) -> tuple:
    entry = _entry(group, value, ('topic', 'fields', 'unit', 'frame'))
    units = STATE_UNITS[group]
    unit = entry.get('unit')
    if unit not in units:
        raise _error(f'{group}.unit must be one of {", ".join(units)}, not a unit of another '
                     'quantity')
    fields = entry.get('fields')
    count = 4 if unit == 'quaternion' else 3
    if not isinstance(fields, list) or len(fields) != count:
        raise _error(f'{group}.fields must list {count} field names')
    frame = entry.get('frame', 'ned' if group != 'rates' else 'body')
    allowed = ('ned', 'body') if group == 'velocity' else (('body',) if group == 'rates' else ('ned',))
    if frame not in allowed:
        raise _error(f'{group}.frame must be one of {", ".join(allowed)}')
    return (_text(f'{group}.topic', entry.get('topic')),
            tuple(_text(f'{group}.fields', f) for f in fields), units[unit], unit, frame)


def parse(doc) -> Mapping:
    """The checked mapping of a parsed YAML document."""
    doc = _entry('the document', doc, ('inputs', 'rates', 'attitude', 'velocity', 'position',
                                       'topics'))
    topics = _entry('topics', doc.get('topics') or {}, ROLES)
    by_role = {role: _text(f'topics.{role}', name) for role, name in topics.items()}
    if 'inputs' not in doc:
        return Mapping({}, {}, by_role)
    inputs = _entry('inputs', doc['inputs'], INPUTS)
    missing = [n for n in INPUTS if n not in inputs]
    if missing:
        raise _error(f'inputs lacks {", ".join(missing)}')
    states = {}
    for group in REQUIRED + ('position',):
        if group in doc:
            states[group] = _state(group, doc[group])
        elif group in REQUIRED:
            raise _error(f'no {group}: the identification needs rates, attitude and velocity')
    return Mapping({n: _input(n, inputs[n]) for n in INPUTS}, states, by_role)


def load(path) -> Mapping:
    """The mapping in the YAML file at ``path``."""
    try:
        data = strict_yaml.read_limited(path, MAX_MAPPING_BYTES)
        return parse(strict_yaml.parse(data))
    except OSError as err:
        raise _error(f'cannot read {path}: {err.strerror or err}') from None
    except strict_yaml.StrictYAMLError as err:
        raise _error(f'{err}') from None


def _column(tables, topic: str, name: str, source: str) -> tuple:
    table = tables.get(topic)
    if table is None or not len(table.get('__time__', ())):
        raise _error(f'{source} has no {topic!r} messages')
    if name not in table:
        raise _error(f'{source}: {topic!r} has no field {name!r}')
    values = np.asarray(table[name], dtype=float)
    time = np.asarray(table['__time__'], dtype=float)
    good = np.isfinite(values) & np.isfinite(time)
    if good.sum() < 2:
        raise _error(f'{source}: {topic}.{name} has fewer than two finite samples')
    order = np.argsort(time[good], kind='stable')
    return time[good][order], values[good][order]


def _group(tables, spec, at, source: str) -> np.ndarray:
    topic, names, factor, _, _ = spec
    columns = []
    for name in names:
        time, values = _column(tables, topic, name, source)
        columns.append(np.interp(at, time, values))
    return np.column_stack(columns) * factor


def apply(spec: Mapping, tables: dict, source: str) -> FlightLog:
    """The FlightLog of a log's ``tables`` (topic -> field -> samples, ``__time__`` [s])."""
    rates_topic, rate_fields, factor, _, _ = spec.states['rates']
    time, _ = _column(tables, rates_topic, rate_fields[0], source)
    rates = _group(tables, spec.states['rates'], time, source)
    attitude_spec = spec.states['attitude']
    if attitude_spec[3] == 'quaternion':
        q = _group(tables, attitude_spec, time, source)
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        euler = np.array([euler_from_quaternion(*row) for row in q])
    else:
        topic, names, factor, _, _ = attitude_spec
        columns = []
        for name in names:
            t, values = _column(tables, topic, name, source)
            columns.append(np.interp(time, t, np.unwrap(values * factor)))
        euler = np.column_stack(columns)
    velocity = _group(tables, spec.states['velocity'], time, source)
    if spec.states['velocity'][4] == 'ned':
        velocity = np.array([np.asarray(dcm_from_euler(*e)).T @ v for e, v in zip(euler, velocity)])
    position = (_group(tables, spec.states['position'], time, source)
                if 'position' in spec.states else np.zeros((len(time), 3)))
    first_topic, first_field, _, _ = spec.inputs[INPUTS[0]]
    input_time, _ = _column(tables, first_topic, first_field, source)
    inputs = []
    for name in INPUTS:
        topic, field_name, scale, center = spec.inputs[name]
        t, values = _column(tables, topic, field_name, source)
        inputs.append(np.interp(input_time, t, scale * (values - center)))
    sticks = np.column_stack(inputs)
    states = np.hstack([velocity, rates, euler])
    return FlightLog(time, states, position, input_time, sticks, None,
                     {topic: len(t.get('__time__', ())) for topic, t in tables.items()},
                     actuator_time=input_time.copy(), actuators=sticks.copy())
