"""The virtual rig: a physical simulator of the bench of Wang et al. (2026), sec. 2.1-2.2.

One call of :func:`simulate_run` generates one test run (a stop from ``speed`` to rest,
or a drag run held at ``speed``) as a ``brakefiv-rig/1`` Dataset, plus its ground truth
(friction law, effects, every per-run random draw) as a separate dict that goes only to
the truth file. The model and every parameter are documented in ``docs/virtual-rig.md``;
the hot loop is :func:`brakefiv.rig.kernel.integrate`.

Settings (one campaign, one temperature, one test type; see
``workflow/schemas/campaign.schema.yaml``):

``settings = {"seed", "sample_rate", "record_disc_temperature", "effects", "rig", "sensors",
"scatter", "temperature": {...}, "test": {...}}``
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import scipy.signal
import xarray as xr

from brakefiv.errors import ConfigError
from brakefiv.rig import kernel
from brakefiv.rig.effects import RigSetup, build_effects
from brakefiv.rig.format import FORMAT, LONG_NAMES, OPTIONAL_VARIABLES, VARIABLES
from brakefiv.rig.settings import run_normal_force, run_settings
from brakefiv.seeds import rng as make_rng
from brakefiv.units import angular_speed, speed_from_angular

__all__ = ["TRUTH_FORMAT", "run_settings", "simulate_run"]

TRUTH_FORMAT = "brakefiv-truth/1"


def _get(d: Mapping[str, Any], key: str, where: str) -> Any:
    try:
        return d[key]
    except (KeyError, TypeError):
        raise ConfigError(f"virtual rig setting '{where}.{key}' is missing") from None


def _track(
    rng: np.random.Generator,
    n: int,
    circumference: float,
    rms: float,
    lmin: float,
    lmax: float,
    exponent: float,
) -> np.ndarray:
    """Random periodic track (n points over one circumference [m]) with PSD ~ k^exponent
    between wavelengths ``lmin`` and ``lmax`` [m], scaled to ``rms``. Two independent rows."""
    k = np.fft.rfftfreq(n, d=circumference / n)  # cycles per metre
    band = (k >= 1.0 / lmax) & (k <= 1.0 / lmin)
    amp = np.zeros_like(k)
    amp[band] = k[band] ** (exponent / 2.0)
    out = np.empty((2, n))
    for i in range(2):
        phase = rng.uniform(0.0, 2 * math.pi, size=k.size)
        spec = amp * np.exp(1j * phase)
        x = np.fft.irfft(spec, n=n)
        s = float(np.std(x))
        out[i] = x * (rms / s) if s > 0 else 0.0
    return out


def _ou(rng: np.random.Generator, n: int, dt: float, sigma: float, tau: float) -> np.ndarray:
    """Ornstein-Uhlenbeck path (stationary std ``sigma``, correlation time ``tau`` [s])."""
    if sigma == 0.0 or n == 0:
        return np.zeros(n)
    a = math.exp(-dt / tau)
    w = rng.standard_normal(n) * sigma * math.sqrt(1.0 - a * a)
    w[0] = rng.standard_normal() * sigma
    return scipy.signal.lfilter([1.0], [1.0, -a], w)


def simulate_run(
    settings: Mapping[str, Any], mode: str, speed: float, run: int, campaign: str
) -> tuple[xr.Dataset, dict[str, Any]]:
    """Generate one virtual-rig run.

    ``settings`` from :func:`run_settings`; ``mode`` ``"stop"``/``"drag"``; ``speed`` the
    nominal speed [km/h]; ``run`` >= 1. Returns ``(dataset, truth)``: the dataset holds
    only what a real rig records (``brakefiv-rig/1``); ``truth`` holds the friction law,
    the effects and every per-run random draw. Random numbers come from
    ``brakefiv.seeds.rng(seed, campaign, ambient, mode, speed, run)``, in a fixed order,
    so the same settings give bit-identical output.
    """
    rig = _get(settings, "rig", "campaign")
    sens = _get(settings, "sensors", "campaign")
    scat = _get(settings, "scatter", "campaign")
    temp = _get(settings, "temperature", "campaign")
    test = _get(settings, "test", "campaign")
    ambient = float(temp["ambient"])
    fric = _get(temp, "friction", "temperature")
    fs = float(settings["sample_rate"])
    f_int = float(rig["integration_rate"])
    sub = int(round(f_int / fs))
    if sub < 1 or abs(sub * fs - f_int) > 1e-9 * f_int:
        raise ConfigError(
            f"rig.integration_rate ({f_int} Hz) must be an integer multiple of sample_rate ({fs} Hz)"
        )
    dt = 1.0 / f_int
    rng = make_rng(int(settings["seed"]), campaign, ambient, mode, float(speed), int(run))

    R = float(rig["friction_radius"])
    rw = float(rig["wheel_radius"])
    pads = int(rig["pads"])
    if pads != 2:
        raise ConfigError("rig.pads must be 2 (the virtual rig models two opposed pads)")
    F_nom = run_normal_force(test, int(run))

    # ---- per-run random draws (fixed order: never reorder, it changes every file)
    g = 1.0 + float(scat["friction_run"]) * float(rng.standard_normal())
    f_dev = float(scat["normal_force_run"]) * float(rng.standard_normal())
    rough_factor = math.exp(float(scat["roughness_run"]) * float(rng.standard_normal()))
    pad_t, pad_n, disc = rig["pad_tangential"], rig["pad_normal"], rig["disc_mode"]
    L = int(rig["table_size"])
    circ = 2 * math.pi * R
    surf_cfg, mut_cfg = rig["roughness"], rig["friction_fluctuation"]
    surface = _track(
        rng,
        L,
        circ,
        float(surf_cfg["rms"]) * rough_factor,
        float(surf_cfg["min_wavelength"]),
        float(surf_cfg["max_wavelength"]),
        float(surf_cfg["exponent"]),
    )
    mu_track = _track(
        rng,
        L,
        circ,
        float(mut_cfg["rms"]) * rough_factor,
        float(mut_cfg["min_wavelength"]),
        float(mut_cfg["max_wavelength"]),
        float(mut_cfg["exponent"]),
    )

    if mode == "stop":
        n_max = int(math.ceil(float(test["max_duration"]) * fs))
        omega_end = angular_speed(float(test["end_speed"]), rw)
    else:
        n_max = int(round(float(test["duration"]) * fs))
        omega_end = 0.0
    drift = _ou(rng, n_max, 1.0 / fs, float(scat["friction_drift"]), float(scat["friction_drift_time"]))

    def stiff(m: float, f: float) -> float:
        return m * (2 * math.pi * f) ** 2

    m_t, k_t = float(pad_t["mass"]), stiff(float(pad_t["mass"]), float(pad_t["frequency"]))
    m_n = float(pad_n["mass"])
    k_ntot = stiff(m_n, float(pad_n["frequency"]))
    k_c = float(pad_n["contact_share"]) * k_ntot
    k_n = k_ntot - k_c
    m_d, k_d = float(disc["mass"]), stiff(float(disc["mass"]), float(disc["frequency"]))
    p = {
        "dt": dt,
        "substeps": float(sub),
        "drag": 1.0 if mode == "drag" else 0.0,
        "omega0": angular_speed(float(speed), rw),
        "omega_end": omega_end,
        "R": R,
        "J": float(rig["inertia"]),
        "F_b": F_nom * (1.0 + f_dev),
        "m_t": m_t,
        "c_t": 0.0,
        "k_t": k_t,
        "m_n": m_n,
        "c_n": 0.0,
        "k_n": k_n,
        "k_c": k_c,
        "m_d": m_d,
        "c_d": 2 * float(disc["damping_ratio"]) * math.sqrt(k_d * m_d),
        "k_d": k_d,
        "kappa": float(disc["friction_coupling"]),
        "mu_s": float(fric["mu_s"]),
        "mu_k": float(fric["mu_k"]),
        "alpha": float(fric["alpha"]),
        "beta": float(fric["beta"]),
        "g": g,
        "c_v": 0.0,
        "tau": 0.0,
        "gamma": 0.0,
        "C_th": float(rig["thermal"]["heat_capacity"]),
        "h_th": float(rig["thermal"]["cooling"]),
        "T_amb": ambient,
    }
    angles = np.arange(L) * (2 * math.pi / L)
    setup = RigSetup(p=p, clamp_mod=np.zeros(L), ambient=ambient, rng=rng, angles=angles)
    effects = build_effects(settings.get("effects", []))
    for eff in effects:
        eff.inject(setup)
    # damping from ratios, after effects may have changed stiffnesses
    p["c_t"] = 2 * float(pad_t["damping_ratio"]) * math.sqrt(p["k_t"] * m_t)
    p["c_n"] = 2 * float(pad_n["damping_ratio"]) * math.sqrt((p["k_c"] + p["k_n"]) * m_n)
    if np.any(1.0 + setup.clamp_mod <= 0):
        raise ConfigError("effects make the clamp force non-positive somewhere on the disc")

    pvec = np.array([p[name] for name in kernel.P_NAMES], dtype=np.float64)
    out = np.zeros((kernel.N_OUT, n_max * sub), dtype=np.float32)
    steps = kernel.integrate(pvec, n_max, surface, mu_track, setup.clamp_mod, drift, out)
    n = steps // sub
    if mode == "stop" and n >= n_max:
        raise ConfigError(
            f"stop did not reach stops.end_speed within stops.max_duration = {test['max_duration']} s"
        )
    out = out[:, : n * sub]

    # ---- sensors: anti-alias / bandwidth filters at the internal rate, then sampling
    aa = scipy.signal.butter(
        int(sens["antialias_order"]), float(sens["antialias_cutoff"]) * fs, fs=f_int, output="sos"
    )

    def sample(x: np.ndarray, sos: np.ndarray | None) -> np.ndarray:
        y = np.asarray(x, dtype=np.float64)
        if sos is not None and y.size:
            # filter state at rest at the first value (no start-up transient)
            y, _ = scipy.signal.sosfilt(sos, y, zi=scipy.signal.sosfilt_zi(sos) * y[0])
        return y[::sub]

    def lowpass(bw: float) -> np.ndarray:
        return scipy.signal.butter(2, min(bw, float(sens["antialias_cutoff"]) * fs), fs=f_int, output="sos")

    time = np.arange(n) / fs
    acc_s, mic_s, tq_s, nf_s = sens["accelerometer"], sens["microphone"], sens["torque"], sens["normal_force"]
    clean = {
        "acc_tangential": sample(out[0], aa),
        "acc_normal": sample(out[1], aa),
        "normal_force": sample(out[2], lowpass(float(nf_s["bandwidth"]))),
        "torque": sample(out[3], lowpass(float(tq_s["bandwidth"]))),
        "sound_pressure": float(mic_s["radiation"]) * sample(out[4], aa),
        "speed": speed_from_angular(sample(out[5], None), rw),
        "disc_temperature": sample(out[6], None),
    }
    del out
    noise = {
        "acc_tangential": float(acc_s["noise"]),
        "acc_normal": float(acc_s["noise"]),
        "normal_force": float(nf_s["noise"]),
        "torque": float(tq_s["noise"]),
        "sound_pressure": float(mic_s["noise"]),
        "speed": float(sens["speed"]["noise"]),
        "disc_temperature": float(sens["disc_temperature"]["noise"]),
    }
    signals = {}
    for name in (
        "speed",
        "normal_force",
        "torque",
        "acc_tangential",
        "acc_normal",
        "sound_pressure",
        "disc_temperature",
    ):
        signals[name] = clean[name] + noise[name] * rng.standard_normal(n)
    signals["speed"] = np.maximum(signals["speed"], 0.0)
    for eff in effects:
        eff.post(signals, time, setup)

    record_temp = bool(settings.get("record_disc_temperature", False))
    units = dict(VARIABLES) | (dict(OPTIONAL_VARIABLES) if record_temp else {})
    ds = xr.Dataset(
        {
            name: ("time", signals[name].astype(np.float32), {"units": u, "long_name": LONG_NAMES[name]})
            for name, u in units.items()
        },
        coords={"time": ("time", time, {"units": "s", "long_name": LONG_NAMES["time"]})},
        attrs={
            "format": FORMAT,
            "ambient_temperature": ambient,
            "test_mode": mode,
            "nominal_speed": float(speed),
            "nominal_normal_force": F_nom,
            "run": np.int32(run),
            "friction_radius": R,
            "wheel_radius": rw,
            "pads": np.int32(pads),
            "source": "brakefiv virtual rig",
        },
    )
    truth = {
        "format": TRUTH_FORMAT,
        "campaign": campaign,
        "ambient_temperature": ambient,
        "test_mode": mode,
        "nominal_speed": float(speed),
        "run": int(run),
        "friction": {
            "model": "stribeck",
            "velocity": "sliding speed at the friction radius, m/s",
            "params": {k: float(fric[k]) for k in ("mu_s", "mu_k", "alpha", "beta")},
        },
        "effects": [e.truth() for e in effects],
        "derived": dict(setup.derived),
        "draws": {
            "friction_factor": g,
            "normal_force_deviation": f_dev,
            "clamp_force": p["F_b"],
            "roughness_factor": rough_factor,
        },
        "mechanics": {
            "stiffness_tangential": p["k_t"],
            "stiffness_contact": p["k_c"],
            "stiffness_caliper": p["k_n"],
            "frequency_tangential": math.sqrt(p["k_t"] / m_t) / (2 * math.pi),
            "frequency_normal": math.sqrt((p["k_c"] + p["k_n"]) / m_n) / (2 * math.pi),
            "frequency_disc": math.sqrt(k_d / m_d) / (2 * math.pi),
        },
        "duration": float(n / fs),
        "samples": int(n),
        "disc_temperature_max": float(np.max(clean["disc_temperature"])) if n else ambient,
    }
    return ds, truth
