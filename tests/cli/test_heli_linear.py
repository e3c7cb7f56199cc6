"""`heli linearize`, `modes`, `derivatives`, `sweep`: JSON contracts and exit codes (issue 4)."""
import csv
import json

import numpy as np
import pytest
from test_heli_trim import heli

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import linearize


def test_linearize_json_contract_matches_the_library():
    run = heli('linearize', '--speed', '10', '--json')
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    for key in ('ok', 'message', 'state_names', 'input_names', 'A', 'B', 'x_trim', 'u_trim'):
        assert key in record
    model = XCellModel(load_params('gavrilets'))
    lin = linearize(model, find_trim(model, FlightCondition.steady(10.0)))
    # same code path in another process: equal to the last bits of the JSON round trip
    assert np.allclose(record['A'], lin.a, rtol=1e-12, atol=1e-12)
    assert record['state_names'] == list(lin.state_names) and np.shape(record['B']) == (11, 4)


def test_modes_json_contract():
    run = heli('modes', '--params', 'paper', '--json')
    assert run.returncode == 0, run.stderr
    modes = json.loads(run.stdout)['modes']
    assert len(modes) == 7
    for mode in modes:
        assert len(mode['eigenvalue']) == 2
        for key in ('damping', 'natural_frequency', 'name', 'dominant_states'):
            assert key in mode
    assert {'heave', 'phugoid', 'pitch rotor-fuselage'} <= {m['name'] for m in modes}


def test_unreachable_trim_gives_ok_false_and_exit_1():
    run = heli('linearize', '--speed', '90', '--json')
    record = json.loads(run.stdout)
    assert run.returncode == 1 and record['ok'] is False and 'no trim' in record['message']


def test_unknown_form_is_a_usage_error():
    assert heli('linearize', '--form', 'bogus').returncode == 2


def test_linearize_writes_mat_and_npz(tmp_path):
    for suffix in ('.mat', '.npz'):
        run = heli('linearize', '--form', 'longitudinal', '--out', str(tmp_path / f'm{suffix}'))
        assert run.returncode == 0 and (tmp_path / f'm{suffix}').stat().st_size > 0


def test_derivatives_json():
    record = json.loads(heli('derivatives', '--params', 'paper', '--json').stdout)
    values = {(d['quantity'], d['variable']): d['value'] for d in record['derivatives']}
    # Table 4: dT/d(delta_coll) = 1043.6 N/rad in hover, printed to 5 digits; the trims
    # differ by 0.5 % in thrust, so 1 %
    assert values[('T_MR', 'delta_coll')] == pytest.approx(1043.6, rel=0.01)


def test_sweep_writes_table_json_and_root_locus(tmp_path):
    run = heli('sweep', '--to', '10', '--points', '3', '--out-dir', str(tmp_path))
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((tmp_path / 'sweep.csv').open()))
    assert sorted({float(r['speed']) for r in rows}) == [0.0, 5.0, 10.0]
    assert len(json.loads((tmp_path / 'sweep.json').read_text())) == 3
    assert (tmp_path / 'root-locus.png').read_bytes()[:4] == b'\x89PNG'
