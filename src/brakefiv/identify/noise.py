"""The noise of a friction record, estimated without a friction law, and the adequacy tests.

Friction records are time series: the noise of neighbouring samples is correlated (AR(1) in
file order is a common and often good description), and a test that assumes white noise
rejects the right law on such a record. Everything here is therefore done against a noise model
estimated from the data alone, before any law is fitted, so that every candidate law meets the
same noise:

1. **Saturated model** (:func:`groups`). With replicate velocities (most points share their
   velocity with others: constant-speed set-points) the saturated model is the mean of each
   velocity; otherwise the record is cut into velocity bins (never across ``v = 0``, where
   Coulomb friction jumps; about ``2 sqrt(n)`` bins of at least 6 points) and the saturated model
   is a straight line in each bin ("binned means and slopes").
2. **Noise** (:func:`noise_model`). The deviations of the data from the saturated model are noise
   plus the saturated model's own small curvature error. Their lag-1 autocorrelation over
   consecutive samples (within a run: a ``run`` column or contiguous file order) is the AR(1)
   coefficient ``phi`` (clipped to [0, 0.99]); neither the misfit of a law nor the shape of the
   friction curve enters it.
3. **Whitening**: ``w_t = (r_t - phi r_{t-1}) / sqrt(1 - phi^2)`` within each run (Prais-Winsten;
   the first sample of a run unchanged), so that ``sum w^2`` is the generalised least-squares
   objective and whitened residuals of the right law are white. Every fit, likelihood ratio and
   profile interval of :mod:`brakefiv.identify.select` uses it.
4. **Lack-of-fit F-test** (:func:`lack_of_fit`): the whitened residual sum of squares of a law
   against that of the saturated model, ``F = ((S_law - S_sat) / (p_sat - k)) / (S_sat / (n - p_sat))``.
5. **Runs test** (:func:`runs_test`) on the signs of the whitened residuals ordered by velocity
   (Wald-Wolfowitz, one-sided: too few runs = residuals that keep their sign over a velocity
   range). On raw residuals of AR(1) noise a runs test in time order rejects every law (the
   noise itself has long runs); whitened residuals of the right law are white in any order.

A record with a single monotone pass (a stop: velocity falls with time) cannot separate slow
noise from a smooth misfit: both vary slowly in time and in velocity; the estimated ``phi`` then
absorbs part of a misfit and the tests lose power (not validity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Groups", "NoiseModel", "groups", "lack_of_fit", "noise_model", "runs_test"]

Array = NDArray[np.float64]

PRECISION = 1e-9
"""Residuals below this fraction of the data's scale are numerical (a noise-free record)."""
MIN_BIN = 6
"""Fewest points of a velocity bin of the saturated model (before refinement)."""
MAX_GROUPS = 400
"""Most velocity bins of a refined saturated model."""
MIN_REFINED = 3
"""Fewest points of a refined bin (a line through 3 points leaves one degree of freedom)."""
REFINE_ALPHA = 1e-4
"""Bins are halved while the F-test of the halving is significant at this level (strict: a
refinement chosen on the same data lowers the saturated sum of squares and would inflate the
lack-of-fit statistic; only a curvature error far above the noise refines)."""
MAX_PHI = 0.99


@dataclass(frozen=True)
class Groups:
    """The saturated model: ``index`` (group of each point), ``slope`` (a line per group, else a mean)."""

    kind: str  # "replicates" or "bins"
    index: NDArray[np.int64]
    slope: NDArray[np.bool_]

    @property
    def n_groups(self) -> int:
        return int(self.slope.size)

    @property
    def p(self) -> int:
        """Parameters of the saturated model."""
        return int(self.slope.size + self.slope.sum())


