"""Make a bag whose recorder was killed (no MCAP summary, no metadata.yaml) complete again.

The counterpart of ``ros2 bag reindex`` for the recorder's MCAP files. The file is read
record by record from the start; every complete chunk (and the schemas and channels it
holds) is kept, and the scan stops at the first record cut short by the kill or
otherwise damaged (a record that does not parse, a channel naming a schema that does
not exist, a message naming a channel that does not exist). The kept messages are
written, byte for byte, into a new bag beside the original (memory holds one chunk at
a time), which is read back and checked; only then is the original directory renamed
``<bag>.damaged`` (``.damaged.1``, ... when that exists), with every byte it had, and
the new bag put in its place.

A bag is never made worse: a complete bag is left as it is, a bag whose recorder is
still writing it (it holds the file's lock) is refused, and a failed rebuild removes
only its own new directory.
"""
from __future__ import annotations

import os
import shutil
import struct
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

from rosbags.highlevel import AnyReader
from rosbags.rosbag2.metadata import parse_qos

from .bag_types import typestore
from .bag_writer import BagWriter, being_written

MAGIC = b'\x89MCAP0\r\n'
SCHEMA, CHANNEL, MESSAGE, CHUNK = 0x03, 0x04, 0x05, 0x06
#: Largest number of ``.damaged.N`` names tried for the kept original.
MAX_KEPT = 1000


class BagDamaged(Exception):
    """The bag cannot be recovered (not MCAP, compressed, being recorded, ...)."""


class BagComplete(Exception):
    """The bag is complete: there is nothing to recover."""


class _Damaged(Exception):
    """A record that does not parse or names what does not exist: the scan ends there."""


@dataclass
class Recovered:
    """What a scan found: schema names by id, channels by id, counts."""

    schemas: dict = field(default_factory=dict)     # id -> message type
    channels: dict = field(default_factory=dict)    # id -> (topic, type, metadata dict)
    messages: int = 0
    complete_chunks: int = 0
    lost_bytes: int = 0                             # bytes after the last good record
    kept: Path | None = None                        # where reindex kept the original


def _string(bio) -> str:
    (size,) = struct.unpack('<I', bio.read(4))
    data = bio.read(size)
    if len(data) != size:
        raise _Damaged('string runs past its record')
    return data.decode()


def _records(bio, end: int):
    """(start, opcode, content) of each complete record up to ``end``; stops at a cut-short one."""
    while bio.tell() + 9 <= end:
        start = bio.tell()
        op, size = struct.unpack('<BQ', bio.read(9))
        if start + 9 + size > end:
            return
        yield start, op, bio.read(size)


def _parse(found: Recovered, bio, end: int, events: list) -> int:
    """Parse records from ``bio`` up to ``end`` into ``found`` and ``events`` (channels
    and messages in file order); returns the offset of the first record not taken."""
    position = bio.tell()
    for start, op, content in _records(bio, end):
        try:
            _parse_record(found, op, BytesIO(content), events)
        except (_Damaged, struct.error, UnicodeDecodeError):
            return start
        position = bio.tell()
    return position


def _parse_record(found: Recovered, op: int, rec, events: list) -> None:
    if op == SCHEMA:
        (sid,) = struct.unpack('<H', rec.read(2))
        found.schemas[sid] = _string(rec)
    elif op == CHANNEL:
        cid, sid = struct.unpack('<HH', rec.read(4))
        topic, _encoding = _string(rec), _string(rec)
        (size,) = struct.unpack('<I', rec.read(4))
        meta, stop = {}, rec.tell() + size
        while rec.tell() < stop:
            key = _string(rec)
            meta[key] = _string(rec)
        if sid not in found.schemas:
            raise _Damaged(f'channel {cid} names schema {sid}, which does not exist')
        found.channels[cid] = (topic, found.schemas[sid], meta)
        events.append(('channel', (cid, topic, found.schemas[sid], meta)))
    elif op == MESSAGE:
        cid, _seq, log_time, _pub = struct.unpack('<HIQQ', rec.read(22))
        if cid not in found.channels:
            raise _Damaged(f'a message names channel {cid}, which does not exist')
        found.messages += 1
        events.append(('message', (cid, log_time, rec.read())))
    elif op == CHUNK:
        _start, _end, _size, _crc = struct.unpack('<QQQI', rec.read(28))
        compression = _string(rec)
        if compression:
            raise BagDamaged(f'compressed ({compression}) chunks are not supported')
        (length,) = struct.unpack('<Q', rec.read(8))
        records = rec.read(length)
        inner = Recovered(dict(found.schemas), dict(found.channels), found.messages)
        taken: list = []
        if len(records) != length or _parse(inner, BytesIO(records), length, taken) != length:
            raise _Damaged('a chunk holds damaged records')
        found.schemas, found.channels, found.messages = inner.schemas, inner.channels, inner.messages
        events.extend(taken)
        found.complete_chunks += 1


