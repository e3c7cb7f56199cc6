"""Linear models in JSON, .npz, .mat and python-control (issue 4)."""
import json

import numpy as np
import pytest
import scipy.io

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.export import save, to_statespace
from heli_linearizer.linearize import linearize


@pytest.fixture(scope='module')
def lin():
    model = XCellModel(load_params('gavrilets'))
    return linearize(model, find_trim(model, FlightCondition.steady(8.0)))


def test_json_round_trip(lin, tmp_path):
    record = json.loads(save(lin, tmp_path / 'm.json').read_text())
    assert np.array_equal(np.array(record['A']), lin.a)
    assert record['state_names'] == list(lin.state_names)


def test_npz_round_trip(lin, tmp_path):
    data = np.load(save(lin, tmp_path / 'm.npz'))
    assert np.array_equal(data['B'], lin.b) and list(data['input_names']) == list(lin.input_names)


def test_mat_file_loads_with_names(lin, tmp_path):
    data = scipy.io.loadmat(save(lin, tmp_path / 'm.mat'))
    assert np.array_equal(data['A'], lin.a) and np.array_equal(data['u_trim'].ravel(), lin.u_trim)
    names = [str(np.squeeze(n)) for n in np.squeeze(data['state_names'])]
    assert names == list(lin.state_names)


def test_unknown_format_is_refused(lin, tmp_path):
    with pytest.raises(ValueError, match='unknown format'):
        save(lin, tmp_path / 'm.txt')


def test_python_control_state_space(lin):
    pytest.importorskip('control')
    sys = to_statespace(lin)
    assert np.array_equal(sys.A, lin.a) and sys.state_labels == list(lin.state_names)
    assert np.allclose(np.sort_complex(sys.poles()), np.sort_complex(np.linalg.eigvals(lin.a)))
