import numpy as np
from filament_lab_bags.frames import FrameAssembler

A, B = np.zeros((1, 2)), np.ones((2, 2))


def test_pairs_by_stamp_in_either_order():
    asm = FrameAssembler()
    assert list(asm.push_chain(1, A)) == []
    (frame,) = asm.push_tracers(1, B)
    assert frame.stamp_ns == 1 and frame.beads is A and frame.tracers is B
    assert list(asm.push_tracers(2, B)) == []
    (frame,) = asm.push_chain(2, A)
    assert frame.stamp_ns == 2 and asm.completed_with_stale == 0


def test_missing_partner_is_completed_with_latest_half():
    asm = FrameAssembler()
    list(asm.push_chain(1, A))
    list(asm.push_tracers(1, B))
    list(asm.push_tracers(2, B * 2))  # its /chain never comes
    frames = list(asm.push_chain(3, A * 3)) + list(asm.push_tracers(3, B * 3))
    assert [f.stamp_ns for f in frames] == [2, 3]
    assert np.array_equal(frames[0].beads, A) and np.array_equal(frames[0].tracers, B * 2)
    assert asm.completed_with_stale == 1


def test_half_never_seen_is_dropped_and_finish_flushes():
    asm = FrameAssembler()
    assert list(asm.push_tracers(1, B)) == []
    assert list(asm.finish()) == []
    asm = FrameAssembler(max_pending=2)
    list(asm.push_chain(0, A))
    list(asm.push_tracers(0, B))
    out = [f for s in (1, 2, 3) for f in asm.push_tracers(s, B)]
    assert [f.stamp_ns for f in out] == [1]
    assert [f.stamp_ns for f in asm.finish()] == [2, 3]
