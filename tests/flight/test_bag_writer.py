"""The bag writer and reindex without ROS: what is flushed survives a cut at any byte."""

import pytest
import yaml
from rosbags.highlevel import AnyReader
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

from heli_flight_test.bag_types import typestore
from heli_flight_test.bag_writer import BagWriter
from heli_flight_test.reindex import mcap_file, reindex, scan

ZERO = QosTime(0, 0)
LATCHED = Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
              ZERO, ZERO, QosLiveliness.AUTOMATIC, ZERO, False)
CLOCK = 'rosgraph_msgs/msg/Clock'
STICKS = 'heli_msgs/msg/StickCommand'


class FakeClock:
    """A monotonic clock the test advances, so flushes happen at known messages."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def _clock_bytes(store, ns):
    msg = store.types[CLOCK](store.types['builtin_interfaces/msg/Time'](ns // 10**9, ns % 10**9))
    return store.serialize_cdr(msg, CLOCK)


def _sticks_bytes(store, k):
    t = store.types
    header = t['std_msgs/msg/Header'](t['builtin_interfaces/msg/Time'](k, 0), '')
    return store.serialize_cdr(t[STICKS](header, 0.1 * k, 0.2, -0.3, 1e-3 * k), STICKS)


def _write(path, messages=200, flush_every=10):
    """A bag with /clock and /cmd_sticks; flushed every ``flush_every`` clock messages."""
    store, clock = typestore(), FakeClock()
    writer = BagWriter(path, store, flush_period=1.0, clock=clock)
    writer.add_topic('/clock', CLOCK, [LATCHED])
    writer.add_topic('/cmd_sticks', STICKS, [LATCHED])
    written = []
    for k in range(messages):
        clock.now = (k // flush_every) * 1.0 + 0.5   # crosses the period every flush_every
        data = _clock_bytes(store, k * 10**7) if k % 2 else _sticks_bytes(store, k)
        topic = '/clock' if k % 2 else '/cmd_sticks'
        writer.write(topic, k * 10**7, data)
        written.append((topic, k * 10**7, data))
    return writer, written


def _read(path):
    with AnyReader([path], default_typestore=typestore()) as reader:
        return [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()]


def test_closed_bag_reads_back_byte_for_byte_with_v9_metadata(tmp_path):
    writer, written = _write(tmp_path / 'bag')
    writer.close()
    assert _read(tmp_path / 'bag') == written
    meta = yaml.safe_load((tmp_path / 'bag' / 'metadata.yaml').read_text())
    info = meta['rosbag2_bagfile_information']
    assert (info['version'], info['storage_identifier'], info['message_count']) == (9, 'mcap', 200)
    topics = {t['topic_metadata']['name']: t['topic_metadata'] for t in info['topics_with_message_count']}
    sticks = topics['/cmd_sticks']
    assert sticks['offered_qos_profiles'][0]['durability'] == 'transient_local'
    # the hash rosidl generated for heli_msgs at build time, not one the bag code computed
    import json
    from pathlib import Path

    from ament_index_python.packages import get_package_share_directory
    generated = json.loads((Path(get_package_share_directory('heli_msgs')) / 'msg'
                            / 'StickCommand.json').read_text())['type_hashes'][0]['hash_string']
    assert sticks['type_description_hash'] == generated


@pytest.mark.parametrize('cut_fraction', [0.15, 0.5, 0.77, 0.999])
def test_cut_file_recovers_every_flushed_chunk(tmp_path, cut_fraction):
    writer, written = _write(tmp_path / 'bag', messages=200, flush_every=10)
    writer._writer.storage.bio.flush()  # as a SIGKILL leaves it: no summary, no metadata.yaml
    bag = tmp_path / 'cut'
    bag.mkdir()
    data = mcap_file(tmp_path / 'bag').read_bytes()
    (bag / 'cut.mcap').write_bytes(data[:int(len(data) * cut_fraction)])
    found = scan(bag / 'cut.mcap')
    reindex(bag)
    recovered = _read(bag)
    assert recovered == written[:len(recovered)], 'recovered messages must be a prefix'
    # a flush happens on the first message of each group of 10, closing the 10 before it,
    # so at most one group plus the message that triggers the next flush is lost
    complete = found.complete_chunks
    assert len(recovered) >= 10 * (complete - 1)
    if cut_fraction > 0.99:
        assert len(written) - len(recovered) <= 11
    assert (tmp_path / 'cut.damaged' / 'cut.mcap').exists()


def test_reindex_of_garbage_says_so(tmp_path):
    from heli_flight_test.reindex import BagDamaged
    bag = tmp_path / 'junk'
    bag.mkdir()
    (bag / 'junk.mcap').write_bytes(b'not an mcap file at all')
    with pytest.raises(BagDamaged, match='not an MCAP file'):
        reindex(bag)


def test_flush_bounds_memory(tmp_path):
    writer, _ = _write(tmp_path / 'bag', messages=2000, flush_every=10)
    chunk = writer._writer.storage.chunk.bio.tell()
    assert chunk < 10 * 200, f'open chunk holds {chunk} bytes: more than ten messages'
    writer.close()
