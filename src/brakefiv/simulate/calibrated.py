"""Stops of the calibrated rig model, and their comparison with the measured stops (Fig. 11).

The calibrated model is paper A's rig configuration (Wang et al. 2026, eqs 6-9) with the
pad tangential mode identified from the data (:mod:`brakefiv.identify.vibration`:
``k1 = m w_n^2``, structural damping ``c1``) and the stochastic pad forcing with the
calibrated spectrum ``S0 (v/v_ref)^b shape(f)``; the self-excitation comes from the model's
own friction feedback ``F_b mu(v_r)`` with the identified Stribeck law (its negative slope
lowers the pad damping at low speed). Each simulated stop has its own forcing realisation
(seeded from config, campaign, temperature and stop number), so measured and simulated
vibration compare as distributions over runs: RMS against speed with its run-to-run spread,
and the mean PSD.

Predictors of the measured RMS-vs-speed curve compared side by side (:func:`scores`): the
calibrated model, the model as published (config modes, no forcing), zero everywhere, and
a constant at the training runs' mean.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np

from brakefiv.parallel import fork_map
from brakefiv.seeds import rng as make_rng
from brakefiv.simulate import runs
from brakefiv.simulate.model import BrakeModel, Friction
from brakefiv.units import speed_from_angular

PREDICTORS = ("calibrated", "published", "zero", "constant")


def calibrated_model(model: BrakeModel, cal: Mapping[str, Any]) -> BrakeModel:
    """``model`` with the calibrated pad tangential stiffness and structural damping."""
    t = cal["tangential"]
    return model.replace(
        pad_stiffness=float(t["stiffness"]),
        pad_damping=float(t["structural_damping"]),
        pad_mass=float(cal["pad_mass"]),
    )


def steps(cal: Mapping[str, Any], sampling_rate: float, cfg: Mapping[str, Any]) -> tuple[float, float]:
    """(forcing step, output step) [s]: the output at the data's sampling rate (same RMS
    windows and Welch grid as the preprocessing), the forcing at
    ``forcing_samples_per_period`` samples per period of the band's top frequency."""
    dt_out = 1.0 / float(sampling_rate)
    dt_f = min(dt_out, 1.0 / (float(cfg["forcing_samples_per_period"]) * cal["tangential"]["band_high"]))
    return dt_f, dt_out


def forced_numerics(
    cal: Mapping[str, Any], sampling_rate: float, cfg: Mapping[str, Any], numerics: runs.Numerics
) -> tuple[float, float, runs.Numerics]:
    """(forcing step, output step [s], integrator settings) of a calibrated run: :func:`steps`,
    and ``numerics`` with the output at the data's rate and the step capped at the forcing's."""
    dt_f, dt_out = steps(cal, sampling_rate, cfg)
    num = runs.Numerics(
        rtol=numerics.rtol, atol=numerics.atol, h_max=min(numerics.h_max, dt_f), dt_out=dt_out
    )
    return dt_f, dt_out, num


