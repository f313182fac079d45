"""Fit measures and summary statistics of the identification.

Paper A (Wang et al. 2026, sec. 3.2) reports two fit measures without printing
their formulas. Our reading (``docs/identification.md``):

* relative error ``e = 100 % * mean_i |mu_exp,i - mu_model,i| / |mu_exp,i|``
  (mean absolute relative error over the data points);
* (beyond the paper) ``e_sum = 100 % * sum_i |r_i| / sum_i |mu_exp,i|``, a relative
  error that stays finite where ``mu_exp -> 0`` (the tanh rise at ``v -> 0``);
* coefficient of determination ``R2 = 100 % * (1 - SSR / SST)`` with
  ``SST = sum_i (mu_exp,i - mean(mu_exp))^2`` and SSR of eq. (3).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["describe", "fit_measures", "r2_pct", "relative_error_pct", "relative_error_sum_pct", "ssr"]


def ssr(y: ArrayLike, yhat: ArrayLike) -> float:
    """Sum of squared residuals, paper A eq. (3) [1]."""
    r = np.asarray(y, dtype=float) - np.asarray(yhat, dtype=float)
    return float(np.sum(r * r))


def relative_error_pct(y: ArrayLike, yhat: ArrayLike) -> float:
    """Paper A's relative error ``e`` [%]: mean of ``|y - yhat| / |y|``."""
    y = np.asarray(y, dtype=float)
    yhat = np.asarray(yhat, dtype=float)
    return float(100.0 * np.mean(np.abs(y - yhat) / np.abs(y)))


def relative_error_sum_pct(y: ArrayLike, yhat: ArrayLike) -> float:
    """Aggregate relative error [%]: ``sum |y - yhat| / sum |y|`` (well conditioned near mu = 0)."""
    y = np.asarray(y, dtype=float)
    yhat = np.asarray(yhat, dtype=float)
    return float(100.0 * np.sum(np.abs(y - yhat)) / np.sum(np.abs(y)))


def r2_pct(y: ArrayLike, yhat: ArrayLike) -> float:
    """Paper A's coefficient of determination ``R2`` [%] = 100 (1 - SSR/SST)."""
    y = np.asarray(y, dtype=float)
    sst = float(np.sum((y - y.mean()) ** 2))
    if sst == 0.0:
        return float("nan")
    return float(100.0 * (1.0 - ssr(y, yhat) / sst))


def fit_measures(y: ArrayLike, yhat: ArrayLike, k: int) -> dict[str, float]:
    """All fit measures of one fit with ``k`` free parameters.

    Parameters
    ----------
    y
        data (friction coefficient [1] or force [N]).
    yhat
        model prediction, same shape.
    k
        number of free parameters.

    Returns
    -------
    SSR [unit of y squared], RMSE [unit of y], e [%], e_sum [%], R2 [%], AIC and BIC
    (Gaussian likelihood, ``n ln(SSR/n) + 2k`` and ``n ln(SSR/n) + k ln n``) and n.
    """
    y = np.asarray(y, dtype=float)
    n = int(y.size)
    s = ssr(y, yhat)
    ll = n * math.log(max(s, 1e-300) / n)
    return {
        "n": n,
        "ssr": s,
        "rmse": math.sqrt(s / n),
        "e_pct": relative_error_pct(y, yhat),
        "e_sum_pct": relative_error_sum_pct(y, yhat),
        "r2_pct": r2_pct(y, yhat),
        "aic": ll + 2 * k,
        "bic": ll + k * math.log(n),
    }


def describe(values: ArrayLike, best: float | None = None) -> dict[str, float]:
    """Mean, sample standard deviation (ddof=1), min, max (and best) of a sample."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    out = {
        "n": int(x.size),
        "mean": float(x.mean()) if x.size else float("nan"),
        "std": float(x.std(ddof=1)) if x.size > 1 else float("nan"),
        "min": float(x.min()) if x.size else float("nan"),
        "max": float(x.max()) if x.size else float("nan"),
    }
    if best is not None:
        out["best"] = float(best)
    return out
