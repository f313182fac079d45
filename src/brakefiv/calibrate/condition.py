"""One calibration: a stop condition's training runs -> the calibration document with its draws.

:func:`calibrate_condition` (rule ``calibrate_vibration``, docs/calibration.md):

1. the training runs of the held-out split (:func:`brakefiv.split.heldout_split`,
   ``calibrate.heldout_every``) and the friction law identified on them (``params_train.json``);
2. the assignment of the spectral peaks to the tangential mode and the normal mode's imprint
   (:func:`brakefiv.calibrate.data.starts`) and the speed bins where the mode self-excites (a
   limit cycle: the linear response cannot give its level), from a first fit of
   ``default_family`` over every bin per candidate assignment (the lowest BIC wins): bins with
   an effective damping ratio below zero somewhere in them are left out of every RMS fit
   (``self_excited_bins``), the same bins for every family;
3. the central fit of every forcing family of ``calibrate.families``
   (:func:`brakefiv.calibrate.fit.profile_fit`), its damping profiled around the first fit's;
4. the family chosen by held-out likelihood: ``cv_folds`` folds of the training runs (by run
   number), each family refitted on the other folds and scored on the held-out fold's mean PSD
   and RMS per bin (their Gaussian log-likelihood ``-(n_1 ln s_1^2 + n_2 ln s_2^2) / 2``,
   summed over folds); a family whose fit puts a damping ratio, a level or the floor at its
   bound is not chosen while another is left;
5. the predictive draws: the friction law's bootstrap samples over the training runs, and for
   each the model's parameters moved along their sensitivity to the law
   (:func:`brakefiv.calibrate.fit.laplace`) plus their own bootstrap over the training runs
   (:func:`run_bootstrap`: the fitted means resampled by run, the fit linearised). The fit's
   curvature (``(J^T J)^-1`` with the residuals' own scale) is not the parameters' sampling
   error: a run's level scatters as a whole (about 1 dB on the virtual rig, 0.2 dB within a
   run), so the training mean's error is common to every bin and band, and a smooth model
   fitted to it takes it up in its level while its residuals stay small; only a resampling of
   the runs sees it (docs/calibration.md, "Predictive distribution");
6. the checks: a damping ratio, a level or the floor at its bound is a failed calibration
   (``status: failed`` with the reasons), not a result.

Nothing measured enters a prediction except these numbers: no spectrum or envelope is copied.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from brakefiv.calibrate.data import Condition, read_condition, starts, stop_data
from brakefiv.calibrate.fit import FitResult, Layout, Problem, fit_at, laplace, profile_fit
from brakefiv.calibrate.forcing import Forcing, parse_family
from brakefiv.calibrate.friction import friction_draws, load_law
from brakefiv.calibrate.model import Mode
from brakefiv.errors import ConfigError, InputDataError
from brakefiv.laws import Friction
from brakefiv.parallel import fork_map
from brakefiv.seeds import rng as make_rng

__all__ = [
    "FORMAT",
    "folds",
    "select_family",
    "draws",
    "calibrate_condition",
    "read_calibration",
    "central_mode",
    "draw_modes",
]

FORMAT = "brakefiv-vibration-calibration/2"


def _layout(fam: str, data: Any, cfg: Mapping[str, Any]) -> Layout:
    d = cfg["damping"]
    return Layout(fam, data.normal is not None, data.band, (float(d["min"]), float(d["max"])))


def _grid(cfg: Mapping[str, Any]) -> np.ndarray:
    d = cfg["damping"]
    return np.geomspace(float(d["search_min"]), float(d["search_max"]), int(d["points"]))


def folds(runs: np.ndarray, k: int) -> list[np.ndarray]:
    """``k`` folds of the run numbers ``runs`` (indices into them): by run order, every k-th run."""
    order = np.argsort(runs, kind="stable")
    return [np.sort(order[i::k]) for i in range(k) if order[i::k].size]


def _cv_score(
    cond: Condition,
    rows: np.ndarray,
    test: np.ndarray,
    start: dict[str, Any],
    fitted: FitResult,
    law: Friction,
    cfg: Mapping[str, Any],
) -> tuple[float, int, float, int]:
    """A family refitted on ``rows`` without ``test`` (from its central fit, at its damping)
    and scored on ``test``: (PSD sum of squares over the bands, bands, rms^2 sum of squares, bins)."""
    train_k = np.setdiff1d(rows, test)
    dk, _ = stop_data(cond, train_k, cfg, start)
    pk = Problem(dk, fitted.layout, law)
    x, _, _, _ = fit_at(pk, fitted.x, passes=1)
    dt, _ = stop_data(cond, test, cfg, start)
    pt = Problem(dt, fitted.layout, law)
    resp = pt.response(x)
    r1, r2 = pt.psd_residuals(x, resp), pt.rms_residuals(x, resp)
    return float(np.sum(r1**2)), dt.n_bands, float(np.sum(r2**2)), int(r2.size)


def select_family(
    cond: Condition,
    rows: np.ndarray,
    start: dict[str, Any],
    fits: Mapping[str, FitResult],
    law: Friction,
    cfg: Mapping[str, Any],
    workers: int = 1,
) -> tuple[str, dict[str, Any]]:
    """The family with the highest held-out log-likelihood over folds of the training runs
    (module docstring); returns (family, table of every family's scores)."""
    k = min(int(cfg["cv_folds"]), rows.size)
    table: dict[str, Any] = {}
    if k < 2:
        fam = str(cfg["default_family"])
        for f, r in fits.items():
            table[f] = {"cv_log_likelihood": None, "objective": r.objective, "at_bound": r.at_bound}
        return (fam if fam in fits else next(iter(fits))), {
            "folds": 0,
            "families": table,
            "rule": "default_family (fewer than 2 training runs)",
        }
    fl = [rows[i] for i in folds(cond.runs[rows], k)]
    jobs = [(f, i) for f in fits for i in range(len(fl))]

    def one(job: tuple[str, int]) -> tuple[float, int, float, int] | None:
        f, i = job
        try:
            return _cv_score(cond, rows, fl[i], start, fits[f], law, cfg)
        except InputDataError:
            return None

    out = fork_map(one, jobs, workers)
    best, best_ll = None, -math.inf
    for f in fits:
        parts = [o for (ff, _), o in zip(jobs, out, strict=True) if ff == f and o is not None]
        if not parts:
            table[f] = {
                "cv_log_likelihood": None,
                "objective": fits[f].objective,
                "at_bound": fits[f].at_bound,
            }
            continue
        s1 = sum(p[0] for p in parts) / max(sum(p[1] for p in parts), 1)
        s2 = sum(p[2] for p in parts) / max(sum(p[3] for p in parts), 1)
        n1, n2 = sum(p[1] for p in parts), sum(p[3] for p in parts)
        ll = -0.5 * (n1 * math.log(max(s1, 1e-12)) + n2 * math.log(max(s2, 1e-12)))
        table[f] = {
            "cv_log_likelihood": ll,
            "cv_psd_log_rms_residual": math.sqrt(s1),
            "cv_rms_log_rms_residual": math.sqrt(s2),
            "objective": fits[f].objective,
            "at_bound": fits[f].at_bound,
        }
        if not fits[f].at_bound and ll > best_ll:
            best, best_ll = f, ll
    if best is None:  # every family binds: the best of them, and the calibration fails
        scored = [f for f in fits if table[f]["cv_log_likelihood"] is not None] or list(fits)
        best = max(scored, key=lambda f: table[f]["cv_log_likelihood"] or -math.inf)
    return best, {
        "folds": len(fl),
        "families": table,
        "rule": "highest held-out log-likelihood over folds of the training runs",
    }


def run_bootstrap(
    cond: Condition,
    rows: np.ndarray,
    data: Any,
    fitted: FitResult,
    law: Friction,
    jacobian: np.ndarray,
    n: int,
    rng: np.random.Generator,
) -> np.ndarray:
    """``n`` bootstrap changes of the fitted parameters over the training runs ``rows``.

    Each replicate resamples the training runs with replacement, forms the fit's means again
    (the mean PSD, the mean rms^2 per bin, the bins' energies; the geometry, the peak
    assignment, the fitted bins and the family kept) and moves the parameters by the
    linearised refit ``dx = -J^+ (r_b - r_0)`` (``J`` the Jacobian of the scaled residuals,
    :func:`brakefiv.calibrate.fit.laplace`; parameters at a bound stay there). Returns (n,
    parameters); zeros with fewer than two training runs.
    """
    lay = fitted.layout
    out = np.zeros((n, lay.size))
    free = np.flatnonzero(np.any(jacobian != 0.0, axis=0))
    if rows.size < 2 or free.size == 0 or n <= 0:
        return out
    prob = Problem(data, lay, law)
    resp = prob.response(fitted.x)

    def resid(d: Any) -> np.ndarray:
        prob.data = d
        return np.concatenate(
            [
                prob.psd_residuals(fitted.x, resp) / fitted.s_psd,
                prob.rms_residuals(fitted.x, resp) / fitted.s_rms,
            ]
        )

    r0 = resid(data)
    pinv = np.linalg.pinv(jacobian[:, free])
    sel = (cond.f >= data.band[0]) & (cond.f <= data.band[1])
    m0 = data.measured
    for b in range(n):
        rb = rows[rng.integers(0, rows.size, size=rows.size)]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            psd = np.nanmean(cond.psd[rb][:, sel], axis=0)
            win, rms = cond.windows[rb], cond.rms[rb]
            rms2 = np.nanmean(np.where(win > 0, rms**2, np.nan), axis=0)
        log_psd = np.where(np.isfinite(psd) & (psd > 0), np.log(np.where(psd > 0, psd, 1.0)), data.log_psd)
        rms2 = np.where(m0 & np.isfinite(rms2) & (rms2 > 0), rms2, data.rms2)
        energy = np.nansum(rms**2 * win, axis=0)
        db = replace(data, log_psd=log_psd, rms2=rms2, energy=energy)
        out[b, free] = -pinv @ (resid(db) - r0)
    prob.data = data
    return out


def draws(
    data: Any,
    fitted: FitResult,
    law: Friction,
    friction_doc: Mapping[str, Any],
    n: int,
    rng: np.random.Generator,
    cond: Condition | None = None,
    rows: np.ndarray | None = None,
) -> dict[str, Any]:
    """``n`` draws of (friction law, model parameters) (module docstring, item 5).

    With the condition ``cond`` and its training rows ``rows`` (two or more runs) the model's
    own part is :func:`run_bootstrap`; otherwise (one training run) a normal draw of the fit's
    curvature covariance, the only estimate left.
    """
    lap = laplace(data, fitted, law)
    _, theta = friction_draws(friction_doc, n, rng)
    dtheta = theta - law.theta[None, :]
    cov = lap["covariance"]
    if cond is not None and rows is not None and rows.size >= 2:
        own = run_bootstrap(cond, rows, data, fitted, law, lap["jacobian"], n, rng)
        method = "bootstrap over the training runs (linearised refit)"
    else:
        w, v = np.linalg.eigh(0.5 * (cov + cov.T))
        root = v * np.sqrt(np.clip(w, 0.0, None))[None, :]
        own = rng.standard_normal((n, cov.shape[0])) @ root.T
        method = "normal draws of the fit's curvature covariance (fewer than two training runs)"
    x = fitted.x[None, :] + dtheta @ lap["sensitivity"].T + own
    lo, hi = fitted.layout.bounds()
    x = np.clip(x, lo + 1e-9, hi - 1e-9)
    own_cov = np.cov(own, rowvar=False) if n > 1 else np.zeros_like(cov)
    return {
        "names": fitted.layout.names,
        "friction_names": list(law.names),
        "friction": theta.tolist(),
        "x": x.tolist(),
        "covariance": np.atleast_2d(own_cov).tolist(),
        "covariance_method": method,
        "curvature_covariance": cov.tolist(),
        "friction_sensitivity": lap["sensitivity"].tolist(),
    }


def _fit_families(
    cond: Any, rows: np.ndarray, law: Any, cfg: Mapping[str, Any], workers: int
) -> tuple[str, dict[str, Any], dict[str, FitResult], Any, dict[str, Any]]:
    """The fits of a stop condition's training ``rows``: the assignment of the peaks to the
    modes and the self-excited bins from a first fit of the default family (lowest BIC over
    the candidate assignments), then every family profiled around the first fit's damping and
    the family chosen by held-out likelihood (:func:`select_family`). Returns the family, the
    selection document, the fits by family, the fitted data and the start."""
    try:
        grid = _grid(cfg)
        fams = list(cfg["families"])
        # the assignment of the peaks to the modes, and the bins where the mode self-excites,
        # from a first fit of the default family over every bin per candidate assignment
        best_first = None
        for cand in starts(cond, rows, cfg):
            dc, _ = stop_data(cond, rows, cfg, cand)
            fc = profile_fit(Problem(dc, _layout(str(cfg["default_family"]), dc, cfg), law), grid)
            n = dc.n_bands + int(dc.measured.sum())
            score = fc.objective + fc.layout.size * math.log(n)
            cand["first_fit_bic"] = score
            if best_first is None or score < best_first[0]:
                best_first = (score, cand, dc, fc)
        _, start, data, first = best_first
        resp = Problem(data, first.layout, law).response(first.x)
        self_excited = np.isfinite(resp.zeta_min) & (resp.zeta_min < 0.0)
        start["rms_mask"] = (~self_excited).tolist()
        data, start = stop_data(cond, rows, cfg, start)

        # every family profiled around the first fit's damping (the profile's shape is the
        # damping's, barely the family's): three points a factor 1.5 apart and the parabola
        z0 = first.mode.structural_damping_ratio
        local = [z0 / 1.5, z0, z0 * 1.5]

        def central(fam: str) -> FitResult:
            return profile_fit(Problem(data, _layout(fam, data, cfg), law), local)

        fits = dict(zip(fams, fork_map(central, fams, workers), strict=True))
        family, selection = select_family(cond, rows, start, fits, law, cfg, workers)
    except InputDataError as exc:
        raise InputDataError(f"{cond.path}: {exc}") from exc
    return family, selection, fits, data, start


def _tangential_block(
    mode: Any,
    best: FitResult,
    start: Mapping[str, Any],
    data: Any,
    family: str,
    m: float,
    zmin: float,
) -> dict[str, Any]:
    """The calibration's ``tangential`` block: the pad mode (frequency, damping, stiffness for
    the pad mass ``m`` [kg]), the peaks and bands of the start, and the forcing's parameters."""
    wn = mode.wn
    laws = mode.forcing.laws
    tangential = {
        "frequency": mode.frequency,
        "structural_damping_ratio": mode.structural_damping_ratio,
        "structural_damping": 2.0 * mode.structural_damping_ratio * m * wn,
        "stiffness": m * wn**2,
        "damping_ratio": float(start["damping_ratio"]),  # apparent: the single-SDOF width
        "apparent_damping_ratio": float(start["damping_ratio"]),
        "peak_frequency": float(start["tangential_peak"]),
        "dominant_frequency": float(start["dominant_frequency"]),
        "band_low": data.band[0],
        "band_high": data.band[1],
        "mode_band_low": float(start["mode_band"][0]),
        "mode_band_high": float(start["mode_band"][1]),
        "family": family,
        "level_model": family,
        "forcing_level": float(laws[0][0]),
        "speed_exponent": float(laws[0][1]),
        "components": [[float(a), float(b)] for a, b in laws],
        "gamma": float(mode.forcing.shape_params[0]) if mode.forcing.shape_kind == "power" else 0.0,
        "normal_share": float(mode.forcing.normal[2]) if mode.forcing.normal else 0.0,
        "normal_ratio": float(mode.forcing.normal[2] / max(1.0 - mode.forcing.normal[2], 1e-12))
        if mode.forcing.normal
        else 0.0,
        "floor": float(mode.forcing.floor),
        "psd_log_rms_residual": best.s_psd,
        "level_log_rms_residual": best.s_rms,
        "min_effective_damping_ratio": zmin,
        "damping_profile": best.profile,
    }
    if mode.forcing.normal is not None:
        tangential["normal_frequency"] = float(mode.forcing.normal[0])
        tangential["normal_damping_ratio"] = float(mode.forcing.normal[1])
    return tangential


def _uncertainty_block(best: FitResult, mode: Any, sd: Mapping[str, float]) -> dict[str, Any]:
    """Standard deviations of the main parameters from the draws' spread ``sd`` of the fit's
    log parameters."""
    laws = mode.forcing.laws
    return {
        "frequency": math.exp(best.x[0]) * sd.get("log_frequency", math.nan),
        "structural_damping_ratio": mode.structural_damping_ratio
        * sd.get("log_structural_damping_ratio", math.nan),
        "forcing_level": laws[0][0] * sd.get("log_level_1", math.nan),
        "speed_exponent": sd.get("speed_exponent_1", math.nan),
        "log_parameters": sd,
    }


#: Units of the calibration document's quantities.
_DOCUMENT_UNITS = {
    "frequency": "Hz",
    "damping_ratio": "1",
    "structural_damping": "N s m-1",
    "stiffness": "N m-1",
    "forcing_level": "m2 s-4 Hz-1 (acceleration-equivalent force PSD at f_n and v_ref)",
    "speed_exponent": "1 (S_ex ~ v^b)",
    "gamma": "1 (S_ex ~ f^-gamma)",
    "reference_speed": "km/h",
    "draws.x": "the fit's parameter vector (names in draws.names: natural logs of f_n [Hz], "
    "zeta_s, N_0, levels [m2 s-4 Hz-1]; the logit of the normal share; shape and speed "
    "exponents [1])",
}


def calibrate_condition(
    path: str | os.PathLike[str],
    friction_doc: Mapping[str, Any],
    cfg: Mapping[str, Any],
    campaign: str,
    workers: int = 1,
) -> dict[str, Any]:
    """Calibration document (``brakefiv-vibration-calibration/2``) of one stop condition file.

    ``friction_doc`` the training-run friction document (``params_train.json``); ``cfg`` the
    ``calibrate:`` section plus ``pad_mass`` [kg] (the model's, ``simulate.rig.pad_mass``);
    ``workers`` processes for the families' fits and folds (the document does not depend on
    it). InputDataError names the file and the variable for a file that lacks what it needs.
    """
    for fam in cfg["families"]:
        parse_family(fam)
    if str(cfg["default_family"]) not in cfg["families"]:
        raise ConfigError(f"calibrate.default_family {cfg['default_family']!r} is not in calibrate.families")
    cond = read_condition(path, cfg)
    train = cond.train_mask(int(cfg["heldout_every"]))
    rows = np.flatnonzero(train)
    law = load_law(friction_doc)
    family, selection, fits, data, start = _fit_families(cond, rows, law, cfg, workers)
    best = fits[family]
    gen = make_rng(int(cfg["seed"]), "vibration-calibration", campaign, cond.ambient_temperature)
    dr = draws(data, best, law, friction_doc, int(cfg["draws"]), gen, cond, rows)
    mode = best.mode
    m = float(cfg["pad_mass"])
    geom = data.geom
    slopes = geom.slopes(law)
    with np.errstate(invalid="ignore"):
        zmin = float(np.nanmin(mode.zeta_eff(geom, slopes)))
    fdoc = mode.forcing.to_document()
    x = np.array(dr["x"])
    sd = (
        dict(zip(best.layout.names, np.std(x, axis=0, ddof=1).tolist(), strict=True))
        if x.shape[0] > 1
        else {}
    )
    reasons = [f"{n} at its bound" for n in best.at_bound]
    tangential = _tangential_block(mode, best, start, data, family, m, zmin)
    unc = _uncertainty_block(best, mode, sd)
    return {
        "format": FORMAT,
        "campaign": campaign,
        "ambient_temperature": cond.ambient_temperature,
        "source": os.path.basename(cond.path),
        "status": "failed" if reasons else "ok",
        "reasons": reasons,
        "training_runs": [int(r) for r in cond.runs[train]],
        "heldout_runs": [int(r) for r in cond.runs[~train]],
        "geometry": {
            "friction_radius": cond.friction_radius,
            "wheel_radius": cond.wheel_radius,
            "clamp_force": cond.clamp_force,
            "nominal_speed": cond.nominal_speed,
            "sampling_rate": cond.sampling_rate,
        },
        "pad_mass": m,
        "reference_speed": cond.nominal_speed,
        "friction": {**law.to_document(), "fitted_on": friction_doc.get("fitted_on", "unknown")},
        "tangential": tangential,
        "forcing": fdoc,
        "uncertainty": unc,
        "selection": selection,
        "self_excited_bins": [
            float(v) for v, e in zip(cond.speed, np.logical_not(start["rms_mask"]), strict=True) if e
        ],
        "draws": dr,
        "settings": {
            "speed_subdivisions": int(cfg["speed_subdivisions"]),
            "psd_bands_per_octave": float(cfg["psd_bands_per_octave"]),
            "damping_bounds": [float(cfg["damping"]["min"]), float(cfg["damping"]["max"])],
            "normal_start": None if data.normal is None else [float(data.normal[0]), float(data.normal[1])],
        },
        "units": dict(_DOCUMENT_UNITS),
    }


def read_calibration(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A calibration document written by :func:`calibrate_condition` (InputDataError if not).

    Parameters
    ----------
    path : str or os.PathLike
        ``vibration.json`` of the calibration stage.

    Returns
    -------
    dict
        The calibration document (``brakefiv-vibration-calibration/2``).
    """
    from brakefiv.io import read_json

    try:
        d = read_json(path)
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{path}: cannot read vibration calibration ({exc})") from exc
    if not isinstance(d, dict) or d.get("format") != FORMAT:
        raise InputDataError(f"{path}: key 'format' must be {FORMAT!r}")
    for k in ("frequency", "structural_damping", "stiffness", "structural_damping_ratio"):
        v = d.get("tangential", {}).get(k)
        if not isinstance(v, int | float) or not math.isfinite(v):
            raise InputDataError(f"{path}: tangential.{k} must be a finite number, got {v!r}")
    for k in ("forcing", "draws", "friction"):
        if not isinstance(d.get(k), dict):
            raise InputDataError(f"{path}: missing object {k!r}")
    Forcing.from_document(d["forcing"], f"{path}: forcing")
    load_law(d["friction"])
    return d


def central_mode(cal: Mapping[str, Any]) -> Mode:
    """The calibration's central parameter set as a :class:`~brakefiv.calibrate.model.Mode`.

    Parameters
    ----------
    cal : Mapping
        A calibration document (:func:`read_calibration`).

    Returns
    -------
    Mode
        The pad mode of the calibration's central parameter set.
    """
    t = cal["tangential"]
    return Mode(
        float(t["frequency"]),
        float(t["structural_damping_ratio"]),
        Forcing.from_document(cal["forcing"]),
        load_law(cal["friction"]),
    )


def draw_modes(cal: Mapping[str, Any], n: int | None = None) -> list[Mode]:
    """The calibration's predictive draws as modes (the first ``n``; all by default).

    Parameters
    ----------
    cal : Mapping
        A calibration document.
    n : int or None
        Number of draws (all when None).

    Returns
    -------
    list of Mode
        One pad mode per predictive draw, in the document's order.
    """
    dr = cal["draws"]
    central = central_mode(cal)
    f0 = central.forcing
    lay = Layout(
        f0.family,
        f0.normal is not None,
        (float(f0.band[0]), float(f0.band[1])),
        tuple(cal["settings"]["damping_bounds"]),
    )
    if list(dr["names"]) != lay.names:
        raise InputDataError(
            f"calibration draws: parameter names {dr['names']} do not match family {f0.family!r}"
        )
    ns = cal["settings"].get("normal_start")
    normal = None if ns is None else (float(ns[0]), float(ns[1]))
    law = central.friction
    out = []
    rows = list(zip(dr["x"], dr["friction"], strict=True))
    for x, th in rows[: n if n is not None else len(rows)]:
        fr = Friction(law.law, tuple(float(v) for v in th), law.quantity, law.velocity)
        out.append(lay.mode(np.asarray(x, dtype=float), fr, normal, f0.v_ref, f0.speed_range))
    return out
