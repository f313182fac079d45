"""The calibrated baseline's predictive distribution (docs/calibration.md, "Predictive distribution").

A measured quantity ``y`` (the log of a mean RMS over ``n`` runs, a PSD band level, a dominant
frequency) is predicted as ``y = g(theta) + e``: ``theta`` the calibration's draws (the
training-run friction law's bootstrap samples and the model's parameters moved along their
sensitivity to it, plus their own covariance: :mod:`brakefiv.calibrate.condition`), ``g`` the
model, and ``e`` the run-to-run scatter of a mean of ``n`` runs, estimated from the training
runs (``t`` distributed with their degrees of freedom), plus the model-form error of the
calibration's fit (:func:`form_sd`: the model's residual scale on the training runs). The
draws carry the parameters' sampling error from the training runs' finite number (their
bootstrap over runs), so an interval is that of a *new* set of runs, not of the held-out runs
around a model that knew the truth. The linear response
(:mod:`brakefiv.calibrate.model`) gives ``g`` for every draw at the cost of a spectrum; the
time-domain model (:mod:`brakefiv.simulate.calibrated`) gives the centre where the two may
differ (the friction nonlinearity) and the level of a self-excited mode, which the linear
response cannot give. Intervals are central, of probability ``predictive.level``.

**Stability.** A drag at speed ``v`` is self-excited under a draw when its effective damping
ratio ``zeta_eff(v) < 0``; ``P(self-excited)`` is the fraction of draws. A stop's speed bin
likewise, somewhere within the bin. A case with ``p_min <= P <= 1 - p_min``
(``predictive.branch_min_probability``) is reported with both branches, each with its own
predicted level and interval; a measurement is *explained* when it lies inside the interval
of a branch of probability ``>= p_min``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from brakefiv.calibrate.model import Mode, StopGeometry, drag_response, stop_psd, stop_response

__all__ = [
    "analytic_stop",
    "analytic_drag",
    "stratified_draws",
    "run_scatter",
    "pooled",
    "interval",
    "scatter_noise",
    "independent_scatter",
    "training_mean_noise",
    "heldout_mean_scatter",
    "form_sd",
    "log_interval",
    "peaks",
    "dominant_distribution",
    "within",
    "branch_summary",
    "stop_base_samples",
]


def analytic_stop(
    modes: Sequence[Mode],
    geom: StopGeometry,
    f: np.ndarray,
    df: float,
    band: tuple[float, float],
    window: str = "hann",
) -> dict[str, np.ndarray]:
    """Linear response of every draw over the stop: ``rms`` (draws, bins) [m s-2], ``zeta_min``
    (draws, bins) [1], ``psd`` (draws, f) the stop's expected Welch PSD [m2 s-4 Hz-1].

    Parameters
    ----------
    modes : sequence of Mode
        The draws (one parameter set each, :class:`brakefiv.calibrate.model.Mode`).
    geom : StopGeometry
        The stop's speed bins and rig numbers.
    f : numpy.ndarray
        Welch frequency grid [Hz], shape (f,), on which the PSDs are returned.
    df : float
        Its bin width [Hz].
    band : tuple of float
        ``(low, high)`` [Hz] of the RMS integral.
    window : str
        Welch window name.

    Returns
    -------
    dict of str to numpy.ndarray
        ``rms`` (draws, bins) [m s-2], ``zeta_min`` (draws, bins) [1] (the smallest unfloored
        effective damping ratio within each bin), ``psd`` (draws, f) [m2 s-4 Hz-1].
    """
    rms, zmin, psd = [], [], []
    for m in modes:
        r = stop_response(m, geom, f, df, band, None, window)
        rms.append(np.sqrt(r.rms2))
        zmin.append(r.zeta_min)
        psd.append(stop_psd(r, geom.tau))
    return {"rms": np.array(rms), "zeta_min": np.array(zmin), "psd": np.array(psd)}


def analytic_drag(
    modes: Sequence[Mode],
    geom: StopGeometry,
    v_kmh: float,
    duration: float,
    f: np.ndarray,
    df: float,
    band: tuple[float, float],
    window: str = "hann",
) -> dict[str, np.ndarray]:
    """Linear response of every draw at constant speed: ``zeta_eff`` (draws,), ``rms`` (draws,)
    [m s-2] (the quiet branch: damping floored at the record's build-up limit), ``psd``
    (draws, f).

    Parameters
    ----------
    modes : sequence of Mode
        The draws (one parameter set each, :class:`brakefiv.calibrate.model.Mode`).
    geom : StopGeometry
        The rig numbers (friction and wheel radii, clamp force, pad mass).
    v_kmh : float
        The drag's constant speed [km/h].
    duration : float
        Duration [s] of the record (sets the damping floor ``1 / (2 w_n T)``).
    f : numpy.ndarray
        Welch frequency grid [Hz], shape (f,), on which the PSDs are returned.
    df : float
        Its bin width [Hz].
    band : tuple of float
        ``(low, high)`` [Hz] of the RMS integral.
    window : str
        Welch window name.

    Returns
    -------
    dict of str to numpy.ndarray
        ``zeta_eff`` (draws,) [1] (unfloored; < 0: self-excited), ``rms`` (draws,) [m s-2],
        ``psd`` (draws, f) [m2 s-4 Hz-1].
    """
    out = [drag_response(m, geom, v_kmh, duration, f, df, band, window) for m in modes]
    return {
        "zeta_eff": np.array([o["zeta_eff"] for o in out]),
        "rms": np.sqrt(np.array([o["rms2"] for o in out])),
        "psd": np.array([o["psd"] for o in out]),
    }


def stratified_draws(unstable: np.ndarray, n: int, p_min: float) -> list[int]:
    """Draw indices for ``n`` time-domain runs: in proportion to ``P(self-excited)`` (the mean
    of ``unstable``) but at least one run of every branch of probability ``>= p_min`` (when
    ``n >= 2``); within a branch, the draws in their order.

    Parameters
    ----------
    unstable : numpy.ndarray
        Boolean, shape (draws,): the draw is self-excited.
    n : int
        Number of time-domain runs.
    p_min : float
        Smallest probability of a branch that gets a run (``predictive.branch_min_probability``).

    Returns
    -------
    list of int
        ``n`` draw indices: the quiet branch's, then the self-excited branch's (a branch's
        draws repeat cyclically when it has fewer than its runs).
    """
    unstable = np.asarray(unstable, dtype=bool)
    p = float(unstable.mean()) if unstable.size else 0.0
    n_se = int(round(p * n))
    if n >= 2:
        if p >= p_min:
            n_se = max(n_se, 1)
        if 1.0 - p >= p_min:
            n_se = min(n_se, n - 1)
    n_se = int(np.clip(n_se, 0, n))
    se, q = np.flatnonzero(unstable), np.flatnonzero(~unstable)
    if se.size == 0:
        n_se = 0
    if q.size == 0:
        n_se = n
    pick_se = [int(se[i % se.size]) for i in range(n_se)] if n_se else []
    pick_q = [int(q[i % q.size]) for i in range(n - n_se)] if n - n_se else []
    return pick_q + pick_se


def run_scatter(values: np.ndarray) -> tuple[np.ndarray, int]:
    """Run-to-run scatter of the natural log of ``values`` (runs, ...): the std over runs
    (ddof 1; NaN where fewer than two runs) and the degrees of freedom (runs - 1).

    Parameters
    ----------
    values : numpy.ndarray
        Positive values, shape (runs, ...) (non-positive and NaN entries are left out).

    Returns
    -------
    sd : numpy.ndarray
        Std of the log over runs, shape ``values.shape[1:]``, natural-log units.
    dof : int
        Degrees of freedom: the largest number of finite runs minus one, at least 1.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        lv = np.log(np.where(np.asarray(values) > 0, values, np.nan))
        sd = np.nanstd(lv, axis=0, ddof=1)
        n = np.sum(np.isfinite(lv), axis=0)
    return np.where(n >= 2, sd, np.nan), int(max(np.max(n) - 1, 1)) if np.size(n) else 1


def pooled(sd: np.ndarray) -> float:
    """Root mean square of the finite values of ``sd`` (NaN if none).

    Parameters
    ----------
    sd : numpy.ndarray
        Standard deviations, any shape (e.g. :func:`run_scatter`'s per bin).

    Returns
    -------
    float
        The pooled standard deviation, in the units of ``sd``.
    """
    x = np.asarray(sd, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x**2))) if x.size else float("nan")


