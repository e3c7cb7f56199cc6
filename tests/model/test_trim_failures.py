"""Unreachable and malformed trims fail with a reason, in bounded time (issue 3)."""
import math

import pytest

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import ParameterError, load_params
from heli_dynamics.trim import MAX_EVALUATIONS, find_trim


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


def test_too_fast_names_the_limits(model):
    result = find_trim(model, FlightCondition.steady(40.0))
    assert not result.success
    assert 'beyond its limit' in result.message or 'thrust limit' in result.message
    # continuation (10 steps) plus two direct attempts, each capped
    assert result.evaluations < 14 * (MAX_EVALUATIONS + 20)


def test_steep_climb_beyond_collective_limit(model):
    result = find_trim(model, FlightCondition.steady(15.0, math.radians(60.0)))
    assert not result.success and 'delta_coll' in result.message


@pytest.mark.parametrize('condition, text', [
    (FlightCondition.body_velocity(float('nan')), 'u must be finite'),
    (FlightCondition.steady(-3.0), 'airspeed must be >= 0'),
    (FlightCondition('circle'), 'unknown flight-condition kind'),
])
def test_malformed_conditions(model, condition, text):
    result = find_trim(model, condition)
    assert not result.success and text in result.message


def test_parameter_set_errors(tmp_path):
    with pytest.raises(ParameterError, match='not found'):
        load_params('no_such_set')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('base: gavrilets\nparameters:\n  m: {value: 9.0}\n')
    with pytest.raises(ParameterError, match='needs value, unit and source'):
        load_params(bad)
    bad.write_text('base: gavrilets\nparameters:\n  mass: {value: 9.0, unit: kg, source: x}\n')
    # the key is the file's content: named by where it is, not echoed (issue 14)
    with pytest.raises(ParameterError, match="'parameters' holds a name that is not a model"):
        load_params(bad)
    bad.write_text('base: gavrilets\noptions:\n  governor: maybe\n')
    with pytest.raises(ParameterError, match='governor'):
        load_params(bad)


def test_every_parameter_has_unit_and_source():
    from heli_dynamics.params import describe_params
    for name in ('paper', 'gavrilets'):
        table = describe_params(name)
        for key, entry in table['parameters'].items():
            assert entry['unit'] and entry['source'], key
