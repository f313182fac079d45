"""Near-duplicate runs: two files of one condition that hold the same measurement.

A run copied under a second name, shifted in time, cut, rescaled or with a few samples edited
has other bytes and another sample digest than its original, but it carries the same sensor
noise. Two genuine runs of one condition may share everything else: the frequency of their
squeal, even its drift, or the period of their stick-slip. So the test has two steps:

1. *Where would they match?* The *innovations* of ``acc_tangential`` (what a linear predictor
   cannot predict from the past: the noise, and impulses such as the slips of stick-slip)
   are cross-correlated over every lag (:func:`best_match`). A copy peaks at its shift with
   the fraction of the samples it shares; genuine runs peak wherever their deterministic parts
   line up, which is why the peak alone decides nothing.
2. *Do they share their noise there?* At that lag one record is fitted to the other by a
   scale and an offset (:func:`shared_noise`): for a copy the residual of most samples is at
   the resolution of the stored values (a converter step, or float rounding); for genuine
   runs it is their sensor noise, which no deterministic agreement removes. The other
   vibration channels are checked the same way.
"""

from __future__ import annotations

import numpy as np

__all__ = ["AR_ORDER", "best_match", "fingerprint", "innovations", "matches", "predictor", "shared_noise"]

AR_ORDER = 24
"""Order of the linear predictor (removes up to 12 tones and the colour of the noise)."""

CLIP = 5.0
"""Innovations are clipped at this many robust standard deviations."""

FIT_SAMPLES = 1 << 15
"""Samples (the middle of the record) the predictor is fitted on."""


