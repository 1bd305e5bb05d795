"""A real single-node SLURM cluster for tests: munged, slurmctld and slurmd on localhost, as
root, with their configuration, state and logs in a temporary folder.

Debian 12 packages SLURM (``apt-get install slurm-wlm munge``; ``.ci/run`` installs them). Where
they are missing, or the tests do not run as root, :func:`start` skips with one line that says
how to get them.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest

INSTALL = "install SLURM to run this test: apt-get install slurm-wlm munge (as root)"

CONF = """\
ClusterName=filamentlab
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/slurmctld.log
SlurmdLogFile={dir}/slurmd.log
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=2
InactiveLimit=0
KillWait=2
NodeName=localhost CPUs={cpus} RealMemory=4000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _munge() -> None:
    """munged, started once for the machine (it is one per host, like the real one)."""
    probe = subprocess.run(["munge", "-n"], capture_output=True)
    if probe.returncode == 0:
        return
    Path("/run/munge").mkdir(parents=True, exist_ok=True)
    if not Path("/etc/munge/munge.key").is_file():
        subprocess.run(["mungekey", "--create"], check=True, capture_output=True)
    subprocess.run(["munged", "--force"], check=True, capture_output=True)
    for _ in range(50):
        if subprocess.run(["munge", "-n"], capture_output=True).returncode == 0:
            return
        time.sleep(0.1)
    raise RuntimeError("munged did not start")


class Slurm:
    """A running cluster: :attr:`env` is the environment its commands need (SLURM_CONF)."""

    def __init__(self, folder: Path, *, cpus: int = 2) -> None:
        self.folder = folder
        (folder / "state").mkdir(parents=True)
        (folder / "spool").mkdir()
        self.conf = folder / "slurm.conf"
        self.conf.write_text(CONF.format(dir=folder, ctld_port=_free_port(), d_port=_free_port(),
                                         cpus=cpus))
        self.env = {**os.environ, "SLURM_CONF": str(self.conf)}

    def start(self) -> Slurm:
        _munge()
        for daemon in ("slurmctld", "slurmd"):
            subprocess.run([daemon], env=self.env, check=True, capture_output=True)
        for _ in range(150):
            out = self.run("sinfo", "-h", "-o", "%T").stdout.split()
            if out and out[0] == "idle":
                return self
            time.sleep(0.2)
        raise RuntimeError(f"slurmd did not come up: {self.log('slurmctld')[-500:]}")

    def run(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(list(args), env=self.env, capture_output=True, text=True)

    def jobs(self) -> list[tuple[str, str]]:
        """(job id, state) of the jobs SLURM holds now."""
        out = self.run("squeue", "-h", "-o", "%i %T").stdout
        return [tuple(line.split()) for line in out.splitlines() if line.strip()]

    def log(self, daemon: str) -> str:
        path = self.folder / f"{daemon}.log"
        return path.read_text() if path.is_file() else ""

    def stop(self) -> None:
        self.run("scancel", "--full", "-u", "root")
        for daemon in ("slurmd", "slurmctld"):
            pid = self.folder / f"{daemon}.pid"
            if pid.is_file():
                try:
                    os.kill(int(pid.read_text()), signal.SIGTERM)
                except (ProcessLookupError, ValueError):
                    pass
        time.sleep(0.5)


def start(folder: Path) -> Slurm:
    """A started cluster in ``folder``, or a skip that says how to install SLURM."""
    missing = [name for name in ("munged", "slurmctld", "slurmd", "sbatch")
               if shutil.which(name) is None]
    if missing or os.geteuid() != 0:
        pytest.skip(INSTALL)
    return Slurm(folder).start()