def simulate_stops(
    model: BrakeModel,
    friction: Friction,
    cal: Mapping[str, Any],
    v_start: float,
    v_end: float,
    t_max: float,
    numerics: runs.Numerics,
    perturbation: float,
    cfg: Mapping[str, Any],
    campaign: str,
    temp: float,
    sampling_rate: float,
    speed_history: tuple[np.ndarray, np.ndarray],
    workers: int = 1,
) -> list[dict[str, Any]]:
    """``cfg['stops']`` calibrated stops, each with its forcing realisation; returns the
    :func:`brakefiv.simulate.runs.run_stop` results plus ``speed`` [km/h] and ``acc`` (pad
    tangential acceleration [m s-2]). Only the first stop keeps its whole state (``y``,
    ``f``); the others keep ``t``, ``speed``, ``acc`` (bounded memory for long records).

    ``speed_history = (t [s], speed [km/h])``: the mean-motion speed along which the forcing
    envelope is laid (the unforced stop of the same rig, whose rigid-body deceleration the
    small vibration hardly changes); held at its last value beyond its end. ``workers``:
    processes (:func:`brakefiv.parallel.fork_map`; each stop has its own keyed stream, so the
    stops do not depend on it)."""
    from brakefiv.identify.vibration import forcing_series

    cm = calibrated_model(model, cal)
    dt_f, dt_out, num = forced_numerics(cal, sampling_rate, cfg, numerics)
    th, vh = (np.asarray(x, dtype=float) for x in speed_history)
    v_hist = np.interp(np.arange(int(math.ceil(th[-1] / dt_f)) + 2) * dt_f, th, vh)

    def one(k: int) -> dict[str, Any]:
        gen = make_rng(int(cfg["seed"]), "calibrated-stop", campaign, float(temp), k)
        u = forcing_series(cal, v_hist, dt_f, gen)
        res = runs.run_stop(cm, friction, v_start, v_end, t_max, num, perturbation, forcing=(dt_f, u))
        res["speed"] = speed_from_angular(res["y"][:, 5], cm.rolling_radius)
        res["acc"] = res["f"][:, 1].copy()
        if k > 0:
            res = {key: res[key] for key in ("t", "speed", "acc", "steps", "rejected")}
        return res

    return fork_map(one, range(int(cfg["stops"])), workers)


def welch_psd(t: np.ndarray, a: np.ndarray, segment: float, overlap: float, freq: np.ndarray) -> np.ndarray:
    """One-sided Welch PSD [m2 s-4 Hz-1] of ``a`` (Hann, ``segment`` [s], ``overlap`` fraction)
    interpolated onto ``freq`` [Hz] (NaN above the Nyquist frequency)."""
    from scipy.signal import welch

    fs = 1.0 / float(t[1] - t[0])
    nper = min(int(round(segment * fs)), a.size)
    f, p = welch(a - a.mean(), fs=fs, nperseg=nper, noverlap=int(overlap * nper), window="hann")
    return np.interp(freq, f, p, left=np.nan, right=np.nan)


def dominant(freq: np.ndarray, psd: np.ndarray, fmin: float, fmax: float) -> float:
    """Frequency [Hz] of the PSD maximum in ``[fmin, fmax]`` (NaN if none)."""
    band = (freq >= fmin) & (freq <= fmax) & np.isfinite(psd)
    return float(freq[band][np.argmax(psd[band])]) if band.any() else float("nan")


def rmse_percent(sim: np.ndarray, exp: np.ndarray) -> dict[str, float]:
    """Error of a predicted against the measured RMS-vs-speed curve (Fig. 11).

    ``rmse = sqrt(mean_b (sim_b - exp_b)^2)`` over the speed bins b where both are finite;
    as a percentage of the range of the measured curve (``nrmse_range``, our reading of
    paper A's "RMSE ... %", docs/brake-model.md) and of its mean (``nrmse_mean``).
    """
    ok = np.isfinite(sim) & np.isfinite(exp)
    if ok.sum() < 2:
        return {
            "rmse": float("nan"),
            "nrmse_range": float("nan"),
            "nrmse_mean": float("nan"),
            "bins": int(ok.sum()),
        }
    d = sim[ok] - exp[ok]
    rmse = float(np.sqrt(np.mean(d**2)))
    rng = float(exp[ok].max() - exp[ok].min())
    return {
        "rmse": rmse,
        "nrmse_range": 100.0 * rmse / rng if rng > 0 else float("nan"),
        "nrmse_mean": 100.0 * rmse / float(np.mean(exp[ok])),
        "bins": int(ok.sum()),
    }


