"""Two builds in one working directory (issue 30): temporaries belong to the process that made
them, a second build of other targets never removes a live build's temporaries, and a second
build of the same targets gets Snakemake's lock error.

Before issue 30 every build started with ``remove_stale_temporaries("results")``, which deleted
every ``.*.tmp*`` under ``results/``, including those a running build was writing: that build
failed with ``FileNotFoundError`` and lost its outputs. A temporary now names its writer
(host, process id and start time, ``brakefiv.io.atomic_path``) and only those of writers that
are gone are removed.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO, files_config, niced, run_snakemake, snakemake_cmd, snakemake_env
from reliability_cases import valid_run

from brakefiv import io
from brakefiv.rig import format as rf


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def _temporary(directory: Path, stem: str, host: str, pid: int, start: int, suffix: str = ".nc") -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    p = directory / f".{stem}.~{host}~{pid}~{start}~.abcd1234.tmp{suffix}"
    p.write_text("half written")
    return p


def test_only_the_temporaries_of_writers_that_are_gone_are_removed(tmp_path: Path) -> None:
    host = io._host()
    me, start = os.getpid(), io._process_start(os.getpid())
    live = _temporary(tmp_path / "a", "run1", host, me, start)
    dead = _temporary(tmp_path / "a", "run2", host, _dead_pid(), 1)
    reused = _temporary(tmp_path / "b", "run3", host, me, start + 1)  # this pid, a later process
    remote = _temporary(tmp_path / "b", "run4", "othernode", 12345, 1)
    legacy = tmp_path / "b" / ".run5.x1y2z3w4.tmp.nc"  # no owner in the name
    legacy.write_text("")
    removed, kept = io.remove_stale_temporaries(tmp_path)
    assert sorted(removed) == sorted([dead, reused])
    assert sorted(kept) == sorted([live, remote, legacy])
    assert live.exists() and remote.exists() and legacy.exists()
    assert not dead.exists() and not reused.exists()
    assert io.temporary_owner(live) == {
        "host": host,
        "pid": me,
        "start": start,
        "stem": "run1",
        "suffix": ".nc",
    }
    assert socket.gethostname().split(".")[0].startswith(host[:5]) or host == "host"


def test_a_writer_removes_the_leftovers_of_its_own_output_only(tmp_path: Path) -> None:
    host = io._host()
    left = _temporary(tmp_path, "table", host, _dead_pid(), 1, ".csv")
    other_host = _temporary(tmp_path, "table", "node7", 4242, 1, ".csv")  # a killed cluster attempt
    live = _temporary(tmp_path, "table", host, os.getpid(), io._process_start(os.getpid()), ".csv")
    neighbour = _temporary(tmp_path, "table.v2", host, _dead_pid(), 1, ".csv")  # another output
    io.write_text(tmp_path / "table.csv", "a,b\n")
    assert (tmp_path / "table.csv").read_text() == "a,b\n"
    assert not left.exists() and not other_host.exists()
    assert live.exists() and neighbour.exists()


# ---------------------------------------------------------------- two builds, one directory
def _temporaries(root: Path) -> list[Path]:
    out = []
    for here, _, names in os.walk(root):
        out += [Path(here) / n for n in names if n.startswith(".") and ".tmp" in n]
    return out


@pytest.mark.workflow
def test_a_second_build_leaves_a_live_builds_temporaries_and_the_same_targets_are_locked(
    tmp_path: Path,
) -> None:
    """The issue's reproduction: build A (many runs) is stopped (SIGSTOP) while it holds a
    temporary; build B of another campaign runs to the end meanwhile; a build of A's targets
    gets Snakemake's lock error; A, continued, finishes with every output."""
    data = tmp_path / "data"
    for r in range(1, 13):
        rf.write_rig(valid_run(r), data / "A" / f"run{r}.nc")
    for r in (1, 2):
        rf.write_rig(valid_run(r), data / "B" / f"run{r}.nc")
    cfg = files_config(tmp_path, data / "A", name="A")
    import yaml

    doc = yaml.safe_load(cfg.read_text())
    doc["campaigns"]["B"] = {"source": "files", "path": str(data / "B")}
    cfg.write_text(yaml.safe_dump(doc, sort_keys=False))
    wd = tmp_path / "wd"
    target_a = "results/A/preprocessed/T20/drag_v30.nc"
    target_b = "results/B/preprocessed/T20/drag_v30.nc"
    wd.mkdir()
    cmd = snakemake_cmd(wd, "--cores", "1", "--", target_a, config=cfg)
    a = subprocess.Popen(
        niced(cmd),
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=snakemake_env(),
        start_new_session=True,
    )
    held: list[Path] = []
    try:
        deadline = time.monotonic() + 600
        while a.poll() is None and time.monotonic() < deadline:
            if _temporaries(wd / "results" / "A"):
                os.killpg(a.pid, signal.SIGSTOP)
                held = [p for p in _temporaries(wd / "results" / "A") if p.exists()]
                if held:
                    break
                os.killpg(a.pid, signal.SIGCONT)
            time.sleep(0.002)
        if not held:
            pytest.fail(f"build A ended before a temporary was seen:\n{a.communicate()[0][-3000:]}")
        b = run_snakemake(wd, "--forcerun", "rig_index", "--", target_b, config=cfg, cores=1, check=False)
        assert b.returncode == 0, (b.stdout + b.stderr)[-4000:]
        assert all(p.exists() for p in held), "build B removed a temporary of the running build A"
        assert "kept" in b.stderr and "temporaries of live or remote writers" in b.stderr
        again = run_snakemake(wd, "--", target_a, config=cfg, cores=1, check=False)
        assert again.returncode != 0, (again.stdout + again.stderr)[-6000:]
        assert "Directory cannot be locked" in again.stdout + again.stderr, (again.stdout + again.stderr)[
            -3000:
        ]
    finally:
        if a.poll() is None:
            os.killpg(a.pid, signal.SIGCONT)
    out, _ = a.communicate(timeout=900)
    assert a.returncode == 0, out[-4000:]
    assert (wd / target_a).exists() and (wd / target_b).exists()
    assert len(list((wd / "results/A/preprocessed/runs/T20/drag_v30").glob("run*.nc"))) == 12
    assert _temporaries(wd / "results") == []
