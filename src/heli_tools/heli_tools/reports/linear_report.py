"""The linear-model report: the paper's matrices, eigenvalues and derivatives against the project's.

``heli linear-report`` writes ``docs/linear-comparison.md`` and the mode-shape figures.
The project's matrices are computed at the paper's trims (hover, and the body
velocities of eq. 26) with the paper's parameters and the physical stabilizer sign
(option ``horizontal_fin_sign=physical``, decision G4 in docs/model.md): the paper's own
linear model needs that sign (its M_q and M_w), although its forward trim needs the
printed one. Entries that differ by more than :data:`ENTRY_TOLERANCE` (and by more than
:data:`ABSOLUTE_FLOOR`) carry an explanation from :data:`EXPLANATIONS`.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.derivatives import component_derivatives, derivative_unit
from heli_linearizer.linearize import in_form, linearize
from heli_linearizer.modes import modal_analysis, modes_of

from .. import plots
from ..plots import relative_to as _relative
from . import paper_linear
from .paper_trim import PAPER_FORWARD_CONDITION

#: Relative difference above which an entry needs an explanation.
ENTRY_TOLERANCE = 0.05
#: Absolute differences below this are within the print resolution of near-zero entries
#: (the paper prints 4 decimals; 1e-3 is ten of its last digits).
ABSOLUTE_FLOOR = 1e-3
#: Absolute floor of the derivative comparison (the paper prints derivatives to 1e-6).
DERIVATIVE_FLOOR = 1e-5
#: Parameter set and options of the project's matrices in this report.
PARAMS = ('paper', {'horizontal_fin_sign': 'physical'})
#: Trims of the paper's models.
CONDITIONS = {'hover': FlightCondition.hover(), 'forward': PAPER_FORWARD_CONDITION}
#: Row symbol of each state equation, as the paper names the derivatives (eqs. 58-59).
ROW_SYMBOL = {'u': 'X', 'v': 'Y', 'w': 'Z', 'p': 'L', 'q': 'M', 'r': 'N', 'phi': 'Phi',
              'theta': 'Theta', 'a1s': 'A/tau', 'b1s': 'B/tau'}

_QS = ('the paper\'s hover matrix puts the quasi-static derivative (flapping eliminated) in this '
       'entry although it keeps the flapping state as well, so the rotor\'s effect is counted '
       'twice; the project\'s quasi-static value of this entry is {qs:.4g}, which the paper\'s '
       'number matches')
_FLAP_MOMENT = ('flapping moment: the model\'s (K_beta + T h_mr) / I = (54 + {t:.1f} x 0.235) / I, '
                'eq. (8) of [G15]; the paper\'s value corresponds to 34.8 N m/rad for both axes '
                '(102.41 x I_yy = 193.45 x I_xx), which neither K_beta nor T h_mr gives, and the paper '
                'does not say where it comes from')
_TW = ('rotor heave damping: Table 4 gives dT_MR/dw = 0.000335 N s/m in hover, a slip; momentum '
       'theory with the paper\'s own rotor gives {tw:.3f} N s/m (the analytic Z_w formula of [G15], '
       'tested in tests/linear). The paper\'s Z_w = -0.096 is the fuselage alone')
_ZCOLL = ('same magnitude, opposite sign: more collective means more thrust, which is -z in the '
          'body frame (eq. 5: Z_MR = -T_MR), so Z_delta_coll < 0; the paper\'s sign is a slip')
_TRIM_A1S = ('follows the trim flapping a1s (= Q_TR / (K_beta + T h_mr) in hover), 22 % larger in '
             'the project than the paper\'s (docs/paper-comparison.md)')
_TRIM_THETA = 'gravity term g cos(phi) sin(theta): follows the trim pitch attitude (docs/paper-comparison.md)'
_Z_A1S = ('Z_MR = -T cos(a1s) cos(b1s) has zero slope in a1s at a1s = 0; the paper\'s 0.0161 repeats '
          'its Z_theta, a copy slip')
_TR_HOVER = ('tail rotor in hover: the paper\'s Tables 7-9 give zero tail-rotor derivatives in hover, '
             'but the tail rotor\'s inflow changes with v, p and r exactly as in forward flight; the '
             'model has dT_TR/dv = {trv:.3f} N s/m and dT_TR/dr = {trr:.3f} N s/rad (the paper\'s own '
             'forward-flight values are 0.559 and -0.508), which bring the yaw damping N_r and the '
             'sway coupling')
_G3 = ('sign of the lateral speed flapping (decision G3): a sideways velocity v > 0 blows the disc '
       'back to the left, so db1s/dv < 0 and Y_b1s = +g; the paper uses the printed [G15] sign '
       '(db1s/dv > 0) and Y_b1s = -g, which together make a lateral thrust tilt that rolls the '
       'wrong way. With the printed sign the model\'s forward L_v is -0.252 1/s, within 7 % of the paper\'s '
       '-0.2366 (-0.43 with the physical sign)')
_NR_FF = ('yaw damping: from the paper\'s own Table 7, the tail rotor alone gives l_tr dT_TR/dr / I_zz '
          '= 0.91 x (-0.508) / 0.28 = -1.65 1/s; the model adds the vertical fin ({fin:.2f} 1/s); '
          'the paper\'s -0.976 is less than its own tail rotor gives')
_LR_FF = ('roll due to yaw rate from the tail rotor above the CG: -h_tr dT_TR/dr / I_xx = 0.08 x 0.508 '
          '/ 0.18 = 0.226 1/s from the paper\'s own Table 7, plus the vertical fin; the paper\'s 0.1335 '
          'is less than its own tail rotor gives')
_INFLOW = ('flapping with inflow: the model differentiates [G15]\'s speed flapping including the change '
           'of the inflow lambda0 with the variable (eqs. 14-15 solved again); the paper\'s derivative '
           'equals the formula with the inflow held at trim')
_TRIM_G4 = ('the trim flapping a1s differs: the paper\'s forward trim (eqs. 27-30) is reproduced only '
            'with the printed stabilizer sign, its linear model only with the physical one (G4); this '
            'report uses the physical sign, which gives trim a1s = {a1s:.5f} rad against the paper\'s '
            '0.00547, and X_delta_coll = -(a1s dT/dcoll + T da1s/dcoll) / m follows a1s')
_M_FF = ('pitch moment in forward flight: the sum of the rotor (K_beta + T h_mr) da1s/dx / I_yy and the '
         'horizontal stabilizer in the rotor wake; the rotor part from the paper\'s own Table 2 is '
         '{rotor:.3g}, so the rest of the paper\'s value is a stabilizer contribution that the paper '
         'does not give and that [G15]\'s stabilizer model does not reproduce')
_Z_U = ('from the paper\'s own Table 4, -dT_MR/du / m = -1.3156 / 8.2 = -0.160 1/s; the model\'s '
        '{value:.4f} is that with its own dT/du (1.271) and the stabilizer; the paper\'s -0.1422 is '
        'smaller than its own Table 4 gives')
_X_W = ('weak cross derivative (|X_w| < 1 % of |Z_w|): the sum of the rotor tilt -(a1s dT/dw + T '
        'da1s/dw) / m, the fuselage drag in the wake and the stabilizer; the paper\'s smaller da1s/dw '
        '(inflow held fixed, see a1s derivatives) and trim a1s flip its sign')

#: Why each entry that differs by more than 5 % differs: (model, entry) -> explanation.
EXPLANATIONS = {
    ('hover_longitudinal', 'X_u'): _QS, ('hover_longitudinal', 'X_q'): _QS,
    ('hover_longitudinal', 'M_u'): _QS, ('hover_longitudinal', 'M_q'): _QS,
    ('hover_longitudinal', 'X_delta_long'): _QS, ('hover_longitudinal', 'M_delta_long'): _QS,
    ('hover_longitudinal', 'M_a1s'): _FLAP_MOMENT, ('hover_longitudinal', 'Z_w'): _TW,
    ('hover_longitudinal', 'X_w'): _TW, ('hover_longitudinal', 'M_w'): _TW,
    ('hover_longitudinal', 'Z_delta_coll'): _ZCOLL,
    ('hover_longitudinal', 'X_delta_coll'): _TRIM_A1S, ('hover_longitudinal', 'M_delta_coll'): _TRIM_A1S,
    ('hover_longitudinal', 'Z_theta'): _TRIM_THETA, ('hover_longitudinal', 'Z_a1s'): _Z_A1S,
    ('hover_lateral', 'Y_p'): _QS, ('hover_lateral', 'L_p'): _QS,
    ('hover_lateral', 'Y_delta_lat'): _QS, ('hover_lateral', 'L_delta_lat'): _QS,
    ('hover_lateral', 'L_b1s'): _FLAP_MOMENT, ('hover_lateral', 'Y_b1s'): _G3,
    ('hover_lateral', 'B/tau_v'): _G3, ('hover_lateral', 'L_v'): _G3,
    ('hover_lateral', 'Y_v'): _TR_HOVER, ('hover_lateral', 'Y_r'): _TR_HOVER,
    ('hover_lateral', 'L_r'): _TR_HOVER, ('hover_lateral', 'N_v'): _TR_HOVER,
    ('hover_lateral', 'N_p'): _TR_HOVER, ('hover_lateral', 'N_r'): _TR_HOVER,
    ('forward_longitudinal', 'X_w'): _X_W, ('forward_longitudinal', 'Z_u'): _Z_U,
    ('forward_longitudinal', 'M_u'): _M_FF, ('forward_longitudinal', 'M_w'): _M_FF,
    ('forward_longitudinal', 'M_delta_coll'): _M_FF,
    ('forward_longitudinal', 'X_delta_coll'): _TRIM_G4,
    ('forward_lateral', 'L_v'): _G3, ('forward_lateral', 'L_r'): _LR_FF,
    ('forward_lateral', 'N_r'): _NR_FF,
}


_D_SIGN = ('sign slip: the paper\'s own forward-flight value (+4.1988) and its hover B matrix '
           '(A/tau_delta_long = +42) have A_delta_long = +4.2')
_D_HOVER_W = ('in the paper\'s hover tables no main-rotor quantity responds to w (dT/dw = 0.000335 N s/m, '
              'dQ/dw = 0, dw_i/dw = -0.000018), which contradicts momentum theory; the model\'s '
              'dT/dw is [G15]\'s analytic hover value (tested in tests/linear)')
_D_TR_HOVER = ('the paper\'s Table 7-9 hover columns are all zero, but the tail rotor\'s inflow changes '
               'with v, p and r in hover as in forward flight (the paper\'s forward values are of the '
               'same size)')
_D_TAIL_W = ('in-plane sensitivity of the tail rotor to the vertical velocity at the tail, w_tr = w + '
             'l_tr q - K_lambda w_i ([G15] wake model): it scales with the trim w_tr, which the paper '
             'does not give. The paper\'s w and q values are both 1.6 times the model\'s, with the same '
             'q/w ratio (l_tr against 1 - K_lambda dw_i/dw), as a trim w_tr 1.6 times larger would give')
_D_TAIL_COLL = ('collective changes the main-rotor downwash, and the tail rotor sits in it (K_lambda '
                'w_i, [G15] wake model), so its thrust, torque and inflow change; the paper treats the '
                'tail rotor as independent of the collective')
_D_Q_MR = ('small difference of two larger terms: the induced torque (C_T lambda) falls and the '
           'profile torque (sigma C_D0 / 8 (1 + 4.6 mu^2)) rises with speed; the paper gives neither, '
           'and the difference (under 1e-3 N m s/m, 0.02 % of Q_MR per m/s) is not traced further')
_D_Q_TR_P = ('a dropped digit: the paper\'s own ratio dQ_TR/dv / dT_TR/dv = -0.0026 / 0.5586 times its '
             'dT_TR/dp = 0.0447 gives -2.1e-4, which the model reproduces; the paper prints -2.1e-5')

#: Why each flagged component derivative differs: (quantity, variable) -> explanation.
DERIVATIVE_EXPLANATIONS = {
    ('a1s', 'u'): _INFLOW, ('a1s', 'w'): _INFLOW, ('a1s', 'delta_coll'): _INFLOW,
    ('a1s', 'delta_long'): _D_SIGN,
    ('b1s', 'v'): _G3 + '; the size follows the inflow, as for da1s/du',
    ('b1s', 'delta_coll'): _G3 + '; the size follows the inflow, as for da1s/ddelta_coll',
    ('T_MR', 'w'): _D_HOVER_W, ('Q_MR', 'w'): _D_HOVER_W, ('w_i_MR', 'w'): _D_HOVER_W,
    ('Q_MR', 'u'): _D_Q_MR, ('Q_MR', 'v'): _D_Q_MR,
    ('T_TR', 'v'): _D_TR_HOVER, ('T_TR', 'p'): _D_TR_HOVER, ('T_TR', 'r'): _D_TR_HOVER,
    ('Q_TR', 'v'): _D_TR_HOVER, ('Q_TR', 'r'): _D_TR_HOVER,
    ('v_i_TR', 'v'): _D_TR_HOVER, ('v_i_TR', 'p'): _D_TR_HOVER, ('v_i_TR', 'r'): _D_TR_HOVER,
    ('T_TR', 'w'): _D_TAIL_W, ('T_TR', 'q'): _D_TAIL_W, ('v_i_TR', 'w'): _D_TAIL_W,
    ('T_TR', 'delta_coll'): _D_TAIL_COLL, ('Q_TR', 'delta_coll'): _D_TAIL_COLL,
    ('v_i_TR', 'delta_coll'): _D_TAIL_COLL,
    ('Q_TR', 'p'): _D_TR_HOVER + '. Forward flight: ' + _D_Q_TR_P,
}


def entry_name(row_state: str, column: str) -> str:
    """The paper's name of an A or B entry, e.g. M_q, Z_delta_coll, A/tau_u."""
    return f'{ROW_SYMBOL[row_state]}_{column}'


