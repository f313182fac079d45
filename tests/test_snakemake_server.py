"""The suite's Snakemake calls through tests/snakemake_server.py give what the command gives:
the same exit status, the same plan and the same named error, line for line."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
import yaml
from conftest import _SERVER, REPO, TEST_CONFIG, snakemake_cmd, snakemake_env


def _both(
    tmp_path: Path, config: Path, *args: str
) -> tuple[subprocess.CompletedProcess, subprocess.CompletedProcess]:
    cmd = snakemake_cmd(tmp_path / "wd", *args, config=config)
    env = snakemake_env()
    direct = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, env=env, timeout=300)
    served = _SERVER.run(cmd, env, 300)
    return direct, served


def _plan(text: str) -> list[str]:
    """The job table of a ``--quiet rules`` plan (what the tests read), without timestamps."""
    return [ln for ln in text.splitlines() if re.match(r"^\S+\s+\d+$", ln.strip())]


def test_served_plan_equals_the_command(tmp_path: Path) -> None:
    direct, served = _both(tmp_path, TEST_CONFIG, "-n", "--quiet", "rules")
    assert direct.returncode == served.returncode == 0, served.stderr[-3000:]
    plan = _plan(direct.stdout + direct.stderr)
    assert len(plan) > 20, direct.stdout[-2000:]
    assert _plan(served.stdout + served.stderr) == plan


def test_served_error_equals_the_command(tmp_path: Path) -> None:
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"]["test"]["stops"]["runs"] = -1
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    direct, served = _both(tmp_path, bad, "-n")
    assert direct.returncode == served.returncode == 1
    out_d, out_s = direct.stdout + direct.stderr, served.stdout + served.stderr
    line = "invalid config: key 'campaigns.test.stops.runs': -1 is less than the minimum of 0"
    assert line in out_d and line in out_s, out_s[-3000:]
    # the same message, line for line (the first call alone created the work directory)
    err = [ln for ln in out_d.splitlines() if "working directory" not in ln]
    assert [ln for ln in out_s.splitlines() if "working directory" not in ln] == err
    assert not (tmp_path / "wd" / "results").exists()


def test_a_call_past_its_timeout_is_killed_and_the_next_call_works(tmp_path: Path) -> None:
    cmd = snakemake_cmd(tmp_path / "wd", "-n")
    env = snakemake_env()
    with pytest.raises(subprocess.TimeoutExpired):
        _SERVER.run(cmd, env, 0.05)  # a plan takes about a second
    again = _SERVER.run(cmd, env, 300)
    assert again.returncode == 0, again.stderr[-3000:]
    assert "Job stats" in again.stdout + again.stderr
