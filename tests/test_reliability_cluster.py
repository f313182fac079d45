"""One config everywhere (issue 30): a job that an executor runs in a Snakemake process of its
own, as every cluster job is run, sees exactly the config of the process that planned it.

``make test-slurm`` checks this on a real SLURM; here no scheduler is needed: the executor
``fresh`` (``tests/reliability_executor``) starts every job with the command line Snakemake
builds for a remote job (``RemoteExecutor.format_job_exec``, the one the SLURM executor
passes to ``srun``). Before issue 30 such a job parsed ``config/config.yaml`` (the Snakefile's
``configfile:``) under the ``--configfile`` of the command line, because
``--replace-workflow-config`` is not passed on to job processes; the config is now the
``--configfile`` files alone (or ``config/config.yaml`` when none is given), and every job
process checks its config against the one its planner recorded.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import pytest
import yaml
from conftest import REPO, TEST_CONFIG, niced, snakemake_cmd, snakemake_env

from brakefiv.config import (
    PLANNED_CONFIGS,
    check_job_config,
    config_digest,
    record_planned_config,
)
from brakefiv.errors import ConfigError

EXECUTOR = REPO / "tests" / "reliability_executor"
TARGET = "results/test/truth/pad_stability.csv"
"""A job of a non-local rule that takes about a second."""
PLANNED = re.compile(r"brakefiv: planned config sha256 ([0-9a-f]{64})")
JOB = re.compile(r"brakefiv: job config sha256 ([0-9a-f]{64}) from (\[.*\])")


def _fresh(
    wd: Path, config: Path, *extra: str, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess:
    """A build of ``TARGET`` with the ``fresh`` executor (the issue's command line)."""
    cmd = snakemake_cmd(wd, "--executor", "fresh", "--jobs", "1", *extra, "--", TARGET, config=config)
    run_env = dict(snakemake_env(), PYTHONPATH=str(EXECUTOR), **(env or {}))
    return subprocess.run(niced(cmd), cwd=REPO, capture_output=True, text=True, env=run_env, timeout=600)


def _job_logs(wd: Path) -> str:
    return "".join(p.read_text() for p in sorted((wd / ".snakemake" / "fresh_logs").glob("*.log")))


@pytest.mark.workflow
def test_a_job_in_its_own_snakemake_process_sees_the_planners_config(tmp_path: Path) -> None:
    wd = tmp_path / "wd"
    proc = _fresh(wd, TEST_CONFIG)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-4000:]
    planned = PLANNED.findall(out)
    assert len(planned) == 1, out[-3000:]
    logs = _job_logs(wd)
    assert "--configfiles" in logs and "--replace-workflow-config" not in logs.split("\n", 1)[0]
    jobs = JOB.findall(logs)
    assert jobs, logs[-3000:]
    assert {d for d, _ in jobs} == set(planned), (planned, jobs)
    assert all(json.loads(files.replace("'", '"')) == [str(TEST_CONFIG)] for _, files in jobs)
    # the planner recorded what it planned with; the job wrote its output
    record = wd / PLANNED_CONFIGS / f"{planned[0]}.json"
    assert config_digest(json.loads(record.read_text())) == planned[0]
    assert (wd / TARGET).stat().st_size > 0


@pytest.mark.workflow
def test_a_job_whose_config_file_changed_after_planning_stops_with_a_named_error(tmp_path: Path) -> None:
    config = tmp_path / "edited.yaml"
    config.write_text(TEST_CONFIG.read_text())
    edit = f"sed -i 's/seed: 20260611/seed: 20260612/' {config}"
    wd = tmp_path / "wd"
    proc = _fresh(wd, config, env={"FRESH_BEFORE_JOB": edit})
    logs = _job_logs(wd)
    assert proc.returncode != 0, (proc.stdout + proc.stderr)[-3000:]
    assert "ConfigError" in logs and "is not the config its build was planned with" in logs, logs[-3000:]
    assert "campaigns.test.seed" in logs
    assert not (wd / TARGET).exists()


def _plan(wd: Path, *configs: Path) -> str:
    """``snakemake -n --quiet rules`` with these ``--configfile`` files and no
    ``--replace-workflow-config``: the rules of the planned jobs."""
    cmd = [a for a in snakemake_cmd(wd, "-n", "--quiet", "rules") if a != "--replace-workflow-config"]
    i = cmd.index("--configfile")
    cmd[i + 1 : i + 2] = [str(c) for c in configs]
    proc = subprocess.run(
        niced(cmd), cwd=REPO, capture_output=True, text=True, env=snakemake_env(), timeout=600
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    return proc.stdout + proc.stderr


@pytest.mark.workflow
def test_the_configfiles_alone_are_the_config(tmp_path: Path) -> None:
    """``--configfile tests/config/test.yaml`` without ``--replace-workflow-config`` plans none of
    the default config's campaigns (the job processes of a cluster see no more than that), and
    several files are merged in their order."""
    extra = tmp_path / "extra.yaml"
    test = yaml.safe_load(TEST_CONFIG.read_text())["campaigns"]["test"]
    extra.write_text(yaml.safe_dump({"campaigns": {"extra": test}}))
    out = _plan(tmp_path / "two", TEST_CONFIG, extra)
    assert "condition_test_stop" in out and "condition_extra_stop" in out, out[-3000:]
    assert "condition_paper" not in out and "condition_demo" not in out, out[-3000:]


# ---------------------------------------------------------------- the check itself (in process)
def test_planned_configs_are_recorded_and_checked(tmp_path: Path) -> None:
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    digest = config_digest(cfg)
    assert digest == config_digest(json.loads(json.dumps(cfg)))  # key order and types do not matter
    check_job_config(cfg, digest, tmp_path)  # nothing recorded: a warning, no error
    record_planned_config(cfg, digest, tmp_path)
    check_job_config(cfg, digest, tmp_path)
    other = json.loads(json.dumps(cfg))
    other["campaigns"]["test"]["stops"]["runs"] = 4
    other["campaigns"]["added"] = {"source": "files", "path": "/data"}
    with pytest.raises(ConfigError) as err:
        check_job_config(other, config_digest(other), tmp_path)
    msg = str(err.value)
    assert "campaigns.added (only in this job's)" in msg and "campaigns.test.stops.runs" in msg, msg
    assert str(tmp_path / PLANNED_CONFIGS / f"{digest}.json") in msg


def test_only_the_newest_planned_configs_are_kept(tmp_path: Path) -> None:
    from brakefiv import config as bc

    for i in range(bc.KEEP_PLANNED + 5):
        record_planned_config({"i": i}, config_digest({"i": i}), tmp_path)
        os.utime(tmp_path / PLANNED_CONFIGS / f"{config_digest({'i': i})}.json", ns=(i * 10**9, i * 10**9))
    kept = list((tmp_path / PLANNED_CONFIGS).glob("*.json"))
    assert len(kept) <= bc.KEEP_PLANNED + 1
    assert (tmp_path / PLANNED_CONFIGS / f"{config_digest({'i': bc.KEEP_PLANNED + 4})}.json").exists()
