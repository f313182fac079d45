"""Stage functions of the simulate rules: one call per rule script, no Snakemake here.

Each function takes input paths / config dicts and returns what the rule writes.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.errors import InputDataError
from brakefiv.identify.vibration import calibrate_condition, read_calibration
from brakefiv.io import read_json
from brakefiv.laws import Friction
from brakefiv.simulate import calibrated as cal_mod
from brakefiv.simulate import runs, stability, sweep
from brakefiv.simulate.model import rig_model, train_model
from brakefiv.units import speed_from_angular

__all__ = [
    "bifurcation",
    "calibrate_vibration",
    "claims_table",
    "load_friction",
    "load_identified",
    "no_drags",
    "onset_table",
    "regularisation",
    "simulate_constant",
    "simulate_drags",
    "simulate_stop",
    "stability_maps",
    "temperature_sweep",
]


def load_friction(path: str) -> Friction:
    """The identified law with its values from an identify ``params.json``.

    Any law of the registry (:meth:`brakefiv.laws.Friction.from_document`); the brake model
    needs a friction coefficient (``quantity`` ``mu``) of the sliding speed in m/s
    (``velocity`` ``linear``), with values inside the law's physical bounds
    (:meth:`brakefiv.laws.FrictionLaw.violations`; eq. (1): ``mu_k, mu_s, alpha >= 0``,
    ``beta > 0``).

    Raises
    ------
    InputDataError
        Naming ``path`` and the key: unreadable file, unknown law, missing or non-finite
        parameter, another quantity or velocity, or a value out of bounds.
    """
    try:
        data = read_json(path)
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{path}: cannot read identification result ({exc})") from exc
    if not isinstance(data, dict):
        raise InputDataError(f"{path}: expected a JSON object")
    friction = Friction.from_document(data, path)
    if friction.quantity != "mu" or friction.velocity != "linear":
        raise InputDataError(
            f"{path}: the brake model needs a friction coefficient law (quantity 'mu') of the sliding "
            f"speed in m/s (velocity 'linear'), got quantity {friction.quantity!r}, velocity "
            f"{friction.velocity!r}"
        )
    bad = friction.law.violations(friction.values)
    if bad:
        raise InputDataError(
            f"{path}: params of law {friction.name!r} out of physical bounds: {', '.join(bad)}"
        )
    return friction


def load_identified(paths: dict[float, str]) -> dict[float, Friction]:
    """Temperature [degC] -> identified law (:func:`load_friction`) of each ``params.json``."""
    return {float(t): load_friction(p) for t, p in paths.items()}


def regularisation(cfg: dict[str, Any]) -> float:
    """``simulate.numerics.regularisation_velocity`` [m/s] of ``cfg`` (the ``simulate`` section).

    0 when absent (a config without the key, e.g. built before it existed): then only laws without a
    sign function can be simulated (:meth:`~brakefiv.simulate.model.BrakeModel.check_friction`).
    """
    return float(cfg["numerics"].get("regularisation_velocity", 0.0))


def _constant_measures(
    cfg: dict[str, Any],
    model: Any,
    friction: Friction,
    speed: float,
    duration: float | None = None,
    discard: float | None = None,
) -> tuple[dict, dict]:
    c = cfg["constant"]
    num = runs.Numerics.from_config(cfg["numerics"])
    res = runs.run_constant(model, friction, speed, duration or c["duration"], num, c["perturbation"])
    meas = runs.response_measures(
        model, res, c["discard"] if discard is None else discard, c["stick_tolerance"]
    )
    return res, meas


def simulate_constant(
    params_path: str, cfg: dict[str, Any], temp: float, speed: float, campaign: str
) -> xr.Dataset:
    """Constant-speed run of the train configuration (paper A Figs 12-15; rule simulate_constant).

    Parameters
    ----------
    params_path
        The identified law (``params.json``, any law of the registry, :func:`load_friction`).
    cfg
        The ``simulate`` config section.
    temp
        Ambient temperature of the identification [degC] (an attribute).
    speed
        Train speed [km/h].
    campaign
        Campaign name (an attribute).

    Returns
    -------
    xarray.Dataset
        :func:`brakefiv.simulate.runs.constant_dataset` with the response measures, the linear
        growth rate [1/s] and the friction slope [s/m] at steady sliding.
    """
    friction = load_friction(params_path)
    model = train_model(cfg["train"], regularisation(cfg))
    res, meas = _constant_measures(cfg, model, friction, speed)
    op = stability.operating_point(model, friction, speed)
    meas["growth_rate"] = stability.growth_rate(model, friction, speed)
    meas["friction_slope"] = op["slope"]
    return runs.constant_dataset(
        model,
        friction,
        speed,
        res,
        meas,
        {"campaign": campaign, "ambient_temperature": float(temp), "discard": cfg["constant"]["discard"]},
    )


def simulate_stop(
    params_path: str,
    pre_cond_path: str,
    cfg: dict[str, Any],
    temp: float,
    campaign: str,
    calibration_path: str | None = None,
    workers: int = 1,
) -> xr.Dataset:
    """Deceleration of the rig configuration against the measured stop (paper A Fig 11).

    Always: the model as published (modes from config ``simulate.rig``, no forcing) and the
    zero and constant-mean predictors. With ``calibration_path`` (a vibration.json of
    :mod:`brakefiv.identify.vibration`) also ``cfg['calibration']['stops']`` stops of the
    calibrated model (:mod:`brakefiv.simulate.calibrated`); the time series are then those
    of the first calibrated stop, and the Fig. 11 RMSE (``nrmse_range_percent``) is the
    calibrated model's. The held-out runs (scored apart) are those of the calibration.
    ``workers``: processes for the calibrated stops (the result does not depend on it).
    """
    friction = load_friction(params_path)
    with xr.open_dataset(pre_cond_path) as pre:
        pre.load()
    for var in ("rms_acc_tangential_mean", "rms_acc_tangential_std"):
        if var not in pre:
            raise InputDataError(f"{pre_cond_path}: missing variable {var!r}")
    if "speed_bin" not in pre.coords:
        raise InputDataError(f"{pre_cond_path}: missing coordinate 'speed_bin'")
    attrs = dict(pre.attrs)
    model = rig_model(cfg["rig"], attrs, pre_cond_path, regularisation(cfg))
    s = cfg["stop"]
    if "nominal_speed" not in attrs:
        raise InputDataError(f"{pre_cond_path}: missing global attribute 'nominal_speed' (stop start speed)")
    v_start = float(attrs["nominal_speed"])
    num = runs.Numerics.from_config({**cfg["numerics"], "output_step": s["output_step"]})
    res = runs.run_stop(
        model, friction, v_start, s["end_speed"], s["max_duration"], num, cfg["constant"]["perturbation"]
    )
    centres = np.asarray(pre["speed_bin"].values, dtype=float)
    pub_speed = speed_from_angular(res["y"][:, 5], model.rolling_radius)
    pub_rms = runs.bin_rms(pub_speed, res["f"][:, 1], centres)
    exp_rms = np.asarray(pre["rms_acc_tangential_mean"].values, dtype=float)
    extra: dict[str, Any] = {}
    extra_attrs: dict[str, Any] = {"published_pad_frequency": cal_mod.published_frequency(model)}
    sims = None
    if calibration_path is not None:
        cal = read_calibration(calibration_path)
        for var in ("rms_acc_tangential", "psd_acc_tangential", "sampling_rate"):
            if var not in pre:
                raise InputDataError(f"{pre_cond_path}: missing variable {var!r} (calibrated stop)")
        fs = float(np.nanmedian(pre["sampling_rate"].values))
        sims = cal_mod.simulate_stops(
            model,
            friction,
            cal,
            v_start,
            s["end_speed"],
            s["max_duration"],
            num,
            cfg["constant"]["perturbation"],
            cfg["calibration"],
            campaign,
            temp,
            fs,
            (res["t"], pub_speed),
            workers,
        )
        settings = json.loads(attrs.get("preprocess_settings", "{}") or "{}")
        window = float(settings.get("rms", {}).get("window", cfg["calibration"]["rms_window"]))
        psd_cfg = settings.get("psd", {})
        seg = float(psd_cfg.get("segment", cfg["calibration"]["psd_segment"]))
        ovl = float(psd_cfg.get("overlap", 0.5))
        freq = np.asarray(pre["frequency"].values, dtype=float)
        sim_runs = np.array(
            [runs.window_rms_bins(r["t"], r["speed"], r["acc"], window, centres) for r in sims]
        )
        sim_psd = np.array([cal_mod.welch_psd(r["t"], r["acc"], seg, ovl, freq) for r in sims])
        meas_runs = np.asarray(pre["rms_acc_tangential"].transpose("run", "speed_bin").values, dtype=float)
        held = np.isin(np.asarray(pre["run"].values, dtype=int), cal["heldout_runs"])
        train = ~held
        sim_mean = cal_mod.nanmean(sim_runs)
        const = float(np.nanmean(cal_mod.run_mean(meas_runs, train)))  # finite: calibration has bins
        curves = {
            "calibrated": sim_mean,
            "published": pub_rms,
            "zero": np.zeros_like(exp_rms),
            "constant": np.full_like(exp_rms, const),
        }
        ref = {"all": exp_rms, "train": cal_mod.run_mean(meas_runs, train)}
        if held.any():
            ref["heldout"] = cal_mod.run_mean(meas_runs, held)
        for rname, rcurve in ref.items():
            for pname, sc in cal_mod.scores(curves, rcurve).items():
                extra_attrs[f"nrmse_range_percent_{pname}_{rname}"] = sc["nrmse_range"]
                extra_attrs[f"nrmse_mean_percent_{pname}_{rname}"] = sc["nrmse_mean"]
        psd_meas = np.asarray(pre["psd_acc_tangential"].transpose("run", "frequency").values, dtype=float)
        c = cfg["calibration"]
        for rname, rows in (("all", np.ones(held.size, bool)), ("train", train), ("heldout", held)):
            if rows.any():
                pm = cal_mod.nanmean(psd_meas[rows])
                extra_attrs[f"dominant_frequency_measured_{rname}"] = cal_mod.dominant(
                    freq, pm, c["min_frequency"], c["max_frequency"]
                )
                lv = cal_mod.level_difference_db(meas_runs[rows], sim_runs)
                extra_attrs[f"level_difference_db_{rname}"] = lv["mean_db"]
        extra_attrs["dominant_frequency_calibrated"] = cal_mod.dominant(
            freq, cal_mod.nanmean(sim_psd), c["min_frequency"], c["max_frequency"]
        )
        extra_attrs["constant_predictor"] = const
        extra_attrs["calibrated_stops"] = len(sims)
        extra_attrs["calibration"] = json.dumps(cal, sort_keys=True)
        extra_attrs["heldout_runs"] = json.dumps(cal["heldout_runs"])
        sim_std = cal_mod.nanstd(sim_runs) if len(sims) > 1 else np.full_like(sim_mean, np.nan)
        extra = {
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
                pub_rms,
                {
                    "units": "m s-2",
                    "long_name": "RMS pad tangential acceleration, model as published (no forcing)",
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
            "psd_acc_tangential_sim": (
                "frequency",
                cal_mod.nanmean(sim_psd),
                {
                    "units": "m2 s-4 Hz-1",
                    "long_name": "Welch PSD of the pad tangential acceleration, mean over calibrated stops",
                },
            ),
            "psd_acc_tangential_exp": (
                "frequency",
                cal_mod.nanmean(psd_meas),
                {"units": "m2 s-4 Hz-1", "long_name": "measured Welch PSD of acc_tangential, mean over runs"},
            ),
        }
        res = sims[0]
        sim_rms = sim_mean
    else:
        sim_rms = pub_rms
        for pname, sc in cal_mod.scores(
            {
                "published": pub_rms,
                "zero": np.zeros_like(exp_rms),
                "constant": np.full_like(exp_rms, float(np.nanmean(exp_rms))),
            },
            exp_rms,
        ).items():
            extra_attrs[f"nrmse_range_percent_{pname}_all"] = sc["nrmse_range"]
    t, y, f = res["t"], res["y"], res["f"]
    speed = speed_from_angular(y[:, 5], model.rolling_radius)
    err = cal_mod.rmse_percent(sim_rms, exp_rms)
    coords = {
        "time": ("time", t, {"units": "s", "long_name": "time"}),
        "speed_bin": ("speed_bin", centres, {"units": "km/h", "long_name": "speed bin centre"}),
    }
    if sims is not None:
        coords["frequency"] = (
            "frequency",
            pre["frequency"].values,
            {"units": "Hz", "long_name": "frequency"},
        )
        coords["sim_run"] = (
            "sim_run",
            np.arange(1, len(sims) + 1),
            {"units": "1", "long_name": "calibrated stop"},
        )
    which = "calibrated model, first stop" if sims is not None else "model as published"
    ds = xr.Dataset(
        {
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
                f[:, 1],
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
    ds.attrs.update(
        {
            "campaign": campaign,
            "ambient_temperature": float(temp),
            "model": model.name,
            "prediction": "calibrated" if sims is not None else "published",
            "start_speed": v_start,
            "end_speed": float(s["end_speed"]),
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
            **runs.friction_attrs(friction),
            **extra_attrs,
            **{k: float(v) for k, v in cfg.get("verdict", {}).items()},
        }
    )
    return ds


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
    """The calibrated-drags file of a temperature without calibrated drags (``reason``):
    zero drag speeds, so that every temperature's stop job has the same outputs."""
    ds = xr.Dataset(
        coords={"drag_speed": ("drag_speed", np.zeros(0), {"units": "km/h", "long_name": "drag speed"})}
    )
    ds.attrs.update(
        {"campaign": campaign, "ambient_temperature": float(temp), "prediction": "none", "reason": reason}
    )
    return ds


