"""Starting values of the calibration: the dominant and tangential peaks, and a single-SDOF
fit of a mean PSD (its damping ratio is the *apparent* one: the width of a stop's mixed
spectrum, not the structural damping; docs/calibration.md)."""

from __future__ import annotations

import math

import numpy as np

from brakefiv.calibrate.spectra import normal_imprint, sdof_gain
from brakefiv.errors import InputDataError

__all__ = ["fit_mode", "tangential_peak", "dominant_peak"]


def _sdof_psd(
    f: np.ndarray,
    fn: float,
    zeta: float,
    level: float,
    gamma: float,
    ratio: float = 0.0,
    normal: tuple[float, float] | None = None,
) -> np.ndarray:
    """Acceleration PSD [m2 s-4 Hz-1] of the SDOF driven by ``level (f/fn)^-gamma (1 + ratio G_n)``."""
    shape = (np.asarray(f, dtype=float) / fn) ** (-gamma)
    if normal is not None and ratio > 0.0:
        shape = shape * (1.0 + ratio * normal_imprint(f, normal[0], normal[1]))
    return sdof_gain(f, fn, zeta) * level * shape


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
        return _sdof_psd(ff, math.exp(x[0]), math.exp(x[1]), math.exp(x[2]), x[3], ratio, normal)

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
