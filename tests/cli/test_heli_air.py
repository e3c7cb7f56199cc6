"""`heli trim` in the air and anywhere in the envelope, `heli envelope`, E in the JSON."""
import json

import numpy as np
import pytest
from test_heli_trim import heli

from heli_linearizer.linearize import DISTURBANCES


def _trim(*args):
    run = heli('trim', *args, '--json')
    return run.returncode, json.loads(run.stdout)


def test_altitude_trims_in_ground_effect_with_the_same_keys():
    code, free = _trim()
    code_low, low = _trim('--altitude', '0.5')
    assert code == code_low == 0
    assert set(free) == set(low)
    assert low['w_i_MR'] < 0.95 * free['w_i_MR']      # Cheeseman-Bennett at z = 0.95 R: -7 %
    assert '0.5 m above the ground' in low['message']


@pytest.mark.parametrize('args', [('--speed', '5', '--climb', '90'), ('--speed', '5', '--climb', '89'),
                                  ('--speed', '8', '--sideslip', '180'),
                                  ('--speed', '8', '--sideslip', '-90'),
                                  ('--v-n', '4', '--wind', '6', '--wind-from', '0')])
def test_the_issue_s_conditions_trim(args):
    code, record = _trim(*args)
    assert code == 0 and record['ok'], record['message']
    assert max(abs(v) for v in record['residuals'].values()) < 1e-9


def test_a_descent_in_the_vortex_ring_state_says_so():
    code, record = _trim('--w', '3')
    assert code == 0 and 'vortex ring state' in record['message']


def test_envelope_json_and_plot(tmp_path):
    run = heli('envelope', '--max-speed', '8', '--speed-step', '4', '--angle-step', '90',
               '--json', '--out-dir', tmp_path)
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout)
    assert len(result['speed_climb']) == 3 * 3 and len(result['speed_sideslip']) == 3 * 5
    assert all(p['ok'] == (p['reason'] in ('trimmed', 'vortex ring state'))
               for p in result['speed_climb'] + result['speed_sideslip'])
    assert result['limits']['forward'] == 8.0 and result['limits']['rearward'] == 8.0
    assert json.loads((tmp_path / 'envelope.json').read_text())['limits'] == result['limits']
    assert (tmp_path / 'envelope.png').stat().st_size > 10_000


def test_linearize_json_has_e():
    run = heli('linearize', '--speed', '6', '--json')
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    assert record['disturbance_names'] == list(DISTURBANCES)
    assert np.array(record['E']).shape == (11, 6)


@pytest.mark.parametrize('speed, unstable', [('1.0', False), ('4.0', True), ('8.0', False)])
def test_in_the_vortex_ring_unstable_is_said_only_where_the_linear_model_says_it(speed,
                                                                                 unstable):
    # Johnson's boundary flags every vertical descent from 1.0 to 8.5 m/s, but the heave
    # damping is reversed only inside N-X (about 2-6.5 m/s here): at 1 and 8 m/s Z_w < 0.
    # Before issue 25 the message said "an unstable descent" over the whole band
    code, record = _trim('--speed', speed, '--climb', '-90')
    assert code == 0 and record['vortex_ring_state']
    assert record['heave_unstable'] is unstable
    assert (record['Z_w'] > 0.0) is unstable
    assert 'vortex ring state' in record['message']
    assert ('unstable' in record['message']) is unstable
