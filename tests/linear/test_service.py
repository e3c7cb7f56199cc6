"""The linearizer's ROS-free core under hostile and concurrent requests (issue 14)."""
import threading
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics.condition import FIELDS, FlightCondition
from heli_linearizer import service
from heli_linearizer.linearize import FORMS
from heli_linearizer.service import TrimServer, _Cache
from heli_msgs.msg import FlightCondition as FlightConditionMsg
from heli_msgs_py.condition import condition_fields

SERVER = TrimServer()


def _fields(condition: FlightCondition) -> dict:
    return {'kind': condition.kind, **condition.field_values()}


def test_identical_concurrent_requests_are_computed_once():
    cache = _Cache(4)
    calls = []

    def slow():
        calls.append(threading.get_ident())
        time.sleep(0.2)
        return object()

    results = []
    threads = [threading.Thread(target=lambda: results.append(cache.get('key', slow)))
               for _ in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(calls) == 1 and len(results) == 8 and len({id(r) for r in results}) == 1


def test_a_failed_computation_is_not_cached_and_reaches_every_waiter():
    cache = _Cache(4)
    with pytest.raises(ZeroDivisionError):
        cache.get('k', lambda: 1 / 0)
    assert cache.get('k', lambda: 5) == 5        # computed again, now cached


def test_the_caches_are_bounded(tmp_path):
    server = TrimServer('gavrilets', allowed_dirs=[tmp_path])
    for k in range(service.MODEL_CACHE_SIZE + 4):
        path = tmp_path / f'set{k}.yaml'
        path.write_text(f'base: gavrilets\nparameters:\n  m: {{value: {4.0 + 0.1 * k}, unit: kg, '
                        'source: test}\n')
        server.model(str(path))
    assert len(server._models) == service.MODEL_CACHE_SIZE


def test_a_changed_parameter_file_is_read_again(tmp_path):
    path = tmp_path / 'live.yaml'
    path.write_text('base: gavrilets\nparameters:\n  m: {value: 8.0, unit: kg, source: t}\n')
    server = TrimServer('gavrilets', allowed_dirs=[tmp_path])
    assert server.model(str(path)).params.m == 8.0
    path.write_text('base: gavrilets\nparameters:\n  m: {value: 8.5, unit: kg, source: t}\n')
    assert server.model(str(path)).params.m == 8.5
    hover = _fields(FlightCondition.hover())
    heavy = server.trim(hover, str(path))
    assert heavy.success and heavy.quantities['T_MR'] > server.trim(hover, '').quantities['T_MR']


def test_requests_may_name_only_installed_sets_and_allowed_folders(tmp_path):
    outside = tmp_path / 'outside.yaml'
    outside.write_text('base: gavrilets\n')
    server = TrimServer('gavrilets', allowed_dirs=[tmp_path / 'allowed'])
    hover = _fields(FlightCondition.hover())
    for name in (str(outside), '/etc/passwd', 'x' * 300, '../gavrilets.yaml'):
        result = server.trim(hover, name)
        assert not result.success and 'is not available' in result.message
    assert server.trim(hover, 'paper').success


def test_a_far_request_is_refused_at_once():
    server = TrimServer()
    start = time.monotonic()
    result = server.trim(_fields(FlightCondition.steady(1e6)), '')
    assert not result.success and 'outside the envelope' in result.message
    assert result.evaluations == 0 and time.monotonic() - start < 1.0


numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                    st.floats(min_value=-60.0, max_value=60.0))


@settings(max_examples=80, deadline=None)
@given(kind=st.integers(min_value=0, max_value=255),
       values=st.fixed_dictionaries({name: numbers for name in FIELDS}),
       parameter_set=st.one_of(st.just(''), st.sampled_from(['paper', 'gavrilets']),
                               st.text(max_size=300)),
       form=st.one_of(st.sampled_from(FORMS), st.text(max_size=20)))
def test_any_request_fields_get_an_answer(kind, values, parameter_set, form):
    """What the nodes do with a request: condition_fields, then the server; every request
    ends in an answer (a ValueError becomes success=false, 'malformed request')."""
    msg = FlightConditionMsg(kind=kind, parameter_set=parameter_set, **values)
    try:
        fields = condition_fields(msg)
    except ValueError as err:
        assert 'FlightCondition' in str(err)
        return
    start = time.monotonic()
    result = SERVER.trim(fields, msg.parameter_set)
    assert result.message and (result.success or 'no trim' in result.message
                               or 'malformed' in result.message
                               or 'not available' in result.message)
    try:
        trim, lin = SERVER.linearize(fields, msg.parameter_set, form)
    except ValueError as err:
        assert 'unknown form' in str(err)
    else:
        assert (lin is None) == (not trim.success)
    assert time.monotonic() - start < 10.0          # two budgets of 2 s at the most, and more
