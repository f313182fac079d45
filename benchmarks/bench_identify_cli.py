"""Benchmark of ``python -m brakefiv identify`` on large CSV files (docs/performance.md).

Writes synthetic two-sided force records (Armstrong-Helouvry truth: F_c 35 N,
F_s 55 N, v_s 0.05 m/s, delta 1, F_v 120 N s/m, velocity +-0.4 m/s, AR(1) noise)
of 10^4, 10^5 and 10^6 rows and times the CLI end to end (reading, GA on a
subsample, final fit on all rows, profile, bootstrap) with and without
``--compare``. Usage: ``.venv/bin/python benchmarks/bench_identify_cli.py [rows ...]``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from brakefiv.laws import LAWS

TRUTH = [35.0, 55.0, 0.05, 1.0, 120.0]


def write_record(path: Path, n: int, seed: int = 0) -> None:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    v = 0.4 * np.sin(2 * np.pi * t / max(n / 8, 10))
    e = np.empty(n)
    w = rng.normal(0, 1.0, n)
    e[0] = w[0]
    for i in range(1, n):  # AR(1) noise, phi 0.8 (once per file, not timed)
        e[i] = 0.8 * e[i - 1] + w[i]
    f = LAWS["armstrong"].func(TRUTH, v) + e
    np.savetxt(
        path,
        np.column_stack([v, f]),
        delimiter=",",
        header="velocity,friction_force",
        comments="",
        fmt="%.7g",
    )


def time_cli(path: Path, *extra: str) -> tuple[float, dict]:
    out = path.with_suffix(".json")
    t0 = time.perf_counter()
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "brakefiv",
            "identify",
            "--input",
            str(path),
            "--output",
            str(out),
            "--model",
            "armstrong",
            "--quiet",
            *extra,
        ],
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 3):
        raise SystemExit(proc.stderr)
    return wall, json.loads(out.read_text())


def main(rows: list[int]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        for n in rows:
            path = Path(tmp) / f"rec{n}.csv"
            write_record(path, n)
            for extra in ((), ("--compare",)):
                wall, res = time_cli(path, *extra)
                p = res["preferred"]["params"]
                print(
                    f"{n:>8} rows {' '.join(extra) or '(single law)':<14} {wall:7.1f} s  "
                    f"preferred {res['preferred']['model']}  F_c {p.get('F_c', float('nan')):.2f}  "
                    f"F_v {p.get('F_v', float('nan')):.2f}  passed {res['verdict']['passed']}",
                    flush=True,
                )


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [10_000, 100_000, 1_000_000])
