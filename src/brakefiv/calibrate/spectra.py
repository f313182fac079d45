"""Spectral model of the calibrated pad mode: gain, normal-mode imprint, Welch kernel.

The pad tangential mode is a single-degree-of-freedom oscillator driven by an
acceleration-equivalent force ``u = F_ex / m`` (docs/calibration.md)::

    S_a(f) = |H_a(f)|^2 S_u(f)                                   [m2 s-4 Hz-1]
    |H_a|^2 = r^4 / ((1 - r^2)^2 + (2 zeta r)^2),   r = f / f_n   (acceleration per u)
    G_n(f)  = 1 / ((1 - r_n^2)^2 + (2 zeta_n r_n)^2),  r_n = f / f_nn (normal-mode imprint)

A measured Welch PSD is not ``S_a`` at the bin centres but its expectation through the
segment window: ``E[P](f_k) = int S_a(f) K(f - f_k) df`` with the window's spectral kernel
``K`` (unit area). Where the mode is narrower than a few bins (an effective damping ratio
``zeta f_n`` below the bin width, as at the low-speed end of a stop whose friction slope
de-damps the mode) the two differ by an order of magnitude at the peak. :func:`welch_gain`
gives the expected Welch gain: ``|H_a|^2`` plus the smoothing of its resonant Lorentzian
``(f_n^2 / 4) / ((f - f_n)^2 + (zeta f_n)^2)``, from a table of that Lorentzian convolved
with the kernel, universal in bin units (:func:`_lorentz_table`).
"""

from __future__ import annotations

import functools
import math

import numpy as np

__all__ = [
    "SMOOTH_HALF_WIDTH",
    "MAX_SMOOTH_EPS",
    "sdof_gain",
    "normal_imprint",
    "window_kernel",
    "welch_gain",
    "fine_grid",
    "trapezoid_weights",
]

#: half width [bins] of the region around the mode in which the Welch smoothing is applied
SMOOTH_HALF_WIDTH = 16.0
#: a resonance wider than this [bins, half width] is not smoothed (the kernel changes it < 0.5 %)
MAX_SMOOTH_EPS = 30.0


def sdof_gain(f: np.ndarray, fn: float, zeta: np.ndarray | float) -> np.ndarray:
    """``|H_a(f)|^2`` [1]: pad acceleration per unit acceleration-equivalent force.

    ``zeta`` broadcasts against ``f`` (e.g. shape ``(bins, 1)`` against ``(frequency,)``).
    """
    r = np.asarray(f, dtype=float) / fn
    r2 = r * r
    return r2 * r2 / ((1.0 - r2) ** 2 + (2.0 * np.asarray(zeta, dtype=float) * r) ** 2)


def normal_imprint(f: np.ndarray, f_nn: float, zeta_n: float) -> np.ndarray:
    """``G_n(f)`` [1]: the normal mode's dynamic amplification of the contact force (1 far below it)."""
    r = np.asarray(f, dtype=float) / f_nn
    return 1.0 / ((1.0 - r * r) ** 2 + (2.0 * zeta_n * r) ** 2)


@functools.cache
def _autocorrelation(window: str = "hann", n: int = 4096) -> tuple[np.ndarray, np.ndarray]:
    """Lags ``t`` [segment lengths] and the window's normalised autocorrelation ``R(t)``
    (``R(0) = 1``): the Fourier transform of the spectral kernel in bin units."""
    from scipy.signal import get_window

    w = get_window(window, n, fftbins=True)  # the periodic window of scipy.signal.welch
    r = np.correlate(w, w, mode="full") / float(np.sum(w * w))
    return (np.arange(r.size) - (n - 1)) / n, r


def window_kernel(delta: np.ndarray, window: str = "hann") -> np.ndarray:
    """Spectral kernel ``K(delta)`` of a Welch segment window in bin units (``int K = 1``):
    ``|W(f)|^2 / (fs sum w^2)`` of the window, ``delta = f / (fs / nperseg)``."""
    t, r = _autocorrelation(window)
    d = np.asarray(delta, dtype=float)
    return (r[None, :] * np.cos(2.0 * math.pi * d.reshape(-1, 1) * t[None, :])).sum(axis=1).reshape(
        d.shape
    ) * (t[1] - t[0])