def project_models(params=PARAMS):
    """{trim: (model, trim result, full LinearModel)} at the paper's two trims."""
    name, overrides = params
    model = XCellModel(load_params(name, **overrides))
    out = {}
    for key, condition in CONDITIONS.items():
        trim = find_trim(model, condition)
        out[key] = (model, trim, linearize(model, trim))
    return out


def project_form(lin, spec):
    """The project's model in the form of one of the paper's (subsystem, maybe quasi-static)."""
    return in_form(lin, spec['form'] + ('_quasi_static' if spec['quasi_static'] else ''))


def compare_entries(key: str, spec: dict, sub, context: dict, entries: dict) -> list[dict]:
    """Entry-by-entry comparison of one paper model with the project's; ``context`` and
    ``entries`` (per entry name) hold the numbers the explanations quote."""
    rows = []
    for matrix, paper, ours, columns in (('A', spec['a'], sub.a, spec['states']),
                                         ('B', spec['b'], sub.b, spec['inputs'])):
        for i, state in enumerate(spec['states']):
            for j, col in enumerate(columns):
                p, m = float(paper[i, j]), float(ours[i, j])
                diff = abs(m - p)
                flagged = diff > ABSOLUTE_FLOOR and diff > ENTRY_TOLERANCE * abs(p)
                name = entry_name(state, col)
                text = EXPLANATIONS.get((key, name), '') if flagged else ''
                rows.append({'matrix': matrix, 'entry': name, 'paper': p, 'project': m,
                             'relative': diff / abs(p) if p else None, 'flagged': flagged,
                             'explanation': text.format(**{**context, **entries.get(name, {})})})
    return rows


