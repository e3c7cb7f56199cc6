"""What the filter says on ``/diagnostics``: a level, a message and the values behind them
(ROS-free; the node puts them in a diagnostic_msgs/DiagnosticStatus).

Levels as diagnostic_msgs has them: OK while aided; WARN while aligning, dead-reckoning,
or when the last fix was refused by its gate; ERROR with no horizontal solution (no GNSS
fused for ``no_aid_timeout``) or no IMU for :data:`IMU_SILENT` of the clock. The values:
the status, the seconds since the last GNSS fusion, each measurement's latest test ratio
(innovation squared over gate squared times its variance: above 1 is rejected), the
counts of fused, rejected and replaced samples, the restarts and the samples refused
as stamped ahead of the clock, and the 1-sigma position,
velocity and attitude uncertainties."""
from __future__ import annotations

import math

import numpy as np

from .ekf import ALIGNING, DEAD_RECKONING, NO_HORIZONTAL, THETA, P, V
from .estimator import Estimator

OK, WARN, ERROR = 0, 1, 2
#: Seconds of the clock without an IMU sample after which the filter is said to be stale.
IMU_SILENT = 0.5


def health(estimator: Estimator, now: float) -> tuple:
    """(level, message, [(key, value text), ...]) of the estimator at ``now`` [s of the
    clock]."""
    nav = estimator.nav
    status = nav.status()
    level, message = OK, status
    if status in (ALIGNING, DEAD_RECKONING):
        level = WARN
    if status == DEAD_RECKONING:
        message = f'dead reckoning: no GNSS fused for {nav.time - nav.last_gnss_fused:.1f} s'
    if status == NO_HORIZONTAL:
        level, message = ERROR, (f'no horizontal solution: no GNSS fused for '
                                 f'{nav.time - nav.last_gnss_fused:.1f} s')
    if nav.ratios.get('gnss position', 0.0) > 1.0 and level < ERROR:
        level = WARN
        message += f'; the last fix refused by the gate (test ratio {nav.ratios["gnss position"]:.1f})'
    silent = now - nav.time
    if math.isfinite(nav.time) and silent > IMU_SILENT:
        level, message = ERROR, f'no IMU sample for {silent:.1f} s'
    if not math.isfinite(nav.time):
        level, message = WARN, 'waiting for the IMU'
    since = nav.time - nav.last_gnss_fused
    values = [('status', status), ('since_gnss_fused_s', f'{since:.3f}' if math.isfinite(since)
                                   else 'never'),
              ('restarts', str(estimator.restarts)),
              ('samples ahead of the clock', str(estimator.ahead))]
    values += [(f'test_ratio {name}', f'{ratio:.3f}') for name, ratio in sorted(nav.ratios.items())]
    values += [(name, str(count)) for name, count in sorted(nav.counts.items())]
    sd = np.sqrt(np.clip(np.diag(nav.covariance), 0.0, None))
    if nav.aligned:
        values += [('sigma_position_m', f'{float(np.linalg.norm(sd[P])):.3f}'),
                   ('sigma_velocity_m_s', f'{float(np.linalg.norm(sd[V])):.3f}'),
                   ('sigma_attitude_deg', f'{math.degrees(float(np.linalg.norm(sd[THETA]))):.2f}')]
    return level, message, values
