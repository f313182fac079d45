"""Compare a SLURM build with a local build of the same config (``make test-slurm``).

Checks, and exits 1 with a message naming the first problem:

* both runs planned the same jobs (the "Job stats" table of each snakemake log);
* every job of the SLURM run that is not a local rule was submitted with sbatch
  (a "submitted with SLURM jobid" line) and ended COMPLETED in ``squeue``, and the
  per-rule counts of those SLURM jobs equal the per-rule job counts of the local run;
* every job saw the config its build was planned with: the planner of each run logs
  ``brakefiv: planned config sha256 <digest>``, every SLURM job's log (under
  ``.snakemake/slurm_logs``) ``brakefiv: job config sha256 <digest>``, and all digests are equal
  (the local and the SLURM build plan the same config);
* every file under ``results/`` except logs is bit-identical (sha256) between the two.

Prints a JSON summary (job counts, jobs through sbatch, local rules, wall times).
"""

from __future__ import annotations

import argparse
import collections
import hashlib
import json
import re
import subprocess
import sys
from datetime import datetime
from pathlib import Path

JOB_STATS = re.compile(r"^Job stats:\n.*?\n-+\s+-+\n(?P<body>.*?)^total\s+(?P<total>\d+)", re.M | re.S)
RULE_HEADER = re.compile(r"^(?P<local>local)?rule (?P<rule>[A-Za-z_][A-Za-z0-9_]*):$", re.M)
SUBMITTED = re.compile(r"^Job (?P<job>\d+) has been submitted with SLURM jobid (?P<slurm>\d+)", re.M)
RUN_ID = re.compile(r"SLURM run ID: (?P<id>\S+)")
PLANNED = re.compile(r"^brakefiv: planned config sha256 (?P<digest>[0-9a-f]{64})", re.M)
JOB_CONFIG = re.compile(r"^brakefiv: job config sha256 (?P<digest>[0-9a-f]{64})", re.M)


class CheckError(Exception):
    """A test-slurm check failed; the message says which and why."""


def job_stats(log: str, name: str) -> dict[str, int]:
    """Per-rule job counts of the first "Job stats" table of a snakemake log."""
    m = JOB_STATS.search(log)
    if m is None:
        raise CheckError(f"{name}: no 'Job stats' table in the snakemake log")
    counts = {}
    for line in m.group("body").splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    if sum(counts.values()) != int(m.group("total")):
        raise CheckError(f"{name}: job stats do not add up to their total {m.group('total')}")
    return counts


