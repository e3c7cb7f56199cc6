"""Campaigns on real Dask clusters: the same table on 1 and 2 workers, a worker killed
mid-campaign, a campaign killed and resumed, and a folder that holds another campaign."""
import os
import signal
import subprocess
import sys
import threading
import time

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from conftest import executable
from heli_control.campaign.checks import SpecError
from heli_control.campaign.spec import load
from heli_tools.campaign.report import write_report
from heli_tools.campaign.runner import dask_client, run_campaign
from heli_tools.campaign.store import ResultStore

RUNS = 50
#: A short campaign: 8-s flights in moderate turbulence with a step at 3 s, five quantities
#: drawn (the parameters, the servos, the wind).
SPEC = {
    'name': 'test-campaign', 'runs': RUNS, 'seed': 5,
    'uncertain': {'m': {'distribution': 'normal', 'std': 0.4, 'bounds': [7.0, 9.5]},
                  'K_beta': {'distribution': 'uniform', 'low': 40.0, 'high': 70.0},
                  'servo_wn': {'distribution': 'normal', 'std': 4.0, 'bounds': [25.0, 50.0]},
                  'wind_speed': {'distribution': 'uniform', 'low': 0.0, 'high': 3.0},
                  'wind_from_deg': {'distribution': 'uniform', 'low': 0.0, 'high': 360.0}},
    'flight': {'duration': 8.0, 'hold_window': [1.0, 3.0],
               'setpoints': [{'time': 3.0, 'east': 1.5}]},
    'air': {'turbulence': 'moderate'},
    'requirements': {'hold_error_max': {'max': 0.3}, 'overshoot': {'max': 0.2}},
}


def _spec_file(folder, **changes):
    path = folder / 'spec.yaml'
    path.write_text(yaml.safe_dump({**SPEC, **changes}))
    return path


@pytest.fixture(scope='module')
def reference(tmp_path_factory):
    """The campaign on one worker: the table every other way of running it must equal."""
    folder = tmp_path_factory.mktemp('one-worker')
    spec = load(_spec_file(folder))
    outcome = run_campaign(spec, folder / 'out', workers=1, progress=False)
    assert outcome.runs == outcome.ran == RUNS
    return spec, pq.read_table(outcome.results)


def _check_complete(table, reference_table):
    runs = table.column('run').to_pylist()
    assert runs == list(range(RUNS))            # every run exactly once: no gaps, no duplicates
    # and row for row the same values (pandas' equals takes NaN for NaN where Arrow's does
    # not: a truth-flown campaign's estimate metrics are NaN)
    assert table.schema == reference_table.schema
    assert table.to_pandas().equals(reference_table.to_pandas())


@pytest.mark.cluster
def test_two_workers_give_the_table_of_one(reference, tmp_path):
    spec, table = reference
    outcome = run_campaign(spec, tmp_path / 'out', workers=2, progress=False)
    _check_complete(pq.read_table(outcome.results), table)
    frame = table.to_pandas()
    assert set(frame['outcome']) == {'completed'}
    assert frame['m'].nunique() == RUNS                   # each run drew its own values
    assert (frame['hold_error_max'] > 0).all() and (frame['stability_margin'] > 0).all()
    # the report: outcomes, the pass fraction, the figures
    report = write_report(spec, table, tmp_path / 'out', 'heli campaign spec.yaml')
    text = report.read_text()
    assert f'| completed | {RUNS} |' in text and 'all, and completed' in text
    for figure in ('metrics.png', 'eigenvalues.png', 'influence.png'):
        assert (tmp_path / 'out' / 'figures' / figure).stat().st_size > 10_000


@pytest.mark.cluster
def test_a_worker_killed_mid_campaign_costs_nothing(reference, tmp_path):
    spec, table = reference
    out = tmp_path / 'out'
    killed = {}
    with dask_client(workers=2) as client:
        pids = list(client.run(os.getpid).values())

        def kill_when_started():
            # once three of the 50 one-run batches are in, SIGKILL one worker process
            deadline = time.monotonic() + 60.0
            while time.monotonic() < deadline:
                parts = list((out / 'parts').glob('part-*.parquet')) if out.exists() else []
                if len(parts) >= 3:
                    killed['parts'] = len(parts)
                    os.kill(pids[0], signal.SIGKILL)
                    return
                time.sleep(0.002)

        killer = threading.Thread(target=kill_when_started)
        killer.start()
        outcome = run_campaign(spec, out, scheduler=client.scheduler.address, batch=1,
                               progress=False)
        killer.join()
    assert 3 <= killed['parts'] < RUNS, 'the worker was not killed mid-campaign'
    _check_complete(pq.read_table(outcome.results), table)