def simulate_drags(
    params_path: str,
    drag_paths: list[str],
    cfg: dict[str, Any],
    temp: float,
    campaign: str,
    calibration_path: str,
    workers: int = 1,
) -> xr.Dataset:
    """Calibrated drags of one temperature against the measured drag conditions.

    For every drag condition file (constant speed), ``cfg['calibration']['drags']`` drags
    of the calibrated model (:func:`brakefiv.simulate.calibrated.simulate_drags`) as long
    as the measured records' analysed part; compared as distributions over runs: per-run
    RMS (the preprocessing's windows), level difference [dB] and the mean PSD's dominant
    frequency. The calibration comes from the stop condition only, so every drag is a
    prediction at a speed the calibration did not see as a stationary record. ``workers``:
    processes for the drags of each condition (the result does not depend on it).
    """
    friction = load_friction(params_path)
    cal = read_calibration(calibration_path)
    c = cfg["calibration"]
    speeds, meas, sims, psd_m, psd_s, fdom_m, fdom_s, lev = [], [], [], [], [], [], [], []
    freq = None
    for path in drag_paths:
        with xr.open_dataset(path) as pre:
            pre.load()
        attrs = dict(pre.attrs)
        if "nominal_speed" not in attrs:
            raise InputDataError(f"{path}: missing global attribute 'nominal_speed' (drag speed)")
        v = float(attrs["nominal_speed"])
        settings = json.loads(attrs.get("preprocess_settings", "{}") or "{}")
        window = float(settings.get("rms", {}).get("window", c["rms_window"]))
        psd_cfg = settings.get("psd", {})
        seg = float(psd_cfg.get("segment", c["psd_segment"]))
        ovl = float(psd_cfg.get("overlap", 0.5))
        settle = float(settings.get("transient", 0.0))
        per_run, n_win = _drag_measured(pre, path)
        f = np.asarray(pre["frequency"].values, dtype=float)
        if freq is None:
            freq = f
        elif f.size != freq.size or not np.allclose(f, freq):
            raise InputDataError(f"{path}: frequency grid differs from the other drag conditions")
        model = rig_model(cfg["rig"], attrs, path, regularisation(cfg))
        fs = float(np.nanmedian(pre["sampling_rate"].values))
        num = runs.Numerics.from_config({**cfg["numerics"], "output_step": 1.0 / fs})
        res = cal_mod.simulate_drags(
            model,
            friction,
            cal,
            v,
            n_win * window,
            settle,
            num,
            cfg["constant"]["perturbation"],
            c,
            campaign,
            temp,
            fs,
            workers,
        )
        sim_rms = np.array([cal_mod.run_rms(r["t"], r["acc"], window) for r in res])
        sp = np.array([cal_mod.welch_psd(r["t"], r["acc"], seg, ovl, freq) for r in res])
        pm = cal_mod.nanmean(
            np.asarray(pre["psd_acc_tangential"].transpose("run", "frequency").values, dtype=float)
        )
        speeds.append(v)
        meas.append(per_run)
        sims.append(sim_rms)
        psd_m.append(pm)
        psd_s.append(cal_mod.nanmean(sp))
        fdom_m.append(cal_mod.dominant(freq, pm, c["min_frequency"], c["max_frequency"]))
        fdom_s.append(cal_mod.dominant(freq, psd_s[-1], c["min_frequency"], c["max_frequency"]))
        with np.errstate(divide="ignore", invalid="ignore"):
            lev.append(
                float(
                    np.nanmean(20 * np.log10(per_run[per_run > 0]))
                    - np.nanmean(20 * np.log10(sim_rms[sim_rms > 0]))
                )
            )
    order = np.argsort(speeds)
    n_meas = max(x.size for x in meas)
    m_arr = np.full((len(meas), n_meas), np.nan)
    for i, x in enumerate(meas):
        m_arr[i, : x.size] = x
    pick = lambda seq: [seq[i] for i in order]  # noqa: E731
    ds = xr.Dataset(
        {
            "rms_acc_tangential_exp_runs": (
                ("drag_speed", "run_index"),
                m_arr[order],
                {"units": "m s-2", "long_name": "measured RMS pad tangential acceleration of each drag run"},
            ),
            "rms_acc_tangential_sim_runs": (
                ("drag_speed", "sim_run"),
                np.array(pick(sims)),
                {"units": "m s-2", "long_name": "RMS pad tangential acceleration of each calibrated drag"},
            ),
            "psd_acc_tangential_exp": (
                ("drag_speed", "frequency"),
                np.array(pick(psd_m)),
                {"units": "m2 s-4 Hz-1", "long_name": "measured Welch PSD of acc_tangential, mean over runs"},
            ),
            "psd_acc_tangential_sim": (
                ("drag_speed", "frequency"),
                np.array(pick(psd_s)),
                {
                    "units": "m2 s-4 Hz-1",
                    "long_name": "Welch PSD of the calibrated drags' pad acceleration, mean",
                },
            ),
            "level_difference_db": (
                "drag_speed",
                np.array(pick(lev)),
                {"units": "dB", "long_name": "measured - calibrated mean level of 20 log10 RMS over runs"},
            ),
            "dominant_frequency_exp": (
                "drag_speed",
                np.array(pick(fdom_m)),
                {"units": "Hz", "long_name": "dominant frequency of the measured mean PSD"},
            ),
            "dominant_frequency_sim": (
                "drag_speed",
                np.array(pick(fdom_s)),
                {"units": "Hz", "long_name": "dominant frequency of the calibrated drags' mean PSD"},
            ),
        },
        coords={
            "drag_speed": (
                "drag_speed",
                np.array(pick(speeds)),
                {"units": "km/h", "long_name": "drag speed"},
            ),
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
            "calibration_source": "stop condition (identify/T<t>/vibration.json)",
            "calibrated_drags": int(c["drags"]),
        }
    )
    return ds


