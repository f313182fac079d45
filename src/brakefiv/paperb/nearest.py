"""Compiled nearest-line distance of the forensics searches (:mod:`brakefiv.paperb.forensics`).

The line-model searches compare every printed value with every line of every parameter
pair of a grid (tens of thousands of pairs, 10-30 lines each, dozens of values, and the
whole search again for each chance-baseline draw). In numpy that is one
``|t - lines|.min()`` temporary of grid x values x lines elements per call; this loop
computes the same minimum without the temporary. Subtraction, absolute value and the
minimum of exact values do not depend on the order of evaluation, so the distances are
bit-identical to numpy's (tested against it, NaN included).
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["nearest_distance", "nearest_distance_sorted", "sorted_match_counts"]


@numba.njit(cache=True)
def nearest_distance(targets: np.ndarray, lines: np.ndarray) -> np.ndarray:
    """``out[g, t] = min_l |targets[t] - lines[g, l]|`` as numpy's ``np.abs(...).min(-1)``.

    ``targets`` (T,) and ``lines`` (G, L) float64, L >= 1; NaN in a pair's operands gives NaN
    (as ``np.min`` propagates it); ``inf - inf`` never occurs for finite targets."""
    g_n, l_n = lines.shape
    t_n = targets.shape[0]
    out = np.empty((g_n, t_n))
    for g in range(g_n):
        for t in range(t_n):
            x = targets[t]
            best = abs(x - lines[g, 0])
            for j in range(1, l_n):
                d = abs(x - lines[g, j])
                if d < best or d != d:
                    best = d
                if best != best:
                    break
            out[g, t] = best
    return out


@numba.njit(cache=True)
def nearest_distance_sorted(targets: np.ndarray, lines: np.ndarray) -> np.ndarray:
    """:func:`nearest_distance` for ``lines`` sorted ascending along each row (no NaN; +-inf
    allowed): a binary search per target, ``O(T log L)`` instead of ``O(T L)`` per row.

    The nearest line of a sorted row is one of the two around the target's insertion point,
    so the minimum is over the same exact differences: the distances are bit-identical to
    :func:`nearest_distance` on the same lines (tested)."""
    g_n, l_n = lines.shape
    t_n = targets.shape[0]
    out = np.empty((g_n, t_n))
    for g in range(g_n):
        for t in range(t_n):
            x = targets[t]
            lo, hi = 0, l_n
            while lo < hi:
                mid = (lo + hi) // 2
                if lines[g, mid] < x:
                    lo = mid + 1
                else:
                    hi = mid
            best = np.inf
            if lo < l_n:
                best = abs(x - lines[g, lo])
            if lo > 0:
                d = abs(x - lines[g, lo - 1])
                if d < best:
                    best = d
            out[g, t] = best
    return out


@numba.njit(cache=True)
def sorted_match_counts(
    targets: np.ndarray, exact: np.ndarray, lines: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per row of ``lines`` (sorted ascending): how many ``targets`` are at distance 0 from a
    line and ``exact``, and how many within 1 (the counts of
    :func:`brakefiv.paperb.forensics.match_counts` from :func:`nearest_distance_sorted`'s
    distances, without the (rows x targets) distance array)."""
    g_n, l_n = lines.shape
    t_n = targets.shape[0]
    rep = np.zeros(g_n, dtype=np.int64)
    near = np.zeros(g_n, dtype=np.int64)
    for g in range(g_n):
        r = 0
        w = 0
        for t in range(t_n):
            x = targets[t]
            lo, hi = 0, l_n
            while lo < hi:
                mid = (lo + hi) // 2
                if lines[g, mid] < x:
                    lo = mid + 1
                else:
                    hi = mid
            best = np.inf
            if lo < l_n:
                best = abs(x - lines[g, lo])
            if lo > 0:
                d = abs(x - lines[g, lo - 1])
                if d < best:
                    best = d
            if best == 0.0 and exact[t]:
                r += 1
            if best <= 1.0:
                w += 1
        rep[g] = r
        near[g] = w
    return rep, near
