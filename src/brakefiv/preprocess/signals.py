"""Signal-processing primitives of the preprocessing stage (no I/O, no xarray).

Every function works on plain NumPy arrays sampled uniformly at ``fs`` [Hz]. The
definitions (window lengths, bins, spectral estimators) are documented in
``docs/preprocessing.md``; the physics follows Wang et al. (2026), sec. 3.2.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.units import angular_speed
from brakefiv.units import sliding_speed as _sliding_speed

FloatArray = NDArray[np.float64]

__all__ = [
    "bin_centres",
    "bin_edges",
    "bin_index",
    "binned_mean",
    "binned_rms",
    "brake_onset_index",
    "disc_angular_speed",
    "friction_coefficient",
    "masked_window_means",
    "n_windows",
    "sliding_speed",
    "stft_power_db",
    "welch_psd",
    "width_edges",
    "window_all",
    "window_means",
    "window_rms",
]


# ---------------------------------------------------------------- physics
def friction_coefficient(
    torque: ArrayLike, normal_force: ArrayLike, pads: int, friction_radius: float
) -> FloatArray:
    """Friction coefficient ``mu = T / (pads * R * F)`` [1].

    Wang et al. (2026), sec. 3.2: ``mu = T / (2 R F)`` with the braking torque ``T``
    [N m] on the disc shaft, the friction radius ``R`` [m] and the clamp force ``F`` [N]
    on one pad; the factor 2 is the number of pad faces rubbing the disc (``pads``),
    each carrying the friction force ``mu F`` at radius ``R``.
    """
    t = np.asarray(torque, dtype=np.float64)
    f = np.asarray(normal_force, dtype=np.float64)
    return t / (float(pads) * float(friction_radius) * f)


def sliding_speed(speed_kmh: ArrayLike, friction_radius: float, wheel_radius: float) -> FloatArray:
    """Disc-pad sliding speed at the friction radius ``v_r = speed/3.6 * R / r_w`` [m s-1].

    ``speed`` [km/h] is the vehicle-equivalent speed (disc angular speed times the
    wheel radius ``r_w``), so the disc angular speed is ``speed/3.6/r_w`` [rad s-1] and
    the pad sees ``omega * R``. This is the velocity of the Stribeck law, eq. (1).
    """
    return _sliding_speed(speed_kmh, friction_radius, wheel_radius)


def disc_angular_speed(speed_kmh: ArrayLike, wheel_radius: float) -> FloatArray:
    """Disc angular speed ``omega = speed/3.6 / r_w`` [rad s-1]."""
    return angular_speed(np.asarray(speed_kmh, dtype=np.float64), float(wheel_radius))


# ---------------------------------------------------------------- windows
def n_windows(n_samples: int, window: int) -> int:
    """Number of complete, non-overlapping windows of ``window`` samples."""
    if window < 1:
        raise ValueError(f"window must be >= 1 sample, got {window}")
    return int(n_samples) // int(window)


def _frames(x: ArrayLike, window: int) -> NDArray[np.float64]:
    a = np.asarray(x, dtype=np.float64)
    k = n_windows(a.size, window)
    return a[: k * window].reshape(k, window)


def window_means(x: ArrayLike, window: int) -> FloatArray:
    """Mean of each complete, non-overlapping window of ``window`` samples.

    Window ``k`` covers samples ``[k*window, (k+1)*window)``; a trailing partial window
    is dropped.
    """
    return _frames(x, window).mean(axis=1)


def masked_window_means(x: ArrayLike, mask: ArrayLike, window: int, min_fraction: float = 0.5) -> FloatArray:
    """Mean over the samples of each window where ``mask`` is true.

    A window with fewer than ``min_fraction * window`` valid samples gives NaN.
    """
    frames = _frames(x, window)
    m = _frames(np.asarray(mask, dtype=np.float64), window)
    count = m.sum(axis=1)
    total = (frames * m).sum(axis=1)
    out = np.full(frames.shape[0], np.nan)
    ok = count >= max(min_fraction * window, 1.0)
    out[ok] = total[ok] / count[ok]
    return out


def window_rms(x: ArrayLike, window: int) -> FloatArray:
    """RMS of each complete window after removing the window mean.

    ``rms_k = sqrt(mean((x - mean_k(x))**2))`` over the samples of window ``k``: the
    vibration amplitude about the local offset (sensor bias, quasi-static deflection).
    For a sine of amplitude ``A`` over whole periods this is ``A / sqrt(2)``.
    """
    frames = _frames(x, window)
    dev = frames - frames.mean(axis=1, keepdims=True)
    return np.sqrt(np.mean(dev * dev, axis=1))


def window_all(mask: ArrayLike, window: int) -> NDArray[np.bool_]:
    """True for the windows in which every sample of ``mask`` is true."""
    return _frames(np.asarray(mask, dtype=np.float64), window).min(axis=1) > 0.5


# ---------------------------------------------------------------- bins
Spacing = Literal["linear", "geometric"]


def bin_edges(lower: float, upper: float, count: int, spacing: Spacing = "linear") -> FloatArray:
    """``count + 1`` bin edges from ``lower`` to ``upper``.

    ``linear``: equal widths. ``geometric``: equal width ratios (needs ``lower > 0``),
    so that bins are narrow at low values where the Stribeck curve changes fast.
    """
    if not upper > lower:
        raise ValueError(f"upper bin edge {upper} must exceed lower edge {lower}")
    if count < 1:
        raise ValueError(f"need at least one bin, got {count}")
    if spacing == "linear":
        return np.linspace(lower, upper, count + 1)
    if spacing == "geometric":
        if lower <= 0:
            raise ValueError(f"geometric bins need a positive lower edge, got {lower}")
        return np.geomspace(lower, upper, count + 1)
    raise ValueError(f"unknown bin spacing {spacing!r}")


def width_edges(lower: float, upper: float, width: float) -> FloatArray:
    """Edges of bins of constant ``width`` from ``lower``, the last one ending >= ``upper``."""
    if width <= 0:
        raise ValueError(f"bin width must be positive, got {width}")
    count = int(np.ceil((upper - lower) / width - 1e-9))
    return lower + width * np.arange(count + 1)


def bin_centres(edges: ArrayLike) -> FloatArray:
    """Arithmetic midpoints of consecutive edges."""
    e = np.asarray(edges, dtype=np.float64)
    return 0.5 * (e[:-1] + e[1:])


def bin_index(keys: ArrayLike, edges: ArrayLike) -> NDArray[np.intp]:
    """Index of the bin ``[edges[i], edges[i+1])`` holding each key; -1 outside/NaN.

    The last bin is closed on the right.
    """
    k = np.asarray(keys, dtype=np.float64)
    e = np.asarray(edges, dtype=np.float64)
    idx = np.searchsorted(e, k, side="right") - 1
    idx[k == e[-1]] = e.size - 2
    idx[(k < e[0]) | (k > e[-1]) | ~np.isfinite(k)] = -1
    return idx


def binned_mean(
    values: ArrayLike,
    keys: ArrayLike,
    edges: ArrayLike,
    min_count: int = 1,
    weights_mask: ArrayLike | None = None,
) -> tuple[FloatArray, NDArray[np.int64], FloatArray]:
    """Mean of ``values`` grouped by the bin of ``keys``.

    Returns ``(mean, count, key_mean)`` per bin: the mean value, the number of
    contributing samples and the mean key inside the bin. Bins with fewer than
    ``min_count`` samples give NaN for ``mean`` and ``key_mean`` (``count`` is kept).
    Samples where ``weights_mask`` is false or the value is not finite are ignored.
    """
    v = np.asarray(values, dtype=np.float64)
    k = np.asarray(keys, dtype=np.float64)
    nb = np.asarray(edges).size - 1
    idx = bin_index(k, edges)
    ok = (idx >= 0) & np.isfinite(v)
    if weights_mask is not None:
        ok &= np.asarray(weights_mask, dtype=bool)
    count = np.bincount(idx[ok], minlength=nb).astype(np.int64)
    total = np.bincount(idx[ok], weights=v[ok], minlength=nb)
    ktotal = np.bincount(idx[ok], weights=k[ok], minlength=nb)
    mean = np.full(nb, np.nan)
    kmean = np.full(nb, np.nan)
    good = count >= max(int(min_count), 1)
    mean[good] = total[good] / count[good]
    kmean[good] = ktotal[good] / count[good]
    return mean, count, kmean


def binned_rms(
    rms: ArrayLike, keys: ArrayLike, edges: ArrayLike, min_count: int = 1
) -> tuple[FloatArray, NDArray[np.int64]]:
    """Combine window RMS values per bin: ``sqrt(mean(rms_k**2))`` over the windows in a bin.

    This is the RMS of all the (mean-removed) samples of those windows, i.e. the
    energy-preserving average. Returns ``(rms, window count)``; empty bins give NaN.
    """
    r = np.asarray(rms, dtype=np.float64)
    ms, count, _ = binned_mean(r * r, keys, edges, min_count=min_count)
    return np.sqrt(ms), count


# ---------------------------------------------------------------- spectra
def welch_psd(
    x: ArrayLike, fs: float, nperseg: int, overlap: float = 0.5, window: str = "hann"
) -> tuple[FloatArray, FloatArray]:
    """One-sided Welch power spectral density [units**2 Hz-1].

    Segments of ``nperseg`` samples overlapping by ``overlap`` (fraction), each
    mean-removed and tapered with ``window``; density scaling, so that the integral
    over frequency equals the variance of ``x``. Returns ``(frequency [Hz], psd)``.
    """
    a = np.asarray(x, dtype=np.float64)
    if a.size < nperseg:
        raise ValueError(f"signal of {a.size} samples is shorter than one Welch segment ({nperseg})")
    noverlap = int(round(overlap * nperseg))
    import scipy.signal  # imported on use: the rig_index job needs no spectra

    f, p = scipy.signal.welch(
        a, fs=fs, window=window, nperseg=nperseg, noverlap=noverlap, detrend="constant", scaling="density"
    )
    return f.astype(np.float64), p.astype(np.float64)


def stft_power_db(
    x: ArrayLike,
    fs: float,
    nperseg: int,
    hop: int,
    window: str = "hann",
    max_frequency: float | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Short-time power spectral density in dB re 1 unit**2 Hz-1.

    Segments of ``nperseg`` samples every ``hop`` samples, mean-removed, tapered with
    ``window``, density-scaled (``scipy.signal.spectrogram``). Returns
    ``(frequency [Hz], segment centre time [s from the first sample], 10 log10(PSD))``
    with frequencies above ``max_frequency`` dropped. A floor of 1e-30 avoids -inf.
    """
    a = np.asarray(x, dtype=np.float64)
    if a.size < nperseg:
        raise ValueError(f"signal of {a.size} samples is shorter than one STFT segment ({nperseg})")
    noverlap = max(nperseg - int(hop), 0)
    import scipy.signal

    f, t, s = scipy.signal.spectrogram(
        a,
        fs=fs,
        window=window,
        nperseg=nperseg,
        noverlap=noverlap,
        detrend="constant",
        scaling="density",
        mode="psd",
    )
    if max_frequency is not None:
        keep = f <= max_frequency
        f, s = f[keep], s[keep]
    return f.astype(np.float64), t.astype(np.float64), 10.0 * np.log10(np.maximum(s, 1e-30))


# ---------------------------------------------------------------- events
def brake_onset_index(normal_force: ArrayLike, threshold: float) -> int | None:
    """First sample where the clamp force reaches ``threshold`` [N], or None."""
    f = np.asarray(normal_force)
    hits = np.flatnonzero(f >= threshold)
    return int(hits[0]) if hits.size else None
