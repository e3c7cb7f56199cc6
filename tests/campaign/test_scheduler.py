"""A given scheduler that is silent, speaks garbage or dies mid-campaign (issue 26): the
campaign ends in bounded time with one line, exit 1, and a resume completes it. Before,
a silent listener held it for minutes, garbage ended in a 48-line traceback (Dask tried
to allocate 3 EiB from a forged length) and a killed scheduler in a traceback."""
import socket
import threading

import pytest
from test_runner import campaign_process


class Listener:
    """A TCP listener on localhost that accepts and then sends ``reply`` (or nothing)."""

    def __init__(self, reply: bytes = b''):
        self.sock = socket.create_server(('127.0.0.1', 0))
        self.reply, self.held = reply, []
        threading.Thread(target=self._serve, daemon=True).start()

    @property
    def address(self) -> str:
        return f'tcp://127.0.0.1:{self.sock.getsockname()[1]}'

    def _serve(self):
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.held.append(conn)          # never closed by us: the other end must give up
            if self.reply:
                conn.sendall(self.reply)


@pytest.mark.parametrize('reply', [b'', b'\xff' * 8 + b'\x07' * 64],
                         ids=['silent', 'garbage'])
def test_a_scheduler_that_does_not_answer_ends_the_campaign_in_bounded_time(tmp_path, reply):
    listener = Listener(reply)
    done, took = campaign_process(tmp_path, '--scheduler', listener.address, '--connect-timeout', '2')
    assert done.returncode == 1, done.stderr[-500:]
    assert 'Traceback' not in done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith('heli campaign: cannot use the scheduler') and 'nothing was run' in last
    # the set-up (trim, design, compiled loop from the cache) and at most 2 + 5 s of waiting
    assert took < 60.0, f'{took:.0f} s'
    assert not list((tmp_path / 'out').glob('parts/part-*'))
