"""Bad files and flags that once ended in a traceback or a silent surprise: one line, exit 2,
nothing written."""

from pathlib import Path

from support import REFERENCE, assert_one_line_error

BAG = REFERENCE / "glide" / "glide.mcap"


def _binary(tmp_path: Path) -> Path:
    path = tmp_path / "arena.mp4"
    path.write_bytes(BAG.read_bytes()[:3000])  # starts with MCAP's magic: not UTF-8
    return path


def test_a_binary_file_given_as_yaml(cli, tmp_path):
    binary = _binary(tmp_path)
    assert_one_line_error(cli("track", BAG, "--config", binary, "--out", tmp_path / "t"),
                          "not a text file (a configuration file is YAML)")
    assert_one_line_error(cli("sweep", binary), "not a text file (a sweep file is YAML)")
    assert not (tmp_path / "t").exists()


def test_a_text_file_as_checkpoint_is_refused_without_pickle(cli, tmp_path):
    (tmp_path / "c.npz").write_text("hello\n")
    proc = cli("sim", "--duration", "1", "--out", tmp_path / "b", "--resume", tmp_path / "c.npz")
    assert_one_line_error(proc, "not a filament-lab checkpoint (not an .npz archive)")
    assert "pickle" not in proc.stderr and not (tmp_path / "b").exists()


def test_a_checkpoint_in_a_missing_folder_is_refused_before_the_run(cli, tmp_path):
    proc = cli("sim", "--duration", "2", "--out", tmp_path / "b", "--checkpoint",
               tmp_path / "nodir" / "c.npz")
    assert_one_line_error(proc, "the folder")
    assert not (tmp_path / "b").exists()


def test_an_existing_checkpoint_needs_force_unless_it_is_resumed(cli, tmp_path):
    c = tmp_path / "c.npz"
    assert cli("sim", "--duration", "0.5", "--out", tmp_path / "b1", "--checkpoint", c,
               "--quiet").returncode == 0
    before = c.read_bytes()
    assert_one_line_error(cli("sim", "--duration", "0.5", "--out", tmp_path / "b2",
                              "--checkpoint", c), "exists; pass --force")
    assert c.read_bytes() == before
    proc = cli("sim", "--duration", "0.5", "--out", tmp_path / "b3", "--resume", c,
               "--checkpoint", c, "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert c.read_bytes() != before  # continued in place


def test_resume_refuses_a_preset(cli, tmp_path):
    c = tmp_path / "c.npz"
    assert cli("sim", "--duration", "0.5", "--out", tmp_path / "b1", "--checkpoint", c,
               "--quiet").returncode == 0
    assert_one_line_error(cli("sim", "--duration", "1", "--out", tmp_path / "b2", "--resume", c,
                              "--preset", "paper"), "cannot change a resumed run")
    assert not (tmp_path / "b2").exists()


def test_a_bag_cut_before_its_arena_is_reported_as_truncated(cli, tmp_path):
    (tmp_path / "cut").mkdir()
    (tmp_path / "cut" / "cut.mcap").write_bytes(BAG.read_bytes()[:60])
    assert_one_line_error(cli("reprocess", tmp_path / "cut" / "cut.mcap", "--out",
                              tmp_path / "o"),
                          "truncated or damaged before /arena (read 60 of 60 bytes)")
