"""A Snakemake executor that runs every job the way a cluster executor does, on this host:
in a fresh Snakemake process of its own, started with the command line that Snakemake builds
for a remote job (``RemoteExecutor.format_job_exec``: the same ``--configfiles``, ``--config``
and other arguments the SLURM executor hands to ``srun``), but without a scheduler.

Used by ``tests/test_reliability_cluster.py`` (``--executor fresh``; the directory above this
package on ``PYTHONPATH``). Each job's output goes to ``<workdir>/.snakemake/fresh_logs/<jobid>.log``.
If the environment variable ``FRESH_BEFORE_JOB`` is set, it is run as a shell command before
each job is started (the tests use it to change a config file between planning and job).
"""

from __future__ import annotations

import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

from snakemake_interface_executor_plugins.executors.base import SubmittedJobInfo
from snakemake_interface_executor_plugins.executors.remote import RemoteExecutor
from snakemake_interface_executor_plugins.settings import CommonSettings, ExecutorSettingsBase

common_settings = CommonSettings(
    non_local_exec=True,
    implies_no_shared_fs=False,
    job_deploy_sources=False,
    pass_default_storage_provider_args=True,
    pass_default_resources_args=True,
    pass_envvar_declarations_to_cmd=False,
    auto_deploy_default_storage_provider=False,
    init_seconds_before_status_checks=0,
)


@dataclass
class ExecutorSettings(ExecutorSettingsBase):
    """No settings."""


class Executor(RemoteExecutor):
    def __post_init__(self) -> None:
        self.logdir = Path(".snakemake") / "fresh_logs"
        self.logdir.mkdir(parents=True, exist_ok=True)

    def run_job(self, job) -> None:  # noqa: ANN001 - Snakemake's job interface
        before = os.environ.get("FRESH_BEFORE_JOB")
        if before:
            subprocess.run(before, shell=True, check=True)
        cmd = self.format_job_exec(job)
        log = self.logdir / f"{job.jobid}.log"
        with open(log, "w") as out:
            out.write(f"command: {cmd}\n")
            out.flush()
            proc = subprocess.Popen(cmd, shell=True, stdout=out, stderr=subprocess.STDOUT)
        info = SubmittedJobInfo(job, external_jobid=str(proc.pid), aux={"proc": proc, "log": log})
        self.report_job_submission(info)

    async def check_active_jobs(self, active_jobs):  # noqa: ANN001, ANN201
        for info in active_jobs:
            code = info.aux["proc"].poll()
            if code is None:
                yield info
            elif code == 0:
                self.report_job_success(info)
            else:
                self.report_job_error(info, msg=f"exit status {code}; log {info.aux['log']}")

    def cancel_jobs(self, active_jobs) -> None:  # noqa: ANN001
        for info in active_jobs:
            info.aux["proc"].kill()
