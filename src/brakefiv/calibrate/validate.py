"""The calibrated baseline's validation document ``brakefiv-validation/1`` (Fig. 11 out of sample).

Every criterion is scored on data the calibration never saw (docs/calibration.md,
"Validation"):

* ``stop_rms_nrmse_range``, ``stop_rms_nrmse_mean``: the calibrated model's RMS-vs-speed curve
  (the mean of its simulated stops) against the held-out runs' mean curve, RMSE over the bins
  as % of the measured curve's range and mean (paper A's Fig. 11 measure, our reading);
* ``stop_dominant_frequency``: the held-out runs' mean PSD's dominant frequency against the
  predicted distribution of dominant peaks;
* ``stop_psd_band_<lo>_<hi>``: band levels [dB re 1 m2 s-4] of the held-out mean PSD, octave
  bands over the whole analysed band (also those outside the mode band);
* ``drag_level_v<speed>``, ``drag_frequency_v<speed>``: the drags, never fitted and not
  exchangeable with the stops (a stationary record at one speed): the measured runs' mean of
  20 log10 RMS against the predictive interval of each plausible branch, with
  ``P(self-excited)``.

Each criterion carries the nulls fitted on the training runs and scored on the same held-out
data: zero, the training runs' constant mean level, their mean curve copied, and ``a + b
exp(-v / c)`` in speed (the drags: the training stops' values at the drag's speed); a model
must beat the strongest of them. ``interval`` is the value's predictive interval: the
distribution of the score if the world were the model (the draws, the held-out mean's
run-to-run scatter from the training runs: for the RMS score their run level and independent
bins, :func:`brakefiv.calibrate.predict.heldout_mean_scatter`; for the PSD bands resampled
runs; and the fit's model-form error, for the RMS beyond the training mean's own scatter).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.calibrate import predict as P
from brakefiv.calibrate import scores as S
from brakefiv.calibrate.condition import central_mode, draw_modes
from brakefiv.calibrate.data import geometry, read_condition
from brakefiv.seeds import rng as make_rng

__all__ = ["SCHEMA", "octave_bands", "validation"]

SCHEMA = "brakefiv-validation/1"


def _db(x: Any) -> Any:
    with np.errstate(divide="ignore", invalid="ignore"):
        return 20.0 * np.log10(np.where(np.asarray(x) > 0, x, np.nan))


def _num(x: Any) -> float | None:
    """A JSON number, None for NaN or infinity."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _criterion(**kw: Any) -> dict[str, Any]:
    base = {
        "id": "",
        "description": "",
        "scored_on": "",
        "exchangeable": True,
        "value": None,
        "unit": "",
        "threshold": None,
        "pass_if": "<=",
        "interval": None,
        "nulls": [],
        "measured": None,
        "predicted": None,
        "p_self_excited": None,
        "inside_interval": None,
        "note": "",
    }
    base.update(kw)
    for k in ("value", "threshold", "measured", "p_self_excited"):
        if k in base and not isinstance(base[k], list | dict | str) and base[k] is not None:
            base[k] = _num(base[k])
    if base["interval"] is not None:
        base["interval"] = [_num(base["interval"][0]), _num(base["interval"][1])]
    base["nulls"] = [{"name": n["name"], "value": _num(n["value"])} for n in base["nulls"]]
    if base["inside_interval"] is not None:
        base["inside_interval"] = bool(base["inside_interval"])
        if not base["inside_interval"]:
            base["note"] = (base["note"] + "; " if base["note"] else "") + (
                "OUTSIDE its predictive interval: not explained by the parameters' uncertainty, the "
                "runs' scatter or the model-form error of the fit"
            )
    return base


def _inside(x: float | None, lo: float | None, hi: float | None) -> bool | None:
    """``lo <= x <= hi`` (None where any is missing or not finite)."""
    vals = [_num(x), _num(lo), _num(hi)]
    if any(v is None for v in vals):
        return None
    return bool(vals[1] <= vals[0] <= vals[2])