@pytest.mark.cluster
def test_a_campaign_killed_and_resumed_equals_an_uninterrupted_one(reference, tmp_path):
    spec, table = reference
    out = tmp_path / 'out'
    argv = [executable('heli_tools', 'heli'), 'campaign', _spec_file(tmp_path), '--out', out,
            '--workers', '1', '--batch', '2', '--quiet', '--no-report']
    proc = subprocess.Popen([str(a) for a in argv], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and len(list(out.glob('parts/part-*'))) < 4:
        assert proc.poll() is None, 'the campaign ended before it could be killed'
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)           # the driver and its cluster, at once
    proc.wait()
    with ResultStore(out, spec) as store:
        done = store.done()
    assert 8 <= len(done) < RUNS, 'not killed mid-campaign'
    (out / 'parts' / '.part-0000048-0000049.parquet.tmp').write_bytes(b'cut short')
    outcome = run_campaign(spec, out, workers=1, progress=False)
    assert outcome.ran == RUNS - len(done)         # only the runs not done were run
    _check_complete(pq.read_table(outcome.results), table)
    assert not list(out.glob('parts/.*.tmp'))


@pytest.mark.cluster
def test_a_folder_of_another_campaign_is_refused_and_a_bad_part_is_left_out(reference, tmp_path):
    spec, table = reference
    out = tmp_path / 'out'
    ResultStore(out, spec).close()
    other = load(_spec_file(tmp_path, seed=6))
    with pytest.raises(SpecError, match='holds another campaign'):
        ResultStore(out, other)
    # more runs of the same campaign resume there (the run count is not its identity)
    store = ResultStore(out, spec.with_runs(RUNS + 10))
    (out / 'parts' / 'part-0000000-0000009.parquet').write_bytes(b'not parquet')
    pq.write_table(pa.table({'run': [3]}), out / 'parts' / 'part-0000003-0000003.parquet')
    assert store.done() == set()
    bad = ['part-0000000-0000009.parquet', 'part-0000003-0000003.parquet']
    assert sorted(store.set_aside) == bad
    # set aside, not deleted: the bytes are kept under another name
    assert (out / 'parts' / f'{bad[0]}.unreadable').read_bytes() == b'not parquet'
    assert not list(out.glob('parts/part-*.parquet'))
    store.close()


def _corrupt_column(path, column: str) -> None:
    """Flip bytes in the middle of ``column``'s data in every row group: the footer and
    the other columns (run among them) stay intact."""
    meta = pq.ParquetFile(path).metadata
    data = bytearray(path.read_bytes())
    index = meta.schema.names.index(column)
    for group in range(meta.num_row_groups):
        chunk = meta.row_group(group).column(index)
        middle = chunk.data_page_offset + chunk.total_compressed_size // 2
        for k in range(middle, middle + 4):
            data[k] ^= 0xFF
    path.write_bytes(bytes(data))


@pytest.mark.cluster
def test_a_part_corrupt_in_its_data_is_set_aside_and_its_runs_run_again(reference, tmp_path):
    """Issue 26: a part damaged in its data, footer and run column intact, was counted as
    done (only its run column was read): its runs were never run again, and every later
    resume ended 518 of 520 with exit 1. Parts carry page checksums and a resume reads
    them in full."""
    spec, table = reference
    out = tmp_path / 'out'
    first = run_campaign(spec.with_runs(10), out, workers=1, batch=5, progress=False)
    assert first.ran == 10
    part = out / 'parts' / 'part-0000005-0000009.parquet'
    before = pq.read_table(part).column('run').to_pylist()
    _corrupt_column(part, 'hold_error_max')
    assert pq.read_table(part, columns=['run']).column('run').to_pylist() == before
    outcome = run_campaign(spec, out, workers=1, progress=False)
    assert outcome.set_aside == (part.name,)
    assert outcome.ran == RUNS - 5                 # the 40 new runs and the 5 set aside
    _check_complete(pq.read_table(outcome.results), table)
    again = run_campaign(spec, out, workers=1, progress=False)
    assert (again.ran, again.set_aside, again.unreadable) == (0, (), ())


