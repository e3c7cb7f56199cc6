"""Run a campaign on Dask: an embedded ``LocalCluster`` by default, or any scheduler.

The runs left to do (those the results folder does not hold yet) are cut into batches,
one Dask task each; this process writes each finished batch as a Parquet part
(:class:`.store.ResultStore`), so the results stay on the machine that asked for them
whatever cluster ran them. Dask does the scheduling and reruns the tasks of a worker
that dies; a run's result depends only on the spec, the seed and its index, so the
table is the same whatever the number of workers or the order they finish in.
"""
from __future__ import annotations

import itertools
import logging
import os
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path

from tqdm import tqdm

from heli_control.closed_loop import fly
from heli_dynamics.model import XCellModel

from .run import Plan, prepare, run_batch
from .spec import CampaignSpec
from .store import ResultStore

#: Batches in flight per worker (enough to keep each busy while results come back).
IN_FLIGHT_PER_WORKER = 4
#: Largest batch [runs] (about a second of work each): a killed worker loses little.
MAX_BATCH = 25
#: Wall time [s] to reach a given scheduler.
CONNECT_TIMEOUT = 30.0


@dataclass(frozen=True)
class Outcome:
    """What a campaign call did: runs in the table, run now, and where the results are."""

    runs: int
    ran: int
    results: Path
    unreadable: tuple


@contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None):
    """A ``distributed.Client``: to ``scheduler`` (an address) when given, else to an
    embedded LocalCluster of ``workers`` single-threaded processes (default: one per core)."""
    from distributed import Client, LocalCluster
    if scheduler:
        with Client(scheduler, timeout=CONNECT_TIMEOUT) as client:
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
                 progress: bool = True) -> Outcome:
    """Run the runs of ``spec`` that ``out`` does not hold yet, then write
    ``out/results.parquet`` with every run once; returns what it did."""
    store = ResultStore(out, spec)
    todo = sorted(set(range(spec.runs)) - store.done())
    if todo:
        plan = prepare(spec)
        warm_up(plan)
        with dask_client(scheduler, workers) as client:
            _run(client, plan, store, todo, batch, progress)
    table = store.table(spec.runs)
    return Outcome(table.num_rows, len(todo), store.write_results(table),
                   tuple(store.unreadable))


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

    running = as_completed([submit(b) for b in itertools.islice(pending, window)])
    with tqdm(total=len(todo), unit='run', desc=plan.spec.name[:30], disable=not progress,
              mininterval=0.5) as bar:
        for future in running:
            rows = future.result()
            store.write(rows)
            bar.update(len(rows))
            future.release()
            following = next(pending, None)
            if following is not None:
                running.add(submit(following))
