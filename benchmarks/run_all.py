"""``make bench``: the performance suite of brakefiv.

Measures, in one run on this machine:

1. the full build of a config (default: config/config.yaml) from scratch with ``-j2``
   (optionally also ``-j1``): jobs, wall time, CPU time of every process (snakemake and
   its jobs), CPU per job, the peak memory of the build (sum of the resident sets,
   sampled every 0.2 s) and of the largest single job (Snakemake's ``benchmark:``
   files, ``BRAKEFIV_BENCHMARK=1``, max_rss);
2. the start-up of an empty job (a rule whose script imports only ``brakefiv.runlog``)
   and of a job that imports what the stage jobs import (numpy, scipy, xarray, netCDF4,
   numba, matplotlib): the start-up share of the build's CPU and the physics-only CPU
   (build CPU minus jobs x the import job's start-up, minus snakemake's own CPU);
3. a partial rerun after changing one temperature's setting in one campaign: which
   jobs rerun and how long it takes;
4. the stage benchmarks of ``benchmarks/bench_*.py`` (ODE kernel against solve_ivp,
   GA against the per-individual loop and differential evolution, rig, preprocessing,
   paper B), each run as its own process.

Results go to ``benchmarks/out/`` (git-ignored) as JSON; ``docs/performance.md``
reports them. Usage::

    .venv/bin/python benchmarks/run_all.py [--config FILE] [--skip-builds] [--skip-stages] [--jobs1]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
import yaml

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "benchmarks" / "out"
BIN = Path(sys.executable).parent
STAGE_BENCHMARKS = [
    "bench_ode.py",
    "bench_ga.py",
    "bench_rig.py",
    "bench_preprocess.py",
    "bench_paperb.py",
    "bench_plausible.py",
    "bench_laws.py",
]


def _tree_rss(proc: psutil.Process) -> int:
    total = 0
    try:
        procs = [proc, *proc.children(recursive=True)]
    except psutil.NoSuchProcess:
        return 0
    for p in procs:
        try:
            total += p.memory_info().rss
        except psutil.NoSuchProcess:
            pass
    return total


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd: list[str], cwd: Path, log: Path, env: dict | None = None) -> dict:
    """Run ``cmd``; return wall time, CPU time of the process tree, peak tree RSS and exit code."""
    cpu0 = _children_cpu()
    t0 = time.perf_counter()
    with open(log, "w") as fh:
        p = subprocess.Popen(cmd, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT, env=env)
        ps = psutil.Process(p.pid)
        peak = 0
        own = 0.0
        while p.poll() is None:
            peak = max(peak, _tree_rss(ps))
            try:
                t = ps.cpu_times()
                own = t.user + t.system  # the top process itself (snakemake's scheduler)
            except psutil.NoSuchProcess:
                pass
            time.sleep(0.2)
    return {
        "cmd": " ".join(cmd),
        "wall_s": round(time.perf_counter() - t0, 1),
        # every descendant is waited for (snakemake waits for its jobs): RUSAGE_CHILDREN
        "cpu_s": round(_children_cpu() - cpu0, 1),
        "snakemake_own_cpu_s": round(own, 1),
        "peak_rss_mb": round(peak / 2**20),
        "returncode": p.returncode,
    }


def job_benchmarks(workdir: Path) -> dict:
    """Per-job records of Snakemake's ``benchmark:`` files (BRAKEFIV_BENCHMARK=1)."""
    rows = []
    for f in sorted((workdir / "benchmarks").rglob("*.tsv")):
        lines = f.read_text().splitlines()
        if len(lines) < 2:
            continue
        rec = dict(zip(lines[0].split("\t"), lines[1].split("\t"), strict=False))
        rows.append((f.relative_to(workdir / "benchmarks").as_posix(), rec))

    def num(rec: dict, key: str) -> float:
        try:
            return float(rec.get(key, "nan"))
        except ValueError:
            return float("nan")

    rss = [(num(r, "max_rss"), name) for name, r in rows if num(r, "max_rss") == num(r, "max_rss")]
    cpu = [num(r, "cpu_time") for _, r in rows if num(r, "cpu_time") == num(r, "cpu_time")]
    top = max(rss) if rss else (float("nan"), "")
    return {
        "per_job_cpu": [(name.split("/")[0], num(r, "cpu_time")) for name, r in rows],
        "jobs_benchmarked": len(rows),
        "max_job_rss_mb": round(top[0]),
        "max_job_rss_job": top[1],
        "jobs_over_1GB": sorted(n for m, n in rss if m > 1000),
        "sum_job_cpu_s": round(sum(cpu), 1),
    }


RESOURCE_RE = re.compile(
    r"job resources: cpu_s=(?P<cpu>[\d.]+) .*?cpu_before_job_s=(?P<before>[\d.]+) "
    r"wall_in_job_s=(?P<wall>[\d.]+) max_rss_mb=(?P<rss>\d+)"
)


