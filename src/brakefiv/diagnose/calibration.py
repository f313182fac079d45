"""The mission chain on paper A's own model (section ``calibration`` of brakefiv-diagnosis/1),
and the vibration comparison against the calibrated baseline.

Chain, per temperature with a stop, read from the simulate stage's ``stop.nc`` (which holds
both the model as published and the calibrated model, docs/brake-model.md section
"Calibrated vibration baseline"):

* ``baseline``: the model as published (pad mode from config ``simulate.rig``, no forcing):
  its pad frequency, its largest bin RMS, its Fig. 11 RMSE;
* ``wrong``: what it gets wrong, each with its size: ``silence`` (level of the measured
  vibration above the published model's, dB) and ``frequency`` (measured dominant frequency
  minus the published pad frequency, Hz and relative);
* ``causes``: ``uncalibrated_modes`` (the config's pad mode against the identified one) and
  ``missing_excitation`` (no forcing: the model is linearly stable and falls silent);
* ``extension``: the calibrated model (identified modal and forcing parameters with their
  bootstrap uncertainties);
* ``gain``: on the held-out runs, the RMSE, level and frequency errors of the published
  against the calibrated model.

:func:`compare_vibration` is the diagnosis' vibration-level / dominant-frequency comparison:
measured stop against the baseline simulation. Against the calibrated baseline a residual is
``unexplained`` only when the measurement lies outside the baseline's predictive interval
widened by the run-to-run scatter (docs/calibration.md, "Predictive distribution") and beyond
the model-form tolerance ``unexplained_db`` (the interval is the parameters' and the runs'
uncertainty, not the model's form: a well-measured 0.5 dB misfit is not a missing effect): the
interval of the mean level difference measured - model that ``stop.nc`` carries
(``level_difference_db_interval_all``), and for the dominant frequency the predicted dominant
peaks of probability ``>= predictive_branch_min_probability`` (``dominant_frequency_predicted``),
within ``unexplained_frequency`` (relative), unless the baseline's mean PSD has the measured
peak within ``unexplained_db`` of its maximum (two peaks of nearly equal height: a level
residual within the tolerance, not a frequency one). :func:`compare_drags` likewise against every
plausible branch (quiet or self-excited) of the drags' predictions. A baseline without
intervals (the model as published, or an older stop file) keeps the fixed criteria
``unexplained_db`` [dB] and ``unexplained_frequency``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.diagnose.registry import CALIBRATION_REGISTRY, CALIBRATION_WRONG, CalibrationContext
from brakefiv.diagnose.residuals import rms_residuals

__all__ = ["compare_vibration", "calibration_section", "compare_drags"]


def _open(path: str | os.PathLike[str]) -> xr.Dataset:
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def _welch_peak(ds: xr.Dataset, min_frequency: float) -> float | None:
    """Dominant frequency [Hz] of the stop file's pad acceleration trace (older files)."""
    if "pad_acceleration" not in ds or ds["time"].size <= 256:
        return None
    from scipy.signal import welch

    t = ds["time"].values.astype(float)
    a = ds["pad_acceleration"].values.astype(float)
    f, p = welch(a - a.mean(), fs=1.0 / float(t[1] - t[0]), nperseg=min(4096, a.size))
    band = f >= min_frequency
    return float(f[band][np.argmax(p[band])])


