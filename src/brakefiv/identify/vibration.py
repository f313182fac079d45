"""Calibrated vibration baseline: the pad's modal parameters and the stochastic forcing,
identified from the preprocessed stop records of one campaign and temperature.

Paper A's rig configuration (Wang et al. 2026, sec. 4.1, eqs 6-9) takes its pad modes from
config and has no excitation, so it predicts silence. This module identifies, from the
training runs of the stop condition (held-out split of the diagnosis, ``heldout_every``),
what the model needs to predict the measured vibration as a distribution over runs
(method and reading: docs/brake-model.md, section "Calibrated vibration baseline"):

* **Normal mode** (where the file has ``acc_normal``): ``f_nn``, ``zeta_n`` from an SDOF fit
  of its PSD.
* **Pad tangential mode**: natural frequency ``f_n`` [Hz], effective damping ratio ``zeta``
  and the forcing's spectral shape, from a least-squares fit in log space of

      S_a(f) = |H_a(f)|^2 L [(f / f_n)^(-gamma) + rho G_n(f)]          [m2 s-4 Hz-1]
      |H_a|^2 = r^4 / ((1 - r^2)^2 + (2 zeta r)^2),  r = f / f_n
      G_n = 1 / ((1 - r_n^2)^2 + (2 zeta_n r_n)^2),  r_n = f / f_nn  (normal-mode imprint on mu N)

  to the training runs' mean Welch PSD of ``acc_tangential`` in the band
  ``band.low x min(f_n, f_nn) .. band.high x max(f_n, f_nn)`` (capped at
  ``max_frequency_fraction`` x sampling rate, below a rig's anti-alias filter).
* **Structural damping**: the stop PSD averages the effective damping of the pad mode over
  the stop. Linearising ``F_b mu(v_r)`` about sliding (v_r = omega r - z') gives
  ``c_eff(v) = c1 + F_b mu'(v_r)`` (the identified Stribeck law, paper A eq. 1), so
  ``c1 = 2 zeta m w_n - F_b <mu'>``, with ``<mu'>`` the mean slope weighted by the measured
  vibration energy of each speed bin (rms^2 x windows), the weight of that bin in the PSD.
  ``m`` is the model's pad mass (config ``simulate.rig.pad_mass``: the accelerometer data fix
  ``w_n``, ``zeta`` and the forcing per unit mass, not the mass); ``k1 = m w_n^2``.
* **Forcing level against speed**: an acceleration-equivalent force ``u = F_ex / m`` on the
  pad with the PSD ``S(v) x shape(f)`` in the band, ``v`` the vehicle speed [km/h]. In the
  speed bins where sliding is stable (``zeta_eff(v) >= stable_damping_fraction x zeta_s``) the
  linear response holds, ``rms^2(v) = S(v) I(zeta_eff(v))``, ``I = int |H_a|^2 shape df``; two
  laws are fitted and the one with the smaller BIC kept: a power law ``S0 (v/v_ref)^b``
  (``v_ref`` = the stop's start speed), or roughness + friction fluctuation
  ``S_r (v/v_ref)^b_r + S_f (v/v_ref)^b_f`` (two spatial processes: a power-law wavenumber
  spectrum, and a fluctuation white in space, ``b_f`` = ``fluctuation_speed_exponent`` = -1).
  Where the slope lowers the damping further, the simulation adds the self-excitation itself
  (the model's mu(v_r) feedback).

Uncertainties: bootstrap over the training runs (``bootstrap`` resamples, seeded from config
and the campaign/temperature). Nothing measured is copied into a prediction: the
simulation sees only these numbers.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr
from scipy.optimize import least_squares

from brakefiv.errors import InputDataError
from brakefiv.seeds import rng as make_rng
from brakefiv.units import sliding_speed

FORMAT = "brakefiv-vibration-calibration/1"


# ------------------------------------------------------------------ the parametric model
def sdof_gain(f: np.ndarray, fn: float, zeta: float) -> np.ndarray:
    """|H_a(f)|^2 of the pad acceleration per unit acceleration-equivalent force [1]."""
    r = np.asarray(f, dtype=float) / fn
    return r**4 / ((1.0 - r**2) ** 2 + (2.0 * zeta * r) ** 2)


def forcing_shape(
    f: np.ndarray, fn: float, gamma: float, ratio: float = 0.0, normal: tuple[float, float] | None = None
) -> np.ndarray:
    """Spectral shape of the pad forcing [1]: ``(f/fn)^-gamma + ratio G_n(f)``.

    ``G_n = 1 / ((1 - r^2)^2 + (2 zeta_n r)^2)``, ``r = f / f_nn``, with ``normal = (f_nn,
    zeta_n)`` the pad normal mode: the friction force ``mu N`` fluctuates with the normal
    contact force, which the normal mode shapes (it is 1 far below that mode). ``ratio = 0``
    or ``normal = None``: the power law only.
    """
    f = np.asarray(f, dtype=float)
    out = (f / fn) ** (-gamma)
    if normal is not None and ratio > 0.0:
        r = f / normal[0]
        out = out + ratio / ((1.0 - r**2) ** 2 + (2.0 * normal[1] * r) ** 2)
    return out


def sdof_psd(
    f: np.ndarray,
    fn: float,
    zeta: float,
    level: float,
    gamma: float,
    ratio: float = 0.0,
    normal: tuple[float, float] | None = None,
) -> np.ndarray:
    """Acceleration PSD [m2 s-4 Hz-1] of the SDOF driven by ``level x forcing_shape``."""
    return sdof_gain(f, fn, zeta) * level * forcing_shape(f, fn, gamma, ratio, normal)


def response_integral(
    fn: float,
    zeta: float,
    gamma: float,
    band: tuple[float, float],
    ratio: float = 0.0,
    normal: tuple[float, float] | None = None,
    n: int = 4001,
) -> float:
    """``I = int_band |H_a|^2 forcing_shape df`` [Hz] (trapezoid, grid refined at the modes)."""
    lo, hi = band
    pts = [np.geomspace(lo, hi, n), fn * (1.0 + zeta * np.linspace(-6, 6, 401))]
    if normal is not None:
        pts.append(normal[0] * (1.0 + normal[1] * np.linspace(-6, 6, 401)))
    f = np.unique(np.concatenate(pts))
    f = f[(f >= lo) & (f <= hi)]
    return float(np.trapezoid(sdof_gain(f, fn, zeta) * forcing_shape(f, fn, gamma, ratio, normal), f))


def fit_mode(
    f: np.ndarray,
    psd: np.ndarray,
    f_peak: float,
    band: tuple[float, float],
    normal: tuple[float, float] | None = None,
) -> dict[str, float]:
    """Least-squares fit of :func:`sdof_psd` to ``psd`` in ``band`` (log residuals).

    Start: ``fn = f_peak``, damping from the half-power width, level from the peak. With
    ``normal = (f_nn, zeta_n)`` the forcing also has the normal-mode component (its ratio
    fitted). Returns ``frequency`` [Hz], ``damping_ratio`` [1], ``level`` [m2 s-4 Hz-1],
    ``gamma`` [1], ``ratio`` [1], ``log_rms_residual`` [1] (RMS natural-log residual).
    """
    sel = (f >= band[0]) & (f <= band[1]) & np.isfinite(psd) & (psd > 0)
    if sel.sum() < 6:
        raise InputDataError(
            f"PSD band {band[0]:.4g}-{band[1]:.4g} Hz holds {sel.sum()} usable bins (need 6)"
        )
    ff, pp = f[sel], psd[sel]
    ip = int(np.argmin(np.abs(ff - f_peak)))
    half = pp >= 0.5 * pp[ip]
    lo = ip
    while lo > 0 and half[lo - 1]:
        lo -= 1
    hi = ip
    while hi < ff.size - 1 and half[hi + 1]:
        hi += 1
    df = float(np.median(np.diff(ff)))
    width = max(ff[hi] - ff[lo], df)
    z0 = float(np.clip(width / (2.0 * f_peak), 2e-3, 0.5))
    l0 = float(pp[ip] * 4.0 * z0**2)
    lp = np.log(pp)
    use_n = normal is not None
    x0 = [math.log(f_peak), math.log(z0), math.log(l0), 0.0]
    lb = [math.log(band[0]), math.log(1e-4), -np.inf, -4.0]
    ub = [math.log(band[1]), math.log(0.9), np.inf, 4.0]
    if use_n:
        x0.append(math.log(1e-2))
        lb.append(math.log(1e-8))
        ub.append(math.log(1e4))

    def model(x: np.ndarray) -> np.ndarray:
        ratio = math.exp(x[4]) if use_n else 0.0
        return sdof_psd(ff, math.exp(x[0]), math.exp(x[1]), math.exp(x[2]), x[3], ratio, normal)

    sol = least_squares(
        lambda x: np.log(model(x)) - lp, np.array(x0), bounds=(lb, ub), method="trf", x_scale="jac"
    )
    return {
        "frequency": float(math.exp(sol.x[0])),
        "damping_ratio": float(math.exp(sol.x[1])),
        "level": float(math.exp(sol.x[2])),
        "gamma": float(sol.x[3]),
        "ratio": float(math.exp(sol.x[4])) if use_n else 0.0,
        "log_rms_residual": float(np.sqrt(np.mean(sol.fun**2))),
    }


def tangential_peak(
    f: np.ndarray,
    psd: np.ndarray,
    fmin: float,
    fmax: float,
    normal: tuple[float, float] | None,
    prominence_db: float,
) -> float | None:
    """Start of the tangential mode [Hz] when a normal mode is known: the highest PSD peak in
    ``[fmin, fmax]`` with a prominence of at least ``prominence_db`` [dB] outside
    ``f_nn (1 +- max(5 zeta_n, 0.03))`` (the normal mode's friction-force imprint can dominate
    the tangential spectrum). None when there is no such peak (the tangential spectrum has
    one mode only: the normal channel sees the same one)."""
    from scipy.signal import find_peaks

    if normal is None:
        return None
    band = (f >= fmin) & (f <= fmax) & np.isfinite(psd) & (psd > 0)
    ff, pp = f[band], 10.0 * np.log10(psd[band])
    idx, _ = find_peaks(pp, prominence=prominence_db)
    idx = [i for i in idx if abs(ff[i] - normal[0]) > max(5.0 * normal[1], 0.03) * normal[0]]
    if not idx:
        return None
    return float(ff[max(idx, key=lambda i: pp[i])])


def dominant_peak(f: np.ndarray, psd: np.ndarray, fmin: float, fmax: float) -> float:
    """Frequency [Hz] of the largest PSD value in ``[fmin, fmax]``."""
    band = (f >= fmin) & (f <= fmax) & np.isfinite(psd)
    if not band.any():
        raise InputDataError(f"no PSD bin between {fmin:g} and {fmax:g} Hz")
    return float(f[band][np.argmax(psd[band])])


def fit_band(f_peak: float, cfg: Mapping[str, Any], sampling_rate: float) -> tuple[float, float]:
    """The fitting/forcing band [Hz]: ``band.low..band.high`` x f_peak, below the cap."""
    hi = min(cfg["band"]["high"] * f_peak, cfg["max_frequency_fraction"] * sampling_rate)
    lo = cfg["band"]["low"] * f_peak
    if hi <= lo:
        raise InputDataError(
            f"dominant peak {f_peak:g} Hz too close to the cap {cfg['max_frequency_fraction']} x sampling "
            f"rate {sampling_rate:g} Hz for a band fit"
        )
    return lo, hi


# ------------------------------------------------------------------ friction slope
def stribeck_slope(v: np.ndarray, prm: Mapping[str, float]) -> np.ndarray:
    """d mu / d v_r [s/m] of paper A eq. 1 (v_r [m/s])."""
    from brakefiv.laws import stribeck_slope as _s

    return np.asarray(
        _s(v, mu_k=prm["mu_k"], mu_s=prm["mu_s"], alpha=prm["alpha"], beta=prm["beta"]), dtype=float
    )


def effective_damping(zeta_s: float, mass: float, fn: float, force: float, slope: np.ndarray) -> np.ndarray:
    """zeta_eff = zeta_s + F_b mu'(v_r) / (2 m w_n) [1] (linearised friction feedback)."""
    return zeta_s + force * np.asarray(slope, dtype=float) / (2.0 * mass * 2.0 * math.pi * fn)


