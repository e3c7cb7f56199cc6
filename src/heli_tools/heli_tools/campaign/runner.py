"""Run a campaign on Dask: an embedded ``LocalCluster`` by default, or any scheduler.

The runs left to do (those the results folder does not hold yet) are cut into batches,
one Dask task each; this process writes each finished batch as a Parquet part
(:class:`.store.ResultStore`), so the results stay on the machine that asked for them
whatever cluster ran them. Dask does the scheduling and reruns the tasks of a worker
that dies; a run's result depends only on the spec, the seed and its index, so the
table is the same whatever the number of workers or the order they finish in.

A given scheduler must answer within its connect time-out (the handshake included: a
listener that accepts and never speaks held Dask's own connect for minutes); a scheduler
that is lost mid-campaign ends it with :class:`CampaignStopped`, the finished parts kept
for a resume.
"""
from __future__ import annotations

import itertools
import logging
import os
import subprocess
import sys
from concurrent.futures import CancelledError
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path

from tqdm import tqdm

from heli_control.campaign.spec import CampaignSpec
from heli_control.closed_loop import fly
from heli_dynamics.model import XCellModel

from . import CONNECT_TIMEOUT
from .run import Plan, prepare, run_batch
from .store import ResultStore

#: Batches in flight per worker (enough to keep each busy while results come back).
IN_FLIGHT_PER_WORKER = 4
#: Largest batch [runs] (about a second of work each): a killed worker loses little.
MAX_BATCH = 25
#: Wall time [s] the probe process may take to start (import distributed) beyond the
#: connect time-out.
PROBE_START = 20.0


class CampaignStopped(RuntimeError):
    """The cluster could not be reached, or was lost mid-campaign; the message says why
    and that the finished runs are kept for a resume."""


def _first_line(err: BaseException) -> str:
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    return (lines[0] if lines else type(err).__name__)[:160]


#: The probe of a given scheduler, run in a process of its own (its event loop cannot
#: clash with a client this process already has): Dask's ``identity`` over one comm.
_PROBE = """
import asyncio, sys
from distributed.comm import connect
async def identity(address, timeout):
    comm = await connect(address, timeout=timeout)
    try:
        await comm.write({'op': 'identity', 'reply': True})
        return await comm.read()
    finally:
        comm.abort()
try:
    reply = asyncio.run(asyncio.wait_for(identity(sys.argv[1], float(sys.argv[2])),
                                         float(sys.argv[2])))
    ok = isinstance(reply, dict) and reply.get('type') == 'Scheduler'
    print('ok' if ok else "the answer is not a Dask scheduler's")
except BaseException as err:    # the type only: a message may quote what was received
    reason = getattr(err, 'strerror', None)
    print(type(err).__name__ + (f': {reason}' if isinstance(reason, str) else ''))
"""


def connect(address: str, timeout: float = CONNECT_TIMEOUT):
    """A ``distributed.Client`` of the scheduler at ``address``, once the scheduler has
    answered an ``identity`` request within ``timeout`` s of wall time (the handshake
    included; a listener that accepts and never speaks held Dask's own connect for
    minutes). ValueError for a malformed address; CampaignStopped when no scheduler
    answers (one line, never the bytes the other end sent)."""
    from distributed import Client
    from distributed.comm.addressing import parse_address, parse_host_port
    parse_host_port(parse_address(address)[1])       # ValueError: a usage error
    try:
        probe = subprocess.run([sys.executable, '-c', _PROBE, address, str(timeout)],
                               capture_output=True, text=True, timeout=timeout + PROBE_START)
        answer = (probe.stdout.strip().splitlines() or [f'the probe failed ({probe.returncode})'])
        reason = None if answer[-1] == 'ok' else answer[-1][:200]
    except subprocess.TimeoutExpired:
        reason = f'no answer within {timeout:g} s'
    if reason is not None:
        if reason.startswith(('TimeoutError', 'CancelledError')):
            reason = f'no answer within {timeout:g} s'
        raise CampaignStopped(f'cannot use the scheduler at {address[:100]}: {reason}; '
                              'nothing was run')
    return Client(address, timeout=timeout)


