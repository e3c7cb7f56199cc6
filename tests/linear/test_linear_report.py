"""The linear-model report: complete, current, and its explanations checked by numbers (issue 4)."""

import pytest

from conftest import ROOT
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import in_form, linearize
from heli_tools.reports import linear_report as report
from heli_tools.reports import paper_linear


@pytest.fixture(scope='module')
def text():
    return report.markdown()


@pytest.fixture(scope='module')
def models():
    return report.project_models()


def test_every_differing_entry_is_explained(text):
    assert 'UNEXPLAINED' not in text


def test_committed_report_is_current(text):
    committed = (ROOT / 'docs' / 'linear-comparison.md').read_text()
    assert committed == text, 'run: heli linear-report'


def _entries_explained_by(explanation):
    return [(key, name) for (key, name), why in report.EXPLANATIONS.items() if why is explanation]


def test_double_counting_explanation_holds(models):
    # the paper's hover entries said to be quasi-static equal the project's quasi-static
    # value within 5 % (the paper prints 4-5 digits; trims differ by up to 0.5 % in T)
    for key, name in _entries_explained_by(report._QS):
        spec = paper_linear.MODELS[key]
        qs = in_form(models['hover'][2], spec['form'] + '_quasi_static')
        rows = qs.state_names
        row_state = next(s for s in rows if name.startswith(report.ROW_SYMBOL[s] + '_'))
        column = name[len(report.ROW_SYMBOL[row_state]) + 1:]
        i = rows.index(row_state)
        value = (qs.a[i, rows.index(column)] if column in rows
                 else qs.b[i, qs.input_names.index(column)])
        j = spec['states'].index(row_state)
        paper = (spec['a'][j, spec['states'].index(column)] if column in spec['states']
                 else spec['b'][j, spec['inputs'].index(column)])
        assert value == pytest.approx(paper, rel=0.05), (key, name)


def test_printed_lateral_flapping_sign_gives_the_paper_roll_due_to_sway():
    # the report's G3 explanation: with [G15]'s printed sign the forward L_v is the paper's
    model = XCellModel(load_params('paper', horizontal_fin_sign='physical',
                                   lateral_flapping_sign='as_printed'))
    trim = find_trim(model, report.CONDITIONS['forward'])
    lat = in_form(linearize(model, trim), 'lateral_quasi_static')
    l_v = lat.a[lat.state_names.index('p'), lat.state_names.index('v')]
    # "within 7 %" in the report, against 82 % with the physical sign
    assert l_v == pytest.approx(paper_linear.FORWARD_LAT_A[1, 0], rel=0.07)
