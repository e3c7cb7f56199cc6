"""Linear models in the formats a control engineer loads: JSON, .npz, MATLAB .mat, python-control.

All carry A, B, the state and input names and units, the trim state and inputs and
the form (full, longitudinal, lateral, quasi_static), and, when the model has it, the
disturbance matrix E (key ``E``) with ``disturbance_names`` and ``disturbance_units``.
SI units, radians.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import scipy.io

FORMATS = ('.json', '.npz', '.mat')


def linear_record(lin, ok: bool = True, message: str = '') -> dict:
    """JSON-ready dict of a linear model (A and B as lists of rows)."""
    record = {'ok': ok, 'message': message, 'form': lin.form,
              'state_names': list(lin.state_names), 'state_units': list(lin.state_units),
              'input_names': list(lin.input_names), 'input_units': list(lin.input_units),
              'A': lin.a.tolist(), 'B': lin.b.tolist(),
              'x_trim': lin.x_trim.tolist(), 'u_trim': lin.u_trim.tolist()}
    if getattr(lin, 'e', None) is not None:
        record.update({'E': lin.e.tolist(), 'disturbance_names': list(lin.disturbance_names),
                       'disturbance_units': list(lin.disturbance_units)})
    return record


def save(lin, path, message: str = '') -> Path:
    """Write ``lin`` to ``path``; the suffix (.json, .npz or .mat) picks the format."""
    path = Path(path)
    record = linear_record(lin, True, message)
    arrays = {'A': lin.a, 'B': lin.b, 'x_trim': lin.x_trim, 'u_trim': lin.u_trim,
              'state_names': np.array(lin.state_names), 'input_names': np.array(lin.input_names),
              'state_units': np.array(lin.state_units), 'input_units': np.array(lin.input_units),
              'form': np.array(lin.form), 'message': np.array(message)}
    if getattr(lin, 'e', None) is not None:
        arrays.update({'E': lin.e, 'disturbance_names': np.array(lin.disturbance_names),
                       'disturbance_units': np.array(lin.disturbance_units)})
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == '.json':
        path.write_text(json.dumps(record, indent=2) + '\n')
    elif path.suffix == '.npz':
        np.savez(path, **arrays)
    elif path.suffix == '.mat':
        cells = {key: (np.array(value, dtype=object) if key.endswith('names') or key.endswith('units')
                       else value) for key, value in arrays.items()}
        scipy.io.savemat(path, cells)
    else:
        raise ValueError(f'unknown format {path.suffix!r}: use one of {", ".join(FORMATS)}')
    return path


def to_statespace(lin):
    """A python-control ``StateSpace`` (outputs = states) with named states and inputs.

    Raises ImportError with a hint when python-control is not installed.
    """
    try:
        import control
    except ImportError as err:
        raise ImportError('python-control is not installed (pip install control)') from err
    n = lin.a.shape[0]
    return control.ss(lin.a, lin.b, np.eye(n), np.zeros((n, lin.b.shape[1])),
                      states=list(lin.state_names), inputs=list(lin.input_names),
                      outputs=list(lin.state_names), name=f'xcell_{lin.form}')
