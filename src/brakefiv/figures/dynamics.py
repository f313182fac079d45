"""Figures of paper A sec. 4 (Figs 10-15), the stability map and the bifurcation diagram.

Each function takes already-computed datasets and returns a matplotlib Figure; the
rule scripts save it with :func:`brakefiv.figures.style.save_figure`.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.figures.style import plt, temperature_colour
from brakefiv.simulate import adhesion as adh

__all__ = [
    "fig10_adhesion",
    "fig11_stop",
    "NO_VIBRATION",
    "FIGURE_CLAIMS",
    "rank_line",
    "segment_rms",
    "fig_time_signals",
    "fig14_stick_slip",
    "fig_rms_vs_temperature",
    "fig_stability_map",
    "fig_bifurcation",
    "draw",
]


def fig10_adhesion(mu_m: float, s_m: float, k_mu: float) -> Any:
    """Wheel-rail adhesion characteristic mu_a(s) (paper A Fig. 10, eq. 13): full range and zoom."""
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.4))
    for ax, smax in zip(axes, (1.0, 5.0 * s_m), strict=True):
        s = np.union1d(np.linspace(0.0, smax, 1001), [s_m])
        ax.plot(s, adh.adhesion_coefficient(s, mu_m, s_m, k_mu), "k-")
        ax.plot([s_m], [mu_m], "ro")
        ax.set_xlabel("slip ratio s [1]")
        ax.set_ylabel("adhesion coefficient mu_a [1]")
        ax.set_ylim(0, 1.15 * mu_m)
    axes[0].set_title("O-A adhesion regime, A-B sliding regime", fontsize=8)
    axes[1].set_title(f"zoom: A at s_m = {s_m:g}, mu_m = {mu_m:g}; k_mu = {k_mu:g}", fontsize=8)
    fig.tight_layout()
    return fig


def _fig11_published(ax: Any, ax2: Any, ds: xr.Dataset, t: float, col: Any) -> None:
    """Fig. 11 row of a stop simulated as published: the measured curve, the silent model in
    the title, the simulated pad acceleration against speed."""
    a = ds.attrs
    vb = ds["speed_bin"].values
    ax.plot(vb, ds["rms_acc_tangential_exp"].values, "k.", ms=4, label="rig, mean over runs")
    ax.set_title(
        f"{t:g} degC, model as published: no sustained vibration (max bin RMS "
        f"{np.nanmax(ds['rms_acc_tangential_sim'].values):.2g} m s-2); RMSE "
        f"{a['nrmse_range_percent']:.3g} %, zero predictor {a['nrmse_range_percent_zero_all']:.3g} %",
        fontsize=9,
    )
    ax2.plot(ds["speed"].values, ds["pad_acceleration"].values, color=col, lw=0.4)
    ax2.set_xlim(vb.max() + 1, 0)
    ax2.set_xlabel("speed [km/h]")
    ax2.set_ylabel("simulated pad tangential acc. [m s-2]")


def _fig11_rms(ax: Any, ds: xr.Dataset, t: float, col: Any) -> None:
    """Fig. 11 left panel of a calibrated stop: held-out mean RMS, training mean (null), the
    calibrated model with its predictive band, the bins that may self-excite; the held-out
    RMSE / range of the model and every null in the title."""
    from brakefiv.calibrate.scores import null_curves, rmse_percent

    a = ds.attrs
    vb = ds["speed_bin"].values
    held = ds["rms_acc_tangential_exp_heldout"].values
    train = ds["rms_acc_tangential_exp_train"].values if "rms_acc_tangential_exp_train" in ds else None
    sm = ds["rms_acc_tangential_sim"].values
    lvl = 100 * float(a.get("predictive_level", 0.9))
    if "rms_acc_tangential_pred_lower" in ds:
        ax.fill_between(
            vb,
            ds["rms_acc_tangential_pred_lower"].values,
            ds["rms_acc_tangential_pred_upper"].values,
            color=col,
            alpha=0.22,
            lw=0,
            label=f"{lvl:g} % predictive interval (held-out mean)",
        )
    ax.plot(vb, sm, "-", color=col, lw=1.6, label="calibrated model (mean of its stops)")
    if train is not None:
        ax.plot(vb, train, "-", color="0.55", lw=1.0, label="training runs' mean (null)")
    ax.plot(vb, held, "ko", ms=3.5, label="rig, held-out runs' mean")
    if "p_self_excited" in ds:
        pse = ds["p_self_excited"].values
        p_min = float(a.get("predictive_branch_min_probability", 0.05))
        hot = np.isfinite(pse) & (pse >= p_min)
        if hot.any():
            ax.plot(
                vb[hot],
                np.zeros(hot.sum()),
                "^",
                color="k",
                ms=6,
                clip_on=False,
                label="P(self-excited) >= p_min",
            )
    parts = [f"model {rmse_percent(sm, held)['nrmse_range']:.3g} %"]
    if train is not None:
        for name, curve in null_curves(vb, train).items():
            parts.append(f"{name.replace('_', ' ')} {rmse_percent(curve, held)['nrmse_range']:.3g} %")
    status = a.get("calibration_status", "ok")
    ax.set_title(
        f"{t:g} degC, held-out RMSE / range: "
        + ", ".join(parts[:3])
        + ("\n" + ", ".join(parts[3:]) if len(parts) > 3 else "")
        + f"\nas published (config mode, no forcing): no sustained vibration, max bin RMS "
        f"{np.nanmax(ds['rms_acc_tangential_published'].values):.2g} m s-2"
        + ("" if status == "ok" else f"; CALIBRATION FAILED ({status})"),
        fontsize=8.5,
    )


def _fig11_psd(ax2: Any, ds: xr.Dataset, col: Any) -> None:
    """Fig. 11 right panel of a calibrated stop: held-out mean PSD against the calibrated mean
    PSD and its predictive band, the published pad mode and the calibrated band's top."""
    a = ds.attrs
    lvl = 100 * float(a.get("predictive_level", 0.9))
    f = ds["frequency"].values
    ph = (
        ds["psd_acc_tangential_exp_heldout"].values
        if "psd_acc_tangential_exp_heldout" in ds
        else ds["psd_acc_tangential_exp"].values
    )
    if "psd_acc_tangential_pred_lower" in ds:
        ax2.fill_between(
            f,
            ds["psd_acc_tangential_pred_lower"].values,
            ds["psd_acc_tangential_pred_upper"].values,
            color=col,
            alpha=0.22,
            lw=0,
            label=f"{lvl:g} % predictive interval",
        )
    ax2.semilogy(f, ds["psd_acc_tangential_sim"].values, color=col, lw=1.0, label="calibrated model")
    ax2.semilogy(f, ph, color="k", lw=0.7, label="rig, held-out runs' mean")
    ax2.axvline(a["published_pad_frequency"], color="k", ls=":", lw=0.9, label="pad mode as published")
    if "calibration" in a:
        band_hi = json.loads(a["calibration"])["tangential"]["band_high"]
        ax2.axvline(band_hi, color="0.4", ls="--", lw=0.9, label="top of the calibrated band")
    ax2.set_xlabel("frequency [Hz]")
    ax2.set_ylabel("PSD pad tangential acc. [m2 s-4 Hz-1]")
    ax2.set_title(
        f"dominant frequency: measured {a['dominant_frequency_measured_heldout']:.4g} Hz "
        f"(held-out), calibrated {a['dominant_frequency_calibrated']:.4g} Hz, "
        f"as published {a['published_pad_frequency']:.4g} Hz",
        fontsize=8.5,
    )
    ax2.legend(fontsize=8, loc="lower left", framealpha=0.85)


