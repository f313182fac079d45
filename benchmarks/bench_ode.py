"""Benchmark of the simulate stage integrator (issue 4, docs/performance-simulate.md).

2 s of the 8 km/h stick-slip case of the train model (default config parameters,
generated Stribeck parameters with a strongly falling characteristic): our compiled
Dormand-Prince 5(4) kernel against scipy.integrate.solve_ivp (LSODA, Radau) with a
Python right-hand side (the numba kernel's own Python source, ``rhs.py_func``: the same
arithmetic, interpreted). Accuracy = RMS difference of the pad velocity against a
reference run (our kernel at rtol = atol = 1e-11, h_max = 5e-6) on the 10 kHz output
grid; scipy tolerances are swept and the fastest run at least as accurate as ours is
used for the speed ratio (CPU time of the process, robust to a busy machine). Also times
the whole simulate stage of the default config in-process (generated friction parameters,
two temperatures).

Run: .venv/bin/python benchmarks/bench_ode.py [--quick]
"""

from __future__ import annotations

import argparse
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.integrate import solve_ivp

from brakefiv.io import write_json, write_netcdf
from brakefiv.laws import Friction
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs, stage
from brakefiv.simulate.model import train_model

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["simulate"]
# generated, stick-slip at 8 km/h
FRICTION = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0})
COLD = Friction.of("stribeck", {"mu_s": 0.84, "mu_k": 0.42, "alpha": 2.1, "beta": 2.3})
SPEED, T_END, DT = 8.0, 2.0, 1e-4


def ours(rtol: float, h_max: float = 1e-4, repeat: int = 5) -> tuple[float, np.ndarray, int]:
    model = train_model(CFG["train"])
    y0 = model.equilibrium(SPEED, FRICTION)
    y0[1] += 1e-3
    p = model.to_array(FRICTION)
    atol = rtol * runs.ATOL_SCALE
    K.integrate(y0, p, 0.01, DT, rtol, atol, h_max)  # compile / load cache
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        t, y, f, n, _ = K.integrate(y0, p, T_END, DT, rtol, atol, h_max)
        best = min(best, time.process_time() - t0)
    return best, y[:, 1], int(n)


def scipy_run(method: str, rtol: float) -> tuple[float, np.ndarray, int]:
    model = train_model(CFG["train"])
    y0 = model.equilibrium(SPEED, FRICTION)
    y0[1] += 1e-3
    p = model.to_array(FRICTION)
    py_rhs = K.rhs.py_func

    def f(t, y):
        out = np.empty(6)
        py_rhs(t, y, p, out)
        return out

    t_eval = np.arange(int(round(T_END / DT)) + 1) * DT
    t0 = time.process_time()
    sol = solve_ivp(
        f, (0, T_END), y0, method=method, rtol=rtol, atol=rtol * runs.ATOL_SCALE, t_eval=t_eval, max_step=1e-3
    )
    el = time.process_time() - t0
    if not sol.success:
        raise RuntimeError(f"{method} rtol={rtol}: {sol.message}")
    return el, sol.y[1], int(sol.nfev)


def stage_cost() -> dict[str, float]:
    """Wall time of every simulate-stage computation of the default config, in-process."""
    out = {}
    with tempfile.TemporaryDirectory() as d:
        paths = {}
        for t, fr in ((20.0, FRICTION), (-20.0, COLD)):
            paths[t] = f"{d}/T{t:g}.json"
            write_json(paths[t], fr.to_document())
        import xarray as xr

        vb = np.arange(1.25, 75, 2.5)
        pre = xr.Dataset(
            {
                "rms_acc_tangential_mean": ("speed_bin", 5 + 0 * vb),
                "rms_acc_tangential_std": ("speed_bin", 0 * vb),
            },
            coords={"speed_bin": vb},
            attrs={
                "friction_radius": 0.13,
                "wheel_radius": 0.46,
                "pads": 2,
                "nominal_normal_force": 500.0,
                "nominal_speed": 70.0,
            },
        )
        write_netcdf(pre, f"{d}/pre.nc")
        t0 = time.process_time()
        for t in paths:
            for v in (CFG["constant"]["high_speed"], CFG["constant"]["low_speed"]):
                stage.simulate_constant(paths[t], CFG, t, v, "bench")
        out["constant (4 runs)"] = time.process_time() - t0
        t0 = time.process_time()
        for t in paths:
            stage.simulate_stop(paths[t], f"{d}/pre.nc", CFG, t, "bench")
        out["stop (2 runs)"] = time.process_time() - t0
        for name, fn in (
            ("sweep", stage.temperature_sweep),
            ("stability", stage.stability_maps),
            ("bifurcation", stage.bifurcation),
        ):
            t0 = time.process_time()
            fn(paths, CFG, "bench")
            out[name] = time.process_time() - t0
    out["total"] = sum(out.values())
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer scipy tolerances")
    args = ap.parse_args()
    _, ref, _ = ours(1e-11, h_max=5e-6, repeat=1)
    t_ours, v_ours, n_ours = ours(CFG["numerics"]["rtol"], CFG["numerics"]["max_step"])
    err_ours = float(np.sqrt(np.mean((v_ours - ref) ** 2)))
    amp = 0.5 * np.ptp(ref[len(ref) // 2 :])
    print(f"reference: sliding-velocity amplitude {amp:.4f} m/s")
    print(
        f"ours  rtol={CFG['numerics']['rtol']:g} h_max={CFG['numerics']['max_step']:g}: "
        f"{t_ours * 1e3:.2f} ms, "
        f"{n_ours} steps, RMS dv = {err_ours:.3e} m/s"
    )
    tols = (1e-6, 1e-8) if args.quick else (1e-5, 1e-6, 1e-7, 1e-8, 1e-9)
    for method in ("LSODA", "Radau"):
        best = None
        for rtol in tols:
            el, v, nfev = scipy_run(method, rtol)
            err = float(np.sqrt(np.mean((v - ref) ** 2)))
            print(
                f"{method:5s} rtol={rtol:g}: {el:.2f} s, nfev={nfev}, RMS dv = {err:.3e} m/s, "
                f"ratio to ours {el / t_ours:.0f}x"
            )
            if err <= err_ours and best is None:
                best = (rtol, el, err)
        if best:
            print(
                f"{method} matched accuracy (rtol={best[0]:g}): speed ratio {best[1] / t_ours:.0f}x, "
                f"RMS difference to ours {np.sqrt(np.mean((v_ours - ref) ** 2)):.2e} / {best[2]:.2e} m/s"
            )
        else:
            print(
                f"{method}: no tolerance tried reached our accuracy; ratio at the tightest is a lower bound"
            )
    cost = stage_cost()
    for k, v in cost.items():
        print(f"stage {k}: {v:.2f} s")
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
