"""Parameter uncertainty beyond paper A: profile likelihood and bootstrap over runs.

Profile likelihood (Gaussian errors of unknown variance): for parameter ``j`` held
at ``c`` and the others re-fitted, ``D(c) = n ln(SSR_j(c) / SSR_min)``; the 95 %
interval is ``{c : D(c) <= chi2_1(0.95) = 3.841}``. The profile is walked outward
from the optimum in steps until ``D`` exceeds the threshold or the search bound is
reached; an interval that reaches a bound is *open* on that side (the data do not
bound the parameter there).

Bootstrap over runs: the test runs (stops) are resampled with replacement and the
law is re-fitted by least squares from the refined optimum; the percentile interval
and standard deviation of each parameter describe the run-to-run (data) spread.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from brakefiv.identify.models import FrictionModel
from brakefiv.identify.refine import fit_ls

__all__ = ["CHI2_1_95", "bootstrap_runs", "profile_likelihood"]

CHI2_1_95 = 3.841458820694124


def profile_likelihood(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    best: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
    se: ArrayLike | None = None,
    max_steps: int = 25,
    threshold: float = CHI2_1_95,
) -> dict[str, dict[str, Any]]:
    """Profile-likelihood 95 % intervals of every parameter.

    Parameters
    ----------
    model
        friction law.
    v, mu
        sliding speed [m s-1] and friction coefficient [1] (or force [N]).
    best
        optimum (refined parameters).
    bounds
        ``(lo, hi)`` search box; the profile stops there (interval *open*).
    se
        standard errors (first step sizes); ``None``: 1 % of the box width.
    max_steps
        steps per side.
    threshold
        deviance of the interval (chi2_1 95 % = 3.841).

    Returns
    -------
    Per parameter ``{"low", "high", "open_low", "open_high", "grid", "deviance"}``;
    ``low``/``high`` are interpolated crossings of ``threshold`` (the bound when open),
    in the parameter's units.
    """
    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    best = np.asarray(best, dtype=float)
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)
    n = v.size
    r = model(best, v) - mu
    s_min = max(float(r @ r), 1e-300)
    se = np.full(model.k, np.nan) if se is None else np.asarray(se, dtype=float)
    out: dict[str, dict[str, Any]] = {}
    for j, name in enumerate(model.params):
        width = hi[j] - lo[j]
        step = se[j] if np.isfinite(se[j]) and se[j] > 0 else 0.01 * width
        step = float(np.clip(step, 1e-4 * width, 0.05 * width))
        points: list[tuple[float, float]] = [(float(best[j]), 0.0)]
        ends: dict[int, tuple[float, bool]] = {}
        for direction in (-1, 1):
            x = best.copy()
            c = float(best[j])
            prev_c, prev_d = c, 0.0
            end, is_open = (lo[j] if direction < 0 else hi[j]), True
            h = step
            for _ in range(max_steps):
                c_new = c + direction * h
                hit = c_new <= lo[j] if direction < 0 else c_new >= hi[j]
                if hit:
                    c_new = float(lo[j] if direction < 0 else hi[j])
                x, s, _ = fit_ls(model, v, mu, x, bounds, fixed={j: c_new}, max_nfev=200)
                d = n * np.log(max(s, 1e-300) / s_min)
                points.append((c_new, float(d)))
                if d >= threshold:
                    frac = (threshold - prev_d) / (d - prev_d) if d > prev_d else 1.0
                    end, is_open = prev_c + frac * (c_new - prev_c), False
                    break
                if hit:
                    break
                prev_c, prev_d, c = c_new, float(d), c_new
                h *= 1.5
            else:
                end, is_open = c, True
            ends[direction] = (float(end), is_open)
        pts = sorted(points)
        out[name] = {
            "low": ends[-1][0],
            "high": ends[1][0],
            "open_low": ends[-1][1],
            "open_high": ends[1][1],
            "grid": [p[0] for p in pts],
            "deviance": [p[1] for p in pts],
        }
    return out


def bootstrap_runs(
    model: FrictionModel,
    v: ArrayLike,
    mu: ArrayLike,
    runs: ArrayLike,
    best: ArrayLike,
    bounds: tuple[ArrayLike, ArrayLike],
    n_boot: int,
    rng: np.random.Generator,
) -> dict[str, Any]:
    """Bootstrap over test runs (case resampling of whole runs).

    Parameters
    ----------
    model
        friction law.
    v, mu
        sliding speed [m s-1] and friction coefficient [1] (or force [N]).
    runs
        run label of each point; with fewer than 2 runs the points themselves are
        resampled.
    best
        start of every re-fit (the refined optimum).
    bounds
        ``(lo, hi)`` search box.
    n_boot
        resamples.
    rng
        random generator.

    Returns
    -------
    ``{"n_boot", "unit", "n_units", "params": {name: {mean, std, q025, q975, samples}}}``
    in the parameters' units.
    """
    v = np.asarray(v, dtype=float)
    mu = np.asarray(mu, dtype=float)
    runs = np.asarray(runs)
    labels = np.unique(runs)
    groups = [np.flatnonzero(runs == lab) for lab in labels]
    unit = "run"
    if len(groups) < 2:
        groups = [np.array([i]) for i in range(v.size)]
        unit = "point"
    samples = np.empty((n_boot, model.k))
    for b in range(n_boot):
        pick = rng.integers(0, len(groups), len(groups))
        idx = np.concatenate([groups[i] for i in pick])
        if idx.size < model.k:
            samples[b] = np.nan
            continue
        th, _, _ = fit_ls(model, v[idx], mu[idx], best, bounds, max_nfev=200)
        samples[b] = th
    out: dict[str, Any] = {"n_boot": int(n_boot), "unit": unit, "n_units": len(groups), "params": {}}
    for j, name in enumerate(model.params):
        x = samples[:, j]
        x = x[np.isfinite(x)]
        out["params"][name] = {
            "mean": float(np.mean(x)),
            "std": float(np.std(x, ddof=1)) if x.size > 1 else float("nan"),
            "q025": float(np.quantile(x, 0.025)),
            "q975": float(np.quantile(x, 0.975)),
            "samples": [float(q) for q in x],
        }
    return out