def _open_mcap(path):
    """``path`` opened for reading after its MCAP magic; BagDamaged when it has none."""
    bio = Path(path).open('rb')
    if bio.read(len(MAGIC)) != MAGIC:
        bio.close()
        raise BagDamaged(f'{path} is not an MCAP file')
    return bio


def _ignore(*_):
    pass


def scan(path, on_channel=_ignore, on_message=_ignore) -> Recovered:
    """Read the MCAP file ``path`` up to its first incomplete or damaged record, calling
    ``on_channel(id, topic, type, metadata)`` and ``on_message(channel id, log time ns,
    data)`` in file order (a channel before its messages; a chunk's after the whole chunk
    was read)."""
    with _open_mcap(path) as bio:
        end = os.fstat(bio.fileno()).st_size
        found = Recovered()
        position = bio.tell()
        for start, op, content in _records(bio, end):
            events: list = []
            try:
                _parse_record(found, op, BytesIO(content), events)
            except (_Damaged, struct.error, UnicodeDecodeError):
                position = start
                break
            for kind, item in events:
                (on_channel if kind == 'channel' else on_message)(*item)
            position = bio.tell()
        found.lost_bytes = end - position
    return found


def mcap_file(bag: Path) -> Path:
    """The one .mcap file of a bag directory."""
    files = sorted(bag.glob('*.mcap'))
    if len(files) != 1:
        raise BagDamaged(f'{bag}: expected one .mcap file, found {len(files)}')
    return files[0]


def is_complete(bag: Path) -> bool:
    """True when the bag has its metadata.yaml and an MCAP file that closes with the
    magic (its summary and footer were written)."""
    mcap = mcap_file(bag)
    if not (bag / 'metadata.yaml').is_file() or mcap.stat().st_size < 2 * len(MAGIC):
        return False
    with mcap.open('rb') as stream:
        stream.seek(-len(MAGIC), os.SEEK_END)
        return stream.read() == MAGIC


def _kept_name(bag: Path) -> Path:
    """A free ``<bag>.damaged`` name for the original."""
    for k in range(MAX_KEPT):
        name = bag.with_name(bag.name + '.damaged' + (f'.{k}' if k else ''))
        if not name.exists():
            return name
    raise BagDamaged(f'{bag}.damaged ... .damaged.{MAX_KEPT - 1} all exist: move some away')


def _rebuild(source: Path, target: Path) -> Recovered:
    """Write what :func:`scan` finds in ``source`` into the new bag ``target``."""
    writer = BagWriter(target, typestore())
    topics = {}

    def on_channel(cid, topic, msgtype, meta):
        if msgtype not in typestore().types:
            raise BagDamaged(f'{topic}: type {msgtype} unknown to the bag type store')
        writer.add_topic(topic, msgtype, parse_qos(meta.get('offered_qos_profiles', '')))
        topics[cid] = topic

    try:
        found = scan(source, on_channel,
                     lambda cid, log_time, data: writer.write(topics[cid], log_time, data))
    finally:
        writer.close()
    return found


def _verify(target: Path, found: Recovered) -> None:
    """Read the new bag back: every recovered message must be there."""
    with AnyReader([target], default_typestore=typestore()) as reader:
        count = sum(1 for _ in reader.messages())
    if count != found.messages:
        raise BagDamaged(f'the rebuilt bag holds {count} messages, not {found.messages}')


def reindex(bag) -> Recovered:
    """Rebuild the bag directory ``bag`` as a complete bag from what :func:`scan` finds;
    the original is kept whole as ``<bag>.damaged`` (see the module doc).

    BagComplete when there is nothing to do; BagDamaged when it cannot be done.
    """
    bag = Path(bag)
    source = mcap_file(bag)
    _open_mcap(source).close()          # refuse a file that is not MCAP before anything
    if being_written(source):
        raise BagDamaged(f'{bag} is being recorded (its recorder holds the file): stop the '
                         'recorder first')
    if is_complete(bag):
        raise BagComplete(f'{bag} is complete: nothing to reindex, left as it is')
    kept = _kept_name(bag)
    # built as <parent>/.<bag>.reindex-PID/<bag>: the writer names its file after its
    # folder, so the new bag's file is <bag>.mcap (built in the hidden folder itself,
    # it kept the hidden name after the swap, and ls bag/*.mcap showed nothing)
    work = bag.with_name(f'.{bag.name}.reindex-{os.getpid()}')
    target = work / bag.name
    try:
        work.mkdir()
        found = _rebuild(source, target)
        _verify(target, found)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    bag.rename(kept)
    target.rename(bag)
    work.rmdir()
    found.kept = kept
    return found