def groups(v: ArrayLike, max_bins: int | None = None, min_bin: int | None = None) -> Groups:
    """Replicate velocities, or velocity bins (never across ``v = 0``; at least ``min_bin`` points,
    default :data:`MIN_BIN`) with a line in each."""
    v = np.asarray(v, dtype=float)
    n = v.size
    uniq, inv, counts = np.unique(v, return_inverse=True, return_counts=True)
    if uniq.size <= n / 3 and np.mean(counts[inv] >= 2) >= 0.9:
        return Groups("replicates", inv.astype(np.int64), np.zeros(uniq.size, dtype=bool))
    total = max_bins or int(np.clip(round(2.0 * math.sqrt(n)), 4, 100))
    index = np.empty(n, dtype=np.int64)
    slope: list[bool] = []
    g0 = 0
    for side in (v < 0, v == 0, v > 0):
        m = int(side.sum())
        if m == 0:
            continue
        if not side[side].size or np.all(v[side] == 0):
            index[side] = g0
            slope.append(False)
            g0 += 1
            continue
        nb = int(max(1, min(round(total * m / n), m // (min_bin or MIN_BIN))))
        pos = np.flatnonzero(side)
        order = pos[np.argsort(v[pos], kind="stable")]
        b = (np.arange(m) * nb) // m
        index[order] = g0 + b
        for j in range(nb):
            vv = v[order[b == j]]
            slope.append(bool(vv.size >= 3 and np.ptp(vv) > 0))
        g0 += nb
    return Groups("bins", index, np.array(slope, dtype=bool))


def _design(v: Array, g: Groups):
    """Sparse design of the saturated model (per group an intercept, and a centred slope)."""
    from scipy import sparse

    n = v.size
    cols = np.cumsum(np.concatenate([[0], 1 + g.slope.astype(int)]))[:-1]
    centre = np.bincount(g.index, weights=v, minlength=g.n_groups) / np.maximum(
        np.bincount(g.index, minlength=g.n_groups), 1
    )
    scale = np.maximum(np.abs(v).max(), 1e-300)
    rows = [np.arange(n)]
    cidx = [cols[g.index]]
    vals = [np.ones(n)]
    s = g.slope[g.index]
    rows.append(np.flatnonzero(s))
    cidx.append(cols[g.index[s]] + 1)
    vals.append((v[s] - centre[g.index[s]]) / scale)
    return sparse.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cidx))), shape=(n, g.p)
    )


@dataclass(frozen=True)
class NoiseModel:
    """AR(1) noise of a record (:func:`noise_model`) and its saturated fit."""

    phi: float
    sigma: float
    starts: NDArray[np.bool_]  # first sample of each contiguous run
    groups: Groups
    ss_sat: float  # whitened residual sum of squares of the saturated model
    n: int
    pairs: int
    floor: float = 0.0  # sums of squares below this are numerical (PRECISION at the data's scale)

    def whiten(self, r: ArrayLike) -> Array:
        """Prais-Winsten whitening of residuals ``r`` (last axis in file order)."""
        r = np.asarray(r, dtype=float)
        if self.phi == 0.0:
            return r
        c = math.sqrt(1.0 - self.phi * self.phi)
        w = np.empty_like(r)
        w[..., 1:] = (r[..., 1:] - self.phi * r[..., :-1]) / c
        w[..., self.starts] = r[..., self.starts]
        return w

    def correlation_factor(self, d: ArrayLike) -> float:
        """``d' R d / d' d`` for the AR(1) correlation ``R`` within runs: how much the noise's
        correlation inflates the variance of the projection of the noise on ``d``."""
        d = np.asarray(d, dtype=float)
        dd = float(d @ d)
        if self.phi == 0.0 or dd == 0.0:
            return 1.0
        wd = self.whiten(d)
        return dd / max(float(wd @ wd), 1e-300)

    def to_dict(self) -> dict[str, Any]:
        return {
            "model": "AR(1) in file order within runs, estimated from the saturated model's deviations",
            "phi": self.phi,
            "sigma": self.sigma,
            "saturated": {
                "kind": self.groups.kind,
                "groups": self.groups.n_groups,
                "parameters": self.groups.p,
            },
            "consecutive_pairs": self.pairs,
            "n": self.n,
        }


def run_starts(n: int, runs: ArrayLike | None) -> NDArray[np.bool_]:
    """True at the first sample of each contiguous run (file order)."""
    s = np.zeros(n, dtype=bool)
    if n:
        s[0] = True
    if runs is not None and n > 1:
        r = np.asarray(runs)
        s[1:] |= r[1:] != r[:-1]
    return s


def _ar_filter_py(x: Array, phi: float) -> Array:
    """``f_t = x_t + phi f_{t-1}`` along the first axis of a 2-D array (``f_0 = x_0``)."""
    f = x.copy()
    for t in range(1, f.shape[0]):
        for j in range(f.shape[1]):
            f[t, j] += phi * f[t - 1, j]
    return f


