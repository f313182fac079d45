"""Benchmark of the calibrated vibration baseline (issue 13, docs/performance.md).

1. Kernel speed: the compiled DOPRI5 kernel on a 5 s rig stop, unforced (``integrate``)
   and with the stochastic pad forcing (``integrate_forced``) at the same step cap; the
   unforced path is the code of every other simulate rule.
2. Whole campaign, calibrated: for each of two temperatures, one stop condition like the
   default campaign's (20 stops of 20 s at 20 kHz; generated here by an SDOF driven by
   amplitude-modulated white noise, not the virtual rig), the calibration
   (:func:`brakefiv.calibrate.condition.calibrate_condition` with the default config's
   families, folds and draws) and the calibrated stop simulation
   (:func:`brakefiv.simulate.stop.simulate_stop` with ``calibrate.stops`` stops). CPU time of
   the process and peak RSS.

Run: .venv/bin/python benchmarks/bench_calibration.py [--quick]   (--quick: 2 stops, 5 runs)
"""

from __future__ import annotations

import argparse
import math
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr
import yaml
from scipy.signal import cont2discrete, lfilter, ss2tf, welch

from brakefiv.calibrate.condition import calibrate_condition
from brakefiv.io import write_json, write_netcdf
from brakefiv.laws import Friction
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs
from brakefiv.simulate.model import rig_model
from brakefiv.simulate.stop import simulate_stop

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
SIM = CFG["simulate"]
ATTRS = {"friction_radius": 0.13, "wheel_radius": 0.46, "pads": 2, "nominal_normal_force": 500.0}
FRICTION = {"mu_s": 0.8965, "mu_k": 0.4012, "alpha": 1.0803, "beta": 15.62}


def kernel_speed(repeat: int = 3) -> dict[str, float]:
    model = rig_model(SIM["rig"], ATTRS)
    fr = Friction.of("stribeck", FRICTION)
    p = model.to_array(fr, deceleration=True, omega_end=1.0 / 3.6 / 0.46)
    y0 = model.equilibrium(30.0, fr)
    num = runs.Numerics()
    dt_f = 5e-5
    u = np.random.default_rng(0).normal(0.0, 5.0, int(5.0 / dt_f) + 2)
    p[K.P_FX_DT] = dt_f
    out = {}
    for name, fn in (
        ("unforced", lambda: K.integrate(y0, p, 5.0, 1e-4, 1e-6, num.atol_vector(), dt_f)),
        ("forced", lambda: K.integrate_forced(y0, p, u, 5.0, 1e-4, 1e-6, num.atol_vector(), dt_f)),
    ):
        fn()  # compile / load cache
        best, steps = math.inf, 0
        for _ in range(repeat):
            t0 = time.process_time()
            res = fn()
            best = min(best, time.process_time() - t0)
            steps = int(res[3])
        out[f"{name}_s"] = best
        out[f"{name}_steps_per_s"] = steps / best
    return out


