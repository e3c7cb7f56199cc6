"""Run the suite's processes and keep the run's promises (``scripts/run``; ROS-free).

Each process of :func:`heli_ros.suite.plan` is started from its installed executable (as
``ros2 run`` finds it) in a process group of its own, its output passed through. The
supervisor says when each process is ready (the line it logs when it is: the sim's trim,
``hover_hold``'s ``holding``, ``pattern``'s ``leg 1``; :data:`READY`), says which ones it
still waits for, and when one of them exits before the end, names it and stops the rest
(exit code 1). At the deadline, or on SIGINT, SIGTERM or SIGHUP, every process gets
SIGINT, and any still running :data:`GRACE` seconds later SIGKILL (exit code 0: the run
ended as asked). A process never outlives the supervisor: each gets SIGTERM when it dies.
"""
from __future__ import annotations

import argparse
import ctypes
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from .suite import NodeSpec, plan

#: Wall seconds between SIGINT and SIGKILL when the run stops.
GRACE = 5.0
#: Wall seconds between the reports of the processes not ready yet.
WAITING_REPORT = 15.0
#: What each executable logs when it is ready (a substring of one of its lines).
READY = {'sim': 'physics step', 'linearizer': 'serving trim and linearize',
         'modal_report': 'modal report:', 'hover_hold': 'holding', 'pattern': 'leg 1 ',
         'view': 'Foxglove WebSocket server on', 'estimator': 'navigation filter on'}
#: Exit codes: the run ended as asked; a process ended before the run; bad arguments.
EXIT_OK, EXIT_PROCESS, EXIT_USAGE = 0, 1, 2
_PR_SET_PDEATHSIG = 1


def find_executable(package: str, name: str) -> Path | None:
    """``<prefix>/lib/<package>/<name>`` of the first AMENT_PREFIX_PATH prefix that has it,
    executable (as ``ros2 run`` finds it); else None."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        path = Path(prefix) / 'lib' / package / name
        if prefix and path.is_file() and os.access(path, os.X_OK):
            return path
    return None


def _child_setup() -> None:
    """In the child before exec: the default SIGINT and SIGTERM (a background job of a
    non-interactive shell starts with SIGINT ignored, and a node still starting would
    never see it), and SIGTERM when the supervisor dies, however it dies."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


@dataclass
class Child:
    """One started process: its name in the reports, its process and when it was ready."""

    name: str
    marker: str | None
    proc: subprocess.Popen
    ready_at: float | None = None
    reader: threading.Thread | None = field(default=None, repr=False)