try:
    import numba

    _ar_filter = numba.njit(cache=True)(_ar_filter_py)
except ImportError:  # pragma: no cover
    _ar_filter = _ar_filter_py


def _corr_apply(x: Array, phi: float, starts: NDArray[np.bool_]) -> Array:
    """``R x`` for the AR(1) correlation ``R_ts = phi^|t - s|`` within each run (columns of 2-D ``x``)."""
    out = np.empty_like(x)
    edges = np.append(np.flatnonzero(starts), x.shape[0])
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        seg = np.ascontiguousarray(x[a:b])
        back = np.ascontiguousarray(seg[::-1])
        out[a:b] = _ar_filter(seg, phi) + _ar_filter(back, phi)[::-1] - seg
    return out


def _lag_operator(starts: NDArray[np.bool_]):
    """Sparse ``P_s = (P + P')/2``, ``P`` the lag by one sample within runs."""
    from scipy import sparse

    n = starts.size
    pair = (~starts[1:]).astype(float) * 0.5
    return sparse.diags([pair, pair], [-1, 1], shape=(n, n), format="csr")


def _ar1_unbiased(x, d: Array, starts: NDArray[np.bool_]) -> float:
    """AR(1) coefficient of the noise from the saturated model's deviations ``d``.

    The lag-1 ratio ``rho = d' P_s d / d' d`` of deviations from a fitted model is biased low
    (each bin's line takes up part of the noise: a short bin of one visit loses much of its
    correlation). Its expectation under AR(1) noise of coefficient ``phi`` is, for the
    residual-maker ``M = I - H`` of the saturated design ``X``,
    ``g(phi) = tr(M P_s M R) / tr(M R)``; ``phi`` solves ``g(phi) = rho`` (clipped to [0, 0.99]).
    """
    dd = float(d @ d)
    if dd <= 0 or np.all(starts):
        return 0.0
    lag = _lag_operator(starts)
    # pairs with a gross deviation (a jump no bin line follows, e.g. tanh(beta v) rising within one
    # sample) would dominate the sums; they are left out (both members within 4 robust sigmas)
    mad = 1.4826 * float(np.median(np.abs(d - np.median(d))))
    keep = (np.abs(d) <= 4.0 * mad) if mad > 0 else np.ones(d.size, dtype=bool)
    dk = np.where(keep, d, 0.0)
    dd = float(dk @ dk)
    if dd <= 0:
        return 0.0
    rho = float(dk @ (lag @ dk)) / dd
    xd = x.toarray()
    xt = x.T.tocsr()
    pxt = (lag @ x).T.tocsr()
    gram = np.linalg.pinv(xt @ xd)
    c = pxt @ xd
    n, pairs = xd.shape[0], int((~starts[1:]).sum())

    def g(phi: float) -> float:
        rx = _corr_apply(xd, phi, starts)
        a = xt @ rx
        b = pxt @ rx
        num = phi * pairs - 2.0 * np.trace(gram @ b) + np.trace(gram @ c @ gram @ a)
        return float(num / (n - np.trace(gram @ a)))

    if rho <= g(0.0):
        return 0.0
    # secant steps from the raw ratio (g is smooth and increasing; 3-4 evaluations)
    a, ga = rho, g(rho)
    b = min(rho + 0.5 * max(rho - ga, 0.02), MAX_PHI)
    gb = g(b)
    for _ in range(8):
        if abs(gb - rho) < 1e-4 or gb == ga:
            break
        a, ga, b = b, gb, float(np.clip(b + (rho - gb) * (b - a) / (gb - ga), 0.0, MAX_PHI))
        gb = g(b)
    return float(np.clip(b, 0.0, MAX_PHI))


def _lstsq(x, y: Array) -> Array:
    """Least squares of a sparse design with few columns (normal equations, pseudo-inverse)."""
    xt = x.T.tocsr()
    return np.linalg.pinv((xt @ x).toarray()) @ (xt @ y)


