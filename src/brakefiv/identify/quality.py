"""Quality gates of a fit: a number that should not be taken for a result is marked failed.

A fit fails, with every reason listed, when

* a parameter sits on a bound of its search box (within ``bound_rtol`` of the box
  width; of its width on a log scale for a positive box over more than two decades):
  the optimum lies outside the box, so the value is the box's, not the data's;
* ``R2 < min_r2_pct``: the law explains too little of the data's variance;
* the optimiser did not converge (``scipy.optimize.least_squares`` status <= 0);
* the residuals depend on velocity: over ``bias_bins`` bins of equal counts in ``v``,
  the largest ``|mean residual|`` exceeds ``max_bias_rmse`` times the RMSE (a law that
  misses a term, e.g. a Stribeck hump, leaves a systematic residual there; the noise of
  a correct law averages out within a bin);
* (comparison fits) the fit ended on a bound or did not move from its start
  (every parameter within ``start_rtol`` of the box width of its start).

The identifiability flags (:mod:`brakefiv.identify.identifiability`) are separate:
they say what the data cannot pin down, the gates say whether the fit as a whole is
fit for use. Thresholds come from config (``identify.quality``) or CLI options.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from brakefiv.errors import ConfigError

__all__ = ["MIN_BIN_POINTS", "QualitySettings", "binned_bias", "gate_fit", "on_bounds", "unmoved"]

MIN_BIN_POINTS = 30
"""Fewest points per velocity bin of :func:`binned_bias`."""


@dataclass(frozen=True)
class QualitySettings:
    """Thresholds of the gates.

    ``min_r2_pct`` [%]: smallest acceptable coefficient of determination;
    ``bound_rtol`` [1]: a parameter within this fraction of its box width from a bound is on it;
    ``start_rtol`` [1]: a comparison fit whose parameters all stay within this fraction of
    the box width of their start did not move;
    ``max_bias_rmse`` [1]: largest tolerated velocity-binned mean residual in units of the RMSE;
    ``bias_bins``: number of velocity bins of equal counts for that check;
    ``bias_floor`` [1]: binned mean residuals below this fraction of ``max |y|`` never fail
    (a noise-free fit has a tiny RMSE, its optimiser tolerance is no missing term).
    """

    min_r2_pct: float = 90.0
    bound_rtol: float = 1e-3
    start_rtol: float = 1e-6
    max_bias_rmse: float = 1.0
    bias_bins: int = 20
    bias_floor: float = 1e-3

    def __post_init__(self) -> None:
        if not (math.isfinite(self.min_r2_pct) and self.min_r2_pct <= 100.0):
            raise ConfigError(f"identify.quality.min_r2_pct must be a number <= 100, got {self.min_r2_pct}")
        for name in ("bound_rtol", "start_rtol"):
            x = getattr(self, name)
            if not (math.isfinite(x) and 0.0 <= x < 0.5):
                raise ConfigError(f"identify.quality.{name} must be in [0, 0.5), got {x}")
        if not (math.isfinite(self.max_bias_rmse) and self.max_bias_rmse > 0):
            raise ConfigError(f"identify.quality.max_bias_rmse must be > 0, got {self.max_bias_rmse}")
        if int(self.bias_bins) != self.bias_bins or self.bias_bins < 2:
            raise ConfigError(f"identify.quality.bias_bins must be an integer >= 2, got {self.bias_bins}")

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> QualitySettings:
        """Build from the config section ``identify.quality`` (unknown keys are an error)."""
        d = dict(d or {})
        bad = set(d) - set(cls.__dataclass_fields__)
        if bad:
            raise ConfigError(f"identify.quality: unknown keys {sorted(bad)}")
        return cls(**{k: (int(v) if k == "bias_bins" else float(v)) for k, v in d.items()})


def on_bounds(
    names: tuple[str, ...] | list[str], theta: ArrayLike, bounds: tuple[ArrayLike, ArrayLike], rtol: float
) -> list[str]:
    """Reasons ``"<name> = x on its lower/upper bound b"`` for parameters on a bound."""
    th = np.asarray(theta, dtype=float)
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)
    out = []
    for i, name in enumerate(names):
        if lo[i] > 0 and hi[i] > 100 * lo[i] and th[i] > 0:
            # a box over decades (rates, speeds): distances on a log scale
            span = np.log(hi[i] / lo[i])
            d_lo, d_hi = np.log(th[i] / lo[i]) / span, np.log(hi[i] / th[i]) / span
        else:
            d_lo, d_hi = (th[i] - lo[i]) / (hi[i] - lo[i]), (hi[i] - th[i]) / (hi[i] - lo[i])
        if d_lo <= rtol:
            out.append(f"{name} = {th[i]:.6g} on its lower bound {lo[i]:.6g}")
        elif d_hi <= rtol:
            out.append(f"{name} = {th[i]:.6g} on its upper bound {hi[i]:.6g}")
    return out


def binned_bias(v: ArrayLike, residual: ArrayLike, bins: int, floor: float = 0.0) -> float:
    """Largest ``|mean residual|`` over ``bins`` velocity bins of equal counts, divided by the RMSE.

    Every bin holds at least :data:`MIN_BIN_POINTS` points (fewer bins on small data, so
    that white noise alone leaves a largest bin mean of about half the RMSE); returns NaN
    (not checked) with fewer than 4 such bins or a zero RMSE, and 0 when the largest mean
    is below ``floor`` (same units as the residual).
    """
    v = np.asarray(v, dtype=float)
    r = np.asarray(residual, dtype=float)
    rms = float(np.sqrt(np.mean(r * r)))
    bins = min(int(bins), v.size // MIN_BIN_POINTS)
    if bins < 4 or rms == 0.0:
        return float("nan")
    order = np.argsort(v, kind="stable")
    b = (np.arange(v.size) * bins) // v.size
    means = np.bincount(b, weights=r[order]) / np.bincount(b)
    top = float(np.max(np.abs(means)))
    return 0.0 if top < floor else top / rms


def unmoved(theta: ArrayLike, start: ArrayLike, bounds: tuple[ArrayLike, ArrayLike], rtol: float) -> bool:
    """True when every parameter stayed within ``rtol`` of the box width of its start."""
    th = np.asarray(theta, dtype=float)
    x0 = np.asarray(start, dtype=float)
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)
    return bool(np.all(np.abs(th - x0) <= rtol * (hi - lo)))


def gate_fit(
    names: tuple[str, ...] | list[str],
    theta: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
    r2_pct: float,
    converged: bool,
    settings: QualitySettings,
    start: ArrayLike | None = None,
    extra: list[str] | None = None,
    bias: float | None = None,
) -> dict[str, Any]:
    """Apply the gates to one fit; returns ``{"passed": bool, "reasons": [...], "criteria": {...}}``.

    Parameters
    ----------
    names
        parameter names in ``theta`` order.
    theta
        fitted parameters (units of the law's parameters).
    bounds
        ``(lo, hi)`` search box of the fit.
    r2_pct
        coefficient of determination of the fit [%] (NaN counts as failing).
    converged
        optimiser status.
    settings
        gate thresholds.
    start
        starting point (comparison fits): an unmoved fit fails.
    extra
        further reasons found elsewhere (e.g. a plausibility check of the data).
    bias
        :func:`binned_bias` of the fit's residuals (``None`` or NaN: not checked, e.g.
        fewer than ``4 * MIN_BIN_POINTS`` points).

    Returns
    -------
    JSON-ready dict; ``criteria`` states each threshold and measured value.
    """
    reasons = list(extra or [])
    reasons += on_bounds(names, theta, bounds, settings.bound_rtol)
    if not (np.isfinite(r2_pct) and r2_pct >= settings.min_r2_pct):
        reasons.append(f"R2 = {r2_pct:.4g} % below the threshold {settings.min_r2_pct:g} %")
    if not converged:
        reasons.append("the least-squares optimiser did not converge")
    checked = bias is not None and math.isfinite(bias)
    if checked and bias > settings.max_bias_rmse:
        reasons.append(
            f"residuals depend on velocity: largest binned mean residual {bias:.3g} x RMSE "
            f"> {settings.max_bias_rmse:g} (a term of the friction law is missing)"
        )
    if start is not None and unmoved(theta, start, bounds, settings.start_rtol):
        reasons.append("the fit did not move from its start")
    return {
        "passed": not reasons,
        "reasons": reasons,
        "criteria": {
            "r2_pct": {"threshold": settings.min_r2_pct, "value": float(r2_pct)},
            "bound_rtol": settings.bound_rtol,
            "binned_bias_rmse": {
                "threshold": settings.max_bias_rmse,
                "value": float(bias) if checked else None,
                "checked": bool(checked),
            },
            "converged": bool(converged),
        },
    }
