"""Paper A's experimental Figures 3-6 (Wang et al. 2026, sec. 3.1-3.2), drawn from PRE_COND files.

Presentation only: every number drawn was computed by :mod:`brakefiv.preprocess` and is
read from the per-condition NetCDF files (one stop condition per ambient temperature).
No rig file is read here.

* Fig. 3: RMS of pad tangential and normal acceleration against speed, one panel per
  temperature, across-run mean +- one standard deviation;
* Fig. 4: spectrogram of the tangential acceleration of the representative run, one
  panel per temperature, with the speed on a secondary axis;
* Fig. 5: sound-pressure RMS against speed with error bars (+- one standard deviation
  over the runs), and the whole-stop RMS per temperature;
* Fig. 6: friction coefficient against the disc sliding speed, mean +- standard
  deviation over the runs, with the single-run bin means.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.figures.style import plt, save_figure, temperature_colour
from brakefiv.units import kmh_to_ms, ms_to_kmh

__all__ = ["load_conditions", "figure3", "figure4", "figure5", "figure6", "FIGURES", "experiment_figure"]


def load_conditions(paths: Sequence[str | os.PathLike[str]]) -> list[xr.Dataset]:
    """Open PRE_COND files, warmest temperature first."""
    out = []
    for p in paths:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            out.append(ds.load())
    if not out:
        raise ValueError("no preprocessed stop condition to draw")
    return sorted(out, key=lambda d: -float(d.attrs["ambient_temperature"]))


def _temp(ds: xr.Dataset) -> float:
    return float(ds.attrs["ambient_temperature"])


def _label(ds: xr.Dataset) -> str:
    return f"{_temp(ds):g} °C ({int(ds.sizes['run'])} runs)"


def _panel_letter(i: int) -> str:
    return f"({chr(ord('a') + i)})"


def _band(
    ax: Any, x: np.ndarray, mean: np.ndarray, std: np.ndarray, colour: str, label: str, **kw: Any
) -> None:
    ok = np.isfinite(mean)
    ax.plot(x[ok], mean[ok], color=colour, label=label, **kw)
    s = np.where(np.isfinite(std), std, 0.0)
    ax.fill_between(x[ok], (mean - s)[ok], (mean + s)[ok], color=colour, alpha=0.2, linewidth=0)


def figure3(conds: Sequence[xr.Dataset], settings: Mapping[str, Any]) -> Any:
    """Fig. 3: RMS of tangential and normal pad acceleration against speed."""
    fig, axes = plt.subplots(1, len(conds), figsize=(4.2 * len(conds), 3.4), sharey=True, squeeze=False)
    for i, (ax, ds) in enumerate(zip(axes[0], conds, strict=True)):
        x = ds.speed_bin.values
        c = temperature_colour(_temp(ds))
        _band(ax, x, ds.rms_acc_tangential_mean.values, ds.rms_acc_tangential_std.values, c, "tangential")
        _band(
            ax,
            x,
            ds.rms_acc_normal_mean.values,
            ds.rms_acc_normal_std.values,
            "0.35",
            "normal",
            linestyle="--",
        )
        ax.set_xlim(float(ds.speed_bin_upper.max()), 0.0)
        ax.set_xlabel("speed [km/h] (decreasing during the stop)")
        ax.set_title(f"{_panel_letter(i)} {_label(ds)}")
        ax.legend(loc="upper left")
    axes[0][0].set_ylabel("acceleration RMS [m s$^{-2}$]")
    fig.suptitle("Pad acceleration RMS during the stop (mean ± 1 s.d. over runs)")
    fig.tight_layout()
    return fig


def figure4(conds: Sequence[xr.Dataset], settings: Mapping[str, Any]) -> Any:
    """Fig. 4: time-frequency of the tangential acceleration (one run per temperature)."""
    fmax = float(settings["stft_max_frequency"])
    db_range = float(settings["stft_db_range"])
    fig, axes = plt.subplots(1, len(conds), figsize=(4.6 * len(conds), 3.6), squeeze=False)
    sels = [ds.stft_acc_tangential.where(ds.stft_frequency <= fmax, drop=True) for ds in conds]
    top = max(float(np.nanmax(sel.values)) for sel in sels)  # one colour scale: panels compare
    for i, (ax, ds, sel) in enumerate(zip(axes[0], conds, sels, strict=True)):
        db = sel.values.astype(np.float64)
        mesh = ax.pcolormesh(
            sel.stft_time.values,
            sel.stft_frequency.values / 1000.0,
            db,
            shading="nearest",
            vmin=top - db_range,
            vmax=top,
            cmap="viridis",
            rasterized=True,
        )
        cb = fig.colorbar(mesh, ax=ax, pad=0.14)
        cb.set_label("PSD [dB re 1 m$^2$ s$^{-4}$ Hz$^{-1}$]")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("frequency [kHz]")
        run = int(ds.attrs.get("stft_run", ds.run.values[0]))
        ax.set_title(f"{_panel_letter(i)} {_temp(ds):g} °C, run {run}")
        ax2 = ax.twinx()
        sp = ds.speed_t.sel(run=run)
        ok = np.isfinite(sp.values)
        ax2.plot(ds.t.values[ok], sp.values[ok], color="white", linewidth=1.2)
        ax2.plot(ds.t.values[ok], sp.values[ok], color="tab:red", linewidth=0.6, label="speed")
        ax2.set_ylabel("speed [km/h]", color="tab:red")
        ax2.set_ylim(0, 1.05 * float(np.nanmax(sp.values)))
        ax2.grid(False)
        ax.set_xlim(float(sel.stft_time.min()), float(sel.stft_time.max()))
    fig.suptitle("Tangential pad acceleration: short-time PSD, speed on the right axis")
    fig.tight_layout()
    return fig


def figure5(conds: Sequence[xr.Dataset], settings: Mapping[str, Any]) -> Any:
    """Fig. 5: sound-pressure RMS with error bars over the runs."""
    fig, (ax, axb) = plt.subplots(1, 2, figsize=(8.4, 3.4), gridspec_kw={"width_ratios": [2.2, 1]})
    for j, ds in enumerate(conds):
        c = temperature_colour(_temp(ds))
        x = ds.speed_bin.values
        m = ds.rms_sound_pressure_mean.values
        s = ds.rms_sound_pressure_std.values
        ok = np.isfinite(m)
        ax.errorbar(
            x[ok],
            m[ok],
            yerr=np.nan_to_num(s[ok]),
            color=c,
            marker="o",
            markersize=3,
            capsize=2,
            linewidth=1,
            label=_label(ds),
        )
        tot = ds.rms_total_sound_pressure.values
        axb.bar(
            j,
            np.nanmean(tot),
            yerr=float(np.nan_to_num(ds.rms_total_sound_pressure_std.values)),
            color=c,
            alpha=0.6,
            capsize=4,
            width=0.6,
        )
        axb.plot(np.full(tot.shape, j) + np.linspace(-0.15, 0.15, tot.size), tot, "k.", markersize=3)
    ax.set_xlim(float(conds[0].speed_bin_upper.max()), 0.0)
    ax.set_xlabel("speed [km/h] (decreasing during the stop)")
    ax.set_ylabel("sound pressure RMS [Pa]")
    ax.set_title("(a) against speed, mean ± 1 s.d.")
    ax.ticklabel_format(axis="y", useOffset=False)
    ax.legend()
    axb.set_xticks(range(len(conds)), [f"{_temp(d):g} °C" for d in conds])
    axb.set_ylabel("sound pressure RMS [Pa]")
    axb.set_title("(b) whole stop")
    fig.tight_layout()
    return fig


def figure6(conds: Sequence[xr.Dataset], settings: Mapping[str, Any]) -> Any:
    """Fig. 6: friction coefficient against the disc sliding speed."""
    min_runs = int(settings["fig6_min_runs"])
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    for ds in conds:
        c = temperature_colour(_temp(ds))
        ax.plot(
            ds.mu_v_sliding_speed.values.ravel(),
            ds.mu_v.values.ravel(),
            ".",
            color=c,
            alpha=0.25,
            markersize=3,
        )
        keep = ds.mu_v_count.values >= min_runs
        mean = np.where(keep, ds.mu_v_mean.values, np.nan)
        std = np.where(keep, ds.mu_v_std.values, np.nan)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN bins
            x = np.nanmean(ds.mu_v_sliding_speed.values, axis=0)
        x = np.where(np.isfinite(x), x, ds.sliding_speed.values)
        _band(ax, x, mean, std, c, _label(ds), marker="o", markersize=3)
    ax.set_xlabel("sliding speed at the friction radius $v_r$ [m s$^{-1}$]")
    ax.set_ylabel("friction coefficient μ = T/(pads·R·F) [-]")
    ax.set_xlim(left=0.0)
    ratio = float(conds[0].attrs["wheel_radius"]) / float(conds[0].attrs["friction_radius"])
    sec = ax.secondary_xaxis(
        "top", functions=(lambda v: ms_to_kmh(v) * ratio, lambda s: kmh_to_ms(s) / ratio)
    )
    sec.set_xlabel("speed [km/h]")
    ax.legend(title="mean ± 1 s.d.; dots: single runs")
    fig.tight_layout()
    return fig


FIGURES: dict[int, Callable[[Sequence[xr.Dataset], Mapping[str, Any]], Any]] = {
    3: figure3,
    4: figure4,
    5: figure5,
    6: figure6,
}


def experiment_figure(
    number: int,
    condition_paths: Sequence[str | os.PathLike[str]],
    out_path: str | os.PathLike[str],
    settings: Mapping[str, Any],
) -> None:
    """Draw paper A Fig. ``number`` (3-6) from the stop PRE_COND files and save it as PNG.

    Parameters
    ----------
    number : int
        Paper A figure number, 3 to 6.
    condition_paths : sequence of str or os.PathLike
        The stop PRE_COND files, one per temperature.
    out_path : str or os.PathLike
        PNG to write.
    settings : Mapping
        The figure's config (``figures`` section).
    """
    if number not in FIGURES:
        raise ValueError(f"paper A experimental figures are 3-6, got {number}")
    conds = load_conditions(condition_paths)
    fig = FIGURES[number](conds, settings)
    save_figure(fig, out_path)
