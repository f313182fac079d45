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