def calibrate_vibration(
    params_path: str,
    pre_cond_path: str,
    cfg: dict[str, Any],
    campaign: str,
    heldout_every: int,
    workers: int = 1,
) -> dict[str, Any]:
    """Vibration calibration of one stop condition (rule calibrate_vibration; ``workers``
    processes for the bootstrap, see :func:`calibrate_condition`)."""
    friction = load_friction(params_path)
    prm = friction.table()
    return calibrate_condition(pre_cond_path, prm, cfg, campaign, heldout_every, workers)


def temperature_sweep(params_paths: dict[float, str], cfg: dict[str, Any], campaign: str) -> xr.Dataset:
    """RMS measures over a temperature grid x {high, low} speed (Figs 13, 15 as curves).

    Parameters
    ----------
    params_paths
        Identified temperature [degC] -> ``params.json`` (one law at every temperature).
    cfg
        The ``simulate`` config section (``sweep``, ``constant``, ``train``, ``numerics``).
    campaign
        Campaign name (an attribute).

    Returns
    -------
    xarray.Dataset
        Measures and growth rate on temperature x speed; the flags ``extrapolated``, ``clipped``,
        ``identified``; the law's parameters against temperature (units of the law).

    Raises
    ------
    ConfigError
        From :func:`brakefiv.simulate.sweep.interpolate_friction` (e.g. different laws).
    """
    ident = load_identified(params_paths)
    sw = cfg["sweep"]
    temps = np.union1d(sweep.sweep_temperatures(sw), np.array(sorted(ident)))
    fr, extrap, clipped = sweep.interpolate_friction(ident, temps, sw["space"], sw["extrapolation"])
    speeds = np.array([cfg["constant"]["high_speed"], cfg["constant"]["low_speed"]], dtype=float)
    model = train_model(cfg["train"], regularisation(cfg))
    names = ["rms_pad", "rms_disc", "rms_wheel", "slide_amplitude", "stick_fraction", "p2p_pad_velocity"]
    out = {n: np.full((temps.size, speeds.size), np.nan) for n in names}
    growth = np.full((temps.size, speeds.size), np.nan)
    for i, f in enumerate(fr):
        for j, v in enumerate(speeds):
            _, meas = _constant_measures(cfg, model, f, float(v))
            for n in names:
                out[n][i, j] = meas[n]
            growth[i, j] = stability.growth_rate(model, f, float(v))
    units = {
        "rms_pad": "m s-2",
        "rms_disc": "rad s-2",
        "rms_wheel": "rad s-2",
        "slide_amplitude": "m s-1",
        "stick_fraction": "1",
        "p2p_pad_velocity": "m s-1",
    }
    ds = xr.Dataset(
        {
            n: (("temperature", "speed"), out[n], {"units": units[n], "long_name": n.replace("_", " ")})
            for n in names
        },
        coords={
            "temperature": ("temperature", temps, {"units": "degC", "long_name": "ambient temperature"}),
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
        },
    )
    ds["growth_rate"] = (
        ("temperature", "speed"),
        growth,
        {"units": "s-1", "long_name": "largest real part of the linear eigenvalues"},
    )
    ds["extrapolated"] = (
        "temperature",
        extrap.astype(np.int8),
        {"units": "1", "long_name": "1: friction parameters extrapolated beyond the identified temperatures"},
    )
    ds["clipped"] = (
        "temperature",
        clipped.astype(np.int8),
        {"units": "1", "long_name": "1: interpolated friction parameters clipped to physical bounds"},
    )
    ds["identified"] = (
        "temperature",
        np.isin(temps, list(ident)).astype(np.int8),
        {"units": "1", "long_name": "1: identified temperature"},
    )
    law = fr[0].law
    units = fr[0].units
    for k in law.table_names:
        ds[k] = (
            "temperature",
            np.array([f[k] for f in fr]),
            {"units": units[k], "long_name": f"{law.title} {k}"},
        )
    spaces = sweep.parameter_spaces(fr[0], sw["space"])
    ds.attrs.update(
        {
            "campaign": campaign,
            **({} if law.name == "stribeck" else {"friction_law": law.name}),
            "interpolation": str({k: spaces[k] for k in law.table_names}),
            "extrapolation": sw["extrapolation"],
        }
    )
    return ds


