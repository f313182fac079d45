"""Benchmark of the paper B stage (Hassan et al. 2016): Green's function, closed-loop pad
simulation, null baseline, and optionally the whole stage through Snakemake.

    .venv/bin/python benchmarks/bench_paperb.py            # kernels
    .venv/bin/python benchmarks/bench_paperb.py --stage    # + paperb_all on config/config.yaml

Numbers go to docs/performance-paperb.md (timings are machine dependent; not asserted in tests).
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from brakefiv.paperb import audit, disc, greens, matching, pad, tables

REPO = Path(__file__).resolve().parents[1]
RES = REPO / "resources"


def best(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--stage", action="store_true", help="also time snakemake paperb_all (default config)")
    args = ap.parse_args()
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["paperB"]
    t6 = tables.load_pad(RES / "paperB_table6.csv")
    u = tables.load_points(RES / "paperB_table5.csv")
    model = audit.build_model(t6, u, cfg["pad"]["variants"]["consistent"], 0.0, 0.0)
    om = 2 * np.pi * np.linspace(1.0, 1000.0, 512)

    def vec():
        greens.greens(u, u, om, model.length, model.rho_a, model.ei)

    def loop():
        out = np.empty((om.size, u.size, u.size))
        for i, w in enumerate(om):
            for j, uj in enumerate(u):
                out[i, :, j] = greens.greens(u, [uj], [w], model.length, model.rho_a, model.ei)[0, :, 0]

    t_vec, t_loop = best(vec), best(loop, 1)
    t_modal = best(lambda: greens.greens_modal(u, u, om[:16], model.length, model.rho_a, model.ei, 10000), 1)
    print(
        f"greens 18x18 points x 512 frequencies: vectorised {t_vec * 1e3:.1f} ms, "
        f"python loop {t_loop * 1e3:.0f} ms, speed-up {t_loop / t_vec:.0f}x"
    )
    print(f"modal-sum reference, 16 frequencies, 10000 modes: {t_modal * 1e3:.0f} ms")

    ema = tables.load_ema(RES / "paperB_table1.csv")
    k = disc.wave_table(np.array([1, 3, 5, 6, 7, 8, 9, 10]), cfg["disc"]["diameter"])[
        "wavenumber_rad_m"
    ].to_numpy()
    f, a = ema["frequency_hz"].to_numpy(), ema["amplitude_m"].to_numpy()
    c = cfg["pad"]
    t = np.arange(int(c["duration"] * c["sample_rate"])) / c["sample_rate"]
    system = pad.modal_system(model, int(c["n_flex_modes"]))
    wd = disc.disc_response(u, t, a, k, f, 83.77)
    wdt = disc.disc_velocity(u, t, a, k, f, 83.77)
    z = np.zeros_like(wd)
    t_in = best(
        lambda: (disc.disc_response(u, t, a, k, f, 83.77), disc.disc_velocity(u, t, a, k, f, 83.77)), 1
    )
    t_sim = best(lambda: pad.simulate(model, system, t, wd, wdt, z, z, np.array([0.0])), 2)
    print(
        f"closed-loop simulation, {t.size} steps, {system.omegas.size} modes: {t_sim:.3f} s "
        f"({t_sim / t.size * 1e6:.1f} us/step); disc input {t_in:.3f} s"
    )

    t7 = tables.load_dynamometer(RES / "paperB_table7.csv")
    e = t7.loc[t7["speed"] == "R3", "experiment_hz"].to_numpy()
    t_rand = best(lambda: matching.random_baseline(e, 25, (0.0, 1000.0), 10000, np.random.default_rng(0)), 1)
    print(f"random-line baseline, 10000 draws x 25 lines x {e.size} lines: {t_rand * 1e3:.0f} ms")
    print(f"peak RSS of this process: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")

    if args.stage:
        with tempfile.TemporaryDirectory() as wd_:
            cmd = [
                str(Path(sys.executable).with_name("snakemake")),
                "--snakefile",
                str(REPO / "Snakefile"),
                "--directory",
                wd_,
                "--configfile",
                str(REPO / "config" / "config.yaml"),
                "--cores",
                "2",
                "paperb_all",
                "--quiet",
            ]
            t0 = time.perf_counter()
            subprocess.run(cmd, cwd=REPO, check=True, capture_output=True)
            print(f"snakemake paperb_all (19 jobs, default config): {time.perf_counter() - t0:.1f} s wall")


if __name__ == "__main__":
    main()