def _level_unexplained(
    sim: xr.Dataset | None, vsum: dict[str, Any], temp: float, which: str | None, cfg: Mapping[str, Any]
) -> list[dict[str, Any]]:
    """The stops' mean level difference against the baseline: outside its predictive interval
    and beyond the model-form tolerance (``unexplained_db``), or beyond the tolerance alone
    without an interval. Adds the interval to ``vsum``; returns the unexplained items."""
    unexplained: list[dict[str, Any]] = []
    interval = _interval(sim, "level_difference_db_interval_all")
    if interval is not None:
        vsum["predictive_interval_db"] = interval
        vsum["predictive_level"] = float(sim.attrs.get("predictive_level", float("nan")))
        vsum["baseline_status"] = sim.attrs.get("calibration_status", "ok")
    d_lev = vsum["mean_level_difference_db"]
    tol_db = float(cfg["unexplained_db"])
    if interval is not None:
        # said whether or not the model-form tolerance makes it "unexplained"
        vsum["inside_predictive_interval"] = bool(interval[0] <= d_lev <= interval[1])
        outside = (
            bool(vsum["bins_compared"]) and not (interval[0] <= d_lev <= interval[1]) and abs(d_lev) > tol_db
        )
        criterion = (
            f"mean level difference outside the baseline's {100 * vsum['predictive_level']:g} % predictive "
            f"interval [{interval[0]:.3g}, {interval[1]:.3g}] dB (parameter uncertainty and run-to-run "
            f"scatter) and beyond the model-form tolerance of {tol_db:g} dB"
        )
    else:
        outside = bool(vsum["bins_compared"]) and abs(d_lev) > cfg["unexplained_db"]
        criterion = f"|mean level difference| > {cfg['unexplained_db']:g} dB"
    if outside:
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "RMS of pad tangential acceleration against speed (stops), measured - baseline",
                "ambient_temperature": temp,
                "baseline_model": which,
                "criterion": criterion,
                "size": {
                    "mean_level_difference_db": d_lev,
                    "rms_level_difference_db": vsum["rms_level_difference_db"],
                    "run_to_run_std_db": vsum["run_to_run_std_db"],
                    **({"predictive_interval_db": interval} if interval is not None else {}),
                },
            }
        )
    return unexplained


def _predicted_peak_unexplained(
    entry: dict[str, Any],
    sim: xr.Dataset,
    peaks: list[dict[str, Any]],
    f_meas: float,
    f_base: float,
    rel: float,
    temp: float,
    which: str | None,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """The measured dominant frequency against the baseline's predicted dominant peaks: a
    mismatch unless a plausible peak is within ``unexplained_frequency`` or the baseline's PSD
    at the measured frequency is within ``unexplained_db`` of its maximum."""
    tol = cfg["unexplained_frequency"]
    unexplained: list[dict[str, Any]] = []
    p_min = float(sim.attrs.get("predictive_branch_min_probability", 0.05))
    entry["dominant_frequency"]["predicted_peaks"] = peaks
    match = _peak_match(f_meas, peaks, tol, p_min)
    entry["dominant_frequency"]["predicted_peak"] = match
    lvl_at = _level_at(sim, f_meas, tol)
    entry["dominant_frequency"]["baseline_level_at_measured_db"] = lvl_at
    # two peaks within the model-form tolerance of each other: a level residual, not a frequency one
    if match is None and not lvl_at >= -float(cfg["unexplained_db"]):
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "dominant frequency of the pad tangential acceleration (stops), "
                "measured vs baseline",
                "ambient_temperature": temp,
                "baseline_model": which,
                "criterion": f"the measured dominant frequency is not within {tol:g} (relative) of a "
                f"predicted dominant peak of probability >= {p_min:g}",
                "size": {
                    "measured_hz": f_meas,
                    "baseline_hz": f_base,
                    "relative_difference": rel,
                    "predicted_peaks": peaks,
                },
            }
        )
    return unexplained


