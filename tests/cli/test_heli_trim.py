"""`heli trim` end to end: JSON keys, units, exit codes (issue 3)."""
import json
import math
import subprocess

import pytest

from conftest import ROOT

HELI = ROOT / '.venv' / 'bin' / 'heli'
KEYS = ('ok', 'message', 'T_MR', 'C_T_MR', 'Q_MR', 'C_Q_MR', 'w_i_MR', 'theta0_MR', 'T_TR',
        'C_T_TR', 'Q_TR', 'C_Q_TR', 'v_i_TR', 'theta0_TR', 'a1s', 'b1s', 'delta_coll',
        'delta_ped', 'delta_lat', 'delta_long', 'phi', 'theta', 'u', 'v', 'w', 'residuals')


def heli(*args):
    return subprocess.run([str(HELI), *args], capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize('args', [
    ('--params', 'paper'),
    ('--params', 'paper', '--u', '16.5557', '--v', '0.7456', '--w', '0.2585'),
    ('--speed', '10', '--climb', '3', '--turn-rate', '10'),
])
def test_trim_json_has_the_contract_keys(args):
    run = heli('trim', *args, '--json')
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    assert all(key in record for key in KEYS)
    assert record['ok'] is True
    assert max(abs(v) for v in record['residuals'].values()) < 1e-9
    # SI and radians: hover thrust of an 8.2 kg helicopter is ~80 N, angles well below 1 rad
    assert 70 < record['T_MR'] < 100 and abs(record['phi']) < 0.5


def test_forward_flight_condition_is_honoured():
    record = json.loads(heli('trim', '--params', 'paper', '--u', '16.5557', '--v', '0.7456',
                             '--w', '0.2585', '--json').stdout)
    assert (record['u'], record['v'], record['w']) == (16.5557, 0.7456, 0.2585)


def test_turn_rate_is_taken_in_degrees_per_second():
    record = json.loads(heli('trim', '--speed', '10', '--turn-rate', '10', '--json').stdout)
    body_rate = math.sqrt(record['p'] ** 2 + record['q'] ** 2 + record['r'] ** 2)
    assert body_rate == pytest.approx(math.radians(10.0), rel=1e-9)


def test_unreachable_trim_exits_1_with_reason():
    run = heli('trim', '--speed', '40', '--json')
    assert run.returncode == 1
    record = json.loads(run.stdout)
    assert record['ok'] is False and 'no trim' in record['message']


def test_bad_parameter_set_exits_2():
    run = heli('trim', '--params', 'nowhere')
    assert run.returncode == 2 and 'not found' in run.stderr


def test_paper_report_regenerates(tmp_path):
    out = tmp_path / 'report.md'
    assert heli('paper-report', '--out', str(out)).returncode == 0
    text = out.read_text()
    assert 'Hover, eqs. (22)-(25)' in text and '| T_MR | 81.616 |' in text
