"""Determinism and interruption: a build killed with SIGKILL and resumed with
--rerun-incomplete at another job count gives bit-identical results."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO, background, niced, prebuilt, run_snakemake, snakemake_cmd

#: the rebuilt target: every output of campaign ``test`` (its manifest), with the rules that run
#: parallel workers (identification, calibration, calibrated stops) and the plausible-space
#: readings it reads; paper B's outputs are rebuilt by tests/test_paperb_workflow.py
REBUILT = "results/test/MANIFEST.sha256"


def manifests(workdir: Path) -> dict[str, str]:
    out = {}
    for m in sorted((workdir / "results").glob("*/MANIFEST.sha256")):
        out[m.parent.name] = m.read_text()
    return out


def _results(workdir: Path) -> dict[str, str]:
    """sha256 of every result file under ``workdir/results`` (job logs and benchmarks excluded)."""
    root = workdir / "results"
    return {
        p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in root.rglob("*")
        if p.is_file() and not {"logs", "benchmarks"} & set(p.relative_to(root).parts)
    }


def _no_half_files(workdir: Path) -> list[Path]:
    """Temporary files of atomic writes that were left behind."""
    return [p for p in (workdir / "results").rglob(".*.tmp*")]


@pytest.fixture(scope="module")
def interrupted_then_resumed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Build of ``REBUILT`` killed (SIGKILL, snakemake and its jobs) mid-way, then resumed with -j1."""
    return prebuilt("interrupted_then_resumed", tmp_path_factory)


@background("interrupted_then_resumed")
def _interrupt_and_resume(wd: Path) -> Path:
    cmd = snakemake_cmd(wd, "--cores", "2", "--", REBUILT)
    proc = subprocess.Popen(
        niced(cmd),
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        env=dict(os.environ, PYTHONHASHSEED="0"),
    )
    # wait until some but not all of the rig runs exist, then kill the whole group
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        if len(list((wd / "results").rglob("run*.nc"))) >= 3:
            break
        time.sleep(0.2)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    # SIGKILL leaves Snakemake's directory lock behind (it cannot tell the process died):
    # release it, then resume.
    run_snakemake(wd, "--unlock")
    run_snakemake(wd, "--rerun-incomplete", "--", REBUILT, cores=1)
    return wd


def test_rebuild_is_bit_identical_and_job_count_independent(
    built: Path, interrupted_then_resumed: Path
) -> None:
    """Every file the interrupted -j1 rebuild made equals the -j2 session build's, and the
    rebuild made every file of the campaign (its manifest is the session build's)."""
    a, b = _results(built), _results(interrupted_then_resumed)
    assert REBUILT.removeprefix("results/") in b, "the rebuild did not finish"
    campaign = {k for k in a if k.startswith("test/")}
    assert campaign <= b.keys(), sorted(campaign - b.keys())[:4]
    diff = sorted(k for k in b if a.get(k) != b[k])
    assert not diff, f"{len(diff)} files differ from the session build's (or are not in it), e.g. {diff[:4]}"


def test_no_half_written_files_remain(interrupted_then_resumed: Path) -> None:
    assert _no_half_files(interrupted_then_resumed) == []


def test_manifest_lists_every_result(built: Path) -> None:
    for name, text in manifests(built).items():
        listed = {line.split("  ", 1)[1] for line in text.splitlines()}
        root = built / "results" / name
        files = {
            p.relative_to(root).as_posix()
            for p in root.rglob("*")
            if p.is_file()
            and p.relative_to(root).parts[0] not in ("logs", "benchmarks")
            and p.name != "MANIFEST.sha256"
        }
        assert listed == files, name
        for line in text.splitlines():
            digest, _ = line.split("  ", 1)
            assert len(digest) == 64


def test_outputs_carry_no_host_or_time_stamps(built: Path) -> None:
    host = os.uname().nodename.encode()
    year = time.strftime("%Y-%m-%d").encode()
    for p in (built / "results").rglob("*"):
        if p.is_file() and "logs" not in p.parts and p.stat().st_size < 50_000_000:
            data = p.read_bytes()
            assert host not in data or len(host) < 4, p
            assert year not in data, p


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__]))