def test_one_writer_per_campaign_folder(reference, tmp_path):
    """Issue 26: two campaigns on one --out deleted each other's parts in flight and did
    the work two or three times. The second is refused, naming the holder."""
    spec, _ = reference
    out = tmp_path / 'out'
    with ResultStore(out, spec):
        with pytest.raises(SpecError, match=f'in use by another heli campaign .process {os.getpid()}'):
            ResultStore(out, spec)
        done = subprocess.run([str(executable('heli_tools', 'heli')), 'campaign',
                               str(_spec_file(tmp_path)), '--out', str(out), '--quiet'],
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 2 and 'in use by another heli campaign' in done.stderr
        assert 'Traceback' not in done.stderr
    ResultStore(out, spec).close()                 # free again once the first has let go


def campaign_process(tmp_path, *options, timeout=120):
    """``heli campaign`` of the test spec into tmp_path/out as a process: (the completed
    process, its wall time [s])."""
    argv = [str(executable('heli_tools', 'heli')), 'campaign', str(_spec_file(tmp_path)),
            '--out', str(tmp_path / 'out'), '--quiet', '--no-report', *options]
    start = time.monotonic()
    done = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
    return done, time.monotonic() - start


#: A cluster of its own process group (its workers are spawned: the script needs the guard).
CLUSTER = ('import time\n'
           'from distributed import LocalCluster\n'
           'if __name__ == "__main__":\n'
           '    c = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, '
           'dashboard_address=":0")\n'
           '    print(c.scheduler_address, flush=True)\n'
           '    time.sleep(600)\n')


@pytest.mark.cluster
def test_a_scheduler_killed_mid_campaign_ends_it_resumable(reference, tmp_path):
    spec, table = reference
    script = tmp_path / 'cluster.py'
    script.write_text(CLUSTER)
    cluster = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True, start_new_session=True)
    try:
        address = cluster.stdout.readline().strip()
        assert address.startswith('tcp://'), 'the cluster did not start'
        out = tmp_path / 'out'
        killed = {}

        def kill_when_started():
            deadline = time.monotonic() + 120.0
            while time.monotonic() < deadline:
                if len(list(out.glob('parts/part-*.parquet'))) >= 3:
                    killed['at'] = time.monotonic()
                    os.killpg(cluster.pid, signal.SIGKILL)   # scheduler, nanny, worker
                    return
                time.sleep(0.005)

        killer = threading.Thread(target=kill_when_started)
        killer.start()
        done, _ = campaign_process(tmp_path, '--scheduler', address, '--batch', '1',
                            '--connect-timeout', '3', timeout=180)
        killer.join()
        ended = time.monotonic()
    finally:
        if cluster.poll() is None:
            os.killpg(cluster.pid, signal.SIGKILL)
        cluster.wait()
    assert 'at' in killed, 'the scheduler was not killed mid-campaign'
    assert done.returncode == 1, done.stderr[-500:]
    assert 'Traceback' not in done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert 'the cluster was lost after' in last and 'run the same command again to resume' in last
    assert ended - killed['at'] < 60.0          # the reconnect window (3 s) and the close
    outcome = run_campaign(spec, tmp_path / 'out', workers=1, progress=False)
    assert 0 < outcome.ran < RUNS
    _check_complete(pq.read_table(outcome.results), table)


def test_a_bad_spec_is_refused_before_anything_runs(tmp_path):
    bad = _spec_file(tmp_path, uncertain={'m': {'distribution': 'normal', 'std': 1.0}})
    done = subprocess.run([str(executable('heli_tools', 'heli')), 'campaign', str(bad), '--out',
                           str(tmp_path / 'out')], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert 'm must stay > 0' in done.stderr
    assert not (tmp_path / 'out').exists()


@pytest.mark.parametrize('options, says', [
    (['--workers', '0'], '--workers: 0 is not in'),
    (['--runs', '-5'], '--runs: -5 is not in'),
    (['--runs', 'nan'], '--runs: not an integer'),
    (['--batch', '1e99'], '--batch: not an integer'),
    (['--scheduler', 'not an address!'], 'missing port'),
    (['--workers', '2', '--scheduler', 'tcp://127.0.0.1:9'], '--workers sizes the embedded'),
    (['--workers', str((os.cpu_count() or 1) + 1)], 'at most one per core'),
    (['--connect-timeout', '0'], '--connect-timeout'),
])
def test_bad_options_are_refused_with_the_reason(tmp_path, options, says):
    done = subprocess.run([str(executable('heli_tools', 'heli')), 'campaign',
                           str(_spec_file(tmp_path)), '--out', str(tmp_path / 'out'), *options],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and says in done.stderr
    assert 'Traceback' not in done.stderr


def test_an_unwritable_results_folder_is_refused(tmp_path):
    (tmp_path / 'out').write_text('a file, not a folder')
    done = subprocess.run([str(executable('heli_tools', 'heli')), 'campaign',
                           str(_spec_file(tmp_path)), '--out', str(tmp_path / 'out')],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and 'cannot use' in done.stderr
    assert (tmp_path / 'out').read_text() == 'a file, not a folder'