def job_logs(workdir: Path) -> dict:
    """Exact per-job CPU and memory from the last line of every job log (brakefiv.runlog):
    the job process from its start plus its forked workers; the CPU before the job's body
    (interpreter, Snakemake's script wrapper, the script's module imports) is its start-up."""
    per_rule: dict[str, list[float]] = {}
    jobs, cpu, before, rss = 0, 0.0, 0.0, []
    for f in sorted((workdir / "results").glob("*/logs/**/*.log")):
        found = list(RESOURCE_RE.finditer(f.read_text(errors="replace")))
        if not found:
            continue
        m = found[-1]
        rule = f.relative_to(workdir / "results").parts[2].removesuffix(".log")
        c, b = float(m["cpu"]), float(m["before"])
        r = per_rule.setdefault(rule, [0, 0.0, 0.0, 0.0])
        r[0] += 1
        r[1] += c
        r[2] += b
        r[3] = max(r[3], float(m["rss"]))
        jobs += 1
        cpu += c
        before += b
        rss.append((float(m["rss"]), f.relative_to(workdir).as_posix()))
    top = max(rss) if rss else (float("nan"), "")
    return {
        "jobs_logged": jobs,
        "jobs_cpu_s": round(cpu, 1),
        "jobs_startup_cpu_s": round(before, 1),
        "jobs_body_cpu_s": round(cpu - before, 1),
        "max_job_rss_mb": round(top[0]) if rss else None,
        "max_job_rss_log": top[1],
        "per_rule": {
            k: {"jobs": v[0], "cpu_s": round(v[1], 1), "startup_cpu_s": round(v[2], 1), "max_rss_mb": v[3]}
            for k, v in sorted(per_rule.items(), key=lambda kv: -kv[1][1])
        },
    }


EMPTY_SNAKEFILE = """
rule all:
    input: expand("out/{i}.txt", i=range(1, config["count"] + 1))

rule job:
    output: "out/{i}.txt"
    log: "logs/{i}.log"
    params: imports=config["imports"]
    script: "job.py"
"""
EMPTY_SCRIPT = """
import importlib
import brakefiv.runlog
with brakefiv.runlog.job_log(snakemake.log[0]):
    for m in snakemake.params.imports.split(":"):
        if m != "none":
            importlib.import_module(m)
    open(snakemake.output[0], "w").write("ok")
"""
STAGE_IMPORTS = ["numpy", "scipy.signal", "scipy.optimize", "xarray", "netCDF4", "numba", "matplotlib.pyplot"]


def bench_startup(n: int = 6) -> dict:
    """CPU of one empty job and of one job importing the stage jobs' libraries.

    Runs ``n`` jobs and 1 job of a tiny workflow (-j1); the difference over ``n - 1`` is
    the per-job cost (interpreter, Snakemake's script wrapper, the imports), free of
    Snakemake's own start-up.
    """
    res = {}
    base = Path(tempfile.mkdtemp(prefix="brakefiv-startup-"))
    try:
        (base / "Snakefile").write_text(EMPTY_SNAKEFILE)
        (base / "job.py").write_text(EMPTY_SCRIPT)
        for label, imports in (("empty_job", []), ("import_job", STAGE_IMPORTS)):
            cpu = {}
            for k in (1, n):
                wd = base / f"{label}_{k}"
                cmd = [str(BIN / "snakemake"), "-s", str(base / "Snakefile"), "-d", str(wd), "-j1"]
                cmd += ["--config", f"count={k}", "imports=" + (":".join(imports) or "none")]
                cpu[k] = timed(cmd, base, OUT / f"startup_{label}_{k}.log")["cpu_s"]
            res[f"{label}_cpu_s"] = round((cpu[n] - cpu[1]) / (n - 1), 2)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    return res


def snakemake_cmd(workdir: Path, cores: int, config: Path, *extra: str) -> list[str]:
    return [
        str(BIN / "snakemake"),
        "--snakefile",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(config),
        "--replace-workflow-config",
        "--cores",
        str(cores),
        *extra,
    ]


def job_stats(text: str) -> dict[str, int]:
    m = re.search(r"Job stats:\n(.*?)\n\n", text + "\n\n", re.S)
    counts: dict[str, int] = {}
    if m:
        for line in m.group(1).splitlines()[2:]:
            parts = line.split()
            if len(parts) == 2 and parts[1].isdigit() and parts[0] != "total":
                counts[parts[0]] = int(parts[1])
    return counts