def _peak_preference_unexplained(
    entry: dict[str, Any],
    sim: xr.Dataset,
    f: np.ndarray,
    runs_psd: np.ndarray,
    f_meas: float,
    f_base: float,
    rel: float,
    temp: float,
    which: str | None,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """A baseline without predicted peaks: the frequency mismatch counts only when the measured
    peak is significantly higher over runs than the one at the baseline's frequency
    (``signature_z``) and the baseline's PSD has no peak at the measured frequency."""
    tol = cfg["unexplained_frequency"]
    unexplained: list[dict[str, Any]] = []

    # is the measured preference for f_meas over f_base real? Per run, the level of the PSD
    # peak near f_meas over the one near f_base [dB]; its mean must exceed signature_z
    # standard errors, else the two peaks are equally high within the run-to-run scatter
    # and the "dominant" frequency is ambiguous (no unexplained mismatch)
    def peak(f0: float) -> np.ndarray:
        sel = np.abs(f - f0) <= 0.5 * tol * f0  # disjoint windows: |f_meas - f_base| > tol f_base
        return np.nanmax(runs_psd[:, sel], axis=1)

    with np.errstate(divide="ignore", invalid="ignore"):
        d = 10.0 * np.log10(peak(f_meas) / peak(f_base))
    d = d[np.isfinite(d)]
    z = float(np.mean(d) / (np.std(d, ddof=1) / np.sqrt(d.size))) if d.size > 1 else float("inf")
    entry["dominant_frequency"]["peak_preference_db"] = float(np.mean(d)) if d.size else float("nan")
    entry["dominant_frequency"]["peak_preference_z"] = z
    entry["dominant_frequency"]["ambiguous"] = bool(z < cfg["signature_z"])
    # does the baseline have the measured dominant peak, within unexplained_db of its own maximum?
    # (then the mismatch is one of relative peak heights, a level residual below the criterion)
    has_peak = False
    if "psd_acc_tangential_sim" in sim and "frequency" in sim.coords:
        fs_, ps_ = sim["frequency"].values, sim["psd_acc_tangential_sim"].values
        near = (np.abs(fs_ - f_meas) <= 0.5 * tol * f_meas) & np.isfinite(ps_)
        if near.any():
            lvl = float(10.0 * np.log10(np.nanmax(ps_[near]) / np.nanmax(ps_)))
            entry["dominant_frequency"]["baseline_level_at_measured_db"] = lvl
            has_peak = lvl >= -cfg["unexplained_db"]
    if z >= cfg["signature_z"] and not has_peak:
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "dominant frequency of the pad tangential acceleration (stops), "
                "measured vs baseline",
                "ambient_temperature": temp,
                "baseline_model": which,
                "criterion": f"|relative difference| > {tol:g}, the measured peak higher than the one at "
                f"the baseline's frequency by more than {cfg['signature_z']:g} standard errors over runs, "
                f"and no baseline peak there within {cfg['unexplained_db']:g} dB of its maximum",
                "size": {
                    "measured_hz": f_meas,
                    "baseline_hz": f_base,
                    "difference_hz": f_meas - f_base,
                    "relative_difference": rel,
                    "peak_preference_db": float(np.mean(d)),
                    "peak_preference_z": z,
                },
            }
        )
    return unexplained


