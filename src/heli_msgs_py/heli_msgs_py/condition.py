"""heli_msgs/FlightCondition <-> plain fields (SI units, radians, paper axes)."""
from __future__ import annotations

import math

#: FlightCondition.kind constants by name, as in the message definition.
KINDS = {0: 'hover', 1: 'body_velocity', 2: 'airspeed'}
FIELDS = ('u', 'v', 'w', 'airspeed', 'flight_path_angle', 'sideslip', 'turn_rate')


def condition_fields(msg) -> dict:
    """The fields of a FlightCondition message as a dict with ``kind`` by name.

    Raises ValueError for an unknown kind or a non-finite number, naming the field.
    """
    if msg.kind not in KINDS:
        raise ValueError(f'FlightCondition.kind must be one of {sorted(KINDS)} '
                         f'({", ".join(KINDS.values())}), got {msg.kind}')
    fields = {'kind': KINDS[msg.kind]}
    for name in FIELDS:
        value = float(getattr(msg, name))
        if not math.isfinite(value):
            raise ValueError(f'FlightCondition.{name} must be finite, got {value}')
        fields[name] = value
    return fields


def fill_condition(msg, kind: str, **values):
    """Set a FlightCondition message from a kind name and field values; returns it."""
    codes = {name: code for code, name in KINDS.items()}
    if kind not in codes:
        raise ValueError(f'unknown flight-condition kind {kind!r}')
    msg.kind = codes[kind]
    for name, value in values.items():
        if name not in FIELDS and name != 'parameter_set':
            raise ValueError(f'FlightCondition has no field {name!r}')
        setattr(msg, name, value if name == 'parameter_set' else float(value))
    return msg