def stability_maps(params_paths: dict[float, str], cfg: dict[str, Any], campaign: str) -> xr.Dataset:
    """Eigenvalue maps: speed x temperature, and friction slope x pad damping (rule simulate_stability).

    Parameters
    ----------
    params_paths, cfg, campaign
        As :func:`temperature_sweep` (``cfg["stability"]`` gives the grids).

    Returns
    -------
    xarray.Dataset
        ``growth_rate`` and ``friction_slope`` (the law's slope d mu/d v_r at steady sliding) on
        speed x temperature, ``growth_rate_slope_damping`` on slope x damping, ``critical_slope``
        against damping.
    """
    ident = load_identified(params_paths)
    st = cfg["stability"]
    sw = cfg["sweep"]
    temps = np.union1d(sweep.sweep_temperatures(sw), np.array(sorted(ident)))
    fr, extrap, _ = sweep.interpolate_friction(ident, temps, sw["space"], sw["extrapolation"])
    speeds = np.linspace(st["speeds"]["start"], st["speeds"]["stop"], st["speeds"]["num"])
    model = train_model(cfg["train"], regularisation(cfg))
    grow = np.empty((speeds.size, temps.size))
    slope = np.empty_like(grow)
    for j, f in enumerate(fr):
        for i, v in enumerate(speeds):
            grow[i, j] = stability.growth_rate(model, f, float(v))
            slope[i, j] = stability.operating_point(model, f, float(v))["slope"]
    slopes = np.linspace(st["slopes"]["start"], st["slopes"]["stop"], st["slopes"]["num"])
    damps = np.linspace(st["dampings"]["start"], st["dampings"]["stop"], st["dampings"]["num"])
    # adhesion damping at the reference operating point (warmest identified temperature)
    tref = max(ident)
    gw = stability.operating_point(model, ident[tref], float(st["map_speed"]))["adhesion_damping"]
    sd = stability.slope_damping_map(model, slopes, damps, gw)
    crit = np.array([stability.critical_slope(model.replace(pad_damping=float(c)), gw) for c in damps])
    ds = xr.Dataset(
        {
            "growth_rate": (
                ("speed", "temperature"),
                grow,
                {"units": "s-1", "long_name": "largest real part of the eigenvalues"},
            ),
            "friction_slope": (
                ("speed", "temperature"),
                slope,
                {"units": "s m-1", "long_name": "d mu / d v_r at steady sliding"},
            ),
            "growth_rate_slope_damping": (
                ("slope", "damping"),
                sd,
                {"units": "s-1", "long_name": "largest real part of the eigenvalues"},
            ),
            "critical_slope": (
                "damping",
                crit,
                {"units": "s m-1", "long_name": "friction slope at the linear stability boundary"},
            ),
            "extrapolated": (
                "temperature",
                extrap.astype(np.int8),
                {"units": "1", "long_name": "1: extrapolated friction parameters"},
            ),
        },
        coords={
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
            "temperature": ("temperature", temps, {"units": "degC", "long_name": "ambient temperature"}),
            "slope": ("slope", slopes, {"units": "s m-1", "long_name": "friction slope d mu / d v_r"}),
            "damping": ("damping", damps, {"units": "N s m-1", "long_name": "pad damping c1"}),
        },
    )
    ds.attrs.update(
        {
            "campaign": campaign,
            "slope_damping_reference_temperature": float(tref),
            "slope_damping_speed": float(st["map_speed"]),
            "adhesion_damping": float(gw),
        }
    )
    return ds