def bench_builds(
    config: Path, jobs1: bool, campaign: str, temperature: float, keep_results: Path | None = None
) -> dict:
    """The from-scratch builds and the partial rerun; ``keep_results``: where the ``-j2`` build's
    ``results/`` is copied before the rerun changes it (the old-against-new comparison of
    ``benchmarks/compare_results.py``)."""
    res: dict = {}
    base = Path(tempfile.mkdtemp(prefix="brakefiv-bench-"))
    env = dict(os.environ, BRAKEFIV_BENCHMARK="1", PYTHONHASHSEED="0")
    try:
        dry = snakemake_cmd(base / "plan", 1, config, "-n")
        plan = subprocess.run(dry, cwd=REPO, capture_output=True, text=True)
        res["jobs"] = sum(job_stats(plan.stdout).values())
        runs = [("j2", 2)] + ([("j1", 1)] if jobs1 else [])
        for name, cores in runs:
            wd = base / name
            wd.mkdir()
            r = timed(snakemake_cmd(wd, cores, config), REPO, OUT / f"full_{name}.log", env)
            r.update(job_benchmarks(wd))
            r["logs"] = job_logs(wd)
            r["cpu_per_job_s"] = round(r["cpu_s"] / max(res["jobs"], 1), 2)
            res[f"full_{name}"] = r
            # the build's digests, kept for comparisons across code versions (identical results)
            for m in (wd / "results").glob("*/MANIFEST.sha256"):
                keep = OUT / "manifests" / name / m.parent.name / m.name
                keep.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(m, keep)
            print(name, r, flush=True)
        if keep_results is not None:
            shutil.rmtree(keep_results, ignore_errors=True)
            shutil.copytree(base / "j2" / "results", keep_results, symlinks=True)
        if jobs1:
            res["speedup_j2_over_j1"] = round(res["full_j1"]["wall_s"] / res["full_j2"]["wall_s"], 2)
        # partial rerun: one temperature's friction setting in one campaign
        cfg = yaml.safe_load(config.read_text())
        tcfg = next(t for t in cfg["campaigns"][campaign]["temperatures"] if t["ambient"] == temperature)
        tcfg["friction"]["mu_s"] = round(tcfg["friction"]["mu_s"] + 0.01, 6)
        changed = base / "changed.yaml"
        changed.write_text(yaml.safe_dump(cfg, sort_keys=False))
        wd = base / "j2"
        plan = subprocess.run(snakemake_cmd(wd, 2, changed, "-n"), cwd=REPO, capture_output=True, text=True)
        res["partial_plan"] = job_stats(plan.stdout)
        res["partial_rerun"] = timed(snakemake_cmd(wd, 2, changed), REPO, OUT / "partial.log", env)
        res["partial_rerun"]["timeline"] = job_timeline((OUT / "partial.log").read_text())
        print("partial", res["partial_plan"], res["partial_rerun"], flush=True)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    return res


def job_timeline(text: str) -> list[tuple[str, float, float]]:
    """(rule, start, end) [s from the first job's start] of every job in a Snakemake log."""
    stamp = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
    t, t0, open_jobs, out = None, None, {}, []
    pending = None
    for line in text.splitlines():
        m = stamp.match(line.strip())
        if m:
            t = time.mktime(time.strptime(m[1], "%a %b %d %H:%M:%S %Y"))
            continue
        m = re.match(r"^(?:local)?rule (\w+):$", line.strip())
        if m and t is not None:
            pending = m[1]
            t0 = t if t0 is None else t0
            continue
        m = re.match(r"^jobid: (\d+)$", line.strip())
        if m and pending is not None:
            open_jobs[m[1]] = (pending, t)
            pending = None
            continue
        m = re.match(r"^Finished jobid: (\d+)", line.strip())
        if m and m[1] in open_jobs and t is not None:
            rule, start = open_jobs.pop(m[1])
            out.append((rule, start - t0, t - t0))
    return out