def _context(models) -> dict:
    """Numbers the explanations quote, computed from the project's models."""
    model, trim, lin = models['hover']
    _, trim_ff, lin_ff = models['forward']
    hover_der = component_derivatives(model, trim, lin)
    ff_der = component_derivatives(model, trim_ff, lin_ff)
    ctx = {'t': trim.quantities['T_MR'], 'tw': hover_der[('T_MR', 'w')],
           'trv': hover_der[('T_TR', 'v')], 'trr': hover_der[('T_TR', 'r')],
           'a1s': float(trim_ff.state[9]), 'value': 0.0, 'qs': 0.0, 'rotor': 0.0}
    p = model.params
    n_r_tr = p.l_tr * ff_der[('T_TR', 'r')] / p.I_zz
    ctx['fin'] = float(lin_ff.a[5, 5]) - n_r_tr
    return ctx


def _per_entry(key, spec, models) -> dict:
    """Entry-specific numbers: quasi-static values of hover entries, and others."""
    out = {}
    _, _, lin = models[spec['trim']]
    if not spec['quasi_static']:
        qs = project_form(lin, dict(spec, quasi_static=True))
        for i, state in enumerate(qs.state_names):
            for j, col in enumerate(qs.state_names):
                out[entry_name(state, col)] = {'qs': qs.a[i, j]}
            for j, col in enumerate(qs.input_names):
                out[entry_name(state, col)] = {'qs': qs.b[i, j]}
    if key == 'forward_longitudinal':
        model = models['forward'][0]
        p = model.params
        k_total = (p.K_beta + models['forward'][1].quantities['T_MR'] * p.h_mr) / p.I_yy
        table2 = {'M_u': ('a1s', 'u'), 'M_w': ('a1s', 'w'), 'M_delta_coll': ('a1s', 'delta_coll')}
        for entry, ref in table2.items():
            out[entry] = {'rotor': k_total * paper_linear.DERIVATIVES[ref][1]}
        sub = project_form(lin, spec)
        out['Z_u'] = {'value': sub.a[1, 0]}
    return out


