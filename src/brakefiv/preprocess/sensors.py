"""Integrity of the vibration channels: what a broken or misconfigured sensor leaves in data.

The plausibility checks of :mod:`brakefiv.preprocess.plausibility` call these on the
vibration channels of every run of a files campaign (``acc_tangential``, ``acc_normal``,
``sound_pressure``). Each function answers one question from sensor facts, not from the
values a particular rig produces:

* :func:`saturation`: an amplifier or converter at the end of its range holds the rail
  value, so a clipped record piles many samples up at exactly its extreme (flat tops). A
  continuous signal with noise reaches its extreme in a few samples only, and the density
  of its samples falls towards the extreme; even a pure tone, whose samples crowd towards
  its peaks, holds at its top quantisation level at most about 2.4 times the samples of the
  next level down (arcsine distribution), while a clipped one holds many times more.
* :func:`held_stretches`: a live sensor's noise changes the stored value at almost every
  sample; a stretch of tens of identical consecutive samples is a drop-out (a loose
  connector, a dead channel for part of the run). For noise of one quantisation step the
  chance that 32 consecutive samples are equal is below 1e-12.
* :func:`resolution`: the number of distinct values the channel takes, and a bit of the
  converter's word that never changes (a stuck bit leaves half of the codes unused in a
  regular pattern). A channel toggling between a few codes carries quantisation, not
  vibration, whatever its RMS says.
* :func:`spectral_floor`: the median of the Welch spectrum over frequency, the broadband
  floor of a channel, insensitive to tonal peaks (squeal occupies few bins). A unit error
  scales it, like everything else in the channel; a squealing run leaves it where it was.

All take float64 arrays and return plain numbers or small records; nothing here raises.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "Resolution",
    "Saturation",
    "held_stretches",
    "quantisation_step",
    "resolution",
    "saturation",
    "spectral_floor",
]


def quantisation_step(x: np.ndarray) -> float:
    """The smallest step between distinct values of ``x`` (the converter's step for quantised
    data; a tiny number for continuous data), 0 for a constant channel."""
    u = np.unique(x)
    if u.size < 2:
        return 0.0
    return float(np.min(np.diff(u)))


@dataclass(frozen=True)
class Saturation:
    """The samples at one extreme of a channel: ``side`` (``"upper"``/``"lower"``), the
    ``value``, the ``count`` and ``fraction`` of samples held there, the number of separate
    flat tops (``stretches`` of 2 or more consecutive samples) and the ``pileup``: the count at
    the extreme over the count of the next quantisation level inside (inf if that is empty)."""

    side: str
    value: float
    count: int
    fraction: float
    stretches: int
    pileup: float


def _runs_of(mask: np.ndarray, min_length: int) -> tuple[np.ndarray, np.ndarray]:
    """Starts and lengths of the runs of True in ``mask`` that are at least ``min_length`` long."""
    m = np.concatenate(([False], mask, [False])).astype(np.int8)
    d = np.diff(m)
    starts = np.flatnonzero(d == 1)
    ends = np.flatnonzero(d == -1)
    lengths = ends - starts
    keep = lengths >= min_length
    return starts[keep], lengths[keep]


def saturation(x: np.ndarray, q: float | None = None) -> list[Saturation]:
    """The upper and lower extremes of ``x`` with the samples held there (see module doc).

    Parameters
    ----------
    x
        The channel.
    q
        Its quantisation step (:func:`quantisation_step` if None).
    """
    if x.size == 0:
        return []
    if q is None:
        q = quantisation_step(x)
    span = float(np.max(x) - np.min(x))
    if span <= 0:
        return []
    # half a step, and never below the rounding of float32 storage of the extreme
    tol = max(0.5 * q, 4 * float(np.finfo(np.float32).eps) * float(np.max(np.abs(x))))
    out = []
    for side, extreme, sign in (("upper", float(np.max(x)), 1.0), ("lower", float(np.min(x)), -1.0)):
        at = np.abs(x - extreme) <= tol
        count = int(np.count_nonzero(at))
        inner = sign * (extreme - x)  # distance from the extreme, inwards
        width = max(q, 2 * tol)
        nxt = int(np.count_nonzero((inner > tol) & (inner <= tol + width)))
        _, lengths = _runs_of(at, 2)
        out.append(
            Saturation(
                side=side,
                value=extreme,
                count=count,
                fraction=count / x.size,
                stretches=int(lengths.size),
                pileup=count / nxt if nxt else float("inf"),
            )
        )
    return out


def held_stretches(x: np.ndarray, min_samples: int, q: float | None = None) -> tuple[int, int, int, float]:
    """Stretches of at least ``min_samples`` consecutive samples at one value (within half a
    quantisation step): ``(held samples in total, number of stretches, longest, value held
    longest)``."""
    if x.size < 2:
        return 0, 0, 0, float("nan")
    if q is None:
        q = quantisation_step(x)
    tol = max(0.5 * q, 0.0)
    same = np.abs(np.diff(x)) <= tol
    # a run of k equal differences is a stretch of k + 1 samples
    starts, lengths = _runs_of(same, max(min_samples - 1, 1))
    if starts.size == 0:
        return 0, 0, 0, float("nan")
    i = int(np.argmax(lengths))
    return int(np.sum(lengths + 1)), int(starts.size), int(lengths[i] + 1), float(x[starts[i]])


@dataclass(frozen=True)
class Resolution:
    """Distinct values of a channel (``levels``), its quantisation step ``q`` (0 if the data are
    not on a grid of steps) and the converter bit that never changes, if any (``stuck_bit``;
    0 = the least significant bit of the step grid)."""

    levels: int
    q: float
    stuck_bit: int | None = None


def resolution(x: np.ndarray, max_bit: int = 15) -> Resolution:
    """Distinct values and a stuck bit of the converter word (see module doc).

    A bit ``b`` >= 1 of the step grid is stuck when the codes ``k = (x - min x) / q`` take only
    half of the residues modulo ``2^(b+1)``, a contiguous half (the unknown converter offset
    only rotates it), while the channel spans at least 4 periods of that pattern and takes at
    least twice as many distinct values as the period (a live signal then uses every residue).
    Bit 0 stuck cannot be told from a converter with twice the step (and costs only
    resolution). Data not on a grid (continuous values; float32 rounding of a calibrated step
    allowed) are not tested for stuck bits.
    """
    u = np.unique(x)
    if u.size < 2:
        return Resolution(int(u.size), 0.0)
    # the step: first from the one-step differences, then refined by least squares over codes
    # that the current estimate places without doubt (float32 storage rounds every value)
    d = np.diff(u)
    q = float(np.median(d[d <= 1.5 * np.min(d)]))
    for reach in (1e3, 1e5, np.inf):
        k = np.round((u - u[0]) / q)
        sure = (k <= reach) & (k > 0)
        if not sure.any():
            break
        q = float(np.sum(k[sure] * (u[sure] - u[0])) / np.sum(k[sure] ** 2))
    k = (u - u[0]) / q
    # on the grid within float32 rounding of the stored values (a calibrated, non-dyadic step)
    stored32 = bool(np.all(u.astype(np.float32) == u))  # values held in float32
    eps = float(np.finfo(np.float32 if stored32 else np.float64).eps)
    rounding = 4 * eps * (np.abs(u) + np.abs(u[0])) / q
    if rounding.max() > 0.25 or not np.all(np.abs(k - np.round(k)) <= 1e-3 + rounding):
        return Resolution(int(u.size), 0.0)
    codes = np.round(k).astype(np.int64)
    span = int(codes[-1])
    for b in range(1, max_bit + 1):
        m = 1 << (b + 1)
        if span < 4 * m or u.size < 2 * m:
            break
        used = np.zeros(m, dtype=bool)
        used[codes % m] = True
        if int(used.sum()) != m // 2:
            continue
        # a contiguous half (cyclically): exactly one switch from used to unused
        if int(np.count_nonzero(used & ~np.roll(used, -1))) == 1:
            return Resolution(int(u.size), q, stuck_bit=b)
    return Resolution(int(u.size), q)


def spectral_floor(x: np.ndarray, fs: float, segment: int = 1024) -> float:
    """Median over frequency of the Welch power spectral density of ``x`` [units^2 Hz^-1]
    (Hann windows of ``segment`` samples overlapping by half, each segment's mean removed),
    between 2 % and 40 % of the sampling rate (away from the mean and the anti-alias filter):
    the channel's broadband floor. NaN if ``x`` is shorter than 64 samples."""
    n = min(segment, x.size)
    if n < 64:
        return float("nan")
    frames = np.lib.stride_tricks.sliding_window_view(np.asarray(x, dtype=np.float64), n)[:: n // 2]
    frames = frames - frames.mean(axis=1, keepdims=True)
    w = np.hanning(n)
    p = np.mean(np.abs(np.fft.rfft(frames * w, axis=1)) ** 2, axis=0) / (fs * np.sum(w * w))
    p[1:-1] *= 2.0  # one-sided
    f = np.fft.rfftfreq(n, 1 / fs)
    band = (f >= 0.02 * fs) & (f <= 0.4 * fs)
    return float(np.median(p[band])) if band.any() else float("nan")
