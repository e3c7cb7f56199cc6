"""Compare the model's trim with the paper's published hover and forward-flight trim.

``PAPER_HOVER`` and ``PAPER_FORWARD`` are the paper's eqs. (22)-(25) and (27)-(30),
copied from the paper (published reference values, not model output). The report
lists for each quantity the paper's value, the model's value with the ``paper``
parameter set, the relative difference and, above 0.5 %, the explanation.
"""
from __future__ import annotations

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.report import trim_record
from heli_dynamics.trim import find_trim

#: Differences above this fraction need an explanation in the report.
EXPLAIN_ABOVE = 0.005

#: Eqs. (22)-(25), hover.
PAPER_HOVER = {
    'T_MR': 81.616, 'C_T_MR': 0.002256, 'Q_MR': 6.247, 'C_Q_MR': 0.0002228, 'w_i_MR': 4.582,
    'theta0_MR': 0.1047, 'T_TR': 6.8656, 'C_T_TR': 0.01329, 'Q_TR': 0.1268, 'C_Q_TR': 0.001568,
    'v_i_TR': 8.693, 'theta0_TR': 0.2412, 'a1s': 0.0014258, 'delta_long': 0.0003395,
    'b1s': 0.0074866, 'delta_lat': 0.001783, 'theta': -0.0014471, 'phi': 0.077643,
}
#: Eq. (26), the forward-flight condition (body velocities, zero rates).
PAPER_FORWARD_CONDITION = FlightCondition.body_velocity(16.5557, 0.7456, 0.2585)
#: Eqs. (27)-(30), forward flight.
PAPER_FORWARD = {
    'T_MR': 82.145, 'C_T_MR': 0.002270, 'Q_MR': 4.660, 'C_Q_MR': 0.000166, 'w_i_MR': 1.272,
    'theta0_MR': 0.0622, 'T_TR': 5.1032, 'C_T_TR': 0.00988, 'Q_TR': 0.0571, 'C_Q_TR': 0.000706,
    'v_i_TR': 3.336, 'theta0_TR': 0.1171, 'a1s': 0.00547335, 'delta_long': 0.00039302,
    'b1s': 0.00558899, 'delta_lat': 0.001613, 'theta': -0.203044, 'phi': 0.0790896,
}

_VERTICAL = ('the paper balances the main-rotor thrust against weight without the attitude factor '
             'cos(phi) cos(theta): its hover T_MR = 81.616 N is exactly m g + 0.5 rho S V_i^2 with '
             'S = 0.1 m^2 (80.415 + 1.201 N), while the model solves the full body-axis balance '
             'T = m g cos(phi) cos(theta) + fuselage download (80.172 + 1.808 N with S_z = 0.15 m^2). '
             'C_T, w_i, theta0 and Q follow T.')
_VERTICAL_FF = ('as in hover, the paper\'s thrust is not the body-axis vertical balance: at theta = '
                '-11.6 deg the weight component m g cos(phi) cos(theta) is 78.52 N, and the model adds '
                'the fuselage download and the stabilizer force (about +0.93 N together); the paper\'s '
                '82.145 N exceeds m g itself. C_T, w_i and theta0 follow T.')
_TAIL = ('the tail rotor balances the main-rotor torque, so T_TR and Q_TR follow Q_MR; the model also '
         'balances the yawing moment of the vertical fin in the tail-rotor wash (-Y_vf l_tr, '
         'about 0.019 N m in hover), which the paper leaves out (its T_TR = Q_MR / l_tr).')
_HOVER_A1S = ('in hover a1s balances the tail-rotor torque about the pitch axis (eq. 56, M_TR = -Q_TR): '
              'a1s = Q_TR / (K_beta + T h_mr) = 0.1275 / 73.27 = 0.00174 rad. The paper\'s a1s = '
              '0.0014258 implies a pitching moment of 0.104 N m, 18 % less than its own Q_TR = 0.1268 N m; '
              'the paper does not say what else it included. delta_long = a1s / A_dlon and '
              'theta = -asin(T a1s / (m g)) follow a1s.')
