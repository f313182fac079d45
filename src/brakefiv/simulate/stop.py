"""Rule ``simulate_stop``: the rig model against the measured stop (paper A Fig. 11) and drags.

Split by concern:

* :func:`published_stop`: the model as published (pad mode from config ``simulate.rig``, no
  forcing) over the measured stop;
* :func:`calibrated_stop`: ``calibrate.stops`` stops of the calibrated model (each stop its
  own parameter draw and forcing realisation) and the predictive distribution of the
  stop's RMS per speed bin, PSD and dominant frequency (:mod:`brakefiv.calibrate.predict`);
* :func:`stop_dataset`: the ``stop.nc`` it writes, with the in-sample scores the diagnosis
  reads (the held-out headline is the calibration's ``validation.json``);
* :func:`simulate_drags`: at every measured drag speed, the stability of the calibrated mode
  under each draw, ``calibrate.drags`` time-domain drags (drawn from both branches where both
  are plausible) and the predictive distribution of the drag level and dominant frequency
  (``drags.nc``).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.calibrate import predict as P
from brakefiv.calibrate import scores as S
from brakefiv.calibrate.condition import central_mode, draw_modes, read_calibration
from brakefiv.calibrate.data import geometry, read_condition
from brakefiv.errors import InputDataError
from brakefiv.seeds import rng as make_rng
from brakefiv.simulate import calibrated as C
from brakefiv.simulate import runs
from brakefiv.simulate.model import rig_model
from brakefiv.simulate.stage import load_friction, regularisation
from brakefiv.units import speed_from_angular

__all__ = [
    "published_stop",
    "calibrated_stop",
    "stop_prediction",
    "stop_dataset",
    "simulate_stop",
    "no_drags",
    "drag_prediction",
    "simulate_drags",
]


def _settings(attrs: Mapping[str, Any], c: Mapping[str, Any]) -> dict[str, Any]:
    st = json.loads(attrs.get("preprocess_settings", "{}") or "{}")
    return {
        "window": float(st.get("rms_window", st.get("rms", {}).get("window", c["rms_window"]))),
        "segment": float(st.get("psd_segment", st.get("psd", {}).get("segment", c["psd_segment"]))),
        "overlap": float(st.get("psd_overlap", st.get("psd", {}).get("overlap", 0.5))),
        "window_name": str(st.get("psd_window", st.get("psd", {}).get("window", "hann"))),
        "transient": float(st.get("transient", 0.0)),
    }


def published_stop(params_path: str, pre: xr.Dataset, path: str, cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The model as published over the stop: its run, speed and bin RMS, and the rig model."""
    friction = load_friction(params_path)
    for var in ("rms_acc_tangential_mean", "rms_acc_tangential_std"):
        if var not in pre:
            raise InputDataError(f"{path}: missing variable {var!r}")
    if "speed_bin" not in pre.coords:
        raise InputDataError(f"{path}: missing coordinate 'speed_bin'")
    attrs = dict(pre.attrs)
    model = rig_model(cfg["rig"], attrs, path, regularisation(cfg))
    if "nominal_speed" not in attrs:
        raise InputDataError(f"{path}: missing global attribute 'nominal_speed' (stop start speed)")
    s = cfg["stop"]
    v_start = float(attrs["nominal_speed"])
    num = runs.Numerics.from_config({**cfg["numerics"], "output_step": s["output_step"]})
    res = runs.run_stop(
        model, friction, v_start, s["end_speed"], s["max_duration"], num, cfg["constant"]["perturbation"]
    )
    centres = np.asarray(pre["speed_bin"].values, dtype=float)
    speed = speed_from_angular(res["y"][:, 5], model.rolling_radius)
    return {
        "model": model,
        "friction": friction,
        "res": res,
        "speed": speed,
        "rms": runs.bin_rms(speed, res["f"][:, 1], centres),
        "v_start": v_start,
        "numerics": num,
        "centres": centres,
    }


def calibrated_stop(
    pub: Mapping[str, Any],
    pre: xr.Dataset,
    path: str,
    cal: Mapping[str, Any],
    cfg: Mapping[str, Any],
    temp: float,
    campaign: str,
    workers: int = 1,
) -> dict[str, Any]:
    """The calibrated stops and the predictive distribution of the stop (module docstring)."""
    c = cfg["calibrate"]
    for var in ("rms_acc_tangential", "psd_acc_tangential", "sampling_rate"):
        if var not in pre:
            raise InputDataError(f"{path}: missing variable {var!r} (calibrated stop)")
    fs = float(np.nanmedian(pre["sampling_rate"].values))
    s = cfg["stop"]
    # each stop its own draw: near the stability boundary the stops take both branches
    sims = C.simulate_stops(
        pub["model"],
        draw_modes(cal, int(c["stops"])),
        cal,
        pub["v_start"],
        s["end_speed"],
        s["max_duration"],
        pub["numerics"],
        cfg["constant"]["perturbation"],
        c,
        campaign,
        temp,
        fs,
        (pub["res"]["t"], pub["speed"]),
        workers,
    )
    st = _settings(pre.attrs, c)
    centres = pub["centres"]
    freq = np.asarray(pre["frequency"].values, dtype=float)
    sim_runs = np.array(
        [runs.window_rms_bins(r["t"], r["speed"], r["acc"], st["window"], centres) for r in sims]
    )
    sim_psd = np.array(
        [S.welch_psd(r["t"], r["acc"], st["segment"], st["overlap"], freq, st["window_name"]) for r in sims]
    )
    return {"sims": sims, "sim_runs": sim_runs, "sim_psd": sim_psd, "freq": freq, "settings": st}


