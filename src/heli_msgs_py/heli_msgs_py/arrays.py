"""Row-major matrices in messages <-> numpy arrays, with dimension checks."""
from __future__ import annotations

import numpy as np


def to_flat(matrix) -> list:
    """A 2-D array as a row-major list of floats (for float64[] fields)."""
    matrix = np.asarray(matrix, dtype=float)
    if matrix.ndim != 2:
        raise ValueError(f'expected a 2-D matrix, got shape {matrix.shape}')
    return matrix.ravel(order='C').tolist()


def from_flat(values, rows: int, cols: int) -> np.ndarray:
    """A row-major float64[] field as a (rows, cols) array; ValueError on a length mismatch."""
    flat = np.asarray(values, dtype=float)
    if flat.size != rows * cols:
        raise ValueError(f'expected {rows} x {cols} = {rows * cols} values, got {flat.size}')
    return flat.reshape(rows, cols)
