"""``make bench``: the performance suite of brakefiv.

Measures, in one run on this machine:

1. the full default build (config/config.yaml) from scratch with ``-j2`` and with
   ``-j1``: wall time, peak memory (sum of the resident sets of snakemake and its jobs,
   sampled every 0.2 s) and the speed-up;
2. a partial rerun after changing one temperature's setting in one campaign: which
   jobs rerun and how long it takes;
3. the stage benchmarks of ``benchmarks/bench_*.py`` (ODE kernel against solve_ivp,
   GA against the per-individual loop and differential evolution, rig, preprocessing,
   paper B), each run as its own process.

Results go to ``benchmarks/out/`` (git-ignored) as JSON; ``docs/performance.md``
reports them. Usage::

    .venv/bin/python benchmarks/run_all.py [--skip-builds] [--skip-stages] [--jobs1]
"""

from __future__ import annotations

import argparse
import json
import os
import re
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


def timed(cmd: list[str], cwd: Path, log: Path) -> dict:
    """Run ``cmd``; return wall time, peak tree RSS and exit code."""
    t0 = time.perf_counter()
    with open(log, "w") as fh:
        p = subprocess.Popen(cmd, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT)
        ps = psutil.Process(p.pid)
        peak = 0
        while p.poll() is None:
            peak = max(peak, _tree_rss(ps))
            time.sleep(0.2)
    return {
        "cmd": " ".join(cmd),
        "wall_s": round(time.perf_counter() - t0, 1),
        "peak_rss_mb": round(peak / 2**20),
        "returncode": p.returncode,
    }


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


def bench_builds(jobs1: bool) -> dict:
    config = REPO / "config" / "config.yaml"
    res: dict = {}
    base = Path(tempfile.mkdtemp(prefix="brakefiv-bench-"))
    try:
        runs = [("j2", 2)] + ([("j1", 1)] if jobs1 else [])
        for name, cores in runs:
            wd = base / name
            wd.mkdir()
            res[f"full_{name}"] = timed(snakemake_cmd(wd, cores, config), REPO, OUT / f"full_{name}.log")
            print(name, res[f"full_{name}"], flush=True)
        if jobs1:
            res["speedup_j2_over_j1"] = round(res["full_j1"]["wall_s"] / res["full_j2"]["wall_s"], 2)
        # partial rerun: one temperature's friction setting in campaign 'paper'
        cfg = yaml.safe_load(config.read_text())
        tcfg = next(t for t in cfg["campaigns"]["paper"]["temperatures"] if t["ambient"] == -20)
        tcfg["friction"]["mu_s"] = round(tcfg["friction"]["mu_s"] + 0.01, 6)
        changed = base / "changed.yaml"
        changed.write_text(yaml.safe_dump(cfg, sort_keys=False))
        wd = base / "j2"
        plan = subprocess.run(snakemake_cmd(wd, 2, changed, "-n"), cwd=REPO, capture_output=True, text=True)
        res["partial_plan"] = job_stats(plan.stdout)
        res["partial_rerun"] = timed(snakemake_cmd(wd, 2, changed), REPO, OUT / "partial.log")
        print("partial", res["partial_plan"], res["partial_rerun"], flush=True)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    return res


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
    ap.add_argument("--skip-builds", action="store_true")
    ap.add_argument("--skip-stages", action="store_true")
    ap.add_argument("--jobs1", action="store_true", default=True, help="also time the -j1 build")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    result: dict = {"machine": {"cpus": os.cpu_count(), "load_avg_start": os.getloadavg()}}
    if not args.skip_builds:
        result["builds"] = bench_builds(args.jobs1)
    if not args.skip_stages:
        result["stages"] = bench_stages()
    result["machine"]["load_avg_end"] = os.getloadavg()
    (OUT / "summary.json").write_text(json.dumps(result, indent=2))
    print(json.dumps({k: v for k, v in result.items() if k != "stages"}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
