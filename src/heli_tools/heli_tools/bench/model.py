"""Benchmarks of the model: derivative, RK4 step, fixed-step runs, hover trim, and the
same-run comparison with JSBSim's AH-1S (:mod:`.bench_jsbsim`, when installed)."""
from __future__ import annotations

import resource
import statistics
import time

import numpy as np

from heli_dynamics import jit
from heli_dynamics.air import sample_air
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel, flight_fixed_step_run, flight_rk4, quaternion_rk4, still_air
from heli_dynamics.params import load_params
from heli_dynamics.simulator import Simulator
from heli_dynamics.states import quaternion_state
from heli_dynamics.trim import find_trim

from . import jsbsim as bench_jsbsim

#: The sim's default physics step [s] (200 Hz) and the length of the fixed-step runs [s].
PHYSICS_DT, FLIGHT_SECONDS = 0.005, 10.0
#: The turbulent runs: moderate Dryden turbulence (sigma_w [m/s]) in a steady wind [m/s],
#: hovering 5 m above the ground (the ground effect evaluated every step), seeded; the
#: open-loop flight stays airborne for the 10 s.
TURBULENCE_SIGMA, TURBULENCE_WIND, TURBULENCE_HEIGHT, TURBULENCE_SEED = 1.543, 5.0, 5.0, 1


@jit.hot
def turbulent_run(p, x0, inputs, air, dt, steps, noise, sigma_w, wind, span):
    """``steps`` RK4 steps of the vehicle (the inflow warm-started) with the air sampled
    each step as the simulator does (steady wind from the north, Dryden turbulence from
    the rows of ``noise``), inputs held."""
    x = x0.copy()
    dryden = np.zeros(8)
    record = np.zeros(16)
    inflow = np.full(2, np.nan)
    for k in range(steps):
        sample_air(x, wind, 0.0, False, dryden, noise[k], dt, sigma_w, span, p.field_elevation,
                   p.temperature_offset, air, record)
        x = flight_rk4(p, x, inputs, (air, inflow), dt)
    return x


def median_time(func, repeats: int, inner: int) -> float:
    """Median over ``repeats`` of the mean time of ``inner`` calls [s]."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            func()
        samples.append((time.perf_counter() - start) / inner)
    return statistics.median(samples)


def _rate(func, steps: int, repeats: int) -> float:
    """Median steps per second of ``func()``, which runs ``steps`` steps."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        samples.append(steps / (time.perf_counter() - start))
    return statistics.median(samples)


def run(params_source='gavrilets', repeats: int = 7) -> dict:
    """The model's figures, with JSBSim's when it is installed (see the README)."""
    model = XCellModel(load_params(params_source))
    x, u = find_trim(model, FlightCondition.hover())
    rng = np.random.default_rng(0)
    x = x + 0.01 * rng.standard_normal(x.shape)
    xq = quaternion_state(x, 0.0)
    u = np.asarray(u, dtype=float)
    p = model.hot_params
    steps = int(round(FLIGHT_SECONDS / PHYSICS_DT))
    sim = Simulator(model, PHYSICS_DT)
    sim.reset(FlightCondition.hover(), 50.0)
    hover = sim.state.copy()
    air = still_air(0.0, model.params.rho)   # calm air over the ground plane, as the sim's
    quaternion_rk4(p, xq, u, air, PHYSICS_DT)   # compiled (or loaded) outside the timing
    flight_fixed_step_run(p, hover, sim.inputs, (air, np.full(2, np.nan)), PHYSICS_DT, 1)

    def simulator_run():
        sim.reset(FlightCondition.hover(), 50.0)
        sim.step(steps)

    turbulent = Simulator(model, PHYSICS_DT)
    turbulent.air.configure({'wind_speed': TURBULENCE_WIND, 'wind_from_deg': 0.0,
                             'wind_profile': 'constant', 'turbulence': 'moderate',
                             'turbulence_sigma': TURBULENCE_SIGMA,
                             'turbulence_seed': TURBULENCE_SEED})
    turbulent.reset(FlightCondition.hover(), TURBULENCE_HEIGHT)
    low_hover = turbulent.state.copy()
    noise = np.random.default_rng(TURBULENCE_SEED).standard_normal((steps, 6))
    span = 2.0 * model.params.R_mr
    turbulent_run(p, low_hover, turbulent.inputs, air, PHYSICS_DT, 1, noise, TURBULENCE_SIGMA,
                  TURBULENCE_WIND, span)

    def simulator_turbulent_run():
        turbulent.reset(FlightCondition.hover(), TURBULENCE_HEIGHT)
        turbulent.step(steps)

    figures = {
        'model_rhs_us': 1e6 * median_time(lambda: model.derivatives(x, u), repeats, 2000),
        'model_rhs_quaternion_us': 1e6 * median_time(
            lambda: model.derivatives_quaternion(xq, u), repeats, 2000),
        'rk4_step_us': 1e6 * median_time(
            lambda: quaternion_rk4(p, xq, u, air, PHYSICS_DT), repeats, 2000),
        'model_steps_per_s': _rate(lambda: flight_fixed_step_run(
            p, hover, sim.inputs, (air, np.full(2, np.nan)), PHYSICS_DT, steps), steps, repeats),
        'simulator_steps_per_s': _rate(simulator_run, steps, repeats),
        'model_steps_per_s_turbulence': _rate(lambda: turbulent_run(
            p, low_hover, turbulent.inputs, air, PHYSICS_DT, steps, noise, TURBULENCE_SIGMA,
            TURBULENCE_WIND, span), steps, repeats),
        'simulator_steps_per_s_turbulence': _rate(simulator_turbulent_run, steps, repeats),
        'physics_dt_s': PHYSICS_DT,
        'trim_ms': 1e3 * median_time(lambda: find_trim(model, FlightCondition.hover()), repeats, 20),
        'compiled': jit.ENABLED,
        'params': params_source,
        'repeats': repeats,
    }
    figures.update(jsbsim_figures(figures, repeats))
    return figures


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far [MB]."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def jsbsim_figures(figures: dict, repeats: int) -> dict:
    """JSBSim's step rate and the ratios of the model's to it (None without jsbsim)."""
    if not bench_jsbsim.available():
        return {'jsbsim_steps_per_s': None, 'jsbsim_step_ratio': None,
                'jsbsim_step_ratio_turbulence': None,
                'jsbsim_note': 'jsbsim not installed: scripts/bench installs the extra'}
    out = bench_jsbsim.steps_per_second(repeats)
    out['jsbsim_step_ratio'] = figures['model_steps_per_s'] / out['jsbsim_steps_per_s']
    out['jsbsim_step_ratio_simulator'] = (figures['simulator_steps_per_s']
                                          / out['jsbsim_steps_per_s'])
    # both in moderate turbulence (JSBSim's MIL-spec Dryden, severity 4, 30 kt at 20 ft)
    out['jsbsim_step_ratio_turbulence'] = (figures['model_steps_per_s_turbulence']
                                           / out['jsbsim_steps_per_s_turbulence'])
    out['jsbsim_step_ratio_simulator_turbulence'] = (figures['simulator_steps_per_s_turbulence']
                                                     / out['jsbsim_steps_per_s_turbulence'])
    # sim seconds per wall second, which counts the two step sizes
    out['jsbsim_realtime_ratio'] = (figures['model_steps_per_s'] * figures['physics_dt_s']
                                    / (out['jsbsim_steps_per_s'] * out['jsbsim_dt_s']))
    return out