def _frequency_unexplained(
    stop: xr.Dataset,
    sim: xr.Dataset,
    entry: dict[str, Any],
    temp: float,
    which: str | None,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """The measured stops' dominant frequency against the baseline's (its calibrated dominant
    frequency, else its Welch peak); adds ``dominant_frequency`` to ``entry`` and returns the
    unexplained items."""
    fmin = cfg["spectral"]["dominant_min_frequency"]
    f_base = sim.attrs.get("dominant_frequency_calibrated")
    f_base = float(f_base) if f_base is not None else _welch_peak(sim, fmin)
    if f_base is None or not np.isfinite(f_base):
        return []
    f = stop["frequency"].values
    runs_psd = stop["psd_acc_tangential"].transpose("run", "frequency").values
    pm = np.nanmean(runs_psd, axis=0)
    band = (f >= fmin) & (f <= cfg["spectral"]["dominant_max_frequency"])
    f_meas = float(f[band][np.argmax(pm[band])])
    rel = (f_meas - f_base) / f_base
    tol = cfg["unexplained_frequency"]
    entry["dominant_frequency"] = {
        "measured_hz": f_meas,
        "baseline_hz": f_base,
        "relative_difference": rel,
        "baseline_model": which,
    }
    peaks = _json_attr(sim, "dominant_frequency_predicted")
    if peaks is not None:
        return _predicted_peak_unexplained(entry, sim, peaks, f_meas, f_base, rel, temp, which, cfg)
    if abs(rel) <= tol:
        return []
    return _peak_preference_unexplained(entry, sim, f, runs_psd, f_meas, f_base, rel, temp, which, cfg)


def compare_vibration(
    stop: xr.Dataset, sim_path: str | os.PathLike[str] | None, temp: float, cfg: Mapping[str, Any]
) -> tuple[xr.Dataset, dict[str, Any], list[dict[str, Any]]]:
    """Measured stop vibration against the baseline simulation ``sim_path`` (None: none).

    Returns (residual Dataset of :func:`brakefiv.diagnose.residuals.rms_residuals`, entries
    for the diagnosis' ``baseline`` section, ``unexplained`` items). ``cfg`` the diagnose
    config (``unexplained_db``, ``unexplained_frequency``, ``signature_z``,
    ``spectral.dominant_min/max_frequency``). A frequency mismatch counts only when the
    measured dominant peak is significantly higher (over runs) than the measured PSD at the
    baseline's dominant frequency (two nearly equal peaks make the dominant frequency
    ambiguous) and the baseline's PSD has no peak at the measured frequency within
    ``unexplained_db`` of its maximum.
    """
    sim = None if sim_path is None else _open(sim_path)
    has = sim is not None and "rms_acc_tangential_sim" in sim
    vds, vsum = rms_residuals(
        stop,
        sim["speed_bin"].values if has else None,
        sim["rms_acc_tangential_sim"].values if has else None,
    )
    which = sim.attrs.get("prediction", "published") if sim is not None else None
    vsum["baseline_model"] = which
    entry: dict[str, Any] = {"vibration_rms": vsum}
    unexplained = _level_unexplained(sim, vsum, temp, which, cfg)
    if sim is None:
        return vds, entry, unexplained
    unexplained += _frequency_unexplained(stop, sim, entry, temp, which, cfg)
    return vds, entry, unexplained


def _json_attr(ds: xr.Dataset | None, name: str) -> Any:
    """A JSON-encoded attribute of ``ds`` (None when absent or unreadable)."""
    if ds is None or name not in ds.attrs:
        return None
    try:
        return json.loads(ds.attrs[name])
    except (TypeError, ValueError):
        return None


def _interval(ds: xr.Dataset | None, name: str) -> list[float] | None:
    """A ``[lower, upper]`` attribute of ``ds`` with finite ends (None otherwise)."""
    v = _json_attr(ds, name)
    if isinstance(v, list) and len(v) == 2 and all(isinstance(x, int | float) and np.isfinite(x) for x in v):
        return [float(v[0]), float(v[1])]
    return None


def _peak_match(f: float, peaks: list[dict[str, float]], tol: float, p_min: float) -> dict[str, float] | None:
    """The predicted peak of probability ``>= p_min`` within ``tol`` (relative) of ``f``, or None."""
    near = [
        p
        for p in peaks
        if p.get("probability", 0.0) >= p_min and abs(f - p["frequency"]) <= tol * p["frequency"]
    ]
    return max(near, key=lambda p: p["probability"]) if near else None


def _level_at(sim: xr.Dataset, f0: float, tol: float) -> float:
    """Level [dB] of the simulated mean PSD's highest value within ``tol / 2`` (relative) of ``f0``
    against its maximum (-inf without a simulated PSD there)."""
    if "psd_acc_tangential_sim" not in sim or "frequency" not in sim.coords:
        return float("-inf")
    fs_, ps_ = sim["frequency"].values, sim["psd_acc_tangential_sim"].values
    near = (np.abs(fs_ - f0) <= 0.5 * tol * f0) & np.isfinite(ps_)
    if not near.any():
        return float("-inf")
    return float(10.0 * np.log10(np.nanmax(ps_[near]) / np.nanmax(ps_)))


def _db(a: float, b: float) -> float:
    return float(20.0 * np.log10(a / b)) if a > 0 and b > 0 else float("inf")


def _mean_rms(ds: xr.Dataset, var: str) -> float:
    x = ds[var].values.astype(float)
    return float(np.sqrt(np.nanmean(x**2))) if np.isfinite(x).any() else float("nan")


def calibration_section(simulation_paths: Mapping[float, str | os.PathLike[str]]) -> dict[str, Any]:
    """The ``calibration`` section: baseline -> wrong -> causes -> extension -> gain, per
    temperature (keys ``"<T>"``), from the simulate stage's stop files. Temperatures whose
    stop file has no calibrated model get ``{"calibrated": false}``."""
    out: dict[str, Any] = {
        "chain": ["baseline", "wrong", "causes", "extension", "gain"],
        "baseline_model": "paper A's rig configuration as published: pad mode from config simulate.rig, "
        "no forcing",
        "extended_model": "the same model with the pad mode and the stochastic pad forcing identified "
        "from the training runs (docs/brake-model.md, 'Calibrated vibration baseline')",
    }
    for temp, path in sorted(simulation_paths.items(), key=lambda kv: -kv[0]):
        ds = _open(path)
        a = ds.attrs
        key = f"{temp:g}"
        if a.get("prediction") != "calibrated":
            out[key] = {"calibrated": False}
            continue
        cal = json.loads(a["calibration"])
        t = cal["tangential"]
        unc = cal.get("uncertainty", {})
        ctx = CalibrationContext(
            attrs=a,
            calibration=cal,
            measured_rms=_mean_rms(ds, "rms_acc_tangential_exp"),
            published_rms=_mean_rms(ds, "rms_acc_tangential_published"),
            measured_hz=float(a["dominant_frequency_measured_all"]),
            published_hz=float(a["published_pad_frequency"]),
            heldout_rms=_mean_rms(ds, "rms_acc_tangential_exp_heldout"),
        )
        f_pub, f_cal = ctx.published_hz, float(a["dominant_frequency_calibrated"])
        sim = _mean_rms(ds, "rms_acc_tangential_sim")

        def score(name: str, ref: str, a: Mapping[str, Any] = a) -> float:
            return float(a.get(f"nrmse_range_percent_{name}_{ref}", float("nan")))

        # one gain for the chain: the calibrated model carries both causes' extensions
        gain = next(iter(CALIBRATION_REGISTRY.values())).gain(ctx)
        out[key] = {
            "calibrated": True,
            "baseline": {
                "pad_frequency_hz": f_pub,
                "max_bin_rms": float(np.nanmax(ds["rms_acc_tangential_published"].values)),
                "nrmse_range_percent": score("published", "all"),
                "zero_predictor_nrmse_range_percent": score("zero", "all"),
            },
            "wrong": {w: CALIBRATION_REGISTRY[n].signature(ctx) for n, w in CALIBRATION_WRONG.items()},
            "causes": {n: c.finding(ctx) for n, c in CALIBRATION_REGISTRY.items()},
            "extension": {
                "nrmse_range_percent": score("calibrated", "all"),
                "constant_predictor_nrmse_range_percent": score("constant", "all"),
                "simulated_rms": sim,
                "dominant_frequency_hz": f_cal,
                "stops": int(a["calibrated_stops"]),
                "parameters": t,
                "uncertainty": unc,
            },
            "gain": gain,
        }
    return out


def _drag_entry(ds: xr.Dataset, i: int, v: float, f: np.ndarray, tol: float) -> dict[str, Any]:
    """The diagnosis entry of drag speed ``v`` (index ``i``): measured level and its run-to-run
    std, level difference, dominant frequencies and the calibrated PSD's level at the
    measured one."""
    meas = ds["rms_acc_tangential_exp_runs"].values[i]
    meas = meas[np.isfinite(meas) & (meas > 0)]
    lev = float(ds["level_difference_db"].values[i])
    fm, fs_ = float(ds["dominant_frequency_exp"].values[i]), float(ds["dominant_frequency_sim"].values[i])
    rel = (fm - fs_) / fs_ if fs_ > 0 else float("nan")
    ps = ds["psd_acc_tangential_sim"].values[i]
    near = (np.abs(f - fm) <= 0.5 * tol * fm) & np.isfinite(ps)
    lvl_at = float(10.0 * np.log10(np.nanmax(ps[near]) / np.nanmax(ps))) if near.any() else float("-inf")
    m_db = float(np.mean(20 * np.log10(meas))) if meas.size else float("nan")
    return {
        "speed_kmh": float(v),
        "level_difference_db": lev,
        "measured_level_db": m_db,
        "run_to_run_std_db": float(np.std(20 * np.log10(meas), ddof=1)) if meas.size > 1 else float("nan"),
        "measured_runs": int(meas.size),
        "calibrated_drags": int(ds.sizes["sim_run"]),
        "dominant_frequency": {
            "measured_hz": fm,
            "baseline_hz": fs_,
            "relative_difference": rel,
            "baseline_level_at_measured_db": lvl_at,
        },
    }


def _predicted_drag_unexplained(
    entry: dict[str, Any],
    pr: Mapping[str, Any],
    common: Mapping[str, Any],
    p_min: float,
    level: float,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """A drag speed with a predictive distribution ``pr``: the measured level outside every
    plausible branch's interval (and beyond ``unexplained_db`` of its level), and the measured
    dominant frequency far from every plausible predicted peak. Adds the branches to ``entry``."""
    tol, db = float(cfg["unexplained_frequency"]), float(cfg["unexplained_db"])
    m_db, lev = entry["measured_level_db"], entry["level_difference_db"]
    dom = entry["dominant_frequency"]
    fm, fs_, rel = dom["measured_hz"], dom["baseline_hz"], dom["relative_difference"]
    lvl_at = dom["baseline_level_at_measured_db"]
    unexplained: list[dict[str, Any]] = []
    branches = {n: b for n, b in pr.get("branches", {}).items() if b.get("probability", 0.0) >= p_min}
    inside = [
        n
        for n, b in branches.items()
        if b["interval_db"][0] <= m_db <= b["interval_db"][1] or abs(m_db - b["level_db"]) <= db
    ]
    entry.update(
        {
            "p_self_excited": pr.get("p_self_excited"),
            "prediction": pr.get("summary"),
            "branches": {
                n: {k: b[k] for k in ("probability", "level_db", "interval_db")} for n, b in branches.items()
            },
            "explained_by": inside[0] if inside else None,
        }
    )
    if not inside:
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "RMS of pad tangential acceleration (drags), measured - baseline",
                **common,
                "criterion": f"measured mean level outside the {100 * level:g} % predictive interval "
                f"of every branch of probability >= {p_min:g} ({pr.get('summary')}) and beyond "
                f"{db:g} dB of its predicted level (the model-form tolerance)",
                "size": {
                    "measured_level_db": m_db,
                    "level_difference_db": lev,
                    "branches": entry["branches"],
                    "run_to_run_std_db": entry["run_to_run_std_db"],
                },
            }
        )
    pks = [
        dict(p, branch=n)
        for n, b in branches.items()
        for p in b.get("dominant_frequency", [])
        if p["probability"] * b["probability"] >= p_min
    ]
    match = _peak_match(fm, pks, tol, 0.0)
    entry["dominant_frequency"]["predicted_peak"] = match
    if pks and match is None and lvl_at < -db:
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "dominant frequency of the pad tangential acceleration (drags), "
                "measured vs baseline",
                **common,
                "criterion": f"the measured dominant frequency is not within {tol:g} (relative) of a "
                f"predicted dominant peak of probability >= {p_min:g}",
                "size": {
                    "measured_hz": fm,
                    "baseline_hz": fs_,
                    "relative_difference": rel,
                    "predicted_peaks": pks,
                },
            }
        )
    return unexplained


