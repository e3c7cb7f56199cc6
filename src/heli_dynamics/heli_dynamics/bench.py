"""Micro-benchmarks of the model: one derivative evaluation and one hover trim."""
from __future__ import annotations

import statistics
import time

import numpy as np

from .condition import FlightCondition
from .model import XCellModel
from .params import load_params
from .trim import find_trim


def median_time(func, repeats: int, inner: int) -> float:
    """Median over ``repeats`` of the mean time of ``inner`` calls [s]."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            func()
        samples.append((time.perf_counter() - start) / inner)
    return statistics.median(samples)


def run(params_source='gavrilets', repeats: int = 7) -> dict:
    """Figures ``model_rhs_us`` (Euler and quaternion layouts) and ``trim_ms`` (hover)."""
    model = XCellModel(load_params(params_source))
    x, u = find_trim(model, FlightCondition.hover())
    rng = np.random.default_rng(0)
    x = x + 0.01 * rng.standard_normal(x.shape)
    xq = np.concatenate([x[:6], [1.0, 0.0, 0.0, 0.0], x[9:]])
    return {
        'model_rhs_us': 1e6 * median_time(lambda: model.derivatives(x, u), repeats, 2000),
        'model_rhs_quaternion_us': 1e6 * median_time(
            lambda: model.derivatives_quaternion(xq, u), repeats, 2000),
        'trim_ms': 1e3 * median_time(lambda: find_trim(model, FlightCondition.hover()), repeats, 20),
        'params': params_source,
        'repeats': repeats,
    }