def _resampled_means(rows_values: np.ndarray, n: int, k: int, rng: np.random.Generator) -> np.ndarray:
    """``k`` means of ``n`` runs resampled with replacement from ``rows_values`` (runs, ...)."""
    idx = rng.integers(0, rows_values.shape[0], size=(k, n))
    return (
        S.nanmean(rows_values[idx], axis=1) if rows_values.ndim == 2 else np.nanmean(rows_values[idx], axis=1)
    )


def octave_bands(lo: float, hi: float, edges: list[float] | None = None) -> list[tuple[float, float]]:
    """Octave bands ``[f, 2 f)`` from ``lo`` [Hz] (rounded down to a power-of-two multiple of
    100 Hz's octave series) that end at or below ``hi``; or the given ``edges``."""
    if edges:
        e = [float(x) for x in edges if lo <= float(x) <= hi]
        return list(zip(e[:-1], e[1:], strict=True))
    f = 100.0 * 2.0 ** math.floor(math.log2(lo / 100.0))
    while f < lo:
        f *= 2.0
    out = []
    while 2.0 * f <= hi:
        out.append((f, 2.0 * f))
        f *= 2.0
    return out


def _rms_criteria(
    model_curve: np.ndarray,
    held_curve: np.ndarray,
    synth: np.ndarray,
    nulls: Mapping[str, np.ndarray],
    held_desc: str,
    fail_note: str,
    level: float,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """Paper A's Fig. 11 criterion on the held-out stops: NRMSE of the RMS-speed curve, by
    range and by mean, with the predictive interval of the score (``synth``: synthetic
    held-out means) and the nulls."""
    crit = []
    for norm, key in (("range", "nrmse_range"), ("mean", "nrmse_mean")):
        value = S.rmse_percent(model_curve, held_curve)[key]
        dist = np.array([S.rmse_percent(model_curve, y)[key] for y in synth])
        iv = list(P.interval(dist, level))
        crit.append(
            _criterion(
                id=f"stop_rms_nrmse_{norm}",
                description=f"RMS against speed of the held-out stops, RMSE over the speed bins / {norm} "
                "of the measured curve (the calibrated model: mean of its simulated stops)",
                scored_on=held_desc,
                value=value,
                unit="%",
                threshold=float(cfg["rmse_threshold"]),
                interval=iv,
                inside_interval=_inside(value, *iv),
                nulls=[{"name": n, "value": S.rmse_percent(c, held_curve)[key]} for n, c in nulls.items()],
                note=fail_note
                + (
                    "paper A's criterion (RMSE <= threshold), our reading of its normalisation"
                    if norm == "range"
                    else "the same RMSE normalised by the measured curve's mean (paper A states one "
                    "normalisation)"
                )
                + f"; interval: the score's {100 * level:g} % predictive interval (calibration draws "
                "with the parameters' bootstrap over the training runs, the held-out mean's scatter "
                "from the training runs' run level and independent bins, the fit's model-form error "
                "beyond the training mean's own scatter)",
            )
        )
    return crit


def _frequency_criterion(
    cond: Any,
    rows_t: np.ndarray,
    rows_h: np.ndarray,
    st: xr.Dataset,
    held_desc: str,
    fail_note: str,
    cfg: Mapping[str, Any],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The dominant frequency of the held-out stops' mean PSD against the predicted dominant
    peaks; also returns what the band and drag criteria reuse (the measured mean PSDs, the
    training and published frequencies)."""
    p_min = float(cfg["predictive"]["branch_min_probability"])
    tol = float(cfg["validation"]["frequency_tolerance"])
    # dominant frequency of the held-out mean PSD
    pk = cfg["peak"]
    fmin, fmax = float(pk["min_frequency"]), float(pk["max_frequency"])
    psd_h = S.nanmean(cond.psd[rows_h]) if rows_h.size else np.full(cond.f.size, np.nan)
    psd_t = S.nanmean(cond.psd[rows_t])
    f_meas = S.dominant(cond.f, psd_h, fmin, fmax)
    peaks = json.loads(st.attrs.get("dominant_frequency_predicted", "[]"))
    plausible = [p for p in peaks if p["probability"] >= p_min]
    best = P.within(f_meas, peaks, tol, p_min, cond.df)
    nearest = min(plausible, key=lambda p: abs(p["frequency"] - f_meas)) if plausible else None
    f_train = S.dominant(cond.f, psd_t, fmin, fmax)
    f_pub = float(st.attrs.get("published_pad_frequency", math.nan))
    criterion = _criterion(
        id="stop_dominant_frequency",
        description="dominant frequency of the held-out stops' mean PSD of acc_tangential against the "
        "predicted dominant peaks (probability >= branch_min_probability)",
        scored_on=held_desc,
        value=abs(f_meas - nearest["frequency"]) if nearest else None,
        unit="Hz",
        threshold=tol * f_meas,
        interval=[nearest["frequency"] * (1 - tol), nearest["frequency"] * (1 + tol)] if nearest else None,
        inside_interval=_inside(f_meas, nearest["frequency"] * (1 - tol), nearest["frequency"] * (1 + tol))
        if nearest
        else False,
        nulls=[
            {"name": "training_mean_psd", "value": abs(f_meas - f_train)},
            {"name": "published_pad_mode", "value": abs(f_meas - f_pub)},
        ],
        measured=f_meas,
        predicted=peaks,
        note=fail_note
        + (
            "the measured dominant peak is a predicted one"
            if best
            else "the measured dominant peak is not among the predicted ones"
        )
        + f"; predicted peaks with their probability of being dominant in a mean of {rows_h.size} runs",
    )
    shared = {"psd_h": psd_h, "psd_t": psd_t, "f_train": f_train, "f_pub": f_pub}
    return criterion, shared


def _band_form_error(
    f: np.ndarray, sim_psd: np.ndarray, psd_t: np.ndarray, bands: list[tuple[float, float]]
) -> float:
    """The model-form error of a band level [dB]: the RMS over the bands of the model's band
    levels against the training runs' mean PSD ``psd_t`` (training runs only; 0 without bands)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        form_db = np.array(
            [
                10.0 * math.log10(max(float(S.band_power(f, sim_psd, lo, hi)), 1e-300))
                - 10.0 * math.log10(max(float(S.band_power(f, psd_t, lo, hi)), 1e-300))
                for lo, hi in bands
            ]
        )
    return float(np.sqrt(np.nanmean(form_db**2))) if bands and np.isfinite(form_db).any() else 0.0


def _band_bound(
    f: np.ndarray,
    sim_psd: np.ndarray,
    pshift: np.ndarray,
    psd_boot: np.ndarray,
    psd_t: np.ndarray,
    edges: tuple[float, float],
    model: float,
    form_db: float,
    gen: np.random.Generator,
    level: float,
) -> float:
    """The ``level`` predictive bound of |measured - predicted| [dB] of the band level in
    ``edges``: the model's PSD with each parameter draw's shift ``pshift`` and the resampled
    training means ``psd_boot``, plus a normal model-form error of ``form_db`` per draw."""
    lo, hi = edges
    syn = sim_psd[None, :] * np.exp(np.nan_to_num(pshift)) * psd_boot / np.maximum(psd_t, 1e-300)[None, :]
    dist = np.abs(
        10.0 * np.log10(np.maximum(S.band_power(f, syn, lo, hi), 1e-300))
        - model
        + form_db * gen.standard_normal(syn.shape[0])
    )
    return float(np.quantile(dist, level))


def _band_criteria(
    cond: Any,
    cal: Mapping[str, Any],
    st: xr.Dataset,
    an: Mapping[str, Any],
    an0: Mapping[str, Any],
    band: tuple[float, float],
    rows_t: np.ndarray,
    rows_h: np.ndarray,
    shared: Mapping[str, Any],
    gen: np.random.Generator,
    held_desc: str,
    fail_note: str,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """Band levels of the held-out stops' mean PSD against the calibrated model's, one
    criterion per band (octaves above the calibrated band's lower edge, up to 0.45 x the
    sampling rate), with the predictive bound of |measured - predicted| and the nulls."""
    v = cfg["validation"]
    level, tol_db = float(cfg["predictive"]["level"]), float(v["level_db"])
    psd_h, psd_t = shared["psd_h"], shared["psd_t"]
    crit = []
    # PSD band levels of the held-out mean PSD
    lo_b = float(v.get("psd_min_frequency", band[0]))
    bands = octave_bands(
        max(lo_b, band[0]), min(0.45 * cond.sampling_rate, float(cond.f[-1])), v.get("psd_bands")
    )
    sim_psd = np.asarray(st["psd_acc_tangential_sim"].values, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        pshift = np.log(np.maximum(an["psd"], 1e-300)) - np.log(np.maximum(an0["psd"][0], 1e-300))
    psd_boot = _resampled_means(cond.psd[rows_t], max(rows_h.size, 1), pshift.shape[0], gen)
    mb = (float(cal["tangential"]["mode_band_low"]), float(cal["tangential"]["mode_band_high"]))
    total_t = S.band_power(cond.f, psd_t, band[0], band[1])
    form_db = _band_form_error(cond.f, sim_psd, psd_t, bands)
    for lo, hi in bands:
        meas = 10.0 * math.log10(max(float(S.band_power(cond.f, psd_h, lo, hi)), 1e-300))
        model = 10.0 * math.log10(max(float(S.band_power(cond.f, sim_psd, lo, hi)), 1e-300))
        ptr = float(S.band_power(cond.f, psd_t, lo, hi))
        bound = _band_bound(cond.f, sim_psd, pshift, psd_boot, psd_t, (lo, hi), model, form_db, gen, level)
        white = total_t / (band[1] - band[0]) * (hi - lo)
        outside = hi <= mb[0] or lo >= mb[1]
        crit.append(
            _criterion(
                id=f"stop_psd_band_{lo:g}_{hi:g}",
                description=f"band level {lo:g}-{hi:g} Hz of the held-out stops' mean PSD of acc_tangential "
                "[dB re 1 m2 s-4], |measured - predicted|",
                scored_on=held_desc,
                value=abs(meas - model),
                unit="dB",
                threshold=tol_db,
                interval=[0.0, bound],
                inside_interval=abs(meas - model) <= bound,
                nulls=[
                    {"name": "training_mean_psd", "value": abs(meas - 10.0 * math.log10(max(ptr, 1e-300)))},
                    {
                        "name": "white_spectrum",
                        "value": abs(meas - 10.0 * math.log10(max(float(white), 1e-300))),
                    },
                ],
                measured=meas,
                predicted=model,
                note=fail_note
                + (
                    "outside the mode band (the forcing's broadband content)"
                    if outside
                    else "inside the mode band"
                )
                + f"; interval: the {100 * level:g} % predictive bound of |measured - predicted| "
                f"(with the model-form error of a band level, {form_db:.2g} dB RMS over the bands on the "
                "training runs)",
            )
        )
    return crit


def _drag_level_criterion(
    vd: float,
    pr: Mapping[str, Any],
    meas_runs: np.ndarray,
    cond: Any,
    train_curve: np.ndarray,
    trend: tuple[float, float, float],
    fail_note: str,
    cfg: Mapping[str, Any],
) -> dict[str, Any]:
    """The mean level of the drag runs at ``vd`` [km/h] against the branch whose predictive
    interval holds it (else the nearest branch), with the training stops at that speed, the
    constant mean and the exponential trend ``trend`` of the training curve as nulls."""
    level = float(cfg["predictive"]["level"])
    tol_db = float(cfg["validation"]["level_db"])
    a, b, c = trend
    const = float(np.nanmean(train_curve))
    m_db = float(np.mean(_db(meas_runs)))
    branches = pr.get("branches", {})
    inside = [n for n, br in branches.items() if br["interval_db"][0] <= m_db <= br["interval_db"][1]]
    pick = (
        inside[0]
        if inside
        else (min(branches, key=lambda n: abs(branches[n]["level_db"] - m_db)) if branches else None)
    )
    br = branches.get(pick) if pick else None
    bi = int(np.argmin(np.abs(cond.speed - vd)))
    desc_runs = f"{meas_runs.size} drag runs at {vd:g} km/h (never fitted)"
    return _criterion(
        id=f"drag_level_v{vd:g}",
        description="mean over the drag runs of 20 log10 RMS of acc_tangential at "
        f"{vd:g} km/h [dB re 1 m s-2], |measured - predicted| (the branch whose interval "
        "holds it, else the nearest)",
        scored_on=desc_runs,
        exchangeable=False,
        value=abs(m_db - br["level_db"]) if br else None,
        unit="dB",
        threshold=tol_db,
        interval=br["interval_db"] if br else None,
        inside_interval=bool(inside),
        nulls=[
            {
                "name": "training_stops_at_speed",
                "value": abs(m_db - float(_db(train_curve[bi]))),
            },
            {"name": "constant_mean", "value": abs(m_db - float(_db(const)))},
            {
                "name": "exponential_3p",
                "value": abs(m_db - float(_db(a + b * math.exp(-vd / c)))),
            },
        ],
        measured=m_db,
        predicted={
            n: {
                "probability": br_["probability"],
                "level_db": br_["level_db"],
                "interval_db": br_["interval_db"],
            }
            for n, br_ in branches.items()
        },
        p_self_excited=pr.get("p_self_excited"),
        note=fail_note
        + f"{pr.get('summary', '')}; "
        + (
            f"explained: inside the {pick} branch's {100 * level:g} % predictive interval"
            if inside
            else "outside every plausible branch's predictive interval"
        ),
    )


def _drag_frequency_criterion(
    vd: float,
    fm: float,
    pr: Mapping[str, Any],
    n_runs: int,
    shared: Mapping[str, Any],
    fail_note: str,
    cfg: Mapping[str, Any],
) -> dict[str, Any]:
    """The dominant frequency ``fm`` [Hz] of the drag runs' mean PSD at ``vd`` [km/h] against the
    predicted dominant peaks of the plausible branches, with the training stops' and the
    published pad mode's frequencies as nulls."""
    p_min = float(cfg["predictive"]["branch_min_probability"])
    tol = float(cfg["validation"]["frequency_tolerance"])
    f_train, f_pub = shared["f_train"], shared["f_pub"]
    branches = pr.get("branches", {})
    desc_runs = f"{n_runs} drag runs at {vd:g} km/h (never fitted)"
    pks = [dict(p, branch=n) for n, br_ in branches.items() for p in br_.get("dominant_frequency", [])]
    pl = [p for p in pks if p["probability"] * branches[p["branch"]]["probability"] >= p_min]
    nr = min(pl, key=lambda p: abs(p["frequency"] - fm)) if pl else None
    return _criterion(
        id=f"drag_frequency_v{vd:g}",
        description=f"dominant frequency of the drag runs' mean PSD at {vd:g} km/h against "
        "the predicted dominant peaks of the plausible branches",
        scored_on=desc_runs,
        exchangeable=False,
        value=abs(fm - nr["frequency"]) if nr else None,
        unit="Hz",
        threshold=tol * fm,
        interval=[nr["frequency"] * (1 - tol), nr["frequency"] * (1 + tol)] if nr else None,
        inside_interval=_inside(fm, nr["frequency"] * (1 - tol), nr["frequency"] * (1 + tol))
        if nr
        else False,
        nulls=[
            {"name": "training_mean_psd", "value": abs(fm - f_train)},
            {"name": "published_pad_mode", "value": abs(fm - f_pub)},
        ],
        measured=fm,
        predicted=pks,
        p_self_excited=pr.get("p_self_excited"),
        note=fail_note + pr.get("summary", ""),
    )


def _drag_criteria(
    drags_path: str | None,
    cond: Any,
    train_curve: np.ndarray,
    shared: Mapping[str, Any],
    fail_note: str,
    cfg: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """Criteria of the calibrated drags (never fitted): per drag speed the mean level against
    the branch whose predictive interval holds it (else the nearest), and the dominant
    frequency against the plausible branches' predicted peaks."""
    crit: list[dict[str, Any]] = []
    if drags_path is None or not os.path.exists(drags_path):
        return crit
    with xr.open_dataset(drags_path) as dr:
        dr = dr.load()
    if dr.sizes.get("drag_speed", 0):
        preds = json.loads(dr.attrs.get("predictions", "{}"))
        a, b, c = S.exponential_fit(cond.speed, train_curve)
        for i, vd in enumerate(dr["drag_speed"].values):
            vd = float(vd)
            pr = preds.get(f"{vd:g}", {})
            meas_runs = dr["rms_acc_tangential_exp_runs"].values[i]
            meas_runs = meas_runs[np.isfinite(meas_runs) & (meas_runs > 0)]
            crit.append(
                _drag_level_criterion(vd, pr, meas_runs, cond, train_curve, (a, b, c), fail_note, cfg)
            )
            fm = float(dr["dominant_frequency_exp"].values[i])
            crit.append(_drag_frequency_criterion(vd, fm, pr, meas_runs.size, shared, fail_note, cfg))
    return crit


def _synthetic_heldout(
    an: Mapping[str, Any],
    an0: Mapping[str, Any],
    st: xr.Dataset,
    model_curve: np.ndarray,
    rms_runs: np.ndarray,
    rows_t: np.ndarray,
    n_held: int,
    train_curve: np.ndarray,
    p_min: float,
    gen: np.random.Generator,
    cal: Mapping[str, Any],
) -> np.ndarray:
    """Synthetic held-out mean RMS curves (one per calibration draw): the simulated stops moved
    by each draw's analytic change, times the scatter of a mean of ``n_held`` new runs
    (:func:`brakefiv.calibrate.predict.heldout_mean_scatter` of the training runs) and the fit's
    model-form error per bin."""
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.log(an["rms"]) - np.log(an0["rms"])
        sims_log = (
            np.log(st["rms_acc_tangential_sim_runs"].values)
            if "rms_acc_tangential_sim_runs" in st
            else np.log(model_curve)[None, :]
        )
    pse = st["p_self_excited"].values if "p_self_excited" in st else np.zeros(train_curve.size)
    base = P.stop_base_samples(sims_log, shift, pse, p_min, gen, replicates=1)
    # the scatter of a mean of n_held new runs over all bins: the training runs' run level
    # (common to every bin) and independent part per bin (predict.heldout_mean_scatter)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_train = np.log(np.where(rms_runs[rows_t] > 0, rms_runs[rows_t], np.nan))
    sd_b, _ = P.run_scatter(rms_runs[rows_t])
    eps = P.heldout_mean_scatter(gen, base.shape[0], log_train, max(n_held, 1), P.pooled(sd_b))
    # plus the model-form error of the fit beyond the training mean's own scatter, per bin
    form = P.form_sd(cal, "rms", P.training_mean_noise(rms_runs[rows_t])) * gen.standard_normal(base.shape)
    synth = np.exp(base + np.nan_to_num(eps) + form)
    return synth


def validation(
    cal: Mapping[str, Any],
    friction_path: str,
    stop_cond_path: str,
    stop_path: str,
    drags_path: str | None,
    cfg: Mapping[str, Any],
    campaign: str,
    source: str,
) -> dict[str, Any]:
    """The validation document of one campaign and temperature (module docstring).

    ``cfg``: the ``calibrate:`` section plus ``rmse_threshold`` [%] (``simulate.claims``, paper
    A's Fig. 11 criterion).

    Parameters
    ----------
    cal : Mapping
        The calibration document (:func:`brakefiv.calibrate.condition.read_calibration`).
    friction_path : str
        ``params_train.json`` the calibration used (cited in the document).
    stop_cond_path : str
        Per-condition preprocessed stop file.
    stop_path : str
        ``stop.nc`` of the simulate stage (calibrated stops and predictive intervals).
    drags_path : str or None
        ``drags.nc`` of the simulate stage, or None without drags.
    cfg : Mapping
        The ``calibrate:`` section plus ``rmse_threshold`` [%].
    campaign : str
        Campaign name.
    source : str
        ``synthetic`` or ``files``.

    Returns
    -------
    dict
        ``validation.json`` (``brakefiv-validation/1``): training and held-out runs, and one
        criterion per check with its value, threshold, interval and nulls.
    """
    pred_cfg = cfg["predictive"]
    level, p_min = float(pred_cfg["level"]), float(pred_cfg["branch_min_probability"])
    cond = read_condition(stop_cond_path, cfg)
    held = np.isin(cond.runs, np.asarray(cal["heldout_runs"], dtype=int))
    train = ~held
    rows_t, rows_h = np.flatnonzero(train), np.flatnonzero(held)
    gen = make_rng(int(cfg["seed"]), "validation", campaign, cond.ambient_temperature)
    with xr.open_dataset(stop_path) as st:
        st = st.load()
    rms_runs = np.where(cond.windows > 0, cond.rms, np.nan)
    train_curve = S.run_mean(rms_runs, train)
    held_curve = S.run_mean(rms_runs, held) if held.any() else np.full(cond.speed.size, np.nan)
    model_curve = np.asarray(st["rms_acc_tangential_sim"].values, dtype=float)
    nulls = S.null_curves(cond.speed, train_curve)
    held_desc = f"held-out stops (runs {', '.join(str(int(r)) for r in cond.runs[held])})"
    status = cal.get("status", "ok")
    fail_note = "" if status == "ok" else f"calibration failed: {'; '.join(cal.get('reasons', []))}. "

    # predictive distribution of the held-out mean curve: draws' analytic change + resampled runs
    geom = geometry(cond, rows_t, float(cal["pad_mass"]), int(cfg["speed_subdivisions"]))
    band = (float(cal["tangential"]["band_low"]), float(cal["tangential"]["band_high"]))
    modes = draw_modes(cal, int(pred_cfg["draws"]))
    an = P.analytic_stop(modes, geom, cond.f, cond.df, band, cond.psd_window)
    an0 = P.analytic_stop([central_mode(cal)], geom, cond.f, cond.df, band, cond.psd_window)
    synth = _synthetic_heldout(
        an, an0, st, model_curve, rms_runs, rows_t, rows_h.size, train_curve, p_min, gen, cal
    )
    crit = _rms_criteria(model_curve, held_curve, synth, nulls, held_desc, fail_note, level, cfg)
    criterion, shared = _frequency_criterion(cond, rows_t, rows_h, st, held_desc, fail_note, cfg)
    crit.append(criterion)
    crit += _band_criteria(
        cond, cal, st, an, an0, band, rows_t, rows_h, shared, gen, held_desc, fail_note, cfg
    )
    crit += _drag_criteria(drags_path, cond, train_curve, shared, fail_note, cfg)
    return {
        "schema": SCHEMA,
        "campaign": campaign,
        "temperature": cond.ambient_temperature,
        "source": source,
        "training_runs": [int(r) for r in cond.runs[train]],
        "heldout_runs": [int(r) for r in cond.runs[held]],
        "friction": {
            "path": os.fspath(friction_path),
            "fitted_on": "training runs only",
            "model": cal["friction"]["model"],
        },
        "calibration": {
            "status": status,
            "reasons": list(cal.get("reasons", [])),
            "family": cal["tangential"].get("family"),
            "frequency_hz": cal["tangential"]["frequency"],
            "structural_damping_ratio": cal["tangential"]["structural_damping_ratio"],
        },
        "predictive_level": level,
        "branch_min_probability": p_min,
        "criteria": crit,
    }