def fig11_stop(stops: dict[float, xr.Dataset]) -> Any:
    """Fig. 11 out of sample: the calibrated model against the held-out stops (left), and the
    held-out runs' mean PSD against the predicted one (right), one row per temperature.

    Left: the held-out runs' mean RMS per speed bin (dots), the training runs' mean (grey, the
    strongest null: copied, it predicts the exchangeable held-out runs), the calibrated model's
    mean over its simulated stops (line) with the predictive interval of the held-out mean
    (band), and the bins where the mode may self-excite (``P(self-excited) >= p_min``, ticks).
    The title gives the held-out RMSE / range next to every null. The model as published
    (config modes, no forcing) is silent: reported in the title, not drawn as a trend. Right:
    held-out mean PSD against the calibrated mean PSD and its predictive band, the published
    pad mode marked.
    """
    temps = sorted(stops)
    fig, axes = plt.subplots(len(temps), 2, figsize=(12, 4.6 * len(temps)), squeeze=False)
    for (ax, ax2), t in zip(axes, temps, strict=True):
        ds = stops[t]
        a = ds.attrs
        col = temperature_colour(t)
        vb = ds["speed_bin"].values
        if a.get("prediction") != "calibrated":
            _fig11_published(ax, ax2, ds, t, col)
        else:
            _fig11_rms(ax, ds, t, col)
            _fig11_psd(ax2, ds, col)
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel("RMS pad tangential acc. [m s-2]")
        ax.set_xlim(vb.max() + 1, 0)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8, loc="upper right", framealpha=0.85)
    fig.tight_layout()
    return fig


