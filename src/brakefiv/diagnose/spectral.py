"""Spectral part of the diagnosis (vibration causes and measurement artefacts).

Features, all from preprocessed condition files (``psd_*`` Welch spectra, window means on
the grid ``t``):

* **fixed lines** (``sensor_hum``): narrow lines of the accelerometer PSDs, measured against
  the local spectral background (running median), at the same frequency in every condition
  (speed, temperature, mode) and absent from the microphone; harmonics at integer multiples.
  Extension = removing the lines (notch / line removal, :func:`remove_lines`); gain = the
  log-spectral distance (:func:`log_spectral_distance`) between held-out spectra and their
  line-free background, in bands around the lines, before and after removal.
* **order tracking** (``disc_runout``): the relative clamp-force ripple
  ``normal_force_t / mean - 1`` of each run regressed on cos(n theta), sin(n theta) with the
  disc angle theta(t) = integral of speed / wheel_radius (angle-domain order analysis; window
  averaging corrected by its sinc attenuation). A line at the same order n at every speed is a
  speed-proportional line. Extension = the clamp-force forcing F_b (1 + A cos(n theta + phi)),
  the travelling-wave disc excitation of Hassan et al. (2016, eqs 1-5) with n waves on the disc
  evaluated at the pad; gain = the error of the predicted order spectrum on held-out runs.
* **dominant frequency** (``pad_stiffness_temperature``): the peak of the tangential
  acceleration PSD per run (parabolic interpolation in log power). The baseline has one
  stiffness, so its mode frequency is the same at every temperature (one calibration constant);
  the extension gives each temperature its own stiffness, k_T / k_ref = (f_T / f_ref)^2.
  Gain = the error of the dominant frequency on held-out runs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from brakefiv.diagnose.heldout import paired_gain
from brakefiv.diagnose.series import Condition
from brakefiv.units import angular_speed

__all__ = [
    "detect_fixed_lines",
    "detect_runout",
    "dominant_frequencies",
    "hum_gain",
    "line_spectrum_db",
    "log_spectral_distance",
    "order_amplitudes",
    "peak_frequency",
    "reference_mode",
    "remove_lines",
    "runout_gain",
    "runout_model_gain",
    "stiffness_analysis",
]


def _paired(baseline, extended, metric: str, cfg: Mapping, key: str, **kw) -> dict:
    """:func:`paired_gain` with the bootstrap and significance settings of ``cfg``."""
    return paired_gain(
        baseline,
        extended,
        metric,
        n_boot=cfg["bootstrap"],
        seed=cfg["seed"],
        key=key,
        min_relative_reduction=cfg["min_relative_reduction"],
        confidence=cfg["confidence"],
        **kw,
    )


ACC = ("psd_acc_tangential", "psd_acc_normal")


def line_spectrum_db(psd: np.ndarray, width: int) -> np.ndarray:
    """10 log10(psd / running median over ``width`` bins) along the last axis [dB]."""
    from scipy.ndimage import median_filter

    p = np.maximum(np.asarray(psd, float), 1e-300)
    size = [1] * (p.ndim - 1) + [int(width) | 1]
    bg = median_filter(p, size=size, mode="nearest")
    return 10 * np.log10(p / np.maximum(bg, 1e-300))


def peak_frequency(f: np.ndarray, p: np.ndarray, i: int) -> float:
    """Frequency of the peak at bin ``i`` refined by a parabola through log power [Hz]."""
    if i <= 0 or i >= p.size - 1:
        return float(f[i])
    y0, y1, y2 = np.log(np.maximum(p[i - 1 : i + 2], 1e-300))
    den = y0 - 2 * y1 + y2
    d = 0.5 * (y0 - y2) / den if den != 0 else 0.0
    return float(f[i] + np.clip(d, -0.5, 0.5) * (f[1] - f[0]))


def log_spectral_distance(p: np.ndarray, q: np.ndarray, mask: np.ndarray) -> float:
    """RMS of 10 log10(p / q) over the bins in ``mask`` [dB]."""
    d = 10 * np.log10(np.maximum(p[mask], 1e-300) / np.maximum(q[mask], 1e-300))
    return float(np.sqrt(np.mean(d**2))) if d.size else float("nan")


def remove_lines(
    f: np.ndarray, psd: np.ndarray, lines: Sequence[float], half_width: float, width: int
) -> np.ndarray:
    """Line removal: PSD bins within ``half_width`` Hz of each line replaced by the background."""
    from scipy.ndimage import median_filter

    out = np.array(psd, float, copy=True)
    bg = median_filter(np.maximum(out, 1e-300), size=[1] * (out.ndim - 1) + [int(width) | 1], mode="nearest")
    for fl in lines:
        m = np.abs(f - fl) <= half_width
        out[..., m] = bg[..., m]
    return out


# ---------------------------------------------------------------- sensor hum
def detect_fixed_lines(conds: Sequence[Condition], cfg: Mapping) -> dict:
    """Fixed lines common to the accelerometer PSDs of every condition (fit runs only).

    A bin is a line in a condition when the across-fit-run median of its line spectrum exceeds
    ``line_db`` in both accelerometer channels; a fixed line is one found in every condition.
    Lines that also appear in the sound pressure, and lines at the same bin as the condition's
    structural peak, are not counted as artefacts.
    """
    f = np.asarray(conds[0].ds["frequency"].values, float)
    band = (f >= cfg["line_min_frequency"]) & (f <= cfg["line_max_frequency"])
    votes = np.zeros(f.size, int)
    sound_votes = np.zeros(f.size, int)
    per_cond_level = []
    for c in conds:
        fit = ~c.heldout
        ls = []
        for name in ACC:
            psd = c.ds[name].transpose("run", "frequency").values[fit]
            ls.append(np.median(line_spectrum_db(psd, cfg["background_bins"]), axis=0))
        is_line = (ls[0] > cfg["line_db"]) & (ls[1] > cfg["line_db"]) & band
        votes += is_line
        if "psd_sound_pressure" in c.ds:
            psd = c.ds["psd_sound_pressure"].transpose("run", "frequency").values[fit]
            sound_votes += np.median(line_spectrum_db(psd, cfg["background_bins"]), axis=0) > cfg["line_db"]
        per_cond_level.append(ls[0])
    n = len(conds)
    fixed = np.flatnonzero((votes == n) & (sound_votes < n))
    # group adjacent bins; keep the strongest bin of each group
    lines = []
    level = np.mean(per_cond_level, axis=0)
    for grp in np.split(fixed, np.flatnonzero(np.diff(fixed) > 1) + 1) if fixed.size else []:
        i = int(grp[np.argmax(level[grp])])
        mean_psd = np.mean(
            [c.ds[ACC[0]].transpose("run", "frequency").values[~c.heldout].mean(0) for c in conds], 0
        )
        lines.append({"frequency": peak_frequency(f, mean_psd, i), "bin": i, "line_db": float(level[i])})
    out = {"lines": lines, "conditions": n, "fundamental": None, "harmonics": 0}
    if lines:
        f_lines = np.array([x["frequency"] for x in lines])
        df = f[1] - f[0]
        best = None
        for f0 in f_lines:
            k = f_lines / f0
            harm = np.abs(k - np.round(k)) * f0 < cfg["harmonic_tolerance_bins"] * df
            harm &= np.round(k) >= 1
            score = int(harm.sum())
            if best is None or score > best[1] or (score == best[1] and f0 < best[0]):
                best = (float(f0), score, f_lines[harm])
        assert best is not None
        k = np.round(best[2] / best[0])
        # fundamental from all harmonics (least squares through the origin)
        out["fundamental"] = float(np.sum(k * best[2]) / np.sum(k * k))
        out["harmonics"] = int(best[1])
        out["harmonic_frequencies"] = [float(x) for x in best[2]]
    return out


def hum_gain(conds: Sequence[Condition], lines: Sequence[float], cfg: Mapping) -> dict:
    """Held-out gain of the hum model, measured on the spectra near the lines.

    Baseline: the accelerometer spectrum is its line-free background (running median). Extended:
    background plus the line power at the harmonics, estimated on the fit runs of the same
    condition and channel. The error of each held-out run is the log-spectral distance between
    its measured PSD and the prediction in the bands within ``line_half_width`` of the lines. The
    line removal applied in preprocessing is the same line model subtracted
    (:func:`remove_lines`).
    """
    from scipy.ndimage import median_filter

    base, ext, strata = [], [], []
    width = int(cfg["background_bins"]) | 1
    for c in conds:
        f = np.asarray(c.ds["frequency"].values, float)
        near = np.zeros(f.size, bool)
        for fl in lines:
            near |= np.abs(f - fl) <= cfg["line_half_width"]
        for name in ACC:
            psd = c.ds[name].transpose("run", "frequency").values
            bg = median_filter(np.maximum(psd, 1e-300), size=(1, width), mode="nearest")
            fit = ~c.heldout
            excess = np.where(near, np.mean(psd[fit] - bg[fit], axis=0), 0.0) if fit.any() else 0.0
            for i in np.flatnonzero(c.heldout):
                pred = np.maximum(bg[i] + excess, 1e-300)
                base.append(log_spectral_distance(psd[i], bg[i], near))
                ext.append(log_spectral_distance(psd[i], pred, near))
                strata.append(f"{c.ambient_temperature:g}/{c.name}/{name}")
    return _paired(
        base,
        ext,
        "log-spectral distance of held-out accelerometer PSDs to the model near the lines, dB",
        cfg=cfg,
        key="sensor_hum",
        strata=strata,
        squared=False,
    )


# ---------------------------------------------------------------- disc runout
def order_amplitudes(
    c: Condition, orders: np.ndarray, window: float, min_gain: float, signal: str = "normal_force"
) -> np.ndarray:
    """Relative ripple amplitude A_n of ``signal`` per run (run, order); NaN where unresolved.

    ``signal`` is ``normal_force`` (the clamp force, ``normal_force_t``) or ``power`` (the
    friction power ``friction_power_t``; at the held speed of a drag run, the torque ripple).

    theta(t) = cumulative integral of speed_t / 3.6 / wheel_radius over the window grid.
    A window mean over T_w attenuates a line of frequency n f_rot by sinc(n f_rot T_w); for each
    order only the windows with a gain of at least ``min_gain`` are used (the slow part of a
    stop, or a slow drag run), and at least two revolutions of such windows are required.
    """
    rw = float(c.ds.attrs["wheel_radius"])
    spd = c.ds["speed_t"].transpose("run", "t").values
    out = np.full((c.runs.size, orders.size), np.nan)
    sig = c.normal_force if signal == "normal_force" else c.power
    for i in range(c.runs.size):
        valid = np.isfinite(sig[i]) & np.isfinite(spd[i])
        m0 = valid & c.mask[i]
        if m0.sum() < 10:
            continue
        omega = angular_speed(np.where(valid, spd[i], 0.0), rw)
        theta = np.cumsum(omega) * c.dt
        for j, n in enumerate(orders):
            att = np.sinc(n * omega / (2 * np.pi) * window)
            m = m0 & (att >= min_gain)
            if m.sum() < 10:
                continue
            th = theta[m]
            if th.max() - th.min() < 4 * np.pi:
                continue
            fn = sig[i, m]
            y = fn / fn.mean() - 1.0
            X = np.column_stack([np.ones_like(th), att[m] * np.cos(n * th), att[m] * np.sin(n * th)])
            coef, *_ = np.linalg.lstsq(X, y, rcond=None)
            out[i, j] = float(np.hypot(coef[1], coef[2]))
    return out


def detect_runout(conds: Sequence[Condition], cfg: Mapping) -> dict:
    """Order-tracked clamp-force line: its order, amplitude and significance (fit runs)."""
    orders = np.arange(1, int(cfg["max_order"]) + 1)
    rows = []
    for c in conds:
        amp = order_amplitudes(c, orders, c.dt, cfg["min_window_gain"])
        rows.append((c, amp))
    fit_amp = np.concatenate([a[~c.heldout] for c, a in rows], axis=0) if rows else np.zeros((0, orders.size))
    speeds = {}
    for c, a in rows:
        for i in np.flatnonzero(~c.heldout):
            for j in range(orders.size):
                if np.isfinite(a[i, j]):
                    # a stop sweeps speed, so its order estimate tracks speed by construction
                    key = "stop" if c.mode == "stop" else round(float(c.nominal_speed), 6)
                    speeds.setdefault(j, set()).add(key)
    med = np.full(orders.size, np.nan)
    for j in range(orders.size):
        col = fit_amp[:, j][np.isfinite(fit_amp[:, j])] if fit_amp.size else np.zeros(0)
        if col.size:
            med[j] = float(np.median(col))
    ok = np.isfinite(med)
    if ok.sum() < 3:
        return {
            "testable": False,
            "z": float("nan"),
            "order": None,
            "amplitude": None,
            "rows": rows,
            "orders": orders,
        }
    j = int(np.nanargmax(np.where(ok, med, -np.inf)))
    others = med[ok & (np.arange(orders.size) != j)]
    floor = float(np.median(others))
    spread = float(np.median(np.abs(others - floor))) * 1.4826 + 1e-12
    z = (med[j] - floor) / spread
    return {
        "testable": True,
        "order": int(orders[j]),
        "amplitude": float(med[j]),
        "noise_floor": floor,
        "z": float(z),
        "drag_speeds_km_h": sorted(x for x in speeds.get(j, set()) if x != "stop"),
        "from_stops": "stop" in speeds.get(j, set()),
        "order_spectrum_median": [float(x) for x in med],
        "rows": rows,
        "orders": orders,
    }


def runout_gain(det: Mapping, cfg: Mapping) -> dict:
    """Held-out error of the predicted order spectrum: baseline (no ripple) vs extension."""
    orders = det["orders"]
    pred = np.zeros(orders.size)
    pred[det["order"] - 1] = det["amplitude"]
    base, ext, strata = [], [], []
    for c, a in det["rows"]:
        for i in np.flatnonzero(c.heldout):
            ok = np.isfinite(a[i])
            if ok.sum() == 0:
                continue
            base.append(float(np.mean(a[i, ok] ** 2)))
            ext.append(float(np.mean((a[i, ok] - pred[ok]) ** 2)))
            strata.append(f"{c.ambient_temperature:g}/{c.name}")
    return _paired(
        base,
        ext,
        "RMS error of the relative clamp-force order spectrum (held-out runs), 1",
        cfg=cfg,
        key="disc_runout",
        strata=strata,
    )


def _model_friction(friction: Any) -> Any:
    """The baseline law as the brake model takes it: the eq. (1) mapping, or the law object."""
    if getattr(friction, "name", None) == "stribeck":
        return friction.as_dict()
    return friction


def _runout_row(
    c: Condition,
    temp: float,
    n: int,
    amp: float,
    friction: Any,
    model_cfg: Mapping,
    numerics: Any,
    cfg: Mapping,
    calibration: Mapping[str, Any] | None,
) -> dict | None:
    """Paper A's pad model at the speed of drag condition ``c`` with the runout forcing of order
    ``n`` and amplitude ``amp``: its predicted ripples (None when the model cannot take the law)."""
    from brakefiv.simulate.calibrated import calibrated_model
    from brakefiv.simulate.forcing import ForcingError, runout_response
    from brakefiv.simulate.model import rig_model

    model = rig_model(dict(model_cfg["rig"]), dict(c.ds.attrs), c.name)
    pad_model = "published"
    if calibration is not None:
        model = calibrated_model(model, calibration)
        pad_model = "calibrated"
    f_rot = angular_speed(c.nominal_speed, float(c.ds.attrs["wheel_radius"])) / (2 * np.pi)
    sim = cfg["runout_simulation"]
    duration = sim["discard"] + max(sim["min_duration"], sim["periods"] / (n * f_rot))
    try:
        r = runout_response(
            model, _model_friction(friction), c.nominal_speed, n, amp, numerics, duration, sim["discard"]
        )
    except ForcingError:
        return None
    return {
        "ambient_temperature": temp,
        "condition": c.name,
        "pad_model": pad_model,
        "frequency_hz": float(r["frequency"]),
        "predicted_power_ripple": float(r["power_ripple"]),
        "quasi_static_ripple": float(r["quasi_static_ripple"]),
        "predicted_shaft_torque_ripple": float(r["shaft_torque_ripple"]),
        "predicted_pad_acceleration_m_s2": float(r["pad_acceleration_amplitude"]),
    }


def runout_model_gain(
    det: Mapping,
    by_t: Mapping[float, Sequence[Condition]],
    friction: Mapping[float, Any],
    model_cfg: Mapping,
    cfg: Mapping,
    calibration: Mapping[float, Mapping[str, Any]] | None = None,
) -> dict | None:
    """Held-out torque ripple of paper A's pad model driven by the estimated runout.

    The extension joins the two papers' models: the disc's runout wave of ``det["order"]``
    nodal diameters, passing the pad as Hassan et al. (2016)'s travelling wave, modulates the
    clamp force of Wang et al. (2026)'s pad model (rig configuration,
    :func:`brakefiv.simulate.forcing.runout_response`), with the estimated relative amplitude.
    The model is simulated at the speed of every drag condition with that temperature's
    baseline friction law; its predicted friction-power (torque) ripple at the order is
    compared with the ripple measured on the held-out drag runs (``friction_power_t``). The
    baseline model (constant clamp force) predicts no line. ``model_cfg`` holds the
    ``simulate`` config section (``rig`` and ``numerics``). None when no drag run resolves
    the order. Each run lasts ``runout_simulation.discard`` plus the longer of ``min_duration``
    and ``periods`` forcing periods, of which the first ``discard`` seconds are dropped.
    With ``calibration`` (temperature -> ``vibration.json`` document) the pad model is the
    calibrated baseline of that temperature (identified pad stiffness and structural
    damping, :func:`brakefiv.simulate.calibrated.calibrated_model`), so the extension is
    judged against the calibrated baseline; each row names the pad model it used.
    """
    from brakefiv.simulate.runs import Numerics

    n, amp = int(det["order"]), float(det["amplitude"])
    numerics = Numerics.from_config(model_cfg["numerics"])
    base, ext, strata, rows = [], [], [], []
    for temp, cs in by_t.items():
        for c in cs:
            if c.mode != "drag":
                continue
            a = order_amplitudes(c, np.array([n]), c.dt, cfg["min_window_gain"], signal="power")[:, 0]
            held = c.heldout & np.isfinite(a)
            if not held.any():
                continue
            cal = calibration.get(temp) if calibration else None
            row = _runout_row(c, temp, n, amp, friction[temp], model_cfg, numerics, cfg, cal)
            if row is None:
                # the brake model takes this baseline law only once the simulate stage takes any law
                return None
            row["measured_power_ripple_heldout"] = [float(x) for x in a[held]]
            rows.append(row)
            for x in a[held]:
                base.append(float(x**2))
                ext.append(float((x - row["predicted_power_ripple"]) ** 2))
                strata.append(f"{temp:g}/{c.name}")
    if not base:
        return None
    g = _paired(
        base,
        ext,
        f"RMS error of the friction-power (torque) ripple at order {n} (held-out drag runs), "
        "pad model with the runout forcing vs constant clamp force, 1",
        cfg=cfg,
        key="disc_runout-pad-model",
        strata=strata,
    )
    g["pad_model"] = rows
    return g


# ---------------------------------------------------------------- dominant frequency
def _peaks(p: np.ndarray, k: int) -> np.ndarray:
    """Indices of the ``k`` highest local maxima of ``p``."""
    i = np.flatnonzero((p[1:-1] > p[:-2]) & (p[1:-1] >= p[2:])) + 1
    return i[np.argsort(p[i])[::-1][:k]]


def reference_mode(conds: Sequence[Condition], cfg: Mapping, lines: Sequence[float]) -> float:
    """Frequency of the friction-excited tangential pad mode [Hz] in ``conds`` (fit runs).

    Among the highest peaks of the across-run mean PSD of ``acc_tangential`` (band
    ``dominant_min/max_frequency``), the mode is the one with the largest ratio of tangential
    to normal acceleration PSD, i.e. the most tangential of the strong modes.
    """
    f = np.asarray(conds[0].ds["frequency"].values, float)
    band = (f >= cfg["dominant_min_frequency"]) & (f <= cfg["dominant_max_frequency"])
    pt = np.mean(
        [c.ds["psd_acc_tangential"].transpose("run", "frequency").values[~c.heldout].mean(0) for c in conds],
        0,
    )
    pn = np.mean(
        [c.ds["psd_acc_normal"].transpose("run", "frequency").values[~c.heldout].mean(0) for c in conds], 0
    )
    if lines:
        pt = remove_lines(f, pt, lines, cfg["line_half_width"], cfg["background_bins"])
        pn = remove_lines(f, pn, lines, cfg["line_half_width"], cfg["background_bins"])
    pt_b = np.where(band, pt, 0.0)
    cand = _peaks(pt_b, int(cfg.get("mode_candidates", 3)))
    ratio = pt[cand] / np.maximum(pn[cand], 1e-300)
    return peak_frequency(f, pt, int(cand[int(np.argmax(ratio))]))


def dominant_frequencies(c: Condition, cfg: Mapping, lines: Sequence[float], f_ref: float) -> np.ndarray:
    """Frequency of the tracked pad mode in every run [Hz]: the PSD peak of acc_tangential
    within a factor ``mode_search_factor`` of the reference mode ``f_ref`` (lines removed)."""
    f = np.asarray(c.ds["frequency"].values, float)
    psd = c.ds["psd_acc_tangential"].transpose("run", "frequency").values
    if lines:
        psd = remove_lines(f, psd, lines, cfg["line_half_width"], cfg["background_bins"])
    k = float(cfg.get("mode_search_factor", 1.35))
    band = (f >= f_ref / k) & (f <= f_ref * k)
    idx = np.flatnonzero(band)
    out = np.full(psd.shape[0], np.nan)
    for i in range(psd.shape[0]):
        j = idx[int(np.argmax(psd[i, idx]))]
        out[i] = peak_frequency(f, psd[i], j)
    return out


def stiffness_analysis(
    by_t: Mapping[float, Sequence[Condition]], cfg: Mapping, lines: Sequence[float]
) -> dict:
    """Dominant frequency per temperature; single-stiffness baseline vs per-temperature stiffness."""
    temps = list(by_t)
    fit_f: dict[float, list[float]] = {}
    held: list[tuple[float, float]] = []
    if len(temps) < 2:
        return {"testable": False, "z": float("nan")}
    f_ref = reference_mode(by_t[max(temps)], cfg, lines)
    by_condition: dict[str, float] = {}
    for t, cs in by_t.items():
        for c in cs:
            fd = dominant_frequencies(c, cfg, lines, f_ref)
            by_condition[f"{t:g}/{c.name}"] = float(np.median(fd))
            fit_f.setdefault(t, []).extend(fd[~c.heldout].tolist())
            held.extend((t, x) for x in fd[c.heldout])
    if len(temps) < 2 or not held:
        return {"testable": False, "z": float("nan")}
    mean = {t: float(np.median(v)) for t, v in fit_f.items()}
    common = float(np.median(np.concatenate([np.asarray(v) for v in fit_f.values()])))
    warm, cold = max(temps), min(temps)
    a, b = np.asarray(fit_f[cold]), np.asarray(fit_f[warm])
    se = np.sqrt(a.var(ddof=1) / a.size + b.var(ddof=1) / b.size) if a.size > 1 and b.size > 1 else np.nan
    df = float(np.mean(a) - np.mean(b))
    z = abs(df) / max(se, 1e-9 * abs(np.mean(b))) if np.isfinite(se) else float("nan")
    base = [abs(x - common) for _, x in held]
    ext = [abs(x - mean[t]) for t, x in held]
    gain = _paired(
        base,
        ext,
        "mean absolute error of the dominant frequency of acc_tangential (held-out runs), Hz",
        cfg=cfg,
        key="pad_stiffness_temperature",
        strata=[f"{t:g}" for t, _ in held],
        squared=False,
    )
    return {
        "testable": True,
        "z": float(z),
        "reference_mode_hz": f_ref,
        "mode_frequency_by_condition_hz": by_condition,
        "dominant_frequency_hz": {f"{t:g}": mean[t] for t in temps},
        "frequency_shift_hz": df,
        "stiffness_ratio": float((mean[cold] / mean[warm]) ** 2),
        "cold_temperature": cold,
        "warm_temperature": warm,
        "gain": gain,
    }
