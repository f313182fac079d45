"""Contract-conforming synthetic *preprocessed* condition Datasets (a test fixture, not package code).

A deliberately small stand-in for virtual rig + preprocessing: a flywheel stop (or a drag run
at constant speed) with Stribeck friction (Wang et al. 2026 eq. 1), optional friction-law
effects, run-to-run scatter and window noise, sampled directly as the window means of the
``PRE_COND`` contract (``mu_t``, ``speed_t``, ``sliding_speed_t``, ``normal_force_t``,
``friction_power_t``, optionally ``disc_temperature_t``). The pipeline's own virtual rig lives in
:mod:`brakefiv.rig`; this module only lets the diagnosis be tested in isolation.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from brakefiv.laws import stribeck
from brakefiv.seeds import rng

BASE = {"mu_k": 0.40, "mu_s": 0.75, "alpha": 0.9, "beta": 25.0}


def make_condition(
    mode: str,
    speed: float,
    ambient: float,
    runs: int = 6,
    effects: Mapping[str, Mapping[str, float]] | None = None,
    seed: int = 1,
    base: Mapping[str, float] = BASE,
    duration: float = 2.0,
    dt: float = 0.05,
    inertia: float = 18.0,
    normal_force: float | Sequence[float] = 500.0,
    friction_radius: float = 0.13,
    wheel_radius: float = 0.46,
    pads: int = 2,
    heat_capacity: float = 2000.0,
    cooling: float = 2.0,
    run_scatter: float = 0.01,
    noise: float = 0.01,
    record_disc_temperature: bool = False,
) -> xr.Dataset:
    """One synthetic preprocessed condition (``mode`` stop|drag at ``speed`` km/h).

    ``normal_force`` [N] is one clamp force or a list that the runs cycle through (run r uses
    entry (r - 1) mod n: stops at several deceleration rates).
    ``effects`` maps cause names to parameters: ``viscous_friction: {c_v}``,
    ``thermal_fade: {gamma}`` (disc of ``heat_capacity`` [J K-1], convection ``cooling``
    [W K-1]), ``friction_memory: {tau}``.
    """
    effects = dict(effects or {})
    n_t = int(round((40.0 if mode == "stop" else duration) / dt))
    t = np.arange(n_t) * dt + dt / 2
    out = {k: np.full((runs, n_t), np.nan) for k in ("mu", "speed", "v", "fn", "p", "td")}
    forces = np.atleast_1d(np.asarray(normal_force, dtype=float))
    run_force = forces[np.arange(runs) % forces.size]
    for r in range(runs):
        g = rng(seed, "synthetic", mode, speed, ambient, r + 1)
        f_run = float(run_force[r])
        scale = 1.0 + run_scatter * g.standard_normal()
        omega = speed / 3.6 / wheel_radius
        mu_state = None
        temp = 0.0
        theta = 0.0
        for k in range(n_t):
            v = omega * friction_radius
            s = stribeck(v, **base) * scale
            if "viscous_friction" in effects:
                s += effects["viscous_friction"]["c_v"] * v
            if "friction_memory" in effects:
                a = 1.0 - np.exp(-dt / effects["friction_memory"]["tau"])
                mu_state = s if mu_state is None else mu_state + a * (s - mu_state)
                s = mu_state
            if "thermal_fade" in effects:
                s *= 1.0 - effects["thermal_fade"]["gamma"] * temp
            mu = s
            fn_k = f_run
            if "disc_runout" in effects:
                e = effects["disc_runout"]
                # window mean over dt of the ripple (the contract's variables are window means)
                att = np.sinc(e["order"] * omega * dt / (2 * np.pi))
                fn_k = f_run * (1.0 + e["amplitude"] * att * np.cos(e["order"] * (theta + omega * dt / 2)))
            # the clamp-force ripple passes to the friction torque (mu N)
            torque = mu * fn_k * pads * friction_radius
            power = torque * omega
            out["mu"][r, k] = mu + noise * g.standard_normal()
            out["speed"][r, k] = omega * wheel_radius * 3.6
            out["v"][r, k] = v
            out["fn"][r, k] = fn_k + 0.5 * g.standard_normal()
            out["p"][r, k] = power
            out["td"][r, k] = ambient + temp
            temp += dt * (power - cooling * temp) / heat_capacity
            theta += omega * dt
            if mode == "stop":
                omega -= dt * torque / inertia
                if omega <= 0.02:
                    break
    coords = {"run": np.arange(1, runs + 1), "t": t}
    dims = ("run", "t")
    data = {
        "mu_t": (dims, out["mu"], {"units": "1", "long_name": "friction coefficient"}),
        "speed_t": (dims, out["speed"], {"units": "km/h", "long_name": "speed"}),
        "sliding_speed_t": (dims, out["v"], {"units": "m s-1", "long_name": "sliding speed"}),
        "normal_force_t": (dims, out["fn"], {"units": "N", "long_name": "normal force"}),
        "friction_power_t": (dims, out["p"], {"units": "W", "long_name": "friction power"}),
    }
    if record_disc_temperature:
        data["disc_temperature_t"] = (dims, out["td"], {"units": "degC", "long_name": "disc temperature"})
    # binned mu-v curve (geometric sliding-speed bins) and a vibration RMS curve against speed
    edges = np.geomspace(0.01, 6.5, 26)
    centres = np.sqrt(edges[1:] * edges[:-1])
    mu_v = np.full((runs, centres.size), np.nan)
    sb_edges = np.arange(0.0, 77.5, 2.5)
    sb = 0.5 * (sb_edges[1:] + sb_edges[:-1])
    rms = np.full((runs, sb.size), np.nan)
    for r in range(runs):
        idx = np.digitize(out["v"][r], edges) - 1
        for b in range(centres.size):
            m = idx == b
            if m.sum() >= 2:
                mu_v[r, b] = np.mean(out["mu"][r, m])
        g = rng(seed, "synthetic-rms", mode, speed, ambient, r + 1)
        si = np.digitize(out["speed"][r], sb_edges) - 1
        for b in range(sb.size):
            if np.any(si == b):
                rms[r, b] = 2.0 * (1.0 + 3.0 * np.exp(-sb[b] / 10.0)) * np.exp(0.1 * g.standard_normal())
    data["mu_v"] = (
        ("run", "sliding_speed"),
        mu_v,
        {"units": "1", "long_name": "binned friction coefficient"},
    )
    for name in ("acc_tangential", "acc_normal", "sound_pressure"):
        data[f"rms_{name}"] = (("run", "speed_bin"), rms, {"units": "m s-2", "long_name": f"RMS of {name}"})
    coords["sliding_speed"] = centres
    # Welch PSDs: one structural pad mode (frequency scaled by sqrt of a stiffness ratio) on a
    # noise floor, plus optional fixed hum lines in the accelerometer channels
    freq = np.arange(0.0, 2500.0, 1.0 / 0.1024)
    f_mode = 900.0
    if "pad_stiffness_temperature" in effects:
        e = effects["pad_stiffness_temperature"]
        f_mode *= np.sqrt(max(1.0 + e["coefficient"] * (20.0 - ambient), 0.2))
    psd = {}
    for name in ("psd_acc_tangential", "psd_acc_normal", "psd_sound_pressure"):
        arr = np.empty((runs, freq.size))
        for r in range(runs):
            g = rng(seed, "synthetic-psd", name, mode, speed, ambient, r + 1)
            fm = f_mode * (1.0 + 0.003 * g.standard_normal())
            shape = 1e-4 + 1e-2 / (1.0 + ((freq - fm) / 30.0) ** 2)
            arr[r] = shape * g.gamma(20.0, 1.0 / 20.0, size=freq.size)
            if "sensor_hum" in effects and name != "psd_sound_pressure":
                e = effects["sensor_hum"]
                for h in range(int(e.get("harmonics", 3))):
                    fh = (h + 1) * e["frequency"]
                    w = np.exp(-0.5 * ((freq - fh) / 4.0) ** 2)
                    arr[r] += (e["amplitude"] * 0.5**h) ** 2 / 2 * w / (4.0 * np.sqrt(2 * np.pi))
        psd[name] = arr
    coords["frequency"] = freq
    for name, arr in psd.items():
        data[name] = (("run", "frequency"), arr, {"units": "m2 s-4 Hz-1", "long_name": f"Welch PSD {name}"})
    coords["speed_bin"] = sb
    data["nominal_normal_force_run"] = (
        ("run",),
        run_force,
        {"units": "N", "long_name": "nominal clamp force per pad of the run"},
    )
    ds = xr.Dataset(data, coords=coords)
    ds["t"].attrs = {"units": "s", "long_name": "time"}
    ds.attrs = {
        "ambient_temperature": float(ambient),
        "test_mode": mode,
        "nominal_speed": float(speed),
        "nominal_normal_force": float(np.median(run_force)),
        "friction_radius": friction_radius,
        "wheel_radius": wheel_radius,
        "pads": pads,
        "campaign": "synthetic",
    }
    return ds