def bifurcation(params_paths: dict[float, str], cfg: dict[str, Any], campaign: str) -> xr.Dataset:
    """Nonlinear runs against speed at each identified temperature, from two starts.

    ``small``: steady sliding with the pad velocity perturbed by ``constant.perturbation``
    (finds supercritical onset, agrees with the linear boundary); ``large``: pad velocity
    offset ``bifurcation.large_perturbation`` x v_r0 (a pad moving with the disc, i.e. a
    stuck start) which can find stick-slip cycles that coexist with a linearly stable
    steady sliding (subcritical range). Also the linear growth rate at each speed.
    """
    ident = load_identified(params_paths)
    b = cfg["bifurcation"]
    speeds = np.linspace(b["speeds"]["start"], b["speeds"]["stop"], b["speeds"]["num"])
    temps = np.array(sorted(ident))
    model = train_model(cfg["train"], regularisation(cfg))
    num = runs.Numerics.from_config(cfg["numerics"])
    starts = ("small", "large")
    shape = (temps.size, len(starts), speeds.size)
    p2p, vmin, vmax = np.empty(shape), np.empty(shape), np.empty(shape)
    grow = np.empty((temps.size, speeds.size))
    sustained = np.zeros(shape, dtype=np.int8)
    for i, t in enumerate(temps):
        for j, v in enumerate(speeds):
            op = stability.operating_point(model, ident[t], float(v))
            grow[i, j] = stability.growth_rate(model, ident[t], float(v))
            for k, pert in enumerate((cfg["constant"]["perturbation"], b["large_perturbation"] * op["vr0"])):
                res = runs.run_constant(model, ident[t], float(v), b["duration"], num, pert)
                sel = res["t"] >= b["discard"]
                zd = res["y"][sel, 1]
                p2p[i, k, j] = zd.max() - zd.min()
                vmin[i, k, j], vmax[i, k, j] = zd.min(), zd.max()
                half = zd.size // 2
                early, late = np.ptp(zd[:half]), np.ptp(zd[half:])
                sustained[i, k, j] = late > 2.0 * cfg["constant"]["perturbation"] and late >= 0.9 * early
    data = {"p2p": p2p, "vmin": vmin, "vmax": vmax, "growth": grow, "sustained": sustained}
    return _bifurcation_dataset(data, temps, starts, speeds, cfg, campaign)


