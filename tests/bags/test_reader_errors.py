"""bags/reader.py on bags a user can get wrong: each exact message, and each warning that says
what a bag lacks (the reprocess command line shows them: tests/analysis/test_reprocess_cli.py).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import yaml
from filament_lab_bags import cdr
from filament_lab_bags.contract import Arena
from filament_lab_bags.errors import BagError, ContractError
from filament_lab_bags.reader import BagFrames, bag_files, torn
from filament_lab_bags.writer import BagWriter, TopicWriter
from mcap.exceptions import EndOfFile

ARENA = Arena(system="sim", arena_diameter_m=1.0, tracer_diameter_m=0.01, n_tracers=3,
              bead_diameter_m=0.02, n_beads=4, contour_length_m=0.06)
TRACERS = np.array([[0.1, 0.0], [0.2, 0.0], [0.0, 0.3]])
BEADS = np.array([[0.03, 0.1], [0.01, 0.1], [-0.01, 0.1], [-0.03, 0.1]])


def _bag(path, n=6, *, arena=True):
    with BagWriter(path, arena=ARENA) as bag:
        if not arena:
            bag._arena_written = True
        for k in range(n):
            bag.write_frame(k * 10**8, tracers_m=TRACERS + 0.001 * k, beads_m=BEADS)
    return path


def _raw_bag(path, messages, *, types=None, chunk_after=()):
    """A bag of (topic, stamp, CDR bytes) as given, through the project's topic writer, with
    a chunk closed after each message numbered in ``chunk_after``."""
    from filament_lab_bags.contract import TOPIC_TYPES

    writer = TopicWriter(path, compress=False)
    writer.open()
    for topic, msgtype in (types or TOPIC_TYPES).items():
        writer.add_topic(topic, msgtype)
    for k, (topic, stamp, data) in enumerate(messages):
        writer.write(topic, stamp, data)
        if k in chunk_after:
            writer.flush()
    writer.close()
    return path


def _pose_array(stamp, xy, frame_id="arena"):
    return cdr.serialize_pose_array(stamp, xy, frame_id=frame_id)


def test_paths_that_are_not_bags_say_which(tmp_path):
    (tmp_path / "notes.txt").write_text("hello")
    (tmp_path / "empty").mkdir()
    cases = [(tmp_path / "missing", f"{tmp_path / 'missing'}: no such file or directory"),
             (tmp_path / "notes.txt", f"{tmp_path / 'notes.txt'}: not an MCAP file"),
             (tmp_path / "empty",
              f"{tmp_path / 'empty'}: not a bag (no .mcap file in the directory)")]
    for path, message in cases:
        with pytest.raises(BagError) as err:
            bag_files(path)
        assert str(err.value) == message


def test_metadata_yaml_orders_the_files_and_is_checked(tmp_path):
    """rosbag2's metadata.yaml lists the files in order (a split bag); a damaged one, or one
    whose list is not of names, falls back to the folder's .mcap files; a name outside the
    bag is refused."""
    bag = _bag(tmp_path / "bag")
    (bag / "bag.mcap").rename(bag / "b_1.mcap")
    shutil.copy(bag / "b_1.mcap", bag / "a_0.mcap")
    meta = bag / "metadata.yaml"
    info = {"rosbag2_bagfile_information": {"relative_file_paths": ["b_1.mcap", "a_0.mcap"]}}
    meta.write_text(yaml.safe_dump(info))
    assert bag_files(bag) == [bag / "b_1.mcap", bag / "a_0.mcap"]  # as listed, not sorted
    for text in ("", "[1, 2]\n", "rosbag2_bagfile_information: {}\n",
                 "rosbag2_bagfile_information:\n  relative_file_paths: [b_1.mcap, 5]\n",
                 "rosbag2_bagfile_information:\n  relative_file_paths: b_1.mcap\n"):
        meta.write_text(text)
        assert bag_files(bag) == [bag / "a_0.mcap", bag / "b_1.mcap"], text
    meta.write_bytes(b"\xff\xfe\x00binary")
    assert bag_files(bag) == [bag / "a_0.mcap", bag / "b_1.mcap"]
    info["rosbag2_bagfile_information"]["relative_file_paths"] = ["b_1.mcap", "../x.mcap"]
    meta.write_text(yaml.safe_dump(info))
    with pytest.raises(BagError) as err:
        bag_files(bag)
    assert str(err.value) == (f"{meta}: relative_file_paths names '../x.mcap', not a file in "
                              "the bag")
    info["rosbag2_bagfile_information"]["relative_file_paths"] = ["b_1.mcap", "a\x00b.mcap"]
    meta.write_text(yaml.safe_dump(info))
    with pytest.raises(BagError) as err:  # a name no file system holds (resolve() refuses it)
        bag_files(bag)
    assert str(err.value).endswith("relative_file_paths names 'a\\x00b.mcap', not a file in "
                                   "the bag")
    info["rosbag2_bagfile_information"]["relative_file_paths"] = ["b_1.mcap", "gone.mcap"]
    meta.write_text(yaml.safe_dump(info))
    assert bag_files(bag) == [bag / "b_1.mcap"]  # a listed file that is not there is skipped


@pytest.mark.parametrize("drop, message", [
    ("/arena", "bag: the bag has no /arena message"),
    ("/chain", "bag: the bag has no /chain messages"),
    ("/tracers", "bag: the bag has no /tracers messages"),
])
def test_a_bag_without_a_contract_topic_names_it(tmp_path, drop, message):
    stamps = [k * 10**8 for k in range(3)]
    messages = [("/arena", 0, cdr.serialize_string(ARENA.to_json()))]
    messages += [(t, s, _pose_array(s, xy)) for s in stamps
                 for t, xy in (("/chain", BEADS), ("/tracers", TRACERS))]
    bag = _raw_bag(tmp_path / "bag", [m for m in messages if m[0] != drop])
    with pytest.raises(ContractError) as err:
        list(BagFrames(bag))
    assert str(err.value) == message


def test_a_contract_topic_of_another_type_is_refused(tmp_path):
    from filament_lab_bags.contract import TOPIC_TYPES

    types = {**TOPIC_TYPES, "/chain": "std_msgs/msg/String"}
    bag = _raw_bag(tmp_path / "bag", [("/arena", 0, cdr.serialize_string(ARENA.to_json()))],
                   types=types)
    with pytest.raises(ContractError) as err:
        list(BagFrames(bag))
    assert str(err.value) == ("bag.mcap: /chain holds std_msgs/msg/String, not "
                              "geometry_msgs/msg/PoseArray")


def test_frames_before_arena_are_held_and_counted(tmp_path):
    """/arena written after the first frames (a recorder that started late): every frame is
    yielded once /arena is known, and counted."""
    stamps = [k * 10**8 for k in range(4)]
    messages = [(t, s, _pose_array(s, xy)) for s in stamps
                for t, xy in (("/chain", BEADS), ("/tracers", TRACERS))]
    messages.insert(4, ("/arena", stamps[2], cdr.serialize_string(ARENA.to_json())))
    frames = BagFrames(_raw_bag(tmp_path / "bag", messages))
    got = []
    for frame in frames:
        assert frames.arena == ARENA  # known before the first frame is handed out
        got.append(frame)
    assert [f.stamp_ns for f in got] == stamps and frames.n_frames == 4
    assert frames.warning is None and frames.pairing_warnings() == []


def test_what_the_pairing_and_the_frame_ids_say(tmp_path):
    """A /chain without its /tracers (completed with the last known ones), a /chain sent twice
    at one stamp before its /tracers (one frame), and messages in another frame than 'arena':
    each said once."""
    messages = [("/arena", 0, cdr.serialize_string(ARENA.to_json()))]
    for k in range(12):
        s = k * 10**8
        messages.append(("/chain", s, _pose_array(s, BEADS, "map" if k == 2 else "arena")))
        if k == 11:
            messages.append(("/chain", s, _pose_array(s, BEADS)))
        if k != 5:
            messages.append(("/tracers", s, _pose_array(s, TRACERS)))
    frames = BagFrames(_raw_bag(tmp_path / "bag", messages))
    assert len(list(frames)) == 12
    assert frames.foreign_frame_ids == {"map"}
    assert frames.pairing_warnings() == [
        "1 of 12 frames paired a /chain with a /tracers message of another stamp (a dropped "
        "message, a bag not written in time order, or the two topics stamped apart): those "
        "frames mix two instants",
        "13 /chain and 11 /tracers messages made only 12 frames: messages that share a stamp "
        "were left out"]
    clean = BagFrames(_bag(tmp_path / "clean"))
    list(clean)
    assert clean.pairing_warnings() == [] and clean.foreign_frame_ids == set()


def test_progress_counts_every_byte_once(tmp_path):
    bag = _bag(tmp_path / "bag", n=40)
    seen = []
    frames = BagFrames(bag, on_bytes=seen.append)
    list(frames)
    assert frames.total_bytes == (bag / "bag.mcap").stat().st_size
    assert sum(seen) == frames.bytes_read and 0.3 * frames.total_bytes < frames.bytes_read
    assert frames.bytes_read <= frames.total_bytes and all(n > 0 for n in seen)


def test_a_torn_bag_before_its_first_frame_is_an_error(tmp_path):
    """Cut before /arena, and cut after /arena but before a whole frame: each says which."""
    messages = [("/arena", 0, cdr.serialize_string(ARENA.to_json()))]
    messages += [(t, s, _pose_array(s, xy)) for s in (0, 10**8)
                 for t, xy in (("/chain", BEADS), ("/tracers", TRACERS))]
    _raw_bag(tmp_path / "bag", messages, chunk_after=(0,))  # /arena in a chunk of its own
    data = (tmp_path / "bag" / "bag.mcap").read_bytes()
    arena_at = data.index(ARENA.to_json().encode()[:20])
    chain_at = data.index(b"arena\x00", arena_at + len(ARENA.to_json()))  # /chain's frame id
    for cut, what in ((arena_at + 5, "/arena"), (chain_at + 5, "a whole frame")):
        (tmp_path / "cut.mcap").write_bytes(data[:cut])
        with pytest.raises(BagError) as err:
            list(BagFrames(tmp_path / "cut.mcap"))
        assert str(err.value) == (f"cut.mcap: the bag is truncated or damaged before {what} "
                                  f"(it ends after {cut} bytes)")


def test_pairing_warnings_before_reading_are_none(tmp_path):
    assert BagFrames(_bag(tmp_path / "bag")).pairing_warnings() == []


def test_the_tear_is_named():
    assert torn(EndOfFile()) == "it ends mid-record"
    assert torn(ValueError("x")) == "a record does not decode"
