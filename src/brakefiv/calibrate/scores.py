"""Scores of predicted against measured vibration, and the null predictors they must beat.

Fig. 11's error measure (:func:`rmse_percent`, our reading of paper A's "RMSE ... %",
docs/brake-model.md) and the nulls of :func:`null_curves`, all fitted on the training runs
and scored on the held-out runs: zero, the training runs' constant mean level, the training
runs' mean curve copied, and ``a + b exp(-v / c)`` in speed (three parameters, no physics).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

__all__ = [
    "nanmean",
    "nanstd",
    "run_mean",
    "rmse_percent",
    "scores",
    "exponential_fit",
    "null_curves",
    "level_difference_db",
    "welch_psd",
    "dominant",
    "band_power",
    "run_rms",
]


def nanmean(x: np.ndarray, axis: int = 0) -> np.ndarray:
    """``np.nanmean`` without the warning for all-NaN slices (bins no run reaches: NaN).

    Parameters
    ----------
    x : numpy.ndarray
        Values with NaN.
    axis : int
        Axis of the mean.

    Returns
    -------
    numpy.ndarray
        The mean, NaN where a slice has no value.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(x, axis=axis)


def nanstd(x: np.ndarray, axis: int = 0) -> np.ndarray:
    """Sample std (ddof = 1) ignoring NaN, NaN (no warning) where fewer than two values.

    Parameters
    ----------
    x : numpy.ndarray
        Values with NaN.
    axis : int
        Axis of the std.

    Returns
    -------
    numpy.ndarray
        The sample std, NaN where a slice has fewer than two values.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanstd(x, axis=axis, ddof=1)


def run_mean(rms_runs: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Across-run mean per bin of the rows ``rows`` (NaN where no run has a value).

    Parameters
    ----------
    rms_runs : numpy.ndarray
        RMS (run x speed bin), NaN where a run has no value.
    rows : numpy.ndarray
        Runs to average (indices or a boolean mask).

    Returns
    -------
    numpy.ndarray
        Mean per speed bin.
    """
    x = np.asarray(rms_runs, dtype=float)[rows]
    n = np.sum(np.isfinite(x), axis=0)
    s = np.nansum(x, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, s / np.maximum(n, 1), np.nan)


def rmse_percent(sim: np.ndarray, exp: np.ndarray) -> dict[str, float]:
    """Error of a predicted against the measured RMS-vs-speed curve (Fig. 11).

    ``rmse = sqrt(mean_b (sim_b - exp_b)^2)`` over the speed bins b where both are finite;
    as a percentage of the range of the measured curve (``nrmse_range``) and of its mean
    (``nrmse_mean``).

    Parameters
    ----------
    sim : numpy.ndarray
        Predicted RMS per speed bin [m s-2].
    exp : numpy.ndarray
        Measured RMS per speed bin [m s-2].

    Returns
    -------
    dict
        ``rmse`` [m s-2], ``nrmse_range`` and ``nrmse_mean`` [%], ``bins`` compared.
    """
    sim, exp = np.asarray(sim, dtype=float), np.asarray(exp, dtype=float)
    ok = np.isfinite(sim) & np.isfinite(exp)
    if ok.sum() < 2:
        return {"rmse": math.nan, "nrmse_range": math.nan, "nrmse_mean": math.nan, "bins": int(ok.sum())}
    d = sim[ok] - exp[ok]
    rmse = float(np.sqrt(np.mean(d**2)))
    rng = float(exp[ok].max() - exp[ok].min())
    return {
        "rmse": rmse,
        "nrmse_range": 100.0 * rmse / rng if rng > 0 else math.nan,
        "nrmse_mean": 100.0 * rmse / float(np.mean(exp[ok])),
        "bins": int(ok.sum()),
    }


def scores(curves: dict[str, np.ndarray], measured: np.ndarray) -> dict[str, dict[str, float]]:
    """:func:`rmse_percent` of every predictor curve against one measured curve.

    Parameters
    ----------
    curves : dict
        Predictor name -> curve per speed bin.
    measured : numpy.ndarray
        Measured curve per speed bin.

    Returns
    -------
    dict
        Predictor name -> :func:`rmse_percent` result.
    """
    return {name: rmse_percent(np.asarray(c, dtype=float), measured) for name, c in curves.items()}