def _bifurcation_dataset(
    data: dict[str, np.ndarray],
    temps: np.ndarray,
    starts: tuple[str, ...],
    speeds: np.ndarray,
    cfg: dict[str, Any],
    campaign: str,
) -> xr.Dataset:
    """The ``bifurcation.nc`` Dataset of :func:`bifurcation` from its arrays (``p2p``, ``vmin``,
    ``vmax``, ``sustained``: temperature x start x speed; ``growth``: temperature x speed)."""
    b = cfg["bifurcation"]
    p2p, vmin, vmax, grow, sustained = (data[k] for k in ("p2p", "vmin", "vmax", "growth", "sustained"))
    dims = ("temperature", "start", "speed")
    ds = xr.Dataset(
        {
            "p2p_pad_velocity": (
                dims,
                p2p,
                {"units": "m s-1", "long_name": "peak-to-peak pad velocity after discard"},
            ),
            "pad_velocity_min": (
                dims,
                vmin,
                {"units": "m s-1", "long_name": "minimum pad velocity after discard"},
            ),
            "pad_velocity_max": (
                dims,
                vmax,
                {"units": "m s-1", "long_name": "maximum pad velocity after discard"},
            ),
            "growth_rate": (
                ("temperature", "speed"),
                grow,
                {"units": "s-1", "long_name": "largest real part of the linear eigenvalues"},
            ),
            "self_excited": (
                dims,
                sustained,
                {
                    "units": "1",
                    "long_name": "1: oscillation after discard exceeds 2 x perturbation (peak-to-peak pad "
                    "velocity) and does not decay (second half >= 0.9 x first half)",
                },
            ),
        },
        coords={
            "temperature": (
                "temperature",
                temps,
                {"units": "degC", "long_name": "ambient temperature (identified)"},
            ),
            "start": ("start", list(starts), {"long_name": "initial condition: small or large perturbation"}),
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
        },
    )
    ds.attrs.update(
        {
            "campaign": campaign,
            "duration": float(b["duration"]),
            "discard": float(b["discard"]),
            "perturbation": float(cfg["constant"]["perturbation"]),
            "large_perturbation": float(b["large_perturbation"]),
        }
    )
    return ds