def interval(samples: np.ndarray, level: float, axis: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Central interval of probability ``level`` of ``samples`` along ``axis``.

    Parameters
    ----------
    samples : numpy.ndarray
        Samples (NaN ignored).
    level : float
        Probability of the interval, in (0, 1).
    axis : int
        Axis of the samples.

    Returns
    -------
    lower, upper : numpy.ndarray
        The ``(1 - level) / 2`` and ``(1 + level) / 2`` quantiles, ``samples``' shape without
        ``axis``, in the units of ``samples``.
    """
    a = 0.5 * (1.0 - level)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanquantile(samples, a, axis=axis), np.nanquantile(samples, 1.0 - a, axis=axis)


def scatter_noise(
    rng: np.random.Generator, shape: tuple[int, ...], sd: np.ndarray | float, n: int, dof: int
) -> np.ndarray:
    """Samples of the run-to-run scatter of a mean of ``n`` runs: ``sd / sqrt(n) t_dof``.

    Parameters
    ----------
    rng : numpy.random.Generator
        Random generator.
    shape : tuple of int
        Shape of the samples.
    sd : numpy.ndarray or float
        One run's scatter (broadcast against ``shape``; NaN counts as 0).
    n : int
        Number of runs in the mean (at least 1 is used).
    dof : int
        Degrees of freedom of the ``t`` distribution (at least 1 is used).

    Returns
    -------
    numpy.ndarray
        Samples of shape ``shape``, in the units of ``sd``.
    """
    t = rng.standard_t(max(int(dof), 1), size=shape)
    return np.nan_to_num(np.asarray(sd, dtype=float)) / math.sqrt(max(n, 1)) * t


def _level_and_bins(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each run's common deviation (runs,), the independent scatter per bin (bins,) and the
    finite runs per bin, of the log values ``x`` (runs, bins)."""
    ok = np.isfinite(x)
    m = ok.sum(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        dev = x - np.nanmean(x, axis=0)
        level = np.nanmean(np.where(m >= 2, dev, np.nan), axis=1)
        resid = dev - level[:, None]
        sd_bin = np.sqrt(np.nansum(resid**2, axis=0) / np.maximum(m - 1, 1))
    return level, np.where(m >= 2, sd_bin, np.nan), m


def independent_scatter(values: np.ndarray) -> float:
    """One run's scatter of the log of ``values`` (runs, bins) that is independent from bin to
    bin: what remains after each run's common level (pooled over the bins, natural-log units;
    NaN with fewer than two runs). The training mean's part of it, this over ``sqrt(runs)``, is
    what a smooth model cannot follow (:func:`form_sd`).

    Parameters
    ----------
    values : numpy.ndarray
        Positive values, shape (runs, bins) (non-positive and NaN entries are left out).

    Returns
    -------
    float
        The pooled independent scatter [natural-log units].
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        x = np.log(np.where(np.asarray(values) > 0, values, np.nan))
    return pooled(_level_and_bins(x)[1])


def training_mean_noise(values: np.ndarray) -> float:
    """The bin-to-bin scatter of the mean of the runs ``values`` (runs, bins) [natural-log units]:
    :func:`independent_scatter` over ``sqrt(runs)``, the part of a smooth model's residual on
    that mean which is the runs' scatter, not the model's error (``noise_sd`` of :func:`form_sd`).

    Parameters
    ----------
    values : numpy.ndarray
        Positive values, shape (runs, bins) (non-positive and NaN entries are left out).

    Returns
    -------
    float
        The scatter of the runs' mean [natural-log units].
    """
    return independent_scatter(values) / math.sqrt(max(np.shape(values)[0], 1))


def heldout_mean_scatter(
    rng: np.random.Generator, k: int, log_runs: np.ndarray, n: int, fill_sd: float = 0.0
) -> np.ndarray:
    """``k`` samples of the run-to-run scatter of a mean of ``n`` new runs over all bins at once
    (the held-out curve of a score such as the RMSE over the speed bins).

    Two components, estimated from the training runs ``log_runs`` (runs, bins): a **run level**
    common to every bin (each run's mean deviation from the runs' mean; a run's level scatters as
    a whole) and an **independent** part per bin (what remains). A new mean's noise is the
    level's ``sd_level / sqrt(n) t_(runs - 1)``, one per sample and common to all bins, plus
    per bin ``sd_bin / sqrt(n)`` times a normal deviate, scaled by one ``sqrt(d / chi2_d)`` per
    sample with the pooled degrees of freedom ``d = (runs - 1) (bins - 1)``. Neither a bootstrap of
    few runs (no ``t`` tails, variance shrunk by ``(runs - 1) / runs``: under-covers when the level
    dominates) nor one ``t`` scale for all bins (the score of independent bins is then far more
    spread than a mean of many bins is: over-covers, misses below) has the score's distribution
    (docs/calibration.md, "Coverage over seeds").

    Parameters
    ----------
    rng : numpy.random.Generator
        Random generator.
    k : int
        Number of samples.
    log_runs : numpy.ndarray
        Natural log of one value per run and bin, shape (runs, bins) (NaN: the run lacks it).
    n : int
        Number of runs in the mean (at least 1 is used).
    fill_sd : float
        One run's independent scatter used in bins with fewer than two finite runs.

    Returns
    -------
    numpy.ndarray
        Samples of shape (k, bins), natural-log units.
    """
    x = np.asarray(log_runs, dtype=float)
    nr = x.shape[0]
    level, sd_bin, m = _level_and_bins(x)
    level = level[np.isfinite(level)]
    sd_level = float(np.std(level, ddof=1)) if level.size > 1 else 0.0
    sd_bin = np.where(m >= 2, sd_bin, float(np.nan_to_num(fill_sd)))
    nb = int(np.sum(m >= 2))
    dof_level = max(int(level.size) - 1, 1)
    dof_bin = max((max(nr, 2) - 1) * max(nb - 1, 1), 1)
    common = sd_level * rng.standard_t(dof_level, size=(k, 1))
    scale = np.sqrt(dof_bin / rng.chisquare(dof_bin, size=(k, 1)))
    indep = sd_bin[None, :] * rng.standard_normal((k, x.shape[1])) * scale
    return (common + indep) / math.sqrt(max(n, 1))


def form_sd(cal: Mapping[str, Any], quantity: str, noise_sd: float = 0.0) -> float:
    """The model-form error of the calibration in natural-log units, from its fit to the
    training runs: ``rms`` the log RMS of a speed bin (half the fit's residual scale of log
    rms^2, ``tangential.level_log_rms_residual``), ``psd`` the log PSD of a band (the fit's
    residual scale of the log PSD over its fractional-octave bands,
    ``tangential.psd_log_rms_residual``); 0 where the calibration lacks it. A prediction of
    new runs carries it beside the parameters' and the runs' scatter (docs/calibration.md,
    "Predictive distribution").

    The fit's residual holds the training mean's own scatter besides the model's error; with
    ``noise_sd`` (that scatter's expected scale in the residual, e.g. the training runs'
    :func:`independent_scatter` over ``sqrt(runs)``) only the excess is the model's:
    ``sqrt(max(residual^2 - noise_sd^2, 0))``. Otherwise the new runs' scatter would be counted
    twice (docs/calibration.md, "Coverage over seeds").

    Parameters
    ----------
    cal : mapping
        The calibration document (its ``tangential`` block).
    quantity : str
        ``"rms"`` or ``"psd"``.
    noise_sd : float
        Expected scale of the training mean's scatter in the fit's residual [natural-log units
        of ``quantity``]; 0 (default) keeps the whole residual; NaN counts as 0.

    Returns
    -------
    float
        The model-form standard deviation [natural-log units]; 0 where the calibration lacks it.
    """
    t = cal.get("tangential", {})
    key, scale = {
        "rms": ("level_log_rms_residual", 0.5),
        "psd": ("psd_log_rms_residual", 1.0),
    }[quantity]
    v = t.get(key)
    if not (isinstance(v, int | float) and math.isfinite(v)):
        return 0.0
    noise = float(noise_sd) if math.isfinite(float(noise_sd)) else 0.0
    return math.sqrt(max((scale * float(v)) ** 2 - noise**2, 0.0))


def log_interval(
    center: np.ndarray,
    shifts: np.ndarray,
    sd: np.ndarray,
    n: int,
    dof: int,
    level: float,
    rng: np.random.Generator,
    replicates: int = 20,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Predictive interval of ``log`` of a mean of ``n`` runs: ``center`` (..., the model's log
    level) plus the draws' ``shifts`` (draws, ...) plus the scatter. Returns (samples, lower,
    upper) in log units.

    Parameters
    ----------
    center : numpy.ndarray
        The model's log level, shape (...).
    shifts : numpy.ndarray
        Each draw's change of the log level, shape (draws, ...) (NaN counts as 0).
    sd : numpy.ndarray
        One run's log scatter, broadcast against (...) (:func:`run_scatter`).
    n : int
        Number of runs in the mean.
    dof : int
        Degrees of freedom of the scatter.
    level : float
        Probability of the interval.
    rng : numpy.random.Generator
        Random generator.
    replicates : int
        Scatter samples per draw.

    Returns
    -------
    samples : numpy.ndarray
        Shape (draws x replicates, ...), natural-log units.
    lower, upper : numpy.ndarray
        The central interval of ``samples`` (:func:`interval`), shape (...).
    """
    s = center[None, ...] + np.nan_to_num(shifts)
    s = np.repeat(s, replicates, axis=0)
    s = s + scatter_noise(rng, s.shape, sd, n, dof)
    lo, hi = interval(s, level)
    return s, lo, hi


def peaks(
    psd: np.ndarray, f: np.ndarray, fmin: float, fmax: float, prominence_db: float = 3.0, top: int = 3
) -> list[float]:
    """Frequencies [Hz] of the ``top`` highest peaks of ``psd`` in ``[fmin, fmax]`` with at least
    ``prominence_db`` prominence (the maximum if none)."""
    from scipy.signal import find_peaks

    sel = (f >= fmin) & (f <= fmax) & np.isfinite(psd) & (psd > 0)
    if not sel.any():
        return []
    ff, pp = f[sel], 10.0 * np.log10(psd[sel])
    idx, _ = find_peaks(pp, prominence=prominence_db)
    if idx.size == 0:
        return [float(ff[int(np.argmax(pp))])]
    idx = idx[np.argsort(pp[idx])[::-1][:top]]
    return [float(ff[i]) for i in idx]


def dominant_distribution(
    psd_draws: np.ndarray,
    f: np.ndarray,
    fmin: float,
    fmax: float,
    sd_db: np.ndarray,
    n: int,
    dof: int,
    rng: np.random.Generator,
    tolerance: float,
    replicates: int = 20,
) -> list[dict[str, float]]:
    """Predictive distribution of the dominant frequency of a mean PSD of ``n`` runs.

    Every draw's PSD (draws, f), each frequency perturbed by the run-to-run scatter of the PSD
    level (``sd_db`` [dB] per frequency, of a mean of ``n`` runs), its maximum in ``[fmin,
    fmax]``; the maxima are grouped within ``tolerance`` (relative) of each other. Returns
    ``[{frequency, probability}, ...]`` by decreasing probability (the frequency: the group's
    median).

    Parameters
    ----------
    psd_draws : numpy.ndarray
        Every draw's PSD, shape (draws, f) [m2 s-4 Hz-1].
    f : numpy.ndarray
        Frequency grid [Hz], shape (f,).
    fmin, fmax : float
        The band [Hz] searched for the maximum.
    sd_db : numpy.ndarray
        One run's scatter of the PSD level [dB], shape (f,).
    n : int
        Number of runs in the mean PSD.
    dof : int
        Degrees of freedom of the scatter.
    rng : numpy.random.Generator
        Random generator.
    tolerance : float
        Relative width of a group of maxima.
    replicates : int
        Scatter samples per draw.

    Returns
    -------
    list of dict
        ``{"frequency" [Hz], "probability" [1]}`` per group, by decreasing probability; empty
        when the band has no frequency or there are no draws.
    """
    band = (f >= fmin) & (f <= fmax)
    if not band.any() or psd_draws.size == 0:
        return []
    ff = f[band]
    lp = 10.0 * np.log10(np.maximum(psd_draws[:, band], 1e-300))
    lp = np.repeat(lp, replicates, axis=0)
    lp = lp + scatter_noise(rng, lp.shape, np.asarray(sd_db)[band], n, dof)
    fm = ff[np.nanargmax(lp, axis=1)]
    fm = np.sort(fm)
    groups: list[list[float]] = []
    for x in fm:
        if groups and x <= groups[-1][0] * (1.0 + tolerance):
            groups[-1].append(float(x))
        else:
            groups.append([float(x)])
    out = [{"frequency": float(np.median(g)), "probability": len(g) / fm.size} for g in groups]
    return sorted(out, key=lambda d: -d["probability"])


def within(
    value: float, peaks_: Sequence[dict[str, float]], tolerance: float, p_min: float, df: float
) -> dict[str, Any] | None:
    """The most probable predicted peak of probability ``>= p_min`` within ``tolerance``
    (relative, at least one Welch bin ``df``) of ``value``, or None."""
    for pk in peaks_:
        if pk["probability"] >= p_min and abs(value - pk["frequency"]) <= max(
            tolerance * pk["frequency"], df
        ):
            return pk
    return None


def branch_summary(p_se: float, p_min: float) -> str:
    """``quiet``, ``self-excited`` or ``quiet or self-excited, P(self-excited) = 0.4``.

    Parameters
    ----------
    p_se : float
        ``P(self-excited)``.
    p_min : float
        Smallest probability of a branch that is reported.

    Returns
    -------
    str
        ``"quiet"`` when ``p_se < p_min``, ``"self-excited"`` when ``p_se > 1 - p_min``, else
        both branches with ``P(self-excited)``.
    """
    if p_se < p_min:
        return "quiet"
    if p_se > 1.0 - p_min:
        return "self-excited"
    return f"quiet or self-excited, P(self-excited) = {p_se:.2g}"


def stop_base_samples(
    sims_log: np.ndarray,
    shifts: np.ndarray,
    p_self_excited: np.ndarray,
    p_min: float,
    rng: np.random.Generator,
    replicates: int = 20,
) -> np.ndarray:
    """Samples of the model's log RMS per speed bin of a stop, without the run-to-run scatter.

    ``sims_log`` (stops, bins): log RMS of the time-domain stops (each its own draw);
    ``shifts`` (draws, bins): each draw's analytic change of the log RMS. Where the mode may
    self-excite (``P >= p_min``) the samples are the stops' (the linear response has no limit
    cycle), elsewhere the stops' mean moved by the draws' shifts; both plus the Monte Carlo
    error of the stops' mean (their std / sqrt(stops)). Returns (draws x replicates, bins).

    Parameters
    ----------
    sims_log : numpy.ndarray
        Log RMS of the time-domain stops, shape (stops, bins) [natural log of m s-2].
    shifts : numpy.ndarray
        Each draw's analytic change of the log RMS, shape (draws, bins) (NaN counts as 0).
    p_self_excited : numpy.ndarray
        ``P(self-excited)`` per bin, shape (bins,).
    p_min : float
        Smallest probability of the self-excited branch for which the stops' samples are used.
    rng : numpy.random.Generator
        Random generator.
    replicates : int
        Samples per draw.

    Returns
    -------
    numpy.ndarray
        Samples of the log RMS, shape (draws x replicates, bins) [natural log of m s-2].
    """
    ns = sims_log.shape[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        center = np.nanmean(sims_log, axis=0)
        mc = np.nanstd(sims_log, axis=0, ddof=1) / math.sqrt(ns) if ns > 1 else np.zeros_like(center)
    n = shifts.shape[0] * replicates
    base = np.repeat(center[None, :] + np.nan_to_num(shifts), replicates, axis=0)
    cyc = np.asarray(p_self_excited) >= p_min
    if cyc.any():
        pick = rng.integers(0, ns, size=n)
        base[:, cyc] = sims_log[pick][:, cyc]
    return base + rng.standard_normal(base.shape) * np.nan_to_num(mc)[None, :]
