"""Benchmark of the plausible-space evaluation of paper A sec. 4.2 (docs/plausible-space.md).

For readings of ``config/config.yaml`` (``simulate.plausible``; default 2048 parameter sets per
reading) times :func:`brakefiv.simulate.plausible.evaluate_reading`: linear stability of every
set (batched eigenvalues) and the compiled DOPRI5 run of the linearly unstable ones. The kernel
is compiled (and cached) before timing. Reports per reading the CPU time of the process, the wall
time and the sets simulated, with the two readings run side by side in two processes (the
2-core machine, as Snakemake runs one job per reading), and the load average. Target: >= 2000
sets per reading in under 2 minutes. Writes ``benchmarks/out/bench_plausible.json``.

Run: .venv/bin/python benchmarks/bench_plausible.py [reading ...]
"""

from __future__ import annotations

import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd
import yaml

from brakefiv.simulate import plausible as P

REPO = Path(__file__).resolve().parents[1]
SIM = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["simulate"]
TABLE1 = pd.read_csv(REPO / "resources" / "paperA_table1.csv")
#: the cheapest and the dearest reading types of the default config (fewest / most unstable sets)
DEFAULT = ["primary-sliding_ms-adhesion", "alternative-vehicle_kmh-sliding"]


def one(reading: str) -> dict:
    t0, w0 = time.process_time(), time.perf_counter()
    ds = P.evaluate_reading(TABLE1, SIM, reading)
    return {
        "reading": reading,
        "sets": int(ds.sizes["sample"]),
        "runs_simulated": int(ds["simulated"].sum()),
        "runs_total": int(ds["growth_rate"].size),
        "cpu_s": round(time.process_time() - t0, 2),
        "wall_s": round(time.perf_counter() - w0, 2),
    }


def _warm(reading: str) -> None:
    """Compile / load the numba cache in the worker, outside the timing."""
    P.evaluate_reading(TABLE1, dict(SIM, plausible=dict(SIM["plausible"], samples=4)), reading)


def main(readings: list[str]) -> None:
    w0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2) as ex:
        list(ex.map(_warm, readings))
        w0 = time.perf_counter()
        side = list(ex.map(one, readings))
    both = round(time.perf_counter() - w0, 2)
    out = {"two_processes": side, "two_processes_wall_s": both, "load_average": list(os.getloadavg())}
    for row in side:
        print(
            f"{row['reading']}: {row['sets']} sets, "
            f"{row['runs_simulated']}/{row['runs_total']} runs simulated, "
            f"CPU {row['cpu_s']} s, wall {row['wall_s']} s"
        )
    print(f"two readings side by side (2 processes): wall {both} s")
    dest = REPO / "benchmarks" / "out"
    dest.mkdir(exist_ok=True)
    (dest / "bench_plausible.json").write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main(sys.argv[1:] or DEFAULT)
