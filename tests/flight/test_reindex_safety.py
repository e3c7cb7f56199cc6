"""heli reindex never makes a bag worse (issue 14): complete and recording bags are left
alone, the original is kept byte for byte, damage ends the scan without a traceback."""
import shutil

import pytest
import yaml
from test_bag_writer import _read, _write

from heli_flight_test.reindex import BagComplete, BagDamaged, mcap_file, reindex


def _files(path):
    return {p.relative_to(path): p.read_bytes() for p in sorted(path.rglob('*')) if p.is_file()}


def _killed(tmp_path, name='cut'):
    """A copy of a bag as a SIGKILL leaves it: flushed chunks, no summary, no metadata."""
    writer, written = _write(tmp_path / 'source', messages=200, flush_every=10)
    writer._writer.storage.bio.flush()
    bag = tmp_path / name
    bag.mkdir()
    data = mcap_file(tmp_path / 'source').read_bytes()
    (bag / f'{name}.mcap').write_bytes(data[:int(len(data) * 0.8)])
    return bag, written


def test_a_complete_bag_is_left_as_it_is(tmp_path):
    writer, _ = _write(tmp_path / 'good')
    writer.close()
    before = _files(tmp_path / 'good')
    with pytest.raises(BagComplete, match='nothing to reindex'):
        reindex(tmp_path / 'good')
    assert _files(tmp_path / 'good') == before
    assert not list(tmp_path.glob('good.damaged*'))


def test_a_bag_being_recorded_is_refused(tmp_path):
    writer, _ = _write(tmp_path / 'live')
    writer.flush()
    before = _files(tmp_path / 'live')
    with pytest.raises(BagDamaged, match='being recorded'):
        reindex(tmp_path / 'live')
    assert _files(tmp_path / 'live') == before
    writer.close()          # the recorder finishes its bag as if nothing had happened
    assert len(_read(tmp_path / 'live')) == writer.message_count


def test_the_original_is_kept_whole_under_a_free_name(tmp_path):
    bag, written = _killed(tmp_path)
    original = _files(bag)
    (tmp_path / 'cut.damaged').mkdir()          # from an earlier recovery
    found = reindex(bag)
    assert found.kept == tmp_path / 'cut.damaged.1'
    assert _files(found.kept) == original
    assert _read(bag) == written[:found.messages]
    # the new bag's file is named as the bag (issue 26: it kept the hidden build name,
    # .cut.reindex-PID.mcap, and ls cut/*.mcap showed nothing), metadata.yaml names it,
    # and the build folder is gone
    assert sorted(p.name for p in bag.iterdir()) == ['cut.mcap', 'metadata.yaml']
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['relative_file_paths'] == ['cut.mcap']
    assert not [p for p in tmp_path.iterdir() if p.name.startswith('.')]


def test_a_corrupt_schema_id_ends_the_scan_cleanly(tmp_path):
    bag, written = _killed(tmp_path)
    mcap = mcap_file(bag)
    data = bytearray(mcap.read_bytes())
    # the first channel record (opcode 0x04) names schema id 1: make it 999
    at = data.index(b'\x04', 8)
    data[at + 9 + 2:at + 9 + 4] = (999).to_bytes(2, 'little')
    mcap.write_bytes(bytes(data))
    original = _files(bag)
    found = reindex(bag)
    assert _files(found.kept) == original
    assert _read(bag) == written[:found.messages]     # what came before the damage, if any


def test_garbage_gives_an_error_and_touches_nothing(tmp_path):
    bag = tmp_path / 'junk'
    bag.mkdir()
    (bag / 'junk.mcap').write_bytes(b'\x89MCAP0\r\n' + bytes(range(256)) * 4)
    original = _files(bag)
    found = reindex(bag)
    assert found.messages == 0 and _files(found.kept) == original


def test_a_failed_rebuild_leaves_only_the_original(tmp_path, monkeypatch):
    from heli_flight_test import reindex as module
    bag, _ = _killed(tmp_path)
    original = _files(bag)

    def broken(*_):
        raise BagDamaged('verification failed')

    monkeypatch.setattr(module, '_verify', broken)
    with pytest.raises(BagDamaged):
        reindex(bag)
    assert _files(bag) == original
    assert sorted(p.name for p in tmp_path.iterdir()) == ['cut', 'source']
    shutil.rmtree(tmp_path / 'source')