# ------------------------------------------------------------------ one calibration
def _train_mask(ds: xr.Dataset, every: int, path: str) -> np.ndarray:
    from brakefiv.diagnose.series import heldout_split

    runs = np.asarray(ds["run"].values, dtype=int)
    if "nominal_normal_force_run" in ds:
        fnom = np.asarray(ds["nominal_normal_force_run"].values, dtype=float)
    else:
        fnom = np.full(runs.size, float(ds.attrs.get("nominal_normal_force", 0.0)))
    held = heldout_split(runs, fnom, int(every))
    if held.all():
        raise InputDataError(f"{path}: no training run left after the held-out split (heldout_every={every})")
    return ~held


def _estimate(
    f: np.ndarray,
    psd_runs: np.ndarray,
    rms_runs: np.ndarray,
    windows: np.ndarray,
    speed: np.ndarray,
    geom: Mapping[str, float],
    friction: Mapping[str, float],
    cfg: Mapping[str, Any],
    normal_runs: np.ndarray | None = None,
) -> dict[str, Any]:
    """One estimate from a set of runs (rows of the arrays)."""
    fs = geom["sampling_rate"]
    normal = None
    nfit = None
    if normal_runs is not None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            pn = np.nanmean(normal_runs, axis=0)
        if np.isfinite(pn).any() and np.nanmax(pn) > 0:
            try:
                fpn = dominant_peak(f, pn, cfg["min_frequency"], cfg["max_frequency"])
                nfit = fit_mode(f, pn, fpn, fit_band(fpn, cfg, fs))
                normal = (nfit["frequency"], nfit["damping_ratio"])
            except InputDataError:  # no usable normal spectrum: the tangential model alone
                nfit = None
    psd = np.nanmean(psd_runs, axis=0)
    f_dom = dominant_peak(f, psd, cfg["min_frequency"], cfg["max_frequency"])
    f_peak = tangential_peak(
        f, psd, cfg["min_frequency"], cfg["max_frequency"], normal, float(cfg["peak_prominence_db"])
    )
    if f_peak is None:
        normal = None
        f_peak = f_dom
    lo_f = min(f_peak, f_dom, normal[0]) if normal else f_dom
    hi_f = max(f_peak, f_dom, normal[0]) if normal else f_dom
    band = (fit_band(lo_f, cfg, fs)[0], fit_band(hi_f, cfg, fs)[1])
    mode = fit_mode(f, psd, f_dom, band)
    if normal is not None:
        # with the normal-mode imprint, started off the normal peak; kept if the BIC (same
        # band, one parameter more) says so (a rig whose normal accelerometer sees the
        # tangential mode keeps the plain fit)
        with_n = fit_mode(f, psd, f_peak, band, normal)
        n_bins = int(np.sum((f >= band[0]) & (f <= band[1]) & np.isfinite(psd) & (psd > 0)))
        if n_bins * math.log(with_n["log_rms_residual"] ** 2) + 5 * math.log(n_bins) < n_bins * math.log(
            mode["log_rms_residual"] ** 2
        ) + 4 * math.log(n_bins):
            mode = with_n
        else:
            normal = None
    fn, zeta, gamma, ratio = mode["frequency"], mode["damping_ratio"], mode["gamma"], mode["ratio"]
    m, fb = float(cfg["pad_mass"]), geom["clamp_force"]
    vr = sliding_speed(speed, geom["friction_radius"], geom["wheel_radius"])
    slope = stribeck_slope(vr, friction)
    e = np.nansum(rms_runs**2 * windows, axis=0)
    ok = np.isfinite(slope) & (e > 0)
    if not ok.any():
        raise InputDataError("no speed bin with measured vibration energy")
    mean_slope = float(np.sum(e[ok] * slope[ok]) / np.sum(e[ok]))
    wn = 2.0 * math.pi * fn
    c1 = max(2.0 * zeta * m * wn - fb * mean_slope, 0.0)
    zeta_s = c1 / (2.0 * m * wn)
    z_eff = effective_damping(zeta_s, m, fn, fb, slope)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # bins no run reaches: NaN
        rms2 = np.nanmean(np.where(windows > 0, rms_runs**2, np.nan), axis=0)
    stable = ok & np.isfinite(rms2) & (rms2 > 0) & (z_eff >= cfg["stable_damping_fraction"] * zeta_s)
    if stable.sum() < 2:
        raise InputDataError(
            f"only {int(stable.sum())} speed bin(s) with stable sliding (zeta_eff >= "
            f"{cfg['stable_damping_fraction']} x zeta_s); cannot fit the forcing level against speed"
        )
    v_ref = geom["nominal_speed"]
    xv = np.log(speed[stable] / v_ref)
    lr = np.log(rms2[stable])
    i_w = np.array([response_integral(fn, float(z), gamma, band, ratio, normal) for z in z_eff[stable]])
    # rms^2 = S0 (v/v_ref)^b I(zeta_eff(v)): linear least squares in (log S0, b)
    a = np.column_stack([np.ones_like(xv), xv])
    (log_s0, b), *_ = np.linalg.lstsq(a, lr - np.log(i_w), rcond=None)
    level: dict[str, Any] = {"forcing_level": float(math.exp(log_s0)), "speed_exponent": float(b)}
    resid = lr - np.log(i_w) - a @ np.array([log_s0, b])
    level["components"] = [[level["forcing_level"], level["speed_exponent"]]]
    level["level_model"] = "power law"
    two = _two_mechanisms(xv, lr - np.log(i_w), log_s0, b, float(cfg["fluctuation_speed_exponent"]))
    if two is not None and _bic(two["resid"], 3) < _bic(resid, 2):
        resid = two["resid"]
        level["components"] = two["components"]
        level["level_model"] = "roughness + friction fluctuation"
    out: dict[str, Any] = {
        "frequency": fn,
        "damping_ratio": zeta,
        "gamma": gamma,
        "normal_ratio": ratio,
        "psd_level": mode["level"],
        "psd_log_rms_residual": mode["log_rms_residual"],
        "peak_frequency": f_peak,
        "band_low": band[0],
        "band_high": band[1],
        "mean_friction_slope": mean_slope,
        "structural_damping": c1,
        "structural_damping_ratio": zeta_s,
        "stiffness": m * wn**2,
        **level,
        "level_log_rms_residual": float(np.sqrt(np.mean(resid**2))),
        "stable_bins": int(stable.sum()),
        "min_effective_damping_ratio": float(np.nanmin(z_eff[ok])),
    }
    if nfit is not None:
        out["normal_frequency"] = nfit["frequency"]
        out["normal_damping_ratio"] = nfit["damping_ratio"]
        out["normal_psd_log_rms_residual"] = nfit["log_rms_residual"]
    return out