def run_mean(rms_runs: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Across-run mean per bin of the rows ``rows`` (NaN where no run has a value)."""
    x = rms_runs[rows]
    n = np.sum(np.isfinite(x), axis=0)
    s = np.nansum(x, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, s / np.maximum(n, 1), np.nan)


def scores(curves: Mapping[str, np.ndarray], measured: np.ndarray) -> dict[str, dict[str, float]]:
    """:func:`rmse_percent` of every predictor curve against one measured curve."""
    return {name: rmse_percent(np.asarray(c, dtype=float), measured) for name, c in curves.items()}


def nanmean(x: np.ndarray, axis: int = 0) -> np.ndarray:
    """``np.nanmean`` without the warning for all-NaN slices (bins no run reaches: NaN)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(x, axis=axis)


def nanstd(x: np.ndarray, axis: int = 0) -> np.ndarray:
    """Sample std (ddof = 1) ignoring NaN, NaN (no warning) where fewer than two values."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanstd(x, axis=axis, ddof=1)


def level_difference_db(measured_runs: np.ndarray, sim_runs: np.ndarray) -> dict[str, float]:
    """Measured minus simulated level [dB]: mean over runs of 20 log10 RMS in each bin, then
    the mean (and RMS) over the bins where both have a value."""
    with np.errstate(divide="ignore", invalid="ignore"):
        md = nanmean(np.where(measured_runs > 0, 20 * np.log10(measured_runs), np.nan))
        sd = nanmean(np.where(sim_runs > 0, 20 * np.log10(sim_runs), np.nan))
    d = md - sd
    ok = np.isfinite(d)
    if not ok.any():
        return {"mean_db": float("nan"), "rms_db": float("nan"), "bins": 0}
    return {
        "mean_db": float(np.mean(d[ok])),
        "rms_db": float(np.sqrt(np.mean(d[ok] ** 2))),
        "bins": int(ok.sum()),
    }


def published_frequency(model: BrakeModel) -> float:
    """Undamped pad tangential natural frequency sqrt(k1/m)/(2 pi) [Hz] of a model."""
    return math.sqrt(model.pad_stiffness / model.pad_mass) / (2.0 * math.pi)


def simulate_drags(
    model: BrakeModel,
    friction: Friction,
    cal: Mapping[str, Any],
    speed_kmh: float,
    duration: float,
    settle: float,
    numerics: runs.Numerics,
    perturbation: float,
    cfg: Mapping[str, Any],
    campaign: str,
    temp: float,
    sampling_rate: float,
    workers: int = 1,
) -> list[dict[str, Any]]:
    """``cfg['drags']`` calibrated drags at constant ``speed_kmh``, each with its own forcing
    realisation (seed: config, campaign, temperature, drag speed, drag number): the stop's
    calibrated pad mode and forcing, with the friction feedback at that speed. Each lasts
    ``settle + duration`` [s]; the first ``settle`` seconds (the measured records' excluded
    transient) are dropped. Returns per drag ``t`` [s] and ``acc`` (pad tangential
    acceleration [m s-2]) sampled at ``sampling_rate``; ``workers`` as in :func:`simulate_stops`."""
    from brakefiv.identify.vibration import forcing_series

    cm = calibrated_model(model, cal)
    dt_f, dt_out, num = forced_numerics(cal, sampling_rate, cfg, numerics)
    total = float(settle) + float(duration)
    n_f = int(math.ceil(total / dt_f)) + 2

    def one(k: int) -> dict[str, Any]:
        gen = make_rng(int(cfg["seed"]), "calibrated-drag", campaign, float(temp), float(speed_kmh), k)
        u = forcing_series(cal, np.full(n_f, float(speed_kmh)), dt_f, gen)
        res = runs.run_constant(cm, friction, speed_kmh, total, num, perturbation, forcing=(dt_f, u))
        keep = res["t"] >= float(settle) - 0.5 * dt_out
        return {"t": res["t"][keep] - res["t"][keep][0], "acc": res["f"][keep, 1].copy()}

    return fork_map(one, range(int(cfg["drags"])), workers)


def run_rms(t: np.ndarray, a: np.ndarray, window: float) -> float:
    """RMS [m s-2] of a constant-speed record as the preprocessing computes it: windows of
    ``window`` [s] with their mean removed, ``sqrt(mean of the windows' rms^2)``."""
    dt = float(t[1] - t[0])
    n = max(int(round(window / dt)), 2)
    k = a.size // n
    if k < 1:
        return float("nan")
    x = a[: k * n].reshape(k, n)
    return float(np.sqrt(np.mean((x - x.mean(axis=1, keepdims=True)) ** 2)))
