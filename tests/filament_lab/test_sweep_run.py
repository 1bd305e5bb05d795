"""filament_lab/sweep_run.py: a run's checkpoints and its once-only finish, the faults an
outside read put in without a test failing (checkpoints resumed oldest first, a finished run
run again). The whole-sweep survival cases are in test_sweep_survives.py."""

import json
import shutil

import pytest
from filament_lab.sweep import expand, load_config
from filament_lab.sweep_run import checkpoints, run_point

from filament_lab import sweep_run

CONFIG = """
duration: 2
checkpoint_every: 0.5
out: {out}
replicas: 1
set:
  n_tracers: 20
  record_every: 0.25
"""


@pytest.fixture
def spec(tmp_path):
    (tmp_path / "s.yaml").write_text(CONFIG.format(out=tmp_path / "out"))
    return expand(load_config(tmp_path / "s.yaml"))[0]


def test_checkpoints_are_listed_newest_first(tmp_path):
    for name in ("checkpoint-0001.npz", "checkpoint-0010.npz", "checkpoint-0002.npz",
                 "checkpoint-x.npz", ".checkpoint-0011.tmp.npz"):
        (tmp_path / name).write_bytes(b"")
    assert [n for n, _ in checkpoints(tmp_path)] == [10, 2, 1]


def test_a_run_resumes_from_its_newest_checkpoint(tmp_path, spec, monkeypatch):
    """A run killed right after its third checkpoint, with the first one still there (a kill
    between writing a checkpoint and removing the one before): it goes on from the third,
    1.5 τ̃, not from 0.5 τ̃."""
    run = tmp_path / "run"
    kept = tmp_path / "first.npz"
    seen = []

    def on_checkpoint():
        seen.append(sorted(p.name for p in run.glob("checkpoint-*.npz")))
        if len(seen) == 1:
            shutil.copy(run / "checkpoint-0001.npz", kept)
        if len(seen) == 3:
            raise KeyboardInterrupt  # the kill

    real = sweep_run._run_bd
    monkeypatch.setattr(sweep_run, "_run_bd",
                        lambda s, d, on_checkpoint=None: real(s, d, on_checkpoint=killing))
    killing = on_checkpoint
    with pytest.raises(KeyboardInterrupt):
        run_point(spec, str(run))
    assert seen[-1] == ["checkpoint-0003.npz"]
    shutil.copy(kept, run / "checkpoint-0001.npz")
    monkeypatch.setattr(sweep_run, "_run_bd", real)
    row = run_point(spec, str(run))
    assert row["starts"] == 2 and row["resumed_from_tau"] == pytest.approx(1.5)
    assert row["duration_tau"] == pytest.approx(2.0) and row["n_frames"] == 9


def test_a_finished_run_is_returned_not_run_again(tmp_path, spec, monkeypatch):
    run = tmp_path / "run"
    first = run_point(spec, str(run))
    bag = (run / "bag" / "metadata.yaml").stat().st_mtime_ns

    def not_again(*args, **kwargs):
        raise AssertionError("a finished run was run again")

    monkeypatch.setattr(sweep_run, "_run_bd", not_again)
    again = run_point(spec, str(run))
    assert again == first
    assert json.loads((run / "run.json").read_text())["starts"] == 1
    assert (run / "bag" / "metadata.yaml").stat().st_mtime_ns == bag
