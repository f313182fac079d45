"""Model selection for real records: held-out error over blocks of contiguous samples.

Real friction records are autocorrelated: neighbouring samples share noise, drift
and temperature. Holding out random points lets a flexible law fit that shared
noise on the neighbours and overstates the evidence for it. Here the held-out unit
is a **test run** when the data label at least two runs, else a **block of
contiguous samples** in file order (``blocks`` equal blocks). Units are dealt to
``folds`` folds in turn (unit ``u`` -> fold ``u mod folds``), so every fold spans the
whole record. Each law is fitted on the other folds by multi-start bounded least
squares (starts and box from the data's scale, :mod:`brakefiv.laws`) and predicts
the held-out units; the mean squared error of every unit is kept.

Rule: the law with the lowest mean held-out MSE is the best; the **preferred** law
is the one with the fewest parameters whose paired per-unit MSE excess over the best
is not larger than ``z`` standard errors of its mean (ties in size go to the lower
held-out MSE). A larger law therefore has to earn its terms on held-out data. AIC and
BIC of the fits on all data are reported beside it. Every all-data fit passes
through the quality gates (:mod:`brakefiv.identify.quality`), including the
comparison's own gate: a fit on a bound or unmoved from its start fails.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from brakefiv.identify.models import FrictionModel
from brakefiv.identify.quality import QualitySettings, binned_bias, gate_fit
from brakefiv.identify.refine import fit_ls
from brakefiv.identify.stats import fit_measures

__all__ = ["block_select", "contiguous_blocks", "fit_multistart"]


def contiguous_blocks(n: int, n_blocks: int) -> np.ndarray:
    """Block index (0 .. n_blocks-1) of each of ``n`` samples in file order, equal sizes."""
    n_blocks = int(max(1, min(n_blocks, n)))
    return (np.arange(n) * n_blocks) // max(n, 1)


def fit_multistart(
    model: FrictionModel,
    v: ArrayLike,
    y: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
    starts: list[np.ndarray],
) -> tuple[np.ndarray, float, Any, np.ndarray]:
    """Bounded least squares from each start; returns ``(theta, ssr, scipy_result, start)`` of the best."""
    best = None
    for x0 in starts:
        th, s, sol = fit_ls(model, v, y, x0, bounds)
        if best is None or s < best[1]:
            best = (th, s, sol, np.asarray(x0, dtype=float))
    assert best is not None
    return best


def block_select(
    models: list[FrictionModel],
    v: ArrayLike,
    y: ArrayLike,
    runs: ArrayLike | None,
    bounds: dict[str, tuple[np.ndarray, np.ndarray]],
    quality: QualitySettings,
    folds: int = 5,
    blocks: int = 20,
    z: float = 2.0,
) -> dict[str, Any]:
    """Compare ``models`` on held-out runs or contiguous blocks; see the module docstring.

    Parameters
    ----------
    models
        candidate laws.
    v, y
        sliding speed [m/s] and friction coefficient [1] or force [N], in file order.
    runs
        run label of each sample, or ``None``.
    bounds
        search box of each model (from the data's scale, or user overrides).
    quality
        gate thresholds applied to the all-data fits.
    folds, blocks, z
        number of folds, contiguous blocks (without runs) and the z of the rule.

    Returns
    -------
    JSON-ready dict with the held-out MSE per model and unit, the all-data fits with
    AIC/BIC and gates, the pairwise tests against the best and ``preferred``.
    """
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    labels = np.unique(runs) if runs is not None else np.array([])
    if labels.size >= 2:
        unit_of = np.searchsorted(labels, np.asarray(runs))
        n_units, unit = int(labels.size), "run"
    else:
        unit_of = contiguous_blocks(v.size, blocks)
        n_units, unit = int(unit_of.max()) + 1, "contiguous block"
    k_folds = int(max(2, min(folds, n_units)))
    fold = (unit_of % k_folds) if n_units >= 2 else np.arange(v.size) % 2
    mse = {m.name: np.full(n_units, np.nan) for m in models}
    for f in range(k_folds):
        tr, te = fold != f, fold == f
        if tr.sum() < max(m.k for m in models) or not te.any():
            continue
        for m in models:
            starts = m.law.starts(v[tr], y[tr])
            th, _, _, _ = fit_multistart(m, v[tr], y[tr], bounds[m.name], starts)
            r = m(th, v[te]) - y[te]
            u_te = unit_of[te]
            sums = np.bincount(u_te, weights=r * r, minlength=n_units)
            cnt = np.bincount(u_te, minlength=n_units)
            sel = cnt > 0
            mse[m.name][sel] = sums[sel] / cnt[sel]
    full: dict[str, Any] = {}
    for m in models:
        starts = m.law.starts(v, y)
        th, _, sol, x0 = fit_multistart(m, v, y, bounds[m.name], starts)
        fm = fit_measures(y, m(th, v), m.k)
        bias = binned_bias(v, y - m(th, v), quality.bias_bins, quality.bias_floor * np.abs(y).max())
        gate = gate_fit(
            m.params, th, bounds[m.name], fm["r2_pct"], sol.status > 0, quality, start=x0, bias=bias
        )
        full[m.name] = {"params": m.as_dict(th), **fm, "quality": gate}
    mean = {k: float(np.nanmean(x)) for k, x in mse.items()}
    best = min(mean, key=lambda k: mean[k])
    tests = []
    eligible = []
    for m in models:
        d = mse[m.name] - mse[best]
        d = d[np.isfinite(d)]
        mean_d = float(np.mean(d)) if d.size else float("nan")
        se_d = float(np.std(d, ddof=1) / np.sqrt(d.size)) if d.size > 1 else float("inf")
        worse = m.name != best and mean_d > z * se_d
        tests.append(
            {
                "model": m.name,
                "k": m.k,
                "mean_excess_mse_over_best": mean_d,
                "se_excess_mse": se_d,
                "z": float(z),
                "significantly_worse_than_best": bool(worse),
            }
        )
        if not worse:
            eligible.append(m)
    preferred = min(eligible, key=lambda m: (m.k, mean[m.name])).name
    return {
        "unit": unit,
        "n_units": n_units,
        "folds": k_folds,
        "rule": (
            f"fewest parameters among the laws whose held-out MSE is within {z:g} standard errors "
            "(paired over units) of the best"
        ),
        "heldout_mse": mean,
        "heldout_rmse": {k: float(np.sqrt(x)) for k, x in mean.items()},
        "heldout_mse_per_unit": {k: [float(q) for q in x] for k, x in mse.items()},
        "best_heldout": best,
        "tests": tests,
        "full_fit": full,
        "aic_preferred": min(full, key=lambda k: full[k]["aic"]),
        "bic_preferred": min(full, key=lambda k: full[k]["bic"]),
        "preferred": preferred,
    }