def onset_table(bif: xr.Dataset) -> list[dict[str, Any]]:
    """Where the linear stability boundary and the nonlinear onset agree, per temperature.

    Parameters
    ----------
    bif
        Output of :func:`bifurcation`.

    Returns
    -------
    list of dict
        Per temperature: ``agree_small`` (share of speeds where the small start's self-excitation
        matches the linear instability), the linearly unstable speeds, the disagreeing speeds, and the
        subcritical speeds (stable linearly, self-excited from the stuck start) [km/h].
    """
    out = []
    v = bif["speed"].values
    for t in bif["temperature"].values:
        b = bif.sel(temperature=t)
        lin = b["growth_rate"].values > 0
        small = b["self_excited"].sel(start="small").values.astype(bool)
        large = b["self_excited"].sel(start="large").values.astype(bool)
        out.append(
            {
                "temperature": float(t),
                "agree_small": float(np.mean(lin == small)),
                "linear_unstable_speeds": v[lin].tolist(),
                "disagree_small_speeds": v[lin != small].tolist(),
                "subcritical_speeds": v[~lin & large].tolist(),
            }
        )
    return out


def _open(path: str) -> xr.Dataset:
    with xr.open_dataset(path) as ds:
        ds.load()
    return ds


def claims_table(
    inputs: dict[str, Any], cfg: dict[str, Any], temps: list[float], stop_temps: list[float]
) -> tuple[Any, str]:
    """Claims table of paper A on this campaign (rule simulate_claims).

    Parameters
    ----------
    inputs
        The rule's named inputs: ``params`` / ``high`` / ``low`` (one per temperature in ``temps``),
        ``stops`` (one per temperature in ``stop_temps``), ``sweep`` and optionally ``bifurcation``.
    cfg
        The ``simulate`` config section.
    temps, stop_temps
        Identified temperatures and those with a stop simulation [degC].

    Returns
    -------
    (DataFrame, str)
        The claims table and its markdown.
    """
    from brakefiv.simulate.claims import build_claims, to_markdown

    def aslist(x: Any) -> list[str]:
        return [x] if isinstance(x, str) else list(x)

    ident = {t: load_friction(p) for t, p in zip(temps, aslist(inputs["params"]), strict=True)}
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    constant = {}
    for key, speed in (("high", hi), ("low", lo)):
        for t, p in zip(temps, aslist(inputs[key]), strict=True):
            constant[(t, speed)] = _open(p)
    stops = {t: _open(p) for t, p in zip(stop_temps, aslist(inputs.get("stops", [])), strict=True)}
    onset = onset_table(_open(inputs["bifurcation"])) if "bifurcation" in inputs else None
    df = build_claims(constant, stops, _open(inputs["sweep"]), ident, cfg, onset)
    return df, to_markdown(df)