def _fixed_drag_unexplained(
    entry: dict[str, Any], common: Mapping[str, Any], cfg: Mapping[str, Any]
) -> list[dict[str, Any]]:
    """A drag speed without predictions: the fixed criteria (``unexplained_db`` on the level,
    ``unexplained_frequency`` where the calibrated PSD has no peak at the measured frequency)."""
    tol, db = float(cfg["unexplained_frequency"]), float(cfg["unexplained_db"])
    lev = entry["level_difference_db"]
    dom = entry["dominant_frequency"]
    fm, fs_, rel = dom["measured_hz"], dom["baseline_hz"], dom["relative_difference"]
    lvl_at = dom["baseline_level_at_measured_db"]
    unexplained: list[dict[str, Any]] = []
    if abs(lev) > db:
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "RMS of pad tangential acceleration (drags), measured - baseline",
                **common,
                "criterion": f"|level difference| > {db:g} dB",
                "size": {"level_difference_db": lev, "run_to_run_std_db": entry["run_to_run_std_db"]},
            }
        )
    if abs(rel) > tol and lvl_at < -db:
        unexplained.append(
            {
                "label": "unexplained",
                "quantity": "dominant frequency of the pad tangential acceleration (drags), "
                "measured vs baseline",
                **common,
                "criterion": f"|relative difference| > {tol:g} and no baseline peak there within "
                f"{db:g} dB of its maximum",
                "size": {"measured_hz": fm, "baseline_hz": fs_, "relative_difference": rel},
            }
        )
    return unexplained


