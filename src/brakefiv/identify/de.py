"""Comparison with ``scipy.optimize.differential_evolution`` (beyond paper A).

Same data, same SSR objective (paper A eq. 3) and the same search box as the GA.
The order constraint ``mu_s > mu_k`` is not imposed on DE (with paper A's bounds
it holds by construction of the box up to the shared point 0.5).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from brakefiv.identify.models import FrictionModel

__all__ = ["run_de"]


def run_de(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
    seed: int,
    maxiter: int = 1000,
    popsize: int = 25,
    tol: float = 1e-10,
    vectorized: bool = True,
) -> dict[str, Any]:
    """Run DE (``polish=False``) and return params, SSR, evaluations, iterations and wall time [s].

    ``evaluations`` counts SSR evaluations of single parameter vectors (scipy's
    ``nfev`` counts calls, one per generation when vectorised).

    ``wall_time_s`` is measured here for the docs and logs; it is not reproducible and
    must not be written into cached outputs.
    """
    from scipy.optimize import differential_evolution

    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)

    count = [0]
    if vectorized:

        def f(x: np.ndarray) -> np.ndarray | float:
            pop = np.atleast_2d(x.T)
            count[0] += pop.shape[0]
            r = model(pop, v) - mu
            s = np.sum(r * r, axis=1)
            return s if x.ndim > 1 else float(s[0])

    else:

        def f(x: np.ndarray) -> np.ndarray | float:
            count[0] += 1
            r = model(x, v) - mu
            return float(r @ r)

    t0 = time.perf_counter()
    res = differential_evolution(
        f,
        list(zip(lo, hi, strict=True)),
        seed=int(seed),
        maxiter=maxiter,
        popsize=popsize,
        tol=tol,
        polish=False,
        vectorized=vectorized,
        updating="deferred" if vectorized else "immediate",
    )
    wall = time.perf_counter() - t0
    return {
        "params": model.as_dict(res.x),
        "ssr": float(res.fun),
        "evaluations": int(count[0]),
        "scipy_nfev": int(res.nfev),
        "iterations": int(res.nit),
        "success": bool(res.success),
        "message": str(res.message),
        "wall_time_s": wall,
    }
