
import numpy as np
import pytest
from filament_lab_bags.contract import Arena
from filament_lab_bags.errors import BagError, ContractError, OutputExistsError
from filament_lab_bags.reader import BagFrames, bag_files
from filament_lab_bags.writer import BagWriter, chain_yaw
from support import copy_bag

ARENA = Arena(system="sim", arena_diameter_m=1.0, tracer_diameter_m=0.01, n_tracers=3,
              bead_diameter_m=0.02, n_beads=4, contour_length_m=0.06)


def _write(path, frames=50, arena=ARENA, n_tracers=3, **kw):
    rng = np.random.default_rng(0)
    data = [(k * 10**8, rng.normal(size=(n_tracers, 2)), rng.normal(size=(4, 2)))
            for k in range(frames)]
    with BagWriter(path, arena=arena, **kw) as bag:
        for stamp, tracers, beads in data:
            bag.write_frame(stamp, tracers_m=tracers, beads_m=beads)
    return data


def test_round_trip(tmp_path):
    data = _write(tmp_path / "bag")
    frames = BagFrames(tmp_path / "bag")
    got = list(frames)
    assert frames.arena == ARENA and frames.warning is None
    assert [f.stamp_ns for f in got] == [d[0] for d in data]
    for f, (_, tracers, beads) in zip(got, data):
        assert np.array_equal(f.tracers, tracers) and np.array_equal(f.beads, beads)


def test_bare_mcap_and_directory_without_metadata(tmp_path):
    _write(tmp_path / "bag")
    mcap = tmp_path / "bag" / "bag.mcap"
    assert len(list(BagFrames(mcap))) == 50
    (tmp_path / "bag" / "metadata.yaml").unlink()
    assert bag_files(tmp_path / "bag") == [mcap]
    assert len(list(BagFrames(tmp_path / "bag"))) == 50


def test_truncated_bag_is_read_as_far_as_possible(tmp_path):
    # 600 tracers a frame: rosbags closes a chunk every MiB, about 30 frames.
    _write(tmp_path / "bag", frames=200, n_tracers=600, compress=False)
    mcap = tmp_path / "bag" / "bag.mcap"
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(mcap.read_bytes()[: int(mcap.stat().st_size * 0.6)])
    frames = BagFrames(cut)
    n = len(list(frames))
    assert 60 < n < 130
    assert frames.warning == (f"cut.mcap is truncated or damaged (it ends mid-record: a crash "
                              f"or a cut copy); the {n} frames before it were read")


def test_writer_never_overwrites(tmp_path):
    _write(tmp_path / "bag")
    with pytest.raises(OutputExistsError, match="--force"):
        _write(tmp_path / "bag")
    _write(tmp_path / "bag", frames=5, force=True)
    assert len(list(BagFrames(tmp_path / "bag"))) == 5


def test_not_bags(tmp_path):
    with pytest.raises(BagError, match="no such file"):
        BagFrames(tmp_path / "missing")
    (tmp_path / "notes.txt").write_text("hello")
    with pytest.raises(BagError, match="not an MCAP file"):
        BagFrames(tmp_path / "notes.txt")
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match="no .mcap"):
        BagFrames(tmp_path / "empty")


def test_bag_without_a_contract_topic(tmp_path):
    _write(tmp_path / "bag")
    for topic in ("/tracers", "/chain", "/arena"):
        copy_bag(tmp_path / "bag", tmp_path / topic[1:], drop=topic)
        with pytest.raises(ContractError, match=f"no {topic}"):
            list(BagFrames(tmp_path / topic[1:]))


def test_chain_yaw_points_to_the_head():
    beads = np.array([[2.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    assert np.allclose(chain_yaw(beads), 0.0)
    assert np.allclose(chain_yaw(beads[:, ::-1]), np.pi / 2)
