"""Benchmark of the identification stage (issue 3, Performance).

Part 1 (always): one GA run of paper A (N = 100, T = 2000, no early stop) on ~500
mu-v points: the compiled loop, the numpy GA vectorised over the population and the
per-individual reference loop, and scipy's differential_evolution on the same data and
bounds -- CPU per generation, ratios, SSR and evaluations, measured in one run.

Part 2 (``--stage``): wall time of the whole identification stage of the default
config (``config/config.yaml``, campaign ``paper``: 2 temperatures x (20 seeds +
20 runs + DE + comparison + summary) + tables and figures) with ``snakemake -j2``
on planted preprocessed stop files (20 runs x 25 bins, Table 1 parameters), so the
rig and preprocessing stages are not part of the timing.

    .venv/bin/python benchmarks/bench_ga.py [--stage] [--points 500] [--repeat 3] [--generations 2000]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from brakefiv.identify.de import run_de
from brakefiv.identify.ga import GAConfig, run_ga, run_ga_numpy, run_ga_reference
from brakefiv.identify.models import MODELS, stribeck

REPO = Path(__file__).resolve().parents[1]
TABLE1 = {"20": [0.4012, 0.8965, 1.0803, 15.62], "-20": [0.4223, 0.8367, 2.1402, 2.3361]}


def data(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    runs = max(n // 25, 1)
    v = np.tile(np.geomspace(0.01, 6.5, 25), runs)[:n]
    mu = stribeck(TABLE1["20"], v) + rng.normal(0, 0.02, v.size)
    return v, mu


def bench_ga(n_points: int, repeat: int, generations: int = 2000) -> dict:
    """One GA run (N = 100, no early stop) three ways on the same data and seed, interleaved,
    CPU time of the process, best of ``repeat``: the compiled loop (``run_ga``), the numpy GA
    vectorised over the population (``run_ga_numpy``) and the per-individual loop
    (``run_ga_reference``, at most 200 generations: it is slow), per generation."""
    model = MODELS["stribeck"]
    v, mu = data(n_points)
    cfg = GAConfig(population=100, generations=generations, stall_generations=0)
    ref_cfg = GAConfig(population=100, generations=min(generations, 200), stall_generations=0)
    out = {"points": int(v.size), "population": cfg.population, "generations": cfg.generations}
    run_ga(model, v, mu, GAConfig(population=10, generations=2), np.random.default_rng(1))  # compiled
    paths = (
        ("compiled", run_ga, cfg),
        ("numpy", run_ga_numpy, cfg),
        ("reference_loop", run_ga_reference, ref_cfg),
    )
    best = {name: math.inf for name, _, _ in paths}
    res = {}
    for _ in range(repeat):
        for name, fn, c in paths:
            t0 = time.process_time()
            res[name] = fn(model, v, mu, c, np.random.default_rng(1))
            best[name] = min(best[name], (time.process_time() - t0) / c.generations)
    for name, _, c in paths:
        out[name] = {
            "cpu_per_generation_ms": 1e3 * best[name],
            "generations_timed": c.generations,
            "ssr": res[name].ssr,
            "evaluations": res[name].evaluations,
        }
    de_times, de = [], None
    for _ in range(repeat):
        de = run_de(model, v, mu, model.bounds(), seed=1, maxiter=1000, popsize=25, tol=1e-10)
        de_times.append(de["wall_time_s"])
    out["differential_evolution"] = {
        "wall_s": min(de_times),
        "ssr": de["ssr"],
        "evaluations": de["evaluations"],
        "iterations": de["iterations"],
    }
    out["ratio_numpy_over_compiled"] = best["numpy"] / best["compiled"]
    out["ratio_loop_over_compiled"] = best["reference_loop"] / best["compiled"]
    out["compiled_minus_numpy_ssr"] = res["compiled"].ssr - res["numpy"].ssr
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def plant(workdir: Path, conf: dict) -> None:
    """Preprocessed stop files (PRE_COND layout) and truth files for campaign 'paper'."""
    camp = conf["campaigns"]["paper"]
    runs, speed = camp["stops"]["runs"], camp["stops"]["speed"]
    rng = np.random.default_rng(2)
    edges = np.geomspace(0.01, 6.5, 26)
    centres = np.sqrt(edges[:-1] * edges[1:])
    for t, theta in TABLE1.items():
        mu = stribeck(theta, centres)[None, :] + rng.normal(0, 0.02, (runs, 25))
        ds = xr.Dataset(
            {"mu_v": (("run", "sliding_speed"), mu, {"units": "1"})},
            coords={
                "run": np.arange(1, runs + 1),
                "sliding_speed": ("sliding_speed", centres, {"units": "m s-1"}),
            },
        )
        p = workdir / f"results/paper/preprocessed/T{t}/stop_v{speed}.nc"
        p.parent.mkdir(parents=True, exist_ok=True)
        ds.to_netcdf(p)
        for r in range(1, runs + 1):
            tp = workdir / f"results/paper/truth/T{t}/stop_v{speed}/run{r}.json"
            tp.parent.mkdir(parents=True, exist_ok=True)
            tp.write_text(
                json.dumps({"friction": dict(zip(("mu_k", "mu_s", "alpha", "beta"), theta, strict=True))})
            )


def bench_stage(cores: int = 2) -> dict:
    conf = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    rules = [
        "identify_temperature_paper",
        "identify_table1",
        "identify_consistency",
        "identify_fig8",
        "identify_convergence",
    ]
    temps = [str(int(t["ambient"])) for t in conf["campaigns"]["paper"]["temperatures"]]
    targets = [f"results/paper/identify/T{t}/params.json" for t in temps] + [
        "results/paper/tables/paperA_table1.csv",
        "results/paper/tables/paperA_consistency.csv",
        "results/paper/figures/paperA_fig8.png",
        "results/paper/figures/ga_convergence.png",
    ]
    work = Path(tempfile.mkdtemp(prefix="bench_identify_"))
    try:
        plant(work, conf)
        cmd = [
            str(Path(sys.executable).with_name("snakemake")),
            "--snakefile",
            str(REPO / "Snakefile"),
            "--directory",
            str(work),
            "--configfile",
            str(REPO / "config" / "config.yaml"),
            "--cores",
            str(cores),
            "--allowed-rules",
            *rules,
            "--",
            *targets,
        ]
        t0 = time.perf_counter()
        c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
        if proc.returncode:
            raise SystemExit(proc.stderr[-4000:])
        seeds = sorted((work / "results/paper/identify").glob("T*/seeds.json"))
        gens = [s["generations"] for p in seeds for s in json.loads(p.read_text())]
        summ = {
            t: json.loads((work / f"results/paper/identify/T{t}/summary.json").read_text()) for t in temps
        }
        return {
            "wall_s": wall,
            "cpu_s": cpu,
            "load_average_1min": os.getloadavg()[0],
            "cores": cores,
            "jobs": proc.stderr.count("Finished jobid"),
            "seed_generations_mean": float(np.mean(gens)),
            "refined": {t: s["refined"]["params"] for t, s in summ.items()},
            "fit": {t: {k: s["refined_fit"][k] for k in ("e_pct", "r2_pct")} for t, s in summ.items()},
        }
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=500)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--generations", type=int, default=2000)
    ap.add_argument("--stage", action="store_true", help="also time the identification stage (snakemake -j2)")
    args = ap.parse_args()
    res = {"ga": bench_ga(args.points, args.repeat, args.generations)}
    if args.stage:
        res["stage"] = bench_stage()
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
