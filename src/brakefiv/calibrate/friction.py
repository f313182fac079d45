"""The friction law of the calibration, identified on the training runs only.

Fig. 11's held-out score must not see the held-out runs anywhere, and the friction law sets the
pad's low-speed damping, so the calibration does not take the identification stage's
``params.json`` (fitted on every run): :func:`identify_training` runs the identification
stage's own method (:func:`brakefiv.identify.api.identify`: paper A's GA, least-squares
polishing, profile likelihood and a bootstrap over runs) on the mu-v points of the training
runs of the stop condition, with the ``identify:`` settings, and writes the result as a
``params.json``-style document (``params_train.json``). With ``identify.box: data`` the
identification selects the law from the data (:func:`brakefiv.identify.select.select_law`), and
so does the calibration: the same selection on the training runs' points only (the held-out
runs never enter the choice), the selected law (any law of the registry, a nested form with its
held parameters at their values) and its bootstrap over the training runs
(:func:`brakefiv.identify.select.bootstrap_samples`). :func:`load_law` reads either kind as a
:class:`brakefiv.laws.Friction`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from brakefiv.errors import InputDataError
from brakefiv.laws import Friction
from brakefiv.seeds import rng as make_rng

__all__ = ["FORMAT", "load_law", "training_points", "identify_training", "friction_draws"]

FORMAT = "brakefiv-friction-train/1"


def load_law(doc_or_path: Mapping[str, Any] | str | os.PathLike[str]) -> Friction:
    """A :class:`~brakefiv.laws.Friction` from a ``params.json``-style document or its path.

    The identification stage's ``velocity`` entry is a description ("sliding speed at the
    friction radius, m/s"): the pipeline's laws are functions of the sliding speed, so any
    value other than ``"rotary"`` reads as ``"linear"``. InputDataError names the file.
    """
    from brakefiv.io import read_json

    where = "<friction>"
    doc = doc_or_path
    if not isinstance(doc_or_path, Mapping):
        where = os.fspath(doc_or_path)
        try:
            doc = read_json(where)
        except (OSError, ValueError) as exc:
            raise InputDataError(f"{where}: cannot read identification result ({exc})") from exc
    if not isinstance(doc, Mapping):
        raise InputDataError(f"{where}: expected a JSON object")
    d = dict(doc)
    d["velocity"] = "rotary" if d.get("velocity") == "rotary" else "linear"
    d.setdefault("quantity", "mu")
    return Friction.from_document(d, where)


def training_points(
    cond_path: str | os.PathLike[str], train_runs: list[int], velocity: str
) -> dict[str, Any]:
    """The mu-v points of the runs ``train_runs`` of a stop condition file (the identification
    stage's reader, filtered by run)."""
    from brakefiv.identify.stage import load_mu_v

    d = load_mu_v(cond_path, velocity)
    keep = np.isin(d["runs"], np.asarray(train_runs, dtype=int))
    if not keep.any():
        raise InputDataError(f"{os.fspath(cond_path)}: no mu_v point in the training runs {train_runs}")
    return {"v": d["v"][keep], "mu": d["mu"][keep], "runs": d["runs"][keep]}


def identify_training(
    cond_path: str | os.PathLike[str],
    train_runs: list[int],
    identify_cfg: Mapping[str, Any],
    seed: int,
    campaign: str,
    temperature: float,
) -> dict[str, Any]:
    """Identify the friction law on the training runs only (module docstring).

    ``identify_cfg`` the ``identify:`` section (model, velocity, ga, bounds, box, uncertainty,
    identifiability); ``seed`` the calibration's (keyed with campaign and temperature). Returns
    the ``params_train.json`` document: ``model``, ``params``, ``units``, ``se``, ``covariance``,
    the bootstrap samples over the training runs (``bootstrap``: {name: [values]}, the draws of
    the calibration's predictive distribution), fit measures and the runs it saw.
    """
    from brakefiv.identify.api import identify
    from brakefiv.identify.stage import StageConfig
    from brakefiv.identify.stats import fit_measures

    cfg = StageConfig.from_dict(dict(identify_cfg))
    pts = training_points(cond_path, train_runs, cfg.velocity)
    selection = None
    if cfg.box == "data":
        doc = _selected_training(pts, cfg, seed, campaign, temperature)
        if doc is not None:
            return doc
        selection = {
            "selected": None,
            "verdict": "no adequate law on the training runs: identify.model fitted instead",
        }
    model = cfg.model_obj()
    box = cfg.search_box(model, pts["v"], pts["mu"])
    gen = make_rng(int(seed), "calibrate-friction", campaign, float(temperature))
    res = identify(model, pts["v"], pts["mu"], pts["runs"], cfg.settings, gen, box)
    params = res["refined"]["params"]
    se = res["refined"]["se"]
    corr = res["refined"]["correlation"]
    names = list(model.params)
    cov = [[float(se[a]) * float(se[b]) * float(corr[a][b]) for b in names] for a in names]
    boot = res.get("bootstrap", {}).get("params", {})
    theta = np.array([params[p] for p in names])
    return {
        "format": FORMAT,
        "model": model.name,
        "params": {p: float(params[p]) for p in names},
        "units": dict(zip(names, model.units, strict=True)),
        "quantity": "mu",
        "velocity": "linear",
        "se": {p: float(se[p]) for p in names},
        "covariance": cov,
        "bootstrap": {p: [float(v) for v in boot[p]["samples"]] for p in names} if boot else {},
        "fit": fit_measures(pts["mu"], model(theta, pts["v"]), model.k),
        "fitted_on": "training runs only",
        "training_runs": sorted(int(r) for r in set(pts["runs"].tolist())),
        "n_points": int(pts["v"].size),
        "campaign": campaign,
        "temperature": float(temperature),
        "estimate": "paper A's GA then least-squares polishing on the training runs' mu-v points "
        "(brakefiv.identify.api.identify)",
    } | ({"selection": selection} if selection else {})


def _selected_training(
    pts: Mapping[str, np.ndarray], cfg: Any, seed: int, campaign: str, temperature: float
) -> dict[str, Any] | None:
    """``params_train.json`` of the law selected on the training runs' points (``identify.box:
    data``), or None when no law is adequate (the config's ``identify.model`` is then fitted, and
    the document says why)."""
    from brakefiv.identify.select import bootstrap_samples, select_law
    from brakefiv.identify.stats import fit_measures

    sel = select_law(pts["v"], pts["mu"], pts["runs"], cfg.select, quantity="mu", velocity="linear")
    law = sel.friction()
    if law is None:
        return None
    best = sel.best
    assert best is not None
    gen = make_rng(int(seed), "calibrate-friction-select", campaign, float(temperature))
    samples = bootstrap_samples(
        sel, pts["v"], pts["mu"], pts["runs"], max(int(cfg.settings.bootstrap), 2), gen
    )
    names = list(law.names)
    cov = (
        np.atleast_2d(np.cov(samples, rowvar=False)) if samples.shape[0] > 1 else np.zeros((len(names),) * 2)
    )
    held = dict(best.cand.held)
    k = len(names) - len(held)
    doc = law.to_document()
    return {
        "format": FORMAT,
        **doc,
        "se": {p: float(np.sqrt(max(cov[i, i], 0.0))) for i, p in enumerate(names)},
        "covariance": cov.tolist(),
        "bootstrap": {p: [float(x) for x in samples[:, i]] for i, p in enumerate(names)},
        "fit": fit_measures(pts["mu"], law(pts["v"]), k),
        "form": sel.selected,
        "held": {p: x if isinstance(x, str) else float(x) for p, x in held.items()},
        "selection": {"selected": sel.selected, "verdict": sel.verdict()},
        "fitted_on": "training runs only",
        "training_runs": sorted(int(r) for r in set(pts["runs"].tolist())),
        "n_points": int(pts["v"].size),
        "campaign": campaign,
        "temperature": float(temperature),
        "estimate": "the law selected among the registry's laws and their nested forms on the training "
        "runs' mu-v points (identify.box: data, brakefiv.identify.select.select_law), its bootstrap over "
        "the training runs",
    }


def friction_draws(doc: Mapping[str, Any], n: int, rng: np.random.Generator) -> tuple[Friction, np.ndarray]:
    """The training-run law and ``n`` parameter vectors of its uncertainty: the bootstrap
    samples over runs when the document has them (cycled in a random order), else normal draws
    from its covariance. Returns (central law, draws (n, k))."""
    law = load_law(doc)
    names = list(law.names)
    boot = doc.get("bootstrap") or {}
    if boot and all(len(boot.get(p, [])) >= 2 for p in names):
        samples = np.array([boot[p] for p in names], dtype=float).T
        samples = samples[np.all(np.isfinite(samples), axis=1)]
        if samples.shape[0] >= 2:
            pick = rng.choice(samples.shape[0], size=n, replace=samples.shape[0] < n)
            return law, samples[pick]
    cov = np.asarray(doc.get("covariance", np.zeros((len(names), len(names)))), dtype=float)
    if cov.shape != (len(names), len(names)) or not np.all(np.isfinite(cov)):
        cov = np.zeros((len(names), len(names)))
    return law, rng.multivariate_normal(law.theta, cov, size=n, method="eigh")
