"""Benchmark and characterise the virtual rig (numbers for docs/performance-rig.md and
docs/virtual-rig.md).

Usage::

    .venv/bin/python benchmarks/bench_rig.py [--runs N] [--sample-rate HZ] [--profile]

Measures, on the default campaign ``paper`` of config/config.yaml:

* wall time of one stop and one drag run (kernel, sensors, total) and of writing it;
* time per internal step of the compiled kernel and of the pure Python reference;
* peak resident memory of this process;
* the vibration and sound statistics of the stops (RMS against speed, sound RMS over runs)
  and the Stribeck fit measures e and R2 of the pooled binned mu-v points (scipy curve_fit,
  geometric bins as in the preprocess config).
"""

from __future__ import annotations

import argparse
import copy
import cProfile
import pstats
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import curve_fit

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from brakefiv.laws import Friction, stribeck  # noqa: E402
from brakefiv.rig import kernel  # noqa: E402
from brakefiv.rig.format import write_rig  # noqa: E402
from brakefiv.rig.virtual import run_settings, simulate_run  # noqa: E402


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def kernel_step_times() -> tuple[float, float]:
    rng = np.random.default_rng(0)
    L = 4096
    p = dict.fromkeys(kernel.P_NAMES, 0.0)
    p.update(dt=1 / 80000, substeps=4, omega0=40.0, omega_end=0.1, R=0.13, J=25.0, F_b=500.0, m_t=0.5,
             c_t=300.0, k_t=1.78e7, m_n=0.5, c_n=250.0, k_n=6e6, k_c=3.5e7, m_d=3.0, c_d=330.0, k_d=3.6e8,
             kappa=0.115, g=1.0, C_th=1500.0, h_th=15.0, T_amb=20.0,
             **kernel.friction_slots(Friction.of("stribeck", [0.4, 0.9, 1.08, 15.6])))  # fmt: skip
    pv = np.array([p[k] for k in kernel.P_NAMES])
    surf, mut = rng.normal(0, 3e-7, (2, L)), rng.normal(0, 0.02, (2, L))
    clamp, n = np.zeros(L), 20000
    drift = np.zeros(n)
    out = np.zeros((kernel.N_OUT, 4 * n), np.float32)
    kernel.integrate(pv, 10, surf, mut, clamp, drift, out)  # compile / load cache
    t0 = time.perf_counter()
    steps = kernel.integrate(pv, n, surf, mut, clamp, drift, out)
    t_c = (time.perf_counter() - t0) / steps
    n_ref = 500
    t0 = time.perf_counter()
    steps = kernel.integrate_reference(pv, n_ref, surf, mut, clamp, drift, out)
    t_r = (time.perf_counter() - t0) / steps
    return t_c, t_r


def fit_measures(points: list[tuple[float, float]]) -> tuple[float, float]:
    v, y = np.array(points).T

    def f(v, mk, ms, a, b):
        return stribeck(v, mk, ms, a, b)

    popt, _ = curve_fit(f, v, y, p0=[0.4, 0.85, 1.5, 5.0], bounds=([0.3, 0.5, 0.1, 0.1], [0.5, 2.0, 10, 30]))
    fit = f(v, *popt)
    return float(np.mean(np.abs(y - fit) / y)), float(
        1 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2)
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sample-rate", type=float, default=None)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    c = copy.deepcopy(yaml.safe_load((REPO / "config" / "config.yaml").read_text())["campaigns"]["paper"])
    if args.sample_rate:
        c["sample_rate"] = args.sample_rate
    fs = c["sample_rate"]
    print(f"# virtual rig benchmark, sample rate {fs:g} Hz, {args.runs} stops per temperature")
    t_c, t_r = kernel_step_times()
    print(f"kernel: compiled {t_c * 1e9:.0f} ns/step, reference {t_r * 1e6:.1f} us/step (x{t_r / t_c:.0f})")
    simulate_run(run_settings(c, 20.0, "drag"), "drag", 30.0, 1, "bench")  # warm up
    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        simulate_run(run_settings(c, 20.0, "stop"), "stop", 70.0, 1, "paper")
        prof.disable()
        pstats.Stats(prof).sort_stats("cumulative").print_stats(12)
    edges_kmh = np.arange(0, 75, 5.0)
    edges_v = np.geomspace(0.01, 6.5, 26)
    with tempfile.TemporaryDirectory() as tmp:
        for temp in (20.0, -20.0):
            s = run_settings(c, temp, "stop")
            times, wtimes, durations, snd = [], [], [], []
            rms = np.zeros((args.runs, len(edges_kmh) - 1, 2))
            pts: list[tuple[float, float]] = []
            for r in range(1, args.runs + 1):
                t0 = time.perf_counter()
                ds, truth = simulate_run(s, "stop", 70.0, r, "paper")
                times.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                write_rig(ds, Path(tmp) / f"run{r}.nc")
                wtimes.append(time.perf_counter() - t0)
                durations.append(truth["duration"])
                v = ds.speed.values
                for b in range(len(edges_kmh) - 1):
                    m = (v >= edges_kmh[b]) & (v < edges_kmh[b + 1])
                    rms[r - 1, b, 0] = ds.acc_tangential.values[m].std() if m.any() else np.nan
                    rms[r - 1, b, 1] = ds.acc_normal.values[m].std() if m.any() else np.nan
                snd.append(float(np.sqrt(np.mean(ds.sound_pressure.values.astype(float) ** 2))))
                vr = v / 3.6 * ds.attrs["friction_radius"] / ds.attrs["wheel_radius"]
                mu = ds.torque.values / (2 * ds.attrs["friction_radius"] * ds.normal_force.values)
                idx = np.digitize(vr, edges_v)
                for b in range(1, len(edges_v)):
                    m = idx == b
                    if m.sum() >= 100:
                        pts.append((float(vr[m].mean()), float(mu[m].mean())))
            size = (Path(tmp) / "run1.nc").stat().st_size / 1e6
            e, r2 = fit_measures(pts)
            print(
                f"\nT = {temp:g} degC: stop {np.mean(times):.2f} s (simulate) + {np.mean(wtimes):.2f} s "
                f"(write), duration {np.mean(durations):.1f} s, file {size:.1f} MB"
            )
            print(f"  Stribeck fit of {len(pts)} pooled points: e = {100 * e:.2f} %, R2 = {100 * r2:.1f} %")
            print(f"  sound pressure RMS over the stop: {np.mean(snd):.4f} +- {np.std(snd):.4f} Pa")
            print("  speed bin [km/h]   acc_t RMS [m s-2]   acc_n RMS [m s-2]")
            for b in range(len(edges_kmh) - 1):
                mt, mn = np.nanmean(rms[:, b, 0]), np.nanmean(rms[:, b, 1])
                print(f"  {edges_kmh[b]:4.0f}-{edges_kmh[b + 1]:4.0f}        {mt:8.2f}            {mn:8.2f}")
    s = run_settings(c, 20.0, "drag")
    t0 = time.perf_counter()
    simulate_run(s, "drag", 50.0, 1, "paper")
    print(f"\ndrag 50 km/h, {c['drags']['duration']} s: {time.perf_counter() - t0:.2f} s")
    print(f"peak RSS of this process: {peak_mb():.0f} MB")


if __name__ == "__main__":
    main()