def _bic(resid: np.ndarray, k: int) -> float:
    """Bayesian information criterion of a least-squares fit with ``k`` parameters."""
    n = resid.size
    return float(n * math.log(max(float(np.mean(resid**2)), 1e-300)) + k * math.log(n))


def _two_mechanisms(
    x: np.ndarray, y: np.ndarray, log_s0: float, b: float, b_fluct: float
) -> dict[str, Any] | None:
    """Forcing level against speed as two spatial processes (docs/brake-model.md):

    ``S(v) = S_r (v/v_ref)^b_r + S_f (v/v_ref)^b_f`` (``y = log(rms^2 / I)``, ``x = log(v/v_ref)``):
    surface roughness with a power-law wavenumber spectrum (free exponent ``b_r``) and a
    friction fluctuation white in space, whose temporal PSD scales as ``1/v`` (``b_f`` from
    config, -1). Least squares in log space; None when fewer than 4 bins."""
    if x.size < 4:
        return None

    def res(p: np.ndarray) -> np.ndarray:
        return np.log(np.exp(p[0] + p[1] * x) + np.exp(p[2] + b_fluct * x)) - y

    x0 = np.array([log_s0, max(b, 0.5), log_s0 - 2.0])
    sol = least_squares(res, x0, bounds=([-np.inf, b_fluct + 0.5, -np.inf], [np.inf, 6.0, np.inf]))
    return {
        "resid": sol.fun,
        "components": [[float(math.exp(sol.x[0])), float(sol.x[1])], [float(math.exp(sol.x[2])), b_fluct]],
    }