def _psd_prediction(
    cond: Any,
    rows: np.ndarray,
    sim_psd: np.ndarray,
    an: Mapping[str, Any],
    an0: Mapping[str, Any],
    band: tuple[float, float],
    n_held: int,
    level: float,
    gen: np.random.Generator,
    c: Mapping[str, Any],
    cal: Mapping[str, Any],
) -> dict[str, Any]:
    """The stop's predictive PSD interval (held-out mean) and the dominant frequency's
    distribution: the simulated mean PSD moved by each draw's analytic change inside the
    calibrated band, plus the training runs' scatter and the fit's model-form error."""
    out: dict[str, Any] = {}
    # PSD: the time-domain mean PSD moved by each draw's analytic change, and the runs' scatter
    psd_train = cond.psd[rows]
    sd_f, dof_f = P.run_scatter(psd_train)
    sd_f = np.where(np.isfinite(sd_f), sd_f, P.pooled(sd_f))
    with np.errstate(divide="ignore", invalid="ignore"):
        pc = np.log(S.nanmean(sim_psd))
        pshift = np.log(np.maximum(an["psd"], 1e-300)) - np.log(np.maximum(an0["psd"][0], 1e-300))
    # the draws move the spectrum inside the calibrated band (outside it the model has no forcing)
    pshift[:, (cond.f < band[0]) | (cond.f > band[1])] = 0.0
    ps, _, _ = P.log_interval(pc, pshift, sd_f, n_held, dof_f, level, gen, replicates=4)
    ps = ps + P.form_sd(cal, "psd") * gen.standard_normal(ps.shape)
    plo, phi = P.interval(ps, level)
    out["psd_lower"], out["psd_upper"] = np.exp(plo), np.exp(phi)
    pk = c["peak"]
    out["dominant_peaks"] = P.dominant_distribution(
        np.exp(pc[None, :] + np.nan_to_num(pshift)),
        cond.f,
        float(pk["min_frequency"]),
        min(float(pk["max_frequency"]), band[1]),
        10.0 / math.log(10.0) * sd_f,
        n_held,
        dof_f,
        gen,
        float(c["validation"]["frequency_tolerance"]),
    )
    return out


def stop_prediction(
    cal: Mapping[str, Any],
    path: str,
    sim_runs: np.ndarray,
    sim_psd: np.ndarray,
    cfg: Mapping[str, Any],
    temp: float,
    campaign: str,
) -> dict[str, Any]:
    """Predictive distribution of the stop (:mod:`brakefiv.calibrate.predict`): per speed bin
    the interval of the held-out runs' mean RMS and of one run's, ``P(self-excited)``; the
    interval of the held-out mean PSD; the dominant frequency's distribution; the interval of
    the mean level difference of all runs (the diagnosis' criterion). The stops' samples:
    :func:`brakefiv.calibrate.predict.stop_base_samples` plus the training runs' scatter."""
    c = cfg["calibrate"]
    pred = c["predictive"]
    level, p_min = float(pred["level"]), float(pred["branch_min_probability"])
    cond = read_condition(path, c)
    held = np.isin(cond.runs, np.asarray(cal["heldout_runs"], dtype=int))
    train = ~held
    rows = np.flatnonzero(train)
    geom = geometry(cond, rows, float(cal["pad_mass"]), int(c["speed_subdivisions"]))
    band = (float(cal["tangential"]["band_low"]), float(cal["tangential"]["band_high"]))
    modes = draw_modes(cal, int(pred["draws"]))
    central = central_mode(cal)
    an = P.analytic_stop(modes, geom, cond.f, cond.df, band, cond.psd_window)
    an0 = P.analytic_stop([central], geom, cond.f, cond.df, band, cond.psd_window)
    gen = make_rng(int(c["seed"]), "predictive-stop", campaign, float(temp))
    rms_train = np.where(cond.windows[rows] > 0, cond.rms[rows], np.nan)
    sd_b, dof = P.run_scatter(rms_train)
    sd_b = np.where(np.isfinite(sd_b), sd_b, P.pooled(sd_b))
    with np.errstate(divide="ignore", invalid="ignore"):
        sims_log = np.log(sim_runs)
        center = np.log(S.nanmean(sim_runs))
        shifts = np.log(an["rms"]) - np.log(an0["rms"])
    n_held = max(int(held.sum()), 1)
    out: dict[str, Any] = {"level": level, "n_heldout": n_held, "dof": dof}
    with np.errstate(invalid="ignore"):
        out["p_self_excited"] = np.mean(an["zeta_min"] < 0.0, axis=0)
    base = P.stop_base_samples(sims_log, shifts, out["p_self_excited"], p_min, gen)
    form = P.form_sd(cal, "rms", P.training_mean_noise(rms_train))
    for key, n in (("heldout", n_held), ("run", 1)):
        s = base + P.scatter_noise(gen, base.shape, sd_b, n, dof) + form * gen.standard_normal(base.shape)
        lo, hi = P.interval(s, level)
        out[f"{key}_lower"], out[f"{key}_upper"] = np.exp(lo), np.exp(hi)
    out.update(_psd_prediction(cond, rows, sim_psd, an, an0, band, n_held, level, gen, c, cal))
    # mean level of all runs against the model (diagnosis): per-run mean log level's scatter
    lv = np.log(np.where(rms_train > 0, rms_train, np.nan))
    sd_l = (
        float(np.nanstd(np.nanmean(lv - np.nanmean(lv, axis=0), axis=1), ddof=1))
        if rows.size > 1
        else float("nan")
    )
    ok = np.isfinite(center)
    dshift = 20.0 / math.log(10.0) * np.nanmean(np.where(ok[None, :], base - center[None, :], np.nan), axis=1)
    n_all = int(cond.runs.size)
    samples = dshift + 20.0 / math.log(10.0) * P.scatter_noise(gen, dshift.shape, sd_l, n_all, dof)
    lo_d, hi_d = P.interval(samples, level)
    out["level_difference_interval_db"] = [float(lo_d), float(hi_d)]  # measured - model
    out["run_level_scatter_db"] = 20.0 / math.log(10.0) * sd_l
    out["p_min"] = p_min
    return out


