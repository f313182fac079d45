"""Model comparison on held-out runs plus information criteria (beyond paper A).

The runs (test stops) are split into ``folds`` groups. Each model is fitted (GA +
least squares) on the other groups and predicts the held-out runs; the held-out
mean squared error of every run is kept. A more complex model is *preferred* over
a simpler one only when the paired per-run improvement in held-out MSE is
positive and larger than ``z`` standard errors of the mean improvement; otherwise
the simpler model stands (parsimony). AIC and BIC of the fits on all data are
reported alongside (Gaussian likelihood, see :func:`stats.fit_measures`).

With fewer than two runs the points are split into folds instead.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from brakefiv.identify.api import fit
from brakefiv.identify.ga import GAConfig
from brakefiv.identify.models import FrictionModel
from brakefiv.identify.stats import fit_measures

__all__ = ["heldout_compare"]


def _starts(
    model: FrictionModel,
    fitted: dict[str, np.ndarray],
    models: dict[str, FrictionModel],
    box: tuple[np.ndarray, np.ndarray],
):
    """Starting points from the nested model's optimum, extra parameters at 0 (or their bound)."""
    if model.nested_in and model.nested_in in fitted:
        base = models[model.nested_in]
        x0 = np.zeros(model.k)
        lo, hi = box
        for i, p in enumerate(model.params):
            x0[i] = fitted[model.nested_in][base.index(p)] if p in base.params else np.clip(0.0, lo[i], hi[i])
        return [x0]
    return []


def _units_and_folds(
    runs: np.ndarray, n: int, folds: int, rng: np.random.Generator
) -> tuple[np.ndarray, int, str, int, np.ndarray]:
    """Held-out units (runs, or random point blocks with fewer than two runs) and their random
    assignment to folds: unit of each point, number of units, unit name, folds, fold of each point."""
    labels = np.unique(runs)
    if labels.size >= 2:
        unit_of = np.searchsorted(labels, runs)
        n_units, unit = labels.size, "run"
    else:
        n_units = min(folds * 4, n)
        unit_of = rng.permutation(n) % n_units
        unit = "point block"
    k_folds = int(min(folds, n_units))
    fold_of_unit = rng.permutation(n_units) % k_folds
    fold = fold_of_unit[unit_of]
    return unit_of, n_units, unit, k_folds, fold


def _heldout_mse(
    models: list[FrictionModel],
    v: np.ndarray,
    mu: np.ndarray,
    fold: np.ndarray,
    unit_of: np.ndarray,
    n_units: int,
    k_folds: int,
    ga: GAConfig,
    rng: np.random.Generator,
    box_of: Callable[..., Any],
) -> dict[str, np.ndarray]:
    """Per model the held-out mean squared error of each unit: every fold's training points fitted
    (each model started from the simpler ones' fits), scored on the fold's units."""
    by_name = {m.name: m for m in models}
    mse = {m.name: np.full(n_units, np.nan) for m in models}
    for f in range(k_folds):
        tr, te = fold != f, fold == f
        fitted: dict[str, np.ndarray] = {}
        for m in models:
            b = box_of(m, v[tr], mu[tr])
            _, ref = fit(m, v[tr], mu[tr], ga, rng, b, _starts(m, fitted, by_name, b))
            fitted[m.name] = ref.params
            r = m(ref.params, v[te]) - mu[te]
            for u in np.unique(unit_of[te]):
                sel = unit_of[te] == u
                mse[m.name][u] = float(np.mean(r[sel] ** 2))
    return mse


def _full_fits(
    models: list[FrictionModel],
    v: np.ndarray,
    mu: np.ndarray,
    ga: GAConfig,
    rng: np.random.Generator,
    box_of: Callable[..., Any],
) -> dict[str, Any]:
    """Every model fitted on all data, with its fit measures and information criteria."""
    by_name = {m.name: m for m in models}
    # fits on all data for the information criteria
    full: dict[str, Any] = {}
    fitted_all: dict[str, np.ndarray] = {}
    for m in models:
        b = box_of(m, v, mu)
        _, ref = fit(m, v, mu, ga, rng, b, _starts(m, fitted_all, by_name, b))
        fitted_all[m.name] = ref.params
        full[m.name] = {"params": m.as_dict(ref.params), **fit_measures(mu, m(ref.params, v), m.k)}
    return full


def _pairwise(
    models: list[FrictionModel], mse: dict[str, np.ndarray], z: float
) -> tuple[list[dict[str, Any]], str]:
    """Simplest first, a richer model is preferred when its held-out gain over the preferred
    one exceeds ``z`` standard errors over the units; the tests and the preferred model."""
    preferred = models[0].name
    pairs = []
    for m in models[1:]:
        d = mse[preferred] - mse[m.name]
        d = d[np.isfinite(d)]
        mean_d = float(np.mean(d))
        se_d = float(np.std(d, ddof=1) / np.sqrt(d.size)) if d.size > 1 else float("inf")
        better = mean_d > 0 and mean_d > z * se_d
        pairs.append(
            {
                "simple": preferred,
                "complex": m.name,
                "mean_improvement_mse": mean_d,
                "se_improvement_mse": se_d,
                "z": float(z),
                "complex_preferred": bool(better),
            }
        )
        if better:
            preferred = m.name
    return pairs, preferred


def heldout_compare(
    models: list[FrictionModel],
    v: ArrayLike,
    mu: ArrayLike,
    runs: ArrayLike,
    ga: GAConfig,
    rng: np.random.Generator,
    folds: int = 5,
    z: float = 2.0,
    box: Callable[[FrictionModel, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
) -> dict[str, Any]:
    """Compare ``models`` (simplest first) on held-out runs; see module docstring.

    Parameters
    ----------
    models
        laws with paper boxes, simplest first.
    v, mu
        sliding speed [m s-1] and friction coefficient [1].
    runs
        run label of each point (fewer than 2 runs: random point blocks).
    ga
        GA settings of the comparison fits.
    rng
        random generator.
    folds
        folds of runs.
    z
        standard errors a richer model's held-out gain must exceed.
    box
        ``box(model, v, mu) -> (lo, hi)``, the search box of every fit (from its
        training data); default the model's paper box (:meth:`FrictionModel.bounds`).

    Returns
    -------
    JSON-ready dict: held-out MSE/RMSE per model and unit, all-data fits with AIC/BIC,
    the pairwise tests and ``preferred``.
    """
    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    runs = np.asarray(runs)
    box_of = box or (lambda m, _v, _mu: m.bounds())
    unit_of, n_units, unit, k_folds, fold = _units_and_folds(runs, v.size, folds, rng)
    mse = _heldout_mse(models, v, mu, fold, unit_of, n_units, k_folds, ga, rng, box_of)
    full = _full_fits(models, v, mu, ga, rng, box_of)
    pairs, preferred = _pairwise(models, mse, z)
    return {
        "unit": unit,
        "n_units": int(n_units),
        "folds": k_folds,
        "heldout_mse": {k: float(np.nanmean(x)) for k, x in mse.items()},
        "heldout_rmse": {k: float(np.sqrt(np.nanmean(x))) for k, x in mse.items()},
        "heldout_mse_per_unit": {k: [float(q) for q in x] for k, x in mse.items()},
        "full_fit": full,
        "aic_preferred": min(full, key=lambda k: full[k]["aic"]),
        "bic_preferred": min(full, key=lambda k: full[k]["bic"]),
        "pairs": pairs,
        "preferred": preferred,
    }
