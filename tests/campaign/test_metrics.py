"""Campaign metrics on records built by hand, where each value is known in closed form."""
import math

import numpy as np
import pytest

from heli_control.campaign.metrics import flight_metrics
from heli_control.closed_loop import COLUMN, RECORD, FlightResult, Setpoint

DT = 0.02


def _result(time, north, target_north, outcome='completed', saturated=None, phi=None):
    record = np.zeros((len(time), len(RECORD)))
    record[:, COLUMN['time']] = time
    record[:, COLUMN['north']] = north
    record[:, COLUMN['target_north']] = target_north
    record[:, COLUMN['saturated']] = 0.0 if saturated is None else saturated
    record[:, COLUMN['phi']] = 0.0 if phi is None else phi
    return FlightResult(record, outcome, float(time[-1] + DT), np.zeros(14), np.zeros(4))


def test_a_step_response_gives_its_overshoot_settling_and_hold_error():
    # a 0.1 sin(t) m wander about the target until 10 s, then a 2 m step answered by
    # 2 - 2 exp(-t) cos(2t), which overshoots; each expected value is taken from the samples
    time = np.arange(0.0, 30.0, DT)
    after = np.maximum(time - 10.0, 0.0)
    north = np.where(time < 10.0, 0.1 * np.sin(time),
                     2.0 - 2.0 * np.exp(-after) * np.cos(2.0 * after))
    target = np.where(time < 10.0, 0.0, 2.0)
    metrics = flight_metrics(_result(time, north, target), (Setpoint(10.0, (2.0, 0, 0)),),
                             (2.0, 10.0), 0.05, DT)
    hold = (time >= 2.0) & (time < 10.0)
    assert metrics['hold_error_max'] == pytest.approx(np.abs(0.1 * np.sin(time[hold])).max())
    assert metrics['hold_error_rms'] == pytest.approx(
        math.sqrt(np.mean((0.1 * np.sin(time[hold])) ** 2)))
    past = north[time >= 10.0] - 2.0
    assert metrics['overshoot'] == pytest.approx(past.max() / 2.0)
    # settles once 2 exp(-t) |cos 2t| stays below 0.05: the last sample outside the band
    outside = np.flatnonzero(np.abs(past) > 0.05)
    assert metrics['settling_time'] == pytest.approx(time[time >= 10.0][outside[-1] + 1] - 10.0)
    assert 3.0 < metrics['settling_time'] < 4.0     # 2 e^-t = 0.05 at t = 3.7 s
    assert metrics['saturation_time'] == 0.0


def test_saturation_tilt_and_a_flight_cut_short():
    time = np.arange(0.0, 4.0, DT)
    saturated = (time >= 1.0) & (time < 1.5)
    phi = np.where(time < 2.0, 0.0, 0.3)
    target = np.where(time >= 3.0, 1.0, 0.0)
    metrics = flight_metrics(_result(time, 0 * time, target, 'ground_strike', saturated, phi),
                             (Setpoint(3.0, (1.0, 0, 0)),), (0.0, 10.0), 0.1, DT)
    assert metrics['saturation_time'] == pytest.approx(0.5)
    assert metrics['max_tilt'] == pytest.approx(0.3)
    # the flight ended at 4 s, before the hold window's end and before settling
    assert math.isnan(metrics['hold_error_max'])
    assert metrics['settling_time'] == math.inf
    assert metrics['end_time'] == pytest.approx(4.0)


def test_no_step_means_no_step_metrics():
    time = np.arange(0.0, 5.0, DT)
    metrics = flight_metrics(_result(time, 0.01 + 0 * time, 0 * time), (), (0.0, 5.0), 0.1, DT)
    assert math.isnan(metrics['settling_time']) and math.isnan(metrics['overshoot'])
    assert metrics['hold_error_max'] == pytest.approx(0.01)