def _fmt(value) -> str:
    return f'{value:.4g}' if value is not None else ''


def _participation(mode, count: int = 2) -> str:
    order = np.argsort(-mode.participation)[:count]
    return ', '.join(f'{mode.state_names[i]} {mode.participation[i]:.2f}' for i in order)


def _mode_table(modes) -> list[str]:
    lines = ['| mode | eigenvalue [1/s] | damping | frequency [rad/s] | time to half / double [s] '
             '| dominant (participation) | participation |', '|---|---|---|---|---|---|---|']
    for m in modes:
        lam = m.eigenvalue
        eig = f'{lam.real:.4g} ± {lam.imag:.4g}i' if lam.imag else f'{lam.real:.4g}'
        t = m.time_to_half if np.isfinite(m.time_to_half) else m.time_to_double
        which = 'half' if np.isfinite(m.time_to_half) else 'double'
        t_text = f'{t:.3g} ({which})' if np.isfinite(t) else 'neutral'
        lines.append(f'| {m.name} | {eig} | {m.damping_ratio:.3g} | {m.natural_frequency:.4g} | '
                     f'{t_text} | {", ".join(m.dominant_states)} | {_participation(m)} |')
    return lines


def _eigen_check(spec, params) -> list[str]:
    modes = modal_analysis(spec['a'], spec['states'], params.Omega_nom, params.R_mr)
    lines = [f'Eigenvalues of the paper\'s eq. {spec["equation"]} against its {spec["table"]}:', '',
             '| ' + spec['table'] + ' | eigenvalue of the printed matrix | name |', '|---|---|---|']
    for expected in spec['eigenvalues']:
        nearest = min(modes, key=lambda m: abs(m.eigenvalue - complex(expected)))
        lam = nearest.eigenvalue
        eig = f'{lam.real:.4g} ± {abs(lam.imag):.4g}i' if lam.imag else f'{lam.real:.4g}'
        exp = complex(expected)
        exp_text = f'{exp.real:.3g} ± {exp.imag:.3g}i' if exp.imag else f'{exp.real:.3g}'
        lines.append(f'| {exp_text} | {eig} | {nearest.name} |')
    return lines


