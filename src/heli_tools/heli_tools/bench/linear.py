"""Benchmarks of the linear tools on top of the model's: linearization, modes, sweep."""
from __future__ import annotations

import time

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import linearize
from heli_linearizer.modes import modes_of
from heli_linearizer.sweep import DEFAULT_SPEEDS, sweep

from . import model as model_bench


def run(params_source='gavrilets', repeats: int = 7) -> dict:
    """The model figures plus ``linearize_ms`` and ``modes_ms`` (hover, full 11-state model),
    ``sweep_s`` (the default 41-point sweep with trim, linearization and modes) and
    ``peak_rss_mb`` (this process, after all of them)."""
    figures = model_bench.run(params_source, repeats)
    model = XCellModel(load_params(params_source))
    trim = find_trim(model, FlightCondition.hover())
    lin = linearize(model, trim)
    figures['linearize_ms'] = 1e3 * model_bench.median_time(lambda: linearize(model, trim),
                                                            repeats, 20)
    figures['modes_ms'] = 1e3 * model_bench.median_time(lambda: modes_of(lin, model.params),
                                                        repeats, 50)
    samples = []
    for _ in range(max(1, repeats // 2)):
        start = time.perf_counter()
        sweep(model, DEFAULT_SPEEDS)
        samples.append(time.perf_counter() - start)
    figures['sweep_s'] = sorted(samples)[len(samples) // 2]
    figures['sweep_points'] = len(DEFAULT_SPEEDS)
    figures['peak_rss_mb'] = model_bench.peak_rss_mb()
    return figures