def compare_drags(
    drag_path: str | os.PathLike[str], temp: float, cfg: Mapping[str, Any]
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Measured drags against the calibrated drags of one temperature (``simulate/T<t>/drags.nc``).

    Per drag speed: the level difference measured - calibrated [dB] (means over runs of
    20 log10 RMS) with the measured run-to-run std, the dominant frequencies, and from the
    predictive distribution ``P(self-excited)`` with each plausible branch's level and
    interval. Unexplained only when the measured mean level lies outside every plausible
    branch's predictive interval, or the measured dominant frequency matches no predicted
    dominant peak of a plausible branch (within ``unexplained_frequency``). A drags file without
    predictions keeps the fixed criteria (``unexplained_db``; ``unexplained_frequency`` where
    the calibrated PSD has no peak at the measured frequency within ``unexplained_db`` of its
    maximum).
    """
    ds = _open(drag_path)
    out: dict[str, Any] = {}
    unexplained: list[dict[str, Any]] = []
    if ds.sizes.get("drag_speed", 0) == 0:  # no calibrated drags at this temperature
        return out, unexplained
    tol = float(cfg["unexplained_frequency"])
    preds = _json_attr(ds, "predictions") or {}
    p_min = float(ds.attrs.get("predictive_branch_min_probability", 0.05))
    level = float(ds.attrs.get("predictive_level", float("nan")))
    f = ds["frequency"].values
    for i, v in enumerate(ds["drag_speed"].values):
        key = f"{v:g}"
        out[key] = _drag_entry(ds, i, v, f, tol)
        common = {"ambient_temperature": temp, "baseline_model": "calibrated", "drag_speed_kmh": float(v)}
        pr = preds.get(key)
        if pr is not None:
            unexplained += _predicted_drag_unexplained(out[key], pr, common, p_min, level, cfg)
        else:
            unexplained += _fixed_drag_unexplained(out[key], common, cfg)
    return out, unexplained