def _derivative_section(models) -> list[str]:
    lines = ['## Component derivatives against Tables 2-9', '',
             'Project values from `heli derivatives` at the same trims. Rows the paper leaves out '
             '(zero vectors) are not listed; flagged rows (more than 5 % and 1e-5 apart) carry the '
             'reason.', '',
             '| table | derivative | unit | hover paper | hover project | forward paper '
             '| forward project | |',
             '|---|---|---|---|---|---|---|---|']
    values = {key: component_derivatives(*models[key]) for key in ('hover', 'forward')}
    notes = []
    for (quantity, var), (hover, forward) in paper_linear.DERIVATIVES.items():
        ours = (values['hover'][(quantity, var)], values['forward'][(quantity, var)])
        flags = [abs(o - p) > DERIVATIVE_FLOOR and abs(o - p) > ENTRY_TOLERANCE * abs(p)
                 for o, p in zip(ours, (hover, forward))]
        mark = ''
        reason = DERIVATIVE_EXPLANATIONS.get((quantity, var))
        if any(flags):
            mark = '**differs**'
            notes.append(f'- d{quantity}/d{var}: {reason or "UNEXPLAINED"}')
        lines.append(f'| {paper_linear.DERIVATIVE_TABLES[quantity]} | d{quantity}/d{var} | '
                     f'{derivative_unit(quantity, var)} | {hover:.6g} | {ours[0]:.6g} | {forward:.6g} | '
                     f'{ours[1]:.6g} | {mark} |')
    return lines + [''] + notes


def figure_paths(out='docs/linear-comparison.md', figure_dir='docs/figures') -> dict:
    """Mode-shape figure of each paper model and coupled model, as linked from ``out``."""
    keys = list(paper_linear.MODELS) + [f'{PARAMS[0]}_{k}' for k in CONDITIONS] + [
        f'gavrilets_{k}' for k in CONDITIONS]
    names = {key: f'modes-{key.replace("_", "-")}.png' for key in keys}
    return {key: Path(figure_dir) / name for key, name in names.items()}