NO_VIBRATION = "no sustained vibration"

#: the claims each of Figs 12-15 draws (ids of ``simulate.plausible.claim_holds``; ``id@T``: per temperature)
FIGURE_CLAIMS = {
    "fig12": ("A4.2-4",),
    "fig13": ("A4.2-4", "A4.2-5", "A4.2-6"),
    "fig14": ("A4.2-7", "A4.2-8"),
    "fig15": ("A4.2-9", "A4.2-10", "A4.2-11"),
}


def _set_label(best: xr.Dataset) -> str:
    return f"plausible set {best.attrs['reading']} #{best.attrs['sample']}"


def _claims(best: xr.Dataset) -> dict[str, dict[str, Any]]:
    return json.loads(best.attrs.get("claims_json", "{}"))


def rank_line(best: xr.Dataset, claim_ids: tuple[str, ...]) -> str:
    """The chosen set's rank and the claims' standing, for a figure's title.

    "rank 1 of N sets sustained at all 4 conditions (V valid sets of reading R); k of 9 Figs
    12-15 claims hold in it; over the plausible space A4.2-4 holds in X %" (ids starting with
    each of ``claim_ids``; the per-temperature rows ``id@T`` are listed one by one).
    """
    a = best.attrs
    cl = _claims(best)
    cond = (
        f"all {a['conditions']} conditions"
        if a.get("conditions_sustained") == a.get("conditions")
        else f"{a.get('conditions_sustained')} of {a.get('conditions')} conditions"
    )
    parts = []
    for cid in claim_ids:
        for k, v in cl.items():
            if k == cid or k.startswith(cid + "@"):
                parts.append(f"{k} {100 * v['fraction']:.1f} %{' (holds here)' if v['holds'] else ''}")
    return (
        f"rank {a.get('rank', 1)} of {a.get('candidates', '?')} sets sustained at {cond} "
        f"({a.get('valid_sets', '?')} valid sets of the reading); {a['fig_claims_holding']} of "
        f"{a.get('fig_claims_total', 9)} Figs 12-15 claims hold in it\n"
        f"over the plausible space the claim holds in: " + "; ".join(parts)
    )


def _sustained_sets(best: xr.Dataset, t: float, speed: float) -> int | None:
    n = json.loads(best.attrs.get("sustained_sets_json", "{}")).get(f"{t:g}@{speed:g}")
    return None if n is None else int(n)


def _quiet(ax: Any, best: xr.Dataset, t: float, speed: float) -> None:
    """Say "no sustained vibration" in a panel instead of plotting the decayed residue."""
    b = best.sel(temperature=t, speed=speed)
    g = float(b["growth_rate"])
    if not int(b["valid"]):
        why = "no steady braking (wheel slide, skid or spin)"
    elif int(b["wheel_lock_start"].sel(start="stuck")):
        why = "the stuck start leaves steady braking (skid or spin), the perturbed start decays"
    elif g <= 0:
        why = f"steady sliding stable (max Re lambda {g:.3g} 1/s): both starts decay"
    else:
        why = "both starts decay below the floor"
    n = _sustained_sets(best, t, speed)
    if n is not None:
        why += f"\n{n} of {best.attrs.get('valid_sets', '?')} valid sets of the reading vibrate here"
    ax.text(
        0.5,
        0.5,
        f"{NO_VIBRATION}\n({why})",
        ha="center",
        va="center",
        transform=ax.transAxes,
        fontsize=8,
    )
    ax.set_yticks([])


