"""Parsing the workflow and planning its DAG never read a files campaign's files (issue 20).

The conditions and runs of a files campaign are grouped by its ``rig_index`` checkpoint
(``check_campaign`` reads every file); parsing and planning only list the directory and
``stat`` its entries. Checked with the kernel's own record of file opens (Linux inotify,
``IN_OPEN``): it sees every open, from Python or from the netCDF/HDF5 C library alike, while
``stat``, ``lstat``, ``realpath`` and ``is_file`` give no event.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import os
import struct
import sys
from pathlib import Path

import pytest
from conftest import files_config, run_snakemake
from reliability_cases import valid_run
from test_workflow import planned_jobs

from brakefiv.rig import format as rf

pytestmark = pytest.mark.workflow

IN_OPEN = 0x00000020
IN_ISDIR = 0x40000000
IN_Q_OVERFLOW = 0x00004000
EVENT = struct.Struct("iIII")


class OpenWatch:
    """Names of the files (not directories) opened below some directories (inotify)."""

    def __init__(self, dirs: list[Path]) -> None:
        if not sys.platform.startswith("linux"):
            pytest.skip("inotify is Linux only")
        self.libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        self.fd = self.libc.inotify_init1(os.O_NONBLOCK | os.O_CLOEXEC)
        if self.fd < 0:
            pytest.skip(f"inotify unavailable: {os.strerror(ctypes.get_errno())}")
        self.dirs: dict[int, Path] = {}
        for d in dirs:
            wd = self.libc.inotify_add_watch(self.fd, os.fsencode(d), IN_OPEN)
            if wd < 0:
                pytest.skip(f"inotify watch of {d} failed: {os.strerror(ctypes.get_errno())}")
            self.dirs[wd] = d

    def opened(self) -> list[Path]:
        """The files opened since the last call (in order; repeats kept)."""
        out: list[Path] = []
        while True:
            try:
                data = os.read(self.fd, 65536)
            except BlockingIOError:
                return out
            except OSError as exc:  # pragma: no cover - EAGAIN spelled otherwise
                if exc.errno == errno.EAGAIN:
                    return out
                raise
            off = 0
            while off < len(data):
                wd, mask, _, length = EVENT.unpack_from(data, off)
                name = data[off + EVENT.size : off + EVENT.size + length].rstrip(b"\0")
                off += EVENT.size + length
                assert not mask & IN_Q_OVERFLOW, "inotify queue overflow: events lost"
                if mask & IN_OPEN and not mask & IN_ISDIR and name:
                    out.append(self.dirs[wd] / os.fsdecode(name))

    def close(self) -> None:
        os.close(self.fd)


def _campaign(root: Path) -> None:
    """Two valid runs in a subdirectory and a garbage ``*.nc`` (not NetCDF at all)."""
    rf.write_rig(valid_run(1), root / "a" / "run1.nc")
    rf.write_rig(valid_run(2), root / "a" / "run2.nc")
    (root / "garbage.nc").write_bytes(b"not a NetCDF file\n" * 64)
    (root / "README.txt").write_text("lab notes\n")


def test_parsing_and_planning_open_no_file_of_a_files_campaign(tmp_path: Path) -> None:
    root = tmp_path / "lab"
    _campaign(root)
    config = files_config(tmp_path, root)
    wd = tmp_path / "wd"
    watch = OpenWatch([root, root / "a"])
    try:
        # the watch sees an open by this process (so that silence below means something)
        (root / "README.txt").read_text()
        rf.read_attributes(root / "a" / "run1.nc")  # C-library open (netCDF4/HDF5)
        assert watch.opened() == [root / "README.txt", root / "a" / "run1.nc"]

        # another campaign's target: parsed and planned beside the unreadable campaign
        proc = run_snakemake(wd, "-n", "results/test/preprocessed/T20/stop_v70.nc", config=config)
        assert "rule condition_test_stop:" in proc.stdout, proc.stdout[-3000:]
        assert "results/lab" not in proc.stdout
        assert watch.opened() == [], "parsing opened a file of the files campaign"
        # the default target: the files campaign's targets wait for its rig_index checkpoint
        proc = run_snakemake(wd, "-n", config=config)
        assert "checkpoint rig_index:" in proc.stdout and "wildcards: campaign=lab" in proc.stdout
        assert str(root / "garbage.nc") in proc.stdout  # listed as an input of rig_index
        # a target whose params (not inputs) come from the index waits for it as well
        proc = run_snakemake(wd, "-n", "results/lab/figures/paperA_fig10.png", config=config)
        assert "checkpoint rig_index:" in proc.stdout and "rule simulate_paperA_fig10:" in proc.stdout
        assert watch.opened() == [], "parsing or planning opened a file of the files campaign"
        assert not (wd / "results").exists()

        # once the index exists, the whole plan (every files-campaign job) reads the index
        # only, never a rig file
        (root / "garbage.nc").unlink()
        run_snakemake(wd, "results/lab/rig/index.json", config=config, cores=1)
        watch.opened()  # the rig_index job itself reads every file
        proc = run_snakemake(wd, "-n", config=config)
        lab = {rule for rule, wc in planned_jobs(proc.stdout) if wc.get("campaign") == "lab"}
        assert {"condition_lab_drag", "diagnose", "diagnose_figures", "manifest"} <= lab, proc.stdout[-3000:]
        assert not {r for r in lab if r.startswith("identify_")}, lab  # drags only: nothing to identify
        assert "checkpoint rig_index:" not in proc.stdout
        assert watch.opened() == [], "planning opened a file of the files campaign"
        # a condition the index does not hold is a named error, not an empty job
        proc = run_snakemake(wd, "-n", "results/lab/preprocessed/T99/drag_v30.nc", config=config, check=False)
        assert proc.returncode != 0
        assert "campaign 'lab' has no runs for T=99 degC, drag, 30 km/h" in proc.stdout + proc.stderr
    finally:
        watch.close()


def test_campaign_with_only_garbage_fails_its_rig_index_alone(tmp_path: Path) -> None:
    """Every run unreadable: the parse and the other campaign's jobs do not notice; the
    campaign's own rig_index fails with the named error of the first file."""
    root = tmp_path / "lab"
    root.mkdir()
    (root / "run1.nc").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 64)  # a truncated HDF5 signature
    config = files_config(tmp_path, root)
    wd = tmp_path / "wd"
    target = "results/test/truth/pad_stability.csv"
    proc = run_snakemake(
        wd, "--keep-going", target, "results/lab/rig/index.json", config=config, cores=1, check=False
    )
    assert proc.returncode != 0
    assert (wd / target).exists(), proc.stdout[-3000:] + proc.stderr[-3000:]
    log = (wd / "results" / "lab" / "logs" / "rig_index" / "index.log").read_text()
    assert f"brakefiv.errors.RigFormatError: {root / 'run1.nc'}: not a readable NetCDF4 file" in log, log
    assert not (wd / "results" / "lab" / "rig" / "index.json").exists()
