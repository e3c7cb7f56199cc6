"""Per-run metrics of a campaign: what the flight did (from its record) and where the
run's modes are (open loop at its own hover trim, and closed with the nominal gains).

All SI: m, s, rad, 1/s. A metric that cannot be taken (no step to settle, a flight that
ended before the window) is NaN; a step that never settles has settling_time inf.
"""
from __future__ import annotations

import math

import numpy as np

from ..closed_loop import COLUMN, FlightResult
from ..lqr import closed_loop_eigenvalues
from ..navigated import estimate_errors

#: Eigenvalues smaller than this [1/s] are the heading's pure integrator (psi is free at
#: trim), left out of open_loop_max_real.
INTEGRATOR = 1e-6
#: The scalar metrics: unit and meaning (the Parquet columns and the report use these).
METRICS = {
    'hold_error_max': ('m', 'largest distance from the target over the hold window'),
    'hold_error_rms': ('m', 'RMS distance from the target over the hold window'),
    'settling_time': ('s', 'from the last setpoint until the position stays within the '
                           'settle band of its target'),
    'overshoot': ('-', 'largest travel past the last setpoint along its step, over the '
                       'step size'),
    'saturation_time': ('s', 'time with a stick command clipped at its limit'),
    'max_tilt': ('rad', 'largest tilt of the body z axis from the vertical'),
    'end_time': ('s', 'when the flight ended: its duration unless it struck the ground or '
                      'diverged'),
    'open_loop_max_real': ('1/s', 'largest real part of the open-loop eigenvalues at the '
                                  "run's hover trim, the heading's zero left out (> 0: "
                                  'unstable)'),
    'stability_margin': ('1/s', "slowest decay rate of the closed loop of the nominal gains "
                                "on the run's linear model (> 0: stable)"),
    'trim_theta': ('rad', "pitch attitude of the run's hover trim"),
    'trim_phi': ('rad', "roll attitude of the run's hover trim"),
    'trim_delta_coll': ('rad', "collective of the run's hover trim"),
    'estimate_error_rms': ('m', "RMS distance of the navigation filter's position from the "
                                'truth over the hold window (controller.navigation: '
                                'estimate; else NaN)'),
    'estimate_error_max': ('m', "largest distance of the navigation filter's position from "
                                'the truth over the hold window (as estimate_error_rms)'),
    'estimate_velocity_error_rms': ('m/s', "RMS of the navigation filter's velocity error "
                                           '(3-D) over the hold window (as estimate_error_rms)'),
    'estimate_tilt_error_max': ('rad', "largest error of the navigation filter's tilt (roll "
                                       'and pitch) over the hold window'),
    'estimate_heading_error_max': ('rad', "largest error of the navigation filter's heading "
                                          'over the hold window'),
}


def _distance(result: FlightResult, rows) -> np.ndarray:
    record = result.record[rows]
    return np.linalg.norm(record[:, COLUMN['north']:COLUMN['down'] + 1]
                          - record[:, COLUMN['target_north']:COLUMN['target_down'] + 1], axis=1)


def _step_metrics(result: FlightResult, setpoints, band: float) -> tuple:
    """(settling time [s], overshoot [-]) of the last setpoint that moves the target."""
    record, time = result.record, result.column('time')
    targets = record[:, COLUMN['target_north']:COLUMN['target_down'] + 1]
    moves = [s for s in setpoints if s.time <= time[-1] + 1e-9] if len(time) else []
    if not moves:
        return math.nan, math.nan
    last = moves[-1]
    after = time >= last.time - 1e-9
    if not after.any() or after.all():
        return math.nan, math.nan
    before = targets[np.argmax(after) - 1]
    goal = targets[np.argmax(after)]
    size = float(np.linalg.norm(goal - before))
    if size == 0.0:
        return math.nan, math.nan
    error = _distance(result, after)
    outside = np.flatnonzero(error > band)
    if result.outcome != 'completed':
        settling = math.inf
    elif not len(outside):
        settling = 0.0
    elif outside[-1] + 1 < len(error):
        settling = float(time[after][outside[-1] + 1] - last.time)
    else:
        settling = math.inf
    position = record[after, COLUMN['north']:COLUMN['down'] + 1]
    past = (position - goal) @ ((goal - before) / size)
    return settling, max(float(past.max()), 0.0) / size


def flight_metrics(result: FlightResult, setpoints, hold_window, band: float,
                   control_dt: float) -> dict:
    """The flight's metrics of :data:`METRICS` (not the modal ones)."""
    time = result.column('time')
    out = {'end_time': result.end_time}
    hold = (time >= hold_window[0]) & (time < hold_window[1])
    complete_window = result.end_time >= hold_window[1]
    if hold.any() and complete_window:
        error = _distance(result, hold)
        out['hold_error_max'] = float(error.max())
        out['hold_error_rms'] = float(np.sqrt(np.mean(error ** 2)))
    else:
        out['hold_error_max'] = out['hold_error_rms'] = math.nan
    out['settling_time'], out['overshoot'] = (_step_metrics(result, setpoints, band)
                                              if len(time) else (math.nan, math.nan))
    out['saturation_time'] = float(np.sum(result.column('saturated'))) * control_dt
    tilt = np.arccos(np.clip(np.cos(result.column('phi')) * np.cos(result.column('theta')),
                             -1.0, 1.0))
    out['max_tilt'] = float(tilt.max()) if len(tilt) else math.nan
    return out


def estimate_metrics(compared: np.ndarray, hold_window) -> dict:
    """The estimate's metrics over the hold window from a flight's comparison rows
    (:func:`heli_control.navigated.estimate_errors`); NaN when the window holds none."""
    e = estimate_errors(compared, *hold_window)
    return {'estimate_error_rms': e['position'][0], 'estimate_error_max': e['position'][1],
            'estimate_velocity_error_rms': e['velocity'][0],
            'estimate_tilt_error_max': e['tilt'][1], 'estimate_heading_error_max': e['heading'][1]}


def modal_metrics(lin, design, control_dt: float) -> dict:
    """The open-loop eigenvalues of ``lin`` (the run's linear model at its hover trim, in
    the design's form) with damping and natural frequency, the closed-loop margin of the
    nominal ``design`` on it (None: open loop, NaN), and the trim attitude and collective."""
    eig = np.linalg.eigvals(lin.a)
    eig = eig[np.lexsort((eig.imag, eig.real))]
    frequency = np.abs(eig)
    damping = np.where(frequency > 0.0, -eig.real / np.where(frequency > 0, frequency, 1.0), 1.0)
    names = list(lin.state_names)
    out = {'eig_real': eig.real.tolist(), 'eig_imag': eig.imag.tolist(),
           'damping': damping.tolist(), 'frequency': frequency.tolist(),
           'open_loop_max_real': float(eig.real[frequency > INTEGRATOR].max()),
           'trim_theta': float(lin.x_trim[names.index('theta')]),
           'trim_phi': float(lin.x_trim[names.index('phi')]),
           'trim_delta_coll': float(lin.u_trim[0])}
    if design is None:
        out['stability_margin'] = math.nan
    else:
        z = closed_loop_eigenvalues(design.k, lin.a, lin.b, lin.state_names, lin.x_trim,
                                    control_dt)
        out['stability_margin'] = float(-np.log(np.abs(z)).max() / control_dt)
    return out