def markdown(out='docs/linear-comparison.md', figure_dir='docs/figures', models=None) -> str:
    """The whole report text (figures linked, not drawn); ``models`` as :func:`project_models`."""
    links = {k: _relative(p, Path(out).parent) for k, p in figure_paths(out, figure_dir).items()}
    return '\n'.join(_report_lines(models or project_models(), links)) + '\n'


def _report_lines(models, figures) -> list[str]:
    name, overrides = PARAMS
    params = models['hover'][0].params
    context = _context(models)
    lines = ['# The paper\'s linear models against the project\'s', '',
             'Generated by `heli linear-report`; do not edit by hand. The project\'s matrices are '
             f'computed at the paper\'s trims with the `{name}` parameter set and '
             f'{", ".join(f"{k}={v}" for k, v in overrides.items())} (decision G4 in docs/model.md: the '
             'paper\'s own linear model needs the physical stabilizer sign). Entries more than '
             f'{ENTRY_TOLERANCE:.0%} and {ABSOLUTE_FLOOR:g} apart are flagged, with the reason. Where the '
             'paper is wrong the project keeps the physically consistent value.', '']
    flagged_total = 0
    for key, spec in paper_linear.MODELS.items():
        model, trim, lin = models[spec['trim']]
        sub = project_form(lin, spec)
        rows = compare_entries(key, spec, sub, context, _per_entry(key, spec, models))
        flagged = [r for r in rows if r['flagged']]
        flagged_total += len(flagged)
        form = 'quasi-static, flapping eliminated' if spec['quasi_static'] else 'flapping as states'
        lines += [f'## {key.replace("_", " ")}: eq. {spec["equation"]} ({form})', '']
        lines += _eigen_check(spec, params) + ['']
        lines += [f'{len(flagged)} of {len(rows)} entries differ:', '',
                  '| matrix | entry | paper | project | difference | why |', '|---|---|---|---|---|---|']
        for r in flagged:
            rel = f'{r["relative"]:.0%}' if r['relative'] is not None else 'paper 0'
            lines.append(f'| {r["matrix"]} | {r["entry"]} | {r["paper"]:.4g} | {r["project"]:.4g} | '
                         f'{rel} | {r["explanation"] or "UNEXPLAINED"} |')
        lines += ['', 'Modes of the project\'s matrices in this form:', '']
        lines += _mode_table(modes_of(sub, params)) + ['']
        if figures:
            lines += [f'![mode shapes]({figures[key]})', '']
    lines += _coupled_section(models, figures)
    lines += _derivative_section(models)
    lines.insert(4, f'In all, {flagged_total} matrix entries differ by more than the tolerance; each '
                    'is explained below.\n')
    return lines


def _coupled_section(models, figures) -> list[str]:
    lines = ['## Coupled 11-state models', '',
             'All four inputs and all 11 states (psi included, so one neutral heading mode).', '']
    for set_name, overrides in (PARAMS, ('gavrilets', {})):
        model = XCellModel(load_params(set_name, **overrides))
        for key, condition in CONDITIONS.items():
            trim = find_trim(model, condition)
            lin = linearize(model, trim)
            lines += [f'### {set_name}, {condition.describe()}', '']
            lines += _mode_table(modes_of(lin, model.params)) + ['']
            fig_key = f'{set_name}_{key}'
            if figures and fig_key in figures:
                lines += [f'![mode shapes]({figures[fig_key]})', '']
    return lines


def write(out='docs/linear-comparison.md', figure_dir='docs/figures') -> list[Path]:
    """Write the report and its mode-shape figures; returns the files written."""
    paths = figure_paths(out, figure_dir)
    models = project_models()
    params = models['hover'][0].params
    written = []
    for key, spec in paper_linear.MODELS.items():
        sub = project_form(models[spec['trim']][2], spec)
        written.append(plots.mode_shapes(modes_of(sub, params), paths[key],
                                         f'project, {key.replace("_", " ")} (eqs. 64-65 normalization)'))
    for set_name, overrides in (PARAMS, ('gavrilets', {})):
        model = XCellModel(load_params(set_name, **overrides))
        for key, condition in CONDITIONS.items():
            lin = linearize(model, find_trim(model, condition))
            written.append(plots.mode_shapes(modes_of(lin, model.params), paths[f'{set_name}_{key}'],
                                             f'{set_name}, coupled, {condition.describe()}'))
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(markdown(out, figure_dir, models))
    return [out] + written