def _drawn(best: xr.Dataset, t: float, speed: float) -> tuple[xr.Dataset, str, str]:
    """The record a panel draws (the start whose vibration the set's measures are) and a note."""
    b = best.sel(temperature=t, speed=speed)
    start = str(best["start"].values[int(b["drawn"])])
    other = [s for s in best["start"].values if s != start][0]
    note = f"{start} start"
    if int(b["bistable"]):
        note += f"; bistable: the {other} start decays"
    return b.sel(start=start), start, note


def segment_rms(y: np.ndarray) -> float:
    """RMS of a plotted segment about zero (the measure of a title)."""
    return float(np.sqrt(np.mean(np.asarray(y, dtype=float) ** 2)))


def fig_time_signals(
    best: xr.Dataset, speed: float, variable: str, ylabel: str, title: str, window: float = 0.2
) -> Any:
    """Time signals of one variable at each Table 1 temperature (Fig. 12), linear axis.

    ``best`` is the set chosen among the sustained sets of the adopted reading
    (``plausible.best_runs``); each panel draws the last ``window`` seconds of the start whose
    vibration is sustained, titled with the RMS of exactly that segment; a condition without
    sustained vibration gets the statement, not its residue.
    """
    temps = sorted(float(t) for t in best["temperature"].values)
    fig, axes = plt.subplots(len(temps), 1, figsize=(7.5, 2.5 * len(temps) + 0.6), squeeze=False, sharex=True)
    tt = best["time"].values
    sel = tt >= tt[-1] - window
    for ax, t in zip(axes[:, 0], temps, strict=True):
        if int(best["sustained"].sel(temperature=t, speed=speed)):
            b, _, note = _drawn(best, t, speed)
            y = b[variable].values[sel]
            ax.plot(tt[sel], y, color=temperature_colour(t), lw=0.8)
            ax.set_title(
                f"{t:g} degC: RMS {segment_rms(y):.3g} {b[variable].attrs.get('units', '')} over the plotted "
                f"{window:g} s ({note})",
                fontsize=8,
            )
        else:
            _quiet(ax, best, t, speed)
            ax.set_title(f"{t:g} degC", fontsize=8)
        ax.set_ylabel(ylabel)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{title} ({_set_label(best)})\n{rank_line(best, FIGURE_CLAIMS['fig12'])}", fontsize=8)
    fig.tight_layout()
    return fig


def fig14_stick_slip(best: xr.Dataset, speed: float, window: float = 0.2) -> Any:
    """Pad velocity and disc surface speed at low speed: stick-slip (Fig. 14), linear axes."""
    temps = sorted(float(t) for t in best["temperature"].values)
    fig, axes = plt.subplots(len(temps), 1, figsize=(7.5, 2.5 * len(temps) + 0.6), squeeze=False, sharex=True)
    tt = best["time"].values
    sel = tt >= tt[-1] - window
    for ax, t in zip(axes[:, 0], temps, strict=True):
        if not int(best["sustained"].sel(temperature=t, speed=speed)):
            _quiet(ax, best, t, speed)
            ax.set_title(f"{t:g} degC", fontsize=8)
            continue
        b, _, note = _drawn(best, t, speed)
        zd = b["pad_velocity"].values[sel]
        vdisc = zd + b["sliding_speed"].values[sel]
        ax.plot(tt[sel], zd, color=temperature_colour(t), lw=0.8, label="pad velocity dz/dt")
        ax.plot(tt[sel], vdisc, "k--", lw=0.6, label="disc surface speed (omega0 + dtheta1/dt) r")
        ax.set_ylabel("velocity [m s-1]")
        bb = best.sel(temperature=t, speed=speed)
        ax.set_title(
            f"{t:g} degC: sliding-velocity amplitude {float(bb['slide_amplitude']):.3g} m/s, "
            f"stick fraction {float(bb['stick_fraction']):.2f} ({note})",
            fontsize=8,
        )
        ax.legend(fontsize=6, loc="lower right")
    axes[-1, 0].set_xlabel("time [s]")
    head = f"Pad tangential velocity at {speed:g} km/h ({_set_label(best)})"
    fig.suptitle(f"{head}\n{rank_line(best, FIGURE_CLAIMS['fig14'])}", fontsize=8)
    fig.tight_layout()
    return fig


