"""heli_msgs/FlightCondition <-> plain fields (SI units, radians, paper axes)."""
from __future__ import annotations

import math

#: FlightCondition.kind constants by name, as in the message definition.
KINDS = {0: 'hover', 1: 'body_velocity', 2: 'airspeed', 3: 'ground_velocity'}


def number_fields(msg) -> tuple:
    """Names of the float64 fields of a FlightCondition message, in definition order
    (the .msg file is their one definition)."""
    return tuple(name for name, kind in msg.get_fields_and_field_types().items()
                 if kind == 'double')


def condition_fields(msg) -> dict:
    """The fields of a FlightCondition message as a dict with ``kind`` by name.

    Raises ValueError for an unknown kind or a non-finite number, naming the field.
    """
    if msg.kind not in KINDS:
        raise ValueError(f'FlightCondition.kind must be one of {sorted(KINDS)} '
                         f'({", ".join(KINDS.values())}), got {msg.kind}')
    fields: dict[str, str | float] = {'kind': KINDS[msg.kind]}
    for name in number_fields(msg):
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
    allowed = number_fields(msg)
    for name, value in values.items():
        if name not in allowed and name != 'parameter_set':
            raise ValueError(f'FlightCondition has no field {name!r}')
        setattr(msg, name, value if name == 'parameter_set' else float(value))
    return msg