def exponential_fit(v: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least squares of ``y = a + b exp(-v / c)`` [y's unit; v in km/h, c > 0] on the finite
    points (``c`` profiled on a log grid from 0.5 to 200 km/h, then refined)."""
    from scipy.optimize import minimize_scalar

    ok = np.isfinite(v) & np.isfinite(y)
    vv, yy = np.asarray(v, dtype=float)[ok], np.asarray(y, dtype=float)[ok]
    if vv.size < 3:
        m = float(np.mean(yy)) if yy.size else math.nan
        return m, 0.0, 1.0

    def lin(lc: float) -> tuple[float, np.ndarray]:
        a = np.column_stack([np.ones_like(vv), np.exp(-vv / math.exp(lc))])
        coef, *_ = np.linalg.lstsq(a, yy, rcond=None)
        return float(np.sum((a @ coef - yy) ** 2)), coef

    grid = np.linspace(math.log(0.5), math.log(200.0), 40)
    ssr = [lin(g)[0] for g in grid]
    i = int(np.argmin(ssr))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    best = grid[i]
    if hi > lo:
        sol = minimize_scalar(lambda g: lin(g)[0], bounds=(lo, hi), method="bounded")
        if sol.fun <= ssr[i]:
            best = float(sol.x)
    coef = lin(best)[1]
    return float(coef[0]), float(coef[1]), float(math.exp(best))


def null_curves(speed: np.ndarray, train_curve: np.ndarray) -> dict[str, np.ndarray]:
    """The null predictors of an RMS-vs-speed curve, fitted on the training runs' mean curve:
    ``zero``, ``constant_mean`` (its mean over bins), ``training_mean_curve`` (copied) and
    ``exponential_3p`` (``a + b exp(-v / c)``).

    Parameters
    ----------
    speed : numpy.ndarray
        Speed bin centres [km/h].
    train_curve : numpy.ndarray
        Training runs' mean RMS per bin [m s-2].

    Returns
    -------
    dict
        Null name -> predicted curve on ``speed``.
    """
    t = np.asarray(train_curve, dtype=float)
    a, b, c = exponential_fit(speed, t)
    const = float(np.nanmean(t)) if np.isfinite(t).any() else math.nan
    return {
        "zero": np.zeros_like(t),
        "constant_mean": np.full_like(t, const),
        "training_mean_curve": t.copy(),
        "exponential_3p": a + b * np.exp(-np.asarray(speed, dtype=float) / c),
    }


def level_difference_db(measured_runs: np.ndarray, sim_runs: np.ndarray) -> dict[str, float]:
    """Measured minus simulated level [dB]: mean over runs of 20 log10 RMS in each bin, then
    the mean (and RMS) over the bins where both have a value.

    Parameters
    ----------
    measured_runs : numpy.ndarray
        Measured RMS (run x speed bin) [m s-2].
    sim_runs : numpy.ndarray
        Simulated RMS (stop x speed bin) [m s-2].

    Returns
    -------
    dict
        ``mean_db``, ``rms_db`` and ``bins`` (bins compared).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        md = nanmean(np.where(measured_runs > 0, 20 * np.log10(measured_runs), np.nan))
        sd = nanmean(np.where(sim_runs > 0, 20 * np.log10(sim_runs), np.nan))
    d = md - sd
    ok = np.isfinite(d)
    if not ok.any():
        return {"mean_db": math.nan, "rms_db": math.nan, "bins": 0}
    return {
        "mean_db": float(np.mean(d[ok])),
        "rms_db": float(np.sqrt(np.mean(d[ok] ** 2))),
        "bins": int(ok.sum()),
    }


def welch_psd(
    t: np.ndarray, a: np.ndarray, segment: float, overlap: float, freq: np.ndarray, window: str = "hann"
) -> np.ndarray:
    """One-sided Welch PSD [m2 s-4 Hz-1] of ``a`` (``window``, ``segment`` [s], ``overlap``
    fraction) interpolated onto ``freq`` [Hz] (NaN above the Nyquist frequency).

    Parameters
    ----------
    t : numpy.ndarray
        Time [s] (uniform).
    a : numpy.ndarray
        Acceleration [m s-2].
    segment : float
        Welch segment [s].
    overlap : float
        Segment overlap fraction.
    freq : numpy.ndarray
        Output frequencies [Hz].
    window : str
        Window name (scipy).

    Returns
    -------
    numpy.ndarray
        PSD [m2 s-4 Hz-1] on ``freq``.
    """
    from scipy.signal import welch

    fs = 1.0 / float(t[1] - t[0])
    nper = min(int(round(segment * fs)), a.size)
    f, p = welch(a - a.mean(), fs=fs, nperseg=nper, noverlap=int(overlap * nper), window=window)
    return np.interp(freq, f, p, left=np.nan, right=np.nan)


def dominant(freq: np.ndarray, psd: np.ndarray, fmin: float, fmax: float) -> float:
    """Frequency [Hz] of the PSD maximum in ``[fmin, fmax]`` (NaN if none).

    Parameters
    ----------
    freq : numpy.ndarray
        Frequencies [Hz].
    psd : numpy.ndarray
        PSD on ``freq``.
    fmin : float
        Lower end of the search band [Hz].
    fmax : float
        Upper end [Hz].

    Returns
    -------
    float
        Frequency of the maximum [Hz], NaN without finite values in the band.
    """
    band = (freq >= fmin) & (freq <= fmax) & np.isfinite(psd)
    return float(freq[band][np.argmax(psd[band])]) if band.any() else math.nan


def band_power(freq: np.ndarray, psd: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Power [m2 s-4] of ``psd`` (last axis, on ``freq``) between ``lo`` and ``hi`` [Hz]
    (sum of the bins whose centre lies in the band times the bin width; NaN without a bin)."""
    sel = (freq >= lo) & (freq < hi)
    if not sel.any():
        return np.full(np.shape(psd)[:-1], np.nan)
    df = float(np.median(np.diff(freq)))
    return np.sum(np.asarray(psd)[..., sel], axis=-1) * df


def run_rms(t: np.ndarray, a: np.ndarray, window: float) -> float:
    """RMS [m s-2] of a constant-speed record as the preprocessing computes it: windows of
    ``window`` [s] with their mean removed, ``sqrt(mean of the windows' rms^2)``.

    Parameters
    ----------
    t : numpy.ndarray
        Time [s].
    a : numpy.ndarray
        Acceleration [m s-2].
    window : float
        RMS window [s].

    Returns
    -------
    float
        RMS [m s-2].
    """
    dt = float(t[1] - t[0])
    n = max(int(round(window / dt)), 2)
    k = a.size // n
    if k < 1:
        return math.nan
    x = a[: k * n].reshape(k, n)
    return float(np.sqrt(np.mean((x - x.mean(axis=1, keepdims=True)) ** 2)))