_FF_LAT = ('delta_lat = (b1s - lateral speed flapping) / B_dlat. The model reproduces b1s; the paper\'s '
           'delta_lat implies a speed-flapping term of -0.00119 rad, 7 times the [G15] term '
           '-2 K_mu (4 theta0/3 - lambda0) v/(Omega R) = -0.00016 rad. The paper gives no formula '
           'that would make it larger; the model keeps [G15]\'s.')
_FF_A1S = ('a1s balances the stabilizer moment in the main-rotor wake (K_lambda = 1.5); reproduced '
           'within 3 % with the printed [G15] stabilizer sign (option horizontal_fin_sign, G4). '
           'The remaining difference follows the thrust difference above.')

EXPLANATIONS = {
    'hover': {**{k: _VERTICAL for k in ('T_MR', 'C_T_MR', 'Q_MR', 'C_Q_MR', 'w_i_MR', 'theta0_MR')},
              **{k: _TAIL for k in ('T_TR', 'C_T_TR', 'Q_TR', 'C_Q_TR', 'v_i_TR', 'theta0_TR')},
              **{k: _HOVER_A1S for k in ('a1s', 'delta_long', 'theta')},
              'phi': 'phi follows T_TR (lateral balance m g sin(phi) = T_TR - T b1s).',
              'b1s': 'b1s follows T_TR (roll balance (K_beta + T h_mr) b1s = T_TR h_tr).',
              'delta_lat': 'delta_lat = b1s / B_dlat follows b1s.'},
    'forward': {**{k: _VERTICAL_FF for k in ('T_MR', 'C_T_MR', 'Q_MR', 'C_Q_MR', 'w_i_MR',
                                               'theta0_MR')},
                **{k: _TAIL for k in ('T_TR', 'C_T_TR', 'Q_TR', 'C_Q_TR', 'v_i_TR', 'theta0_TR')},
                'a1s': _FF_A1S, 'delta_long': _FF_A1S,
                'delta_lat': _FF_LAT,
                'theta': 'theta balances fuselage drag against the tilted thrust; follows T and a1s.',
                'phi': 'phi follows T_TR and the fuselage side force.',
                'b1s': 'b1s follows T_TR.'},
}


def compare(params_source='paper') -> dict:
    """Rows ``(quantity, paper, model, relative difference, explanation)`` per case."""
    model = XCellModel(load_params(params_source))
    cases = {'hover': (FlightCondition.hover(), PAPER_HOVER),
             'forward': (PAPER_FORWARD_CONDITION, PAPER_FORWARD)}
    out = {}
    for case, (condition, paper) in cases.items():
        record = trim_record(find_trim(model, condition))
        rows = []
        for key, ref in paper.items():
            value = record[key]
            rel = (value - ref) / abs(ref)
            note = EXPLANATIONS[case].get(key, '') if abs(rel) > EXPLAIN_ABOVE else ''
            rows.append((key, ref, value, rel, note))
        out[case] = {'ok': record['ok'], 'message': record['message'], 'rows': rows,
                     'max_residual': max(abs(v) for v in record['residuals'].values())}
    return out


def markdown(params_source='paper') -> str:
    """The paper-comparison report as markdown."""
    result = compare(params_source)
    titles = {'hover': 'Hover, eqs. (22)-(25)',
              'forward': 'Forward flight, eq. (26) condition, eqs. (27)-(30)'}
    lines = ['# Trim: the model against the paper', '',
             f'Generated by `heli paper-report` with parameter set `{params_source}` '
             '(docs/model.md says where each constant comes from). Relative difference = '
             '(model - paper) / |paper|; every difference above 0.5 % is explained. '
             'Angles in rad, forces in N, torques in N m, velocities in m/s.', '']
    for case, data in result.items():
        lines += [f'## {titles[case]}', '',
                  f'Trim: {data["message"]}.', '',
                  '| quantity | paper | model | difference | explanation |',
                  '|---|---:|---:|---:|---|']
        notes = {}
        for key, ref, value, rel, note in data['rows']:
            mark = ''
            if note:
                mark = notes.setdefault(note, f'[{len(notes) + 1}]')
            lines.append(f'| {key} | {ref:.6g} | {value:.6g} | {100 * rel:+.2f} % | {mark} |')
        lines.append('')
        for note, mark in notes.items():
            lines.append(f'{mark} {note}')
            lines.append('')
    return '\n'.join(lines)
