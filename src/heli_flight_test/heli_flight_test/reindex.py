"""Make a bag whose recorder was killed (no MCAP summary, no metadata.yaml) complete again.

The counterpart of ``ros2 bag reindex`` for the recorder's MCAP files. The file is read
record by record from the start; every complete chunk (and the schemas and channels
it holds) is kept, and the scan stops at the first record cut short by the kill. The
kept messages are written, byte for byte, into a complete bag at the same path as they
are read (memory holds one chunk at a time); the damaged directory is kept as
``<bag>.damaged``.
"""
from __future__ import annotations

import os
import struct
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

from rosbags.rosbag2.metadata import parse_qos

from .bag_types import typestore
from .bag_writer import BagWriter

MAGIC = b'\x89MCAP0\r\n'
SCHEMA, CHANNEL, MESSAGE, CHUNK = 0x03, 0x04, 0x05, 0x06


class BagDamaged(Exception):
    """The file is not an MCAP file this tool can recover."""


@dataclass
class Recovered:
    """What a scan found: schema names by id, channels by id, counts."""

    schemas: dict = field(default_factory=dict)     # id -> message type
    channels: dict = field(default_factory=dict)    # id -> (topic, type, metadata dict)
    messages: int = 0
    complete_chunks: int = 0
    lost_bytes: int = 0                             # bytes after the last complete record


def _string(bio) -> str:
    (size,) = struct.unpack('<I', bio.read(4))
    return bio.read(size).decode()


def _records(bio, end: int):
    """(opcode, content) of each complete record up to ``end``; stops at a cut-short one."""
    while bio.tell() + 9 <= end:
        start = bio.tell()
        op, size = struct.unpack('<BQ', bio.read(9))
        if bio.tell() + size > end:
            bio.seek(start)
            return
        yield op, bio.read(size)


def _read_records(found: Recovered, bio, end: int, on_channel, on_message) -> None:
    for op, content in _records(bio, end):
        rec = BytesIO(content)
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
            found.channels[cid] = (topic, found.schemas[sid], meta)
            on_channel(cid, topic, found.schemas[sid], meta)
        elif op == MESSAGE:
            cid, _seq, log_time, _pub = struct.unpack('<HIQQ', rec.read(22))
            found.messages += 1
            on_message(cid, log_time, rec.read())
        elif op == CHUNK:
            _start, _end, size, _crc = struct.unpack('<QQQI', rec.read(28))
            compression = _string(rec)
            if compression:
                raise BagDamaged(f'compressed ({compression}) chunks are not supported')
            (length,) = struct.unpack('<Q', rec.read(8))
            _read_records(found, BytesIO(rec.read(length)), length, on_channel, on_message)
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
    """Read the MCAP file ``path`` up to its first incomplete record, calling
    ``on_channel(id, topic, type, metadata)`` and ``on_message(channel id, log time ns,
    data)`` in file order (a channel before its messages)."""
    with _open_mcap(path) as bio:
        end = os.fstat(bio.fileno()).st_size
        found = Recovered()
        _read_records(found, bio, end, on_channel, on_message)
        found.lost_bytes = end - bio.tell()
    return found


def mcap_file(bag: Path) -> Path:
    """The one .mcap file of a bag directory."""
    files = sorted(bag.glob('*.mcap'))
    if len(files) != 1:
        raise BagDamaged(f'{bag}: expected one .mcap file, found {len(files)}')
    return files[0]


def reindex(bag) -> Recovered:
    """Rebuild the bag directory ``bag`` as a complete bag from what :func:`scan` finds.

    The damaged directory is kept, renamed to ``<bag>.damaged``.
    """
    bag = Path(bag)
    source = mcap_file(bag)
    _open_mcap(source).close()          # refuse a file that is not MCAP before moving it
    damaged = bag.with_name(bag.name + '.damaged')
    if damaged.exists():
        raise BagDamaged(f'{damaged} exists: move it away first')
    bag.rename(damaged)
    writer = BagWriter(bag, typestore())
    topics = {}

    def on_channel(cid, topic, msgtype, meta):
        writer.add_topic(topic, msgtype, parse_qos(meta.get('offered_qos_profiles', '')))
        topics[cid] = topic

    found = scan(damaged / source.name, on_channel,
                 lambda cid, log_time, data: writer.write(topics[cid], log_time, data))
    writer.close()
    return found