def calibrate_condition(
    path: str | os.PathLike[str],
    friction: Mapping[str, float],
    cfg: Mapping[str, Any],
    campaign: str,
    heldout_every: int,
) -> dict[str, Any]:
    """Calibration document (``brakefiv-vibration-calibration/1``) of one stop condition file.

    ``friction`` the identified Stribeck parameters (``mu_s, mu_k, alpha, beta``); ``cfg`` the
    ``simulate.calibration`` section plus ``pad_mass`` [kg]. Raises InputDataError naming
    the file and the variable for a file that lacks what the calibration needs.
    """
    src = os.fspath(path)
    with xr.open_dataset(src) as ds:
        ds = ds.load()
    for var in ("psd_acc_tangential", "rms_acc_tangential", "rms_window_count"):
        if var not in ds:
            raise InputDataError(f"{src}: missing variable {var!r}")
    for key in (
        "friction_radius",
        "wheel_radius",
        "nominal_normal_force",
        "nominal_speed",
        "ambient_temperature",
    ):
        if key not in ds.attrs:
            raise InputDataError(f"{src}: missing global attribute {key!r}")
    if "sampling_rate" not in ds:
        raise InputDataError(f"{src}: missing variable 'sampling_rate'")
    train = _train_mask(ds, heldout_every, src)
    geom = {
        "friction_radius": float(ds.attrs["friction_radius"]),
        "wheel_radius": float(ds.attrs["wheel_radius"]),
        "clamp_force": float(ds.attrs["nominal_normal_force"]),
        "nominal_speed": float(ds.attrs["nominal_speed"]),
        "sampling_rate": float(np.nanmedian(ds["sampling_rate"].values)),
    }
    f = np.asarray(ds["frequency"].values, dtype=float)
    speed = np.asarray(ds["speed_bin"].values, dtype=float)
    psd = np.asarray(ds["psd_acc_tangential"].transpose("run", "frequency").values, dtype=float)
    rms = np.asarray(ds["rms_acc_tangential"].transpose("run", "speed_bin").values, dtype=float)
    win = np.asarray(ds["rms_window_count"].transpose("run", "speed_bin").values, dtype=float)
    win = np.where(np.isfinite(win), win, 0.0)
    rms_w = np.where(np.isfinite(rms) & (win > 0), rms, 0.0)
    pnorm = None
    if "psd_acc_normal" in ds:
        pnorm = np.asarray(ds["psd_acc_normal"].transpose("run", "frequency").values, dtype=float)

    def est(rows: np.ndarray) -> dict[str, Any]:
        return _estimate(
            f,
            psd[rows],
            rms_w[rows],
            win[rows],
            speed,
            geom,
            friction,
            cfg,
            None if pnorm is None else pnorm[rows],
        )

    try:
        central = est(train)
    except InputDataError as exc:
        raise InputDataError(f"{src}: {exc}") from exc
    gen = make_rng(
        int(cfg["seed"]), "vibration-calibration", campaign, float(ds.attrs["ambient_temperature"])
    )
    idx = np.flatnonzero(train)
    boots: list[dict[str, float]] = []
    for _ in range(int(cfg["bootstrap"])):
        pick = gen.choice(idx, size=idx.size, replace=True)
        try:
            boots.append(est(pick))
        except InputDataError:
            continue
    keys = tuple(k for k, v in central.items() if isinstance(v, float))
    unc = {k: float(np.std([b[k] for b in boots], ddof=1)) if len(boots) >= 2 else float("nan") for k in keys}
    return {
        "format": FORMAT,
        "campaign": campaign,
        "ambient_temperature": float(ds.attrs["ambient_temperature"]),
        "source": os.path.basename(src),
        "training_runs": [int(r) for r in np.asarray(ds["run"].values)[train]],
        "heldout_runs": [int(r) for r in np.asarray(ds["run"].values)[~train]],
        "geometry": geom,
        "pad_mass": float(cfg["pad_mass"]),
        "reference_speed": geom["nominal_speed"],
        "tangential": central,
        "uncertainty": unc,
        "bootstrap_samples": len(boots),
        "friction": {k: float(friction[k]) for k in ("mu_s", "mu_k", "alpha", "beta")},
        "units": {
            "frequency": "Hz",
            "damping_ratio": "1",
            "structural_damping": "N s m-1",
            "stiffness": "N m-1",
            "forcing_level": "m2 s-4 Hz-1 (acceleration-equivalent force PSD at f_n and v_ref)",
            "speed_exponent": "1 (S_ex ~ v^b)",
            "gamma": "1 (S_ex ~ f^-gamma)",
            "reference_speed": "km/h",
        },
    }