def synthetic_condition(path: Path, runs_n: int, fs: float, fn: float, zeta: float, seed: int) -> None:
    """Stop condition of ``runs_n`` 20 s stops from 70 km/h (preprocessing definitions)."""
    rng = np.random.default_rng(seed)
    wn = 2 * math.pi * fn
    sys_d = cont2discrete(
        (
            np.array([[0, 1], [-(wn**2), -2 * zeta * wn]]),
            np.array([[0], [1]]),
            np.array([[-(wn**2), -2 * zeta * wn]]),
            np.array([[1.0]]),
        ),
        1 / fs,
        method="foh",  # the zero-order hold leaves a spurious f^2 floor below the mode
    )
    num, den = ss2tf(*sys_d[:4])
    centres = np.arange(1.25, 75, 2.5)
    n = int(20.0 * fs)
    t = np.arange(n) / fs
    v = 70.0 - 69.0 * t / 20.0
    seg = int(0.1024 * fs)
    psd, rms, cnt = [], [], []
    edges = np.concatenate([[0.0], 0.5 * (centres[1:] + centres[:-1]), [76.25]])
    for _ in range(runs_n):
        a = lfilter(num[0], den, rng.standard_normal(n) * np.sqrt(2e-3 * fs / 2) * (v / 70.0) ** 0.4)
        f, pw = welch(a, fs=fs, nperseg=seg, noverlap=seg // 2)
        psd.append(pw)
        rms.append(runs.window_rms_bins(t, v, a, 0.1, centres))
        nw = int(0.1 * fs)
        cnt.append(np.histogram(v[: n // nw * nw].reshape(-1, nw).mean(axis=1), edges)[0].astype(float))
    rms_a = np.array(rms)
    ds = xr.Dataset(
        {
            "psd_acc_tangential": (("run", "frequency"), np.array(psd)),
            "rms_acc_tangential": (("run", "speed_bin"), rms_a),
            "rms_window_count": (("run", "speed_bin"), np.array(cnt)),
            "sampling_rate": ("run", np.full(runs_n, fs)),
            "rms_acc_tangential_mean": ("speed_bin", np.nanmean(rms_a, axis=0)),
            "rms_acc_tangential_std": ("speed_bin", np.nanstd(rms_a, axis=0, ddof=1)),
        },
        coords={"run": np.arange(1, runs_n + 1), "frequency": f, "speed_bin": centres},
        attrs={**ATTRS, "nominal_speed": 70.0, "ambient_temperature": 20.0},
    )
    write_netcdf(ds, path)


def campaign(quick: bool) -> dict[str, float]:
    cfg = {k: SIM[k] for k in ("rig", "numerics", "constant", "stop")}
    cal_cfg = dict(CFG["calibrate"])
    if quick:
        cal_cfg["stops"] = 2
    cfg["calibrate"] = cal_cfg
    runs_n = 5 if quick else 20
    out = {"calibrate_s": 0.0, "simulate_s": 0.0}
    with tempfile.TemporaryDirectory() as d:
        for temp, fn in ((20.0, 950.0), (-20.0, 1100.0)):
            pre = Path(d) / f"pre{temp:g}.nc"
            synthetic_condition(pre, runs_n, 20000.0, fn, 0.04, int(temp) + 100)
            params = Path(d) / f"params{temp:g}.json"
            write_json(params, {"model": "stribeck", "params": FRICTION})
            t0 = time.process_time()
            doc = calibrate_condition(
                str(pre),
                {"model": "stribeck", "params": FRICTION},
                {**cal_cfg, "pad_mass": SIM["rig"]["pad_mass"]},
                "bench",
            )
            out["calibrate_s"] += time.process_time() - t0
            vib = Path(d) / f"vib{temp:g}.json"
            write_json(vib, doc)
            t0 = time.process_time()
            ds = simulate_stop(str(params), str(pre), cfg, temp, "bench", str(vib))
            out["simulate_s"] += time.process_time() - t0
            out[f"nrmse_{temp:g}"] = ds.attrs["nrmse_range_percent"]
            out[f"nrmse_zero_{temp:g}"] = ds.attrs["nrmse_range_percent_zero_all"]
            out[f"stop_duration_{temp:g}"] = ds.attrs["stop_duration"]
    out["stops_per_temperature"] = cal_cfg["stops"]
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    k = kernel_speed()
    print(
        f"kernel, 5 s rig stop, h_max 5e-5 s: unforced {k['unforced_s'] * 1e3:.1f} ms "
        f"({k['unforced_steps_per_s'] / 1e6:.2f} M steps/s), forced {k['forced_s'] * 1e3:.1f} ms "
        f"({k['forced_steps_per_s'] / 1e6:.2f} M steps/s)"
    )
    c = campaign(args.quick)
    print(
        f"campaign (2 temperatures, {c['stops_per_temperature']} calibrated stops each): calibration "
        f"{c['calibrate_s']:.2f} s CPU, calibrated stop simulation {c['simulate_s']:.1f} s CPU"
    )
    for t in ("20", "-20"):
        print(
            f"  T={t}: stop {c['stop_duration_' + t]:.1f} s, NRMSE {c['nrmse_' + t]:.2f} % "
            f"(zero {c['nrmse_zero_' + t]:.1f} %)"
        )
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