class Supervisor:
    """Starts ``specs``, passes their output to ``out`` and stops them all at the end."""

    def __init__(self, specs: list[NodeSpec], params_file: str | None, out=sys.stdout,
                 since: float | None = None):
        self.specs, self.params_file, self.out = specs, params_file, out
        self.children: list[Child] = []
        self.lines: queue.Queue = queue.Queue()
        # the run's start: now, or ``since`` [s, Unix time] (the run script's start)
        self.start = time.monotonic() - (0.0 if since is None else max(0.0, time.time() - since))
        self.stop_signal: int | None = None

    def say(self, text: str) -> None:
        """One line of the supervisor's own, marked ``[run]``."""
        print(f'[run] {text}', file=self.out, flush=True)

    def _elapsed(self) -> float:
        return time.monotonic() - self.start

    def launch(self) -> None:
        """Start every process; ValueError naming an executable that is not built."""
        argvs = []
        for spec in self.specs:
            path = find_executable(spec.package, spec.executable)
            if path is None:
                raise ValueError(f'{spec.package} {spec.executable} is not built '
                                 '(run scripts/setup)')
            argvs.append((spec, [str(path), *spec.arguments(self.params_file)]))
        for spec, argv in argvs:
            name = f'{spec.namespace.strip("/")}/{spec.executable}'.lstrip('/')
            proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, text=True, errors='replace',
                                    preexec_fn=_child_setup, process_group=0)
            child = Child(name, READY.get(spec.executable), proc)
            child.reader = threading.Thread(target=self._read, args=(child,), daemon=True)
            child.reader.start()
            self.children.append(child)

    def _read(self, child: Child) -> None:
        assert child.proc.stdout is not None
        for line in child.proc.stdout:
            self.lines.put((child, line))

    def _pass_output(self, timeout: float) -> None:
        """Print what the processes wrote within ``timeout`` [s]; note who became ready."""
        try:
            child, line = self.lines.get(timeout=timeout)
        except queue.Empty:
            return
        while True:
            self.out.write(line)
            if child.ready_at is None and child.marker and child.marker in line:
                child.ready_at = self._elapsed()
                self.say(f'{child.name} ready after {child.ready_at:.1f} s')
                if all(c.ready_at is not None for c in self.children if c.marker):
                    self.say(f'all {len(self.children)} processes ready')
            try:
                child, line = self.lines.get_nowait()
            except queue.Empty:
                break
        self.out.flush()

    def _on_signal(self, number, _frame) -> None:
        self.stop_signal = number

    def run(self, duration: float | None) -> int:
        """Run until ``duration`` [s of wall time since the run's start] or a stop signal;
        the exit code (:data:`EXIT_OK` or :data:`EXIT_PROCESS`)."""
        previous = {sig: signal.signal(sig, self._on_signal)
                    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
        code = EXIT_OK
        try:
            self.launch()
            next_report = WAITING_REPORT
            while True:
                self._pass_output(0.1)
                if self.stop_signal is not None:
                    self.say(f'{signal.Signals(self.stop_signal).name}: stopping')
                    break
                if duration is not None and self._elapsed() >= duration:
                    self.say(f'{duration:g} s passed: stopping')
                    break
                ended = [c for c in self.children if c.proc.poll() is not None]
                if ended:
                    for child in ended:
                        self.say(f'{child.name} ended with exit code {child.proc.returncode} '
                                 f'after {self._elapsed():.1f} s, before the run did')
                    self.say('stopping the others')
                    code = EXIT_PROCESS
                    break
                if self._elapsed() >= next_report:
                    waiting = [f"{c.name} (says '{c.marker.strip()}')" for c in self.children
                               if c.marker and c.ready_at is None]
                    if waiting:
                        self.say(f'after {self._elapsed():.0f} s still waiting for '
                                 + ', '.join(waiting))
                    next_report += WAITING_REPORT
        finally:
            self.stop_all()
            for sig, handler in previous.items():
                signal.signal(sig, handler)
        return code

    def stop_all(self) -> None:
        """SIGINT to every process still running, SIGKILL to those left after GRACE."""
        live = [c for c in self.children if c.proc.poll() is None]
        for child in live:
            _signal_group(child.proc, signal.SIGINT)
        deadline = time.monotonic() + GRACE
        while any(c.proc.poll() is None for c in live) and time.monotonic() < deadline:
            self._pass_output(0.05)
        killed = [c for c in live if c.proc.poll() is None]
        for child in killed:
            _signal_group(child.proc, signal.SIGKILL)
        for child in self.children:
            child.proc.wait()
            if child.reader is not None:
                child.reader.join(timeout=1.0)
        while not self.lines.empty():
            self._pass_output(0.0)
        if killed:
            self.say(f'killed after {GRACE:g} s without stopping: '
                     + ', '.join(c.name for c in killed))
        self.say('stopped: ' + ', '.join(f'{c.name} {c.proc.returncode}'
                                          for c in self.children))


def _signal_group(proc: subprocess.Popen, sig: int) -> None:
    """``sig`` to the process group of ``proc`` (a process that already ended is left)."""
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass


def _duration(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float('nan')
    if not 0.0 < value < 1e7:
        raise argparse.ArgumentTypeError(f'seconds must be a positive number, got {text[:40]!r}')
    return value


def main(argv=None) -> int:
    """``python -m heli_ros.supervisor [--duration S] [--since T] [--open-loop] [--view]
    [--estimate] [--params-file F]``: the exit code of :meth:`Supervisor.run`, 2 for bad arguments."""
    parser = argparse.ArgumentParser(prog='scripts/run', description=__doc__.split('\n')[0])
    parser.add_argument('--duration', type=_duration, help='stop after this many wall seconds')
    parser.add_argument('--open-loop', action='store_true', help='no controller and no pattern')
    parser.add_argument('--view', action='store_true', help='also the live Foxglove view')
    parser.add_argument('--estimate', action='store_true', help='the navigation filter, and '
                        'the controller flying on its odom/estimate')
    parser.add_argument('--params-file', help="the nodes' parameter YAML")
    parser.add_argument('--since', type=float, help='Unix time the duration counts from '
                        '(default: now)')
    args = parser.parse_args(argv)
    nodes = plan(open_loop=args.open_loop, view=args.view, estimate=args.estimate)
    supervisor = Supervisor(nodes, args.params_file, since=args.since)
    try:
        return supervisor.run(args.duration)
    except ValueError as err:
        print(f'scripts/run: {err}', file=sys.stderr)
        return EXIT_USAGE


if __name__ == '__main__':
    sys.exit(main())
