"""Workflow-facing functions of the identification stage (no Snakemake import).

Each rule script of ``workflow/rules/identify.smk`` calls one function here:

* :func:`seed_job` -- one GA run on the pooled mu-v data of a temperature (seed spread);
* :func:`run_job` -- one identification on a single stop (run spread);
* :func:`de_job` -- ``differential_evolution`` on the pooled data;
* :func:`compare_job` -- held-out model comparison;
* :func:`summary_job` -- statistics, refinement, uncertainty, identifiability and the
  contract output ``params.json`` consumed by the dynamics stage.

Input is the per-condition preprocessed stop file (``PRE_COND``): variable
``mu_v(run, sliding_speed)`` [1]; pooled data = all finite (v, mu) points of all runs.
"""

from __future__ import annotations

import copy
import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.identify.ga import GAConfig, run_ga
from brakefiv.identify.models import MODELS, PAPER_MODELS, FrictionModel, with_bounds
from brakefiv.identify.quality import QualitySettings, binned_bias, gate_fit
from brakefiv.identify.select import SelectSettings
from brakefiv.identify.settings import IdentifySettings
from brakefiv.identify.stats import describe, fit_measures
from brakefiv.laws import Friction
from brakefiv.seeds import rng as make_rng

__all__ = [
    "StageConfig",
    "VELOCITY",
    "compare_job",
    "de_job",
    "load_mu_v",
    "run_job",
    "seed_job",
    "summary_job",
]

log = logging.getLogger("brakefiv.identify")

# scipy.optimize (refinement, DE, comparison) is imported inside the jobs that need it:
# the 40 seed jobs of a default build then start ~0.2 s faster each.

VELOCITY = "sliding speed at the friction radius, m/s"


