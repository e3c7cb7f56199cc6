"""Envelope sweep: trim, linearize and modal analysis over a range of airspeeds.

Each point is a steady flight condition (airspeed, climb angle, sideslip); a point
that does not trim is kept with ``ok`` false and its message. Speeds in m/s.
"""
from __future__ import annotations

import csv
import io

import numpy as np

from heli_dynamics.condition import FlightCondition
from heli_dynamics.trim import find_trim

from .linearize import linearize
from .modes import mode_record, modes_of

#: Default speeds: 0 to 20 m/s in 0.5 m/s steps (41 points).
DEFAULT_SPEEDS = tuple(np.linspace(0.0, 20.0, 41))
CSV_FIELDS = ('speed', 'ok', 'theta', 'phi', 'delta_coll', 'delta_ped', 'delta_lat', 'delta_long',
              'mode', 'real', 'imag', 'damping', 'natural_frequency', 'dominant_states')


def sweep(model, speeds=DEFAULT_SPEEDS, climb: float = 0.0, sideslip: float = 0.0) -> list[dict]:
    """One row per speed: trim summary, A, B and the modes (see :func:`mode_record`)."""
    rows = []
    for speed in speeds:
        trim = find_trim(model, FlightCondition.steady(float(speed), climb, sideslip))
        row = {'speed': float(speed), 'ok': trim.success, 'message': trim.message,
               'theta': float(trim.state[7]), 'phi': float(trim.state[6]),
               **{name: float(value) for name, value in zip(model.input_names, trim.inputs)},
               'modes': []}
        if trim.success:
            lin = linearize(model, trim)
            row['A'] = lin.a.tolist()
            row['B'] = lin.b.tolist()
            row['modes'] = [mode_record(m) for m in modes_of(lin, model.params)]
        rows.append(row)
    return rows


def to_csv(rows) -> str:
    """CSV text with one line per (speed, mode); a failed point gets one line without a mode."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=CSV_FIELDS, lineterminator='\n')
    writer.writeheader()
    for row in rows:
        base = {key: row[key] for key in CSV_FIELDS[:8]}
        if not row['modes']:
            writer.writerow(base)
        for mode in row['modes']:
            writer.writerow({**base, 'mode': mode['name'], 'real': mode['eigenvalue'][0],
                             'imag': mode['eigenvalue'][1], 'damping': mode['damping'],
                             'natural_frequency': mode['natural_frequency'],
                             'dominant_states': ' '.join(mode['dominant_states'])})
    return out.getvalue()
