"""Flag what the data cannot identify instead of printing a confident number.

Rules (thresholds from config ``identify.identifiability``):

* **profile**: a profile-likelihood 95 % interval that is open (reaches a search
  bound before the deviance crosses the threshold) on either side;
* **width**: a relative 95 % interval width ``(high - low) / |value|`` above
  ``max_relative_width``;
* **beta support**: ``tanh(beta v)`` only shapes the data below about ``1/beta``;
  fewer than ``min_points`` points with ``|v| < 1/beta`` leave ``beta`` unidentified;
* **decay support**: ``alpha`` and ``mu_s`` are only seen where ``exp(-alpha v)`` is
  not negligible; fewer than ``min_points`` points with ``alpha |v| < 3`` leave them
  unidentified; if no point has ``alpha |v| > 1`` the kinetic level ``mu_k`` is not
  reached and ``mu_k`` and ``alpha`` trade off;
* **correlation**: ``|corr| > max_correlation`` between two parameters (Gauss-Newton).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from brakefiv.identify.models import FrictionModel

__all__ = ["assess"]


def assess(
    model: FrictionModel,
    v: ArrayLike,
    theta: ArrayLike,
    profile: dict[str, dict[str, Any]] | None,
    corr: ArrayLike | None,
    min_points: int = 3,
    max_relative_width: float = 1.0,
    max_correlation: float = 0.99,
) -> dict[str, dict[str, Any]]:
    """Identifiability flags per parameter.

    Parameters
    ----------
    model
        friction law.
    v
        sliding speed of the data [m s-1].
    theta
        fitted parameters.
    profile
        output of :func:`brakefiv.identify.uncertainty.profile_likelihood` (or ``None``).
    corr
        Gauss-Newton correlation matrix (or ``None``).
    min_points, max_relative_width, max_correlation
        thresholds (config ``identify.identifiability``).

    Returns
    -------
    ``{name: {"identifiable": bool, "reasons": [...]}}``.
    """
    av = np.abs(np.asarray(v, dtype=float))
    th = np.asarray(theta, dtype=float)
    p = model.as_dict(th)
    reasons: dict[str, list[str]] = {name: [] for name in model.params}
    if profile:
        for name, pr in profile.items():
            if pr["open_low"] or pr["open_high"]:
                sides = [s for s, o in (("lower", pr["open_low"]), ("upper", pr["open_high"])) if o]
                reasons[name].append(
                    f"profile-likelihood 95% interval open towards the {' and '.join(sides)} search bound"
                )
            val = abs(p[name])
            if val > 0 and (pr["high"] - pr["low"]) / val > max_relative_width:
                reasons[name].append(
                    f"relative 95% interval width {(pr['high'] - pr['low']) / val:.2f} > {max_relative_width}"
                )
    if "beta" in p and p["beta"] > 0:
        n_low = int(np.sum(av < 1.0 / p["beta"]))
        if n_low < min_points:
            reasons["beta"].append(
                f"only {n_low} points below 1/beta = {1.0 / p['beta']:.3g} m/s (need {min_points})"
            )
    if "alpha" in p and p["alpha"] > 0:
        n_decay = int(np.sum(p["alpha"] * av < 3.0))
        if n_decay < min_points:
            for name in ("alpha", "mu_s"):
                if name in reasons:
                    reasons[name].append(
                        f"only {n_decay} points where exp(-alpha v) > exp(-3) (need {min_points})"
                    )
        if not np.any(p["alpha"] * av > 1.0):
            for name in ("mu_k", "alpha"):
                if name in reasons:
                    reasons[name].append("no point with alpha v > 1: the kinetic level is not reached")
    if corr is not None:
        c = np.asarray(corr, dtype=float)
        for i, a in enumerate(model.params):
            for j, b in enumerate(model.params):
                if i != j and np.isfinite(c[i, j]) and abs(c[i, j]) > max_correlation:
                    reasons[a].append(f"|corr({a}, {b})| = {abs(c[i, j]):.4f} > {max_correlation}")
    return {name: {"identifiable": not r, "reasons": r} for name, r in reasons.items()}