def _gls_ss(x, y: Array, phi: float, starts: NDArray[np.bool_]) -> float:
    """Whitened residual sum of squares of the saturated design ``x`` (AR(1) ``phi`` within runs)."""
    if phi == 0.0:
        r = y - x @ _lstsq(x, y)
        return float(r @ r)
    from scipy import sparse

    c = math.sqrt(1.0 - phi * phi)
    w = sparse.diags(np.where(starts, 1.0, 1.0 / c)) - sparse.diags(np.where(starts[1:], 0.0, phi / c), -1)
    xw, yw = (w @ x).tocsr(), w @ y
    r = yw - xw @ _lstsq(xw, yw)
    return float(r @ r)


def noise_model(v: ArrayLike, y: ArrayLike, runs: ArrayLike | None = None) -> NoiseModel:
    """The AR(1) noise of ``(v, y)`` in file order from the saturated model (module docstring).

    The bins are halved while the halving explains significantly more (F-test at
    :data:`REFINE_ALPHA` on the whitened sums of squares with the current ``phi``): a curved,
    nearly noise-free record needs narrow bins, or their curvature error would pose as noise;
    correlated noise alone does not refine them (it is whitened first).
    """
    from scipy.stats import f as f_dist

    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    n = v.size
    starts = run_starts(n, runs)
    g = groups(v)
    x = _design(v, g)
    d = y - x @ _lstsq(x, y)
    phi = _ar1_unbiased(x, d, starts)
    while g.kind == "bins":
        g2 = groups(v, max_bins=2 * g.n_groups, min_bin=MIN_REFINED)
        if g2.p <= g.p or n - g2.p < 10 or g2.n_groups > MAX_GROUPS:
            break
        x2 = _design(v, g2)
        ss, ss2 = _gls_ss(x, y, phi, starts), _gls_ss(x2, y, phi, starts)
        stat = ((ss - ss2) / (g2.p - g.p)) / max(ss2 / (n - g2.p), 1e-300)
        if f_dist.sf(stat, g2.p - g.p, n - g2.p) >= REFINE_ALPHA:
            break
        g, x = g2, x2
        d = y - x @ _lstsq(x, y)
        phi = _ar1_unbiased(x, d, starts)
    pair = ~starts[1:]
    ss = _gls_ss(x, y, phi, starts)
    sigma = math.sqrt(ss / max(n - g.p, 1))
    floor = n * (PRECISION * float(np.max(np.abs(y)))) ** 2 if n else 0.0
    return NoiseModel(phi, sigma, starts, g, ss, n, int(pair.sum()), floor)


def lack_of_fit(nm: NoiseModel, ss_law: float, k: int) -> dict[str, Any]:
    """Lack-of-fit F-test of a law with ``k`` free parameters and whitened SSR ``ss_law``."""
    from scipy.stats import f as f_dist

    df1, df2 = nm.groups.p - k, nm.n - nm.groups.p
    if df1 < 1 or df2 < 1:
        return {"checked": False, "reason": f"{nm.groups.n_groups} velocity groups for {k} parameters"}
    # a noise-free record: both sums at machine precision; compare them above the numerical floor
    sat, law = nm.ss_sat + nm.floor, ss_law + nm.floor
    stat = max((law - sat) / df1, 0.0) / (sat / df2)
    return {
        "checked": True,
        "F": float(stat),
        "df": [int(df1), int(df2)],
        "p": float(f_dist.sf(stat, df1, df2)),
    }


def runs_test(v: ArrayLike, w: ArrayLike) -> dict[str, Any]:
    """Wald-Wolfowitz runs test of the signs of whitened residuals ``w`` ordered by velocity.

    One-sided: ``p`` is the probability of as few runs or fewer under independent signs.
    """
    from scipy.stats import norm

    order = np.argsort(np.asarray(v, dtype=float), kind="stable")
    s = np.sign(np.asarray(w, dtype=float)[order])
    s = s[s != 0]
    n1, n2 = int((s > 0).sum()), int((s < 0).sum())
    n = n1 + n2
    if n1 == 0 or n2 == 0:
        return {
            "checked": n >= 10,
            "runs": 1,
            "expected": 1.0,
            "z": float("-inf"),
            "p": 0.0 if n >= 10 else 1.0,
        }
    runs = int(1 + np.count_nonzero(s[1:] != s[:-1]))
    mean = 1.0 + 2.0 * n1 * n2 / n
    var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0))
    z = (runs - mean) / math.sqrt(var) if var > 0 else 0.0
    return {"checked": n >= 10, "runs": runs, "expected": float(mean), "z": float(z), "p": float(norm.cdf(z))}
