"""Shared fixtures: run the workflow on the small test config and assert on its outputs."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TEST_CONFIG = REPO / "tests" / "config" / "test.yaml"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def run_snakemake(
    workdir: Path,
    *args: str,
    config: Path | str = TEST_CONFIG,
    check: bool = True,
    cores: int = 2,
    timeout: float = 1800,
) -> subprocess.CompletedProcess[str]:
    """Run the repository's workflow with ``config`` in ``workdir``.

    The config replaces config/config.yaml entirely (``--replace-workflow-config``).
    Returns the completed process; with ``check`` a non-zero exit fails the test
    and shows snakemake's output.
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [
        str(SNAKEMAKE),
        "--snakefile",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(config),
        "--replace-workflow-config",
        "--cores",
        str(cores),
        *args,
    ]
    env = dict(os.environ, PYTHONHASHSEED="0", MPLBACKEND="Agg")
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, env=env, timeout=timeout)
    if check and proc.returncode != 0:
        pytest.fail(
            f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n"
            f"--- stdout ---\n{proc.stdout[-6000:]}\n--- stderr ---\n{proc.stderr[-12000:]}"
        )
    return proc


@pytest.fixture(scope="session")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Work directory holding a complete build of the small test config."""
    workdir = tmp_path_factory.mktemp("build")
    run_snakemake(workdir)
    return workdir
