"""Conventions: ``snakemake --lint`` reports nothing but the conda/container lint.

The workflow runs in the locked virtual environment built from environment.lock
(see README), so "Specify a conda environment or container for each rule" is the
one expected lint. ruff and snakefmt run in ``make check``.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from conftest import REPO

ALLOWED = {"Specify a conda environment or container for each rule."}


def test_snakemake_lint_is_clean_except_conda() -> None:
    snakemake = Path(sys.executable).with_name("snakemake")
    proc = subprocess.run(
        [str(snakemake), "--lint"],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    text = proc.stdout + proc.stderr
    assert "Lints for" in text or proc.returncode == 0, text[-4000:]
    titles = re.findall(r"^\s+\* (.+?):\s*$", text, re.M)
    unexpected = sorted({t for t in titles if t not in ALLOWED})
    assert not unexpected, text[-4000:]
