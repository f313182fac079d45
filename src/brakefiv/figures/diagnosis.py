"""Figures of the discrepancy analysis: baseline residuals and held-out gains."""

from __future__ import annotations

import os
from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from brakefiv.figures.style import save_figure, temperature_colour
from brakefiv.io import read_json

__all__ = ["residuals_mu_v", "residuals_vibration", "gains", "draw_all"]


def residuals_mu_v(resid: xr.Dataset, path: str | os.PathLike[str]) -> None:
    """mu-v residual of the baseline per temperature with its run-to-run standard error."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    if "mu_v_residual_mean" in resid:
        for t in resid["ambient_temperature"].values:
            r = resid.sel(ambient_temperature=t)
            v = r["sliding_speed"].values
            m = r["mu_v_residual_mean"].values
            se = r["mu_v_residual_se"].values
            ax.errorbar(
                v, m, yerr=2 * se, fmt="o-", ms=3, capsize=2, color=temperature_colour(t), label=f"{t:g} degC"
            )
        ax.set_xscale("log")
        ax.legend()
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("sliding speed v_r [m/s]")
    ax.set_ylabel("mu measured - baseline [1] (+-2 se)")
    ax.set_title("Baseline residual of the mu-v curve (stops)")
    save_figure(fig, path)


def residuals_vibration(resid: xr.Dataset, path: str | os.PathLike[str]) -> None:
    """Measured vs baseline-simulated RMS of the pad tangential acceleration against speed."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    name = "rms_acc_tangential_measured_db"
    if name in resid:
        for t in resid["ambient_temperature"].values:
            r = resid.sel(ambient_temperature=t)
            sb = r["speed_bin"].values
            c = temperature_colour(t)
            ax.errorbar(
                sb,
                r[name].values,
                yerr=r["rms_acc_tangential_measured_std_db"].values,
                fmt="o",
                ms=3,
                color=c,
                label=f"measured {t:g} degC",
            )
            b = r["rms_acc_tangential_baseline_db"].values
            if np.isfinite(b).any():
                ax.plot(sb, b, "-", color=c, label=f"baseline {t:g} degC")
        ax.legend(fontsize=7)
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("RMS pad tangential acc. [dB re 1 m/s2]")
    ax.set_title("Vibration RMS against speed: measured vs baseline")
    save_figure(fig, path)


def gains(doc: Mapping, path: str | os.PathLike[str]) -> None:
    """Held-out relative error reduction of every candidate cause with its 95% interval."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    names = list(doc["candidates"])
    rr = [doc["candidates"][n]["gain"]["relative_reduction"] for n in names]
    ci = [doc["candidates"][n]["gain"].get("relative_reduction_ci", [np.nan, np.nan]) for n in names]
    # percentile intervals need not contain the point estimate: clip the bar errors at zero
    lo = [max(r - (c[0] if c[0] is not None else r), 0.0) for r, c in zip(rr, ci, strict=True)]
    hi = [max((c[1] if c[1] is not None else r) - r, 0.0) for r, c in zip(rr, ci, strict=True)]
    named = {f["cause"] for f in doc["findings"]}
    colours = ["tab:green" if n in named else "tab:grey" for n in names]
    y = np.arange(len(names))
    ax.barh(y, rr, xerr=[lo, hi], color=colours, capsize=3)
    ax.set_yticks(y, names)
    ax.axvline(doc["settings"].get("min_relative_reduction", 0.0), color="k", ls="--", lw=0.8)
    ax.set_xlabel("held-out relative error reduction [1] (95% bootstrap interval)")
    ax.set_title(f"Candidate causes, campaign {doc['campaign']}\n(green: named cause)")
    fig.tight_layout()
    save_figure(fig, path)


def draw_all(json_path: str, residuals_path: str, outputs: Mapping[str, str]) -> None:
    """Draw every diagnosis figure; ``outputs`` maps figure name -> PNG path.

    Parameters
    ----------
    json_path : str
        ``diagnosis.json`` of the diagnose stage.
    residuals_path : str
        ``residuals.nc`` of the diagnose stage.
    outputs : Mapping[str, str]
        Figure name -> PNG path.
    """
    doc = read_json(json_path)
    with xr.open_dataset(residuals_path, engine="netcdf4") as ds:
        resid = ds.load()
    residuals_mu_v(resid, outputs["residuals_mu_v"])
    residuals_vibration(resid, outputs["residuals_vibration"])
    gains(doc, outputs["gains"])
