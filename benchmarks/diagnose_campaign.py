"""Benchmark of the diagnosis of one campaign (rule ``diagnose``) on synthetic preprocessed data.

Two temperatures, per temperature 6 stops from 70 km/h and 4 drag runs of 3 s (the hidden-effect
test programme), with one friction-law effect and one spectral effect. Reports the wall time and
the peak resident memory of :func:`brakefiv.diagnose.document.diagnose_campaign`.

Run: ``.venv/bin/python benchmarks/diagnose_campaign.py``
"""

from __future__ import annotations

import os

# one BLAS thread (before numpy loads; an explicit setting is kept): the in-process fits multiply
# small matrices, on which a second OpenBLAS thread only spins (docs/performance.md)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import resource
import sys
import tempfile
import time
from pathlib import Path

import yaml

from brakefiv.diagnose.document import diagnose_campaign
from brakefiv.io import write_json, write_netcdf

REPO = Path(__file__).resolve().parents[1]
# the synthetic preprocessed-data fixture is a test helper (tests/diagnose_synthetic.py)
sys.path.insert(0, str(REPO / "tests"))
from diagnose_synthetic import make_condition  # noqa: E402


def main() -> None:
    full = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg = {**full["diagnose"], "heldout_every": full["calibrate"]["heldout_every"]}  # the calibration's split
    effects = {"viscous_friction": {"c_v": 0.025}, "disc_runout": {"order": 3, "amplitude": 0.05}}
    with tempfile.TemporaryDirectory() as tmp:
        paths, params = [], []
        for temp in (20.0, -20.0):
            for mode, speed, runs in (("stop", 70.0, 6), ("drag", 10.0, 4)):
                p = Path(tmp) / f"T{temp:g}_{mode}.nc"
                write_netcdf(make_condition(mode, speed, temp, runs=runs, effects=effects, duration=3.0), p)
                paths.append(p)
            pj = Path(tmp) / f"p{temp:g}.json"
            write_json(
                pj, {"params": {"mu_k": 0.4, "mu_s": 0.8, "alpha": 1.0, "beta": 20.0}, "temperature": temp}
            )
            params.append(pj)
        t0 = time.perf_counter()
        doc, _, _ = diagnose_campaign("bench", paths, params, {}, cfg)
        wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"named: {[f['cause'] for f in doc['findings']]}")
    print(f"diagnose_campaign wall time: {wall:.2f} s; peak RSS of the process: {peak:.0f} MB")


if __name__ == "__main__":
    main()
