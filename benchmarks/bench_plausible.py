"""Benchmark of the plausible-space evaluation of paper A sec. 4.2 (docs/plausible-space.md).

For readings of ``config/config.yaml`` (``simulate.plausible``; default 2048 parameter sets per
reading), in one process and one run (ratios, robust to a busy machine; CPU time of the process):

* **former method** (main at 334f328): linear stability of every set, then the general kernel
  (:func:`brakefiv.simulate.kernel.integrate`, dense 10 kHz output, ``numerics.max_step``) for 1 s
  from the stuck start, for the linearly unstable sets only (re-implemented here, 15 lines);
* **now**: :func:`brakefiv.simulate.plausible.evaluate_reading`: every set with steady braking from
  two starts (perturbed, stuck) in the batched kernel (:mod:`brakefiv.simulate.batch`) with early
  stop and its own step cap;
* **constant factor alone**: the same runs (the first ``--kernel-runs`` stuck starts) through both
  kernels with the same step cap (1e-4 s), no early stop, the same duration: ns per step of the
  general kernel (with its dense output) and of the batched one.

Writes ``benchmarks/out/bench_plausible.json``.

Run: .venv/bin/python benchmarks/bench_plausible.py [--samples N] [--kernel-runs N] [reading ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from brakefiv.simulate import batch, runs
from brakefiv.simulate import kernel as K
from brakefiv.simulate import plausible as P

REPO = Path(__file__).resolve().parents[1]
SIM = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["simulate"]
TABLE1 = pd.read_csv(REPO / "resources" / "paperA_table1.csv")
#: the adopted reading, and the dearest of the former method (most linearly unstable points)
DEFAULT = ["primary-sliding_ms-adhesion", "primary-vehicle_kmh-sliding"]


def _cells(cfg: dict, reading: str):
    pc = cfg["plausible"]
    rd = P.reading_by_name(pc, reading)
    prm = P.sample_parameters(pc["ranges"], pc["samples"], pc["seed"])
    tab = P.table1_laws(TABLE1, rd.split)
    c = rd.factor(prm["rolling_radius"], prm["friction_radius"])
    speeds = [float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])]
    for t in sorted(tab):
        for v in speeds:
            yield rd, prm, tab[t], c, v, P.batched_growth(prm, tab[t], c, v, 3, rd.branch)


def former(cfg: dict, reading: str) -> dict:
    """The method of 334f328: 1 s of the general kernel from the stuck start, unstable sets only."""
    num = runs.Numerics.from_config(cfg["numerics"])
    t0 = time.process_time()
    steps = nruns = 0
    for rd, prm, law, c, v, op in _cells(cfg, reading):
        for i in np.flatnonzero(op["valid"] & (op["growth"] > 0)):
            model = P.model_of(prm, int(i), 3, rd.branch)
            f = P.scaled_law(law, float(c[i]))
            y0 = model.equilibrium(v, f)
            y0[1] += y0[5] * model.friction_radius
            out = K.integrate(y0, model.to_array(f), 1.0, num.dt_out, num.rtol, num.atol_vector(), num.h_max)
            steps += int(out[3]) + int(out[4])
            nruns += 1
    cpu = time.process_time() - t0
    return {
        "cpu_s": round(cpu, 2),
        "runs": nruns,
        "run_seconds": float(nruns),
        "steps": steps,
        "ns_per_step": _ns(cpu, steps),
    }


def now(cfg: dict, reading: str) -> dict:
    t0 = time.process_time()
    ds = P.evaluate_reading(TABLE1, cfg, reading)
    cpu = time.process_time() - t0
    steps = int(sum(ds[f"steps_{s}"].sum() for s in P.STARTS))
    run = ds["stop_stuck"].values >= 0
    rs = float(sum(ds[f"run_time_{s}"].values[run].sum() for s in P.STARTS))
    return {
        "cpu_s": round(cpu, 2),
        "runs": int(2 * run.sum()),
        "run_seconds": round(rs, 1),
        "mean_run_time_s": round(rs / max(2 * run.sum(), 1), 3),
        "steps": steps,
        "ns_per_step": _ns(cpu, steps),
    }


def kernels(cfg: dict, reading: str, n_runs: int, duration: float = 0.5) -> dict:
    """ns per step of both kernels on the same stuck-start runs, same step cap, no early stop."""
    num = runs.Numerics.from_config(cfg["numerics"])
    rules = batch.Rules.from_config(dict(cfg["plausible"]["run"], duration=duration), 0.0)
    rules = dataclasses.replace(rules, converge_tolerance=0.0, decay=0.0)
    rd, prm, law, c, v, op = next(
        x for x in _cells(cfg, reading) if (x[5]["valid"] & (x[5]["growth"] > 0)).sum() >= 1
    )
    idx = np.flatnonzero(op["valid"])[:n_runs]
    offset = op["vr0"][idx]
    par, code, lawp, y0 = P.cell_runs(prm, idx, op, law, c, 3, rd.branch, offset, False, 0.01, num.h_max, 1e9)
    par[batch.F["stable"]] = 0.0  # never stop on decay
    batch.integrate(par[:, :1], code, lawp[:, :1], y0[:, :1], rules, num.rtol, num.atol_vector())  # compile
    t0 = time.process_time()
    _, _, _, st = batch.integrate(par, code, lawp, y0, rules, num.rtol, num.atol_vector())
    cpu_b = time.process_time() - t0
    t0 = time.process_time()
    steps_k = 0
    for j, i in enumerate(idx):
        model = P.model_of(prm, int(i), 3, rd.branch)
        f = P.scaled_law(law, float(c[i]))
        y = model.equilibrium(v, f)
        y[1] += offset[j]
        out = K.integrate(y, model.to_array(f), duration, num.dt_out, num.rtol, num.atol_vector(), num.h_max)
        steps_k += int(out[3]) + int(out[4])
    cpu_k = time.process_time() - t0
    steps_b = int(st.sum())
    return {
        "runs": int(idx.size),
        "duration_s": duration,
        "general_kernel": {"cpu_s": round(cpu_k, 3), "steps": steps_k, "ns_per_step": _ns(cpu_k, steps_k)},
        "batched_kernel": {"cpu_s": round(cpu_b, 3), "steps": steps_b, "ns_per_step": _ns(cpu_b, steps_b)},
    }


def _ns(cpu: float, steps: int) -> float:
    return round(1e9 * cpu / steps, 1) if steps else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("readings", nargs="*", default=DEFAULT)
    ap.add_argument("--samples", type=int, default=int(SIM["plausible"]["samples"]))
    ap.add_argument("--kernel-runs", type=int, default=200)
    a = ap.parse_args()
    cfg = dict(SIM, plausible=dict(SIM["plausible"], samples=a.samples))
    small = dict(SIM, plausible=dict(SIM["plausible"], samples=4))
    rows = []
    for reading in a.readings:
        P.evaluate_reading(TABLE1, small, reading)  # compile / load the numba cache outside the timing
        former(small, reading)
        row = {
            "reading": reading,
            "sets": a.samples,
            "former": former(cfg, reading),
            "now": now(cfg, reading),
        }
        row["cpu_ratio_now_over_former"] = round(row["now"]["cpu_s"] / row["former"]["cpu_s"], 3)
        row["kernels"] = kernels(cfg, reading, a.kernel_runs)
        rows.append(row)
        print(json.dumps(row))
    out = {"readings": rows, "load_average": list(os.getloadavg())}
    dest = REPO / "benchmarks" / "out"
    dest.mkdir(exist_ok=True)
    (dest / "bench_plausible.json").write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