def fig_rms_vs_temperature(best: xr.Dataset, speed: float, claim_ids: tuple[str, ...] = ()) -> Any:
    """RMS of pad, disc and wheelset accelerations at the Table 1 temperatures (Figs 13, 15).

    Linear axes; the bars are the set's measures of its sustained vibration (the late half of the
    batched run's judged span: the limit cycle, not the start transient); a temperature without
    sustained vibration (or with an RMS below the floor) gets no bar, only the statement.
    """
    temps = sorted(float(t) for t in best["temperature"].values)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    floors = {"rms_pad": best.attrs["rms_floor_pad"]}
    for ax, (name, label) in zip(
        axes,
        [
            ("rms_pad", "pad tangential [m s-2]"),
            ("rms_disc", "disc torsional [rad s-2]"),
            ("rms_wheel", "wheelset torsional [rad s-2]"),
        ],
        strict=True,
    ):
        floor = floors.get(name, best.attrs["rms_floor_angular"])
        top = 0.0
        for i, t in enumerate(temps):
            b = best.sel(temperature=t, speed=speed)
            y = float(b[name])
            if int(b["sustained"]) and y >= floor:
                ax.bar([i], [y], color=temperature_colour(t), width=0.6)
                start = str(best["start"].values[int(b["drawn"])])
                ax.text(i, y, f"{y:.3g}\n({start})", ha="center", va="bottom", fontsize=6)
                top = max(top, y)
            else:
                ax.text(
                    i,
                    0.5,
                    NO_VIBRATION.replace(" vib", "\nvib"),
                    ha="center",
                    va="center",
                    fontsize=7,
                    transform=ax.get_xaxis_transform(),
                )
        ax.set_ylim(0, 1.3 * top if top > 0 else 1.0)
        if top == 0:
            ax.set_yticks([])
        ax.set_xlim(-0.6, len(temps) - 0.4)
        ax.set_xticks(range(len(temps)))
        ax.set_xticklabels([f"{t:g} degC" for t in temps])
        ax.set_ylabel(f"RMS {label}")
    head = f"RMS vibration of brake components at {speed:g} km/h ({_set_label(best)})"
    fig.suptitle(f"{head}\n{rank_line(best, claim_ids)}", fontsize=8)
    fig.tight_layout()
    return fig


def _growth_map(ax: Any, x: np.ndarray, y: np.ndarray, growth: np.ndarray) -> Any:
    """Growth-rate map on a symmetric diverging scale, with the stability boundary (growth 0) in black."""
    lim = float(np.nanmax(np.abs(growth))) or 1.0
    im = ax.pcolormesh(x, y, growth, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="nearest")
    ax.contour(x, y, growth, levels=[0.0], colors="k")
    return im