def _calibrated_scores(
    pub: Mapping[str, Any],
    pre: xr.Dataset,
    cal: Mapping[str, Any],
    calib: Mapping[str, Any],
    pred: Mapping[str, Any],
    cfg: Mapping[str, Any],
    exp_rms: np.ndarray,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Scores of the calibrated stops against the measured curves (all, training and held-out
    runs) and against the nulls, the dominant frequencies and the calibration's summary: the
    attributes of ``stop.nc``, in their order, and what the variables need (the measured
    reference curves, the held-out mask, the measured PSDs)."""
    extra_attrs: dict[str, Any] = {}
    c = cfg["calibrate"]
    sim_runs, sim_psd, freq = calib["sim_runs"], calib["sim_psd"], calib["freq"]
    meas_runs = np.asarray(pre["rms_acc_tangential"].transpose("run", "speed_bin").values, dtype=float)
    held = np.isin(np.asarray(pre["run"].values, dtype=int), cal["heldout_runs"])
    train = ~held
    sim_mean = S.nanmean(sim_runs)
    const = float(np.nanmean(S.run_mean(meas_runs, train)))
    curves = {
        "calibrated": sim_mean,
        "published": pub["rms"],
        "zero": np.zeros_like(exp_rms),
        "constant": np.full_like(exp_rms, const),
    }
    ref = {"all": exp_rms, "train": S.run_mean(meas_runs, train)}
    if held.any():
        ref["heldout"] = S.run_mean(meas_runs, held)
    for rname, rcurve in ref.items():
        for pname, sc in S.scores(curves, rcurve).items():
            extra_attrs[f"nrmse_range_percent_{pname}_{rname}"] = sc["nrmse_range"]
            extra_attrs[f"nrmse_mean_percent_{pname}_{rname}"] = sc["nrmse_mean"]
    psd_meas = np.asarray(pre["psd_acc_tangential"].transpose("run", "frequency").values, dtype=float)
    pk = c["peak"]
    for rname, rows in (("all", np.ones(held.size, bool)), ("train", train), ("heldout", held)):
        if rows.any():
            pm = S.nanmean(psd_meas[rows])
            extra_attrs[f"dominant_frequency_measured_{rname}"] = S.dominant(
                freq, pm, pk["min_frequency"], pk["max_frequency"]
            )
            extra_attrs[f"level_difference_db_{rname}"] = S.level_difference_db(meas_runs[rows], sim_runs)[
                "mean_db"
            ]
    extra_attrs["dominant_frequency_calibrated"] = S.dominant(
        freq, S.nanmean(sim_psd), pk["min_frequency"], pk["max_frequency"]
    )
    extra_attrs["constant_predictor"] = const
    extra_attrs["calibrated_stops"] = len(calib["sims"])
    extra_attrs["calibration"] = json.dumps({k: v for k, v in cal.items() if k != "draws"}, sort_keys=True)
    extra_attrs["calibration_status"] = cal.get("status", "ok")
    extra_attrs["heldout_runs"] = json.dumps(cal["heldout_runs"])
    extra_attrs["predictive_level"] = pred["level"]
    extra_attrs["predictive_branch_min_probability"] = pred["p_min"]
    extra_attrs["dominant_frequency_predicted"] = json.dumps(pred["dominant_peaks"])
    extra_attrs["level_difference_db_interval_all"] = json.dumps(pred["level_difference_interval_db"])
    extra_attrs["run_level_scatter_db"] = pred["run_level_scatter_db"]
    measured = {"ref": ref, "held": held, "psd_meas": psd_meas, "sim_mean": sim_mean}
    return extra_attrs, measured


def _rms_interval_variables(pred: Mapping[str, Any]) -> dict[str, Any]:
    """Predictive intervals of ``stop.nc``'s RMS curve (held-out mean and one run) and the
    probability of self-excitation per speed bin."""
    lvl = f"{100 * pred['level']:g} %"
    return {
        "rms_acc_tangential_pred_lower": (
            "speed_bin",
            pred["heldout_lower"],
            {
                "units": "m s-2",
                "long_name": f"lower end of the {lvl} predictive interval of the held-out runs' mean RMS",
            },
        ),
        "rms_acc_tangential_pred_upper": (
            "speed_bin",
            pred["heldout_upper"],
            {
                "units": "m s-2",
                "long_name": f"upper end of the {lvl} predictive interval of the held-out runs' mean RMS",
            },
        ),
        "rms_acc_tangential_pred_run_lower": (
            "speed_bin",
            pred["run_lower"],
            {
                "units": "m s-2",
                "long_name": f"lower end of the {lvl} predictive interval of one run's RMS",
            },
        ),
        "rms_acc_tangential_pred_run_upper": (
            "speed_bin",
            pred["run_upper"],
            {
                "units": "m s-2",
                "long_name": f"upper end of the {lvl} predictive interval of one run's RMS",
            },
        ),
        "p_self_excited": (
            "speed_bin",
            pred["p_self_excited"],
            {
                "units": "1",
                "long_name": "probability that the mode is linearly unstable somewhere in the speed bin "
                "(calibration draws)",
            },
        ),
    }


def _calibrated_rms_variables(
    pub: Mapping[str, Any],
    calib: Mapping[str, Any],
    pred: Mapping[str, Any],
    measured: Mapping[str, Any],
    exp_rms: np.ndarray,
) -> dict[str, Any]:
    """The calibrated stops' RMS variables of ``stop.nc``: per-stop RMS curves, the published
    model's curve, the measured training/held-out means, the predictive intervals of the RMS
    and the probability of self-excitation."""
    sim_runs = calib["sim_runs"]
    sim_mean, ref = measured["sim_mean"], measured["ref"]
    sim_std = S.nanstd(sim_runs) if len(calib["sims"]) > 1 else np.full_like(sim_mean, np.nan)
    return {
        "rms_acc_tangential_sim_runs": (
            ("sim_run", "speed_bin"),
            sim_runs,
            {
                "units": "m s-2",
                "long_name": "RMS pad tangential acceleration per speed bin, each calibrated stop",
            },
        ),
        "rms_acc_tangential_sim_std": (
            "speed_bin",
            sim_std,
            {"units": "m s-2", "long_name": "std over the calibrated stops of the RMS per speed bin"},
        ),
        "rms_acc_tangential_published": (
            "speed_bin",
            pub["rms"],
            {
                "units": "m s-2",
                "long_name": "RMS pad tangential acceleration, model as published (no forcing)",
            },
        ),
        "rms_acc_tangential_exp_train": (
            "speed_bin",
            ref["train"],
            {
                "units": "m s-2",
                "long_name": "measured RMS pad tangential acceleration, mean over training runs",
            },
        ),
        "rms_acc_tangential_exp_heldout": (
            "speed_bin",
            ref.get("heldout", np.full_like(exp_rms, np.nan)),
            {
                "units": "m s-2",
                "long_name": "measured RMS pad tangential acceleration, mean over held-out runs",
            },
        ),
        **_rms_interval_variables(pred),
    }


def _calibrated_psd_variables(
    calib: Mapping[str, Any], pred: Mapping[str, Any], measured: Mapping[str, Any]
) -> dict[str, Any]:
    """The calibrated stops' PSD variables of ``stop.nc``: the simulated mean, the predictive
    interval of the held-out runs' mean PSD and the measured means."""
    sim_psd, freq = calib["sim_psd"], calib["freq"]
    held, psd_meas = measured["held"], measured["psd_meas"]
    lvl = f"{100 * pred['level']:g} %"
    return {
        "psd_acc_tangential_sim": (
            "frequency",
            S.nanmean(sim_psd),
            {
                "units": "m2 s-4 Hz-1",
                "long_name": "Welch PSD of the pad tangential acceleration, mean over calibrated stops",
            },
        ),
        "psd_acc_tangential_pred_lower": (
            "frequency",
            pred["psd_lower"],
            {
                "units": "m2 s-4 Hz-1",
                "long_name": f"lower end of the {lvl} predictive interval of the held-out runs' mean PSD",
            },
        ),
        "psd_acc_tangential_pred_upper": (
            "frequency",
            pred["psd_upper"],
            {
                "units": "m2 s-4 Hz-1",
                "long_name": f"upper end of the {lvl} predictive interval of the held-out runs' mean PSD",
            },
        ),
        "psd_acc_tangential_exp": (
            "frequency",
            S.nanmean(psd_meas),
            {"units": "m2 s-4 Hz-1", "long_name": "measured Welch PSD of acc_tangential, mean over runs"},
        ),
        "psd_acc_tangential_exp_heldout": (
            "frequency",
            S.nanmean(psd_meas[held]) if held.any() else np.full(freq.size, np.nan),
            {
                "units": "m2 s-4 Hz-1",
                "long_name": "measured Welch PSD of acc_tangential, mean over held-out runs",
            },
        ),
    }


def _published_scores(pub: Mapping[str, Any], exp_rms: np.ndarray) -> dict[str, Any]:
    """Scores of the model as published (no calibration) and of the nulls, all runs."""
    extra_attrs: dict[str, Any] = {}
    for pname, sc in S.scores(
        {
            "published": pub["rms"],
            "zero": np.zeros_like(exp_rms),
            "constant": np.full_like(exp_rms, float(np.nanmean(exp_rms))),
        },
        exp_rms,
    ).items():
        extra_attrs[f"nrmse_range_percent_{pname}_all"] = sc["nrmse_range"]
    return extra_attrs


def _stop_coords(
    t: np.ndarray, centres: np.ndarray, pre: xr.Dataset, calib: Mapping[str, Any] | None
) -> dict:
    """Coordinates of ``stop.nc``: time and speed bins, and with a calibration the frequency
    grid and the calibrated stops."""
    coords: dict[str, Any] = {
        "time": ("time", t, {"units": "s", "long_name": "time"}),
        "speed_bin": ("speed_bin", centres, {"units": "km/h", "long_name": "speed bin centre"}),
    }
    if calib is not None:
        coords["frequency"] = (
            "frequency",
            pre["frequency"].values,
            {"units": "Hz", "long_name": "frequency"},
        )
        coords["sim_run"] = (
            "sim_run",
            np.arange(1, len(calib["sims"]) + 1),
            {"units": "1", "long_name": "calibrated stop"},
        )
    return coords


def _stop_attrs(
    pub: Mapping[str, Any],
    cfg: Mapping[str, Any],
    res: Mapping[str, Any],
    err: Mapping[str, Any],
    extra_attrs: Mapping[str, Any],
    calibrated: bool,
    temp: float,
    campaign: str,
) -> dict[str, Any]:
    """Global attributes of ``stop.nc``: the condition, the model's geometry and friction, the
    integrator's counts and the scores."""
    model = pub["model"]
    t = res["t"]
    fr = pub["friction"]
    return {
        "campaign": campaign,
        "ambient_temperature": float(temp),
        "model": model.name,
        "prediction": "calibrated" if calibrated else "published",
        "start_speed": pub["v_start"],
        "end_speed": float(cfg["stop"]["end_speed"]),
        "stop_duration": float(t[-1]),
        "integrator_steps": res["steps"],
        "integrator_rejected": res["rejected"],
        "rmse": err["rmse"],
        "nrmse_range_percent": err["nrmse_range"],
        "nrmse_mean_percent": err["nrmse_mean"],
        "rmse_bins": err["bins"],
        "friction_radius": model.friction_radius,
        "wheel_radius": model.rolling_radius,
        "pads": model.faces,
        "clamp_force": model.clamp_force,
        **runs.friction_attrs(fr),
        **extra_attrs,
        **{k: float(v) for k, v in cfg.get("verdict", {}).items()},
    }


def _time_series_variables(res: Mapping[str, Any], model: Any, which: str, acc: np.ndarray) -> dict[str, Any]:
    """Time series of ``stop.nc`` (one integrated stop, ``which``): speed, pad velocity and
    acceleration, disc acceleration, sliding speed."""
    y, f = res["y"], res["f"]
    speed = speed_from_angular(y[:, 5], model.rolling_radius)
    return {
        "speed": (
            "time",
            speed,
            {"units": "km/h", "long_name": "mean-motion speed omega0 * wheel_radius"},
        ),
        "pad_velocity": (
            "time",
            y[:, 1],
            {"units": "m s-1", "long_name": f"pad tangential velocity ({which})"},
        ),
        "pad_acceleration": (
            "time",
            acc,
            {"units": "m s-2", "long_name": f"pad tangential acceleration ({which})"},
        ),
        "disc_acceleration": (
            "time",
            f[:, 3],
            {"units": "rad s-2", "long_name": "disc torsional acceleration"},
        ),
        "sliding_speed": (
            "time",
            (y[:, 5] + y[:, 3]) * model.friction_radius - y[:, 1],
            {"units": "m s-1", "long_name": "disc-pad relative velocity"},
        ),
    }


def stop_dataset(
    pub: Mapping[str, Any],
    pre: xr.Dataset,
    cal: Mapping[str, Any] | None,
    calib: Mapping[str, Any] | None,
    pred: Mapping[str, Any] | None,
    cfg: Mapping[str, Any],
    temp: float,
    campaign: str,
) -> xr.Dataset:
    """``stop.nc``: the time series of the first calibrated stop (or of the published run), the
    RMS curves and PSDs, the predictive intervals and the in-sample scores."""
    model = pub["model"]
    centres = pub["centres"]
    exp_rms = np.asarray(pre["rms_acc_tangential_mean"].values, dtype=float)
    extra: dict[str, Any] = {}
    extra_attrs: dict[str, Any] = {"published_pad_frequency": C.published_frequency(model)}
    res = pub["res"]
    if calib is not None and cal is not None and pred is not None:
        scores, measured = _calibrated_scores(pub, pre, cal, calib, pred, cfg, exp_rms)
        extra_attrs.update(scores)
        extra = {
            **_calibrated_rms_variables(pub, calib, pred, measured, exp_rms),
            **_calibrated_psd_variables(calib, pred, measured),
        }
        res = calib["sims"][0]
        sim_rms = measured["sim_mean"]
    else:
        sim_rms = pub["rms"]
        extra_attrs.update(_published_scores(pub, exp_rms))
    err = S.rmse_percent(sim_rms, exp_rms)
    coords = _stop_coords(res["t"], centres, pre, calib)
    calibrated = calib is not None
    which = "calibrated model, first stop" if calibrated else "model as published"
    acc = res["acc"] if calibrated else res["f"][:, 1]
    ds = xr.Dataset(
        {
            **_time_series_variables(res, model, which, acc),
            "rms_acc_tangential_sim": (
                "speed_bin",
                sim_rms,
                {
                    "units": "m s-2",
                    "long_name": "simulated RMS pad tangential acceleration per speed bin "
                    f"({which.split(',')[0]}; calibrated: mean over stops)",
                },
            ),
            "rms_acc_tangential_exp": (
                "speed_bin",
                exp_rms,
                {"units": "m s-2", "long_name": "measured RMS pad tangential acceleration (mean over runs)"},
            ),
            "rms_acc_tangential_exp_std": (
                "speed_bin",
                np.asarray(pre["rms_acc_tangential_std"].values, dtype=float),
                {"units": "m s-2", "long_name": "measured RMS pad tangential acceleration, std over runs"},
            ),
            **extra,
        },
        coords=coords,
    )
    ds.attrs.update(_stop_attrs(pub, cfg, res, err, extra_attrs, calibrated, temp, campaign))
    return ds


def simulate_stop(
    params_path: str,
    pre_cond_path: str,
    cfg: dict[str, Any],
    temp: float,
    campaign: str,
    calibration_path: str | None = None,
    workers: int = 1,
) -> xr.Dataset:
    """Deceleration of the rig configuration against the measured stop (paper A Fig. 11).

    Always: the model as published and the zero and constant-mean predictors. With
    ``calibration_path`` (a ``vibration.json`` of :mod:`brakefiv.calibrate`) also
    ``cfg['calibrate']['stops']`` stops of the calibrated model and the predictive intervals;
    the time series are then those of the first calibrated stop. ``workers``: processes for the
    calibrated stops (the result does not depend on it).

    Parameters
    ----------
    params_path : str
        ``params.json`` of the temperature (the model as published).
    pre_cond_path : str
        Per-condition preprocessed stop file.
    cfg : dict
        The ``simulate`` config section plus ``calibrate``.
    temp : float
        Ambient temperature [degC].
    campaign : str
        Campaign name.
    calibration_path : str or None
        ``vibration.json`` of the calibration stage, or None.
    workers : int
        Processes for the calibrated stops.

    Returns
    -------
    xarray.Dataset
        ``stop.nc``: time series, RMS curves and PSDs, predictive intervals and scores.
    """
    with xr.open_dataset(pre_cond_path) as pre:
        pre.load()
    pub = published_stop(params_path, pre, pre_cond_path, cfg)
    cal = calib = pred = None
    if calibration_path is not None:
        cal = read_calibration(calibration_path)
        calib = calibrated_stop(pub, pre, pre_cond_path, cal, cfg, temp, campaign, workers)
        pred = stop_prediction(cal, pre_cond_path, calib["sim_runs"], calib["sim_psd"], cfg, temp, campaign)
    return stop_dataset(pub, pre, cal, calib, pred, cfg, temp, campaign)


# ---------------------------------------------------------------- drags
def _drag_measured(pre: xr.Dataset, path: str) -> tuple[np.ndarray, float]:
    """Per-run RMS [m s-2] of a drag condition (``sqrt`` of the window-count-weighted mean of
    its bins' rms^2) and the mean analysed duration per run in windows."""
    for var in ("rms_acc_tangential", "rms_window_count", "psd_acc_tangential"):
        if var not in pre:
            raise InputDataError(f"{path}: missing variable {var!r} (calibrated drag)")
    rms = np.asarray(pre["rms_acc_tangential"].transpose("run", "speed_bin").values, dtype=float)
    cnt = np.asarray(pre["rms_window_count"].transpose("run", "speed_bin").values, dtype=float)
    cnt = np.where(np.isfinite(cnt) & np.isfinite(rms), cnt, 0.0)
    n = cnt.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        per_run = np.sqrt(np.where(n > 0, np.sum(np.where(cnt > 0, rms, 0.0) ** 2 * cnt, axis=1) / n, np.nan))
    if not np.isfinite(per_run).any():
        raise InputDataError(f"{path}: no RMS window in any run (calibrated drag)")
    return per_run, float(np.mean(n[n > 0]))


def no_drags(temp: float, campaign: str, reason: str) -> xr.Dataset:
    """The drags file of a temperature without calibrated drags (``reason``): zero drag speeds,
    so that every temperature's stop job has the same outputs.

    Parameters
    ----------
    temp : float
        Ambient temperature [degC].
    campaign : str
        Campaign name.
    reason : str
        Why there are no calibrated drags (an attribute).

    Returns
    -------
    xarray.Dataset
        ``drags.nc`` with zero drag speeds.
    """
    ds = xr.Dataset(
        coords={"drag_speed": ("drag_speed", np.zeros(0), {"units": "km/h", "long_name": "drag speed"})}
    )
    ds.attrs.update(
        {"campaign": campaign, "ambient_temperature": float(temp), "prediction": "none", "reason": reason}
    )
    return ds


def _db(x: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return 20.0 * np.log10(np.where(np.asarray(x) > 0, x, np.nan))


def _branch_spectra(
    name: str,
    mask: np.ndarray,
    sims: np.ndarray,
    an: Mapping[str, np.ndarray],
    sim_psd: np.ndarray,
    freq: np.ndarray,
    cal: Mapping[str, Any],
) -> np.ndarray:
    """PSDs of one branch's draws at a drag speed: for the quiet branch the draws' linear
    spectra moved to the time-domain drags' mean inside the calibrated band (the drags'
    mean outside it); for the self-excited branch the simulated drags' spectra."""
    band_hi = float(cal["tangential"]["band_high"])
    if name == "quiet":
        # the draws' linear spectra, moved to the time-domain drags' mean inside the band
        psd_d = an["psd"][mask]
        if sims.any():
            mean_sim = np.nanmean(sim_psd[sims], axis=0)
            inband = (freq >= float(cal["tangential"]["band_low"])) & (freq <= band_hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = mean_sim / np.maximum(np.nanmedian(psd_d, axis=0), 1e-300)
            psd_d = np.where(
                inband[None, :],
                psd_d * np.where(np.isfinite(ratio), ratio, 1.0)[None, :],
                mean_sim[None, :],
            )
    else:
        psd_d = sim_psd[sims]
    return psd_d


def drag_prediction(
    cal: Mapping[str, Any],
    stop_path: str,
    v: float,
    duration: float,
    n_meas: int,
    freq: np.ndarray,
    df: float,
    window: str,
    sim_levels: np.ndarray,
    sim_branch: np.ndarray,
    sim_psd: np.ndarray,
    an: Mapping[str, np.ndarray],
    cfg: Mapping[str, Any],
    rng: np.random.Generator,
) -> dict[str, Any]:
    """Predictive distribution of one drag speed: P(self-excited), per plausible branch the
    level [dB re 1 m s-2] (centre and interval of the measured runs' mean of 20 log10 RMS,
    widened by the run-to-run scatter of the training stops at that speed) and the dominant
    frequency's distribution."""
    c = cfg["calibrate"]
    pred = c["predictive"]
    level, p_min = float(pred["level"]), float(pred["branch_min_probability"])
    cond = read_condition(stop_path, c)
    held = np.isin(cond.runs, np.asarray(cal["heldout_runs"], dtype=int))
    rows = np.flatnonzero(~held)
    rms_train = np.where(cond.windows[rows] > 0, cond.rms[rows], np.nan)
    sd_b, dof = P.run_scatter(rms_train)
    b = int(np.argmin(np.abs(cond.speed - v)))
    sd = float(sd_b[b]) if np.isfinite(sd_b[b]) else P.pooled(sd_b)
    sd_db = 20.0 / math.log(10.0) * sd
    unstable = an["zeta_eff"] < 0.0
    p_se = float(unstable.mean())
    an_db = _db(an["rms"])
    out: dict[str, Any] = {"p_self_excited": p_se, "summary": P.branch_summary(p_se, p_min), "branches": {}}
    tol = float(c["validation"]["frequency_tolerance"])
    pk = c["peak"]
    psd_sd_db = np.full(freq.size, 10.0 / math.log(10.0) * sd)  # the PSD level scatters like the level
    for name, prob, mask in (("quiet", 1.0 - p_se, ~unstable), ("self-excited", p_se, unstable)):
        if prob < p_min or not mask.any():
            continue
        sims = sim_branch == (1 if name == "self-excited" else 0)
        if sims.any():
            centre = float(np.nanmean(sim_levels[sims]))
        elif name == "quiet":
            centre = float(np.nanmedian(an_db[mask]))
        else:
            continue
        if name == "quiet":
            shifts = an_db[mask] - np.nanmedian(an_db[mask])
        else:
            lv = sim_levels[sims]
            shifts = lv - np.nanmean(lv) if lv.size > 1 else np.zeros(1)
        s = np.repeat(centre + shifts, 50)
        s = s + P.scatter_noise(rng, s.shape, sd_db, n_meas, dof)
        lo, hi = P.interval(s, level)
        band_hi = float(cal["tangential"]["band_high"])
        psd_d = _branch_spectra(name, mask, sims, an, sim_psd, freq, cal)
        peaks = P.dominant_distribution(
            psd_d,
            freq,
            float(pk["min_frequency"]),
            min(float(pk["max_frequency"]), band_hi),
            psd_sd_db,
            n_meas,
            dof,
            rng,
            tol,
        )
        out["branches"][name] = {
            "probability": prob,
            "level_db": centre,
            "interval_db": [float(lo), float(hi)],
            "simulated": int(sims.sum()),
            "dominant_frequency": peaks,
        }
    out["scatter_db"] = sd_db
    out["dof"] = dof
    return out


def _simulated_drags(
    pre: xr.Dataset,
    path: str,
    draws: list[Any],
    cal: Mapping[str, Any],
    v: float,
    duration: float,
    st: Mapping[str, Any],
    freq: np.ndarray,
    cfg: Mapping[str, Any],
    temp: float,
    campaign: str,
    workers: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The calibrated drags of the mode draws ``draws`` at speed ``v`` [km/h], integrated on the
    rig model of the measured file at its sampling rate and analysed like the measurement:
    RMS per drag [m s-2] and Welch PSD per drag [m2 s-4 Hz-1] on ``freq``."""
    c = cfg["calibrate"]
    attrs = dict(pre.attrs)
    model = rig_model(cfg["rig"], attrs, path, regularisation(cfg))
    fs = float(np.nanmedian(pre["sampling_rate"].values))
    num = runs.Numerics.from_config({**cfg["numerics"], "output_step": 1.0 / fs})
    res = C.simulate_drags(
        model,
        draws,
        cal,
        v,
        duration,
        st["transient"],
        num,
        cfg["constant"]["perturbation"],
        c,
        campaign,
        temp,
        fs,
        workers,
    )
    sim_rms = np.array([S.run_rms(r["t"], r["acc"], st["window"]) for r in res])
    sp = np.array(
        [S.welch_psd(r["t"], r["acc"], st["segment"], st["overlap"], freq, st["window_name"]) for r in res]
    )
    return sim_rms, sp


def _drag_condition(
    path: str,
    freq: np.ndarray | None,
    cal: Mapping[str, Any],
    modes: list[Any],
    geom: Any,
    band: tuple[float, float],
    stop_path: str,
    cfg: Mapping[str, Any],
    temp: float,
    campaign: str,
    workers: int,
) -> tuple[dict[str, Any], np.ndarray]:
    """One measured drag condition against its calibrated drags: the measured per-run RMS,
    the analytic branch probabilities, the simulated drags of stratified draws, their PSDs
    and the predictive distribution (:func:`drag_prediction`). Returns the condition's row
    and the frequency grid (``freq``, or the file's when ``freq`` is None; a file on another
    grid raises InputDataError)."""
    c = cfg["calibrate"]
    p_min = float(c["predictive"]["branch_min_probability"])
    with xr.open_dataset(path) as pre:
        pre.load()
    attrs = dict(pre.attrs)
    if "nominal_speed" not in attrs:
        raise InputDataError(f"{path}: missing global attribute 'nominal_speed' (drag speed)")
    v = float(attrs["nominal_speed"])
    st = _settings(attrs, c)
    per_run, n_win = _drag_measured(pre, path)
    f = np.asarray(pre["frequency"].values, dtype=float)
    if freq is None:
        freq = f
    elif f.size != freq.size or not np.allclose(f, freq):
        raise InputDataError(f"{path}: frequency grid differs from the other drag conditions")
    duration = n_win * st["window"]
    df = float(np.median(np.diff(f)))
    an = P.analytic_drag(modes, geom, v, duration, f, df, band, st["window_name"])
    unstable = an["zeta_eff"] < 0.0
    pick = P.stratified_draws(unstable, int(c["drags"]), p_min)
    sim_rms, sp = _simulated_drags(
        pre, path, [modes[i] for i in pick], cal, v, duration, st, freq, cfg, temp, campaign, workers
    )
    branch = np.array([1 if unstable[i] else 0 for i in pick])
    gen = make_rng(int(c["seed"]), "predictive-drag", campaign, float(temp), v)
    n_meas = int(np.sum(np.isfinite(per_run) & (per_run > 0)))
    pr = drag_prediction(
        cal,
        stop_path,
        v,
        duration,
        n_meas,
        freq,
        df,
        st["window_name"],
        _db(sim_rms),
        branch,
        sp,
        an,
        cfg,
        gen,
    )
    pm = S.nanmean(np.asarray(pre["psd_acc_tangential"].transpose("run", "frequency").values, dtype=float))
    pk = c["peak"]
    row = {
        "v": v,
        "meas": per_run,
        "sim": sim_rms,
        "branch": branch,
        "draw": np.array(pick),
        "psd_m": pm,
        "psd_s": S.nanmean(sp),
        "fdom_m": S.dominant(freq, pm, pk["min_frequency"], pk["max_frequency"]),
        "fdom_s": S.dominant(freq, S.nanmean(sp), pk["min_frequency"], pk["max_frequency"]),
        "lev": float(np.nanmean(_db(per_run)) - np.nanmean(_db(sim_rms))),
        "pred": pr,
        "duration": duration,
    }
    return row, freq


def _col(rows: list[dict[str, Any]], key: str) -> np.ndarray:
    """One field of every drag condition's row, stacked over the drag speeds."""
    return np.array([r[key] for r in rows])


def _branch_field(rows: list[dict[str, Any]], name: str, key: str, k: int | None = None) -> np.ndarray:
    """Field ``key`` (element ``k``) of branch ``name`` of each row's prediction; NaN where
    the branch has no prediction."""
    vals = []
    for r in rows:
        b = r["pred"]["branches"].get(name)
        vals.append(np.nan if b is None else (b[key] if k is None else b[key][k]))
    return np.array(vals, dtype=float)


def _drag_run_variables(rows: list[dict[str, Any]], m_arr: np.ndarray) -> dict[str, Any]:
    """Measured and calibrated drags of ``drags.nc``: RMS per run, branch and draw of each
    calibrated drag, mean PSDs, level differences and dominant frequencies."""
    return {
        "rms_acc_tangential_exp_runs": (
            ("drag_speed", "run_index"),
            m_arr,
            {"units": "m s-2", "long_name": "measured RMS pad tangential acceleration of each drag run"},
        ),
        "rms_acc_tangential_sim_runs": (
            ("drag_speed", "sim_run"),
            _col(rows, "sim"),
            {"units": "m s-2", "long_name": "RMS pad tangential acceleration of each calibrated drag"},
        ),
        "sim_branch": (
            ("drag_speed", "sim_run"),
            _col(rows, "branch"),
            {
                "units": "1",
                "long_name": "branch of each calibrated drag's draw: 1 linearly unstable (self-excited), "
                "0 stable",
            },
        ),
        "sim_draw": (
            ("drag_speed", "sim_run"),
            _col(rows, "draw"),
            {"units": "1", "long_name": "index of each calibrated drag's parameter draw"},
        ),
        "psd_acc_tangential_exp": (
            ("drag_speed", "frequency"),
            _col(rows, "psd_m"),
            {"units": "m2 s-4 Hz-1", "long_name": "measured Welch PSD of acc_tangential, mean over runs"},
        ),
        "psd_acc_tangential_sim": (
            ("drag_speed", "frequency"),
            _col(rows, "psd_s"),
            {
                "units": "m2 s-4 Hz-1",
                "long_name": "Welch PSD of the calibrated drags' pad acceleration, mean",
            },
        ),
        "level_difference_db": (
            "drag_speed",
            _col(rows, "lev"),
            {"units": "dB", "long_name": "measured - calibrated mean level of 20 log10 RMS over runs"},
        ),
        "dominant_frequency_exp": (
            "drag_speed",
            _col(rows, "fdom_m"),
            {"units": "Hz", "long_name": "dominant frequency of the measured mean PSD"},
        ),
        "dominant_frequency_sim": (
            "drag_speed",
            _col(rows, "fdom_s"),
            {"units": "Hz", "long_name": "dominant frequency of the calibrated drags' mean PSD"},
        ),
    }


def _drag_level_variables(rows: list[dict[str, Any]], lvl: str) -> dict[str, Any]:
    """Predictive distribution of ``drags.nc``: probability of self-excitation and the
    predicted levels with their intervals per branch, and the analysed durations."""
    out: dict[str, Any] = {
        "p_self_excited": (
            "drag_speed",
            np.array([r["pred"]["p_self_excited"] for r in rows]),
            {
                "units": "1",
                "long_name": "probability that the mode is self-excited at the drag speed "
                "(calibration draws)",
            },
        ),
    }
    for branch, label in (("quiet", "quiet"), ("self-excited", "self_excited")):
        out[f"level_{label}_db"] = (
            "drag_speed",
            _branch_field(rows, branch, "level_db"),
            {
                "units": "dB re 1 m s-2",
                "long_name": f"predicted mean of 20 log10 RMS over the measured runs, {branch} branch",
            },
        )
        for end, k in (("lower", 0), ("upper", 1)):
            out[f"level_{label}_{end}_db"] = (
                "drag_speed",
                _branch_field(rows, branch, "interval_db", k),
                {
                    "units": "dB re 1 m s-2",
                    "long_name": f"{end} end of the {lvl} predictive interval, {branch} branch",
                },
            )
    out["record_duration"] = (
        "drag_speed",
        _col(rows, "duration"),
        {"units": "s", "long_name": "analysed duration of a measured drag run"},
    )
    return out


def simulate_drags(
    params_path: str,
    drag_paths: list[str],
    cfg: dict[str, Any],
    temp: float,
    campaign: str,
    calibration_path: str,
    stop_path: str,
    workers: int = 1,
) -> xr.Dataset:
    """Calibrated drags of one temperature against the measured drag conditions (module
    docstring). The calibration comes from the stop condition's training runs only, so every
    drag is a prediction at a speed the calibration did not see as a stationary record, and
    no drag run is ever fitted.

    Parameters
    ----------
    params_path : str
        ``params.json`` of the temperature (kept for the rule's interface).
    drag_paths : list of str
        Per-condition preprocessed drag files of the temperature.
    cfg : dict
        The ``simulate`` config section plus ``calibrate``.
    temp : float
        Ambient temperature [degC].
    campaign : str
        Campaign name.
    calibration_path : str
        ``vibration.json`` of the calibration stage.
    stop_path : str
        Per-condition preprocessed stop file (the training runs' scatter).
    workers : int
        Processes for the drags.

    Returns
    -------
    xarray.Dataset
        ``drags.nc``: measured and calibrated drags per speed, their PSDs and the predictive distribution.
    """
    cal = read_calibration(calibration_path)
    c = cfg["calibrate"]
    pred = c["predictive"]
    p_min = float(pred["branch_min_probability"])
    stop_cond = read_condition(stop_path, c)
    held = np.isin(stop_cond.runs, np.asarray(cal["heldout_runs"], dtype=int))
    geom = geometry(stop_cond, np.flatnonzero(~held), float(cal["pad_mass"]), int(c["speed_subdivisions"]))
    band = (float(cal["tangential"]["band_low"]), float(cal["tangential"]["band_high"]))
    modes = draw_modes(cal, int(pred["draws"]))
    rows: list[dict[str, Any]] = []
    freq = None
    for path in drag_paths:
        row, freq = _drag_condition(
            path, freq, cal, modes, geom, band, stop_path, cfg, temp, campaign, workers
        )
        rows.append(row)
    rows.sort(key=lambda r: r["v"])
    n_meas = max(r["meas"].size for r in rows)
    m_arr = np.full((len(rows), n_meas), np.nan)
    for i, r in enumerate(rows):
        m_arr[i, : r["meas"].size] = r["meas"]

    lvl = f"{100 * float(pred['level']):g} %"
    ds = xr.Dataset(
        {
            **_drag_run_variables(rows, m_arr),
            **_drag_level_variables(rows, lvl),
        },
        coords={
            "drag_speed": ("drag_speed", _col(rows, "v"), {"units": "km/h", "long_name": "drag speed"}),
            "frequency": ("frequency", freq, {"units": "Hz", "long_name": "frequency"}),
            "sim_run": (
                "sim_run",
                np.arange(1, int(c["drags"]) + 1),
                {"units": "1", "long_name": "calibrated drag"},
            ),
            "run_index": (
                "run_index",
                np.arange(1, n_meas + 1),
                {"units": "1", "long_name": "measured run (order)"},
            ),
        },
    )
    ds.attrs.update(
        {
            "campaign": campaign,
            "ambient_temperature": float(temp),
            "prediction": "calibrated",
            "calibration_source": "stop condition, training runs (calibrate/T<t>/vibration.json)",
            "calibration_status": cal.get("status", "ok"),
            "calibrated_drags": int(c["drags"]),
            "predictive_level": float(pred["level"]),
            "predictive_branch_min_probability": p_min,
            "predictions": json.dumps({f"{r['v']:g}": r["pred"] for r in rows}),
        }
    )
    return ds