def predictor(x: np.ndarray, order: int = AR_ORDER) -> np.ndarray:
    """Coefficients of an autoregressive predictor of ``x``: least squares (normal equations of
    the covariance method) on at most :data:`FIT_SAMPLES` samples of its middle; empty for a
    record too short to fit one."""
    x = np.asarray(x, dtype=np.float64)
    x = x - np.mean(x)
    if x.size <= 4 * order:
        return np.zeros(0)
    m = min(x.size, FIT_SAMPLES)
    seg = x[(x.size - m) // 2 : (x.size - m) // 2 + m]
    lagged = np.lib.stride_tricks.sliding_window_view(seg, order + 1)[:, ::-1]
    a, y = np.ascontiguousarray(lagged[:, 1:]), lagged[:, 0].copy()
    # einsum, not BLAS: a threaded BLAS on a busy machine can take seconds for this small product
    gram = np.einsum("ti,tj->ij", a, a)
    ridge = 1e-10 * float(np.trace(gram)) / order
    return np.linalg.solve(gram + ridge * np.eye(order), np.einsum("ti,t->i", a, y))


def innovations(x: np.ndarray, coef: np.ndarray | None = None) -> np.ndarray:
    """The prediction errors of ``x`` under the predictor ``coef`` (fitted to ``x`` if None),
    scaled to unit robust standard deviation and clipped at :data:`CLIP` (float32). Runs
    compared with one another use one predictor, so that a copy has exactly the innovations
    of its original."""
    x = np.asarray(x, dtype=np.float64)
    x = x - np.mean(x)
    if coef is None:
        coef = predictor(x)
    # the prediction error filter is a finite impulse response: e[t] = x[t] - sum_i a_i x[t - i]
    e = np.convolve(x, np.concatenate(([1.0], -coef)))[: x.size] if coef.size else x.copy()
    e[: coef.size] = 0.0
    # a robust scale, and outliers clipped: a junction of two records or an edited sample gives
    # one huge prediction error that must not outweigh the noise the records share
    sd = 1.4826 * float(np.median(np.abs(e[coef.size :]))) if e.size > coef.size else 0.0
    if sd <= 0:
        return np.zeros(x.size, dtype=np.float32)
    return np.clip(e / sd, -CLIP, CLIP).astype(np.float32)


def fingerprint(x: np.ndarray, coef: np.ndarray | None = None) -> np.ndarray:
    """The fingerprint of one run's channel: its :func:`innovations` under ``coef``."""
    return innovations(x, coef)


BLOCK = 16
"""The lag search runs on sums of this many innovations (a 16 x shorter transform), then at full
resolution around the best coarse lag."""


def _correlation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``sum a[i] b[i + lag]`` for every lag, via FFT (lags ``0, 1, ..., -2, -1`` in order)."""
    n = a.size + b.size - 1
    size = 1 << (n - 1).bit_length()
    return np.fft.irfft(np.conj(np.fft.rfft(a, size)) * np.fft.rfft(b, size), size)


CANDIDATES = 5
"""Coarse lags examined (the strongest peaks of the block correlation): a stick-slip or squeal
period gives genuine runs peaks of their own, which must not hide a copy's lag."""


def matches(a: np.ndarray, b: np.ndarray, count: int = CANDIDATES) -> list[tuple[float, int]]:
    """``[(correlation, lag)]`` at the ``count`` strongest peaks of the normalised
    cross-correlation of two fingerprints, ``sum a[i] b[i + lag] / sqrt(sum a^2 sum b^2)``
    (1 for identical records, the shared fraction of the samples for a shifted or cut copy),
    strongest first.

    The peaks are found on block sums of :data:`BLOCK` innovations (white noise stays white, and
    a copy's blocks still correlate by at least half at the nearest block lag), then refined
    over the lags within one block of each.
    """
    a64, b64 = a.astype(np.float64), b.astype(np.float64)
    norm = float(np.sqrt(np.sum(a64 * a64) * np.sum(b64 * b64)))
    if norm == 0 or min(a.size, b.size) < 4 * BLOCK:
        return [(0.0, 0)]
    ka, kb = a.size // BLOCK, b.size // BLOCK
    sa = a64[: ka * BLOCK].reshape(ka, BLOCK).sum(axis=1)
    sb = b64[: kb * BLOCK].reshape(kb, BLOCK).sum(axis=1)
    cc = np.abs(_correlation(sa, sb))
    out = []
    for i in np.argsort(cc)[::-1][:count]:
        coarse = int(i) if i <= kb else int(i) - cc.size
        best = (0.0, 0)
        for lag in range(coarse * BLOCK - BLOCK, coarse * BLOCK + BLOCK + 1):
            xa, xb = _overlap(a64, b64, lag)
            if xa.size:
                rho = float(np.sum(xa * xb)) / norm
                if abs(rho) > abs(best[0]):
                    best = (rho, lag)
        out.append(best)
    return sorted(set(out), key=lambda m: -abs(m[0]))


def best_match(a: np.ndarray, b: np.ndarray) -> tuple[float, int]:
    """``(correlation, lag)`` of the strongest of :func:`matches`."""
    return matches(a, b)[0]


def _overlap(a: np.ndarray, b: np.ndarray, lag: int) -> tuple[np.ndarray, np.ndarray]:
    if lag >= 0:
        sa, sb = a[: max(b.size - lag, 0)], b[lag : lag + a.size]
    else:
        sa, sb = a[-lag : -lag + b.size], b[: a.size + lag]
    k = min(sa.size, sb.size)
    return np.asarray(sa[:k], dtype=np.float64), np.asarray(sb[:k], dtype=np.float64)


def shared_noise(a: np.ndarray, b: np.ndarray, lag: int) -> tuple[float, float]:
    """``(shared fraction, overlap fraction)`` of two records of one channel at ``lag``
    (``a[i]`` against ``b[i + lag]``): the fraction of the overlapping samples where ``b``
    equals ``s a + c`` (least squares) within the resolution of the stored values (half the
    smaller converter step, and never below 1e-6 of the RMS: float rounding), and the overlap
    as a fraction of the shorter record. A copy shares nearly every sample, genuine runs
    almost none (their noise differs by more than one step)."""
    sa, sb = _overlap(a, b, lag)
    if sa.size < 64:
        return 0.0, 0.0
    design = np.stack([sa, np.ones_like(sa)], axis=1)
    (scale, offset), *_ = np.linalg.lstsq(design, sb, rcond=None)
    resid = np.abs(sb - (scale * sa + offset))
    steps = [float(np.min(np.diff(np.unique(x)))) for x in (sa, sb) if np.unique(x).size > 1]
    rms = float(np.sqrt(np.mean(sb * sb)))
    tol = max(0.5 * min(steps, default=0.0), 1e-6 * rms)
    return float(np.mean(resid <= tol)), sa.size / min(a.size, b.size)
