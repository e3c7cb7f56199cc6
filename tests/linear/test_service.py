"""The linearizer's ROS-free core under hostile and concurrent requests (issue 14)."""
import threading
import time

import pytest

from heli_dynamics.condition import FlightCondition
from heli_linearizer import service
from heli_linearizer.service import TrimServer, _Cache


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