@functools.cache
def _lorentz_table(window: str = "hann") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``eps x (K * L_eps)(delta)`` on a grid of ``delta`` [bins] and ``log eps``, with
    ``L_eps(x) = 1 / (x^2 + eps^2)`` (a Lorentzian of half width ``eps`` bins).

    Exact through the Fourier transform: a Lorentzian smooths by the factor
    ``exp(-2 pi eps |t|)`` at lag ``t``, so ``eps (K * L_eps)(delta) = pi int R(t)
    exp(-2 pi eps |t|) cos(2 pi delta t) dt`` with ``R`` the window's autocorrelation.
    Bounded for every ``eps``: ``pi K(delta)`` as ``eps -> 0``.
    """
    t, r = _autocorrelation(window)
    delta = np.linspace(-SMOOTH_HALF_WIDTH, SMOOTH_HALF_WIDTH, 513)
    log_eps = np.linspace(math.log(1e-4), math.log(MAX_SMOOTH_EPS), 241)
    cos = np.cos(2.0 * math.pi * delta[:, None] * t[None, :])
    damp = np.exp(-2.0 * math.pi * np.exp(log_eps)[:, None] * np.abs(t)[None, :]) * r[None, :]
    table = math.pi * (cos @ damp.T) * (t[1] - t[0])
    return delta, log_eps, table


def welch_gain(f: np.ndarray, fn: float, zeta: np.ndarray, df: float, window: str = "hann") -> np.ndarray:
    """Expected Welch gain ``int |H_a|^2 K(f - f') df'`` [1] at the bin centres ``f`` [Hz].

    ``zeta`` has shape ``(m,)`` (one damping ratio per row of the result, shape ``(m, f.size)``);
    ``df`` [Hz] is the Welch bin width ``fs / nperseg``. ``|H_a|^2`` plus, within
    :data:`SMOOTH_HALF_WIDTH` bins of ``f_n``, the smoothing of its resonant Lorentzian.
    """
    f = np.asarray(f, dtype=float)
    z = np.atleast_1d(np.asarray(zeta, dtype=float))
    g = sdof_gain(f[None, :], fn, z[:, None])
    d = (f - fn) / df
    near = np.flatnonzero(np.abs(d) < SMOOTH_HALF_WIDTH)
    if near.size == 0:
        return g
    delta, log_eps, table = _lorentz_table(window)
    eps = z * fn / df
    rows = np.flatnonzero(eps < MAX_SMOOTH_EPS)
    if rows.size == 0:
        return g
    le = np.clip(np.log(np.maximum(eps[rows], 1e-300)), log_eps[0], log_eps[-1])
    # bilinear interpolation in (delta, log eps)
    dn = d[near]
    i = np.clip(np.searchsorted(delta, dn) - 1, 0, delta.size - 2)
    wi = (dn - delta[i]) / (delta[i + 1] - delta[i])
    j = np.clip(np.searchsorted(log_eps, le) - 1, 0, log_eps.size - 2)
    wj = (le - log_eps[j]) / (log_eps[j + 1] - log_eps[j])
    t00 = table[i][:, j].T
    t10 = table[i + 1][:, j].T
    t01 = table[i][:, j + 1].T
    t11 = table[i + 1][:, j + 1].T
    wj_ = wj[:, None]
    wi_ = wi[None, :]
    s = (1 - wj_) * ((1 - wi_) * t00 + wi_ * t10) + wj_ * ((1 - wi_) * t01 + wi_ * t11)
    e = np.exp(le)[:, None]
    c = fn * fn / (4.0 * df * df)
    g[np.ix_(rows, near)] += c * (s / e - 1.0 / (dn[None, :] ** 2 + e**2))
    return np.maximum(g, 0.0)


def fine_grid(band: tuple[float, float], fn: float, base: np.ndarray, zeta_min: float) -> np.ndarray:
    """Integration grid [Hz] over ``band``: the points of ``base`` inside it and a grid dense
    around ``f_n`` (offsets from ``zeta_min / 20`` to 0.5 relative), for integrals of
    ``|H_a|^2`` whatever the damping."""
    lo, hi = band
    off = np.geomspace(max(zeta_min, 1e-7) / 20.0, 0.5, 160)
    pts = np.concatenate([np.asarray(base, dtype=float), fn * (1.0 - off), fn * (1.0 + off), [lo, hi]])
    pts = np.unique(pts)
    return pts[(pts >= lo) & (pts <= hi)]


def trapezoid_weights(x: np.ndarray) -> np.ndarray:
    """Weights ``w`` with ``sum(w y) = trapezoid(y, x)`` on the grid ``x``."""
    dx = np.diff(x)
    w = np.zeros_like(x)
    w[:-1] += 0.5 * dx
    w[1:] += 0.5 * dx
    return w