@dataclass(frozen=True)
class StageConfig:
    """The ``identify:`` section of the config (see ``workflow/schemas/identify.schema.yaml``)."""

    seed: int = 20260612
    model: str = "stribeck"
    seeds: int = 20
    velocity: str = "bin_mean"
    ga: GAConfig = field(default_factory=GAConfig)
    bounds: dict[str, dict[str, list[float]]] = field(default_factory=dict)
    settings: IdentifySettings = field(default_factory=IdentifySettings)
    compare_ga: GAConfig = field(default_factory=lambda: GAConfig(population=50, generations=300))
    folds: int = 5
    z: float = 2.0
    de: dict[str, Any] = field(default_factory=dict)
    box: str = "paper"
    quality: QualitySettings = field(default_factory=QualitySettings)
    select: SelectSettings = field(default_factory=SelectSettings)

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> StageConfig:
        d = dict(d or {})
        ga = GAConfig.from_dict(d.get("ga"))
        unc = d.get("uncertainty", {})
        idf = d.get("identifiability", {})
        cmp_ = d.get("compare", {})
        settings = IdentifySettings(
            ga=ga,
            bootstrap=int(unc.get("bootstrap", 100)),
            profile_steps=int(unc.get("profile_steps", 25)),
            min_points=int(idf.get("min_points", 3)),
            max_relative_width=float(idf.get("max_relative_width", 1.0)),
            max_correlation=float(idf.get("max_correlation", 0.99)),
        )
        if d.get("box", "paper") not in ("paper", "data"):
            raise ConfigError(f"identify.box must be 'paper' or 'data', got {d.get('box')!r}")
        model = d.get("model", "stribeck")
        if model not in MODELS:
            raise ConfigError(f"identify.model: unknown model {model!r}; choose one of {sorted(MODELS)}")
        return cls(
            seed=int(d.get("seed", 20260612)),
            model=model,
            seeds=int(d.get("seeds", 20)),
            velocity=d.get("velocity", "bin_mean"),
            ga=ga,
            bounds=dict(d.get("bounds", {})),
            settings=settings,
            compare_ga=GAConfig.from_dict({**cmp_.get("ga", {})}),
            folds=int(cmp_.get("folds", 5)),
            z=float(cmp_.get("z", 2.0)),
            de=dict(d.get("de", {})),
            box=str(d.get("box", "paper")),
            quality=QualitySettings.from_dict(d.get("quality")),
            select=SelectSettings.from_dict(d.get("select")),
        )

    def model_obj(self, name: str | None = None) -> FrictionModel:
        """The model ``name`` (default ``model``) with the config's paper box."""
        m = MODELS[name or self.model]
        b = self.bounds.get(m.name)
        return with_bounds(m, b.get("lower"), b.get("span")) if b else m

    def search_box(
        self, model: FrictionModel, v: np.ndarray, mu: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Search box of a fit: the config's eq. (2) box (``box: paper``) or the data's scale (``data``)."""
        return model.data_bounds(v, mu) if self.box == "data" else model.bounds()


# ------------------------------------------------------------------ data
def load_mu_v(path: str | Path, velocity: str = "bin_mean") -> dict[str, Any]:
    """Pooled (v, mu, run) points of a per-condition preprocessed stop file.

    ``velocity = "bin_mean"`` uses ``mu_v_sliding_speed(run, sliding_speed)`` (mean
    sliding speed of the samples in each bin) when the file has it, else the bin
    centres ``sliding_speed``; ``"bin_centre"`` always uses the centres.

    Parameters
    ----------
    path : str or pathlib.Path
        Per-condition preprocessed stop file.
    velocity : str
        ``bin_mean`` or ``bin_centre`` (above).

    Returns
    -------
    dict
        ``v`` [m/s], ``mu`` [1], ``runs`` (run of each point), ``run_ids``, the file's
        ``attrs`` and the bin ``centres`` [m/s].
    """
    path = Path(path)
    st = path.stat()
    key = (str(path.resolve()), velocity, st.st_mtime_ns, st.st_size)
    if key not in _MU_V_CACHE:
        _MU_V_CACHE.clear()  # one file at a time: a job reads one condition
        _MU_V_CACHE[key] = _read_mu_v(path, velocity)
    cached = _MU_V_CACHE[key]
    return {k: (v.copy() if isinstance(v, np.ndarray) else copy.deepcopy(v)) for k, v in cached.items()}


#: the last file :func:`load_mu_v` read (a temperature job's steps read the same file 40 times)
_MU_V_CACHE: dict[tuple[str, str, int, int], dict[str, Any]] = {}


def _read_mu_v(path: Path, velocity: str) -> dict[str, Any]:
    with xr.open_dataset(path) as ds:
        if "mu_v" not in ds:
            raise InputDataError(f"{path}: variable 'mu_v' missing")
        mu = ds["mu_v"].transpose("run", "sliding_speed").values.astype(float)
        centres = ds["sliding_speed"].values.astype(float)
        if velocity == "bin_mean" and "mu_v_sliding_speed" in ds:
            vv = ds["mu_v_sliding_speed"].transpose("run", "sliding_speed").values.astype(float)
        else:
            vv = np.broadcast_to(centres, mu.shape)
        run_ids = ds["run"].values if "run" in ds.coords else np.arange(1, mu.shape[0] + 1)
        attrs = dict(ds.attrs)
    ok = np.isfinite(mu) & np.isfinite(vv)
    runs = np.broadcast_to(np.asarray(run_ids)[:, None], mu.shape)
    if not ok.any():
        raise InputDataError(f"{path}: 'mu_v' holds no finite values")
    return {
        "v": vv[ok],
        "mu": mu[ok],
        "runs": runs[ok].astype(int),
        "run_ids": [int(r) for r in run_ids],
        "attrs": attrs,
        "centres": centres,
    }


def _rng(cfg: StageConfig, campaign: str, temp: str, *keys: object) -> np.random.Generator:
    return make_rng(cfg.seed, "identify", campaign, float(temp), *keys)


def _int_seed(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**31 - 1))


# ------------------------------------------------------------------ jobs
def seed_job(cond: str, cfg: StageConfig, campaign: str, temp: str, seed_index: int) -> dict[str, Any]:
    """One GA run (paper A, sec. 3.2) with independent seed ``seed_index`` on the pooled data.

    Parameters
    ----------
    cond
        per-condition preprocessed stop file (``mu_v(run, sliding_speed)``).
    cfg
        the ``identify:`` section.
    campaign, temp
        wildcards (seed keys).
    seed_index
        index of the independent seed (1-based).

    Returns
    -------
    JSON-ready GA result (best parameters, SSR, generations, evaluations, fit measures).
    """
    d = load_mu_v(cond, cfg.velocity)
    model = cfg.model_obj()
    rng = _rng(cfg, campaign, temp, "seed", int(seed_index))
    t0 = time.perf_counter()
    g = run_ga(model, d["v"], d["mu"], cfg.ga, rng, cfg.search_box(model, d["v"], d["mu"]))
    log.info(
        "GA seed %s: SSR %.6g after %d generations in %.2f s",
        seed_index,
        g.ssr,
        g.generations,
        time.perf_counter() - t0,
    )
    out = g.to_dict(model)
    out.update(
        {
            "model": model.name,
            "seed_index": int(seed_index),
            "n_points": int(d["v"].size),
            "fit": fit_measures(d["mu"], model(g.params, d["v"]), model.k),
        }
    )
    return out


def run_job(cond: str, cfg: StageConfig, campaign: str, temp: str, run: int) -> dict[str, Any]:
    """GA + least-squares identification on the data of one stop (run spread).

    Parameters
    ----------
    cond
        per-condition preprocessed stop file (``mu_v(run, sliding_speed)``).
    cfg
        the ``identify:`` section.
    campaign, temp
        wildcards (seed keys).
    run
        run number of the stop.

    Returns
    -------
    JSON-ready GA and refined result, or ``{"skipped": reason}`` for a stop with fewer
    points than parameters.
    """
    d = load_mu_v(cond, cfg.velocity)
    model = cfg.model_obj()
    sel = d["runs"] == int(run)
    if sel.sum() < model.k:
        # a stop too short to identify the law alone is recorded, not fatal: the pooled
        # identification still uses its points
        reason = f"{int(sel.sum())} finite mu_v points, fewer than the {model.k} parameters"
        log.warning("run %s skipped: %s", run, reason)
        return {"model": model.name, "run": int(run), "n_points": int(sel.sum()), "skipped": reason}
    v, mu = d["v"][sel], d["mu"][sel]
    rng = _rng(cfg, campaign, temp, "run", int(run))
    from brakefiv.identify.api import fit

    g, ref = fit(model, v, mu, cfg.ga, rng, cfg.search_box(model, v, mu))
    return {
        "model": model.name,
        "run": int(run),
        "n_points": int(v.size),
        "ga": {"params": model.as_dict(g.params), "ssr": g.ssr, "generations": g.generations},
        "refined": ref.to_dict(model),
        "fit": fit_measures(mu, model(ref.params, v), model.k),
    }


def de_job(cond: str, cfg: StageConfig, campaign: str, temp: str) -> dict[str, Any]:
    """``differential_evolution`` on the pooled data (same SSR and bounds as the GA).

    The wall time is logged, not returned (outputs stay bit-identical).
    """
    d = load_mu_v(cond, cfg.velocity)
    model = cfg.model_obj()
    seed = _int_seed(_rng(cfg, campaign, temp, "de"))
    from brakefiv.identify.de import run_de

    res = run_de(model, d["v"], d["mu"], cfg.search_box(model, d["v"], d["mu"]), seed, **cfg.de)
    log.info("DE: SSR %.6g, %d evaluations, %.2f s", res["ssr"], res["evaluations"], res["wall_time_s"])
    res.pop("wall_time_s")
    res["model"] = model.name
    res["seed"] = seed
    res["settings"] = dict(cfg.de)
    return res


def compare_job(cond: str, cfg: StageConfig, campaign: str, temp: str) -> dict[str, Any]:
    """Held-out comparison of paper A's law and its viscous extension (simplest first) on the stops
    (``identify.box: paper``), or the selection among every law of the registry and its nested
    forms (``identify.box: data``, :func:`brakefiv.identify.select.select_law`, held-out unit:
    the stop runs).

    Parameters
    ----------
    cond
        per-condition preprocessed stop file (``mu_v(run, sliding_speed)``).
    cfg
        the ``identify:`` section.
    campaign, temp
        wildcards (seed keys).

    Returns
    -------
    Output of :func:`brakefiv.identify.compare.heldout_compare` plus its settings.
    """
    d = load_mu_v(cond, cfg.velocity)
    if cfg.box == "data":
        from brakefiv.identify.select import select_law

        sel = select_law(d["v"], d["mu"], d["runs"], cfg.select, quantity="mu", velocity="linear")
        out = sel.to_dict()
        out["rule"].pop("seconds", None)  # wall times stay in the log: outputs are bit-identical
        log.info("selection: %s", out["verdict"])
        out["settings"] = {k: getattr(cfg.select, k) for k in cfg.select.__dataclass_fields__}
        return out
    models = sorted((cfg.model_obj(n) for n in PAPER_MODELS), key=lambda m: m.k)
    rng = _rng(cfg, campaign, temp, "compare")
    from brakefiv.identify.compare import heldout_compare

    out = heldout_compare(
        models, d["v"], d["mu"], d["runs"], cfg.compare_ga, rng, folds=cfg.folds, z=cfg.z, box=cfg.search_box
    )
    out["settings"] = {
        "folds": cfg.folds,
        "z": cfg.z,
        "ga": {"population": cfg.compare_ga.population, "generations": cfg.compare_ga.generations},
    }
    return out


def _spread(model: FrictionModel, items: list[dict[str, Any]], key: str, best_i: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for p in model.params:
        vals = [it[key]["params"][p] if key else it["params"][p] for it in items]
        out[p] = describe(vals, best=vals[best_i])
    return out


def _seed_spread(model: Any, seeds: list[dict[str, Any]], best_seed: int) -> dict[str, Any]:
    """Statistics of the seed-spread GA runs (parameters, fit measures, cost)."""
    seed_fit = [s["fit"] for s in seeds]
    return {
        "n": len(seeds),
        "best_seed": int(seeds[best_seed]["seed_index"]),
        "params": _spread(model, seeds, "", best_seed),
        "e_pct": describe([f["e_pct"] for f in seed_fit], best=seed_fit[best_seed]["e_pct"]),
        "e_sum_pct": describe([f["e_sum_pct"] for f in seed_fit], best=seed_fit[best_seed]["e_sum_pct"]),
        "r2_pct": describe([f["r2_pct"] for f in seed_fit], best=seed_fit[best_seed]["r2_pct"]),
        "ssr": describe([s["ssr"] for s in seeds], best=seeds[best_seed]["ssr"]),
        "generations": describe([s["generations"] for s in seeds]),
        "evaluations": describe([s["evaluations"] for s in seeds]),
    }


def _run_spread(model: Any, runs: list[dict[str, Any]], skipped: list[Any], best_run: int) -> dict[str, Any]:
    """Statistics of the per-run identifications (refined parameters, fit measures)."""
    run_fit = [r["fit"] for r in runs]
    return {
        "n": len(runs),
        "skipped_runs": skipped,
        "params": _spread(model, runs, "refined", best_run) if runs else {},
        "e_pct": describe([f["e_pct"] for f in run_fit]) if runs else {},
        "e_sum_pct": describe([f["e_sum_pct"] for f in run_fit]) if runs else {},
        "r2_pct": describe([f["r2_pct"] for f in run_fit]) if runs else {},
    }


def _comparison(compare: dict[str, Any], cfg: StageConfig) -> dict[str, Any]:
    """The model comparison's summary: the law selection's with a data box, else the
    information criteria and held-out RMSE of the registry laws."""
    return (
        _selection_summary(compare)
        if cfg.box == "data"
        else {
            k: compare[k]
            for k in (
                "preferred",
                "aic_preferred",
                "bic_preferred",
                "heldout_rmse",
                "pairs",
                "unit",
                "folds",
            )
        }
    )


def _refine(
    model: Any, d: Mapping[str, Any], x_best: np.ndarray, cfg: StageConfig, rng: np.random.Generator
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The least-squares refinement of the best GA individual on the pooled data, with its
    uncertainty and identifiability (:func:`brakefiv.identify.api.identify`, the GA is not
    rerun), and its quality gate."""
    v, mu = d["v"], d["mu"]
    # GA is not rerun: refine + uncertainty from the best GA individual of the seeds
    settings = cfg.settings
    from brakefiv.identify.api import identify

    box = cfg.search_box(model, v, mu)
    res = identify(model, v, mu, d["runs"], settings, rng, box, ga_start=x_best)
    quality = gate_fit(
        model.params,
        np.array([res["refined"]["params"][p] for p in model.params]),
        box,
        res["refined_fit"]["r2_pct"],
        bool(res["refined"]["success"]),
        cfg.quality,
        bias=binned_bias(
            v,
            mu - model(np.array(list(res["refined"]["params"].values())), v),
            cfg.quality.bias_bins,
            cfg.quality.bias_floor * float(np.max(np.abs(mu))),
        ),
    )
    return res, quality


def _params_document(
    model: Any,
    res: Mapping[str, Any],
    quality: Mapping[str, Any],
    x_best: np.ndarray,
    compare: dict[str, Any],
    v: np.ndarray,
    mu: np.ndarray,
    cfg: StageConfig,
    campaign: str,
    temp: str,
) -> dict[str, Any]:
    """``params.json``, the dynamics stage's contract: the refined law with its standard errors,
    fit, identifiability and quality gate (with a data box: the selected law's)."""
    law = Friction.of(model.name, res["refined"]["params"])
    params = law.to_document() | {
        "velocity_meaning": VELOCITY,
        "estimate": "least-squares refinement of the best of the seed-spread GA runs on the pooled mu-v data",
        "se": res["refined"]["se"],
        "ga_best": model.as_dict(x_best),
        "fit": {k: res["refined_fit"][k] for k in ("e_pct", "e_sum_pct", "r2_pct", "rmse", "n")},
        "identifiable": {p: res["identifiability"][p]["identifiable"] for p in model.params},
        "quality": {"passed": quality["passed"], "reasons": quality["reasons"]},
        "temperature": float(temp),
        "campaign": campaign,
    }
    if cfg.box == "data":
        params = _selected_params(compare, params, v, mu)
    return params


def summary_job(
    cond: str,
    seeds: list[dict[str, Any]],
    runs: list[dict[str, Any]],
    de: dict[str, Any],
    compare: dict[str, Any],
    cfg: StageConfig,
    campaign: str,
    temp: str,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Statistics of both spreads, refinement of the best GA seed, uncertainty, identifiability, gates.

    Parameters
    ----------
    cond
        per-condition preprocessed stop file.
    seeds, runs
        outputs of :func:`seed_job` and :func:`run_job`.
    de, compare
        outputs of :func:`de_job` and :func:`compare_job`.
    cfg
        the ``identify:`` section.
    campaign, temp
        wildcards.

    Returns
    -------
    ``(summary, params)``; ``params`` is the dynamics-stage contract: the least-squares
    refinement of the best of the seed-spread GA runs on the pooled data, with its
    quality gate ``quality: {passed, reasons}`` (:mod:`brakefiv.identify.quality`;
    ``summary["quality"]`` adds the criteria and measured values).
    """
    d = load_mu_v(cond, cfg.velocity)
    model = cfg.model_obj()
    v, mu = d["v"], d["mu"]
    skipped = [r["run"] for r in runs if "skipped" in r]
    runs = [r for r in runs if "skipped" not in r]
    best_seed = int(np.argmin([s["ssr"] for s in seeds]))
    x_best = np.array([seeds[best_seed]["params"][p] for p in model.params])
    rng = _rng(cfg, campaign, temp, "summary")
    res, quality = _refine(model, d, x_best, cfg, rng)
    best_run = int(np.argmin([r["fit"]["ssr"] / r["fit"]["n"] for r in runs])) if runs else 0
    summary: dict[str, Any] = {
        "model": model.name,
        "campaign": campaign,
        "temperature": float(temp),
        "velocity": VELOCITY,
        "n_points": int(v.size),
        "n_runs": len(d["run_ids"]),
        "seed_spread": _seed_spread(model, seeds, best_seed),
        "run_spread": _run_spread(model, runs, skipped, best_run),
        "ga_best": {"params": model.as_dict(x_best), "fit": seeds[best_seed]["fit"]},
        "refined": res["refined"],
        "refined_fit": res["refined_fit"],
        "profile": res.get("profile"),
        "bootstrap": res.get("bootstrap"),
        "identifiability": res["identifiability"],
        "quality": quality,
        "differential_evolution": {
            k: de[k] for k in ("params", "ssr", "evaluations", "iterations", "success")
        },
        "ga_vs_de": {
            "ga_best_ssr": seeds[best_seed]["ssr"],
            "ga_evaluations": seeds[best_seed]["evaluations"],
            "de_ssr": de["ssr"],
            "de_evaluations": de["evaluations"],
            "refined_ssr": res["refined"]["ssr"],
        },
        "model_comparison": _comparison(compare, cfg),
    }
    params = _params_document(model, res, quality, x_best, compare, v, mu, cfg, campaign, temp)
    return summary, params


def _selection_summary(doc: dict[str, Any]) -> dict[str, Any]:
    """The selection's result for ``summary.json`` (``identify.box: data``)."""
    keys = ("selected", "verdict", "aic_preferred", "bic_preferred", "heldout_unit", "n_units", "rule")
    out = {k: doc.get(k) for k in keys}
    out["heldout_mse"] = {k: c["heldout"]["mse"] for k, c in doc["candidates"].items() if c.get("heldout")}
    # the keys of the paper path's comparison that the methods table reads
    out |= {
        "preferred": doc.get("selected"),
        "unit": doc.get("heldout_unit"),
        "heldout_rmse": {k: float(np.sqrt(x)) for k, x in out["heldout_mse"].items()},
    }
    return out


def _selected_params(
    doc: dict[str, Any], paper: dict[str, Any], v: np.ndarray, mu: np.ndarray
) -> dict[str, Any]:
    """``params.json`` of the law the selection chose (``identify.box: data``).

    The law block is :meth:`brakefiv.laws.Friction.to_document` of the selected form (its held
    parameters at their values); with no adequate law, the eq. (1) fit of the stage stands with
    ``quality.passed: false`` and the selection's verdict as the reason.
    """
    sel = doc.get("selected")
    if sel is None:
        return paper | {
            "selection": {"selected": None, "verdict": doc["verdict"]},
            "quality": {"passed": False, "reasons": [doc["verdict"]]},
        }
    c = doc["candidates"][sel]
    law = Friction.from_document(doc["friction"], "selection")
    ivs = doc.get("intervals_95", {})
    yhat = law(v)
    sst = float(np.sum((mu - mu.mean()) ** 2))
    return law.to_document() | {
        "velocity_meaning": VELOCITY,
        "estimate": (
            "generalised least squares (AR(1) noise) of the law selected among the registry's laws and their "
            "nested forms on the pooled mu-v data (identify.box: data; held-out unit: the stops)"
        ),
        "form": sel,
        "held": c["held"],
        "intervals_95": ivs,
        "terms": c["terms"],
        "fit": {
            "r2_pct": float(100.0 * (1.0 - np.sum((mu - yhat) ** 2) / sst)) if sst > 0 else None,
            "rmse": c["rmse"],
            "n": int(mu.size),
        },
        "identifiable": {
            p: not (iv["open_low"] or iv["open_high"]) for p, iv in ivs.items() if " - " not in p
        },
        "quality": {"passed": True, "reasons": []},
        "selection": {"selected": sel, "verdict": doc["verdict"], "findings": c["findings"]},
        "eq1_fit": {"params": paper["params"], "quality": paper["quality"]},
        "temperature": paper["temperature"],
        "campaign": paper["campaign"],
    }


@dataclass(frozen=True)
class TemperatureFiles:
    """The output files of the identification of one temperature (:func:`temperature_job`).

    Attributes
    ----------
    seeds, runs
        JSON lists: the :func:`seed_job` result of every GA seed (1..n) and the
        :func:`run_job` result of every stop run, in order. One file each, so that the
        job's outputs do not depend on the seed and run counts (a new count then reruns
        the job through its params, whatever the target).
    de, compare, summary, params
        The JSON outputs of :func:`de_job`, :func:`compare_job` and :func:`summary_job`.
    """

    seeds: str
    runs: str
    de: str
    compare: str
    summary: str
    params: str


def _fit_step(step: tuple[str, int], args: tuple[str, StageConfig, str, str]) -> dict[str, Any]:
    """One seed (``("seed", i)``) or run (``("run", r)``) fit of :func:`temperature_job`."""
    cond, fit, campaign, temp = args
    kind, k = step
    return (seed_job if kind == "seed" else run_job)(cond, fit, campaign, temp, k)


def temperature_job(
    cond: str,
    configs: dict[str, StageConfig],
    campaign: str,
    temp: str,
    n_seeds: int,
    run_ids: list[int],
    files: TemperatureFiles,
    workers: int = 1,
) -> dict[str, Any]:
    """Identify one temperature in one process: every seed, every run, DE, comparison, summary.

    The steps are those of :func:`seed_job`, :func:`run_job`, :func:`de_job`,
    :func:`compare_job` and :func:`summary_job`, each with its own part of the config
    (``configs`` keys ``"fit"``, ``"de"``, ``"compare"``, ``"summary"``) and each with its
    own keyed random stream, so the files written are those the separate steps write;
    :func:`summary_job` reads the intermediate files back, as a separate job would
    (the results are those of the former per-seed and per-run jobs, bit for bit).

    Parameters
    ----------
    cond
        per-condition preprocessed stop file.
    configs
        the parts of the ``identify:`` section each step uses.
    campaign, temp
        campaign name and temperature (wildcard string).
    n_seeds
        number of GA seeds (1 ... n_seeds).
    run_ids
        the stop runs of the condition (one fit each).
    files
        where to write.
    workers
        processes for the seed and run fits (``threads`` of the rule); the results do not
        depend on it (each fit draws from its own keyed stream; tested).

    Returns
    -------
    dict
        The ``params.json`` content.
    """
    from brakefiv.io import read_json, write_json

    if n_seeds < 1 or not run_ids:
        raise ConfigError(f"T={temp}: identification needs >= 1 seed and >= 1 run ({n_seeds}, {run_ids})")
    fit = configs["fit"]
    seeds = list(range(1, n_seeds + 1))
    from brakefiv.parallel import fork_map

    steps = [("seed", i) for i in seeds] + [("run", r) for r in run_ids]
    load_mu_v(cond, fit.velocity)  # read once; the forked workers inherit it
    fits = fork_map(lambda step: _fit_step(step, (cond, fit, campaign, temp)), steps, workers)
    seed_fits, run_fits = fits[: len(seeds)], fits[len(seeds) :]
    write_json(files.seeds, seed_fits)
    write_json(files.runs, run_fits)
    write_json(files.de, de_job(cond, configs["de"], campaign, temp))
    write_json(files.compare, compare_job(cond, configs["compare"], campaign, temp))
    summary, params = summary_job(
        cond,
        read_json(files.seeds),
        read_json(files.runs),
        read_json(files.de),
        read_json(files.compare),
        configs["summary"],
        campaign,
        temp,
    )
    write_json(files.summary, summary)
    write_json(files.params, params)
    return params
