"""A campaign flown on the navigation filter's estimate (issue 40: ``controller.navigation:
estimate``) beside the same campaign on the truth, on a real Dask cluster.

Bounds, each with its reason:
* every run completes, on the estimate as on the truth;
* the estimate's error: each run within 3.9 m (three sigma of the drifts the filter cannot
  see: the fixes' 0.7 m per horizontal axis and the barometer's 1 m, docs/navigation.md),
  and the RMS over the runs within 2.1 m (1.5 times their 1.4-m sigma);
* the hold on the truth, flown on the estimate: at most the estimate's error plus 0.5 m
  (the triangle inequality: truth to target is at most truth to estimate plus estimate to
  target, and the hold keeps its estimate within the truth-flown hold's error of the
  target, 0.2-0.3 m in light turbulence, with margin);
* the campaign on the truth holds better than on the estimate (its RMS hold error over the
  runs is smaller), and leaves the estimate's metrics NaN.
"""
import math

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

from heli_control.campaign.checks import SpecError
from heli_control.campaign.spec import load
from heli_tools.campaign.runner import run_campaign

RUNS = 6
SPEC = {'name': 'on-the-estimate', 'runs': RUNS, 'seed': 11,
        'uncertain': {'wind_speed': {'distribution': 'uniform', 'low': 0.0, 'high': 2.0}},
        'flight': {'duration': 20.0, 'setpoints': [], 'hold_window': [5.0, 20.0]},
        'air': {'turbulence': 'light'},
        'controller': {'type': 'lqr_hold', 'navigation': 'estimate'}}


def _run(folder, **controller):
    folder.mkdir()
    path = folder / 'spec.yaml'
    path.write_text(yaml.safe_dump({**SPEC, 'controller': {**SPEC['controller'], **controller}}))
    outcome = run_campaign(load(path), folder / 'out', workers=1, progress=False)
    return pq.read_table(outcome.results).to_pandas()


def test_the_hold_flown_on_the_estimate_is_within_the_estimates_error(tmp_path):
    estimate = _run(tmp_path / 'estimate')
    truth = _run(tmp_path / 'truth', navigation='truth')
    print(estimate[['run', 'hold_error_rms', 'hold_error_max', 'estimate_error_rms',
                    'estimate_error_max']].round(3).to_string())
    assert (estimate.outcome == 'completed').all() and (truth.outcome == 'completed').all()
    assert (estimate.estimate_error_max <= 3.9).all()
    assert math.sqrt(np.mean(estimate.estimate_error_rms ** 2)) <= 2.1
    assert (estimate.hold_error_max <= estimate.estimate_error_max + 0.5).all()
    assert np.mean(truth.hold_error_rms ** 2) < np.mean(estimate.hold_error_rms ** 2)
    assert truth.estimate_error_rms.isna().all()


def test_the_estimate_needs_a_controller(tmp_path):
    path = tmp_path / 'spec.yaml'
    path.write_text(yaml.safe_dump({**SPEC, 'controller': {'type': 'open_loop',
                                                           'navigation': 'estimate'}}))
    with pytest.raises(SpecError, match='needs a controller'):
        load(path)
    path.write_text(yaml.safe_dump({**SPEC, 'controller': {'navigation': 'kalman'}}))
    with pytest.raises(SpecError, match='controller.navigation'):
        load(path)
    for outage, says in (([5.0, 10.0], 'needs controller.navigation: estimate'),):
        path.write_text(yaml.safe_dump({**SPEC, 'controller': {'gps_outage': outage}}))
        with pytest.raises(SpecError, match=says):
            load(path)
    for outage, says in (([10.0, 5.0], 'start must be before end'), ([1.0], r'\[start, end\]'),
                         ([0.0, 1e9], 'controller.gps_outage'), ('soon', r'\[start, end\]')):
        path.write_text(yaml.safe_dump({**SPEC, 'controller': {'navigation': 'estimate',
                                                               'gps_outage': outage}}))
        with pytest.raises(SpecError, match=says):
            load(path)


def test_a_campaign_flies_through_a_gnss_outage_on_the_estimate(tmp_path):
    """A 5-s outage in the hold window: the estimate dead-reckons; every run completes and
    its hold stays within the estimate's error plus the hold's own (the bound above)."""
    table = _run(tmp_path / 'outage', gps_outage=[8.0, 13.0])
    assert (table.outcome == 'completed').all()
    assert (table.hold_error_max <= table.estimate_error_max + 0.5).all()
