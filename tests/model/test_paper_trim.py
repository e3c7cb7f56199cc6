"""The paper parameter set against the paper's published trim, eqs. (22)-(30).

Reference values are the paper's (heli_tools.reports.paper_trim.PAPER_*), not
model output. Tolerances are per quantity: 0.6 % where the model reproduces the
paper up to its vertical-balance slip (docs/paper-comparison.md), wider where the
report explains a larger, understood difference.
"""
import pytest

from heli_tools.reports.paper_trim import EXPLAIN_ABOVE, compare

HOVER_TOL = {key: 0.006 for key in ('T_MR', 'C_T_MR', 'Q_MR', 'C_Q_MR', 'w_i_MR', 'theta0_MR',
                                     'T_TR', 'C_T_TR', 'Q_TR', 'C_Q_TR', 'v_i_TR', 'theta0_TR',
                                     'b1s', 'delta_lat', 'phi')}
# a1s, delta_long, theta: tail-rotor torque balance, 22 % (explained)
HOVER_TOL.update({'a1s': 0.25, 'delta_long': 0.25, 'theta': 0.25})
FORWARD_TOL = {'b1s': 0.005, 'theta': 0.005, 'phi': 0.005, 'delta_long': 0.01,
               'Q_MR': 0.01, 'C_Q_MR': 0.01, 'T_TR': 0.01, 'C_T_TR': 0.01, 'Q_TR': 0.01,
               'C_Q_TR': 0.01, 'v_i_TR': 0.01, 'theta0_TR': 0.01, 'a1s': 0.03,
               # vertical balance slip of the paper (3.3 %) and lateral speed flapping (15 %)
               'T_MR': 0.04, 'C_T_MR': 0.04, 'w_i_MR': 0.04, 'theta0_MR': 0.04, 'delta_lat': 0.16}


@pytest.fixture(scope='module')
def comparison():
    return compare('paper')


@pytest.mark.parametrize('case, tolerances', [('hover', HOVER_TOL), ('forward', FORWARD_TOL)])
def test_paper_trim_reproduced_within_stated_tolerances(comparison, case, tolerances):
    data = comparison[case]
    assert data['ok'], data['message']
    assert data['max_residual'] < 1e-9
    rows = {key: (ref, value, rel) for key, ref, value, rel, _ in data['rows']}
    assert set(rows) == set(tolerances)
    for key, tol in tolerances.items():
        ref, value, rel = rows[key]
        assert abs(rel) <= tol, f'{case} {key}: model {value:.6g} vs paper {ref:.6g} ({100 * rel:+.2f} %)'


def test_every_difference_above_half_a_percent_is_explained(comparison):
    for case, data in comparison.items():
        for key, _, _, rel, note in data['rows']:
            if abs(rel) > EXPLAIN_ABOVE:
                assert note, f'{case} {key} differs by {100 * rel:+.2f} % without explanation'