def read_calibration(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A calibration document written by :func:`calibrate_condition` (InputDataError if not)."""
    from brakefiv.io import read_json

    try:
        d = read_json(path)
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{path}: cannot read vibration calibration ({exc})") from exc
    if not isinstance(d, dict) or d.get("format") != FORMAT:
        raise InputDataError(f"{path}: key 'format' must be {FORMAT!r}")
    for k in ("frequency", "structural_damping", "stiffness", "forcing_level", "speed_exponent", "gamma"):
        v = d.get("tangential", {}).get(k)
        if not isinstance(v, int | float) or not math.isfinite(v):
            raise InputDataError(f"{path}: tangential.{k} must be a finite number, got {v!r}")
    return d


def forcing_series(
    cal: Mapping[str, Any], speed_kmh: Sequence[float] | np.ndarray, dt: float, rng: np.random.Generator
) -> np.ndarray:
    """Acceleration-equivalent pad forcing [m s-2] sampled every ``dt`` [s] along a speed
    history ``speed_kmh`` (one value per sample): Gaussian, one-sided PSD
    ``S0 (v/v_ref)^b (f/f_n)^-gamma`` in the calibrated band, zero outside it.

    White noise is shaped in the frequency domain, then modulated by the slowly varying
    envelope ``sqrt((v/v_ref)^b)`` (the speed changes little over a period of the mode).
    """
    t = cal["tangential"]
    v = np.clip(np.asarray(speed_kmh, dtype=float), 1e-6, None) / float(cal["reference_speed"])
    n = v.size
    nfft = 1 << int(math.ceil(math.log2(max(n, 2))))
    fr = np.fft.rfftfreq(nfft, dt)
    band = (fr >= t["band_low"]) & (fr <= t["band_high"]) & (fr > 0)
    normal = (t["normal_frequency"], t["normal_damping_ratio"]) if "normal_frequency" in t else None
    shape = np.zeros_like(fr)
    shape[band] = forcing_shape(fr[band], t["frequency"], t["gamma"], t.get("normal_ratio", 0.0), normal)
    comps = t.get("components") or [[t["forcing_level"], t["speed_exponent"]]]
    out = np.zeros(n)
    for level, expo in comps:
        # one-sided PSD of unit-variance white noise at step dt is 2 dt: scale to level * shape
        spec = np.fft.rfft(rng.standard_normal(nfft)) * np.sqrt(shape * float(level) / (2.0 * dt))
        out += np.fft.irfft(spec, nfft)[:n] * v ** (0.5 * float(expo))
    return out
