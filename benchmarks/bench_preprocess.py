"""Benchmark of the preprocessing stage: wall time and peak memory per job.

Each job (``preprocess_run`` on one rig file, ``preprocess_condition`` on the runs of one
condition, one Fig. 3-6 figure) runs in a fresh Python subprocess, as Snakemake runs it,
and reports its wall time and peak resident memory (``ru_maxrss``, which includes the
interpreter and the imports of numpy/scipy/xarray/netCDF4).

By default the rig files are made here at the size of the default campaign (20 kHz,
a 30 s stop, the longest of the default campaign; float32 as the virtual rig writes
them). ``--rig-dir DIR`` benchmarks existing rig files instead (e.g.
``results/paper/rig/T-20/stop_v70``).

Usage::

    .venv/bin/python benchmarks/bench_preprocess.py [--runs 20] [--duration 30] [--rig-dir DIR]

Prints one JSON document; the numbers go into docs/performance-preprocess.md.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

REPO = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, resource, sys, time
t0 = time.perf_counter()
kind, args = sys.argv[1], json.loads(sys.argv[2])
if kind == "run":
    from brakefiv.preprocess.run import preprocess_run_file
    from brakefiv.preprocess.settings import Settings
    preprocess_run_file(args["rig"], args["out"], Settings.from_config(args["settings"]), "bench")
elif kind == "condition":
    from brakefiv.preprocess.condition import aggregate_condition_files
    aggregate_condition_files(args["runs"], args["out"], "bench")
else:
    from brakefiv.figures.experiment import experiment_figure
    experiment_figure(int(args["figure"]), args["conditions"], args["out"], args["settings"])
wall = time.perf_counter() - t0
print(json.dumps({"wall_s": wall, "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def make_stop(path: Path, run: int, fs: float, duration: float, temp: float) -> None:
    """A 70 km/h -> 0 stop at 500 N with broadband noise and two modes (float32)."""
    from brakefiv.rig.format import write_rig

    rng = np.random.default_rng(run)
    n = int(duration * fs)
    t = np.arange(n) / fs
    speed = 70.0 * np.clip(1 - t / (duration - 0.5), 0, 1) + 0.0
    v = speed / 3.6 * 0.13 / 0.43
    mu = (0.40 + 0.5 * np.exp(-1.1 * v)) * np.tanh(15.6 * v)
    force = 500.0 + 5.0 * rng.standard_normal(n)
    data = {
        "speed": speed,
        "normal_force": force,
        "torque": mu * 2 * 0.13 * force + 2.0 * rng.standard_normal(n),
        "acc_tangential": np.sin(2 * np.pi * 2100 * t) * (1 + 3 * (speed < 30)) + rng.standard_normal(n),
        "acc_normal": 0.5 * np.sin(2 * np.pi * 3400 * t) + rng.standard_normal(n),
        "sound_pressure": 0.05 * np.sin(2 * np.pi * 2100 * t) + 0.01 * rng.standard_normal(n),
        "disc_temperature": temp + 40 * t / duration,
    }
    units = {
        "speed": "km/h",
        "normal_force": "N",
        "torque": "N m",
        "acc_tangential": "m s-2",
        "acc_normal": "m s-2",
        "sound_pressure": "Pa",
        "disc_temperature": "degC",
    }
    ds = xr.Dataset(
        {k: ("time", v.astype(np.float32), {"units": units[k]}) for k, v in data.items()},
        coords={"time": ("time", t, {"units": "s"})},
        attrs={
            "format": "brakefiv-rig/1",
            "ambient_temperature": temp,
            "test_mode": "stop",
            "nominal_speed": 70.0,
            "nominal_normal_force": 500.0,
            "run": run,
            "friction_radius": 0.13,
            "wheel_radius": 0.43,
            "pads": 2,
        },
    )
    write_rig(ds, path)


def child(kind: str, **args: object) -> dict[str, float]:
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, kind, json.dumps(args)], capture_output=True, text=True, check=True
    )
    res = json.loads(proc.stdout.strip().splitlines()[-1])
    res["process_wall_s"] = time.perf_counter() - t0  # including interpreter start and imports
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--duration", type=float, default=30.0, help="stop duration [s]")
    ap.add_argument("--fs", type=float, default=20000.0, help="sampling rate [Hz]")
    ap.add_argument("--rig-dir", type=Path, default=None)
    ap.add_argument("--config", type=Path, default=REPO / "config" / "config.yaml")
    a = ap.parse_args()

    import yaml

    cfg = yaml.safe_load(a.config.read_text())["preprocess"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        conds = []
        report: dict[str, object] = {"settings": str(a.config)}
        for temp in (20.0, -20.0):
            rigs: list[Path | None] = (
                list(sorted(a.rig_dir.glob("*.nc"))) if a.rig_dir is not None else [None] * a.runs
            )
            runs, per_run, sizes = [], [], []
            for i, rig in enumerate(rigs):
                path = rig
                if path is None:  # made here, one at a time (a 30 s run is 20 MB)
                    path = tmp / f"rig_T{temp:g}_{i + 1}.nc"
                    make_stop(path, i + 1, a.fs, a.duration, temp)
                sizes.append(path.stat().st_size)
                out = tmp / f"pre_T{temp:g}_{i}.nc"
                per_run.append(child("run", rig=str(path), out=str(out), settings=cfg))
                runs.append(str(out))
                if rig is None:
                    path.unlink()
            cond = tmp / f"cond_T{temp:g}.nc"
            res_c = child("condition", runs=runs, out=str(cond))
            conds.append(str(cond))
            report["rig_dir" if a.rig_dir is not None else f"T{temp:g}"] = {
                "runs": len(rigs),
                "rig_file_mb": round(float(np.mean(sizes)) / 2**20, 2),
                "pre_run_file_mb": round(sum(Path(r).stat().st_size for r in runs) / len(runs) / 2**20, 3),
                "pre_cond_file_mb": round(cond.stat().st_size / 2**20, 3),
                "preprocess_run_wall_s_median": float(np.median([r["wall_s"] for r in per_run])),
                "preprocess_run_wall_s_max": float(np.max([r["wall_s"] for r in per_run])),
                "preprocess_run_process_s_median": float(np.median([r["process_wall_s"] for r in per_run])),
                "preprocess_run_peak_rss_mb_max": float(np.max([r["peak_rss_mb"] for r in per_run])),
                "preprocess_condition": res_c,
            }
            if a.rig_dir is not None:
                break
        figs = {}
        for n in (3, 4, 5, 6):
            figs[f"fig{n}"] = child(
                "figure", figure=n, conditions=conds, out=str(tmp / f"fig{n}.png"), settings=cfg["figures"]
            )
        report["figures"] = figs
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
