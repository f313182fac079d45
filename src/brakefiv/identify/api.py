"""High-level identification API: GA + refinement + uncertainty + identifiability.

Used by the workflow scripts and by ``python -m brakefiv identify``; knows nothing
about Snakemake. All settings arrive as an :class:`IdentifySettings`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.identify.ga import GAConfig, GAResult, run_ga
from brakefiv.identify.identifiability import assess
from brakefiv.identify.models import FrictionModel
from brakefiv.identify.refine import RefineResult, fit_ls, refine
from brakefiv.identify.settings import IdentifySettings
from brakefiv.identify.stats import fit_measures
from brakefiv.identify.uncertainty import bootstrap_runs, profile_likelihood

__all__ = ["fit", "identify"]

Array = NDArray[np.float64]


def fit(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    ga: GAConfig,
    rng: np.random.Generator,
    bounds: tuple[Array, Array],
    starts: list[ArrayLike] | None = None,
) -> tuple[GAResult, RefineResult]:
    """Paper A's GA, then least-squares polishing of its best.

    Parameters
    ----------
    model
        friction law (:data:`brakefiv.identify.models.MODELS`).
    v, mu
        sliding speed [m s-1] and friction coefficient [1] (or force [N]), 1-D.
    ga
        GA settings.
    rng
        random generator (``brakefiv.seeds.rng``).
    bounds
        ``(lo, hi)`` search box in the law's parameter units.
    starts
        extra starting points for the polishing (e.g. the nested model's optimum
        padded with zeros); the best polished result wins.

    Returns
    -------
    ``(GAResult, RefineResult)``.
    """
    g = run_ga(model, v, mu, ga, rng, bounds)
    best = refine(model, v, mu, g.params, bounds)
    for x0 in starts or []:
        th, s, _ = fit_ls(model, v, mu, np.asarray(x0, dtype=float), bounds)
        if s < best.ssr:
            best = refine(model, v, mu, th, bounds)
    return g, best


def identify(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    runs: ArrayLike | None,
    settings: IdentifySettings,
    rng: np.random.Generator,
    bounds: tuple[Array, Array] | None = None,
    uncertainty: bool = True,
    ga_start: ArrayLike | None = None,
) -> dict[str, Any]:
    """Identify ``model`` on ``(v [m/s], mu [1])`` points labelled by ``runs``.

    Parameters
    ----------
    model
        friction law.
    v, mu
        sliding speed [m s-1] and friction coefficient [1] (or force [N]).
    runs
        run label per point (bootstrap over runs), or ``None`` (one run).
    settings
        GA, uncertainty and identifiability settings.
    rng
        random generator.
    bounds
        search box; default the model's paper box (:meth:`FrictionModel.bounds`).
    uncertainty
        compute profile likelihood and bootstrap.
    ga_start
        a GA best found elsewhere (e.g. the best of several seeds): the GA is not
        run again and only the polishing starts from it.

    Returns
    -------
    JSON-ready dict: GA result (with convergence history), refined parameters with
    standard errors, fit measures (paper A's e and R2 for both), profile-likelihood
    intervals, bootstrap over runs and identifiability flags.
    """
    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    runs = np.zeros(v.size, dtype=int) if runs is None else np.asarray(runs)
    bounds = bounds or model.bounds()
    if ga_start is None:
        g, ref = fit(model, v, mu, settings.ga, rng, bounds)
        x_ga = g.params
    else:
        g = None
        x_ga = np.asarray(ga_start, dtype=float)
        ref = refine(model, v, mu, x_ga, bounds)
    out: dict[str, Any] = {
        "model": model.name,
        "params_order": list(model.params),
        "units": dict(zip(model.params, model.units, strict=True)),
        "bounds": {p: [float(a), float(b)] for p, a, b in zip(model.params, *bounds, strict=True)},
        "n_points": int(v.size),
        "n_runs": int(np.unique(runs).size),
        "ga": g.to_dict(model) if g is not None else {"params": model.as_dict(x_ga), "start_only": True},
        "ga_fit": fit_measures(mu, model(x_ga, v), model.k),
        "refined": ref.to_dict(model),
        "refined_fit": fit_measures(mu, model(ref.params, v), model.k),
    }
    profile = None
    if uncertainty:
        profile = profile_likelihood(
            model, v, mu, ref.params, bounds, ref.se, max_steps=settings.profile_steps
        )
        out["profile"] = profile
        if settings.bootstrap > 0:
            out["bootstrap"] = bootstrap_runs(model, v, mu, runs, ref.params, bounds, settings.bootstrap, rng)
    out["identifiability"] = assess(
        model,
        v,
        ref.params,
        profile,
        ref.corr,
        min_points=settings.min_points,
        max_relative_width=settings.max_relative_width,
        max_correlation=settings.max_correlation,
    )
    return out