def rule_scripts(config: Path) -> dict[str, str]:
    """rule name -> its script (absolute), from the workflow loaded through Snakemake's API."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings, StorageSettings

    with SnakemakeApi(OutputSettings()) as api:
        wf = api.workflow(
            resource_settings=ResourceSettings(cores=1),
            config_settings=ConfigSettings(configfiles=[config], replace_workflow_config=True),
            storage_settings=StorageSettings(),
            snakefile=REPO / "Snakefile",
            workdir=REPO,
        )
        return {
            r.name: str(Path(r.basedir.get_path_or_uri(secret_free=True)) / r.script)
            for r in wf._workflow.rules
            if r.script is not None
        }


def import_cpu(script: str) -> float:
    """CPU [s] of importing every package module a script can import (brakefiv.deps) and
    thereby every library they import: the start-up of its job beyond the empty job."""
    sys.path.insert(0, str(REPO / "src"))
    from brakefiv.deps import module_closure

    mods = []
    for f in module_closure(script, REPO / "src"):
        rel = Path(f).relative_to(REPO / "src").with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        mods.append(".".join(parts))
    code = "import time, importlib\nt = time.process_time()\n"
    code += "".join(f"importlib.import_module({m!r})\n" for m in sorted(mods))
    code += "print(time.process_time() - t)\n"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    return float(out.stdout.strip() or "nan")


def shares(builds: dict, startup: dict, config: Path) -> dict:
    """Start-up share of the -j2 build's CPU and the physics-only CPU.

    Start-up of a job = the empty job's CPU + importing everything its script can import
    (:func:`import_cpu`, per rule); physics-only CPU = the jobs' CPU (benchmark files)
    minus their start-up; the rest of the build's CPU is Snakemake's own.
    """
    full = builds["full_j2"]
    logs = full.get("logs", {})
    scripts = rule_scripts(config)
    per_rule = {r: import_cpu(s) for r, s in scripts.items()}
    start = 0.0
    job_cpu = 0.0
    for rule, cpu in full["per_job_cpu"]:
        job_cpu += cpu
        start += startup["empty_job_cpu_s"] + per_rule.get(rule, 0.0)
    return {
        "import_cpu_per_rule_s": {r: round(v, 2) for r, v in sorted(per_rule.items())},
        "jobs_cpu_s": round(job_cpu, 1),
        "startup_cpu_s": round(start, 1),
        "startup_share": round(start / full["cpu_s"], 3),
        "physics_only_cpu_s": round(job_cpu - start, 1),
        "snakemake_cpu_s": round(full["cpu_s"] - job_cpu, 1),
        # exact accounting from the job logs (brakefiv.runlog): the benchmark records above
        # sample once a second and miss the end of short jobs
        "logged_jobs_cpu_s": logs.get("jobs_cpu_s"),
        "logged_startup_cpu_s": logs.get("jobs_startup_cpu_s"),
        "logged_startup_share": (
            round(logs["jobs_startup_cpu_s"] / full["cpu_s"], 3) if logs.get("jobs_cpu_s") else None
        ),
        "logged_body_cpu_s": logs.get("jobs_body_cpu_s"),
        "logged_snakemake_cpu_s": (
            round(full["cpu_s"] - logs["jobs_cpu_s"], 1) if logs.get("jobs_cpu_s") else None
        ),
    }


def bench_stages() -> dict:
    res = {}
    for name in STAGE_BENCHMARKS:
        path = REPO / "benchmarks" / name
        if not path.exists():
            continue
        r = timed([sys.executable, str(path)], REPO, OUT / f"{path.stem}.log")
        r["output"] = (OUT / f"{path.stem}.log").read_text()[-4000:]
        res[path.stem] = r
        print(name, r["wall_s"], "s", flush=True)
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=REPO / "config" / "config.yaml")
    ap.add_argument("--campaign", default="paper", help="campaign of the partial rerun")
    ap.add_argument("--temperature", type=float, default=-20.0, help="its temperature changed")
    ap.add_argument("--skip-builds", action="store_true")
    ap.add_argument("--skip-stages", action="store_true")
    ap.add_argument("--jobs1", action="store_true", help="also time the -j1 build")
    ap.add_argument("--keep", type=Path, default=None, help="copy the -j2 build's results/ here")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    result: dict = {"machine": {"cpus": os.cpu_count(), "load_avg_start": os.getloadavg()}}
    result["startup"] = bench_startup()
    print("startup", result["startup"], flush=True)
    if not args.skip_builds:
        result["config"] = str(args.config)
        result["builds"] = bench_builds(args.config, args.jobs1, args.campaign, args.temperature, args.keep)
        result["shares"] = shares(result["builds"], result["startup"], args.config)
    if not args.skip_stages:
        result["stages"] = bench_stages()
    result["machine"]["load_avg_end"] = os.getloadavg()
    (OUT / "summary.json").write_text(json.dumps(result, indent=2))
    summary = {k: v for k, v in result.items() if k != "stages"}
    print(json.dumps(summary, indent=2))
    if "builds" in result:
        b, sh = result["builds"], result["shares"]
        f, p = b["full_j2"], b["partial_rerun"]
        print(
            f"\njobs {b['jobs']} | -j2 wall {f['wall_s']} s | CPU {f['cpu_s']} s"
            f" | CPU/job {f['cpu_per_job_s']} s"
            f" | physics-only CPU {sh['physics_only_cpu_s']} s | start-up share {sh['startup_share']:.0%}"
            f" | job logs: CPU {sh['logged_jobs_cpu_s']} s, start-up {sh['logged_startup_cpu_s']} s"
            f" ({sh['logged_startup_share']:.0%} of all CPU), Snakemake {sh['logged_snakemake_cpu_s']} s"
            f" | peak job RSS {f['max_job_rss_mb']} MB (job logs: {f['logs']['max_job_rss_mb']} MB)"
            f" | partial rerun {p['wall_s']} s"
            f" ({sum(b['partial_plan'].values())} jobs)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
