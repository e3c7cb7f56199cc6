"""What the live view costs the sim: the sim at its fastest with every sensor
(``rtf_max_sensors``' configuration) without the view, with the view and no client, and
with the view serving a client that subscribes to every channel and reads one message
every :data:`READ_PERIOD` s, far slower than the thousands a second it is sent (the SDK
drops the oldest for it). The three are measured in turn, :data:`ROUNDS` times, and the
medians reported: on a shared 2-core machine one 5-s measurement varies by a third."""
from __future__ import annotations

import contextlib
import json
import socket
import statistics
import threading

from ..executables import start_node, stop_node

#: Wall time [s] between two reads of the slow client.
READ_PERIOD = 0.1
#: Rounds of the three measurements.
ROUNDS = 3


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def _slow_client(port: int, stop: threading.Event, seen: dict) -> None:
    """Connect (retrying while the view starts), subscribe to each channel as it is
    advertised, read one message every READ_PERIOD s until ``stop``."""
    from websockets.sync.client import connect
    while not stop.is_set():
        try:
            ws = connect(f'ws://127.0.0.1:{port}', subprotocols=['foxglove.sdk.v1'],
                         open_timeout=1.0)
            break
        except OSError:
            stop.wait(0.2)
    else:
        return
    with ws:
        subscribed = 0
        while not stop.is_set():
            try:
                message = ws.recv(timeout=1.0)
            except TimeoutError:
                continue
            seen['read'] += 1
            if isinstance(message, str) and json.loads(message).get('op') == 'advertise':
                channels = json.loads(message)['channels']
                ws.send(json.dumps({'op': 'subscribe', 'subscriptions': [
                    {'id': subscribed + k, 'channelId': c['id']} for k, c in enumerate(channels)]}))
                subscribed += len(channels)
                seen['channels'] = subscribed
            stop.wait(READ_PERIOD)


@contextlib.contextmanager
def slow_viewer():
    """The view and its slow client for the block; yields their counts (messages read,
    channels subscribed)."""
    port = _free_port()
    proc = start_node('heli_flight_test', 'view', f'port:={port}')
    seen = {'read': 0, 'channels': 0}
    stop = threading.Event()
    thread = threading.Thread(target=_slow_client, args=(port, stop, seen), daemon=True)
    thread.start()
    try:
        yield seen
    finally:
        stop.set()
        thread.join(timeout=5.0)
        stop_node(proc)


@contextlib.contextmanager
def idle_view():
    """The view with no client, for the block."""
    proc = start_node('heli_flight_test', 'view', f'port:={_free_port()}')
    try:
        yield
    finally:
        stop_node(proc)


def run(sim_rtf) -> dict:
    """``rtf_max_sensors_no_view``, ``rtf_max_sensors_view_idle`` and
    ``rtf_max_sensors_view_slow_client`` (medians), ``view_slow_client`` (what the client
    read, in the last round); ``sim_rtf()`` measures the sim's real-time factor once."""
    rtf: dict = {'no_view': [], 'view_idle': [], 'view_slow_client': []}
    last: dict = {}
    for _ in range(ROUNDS):
        rtf['no_view'].append(sim_rtf())
        with idle_view():
            rtf['view_idle'].append(sim_rtf())
        with slow_viewer() as seen:
            rtf['view_slow_client'].append(sim_rtf())
        last = dict(seen)
    return {**{f'rtf_max_sensors_{k}': statistics.median(v) for k, v in rtf.items()},
            'view_slow_client': last}