@dataclass(frozen=True)
class Outcome:
    """What a campaign call did: runs in the table, run now, and where the results are."""

    runs: int
    ran: int
    results: Path
    unreadable: tuple     #: parts left out of the table (unreadable when it was made)
    set_aside: tuple      #: parts set aside before running, whose runs were run again


@contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None,
                timeout: float = CONNECT_TIMEOUT):
    """A ``distributed.Client``: to ``scheduler`` (an address) when given, within
    ``timeout`` s (:func:`connect`), else to an embedded LocalCluster of ``workers``
    single-threaded processes (default: one per core)."""
    from distributed import Client, LocalCluster
    if scheduler:
        # a lost scheduler is answered in one line (CampaignStopped), not by the client's
        # logged reconnect tracebacks (Dask's logging config sets each of its loggers' level)
        for name in [n for n in logging.Logger.manager.loggerDict if n.startswith('distributed')]:
            logging.getLogger(name).setLevel(logging.CRITICAL)
        # entered, so it is the current client (as_completed and results use that one,
        # not a client the caller may have entered before)
        with connect(scheduler, timeout) as client:
            yield client
        return
    n = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                      dashboard_address=':0', silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        yield client


def batch_size(todo: int, workers: int) -> int:
    """Runs per task: enough tasks to share out evenly, none over MAX_BATCH."""
    return max(1, min(MAX_BATCH, todo // (IN_FLIGHT_PER_WORKER * max(workers, 1)) or 1))


def warm_up(plan: Plan) -> None:
    """Compile (or load from the on-disk cache) the closed loop here once, so the workers
    load it from the cache rather than all compiling it at the same time."""
    flight = plan.spec.flight.flight
    fly(XCellModel(plan.spec.params), replace(flight, duration=2.0 / flight.control_rate),
        plan.design)


def run_campaign(spec: CampaignSpec, out, scheduler: str | None = None,
                 workers: int | None = None, batch: int | None = None,
                 progress: bool = True, timeout: float = CONNECT_TIMEOUT) -> Outcome:
    """Run the runs of ``spec`` that ``out`` does not hold yet, then write
    ``out/results.parquet`` with every run once; returns what it did. CampaignStopped
    when the cluster cannot be reached or is lost (the finished parts are kept)."""
    with ResultStore(out, spec) as store:
        todo = sorted(set(range(spec.runs)) - store.done())
        if todo:
            plan = prepare(spec)
            warm_up(plan)
            with dask_client(scheduler, workers, timeout) as client:
                _run(client, plan, store, todo, batch, progress)
        table = store.table(spec.runs)
        return Outcome(table.num_rows, len(todo), store.write_results(table),
                       tuple(store.unreadable), tuple(store.set_aside))


def _run(client, plan: Plan, store: ResultStore, todo: list, batch: int | None,
         progress: bool) -> None:
    """Submit the batches of ``todo``, at most IN_FLIGHT_PER_WORKER per worker at a time,
    and write each as it finishes."""
    from distributed import as_completed
    workers = max(len(client.scheduler_info().get('workers', {})), 1)
    size = batch or batch_size(len(todo), workers)
    batches = [todo[k:k + size] for k in range(0, len(todo), size)]
    [shared] = client.scatter([plan], broadcast=True)
    window = IN_FLIGHT_PER_WORKER * workers
    pending = iter(batches)

    def submit(indices):
        return client.submit(run_batch, shared, indices, pure=False)

    done = 0
    try:
        running = as_completed([submit(b) for b in itertools.islice(pending, window)])
        with tqdm(total=len(todo), unit='run', desc=plan.spec.name[:30], disable=not progress,
                  mininterval=0.5) as bar:
            for future in running:
                rows = future.result()
                store.write(rows)
                done += len(rows)
                bar.update(len(rows))
                future.release()
                following = next(pending, None)
                if following is not None:
                    running.add(submit(following))
    except (OSError, CancelledError, TimeoutError) as err:
        # distributed's CommClosedError is an OSError, its FutureCancelledError a CancelledError
        raise CampaignStopped(f'the cluster was lost after {done} of the {len(todo)} runs to do '
                              f'({type(err).__name__}: {_first_line(err)}); the finished runs '
                              'are kept: run the same command again to resume') from None
