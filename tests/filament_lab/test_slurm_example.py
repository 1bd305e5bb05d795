"""The SLURM example of docs/sweeps.md: dask-jobqueue builds the job it would submit (no SLURM
here, so the job script is checked, not run)."""

import importlib.util
import sys
from pathlib import Path

import pytest

pytest.importorskip("dask_jobqueue")
EXAMPLE = Path(__file__).parents[2] / "docs" / "slurm_sweep.py"


def _example():
    spec = importlib.util.spec_from_file_location("slurm_sweep", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.filterwarnings("ignore:Port 8787")
def test_each_job_is_one_single_threaded_worker_that_retires_before_its_walltime():
    example = _example()
    assert example._lifetime("04:00:00") == "230m"  # Dask reads it: test_slurm.py
    cluster = example.make_cluster(partition="cpu", account="lab", walltime="04:00:00")
    try:
        script = cluster.job_script()
    finally:
        cluster.close()
    assert "#SBATCH -p cpu" in script and "#SBATCH -A lab" in script
    assert "#SBATCH -t 04:00:00" in script and "#SBATCH --cpus-per-task=1" in script
    assert f"{sys.executable} -m distributed.cli.dask_worker" in script
    assert "--nthreads 1" in script and "--nworkers" not in script  # one process per job
    assert "--lifetime 230m" in script


def test_bad_sweep_files_are_refused_before_any_job(tmp_path, capsys):
    from filament_lab_bags.errors import FilamentLabError

    (tmp_path / "s.yaml").write_text("duration: 1\nout: x\ngrid: {kappa: [-1]}\n")
    with pytest.raises(FilamentLabError, match="kappa must be non-negative"):
        _example().main([str(tmp_path / "s.yaml"), "--partition", "cpu"])