def fig_stability_map(st: xr.Dataset) -> Any:
    """Largest real eigenvalue part: speed x temperature, and friction slope x damping."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    im = _growth_map(axes[0], st["temperature"].values, st["speed"].values, st["growth_rate"].values)
    ext = st["extrapolated"].values.astype(bool)
    tt = st["temperature"].values
    if ext.any():
        for x in tt[ext]:
            axes[0].axvline(x, color="0.3", lw=0.3, ls=":")
    axes[0].set_xlabel("ambient temperature [degC] (dotted: extrapolated friction)")
    axes[0].set_ylabel("train speed [km/h]")
    axes[0].set_title("max Re(lambda) [1/s]; black: stability boundary")
    fig.colorbar(im, ax=axes[0])
    im2 = _growth_map(
        axes[1], st["damping"].values, st["slope"].values, st["growth_rate_slope_damping"].values
    )
    axes[1].set_xlabel("pad damping c1 [N s m-1]")
    axes[1].set_ylabel("friction slope d mu / d v_r [s m-1]")
    axes[1].set_title(f"at {st.attrs['slope_damping_speed']:g} km/h; max Re(lambda) [1/s]")
    fig.colorbar(im2, ax=axes[1])
    fig.tight_layout()
    return fig


def fig_bifurcation(bif: xr.Dataset) -> Any:
    """Pad velocity extremes vs speed (nonlinear, two starts) with the linear growth rate."""
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 6.5), sharex=True)
    v = bif["speed"].values
    for t in bif["temperature"].values:
        c = temperature_colour(float(t))
        b = bif.sel(temperature=t)
        for start, mk, ls in (("small", "o", "-"), ("large", "x", ":")):
            bs = b.sel(start=start)
            lab = f"{t:g} degC, {start} start"
            axes[0].plot(v, bs["pad_velocity_max"].values, mk + ls, color=c, ms=3, lw=0.8, label=lab)
            axes[0].plot(v, bs["pad_velocity_min"].values, mk + ls, color=c, ms=3, lw=0.8)
        axes[1].plot(v, b["growth_rate"].values, "o-", color=c, ms=3, label=f"{t:g} degC")
        unstable = b["growth_rate"].values > 0
        if unstable.any():
            axes[0].fill_between(
                v, 0, 1, where=unstable, color=c, alpha=0.08, transform=axes[0].get_xaxis_transform()
            )
    axes[0].set_ylabel("pad velocity max / min [m s-1]")
    axes[0].set_title("Nonlinear runs after the transient (shaded: linearly unstable speeds)")
    axes[0].legend(fontsize=6, ncol=2)
    axes[1].axhline(0, color="k", lw=0.8)
    axes[1].set_yscale("symlog", linthresh=1.0)
    axes[1].set_ylabel("max Re(lambda) [1/s]")
    axes[1].set_xlabel("train speed [km/h]")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _open_by_temperature(paths: Any) -> dict[float, xr.Dataset]:
    if isinstance(paths, str):
        paths = [paths]
    out = {}
    for p in paths:
        with xr.open_dataset(p) as ds:
            ds.load()
        out[float(ds.attrs["ambient_temperature"])] = ds
    return out


def _open(path: str) -> xr.Dataset:
    with xr.open_dataset(path) as ds:
        ds.load()
    return ds


def draw(figure: str, inputs: dict[str, Any], cfg: dict[str, Any], temps: list[float]) -> Any:
    """Dispatch for the figure rules: ``figure`` is fig10 ... fig15, stability or bifurcation;
    ``inputs`` maps the rule's named inputs to paths, ``cfg`` is the simulate config section.

    Parameters
    ----------
    figure : str
        ``fig10`` ... ``fig15``, ``stability`` or ``bifurcation``.
    inputs : dict
        The rule's named inputs -> paths.
    cfg : dict
        The ``simulate`` config section.
    temps : list of float
        Identified temperatures [degC] of the campaign.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (saved by the rule script).
    """
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    if figure == "fig10":
        a = cfg["train"]["adhesion"]
        return fig10_adhesion(a["mu_m"], a["s_m"], a["k_mu"])
    if figure == "fig11":
        return fig11_stop(_open_by_temperature(inputs["stops"]))
    if figure == "fig12":
        return fig_time_signals(
            _open(inputs["best"]),
            hi,
            "pad_acceleration",
            "pad acc. [m s-2]",
            f"Pad tangential acceleration at {hi:g} km/h",
        )
    if figure == "fig13":
        return fig_rms_vs_temperature(_open(inputs["best"]), hi, FIGURE_CLAIMS["fig13"])
    if figure == "fig14":
        return fig14_stick_slip(_open(inputs["best"]), lo)
    if figure == "fig15":
        return fig_rms_vs_temperature(_open(inputs["best"]), lo, FIGURE_CLAIMS["fig15"])
    if figure == "stability":
        return fig_stability_map(_open(inputs["stability"]))
    if figure == "bifurcation":
        return fig_bifurcation(_open(inputs["bifurcation"]))
    raise ValueError(f"unknown figure {figure!r}")
