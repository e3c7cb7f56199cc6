"""A campaign's results folder: one Parquet part per finished batch, written atomically.

    DIR/campaign.json        the campaign's identity (spec and parameter-set digests)
    DIR/parts/part-*.parquet one per finished batch, each row one run
    DIR/results.parquet      every run once, in run order (written at the end)

A part is written to a temporary name and renamed into place, so a crash leaves whole
parts only: it loses the batches in flight. A resume reads every part in full, page
checksums verified (parts are written with them); a part that cannot be read is set
aside as ``part-*.parquet.unreadable`` (kept, never deleted) and its runs are run again.
A folder that holds another campaign (another spec, or a parameter set whose files
changed) is refused rather than mixed, and a folder has one writer at a time: DIR/.lock
is held (flock) while a campaign runs, and a second one is refused with the holder's PID.
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import os
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from heli_control.campaign.checks import SpecError
from heli_control.campaign.metrics import METRICS
from heli_control.campaign.spec import CampaignSpec

from .run import MODAL_LISTS

IDENTITY = 'campaign.json'
RESULTS = 'results.parquet'
LOCK = '.lock'
#: The suffix a part that cannot be read is set aside under.
SET_ASIDE = '.unreadable'


def schema(spec: CampaignSpec) -> pa.Schema:
    """The columns of a campaign's rows: run, the draws, outcome, metrics and modes."""
    return pa.schema(
        [('run', pa.int64())]
        + [(d.name, pa.float64()) for d in spec.uncertain]
        + [('outcome', pa.string()), ('message', pa.string()), ('passed', pa.bool_())]
        + [(name, pa.float64()) for name in METRICS]
        + [(name, pa.list_(pa.float64())) for name in MODAL_LISTS])


def identity(spec: CampaignSpec) -> dict:
    """What makes two runs of a folder the same campaign: the spec without its run count
    (a campaign may be extended) and the content of the parameter-set files."""
    document = {k: v for k, v in spec.document.items() if k != 'runs'}
    text = json.dumps(document, sort_keys=True, default=str)
    return {'name': spec.name, 'spec_sha256': hashlib.sha256(text.encode()).hexdigest(),
            'parameter_files_sha256': list(spec.parameter_digests)}


def _atomic_write(path: Path, write) -> None:
    """``write(tmp)`` then rename onto ``path`` (same folder): whole or absent."""
    tmp = path.with_name(f'.{path.name}.tmp')
    write(tmp)
    with open(tmp, 'rb') as handle:
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def _lock(out: Path) -> int:
    """Hold ``out``/.lock (flock, released when the process ends however it ends); the
    file descriptor. SpecError naming the holder's PID when another process holds it."""
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.read(fd, 20).decode(errors='replace').strip() or 'unknown'
        os.close(fd)
        raise SpecError(f'{out} is in use by another heli campaign (process {holder[:12]}): '
                        'one campaign writes a folder at a time; wait for it or use another '
                        '--out') from None
    os.ftruncate(fd, 0)
    os.write(fd, str(os.getpid()).encode())
    return fd


class ResultStore:
    """The results folder ``out`` of ``spec`` (created and locked; SpecError when it
    holds another campaign or another process writes it). :meth:`close` releases it."""

    def __init__(self, out, spec: CampaignSpec):
        self.out = Path(out)
        self.parts = self.out / 'parts'
        self.schema = schema(spec)
        self.parts.mkdir(parents=True, exist_ok=True)
        self._lock = _lock(self.out)
        try:
            self._open(spec)
        except BaseException:
            self.close()
            raise
        self.unreadable: list[str] = []
        self.set_aside: list[str] = []

    def close(self) -> None:
        """Release the folder's lock."""
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _open(self, spec: CampaignSpec) -> None:
        mine = identity(spec)
        path = self.out / IDENTITY
        if path.exists():
            try:
                theirs = json.loads(path.read_text())
            except (OSError, ValueError) as err:
                raise SpecError(f'{path}: not a campaign folder ({type(err).__name__})') from err
            if theirs != mine:
                raise SpecError(f'{self.out} holds another campaign ({str(theirs.get("name"))[:60]!r}'
                                ' with another spec or parameter set): use a new --out folder')
        else:
            _atomic_write(path, lambda tmp: tmp.write_text(json.dumps(mine, indent=2)))
        for stale in self.parts.glob('.*.tmp'):      # a part cut short by a crash
            stale.unlink()

    def _part_files(self) -> list[Path]:
        return sorted(self.parts.glob('part-*.parquet'))

    def _read(self, path: Path):
        """A part's table, read in full with its page checksums verified, or None (noted
        in ``unreadable``) when it is not a whole Parquet file of this campaign's schema."""
        try:
            if not pq.read_schema(path).equals(self.schema):
                raise ValueError('another schema')
            table = pq.read_table(path, page_checksum_verification=True)
            table.validate(full=True)
            return table
        except (OSError, ValueError, pa.ArrowException):
            self.unreadable.append(path.name)
            return None

    def done(self) -> set[int]:
        """The indices of the runs the parts hold. A part that cannot be read in full is
        set aside (renamed ``*.unreadable``, listed in ``set_aside``), so its runs are run
        again."""
        runs: set[int] = set()
        for path in self._part_files():
            table = self._read(path)
            if table is None:
                os.replace(path, path.with_name(path.name + SET_ASIDE))
                self.set_aside.append(path.name)
            else:
                runs.update(table.column('run').to_pylist())
        return runs

    def write(self, rows: list[dict]) -> Path:
        """One part of ``rows`` (a finished batch), atomically."""
        first, last = rows[0]['run'], rows[-1]['run']
        path = self.parts / f'part-{first:07d}-{last:07d}.parquet'
        table = pa.Table.from_pylist(rows, schema=self.schema)
        _atomic_write(path, lambda tmp: pq.write_table(table, tmp, write_page_checksum=True))
        return path

    def table(self, runs: int) -> pa.Table:
        """Every run below ``runs`` once, in run order (a run in two parts counts once)."""
        self.unreadable = []
        tables = [t for t in (self._read(p) for p in self._part_files()) if t is not None]
        if not tables:
            return self.schema.empty_table()
        table = pa.concat_tables(tables)
        table = table.take(pc.sort_indices(table, [('run', 'ascending')]))
        run = table.column('run').to_numpy()
        keep = [k for k in range(len(run)) if run[k] < runs and (k == 0 or run[k] != run[k - 1])]
        return table.take(pa.array(keep, pa.int64()))

    def write_results(self, table: pa.Table) -> Path:
        """DIR/results.parquet: the campaign's table, atomically."""
        path = self.out / RESULTS
        _atomic_write(path, lambda tmp: pq.write_table(table, tmp))
        return path
