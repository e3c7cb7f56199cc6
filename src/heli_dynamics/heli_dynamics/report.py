"""Trim results as plain dictionaries: the JSON of ``heli trim`` and the paper report."""
from __future__ import annotations

import math

from . import labels
from .trim import TrimResult


def trim_record(result: TrimResult) -> dict:
    """SI/radian dictionary of a trim: ``ok``, ``message``, rotor quantities, states,
    inputs and ``residuals`` (NaN values become None so the JSON stays valid)."""
    def clean(value):
        value = float(value)
        return value if math.isfinite(value) else None

    record = {'ok': bool(result.success), 'message': result.message}
    record.update({key: clean(value) for key, value in result.quantities.items()})
    for name in labels.STATES:
        record[name] = clean(result.state[labels.STATES.index(name)])
    for i, name in enumerate(labels.INPUTS):
        record[name] = clean(result.inputs[i])
    record['residuals'] = {key: clean(value) for key, value in result.residuals.items()}
    record['evaluations'] = result.evaluations
    record['vortex_ring_state'] = bool(result.vortex_ring)
    return record
