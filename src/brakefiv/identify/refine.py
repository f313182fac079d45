"""Gradient least-squares polishing of a GA result (beyond paper A).

:func:`refine` starts ``scipy.optimize.least_squares`` (trust-region reflective,
inside the same bounds as the GA) from the GA's best individual and returns the
local optimum with the Gauss-Newton covariance ``s^2 (J^T J)^-1``,
``s^2 = SSR / (n - k)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.identify.models import FrictionModel

__all__ = ["RefineResult", "fit_ls", "order_ok", "refine", "residuals_fn"]

Array = NDArray[np.float64]


@dataclass
class RefineResult:
    """Polished parameters, SSR, covariance, standard errors and correlation."""

    params: Array
    ssr: float
    cov: Array
    se: Array
    corr: Array
    nfev: int
    success: bool
    order_ok: bool

    def to_dict(self, model: FrictionModel) -> dict[str, Any]:
        return {
            "params": model.as_dict(self.params),
            "ssr": float(self.ssr),
            "se": model.as_dict(self.se),
            "correlation": {
                a: {b: float(self.corr[i, j]) for j, b in enumerate(model.params)}
                for i, a in enumerate(model.params)
            },
            "nfev": int(self.nfev),
            "success": bool(self.success),
            "order_constraints_hold": bool(self.order_ok),
        }


def _interior(x0: Array, lo: Array, hi: Array) -> Array:
    eps = 1e-9 * (hi - lo)
    return np.clip(x0, lo + eps, hi - eps)


def residuals_fn(model: FrictionModel, v: Array, mu: Array):
    """Residual vector ``mu_model(theta, v) - mu`` as a function of ``theta``."""

    def f(theta: Array) -> Array:
        return model(theta, v) - mu

    return f


def fit_ls(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    x0: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
    fixed: dict[int, float] | None = None,
    max_nfev: int | None = None,
) -> tuple[Array, float, Any]:
    """Least-squares fit from ``x0`` within ``bounds``.

    Parameters
    ----------
    model
        friction law.
    v, mu
        sliding speed [m s-1] and friction coefficient [1] (or force [N]).
    x0
        start, in the law's parameter order and units.
    bounds
        ``(lo, hi)`` search box.
    fixed
        parameters pinned by index (profile likelihood).
    max_nfev
        evaluation limit of ``least_squares`` (``None``: scipy's default).

    Returns
    -------
    ``(theta, ssr, scipy_result)``; ``scipy_result.status > 0`` means converged.
    """
    from scipy.optimize import least_squares

    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)
    x0 = np.asarray(x0, dtype=float)
    fixed = fixed or {}
    free = np.array([i for i in range(model.k) if i not in fixed], dtype=int)
    full = x0.copy()
    for i, val in fixed.items():
        full[i] = val

    def res(z: Array) -> Array:
        th = full.copy()
        th[free] = z
        return model(th, v) - mu

    sol = least_squares(
        res,
        _interior(x0[free], lo[free], hi[free]),
        bounds=(lo[free], hi[free]),
        method="trf",
        x_scale="jac",
        max_nfev=max_nfev,
    )
    th = full.copy()
    th[free] = sol.x
    r = sol.fun
    return th, float(r @ r), sol


def order_ok(model: FrictionModel, theta: ArrayLike) -> bool:
    th = np.asarray(theta, dtype=float)
    return all(th[model.index(g)] > th[model.index(le)] for g, le in model.greater)


def refine(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    x0: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
) -> RefineResult:
    """Polish ``x0`` (GA best) with ``least_squares``; never returns a worse SSR than ``x0``.

    Parameters
    ----------
    model
        friction law.
    v, mu
        sliding speed [m s-1] and friction coefficient [1] (or force [N]).
    x0
        start (GA best).
    bounds
        ``(lo, hi)`` search box.

    Returns
    -------
    :class:`RefineResult` with parameters, SSR [unit of mu squared], Gauss-Newton
    covariance, standard errors and correlations.
    """
    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    th, s, sol = fit_ls(model, v, mu, x0, bounds)
    r0 = model(x0, v) - mu
    s0 = float(r0 @ r0)
    if s0 < s:  # least_squares went nowhere useful: keep the start
        th, s = x0.copy(), s0
    jac = sol.jac
    n, k = v.size, model.k
    s2 = s / max(n - k, 1)
    cov = s2 * np.linalg.pinv(jac.T @ jac)
    se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(se, se)
    corr = np.where(np.isfinite(corr), corr, np.nan)
    return RefineResult(
        params=th,
        ssr=s,
        cov=cov,
        se=se,
        corr=corr,
        nfev=int(sol.nfev),
        success=bool(sol.success),
        order_ok=order_ok(model, th),
    )
