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
* **Structural damping** (:func:`profile_structural_damping`): a stop sweeps the effective
  damping ``zeta_eff(v) = zeta_s + F_b mu'(v_r) / (2 m w_n)`` through the identified Stribeck
  law (paper A eq. 1; linearising ``F_b mu(v_r)`` about sliding, v_r = omega r - z'). ``zeta_s``
  maximises the joint likelihood of the stop PSD as the energy-weighted mixture of the speed
  bins' spectra and of the RMS against speed (forcing law below), the slope averaged over
  ``speed_subdivisions`` speeds within each bin and the damping floored at the build-up limit
  ``1 / (2 w_n T_bin)``; the mode's frequency and forcing shape are then refitted as that
  mixture (:func:`refit_shape`) and ``zeta_s`` profiled once more. ``c1 = 2 zeta_s m w_n``.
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

from brakefiv.errors import InputDataError
from brakefiv.parallel import fork_map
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
    from scipy.optimize import least_squares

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


def sub_speed_slopes(
    lower: np.ndarray,
    upper: np.ndarray,
    span: tuple[float, float],
    geom: Mapping[str, float],
    friction: Mapping[str, float],
    n: int,
) -> np.ndarray:
    """Friction slope d mu / d v_r [s/m] at ``n`` speeds spread evenly over each RMS speed
    bin ``[lower, upper]`` [km/h] (clipped to the speeds the records cover, ``span``), shape
    (bins, n): the slope of eq. 1 changes sign and size within one low-speed bin, so a bin's
    response is averaged over its speeds (a stop spends equal time at each speed when it
    decelerates uniformly). Bins outside ``span`` get NaN."""
    lo = np.maximum(np.asarray(lower, dtype=float), span[0])
    hi = np.minimum(np.asarray(upper, dtype=float), span[1])
    frac = (np.arange(n) + 0.5) / n
    v = lo[:, None] + frac[None, :] * (hi - lo)[:, None]
    out = stribeck_slope(sliding_speed(v, geom["friction_radius"], geom["wheel_radius"]), friction)
    inside = (hi > lo) | ((hi == lo) & (lo >= span[0]) & (lo <= span[1]))
    return np.where(inside[:, None], out, np.nan)


class ResponseTable:
    """``I(zeta) = int_band |H_a|^2 forcing_shape df`` [Hz] of :func:`response_integral`,
    tabulated on a log grid of damping ratios and interpolated in log-log (the calibration
    evaluates it for thousands of damping values)."""

    def __init__(
        self,
        fn: float,
        gamma: float,
        band: tuple[float, float],
        ratio: float = 0.0,
        normal: tuple[float, float] | None = None,
        zmin: float = 1e-5,
        zmax: float = 1.0,
        points: int = 61,
    ) -> None:
        self.lz = np.linspace(math.log(zmin), math.log(zmax), points)
        self.li = np.log(
            [response_integral(fn, math.exp(z), gamma, band, ratio, normal, n=1001) for z in self.lz]
        )

    def __call__(self, zeta: np.ndarray) -> np.ndarray:
        lz = np.log(np.clip(np.asarray(zeta, dtype=float), math.exp(self.lz[0]), math.exp(self.lz[-1])))
        return np.exp(np.interp(lz, self.lz, self.li))


def bin_response(
    zeta_s: float,
    slopes: np.ndarray,
    coupling: float,
    floor: np.ndarray,
    table: ResponseTable,
) -> tuple[np.ndarray, np.ndarray]:
    """Damping ratios at the sub-speeds of each bin, ``max(zeta_s + coupling mu', floor)``
    (``coupling = F_b / (2 m w_n)``; ``floor`` per bin, see :func:`build_up_floor`), and the
    bin's mean response integral ``<I(zeta)>`` [Hz] (NaN for bins without speeds)."""
    z = np.maximum(zeta_s + coupling * slopes, floor[:, None])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return z, np.nanmean(
            table(np.where(np.isfinite(z), z, 1.0)) * np.where(np.isfinite(z), 1.0, np.nan), axis=1
        )


def build_up_floor(fn: float, bin_time: np.ndarray) -> np.ndarray:
    """Lowest effective damping ratio a speed bin's response can show [1]:
    ``1 / (2 w_n T_bin)``, ``T_bin`` [s] the time a stop spends in the bin. The stationary
    variance of a mode grows as ``1 / zeta`` only if the stop stays ``1 / (2 zeta w_n)``
    long; where it passes faster the variance stays at the level that time lets it build
    (and a linearly unstable bin is crossed before a limit cycle can grow). 0 where the
    time is unknown."""
    t = np.asarray(bin_time, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(t > 0, 1.0 / (2.0 * 2.0 * math.pi * fn * np.where(t > 0, t, 1.0)), 0.0)


def mixture_psd(
    f: np.ndarray, fn: float, zeta: np.ndarray, i_bins: np.ndarray, energy: np.ndarray
) -> np.ndarray:
    """Stop PSD without the forcing shape [arbitrary level]: ``sum_b E_b <|H_a(f; zeta)|^2>_b
    / <I>_b`` over bins b (``zeta`` (bins, speeds) with NaN for speeds the records miss)."""
    r = np.asarray(f, dtype=float) / fn
    zz = np.where(np.isfinite(zeta), zeta, 1.0)
    w = np.where(np.isfinite(zeta), 1.0, 0.0)
    gain = r[None, None, :] ** 4 / (
        (1.0 - r[None, None, :] ** 2) ** 2 + (2.0 * zz[:, :, None] * r[None, None, :]) ** 2
    )
    mean_gain = np.sum(gain * w[:, :, None], axis=1) / np.maximum(w.sum(axis=1), 1.0)[:, None]
    return np.sum(np.asarray(energy)[:, None] * mean_gain / np.asarray(i_bins)[:, None], axis=0)


def refit_shape(
    f: np.ndarray,
    psd: np.ndarray,
    band: tuple[float, float],
    mode: Mapping[str, float],
    normal: tuple[float, float] | None,
    zeta_s: float,
    slopes: np.ndarray,
    coupling: float,
    floor: np.ndarray,
    energy: np.ndarray,
) -> dict[str, float]:
    """``mode`` with its frequency, forcing exponent ``gamma`` and normal-mode ratio refitted
    to the stop PSD as the mixture of the bins' spectra at structural damping ``zeta_s``
    (log residuals, level free): the single-SDOF fit of :func:`fit_mode` lends the mode the
    narrow width of the low-speed bins, and its forcing shape compensates for it."""
    from scipy.optimize import least_squares

    sel = (f >= band[0]) & (f <= band[1]) & np.isfinite(psd) & (psd > 0)
    ff, lp = f[sel], np.log(psd[sel])
    table = ResponseTable(float(mode["frequency"]), float(mode["gamma"]), band, float(mode["ratio"]), normal)
    use = (energy > 0) & np.isfinite(slopes).any(axis=1)
    use_n = normal is not None and float(mode["ratio"]) > 0.0

    def res(x: np.ndarray) -> np.ndarray:
        fn = math.exp(x[0])
        z, ib = bin_response(zeta_s, slopes[use], coupling * float(mode["frequency"]) / fn, floor[use], table)
        model = mixture_psd(ff, fn, z, ib, energy[use]) * forcing_shape(
            ff, fn, x[1], math.exp(x[2]) if use_n else 0.0, normal
        )
        r = np.log(model) - lp
        return r - r.mean()

    x0 = [math.log(float(mode["frequency"])), float(mode["gamma"]), math.log(max(float(mode["ratio"]), 1e-8))]
    lb = [math.log(band[0]), -4.0, math.log(1e-8)]
    ub = [math.log(band[1]), 4.0, math.log(1e4)]
    x0 = list(np.clip(x0, lb, ub))
    sol = least_squares(res, np.array(x0), bounds=(lb, ub), method="trf", x_scale="jac")
    out = dict(mode)
    out.update(
        frequency=float(math.exp(sol.x[0])),
        gamma=float(sol.x[1]),
        ratio=float(math.exp(sol.x[2])) if use_n else 0.0,
        mixture_log_rms_residual=float(np.sqrt(np.mean(sol.fun**2))),
    )
    return out


def profile_structural_damping(
    f: np.ndarray,
    psd: np.ndarray,
    band: tuple[float, float],
    mode: Mapping[str, float],
    normal: tuple[float, float] | None,
    slopes: np.ndarray,
    coupling: float,
    floor: np.ndarray,
    energy: np.ndarray,
    rms2: np.ndarray,
    x: np.ndarray,
    b_fluct: float,
    grid: np.ndarray,
) -> dict[str, Any]:
    """Structural damping ratio ``zeta_s`` [1] of the pad tangential mode from one stop.

    A stop sweeps the effective damping ``zeta_eff(v) = zeta_s + F_b mu'(v_r) / (2 m w_n)``
    through the identified friction slope, so the stop's data constrain ``zeta_s`` twice:

    * the mean PSD is the energy-weighted mixture of the bins' spectra,
      ``S(f) ~ sum_b E_b <|H_a(f; zeta)|^2>_b shape(f) / <I(zeta)>_b`` (``E_b`` the measured
      energy of bin b, ``<>_b`` the mean over its speeds);
    * the RMS against speed is ``rms^2(v) = S_ex(v) <I(zeta)>_b`` with the forcing law
      ``S_ex = S_r (v/v_ref)^b_r + S_f (v/v_ref)^b_f`` (roughness, friction fluctuation).

    ``zeta_s`` maximises the joint Gaussian likelihood of the two sets of log residuals
    (levels free): ``n_1 log s_1^2 + n_2 log s_2^2`` is minimised over the log ``grid``,
    then refined between the neighbours of the best grid point. Returns ``zeta_s``, the
    two residual RMS values and the profile (``grid``, objective).
    """
    from scipy.optimize import minimize_scalar

    sel = (f >= band[0]) & (f <= band[1]) & np.isfinite(psd) & (psd > 0)
    ff, lp = f[sel], np.log(psd[sel])
    fn = float(mode["frequency"])
    shape = forcing_shape(ff, fn, float(mode["gamma"]), float(mode["ratio"]), normal)
    table = ResponseTable(fn, float(mode["gamma"]), band, float(mode["ratio"]), normal)
    use = np.isfinite(rms2) & (rms2 > 0) & (energy > 0) & np.isfinite(slopes).any(axis=1)
    if use.sum() < 3:
        raise InputDataError(f"only {int(use.sum())} speed bin(s) with vibration energy (need 3)")

    def terms(log_z: float) -> tuple[float, float, int, int]:
        z, ib = bin_response(math.exp(log_z), slopes[use], coupling, floor[use], table)
        model = mixture_psd(ff, fn, z, ib, energy[use]) * shape
        r1 = np.log(model) - lp
        r1 = r1 - r1.mean()
        y = np.log(rms2[use]) - np.log(ib)
        xx = x[use]
        two = _two_mechanisms(xx, y, float(np.mean(y)), 1.0, b_fluct)
        if two is None:
            a = np.column_stack([np.ones_like(xx), xx])
            coef, *_ = np.linalg.lstsq(a, y, rcond=None)
            r2 = y - a @ coef
        else:
            r2 = two["resid"]
        return float(np.mean(r1**2)), float(np.mean(r2**2)), r1.size, r2.size

    def objective(log_z: float) -> float:
        s1, s2, n1, n2 = terms(log_z)
        return n1 * math.log(max(s1, 1e-300)) + n2 * math.log(max(s2, 1e-300))

    lg = np.log(np.asarray(grid, dtype=float))
    prof = np.array([objective(v) for v in lg])
    i = int(np.argmin(prof))
    lo, hi = lg[max(i - 1, 0)], lg[min(i + 1, lg.size - 1)]
    best = lg[i]
    if hi > lo:
        sol = minimize_scalar(objective, bounds=(lo, hi), method="bounded", options={"xatol": 1e-3})
        if sol.fun <= prof[i]:
            best = float(sol.x)
    s1, s2, _, _ = terms(best)
    return {
        "zeta_s": float(math.exp(best)),
        "psd_mixture_log_rms_residual": math.sqrt(s1),
        "rms_shape_log_rms_residual": math.sqrt(s2),
        "profile_grid": [float(v) for v in np.asarray(grid, dtype=float)],
        "profile_objective": [float(v) for v in prof],
        "table": table,
    }


# ------------------------------------------------------------------ one calibration
def _train_mask(ds: xr.Dataset, every: int, path: str) -> np.ndarray:
    from brakefiv.split import heldout_split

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
    bins: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """One estimate from a set of runs (rows of the arrays). ``bins``: the speed bins'
    ``lower``/``upper`` edges [km/h], the covered speed ``span`` [km/h] and the RMS
    ``window`` [s] (defaults: point bins at ``speed``)."""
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
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # bins no run reaches: NaN
        rms2 = np.nanmean(np.where(windows > 0, rms_runs**2, np.nan), axis=0)
    if bins is None:
        bins = {
            "lower": speed,
            "upper": speed,
            "span": (float(np.min(speed)), float(np.max(speed))),
            "window": 0.0,
        }
    slopes = sub_speed_slopes(
        np.asarray(bins["lower"]),
        np.asarray(bins["upper"]),
        bins["span"],
        geom,
        friction,
        int(cfg["speed_subdivisions"]),
    )
    # time per run in each bin [s]: its RMS windows per run x the window length
    n_runs = max(int(np.sum(np.any(windows > 0, axis=1))), 1)
    bin_time = np.sum(windows, axis=0) / n_runs * float(bins["window"])
    v_ref = geom["nominal_speed"]
    dgrid = cfg["damping_search"]
    grid = np.geomspace(float(dgrid["min"]), float(dgrid["max"]), int(dgrid["points"]))

    def profile(mode: Mapping[str, float]) -> tuple[dict[str, Any], float, np.ndarray]:
        """The damping profile with ``mode``'s frequency: (profile, coupling, floor)."""
        fn_m = float(mode["frequency"])
        coupling = fb / (2.0 * m * (2.0 * math.pi * fn_m))  # the same rounding as with w_n
        floor = build_up_floor(fn_m, bin_time)
        prof = profile_structural_damping(
            f,
            psd,
            band,
            mode,
            normal,
            slopes,
            coupling,
            floor,
            e,
            rms2,
            np.log(speed / v_ref),
            float(cfg["fluctuation_speed_exponent"]),
            grid,
        )
        return prof, coupling, floor

    prof, coupling, floor = profile(mode)
    # the mode's frequency and forcing shape refitted as the mixture at that damping, then the
    # damping profiled once more with them (one step of coordinate descent)
    mode = refit_shape(f, psd, band, mode, normal, prof["zeta_s"], slopes, coupling, floor, e)
    fn, gamma, ratio = mode["frequency"], mode["gamma"], mode["ratio"]
    wn = 2.0 * math.pi * fn
    prof, coupling, floor = profile(mode)
    zeta_s = prof["zeta_s"]
    c1 = 2.0 * zeta_s * m * wn
    z_sub, i_bins = bin_response(zeta_s, slopes, coupling, floor, prof["table"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # bins outside the records: NaN
        z_eff = np.nanmin(np.where(np.isfinite(slopes), zeta_s + coupling * slopes, np.nan), axis=1)
    stable = ok & np.isfinite(rms2) & (rms2 > 0) & (z_eff >= cfg["stable_damping_fraction"] * zeta_s)
    if stable.sum() < 2:
        raise InputDataError(
            f"only {int(stable.sum())} speed bin(s) with stable sliding (zeta_eff >= "
            f"{cfg['stable_damping_fraction']} x zeta_s); cannot fit the forcing level against speed"
        )
    xv = np.log(speed[stable] / v_ref)
    lr = np.log(rms2[stable])
    i_w = i_bins[stable]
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
        "apparent_damping_ratio": zeta,
        "damping_psd_mixture_log_rms_residual": prof["psd_mixture_log_rms_residual"],
        "damping_rms_shape_log_rms_residual": prof["rms_shape_log_rms_residual"],
        "stiffness": m * wn**2,
        **level,
        "level_log_rms_residual": float(np.sqrt(np.mean(resid**2))),
        "stable_bins": int(stable.sum()),
        "min_effective_damping_ratio": float(np.nanmin(z_eff[ok])),
        "damping_profile": {"grid": prof["profile_grid"], "objective": prof["profile_objective"]},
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
    from scipy.optimize import least_squares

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


def _bin_edges(ds: xr.Dataset, speed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Edges [km/h] of the RMS speed bins: the file's ``speed_bin_lower``/``upper``, else the
    midpoints between the centres (the end bins as wide as their neighbours)."""
    if "speed_bin_lower" in ds.variables and "speed_bin_upper" in ds.variables:
        return (
            np.asarray(ds["speed_bin_lower"].values, dtype=float),
            np.asarray(ds["speed_bin_upper"].values, dtype=float),
        )
    c = np.asarray(speed, dtype=float)
    if c.size < 2:
        return c.copy(), c.copy()
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid]), np.concatenate([mid, [c[-1] + (c[-1] - mid[-1])]])


def _speed_span(ds: xr.Dataset, speed: np.ndarray) -> tuple[float, float]:
    """Speeds [km/h] the stop records cover: the range of the window means ``speed_t``
    (the bin centres' range if the file lacks them)."""
    if "speed_t" in ds:
        v = np.asarray(ds["speed_t"].values, dtype=float)
        v = v[np.isfinite(v)]
        if v.size:
            return float(v.min()), float(v.max())
    return float(np.min(speed)), float(np.max(speed))


def _rms_window(ds: xr.Dataset, cfg: Mapping[str, Any]) -> float:
    """RMS window [s] of the preprocessing that wrote ``ds`` (``cfg['rms_window']`` if the
    file does not record its settings)."""
    import json

    try:
        settings = json.loads(ds.attrs.get("preprocess_settings", "{}") or "{}")
    except ValueError:
        settings = {}
    return float(settings.get("rms", {}).get("window", cfg["rms_window"]))


def calibrate_condition(
    path: str | os.PathLike[str],
    friction: Mapping[str, float],
    cfg: Mapping[str, Any],
    campaign: str,
    heldout_every: int,
    workers: int = 1,
) -> dict[str, Any]:
    """Calibration document (``brakefiv-vibration-calibration/1``) of one stop condition file.

    ``friction`` the identified Stribeck parameters (``mu_s, mu_k, alpha, beta``); ``cfg`` the
    ``simulate.calibration`` section plus ``pad_mass`` [kg]; ``workers`` the processes of the
    bootstrap (``threads`` of the rule; the document does not depend on it, tested). Raises
    InputDataError naming the file and the variable for a file that lacks what the
    calibration needs.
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
    lower, upper = _bin_edges(ds, speed)
    bins = {
        "lower": lower,
        "upper": upper,
        "span": _speed_span(ds, speed),
        "window": _rms_window(ds, cfg),
    }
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
            bins,
        )

    try:
        central = est(train)
    except InputDataError as exc:
        raise InputDataError(f"{src}: {exc}") from exc
    gen = make_rng(
        int(cfg["seed"]), "vibration-calibration", campaign, float(ds.attrs["ambient_temperature"])
    )
    idx = np.flatnonzero(train)
    # every resample is drawn here, in order, from the one keyed stream; the estimates do
    # not draw, so they may run in any process: the result does not depend on ``workers``
    picks = [gen.choice(idx, size=idx.size, replace=True) for _ in range(int(cfg["bootstrap"]))]

    def boot(pick: np.ndarray) -> dict[str, Any] | None:
        try:
            return est(pick)
        except InputDataError:
            return None

    boots = [b for b in fork_map(boot, picks, workers) if b is not None]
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