def slurm_jobs(run_id: str) -> list[tuple[str, str, str, float, float]]:
    """(jobid, state, rule, queue wait [s], run time [s]) of every SLURM job of one
    executor run, from squeue (submit, start and end times have 1 s resolution)."""
    out = subprocess.run(
        ["squeue", "-h", "--states=all", "--name", run_id, "-o", "%i|%T|%V|%S|%e|%k"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    jobs = []
    for line in out.splitlines():
        jobid, state, submit, start, end, comment = line.strip().split("|", 5)
        rule = comment.removeprefix("rule_").split("_wildcards_", 1)[0]
        try:
            t_submit, t_start, t_end = (datetime.fromisoformat(t) for t in (submit, start, end))
            wait, run = (t_start - t_submit).total_seconds(), (t_end - t_start).total_seconds()
        except ValueError:
            wait = run = float("nan")
        jobs.append((jobid, state, rule, wait, run))
    return jobs


def job_configs(slurm_workdir: Path, planned: str) -> dict[str, int]:
    """Check the config digest every SLURM job logged against the planner's; returns the number
    of job logs and of digest lines read."""
    logs = sorted((slurm_workdir / ".snakemake" / "slurm_logs").rglob("*.log"))
    if not logs:
        raise CheckError(f"no SLURM job logs under {slurm_workdir}/.snakemake/slurm_logs")
    lines = 0
    for log in logs:
        found = JOB_CONFIG.findall(log.read_text(errors="replace"))
        if not found:
            raise CheckError(f"{log}: no 'brakefiv: job config sha256' line: the job did not log its config")
        other = sorted(set(found) - {planned})
        if other:
            raise CheckError(f"{log}: a job saw config {other[0][:12]}, its build planned {planned[:12]}")
        lines += len(found)
    return {"job_logs": len(logs), "job_config_lines": lines}


def digests(workdir: Path) -> dict[str, str]:
    """sha256 of every file under workdir/results, logs excluded, by relative path."""
    root = workdir / "results"
    out = {}
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(workdir)
        if p.is_file() and "logs" not in rel.parts:
            out[str(rel)] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def check(args: argparse.Namespace) -> dict:
    local_log = Path(args.local_log).read_text()
    slurm_log = Path(args.slurm_log).read_text()
    local = job_stats(local_log, "local run")
    remote = job_stats(slurm_log, "SLURM run")
    if local != remote:
        raise CheckError(f"the two runs planned different jobs: local {local}, SLURM {remote}")

    headers = collections.Counter()
    local_rules = collections.Counter()
    for m in RULE_HEADER.finditer(slurm_log):
        (local_rules if m.group("local") else headers)[m.group("rule")] += 1
    submitted = SUBMITTED.findall(slurm_log)
    if len(submitted) != sum(headers.values()):
        raise CheckError(
            f"{sum(headers.values())} non-local jobs in the SLURM run but {len(submitted)} "
            "'submitted with SLURM jobid' lines"
        )
    m = RUN_ID.search(slurm_log)
    if m is None:
        raise CheckError("no 'SLURM run ID' in the SLURM run's log: did it use the slurm executor?")
    jobs = slurm_jobs(m.group("id"))
    if not jobs:
        raise CheckError(f"no job of SLURM run {m.group('id')} in squeue: nothing went through sbatch")
    bad = [j for j in jobs if j[1] != "COMPLETED"]
    if bad:
        raise CheckError(f"SLURM jobs not COMPLETED: {bad}")
    by_rule = collections.Counter(j[2] for j in jobs)
    expected = {r: n for r, n in local.items() if r not in local_rules}
    if dict(by_rule) != expected:
        raise CheckError(
            f"jobs run by SLURM per rule {dict(by_rule)} != local-run jobs of the non-local rules "
            f"{expected} (local rules: {dict(local_rules)})"
        )
    if sum(local_rules.values()) + len(jobs) != sum(local.values()):
        raise CheckError(
            f"{len(jobs)} SLURM jobs + {sum(local_rules.values())} local jobs != "
            f"{sum(local.values())} jobs of the local run"
        )

    planned = {name: PLANNED.findall(text) for name, text in (("local", local_log), ("SLURM", slurm_log))}
    for name, found in planned.items():
        if len(set(found)) != 1:
            raise CheckError(f"{name} run: expected one 'brakefiv: planned config sha256', found {found}")
    if planned["local"] != planned["SLURM"]:
        raise CheckError(f"the local and the SLURM run planned different configs: {planned}")
    configs = job_configs(Path(args.slurm), planned["SLURM"][0])

    a, b = digests(Path(args.local)), digests(Path(args.slurm))
    if not a:
        raise CheckError(f"no result files under {args.local}/results")
    if a.keys() != b.keys():
        raise CheckError(
            f"different result files: only local {sorted(a.keys() - b.keys())[:10]}, "
            f"only SLURM {sorted(b.keys() - a.keys())[:10]}"
        )
    differ = [k for k in a if a[k] != b[k]]
    if differ:
        raise CheckError(f"{len(differ)} result files differ between local and SLURM runs: {differ[:10]}")
    return {
        "jobs": sum(local.values()),
        "jobs_per_rule": local,
        "slurm_jobs": len(jobs),
        "slurm_job_run_s_sum": sum(j[4] for j in jobs),
        "slurm_job_run_s_max": max(j[4] for j in jobs),
        "slurm_queue_wait_s_mean": sum(j[3] for j in jobs) / len(jobs),
        "local_rule_jobs": dict(local_rules),
        "identical_files": len(a),
        "wall_s_local": args.local_seconds,
        "wall_s_slurm": args.slurm_seconds,
        "slurm_run_id": m.group("id"),
        "config_sha256": planned["SLURM"][0],
        **configs,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--local", required=True, help="work directory of the local run")
    p.add_argument("--local-log", required=True, help="snakemake output of the local run")
    p.add_argument("--slurm", required=True, help="work directory of the SLURM run")
    p.add_argument("--slurm-log", required=True, help="snakemake output of the SLURM run")
    p.add_argument("--local-seconds", type=float, default=None)
    p.add_argument("--slurm-seconds", type=float, default=None)
    p.add_argument("--summary", help="also write the JSON summary here")
    args = p.parse_args(argv)
    try:
        summary = check(args)
    except CheckError as e:
        print(f"test-slurm: FAILED: {e}", file=sys.stderr)
        return 1
    text = json.dumps(summary, indent=2, sort_keys=True)
    print(text)
    if args.summary:
        Path(args.summary).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
