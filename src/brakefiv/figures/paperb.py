"""Figures of paper B (Hassan et al. 2016): analogues of Figs 2-5, 9, 11 and stand-ins for
the schematic/photographic Figs 1, 6, 7, 8 and 10. All functions take data, write one PNG."""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv.figures.style import plt
from brakefiv.figures.style import save_figure as _save_figure
from brakefiv.paperb.tables import PadParameters

__all__ = [
    "SPEED_COLOURS",
    "save_figure",
    "fig1_ema",
    "fig2_oscillation",
    "fig3_spectra",
    "fig4_combined",
    "fig5_accuracy",
    "fig6_schematic",
    "fig7_loop",
    "fig8_conditions",
    "fig9_pad_spectra",
    "fig10_experiment",
    "fig11_accuracy",
    "fig_null_baseline",
]

Path = str | os.PathLike[str]
SPEED_COLOURS = {"R1": "tab:blue", "R2": "tab:orange", "R3": "tab:green", "R4": "tab:red"}


def save_figure(fig: plt.Figure, path: Path) -> None:
    """Tight layout (no clipped labels), then the shared reproducible PNG writer."""
    fig.tight_layout()
    _save_figure(fig, path)


def fig1_ema(ema: pd.DataFrame, path: Path) -> None:
    """Stand-in for Fig. 1 (EMA spectrum): the eight EMA lines of Table 1 as a stem plot.

    Parameters
    ----------
    ema : pandas.DataFrame
        Table 1 (:func:`brakefiv.paperb.tables.load_ema`).
    path : str or os.PathLike
        PNG to write.
    """
    fig, ax = plt.subplots(figsize=(6, 3))
    ax.stem(ema["frequency_hz"], ema["amplitude_m"] * 1e6, basefmt=" ")
    for _, r in ema.iterrows():
        ax.annotate(
            f"n={int(r['n'])}",
            (r["frequency_hz"], r["amplitude_m"] * 1e6),
            fontsize=7,
            xytext=(2, 3),
            textcoords="offset points",
        )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("EMA amplitude [µm]")
    ax.set_title("Paper B Table 1 EMA lines (stand-in for Fig. 1)")
    save_figure(fig, path)


def fig2_oscillation(disc: Mapping[str, xr.Dataset], plot_duration: float, path: Path) -> None:
    """Fig. 2 analogue: disc oscillation w_d(x_obs, t) for R1-R4.

    Parameters
    ----------
    disc : Mapping[str, xarray.Dataset]
        Speed -> disc result of :func:`brakefiv.paperb.stage.run_disc`.
    plot_duration : float
        Time span drawn [s].
    path : str or os.PathLike
        PNG to write.
    """
    fig, axes = plt.subplots(len(disc), 1, figsize=(7, 1.8 * len(disc)), sharex=True)
    for ax, (s, ds) in zip(np.atleast_1d(axes), disc.items(), strict=True):
        sel = ds["time"].values <= plot_duration
        ax.plot(ds["time"].values[sel], ds["w_d"].values[sel] * 1e6, lw=0.7, color=SPEED_COLOURS.get(s))
        ax.set_ylabel("w_d [µm]")
        ax.set_title(f"{s}: w1 = {ds.attrs['omega1_rad_s']:.2f} rad/s", fontsize=8)
    np.atleast_1d(axes)[-1].set_xlabel("time [s]")
    save_figure(fig, path)


def fig3_spectra(disc: Mapping[str, xr.Dataset], path: Path) -> None:
    """Fig. 3 analogue: amplitude spectra per speed with the analytic lines f_n -/+ w1/2pi.

    Parameters
    ----------
    disc : Mapping[str, xarray.Dataset]
        Speed -> disc result of :func:`brakefiv.paperb.stage.run_disc`.
    path : str or os.PathLike
        PNG to write.
    """
    fig, axes = plt.subplots(len(disc), 1, figsize=(7, 1.9 * len(disc)), sharex=True)
    for ax, (s, ds) in zip(np.atleast_1d(axes), disc.items(), strict=True):
        ax.plot(ds["frequency"], ds["amplitude"] * 1e6, lw=0.7, color=SPEED_COLOURS.get(s))
        for f in ds["line_frequency"].values:
            ax.axvline(f, color="k", lw=0.4, ls=":")
        ax.set_ylabel("amplitude [µm]")
        ax.set_title(f"{s}: dotted = f_n -/+ w1/2pi", fontsize=8)
    np.atleast_1d(axes)[-1].set_xlabel("frequency [Hz]")
    save_figure(fig, path)


def fig4_combined(disc: Mapping[str, xr.Dataset], ema: pd.DataFrame, path: Path) -> None:
    """Fig. 4 analogue: the four spectra overlaid, EMA lines in grey.

    Parameters
    ----------
    disc : Mapping[str, xarray.Dataset]
        Speed -> disc result of :func:`brakefiv.paperb.stage.run_disc`.
    ema : pandas.DataFrame
        Table 1 (EMA lines).
    path : str or os.PathLike
        PNG to write.
    """
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for f in ema["frequency_hz"]:
        ax.axvline(f, color="0.7", lw=0.8)
    for s, ds in disc.items():
        ax.plot(ds["frequency"], ds["amplitude"] * 1e6, lw=0.7, label=s, color=SPEED_COLOURS.get(s))
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude [µm]")
    ax.legend(fontsize=7)
    ax.set_title("combined disc spectra (grey: EMA frequencies)", fontsize=8)
    save_figure(fig, path)


def fig5_accuracy(t4: pd.DataFrame, path: Path) -> None:
    """Fig. 5 analogue: simulated peak frequency against EMA, ours and the paper's Table 4.

    Parameters
    ----------
    t4 : pandas.DataFrame
        Table 4 analogue of :func:`brakefiv.paperb.stage.disc_tables`.
    path : str or os.PathLike
        PNG to write.
    """
    fig, ax = plt.subplots(figsize=(5, 4.5))
    lim = [0, t4["ema_hz"].max() * 1.15]
    ax.plot(lim, lim, color="k", lw=0.8, label="y = x")
    for s, g in t4.groupby("speed"):
        c = SPEED_COLOURS.get(s)
        ax.plot(g["ema_hz"], g["ours_lower_hz"], "v", color=c, ms=4, label=f"{s} ours (lower sideband)")
        ax.plot(g["ema_hz"], g["ours_upper_hz"], "^", color=c, ms=4, mfc="none")
        ax.plot(g["ema_hz"], g["paper_hz"], "x", color=c, ms=5, label=f"{s} paper Table 4")
    ax.set_xlim(lim)
    ax.set_ylim(lim)
    ax.set_xlabel("EMA frequency [Hz]")
    ax.set_ylabel("simulated peak frequency [Hz]")
    ax.legend(fontsize=6, ncol=2)
    save_figure(fig, path)


def fig6_schematic(t6: PadParameters, points: np.ndarray, path: Path) -> None:
    """Stand-in for Fig. 6: the pad beam, the 18 points of Table 5, the pistons and foundation.

    Parameters
    ----------
    t6 : PadParameters
        Table 6 (:func:`brakefiv.paperb.tables.load_pad`).
    points : numpy.ndarray
        Table 5's points u [m].
    path : str or os.PathLike
        PNG to write.
    """
    fig, ax = plt.subplots(figsize=(7, 2.6))
    L = t6.length * 1e3
    ax.add_patch(plt.Rectangle((0, 0), L, 4, color="0.75"))
    for u in points * 1e3:
        ax.plot([u, u], [-4, 0], color="tab:green", lw=0.8)
        ax.plot(u, 0, "o", color="tab:green", ms=3)
    for x in (t6.x_a, t6.x_b):
        ax.annotate(
            "", xy=(x * 1e3, 4), xytext=(x * 1e3, 10), arrowprops={"arrowstyle": "->", "color": "tab:red"}
        )
        ax.text(x * 1e3, 10.5, f"p A_p at {x * 1e3:.0f} mm", ha="center", fontsize=7, color="tab:red")
    ax.plot([0, L], [-4, -4], color="tab:blue", lw=2)
    ax.text(
        L / 2,
        -7,
        "disc w_d(x,t) (foundation k_p, c_d at the points u_j; friction mu)",
        ha="center",
        fontsize=7,
    )
    ax.set_xlim(-3, L + 3)
    ax.set_ylim(-9, 13)
    ax.set_xlabel("x along the pad [mm]")
    ax.set_ylabel("schematic [-]")
    ax.set_title("pad on the disc (stand-in for Fig. 6)", fontsize=8)
    save_figure(fig, path)


def fig7_loop(pad: Mapping[tuple[str, str], xr.Dataset], path: Path) -> None:
    """Fig. 7 analogue: the closed-loop time simulation, w_b(x_obs, t) per speed and variant.

    Parameters
    ----------
    pad : Mapping[tuple[str, str], xarray.Dataset]
        (variant, speed) -> pad result of :func:`brakefiv.paperb.stage.run_pad`.
    path : str or os.PathLike
        PNG to write.
    """
    speeds = sorted({s for _, s in pad})
    variants = sorted({v for v, _ in pad})
    fig, axes = plt.subplots(
        len(speeds),
        len(variants),
        figsize=(3.6 * len(variants), 1.8 * len(speeds)),
        sharex=True,
        squeeze=False,
    )
    for i, s in enumerate(speeds):
        for j, v in enumerate(variants):
            ds, ax = pad[(v, s)], axes[i, j]
            if ds.attrs["stable"]:
                st = "stable"
                ax.plot(ds["time"], ds["w_b"] * 1e6, lw=0.6, color=SPEED_COLOURS.get(s))
                ax.set_ylabel("w_b [µm]")
            else:
                rate, freq = ds.attrs["max_growth_rate_s-1"], ds.attrs["growth_frequency_hz"]
                st = f"UNSTABLE: +{rate:.3g} 1/s at {freq:.0f} Hz"
                ax.semilogy(ds["time"], np.abs(ds["w_b"]) * 1e6 + 1e-12, lw=0.6, color=SPEED_COLOURS.get(s))
                ax.set_ylabel("|w_b| [µm]")
            ax.set_title(f"{s}, {v}: {st}", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle("closed loop: w_d - w_b -> forces (eqs 6-11) -> Green's function -> w_b", fontsize=8)
    save_figure(fig, path)


def fig8_conditions(speeds: Mapping[str, float], path: Path) -> None:
    """Stand-in for Fig. 8 (dynamometer photo): the test conditions R1-R4 of Table 2.

    Parameters
    ----------
    speeds : Mapping[str, float]
        Table 2: speed name -> rotation [rad/s].
    path : str or os.PathLike
        PNG to write.
    """
    fig, ax = plt.subplots(figsize=(5, 3))
    names = list(speeds)
    vals = np.array([speeds[s] for s in names])
    ax.bar(names, vals / (2 * np.pi), color=[SPEED_COLOURS.get(s) for s in names])
    for i, v in enumerate(vals):
        ax.text(
            i,
            v / (2 * np.pi),
            f"{v:.2f} rad/s\n{v * 60 / (2 * np.pi):.0f} rpm",
            ha="center",
            va="bottom",
            fontsize=7,
        )
    ax.set_ylabel("rotation frequency w1/2pi [Hz]")
    ax.set_xlabel("speed")
    ax.set_title("dynamometer conditions (stand-in for Fig. 8)", fontsize=8)
    ax.set_ylim(0, vals.max() / (2 * np.pi) * 1.3)
    save_figure(fig, path)


def fig9_pad_spectra(pad: Mapping[tuple[str, str], xr.Dataset], t7: pd.DataFrame, path: Path) -> None:
    """Fig. 9 analogue: FFT of the pad motion per speed and variant, Table 7 lines as ticks.

    Parameters
    ----------
    pad : Mapping[tuple[str, str], xarray.Dataset]
        (variant, speed) -> pad result of :func:`brakefiv.paperb.stage.run_pad`.
    t7 : pandas.DataFrame
        Table 7 (dynamometer lines).
    path : str or os.PathLike
        PNG to write.
    """
    speeds = sorted({s for _, s in pad})
    variants = sorted({v for v, _ in pad})
    fig, axes = plt.subplots(len(speeds), 1, figsize=(7, 2.0 * len(speeds)), sharex=True)
    styles = ["-", "--", ":"]
    for ax, s in zip(np.atleast_1d(axes), speeds, strict=True):
        for i, v in enumerate(variants):
            ds = pad[(v, s)]
            a = ds["amplitude"].values
            ax.semilogy(ds["frequency"], np.maximum(a / a.max(), 1e-12), styles[i % 3], lw=0.7, label=v)
            ax.plot(ds["peak_frequency"], ds["peak_amplitude"] / a.max(), "o", ms=2.5)
        for f in t7.loc[t7["speed"] == s, "experiment_hz"]:
            ax.axvline(f, color="k", lw=0.5, alpha=0.5)
        ax.set_ylabel("normalised |W_b| [-]")
        ax.set_ylim(1e-8, 2)
        ax.set_title(f"{s}: pad FFT (black: Table 7 experiment)", fontsize=8)
        ax.legend(fontsize=6)
    np.atleast_1d(axes)[-1].set_xlabel("frequency [Hz]")
    save_figure(fig, path)


def fig10_experiment(t7: pd.DataFrame, path: Path) -> None:
    """Stand-in for Fig. 10: Table 7's dynamometer lines drawn as a line spectrum per speed.

    Parameters
    ----------
    t7 : pandas.DataFrame
        Table 7 (:func:`brakefiv.paperb.tables.load_dynamometer`).
    path : str or os.PathLike
        PNG to write.
    """
    speeds = sorted(t7["speed"].unique())
    fig, axes = plt.subplots(len(speeds), 1, figsize=(7, 1.5 * len(speeds)), sharex=True)
    for ax, s in zip(np.atleast_1d(axes), speeds, strict=True):
        f = t7.loc[t7["speed"] == s, "experiment_hz"]
        ax.stem(f, np.ones_like(f, dtype=float), basefmt=" ", linefmt=SPEED_COLOURS.get(s))
        ax.set_ylabel("line [-]")
        ax.set_ylim(0, 1.3)
        ax.set_title(f"{s}: {len(f)} dynamometer lines (Table 7)", fontsize=8)
    np.atleast_1d(axes)[-1].set_xlabel("frequency [Hz]")
    save_figure(fig, path)


def fig11_accuracy(match: pd.DataFrame, path: Path) -> None:
    """Fig. 11 analogue: experiment vs nearest prediction per speed, ours and the paper's.

    Parameters
    ----------
    match : pandas.DataFrame
        Table 7 analogue of :func:`brakefiv.paperb.stage.run_matching`.
    path : str or os.PathLike
        PNG to write.
    """
    speeds = sorted(match["speed"].unique())
    fig, axes = plt.subplots(1, len(speeds), figsize=(3 * len(speeds), 3.2))
    for ax, s in zip(np.atleast_1d(axes), speeds, strict=True):
        g = match[match["speed"] == s]
        lim = [0, max(g["experiment_hz"].max(), g["ours_hz"].max(), g["paper_prediction_hz"].max()) * 1.1]
        ax.plot(lim, lim, "k", lw=0.7)
        first = g[g["variant"] == g["variant"].iloc[0]]
        ax.plot(first["experiment_hz"], first["paper_prediction_hz"], "x", color="k", label="paper")
        for v, gv in g.groupby("variant"):
            ax.plot(gv["experiment_hz"], gv["ours_hz"], "o", ms=3, mfc="none", label=f"ours {v}")
        ax.set_xlim(lim)
        ax.set_ylim(lim)
        ax.set_title(s, fontsize=8)
        ax.set_xlabel("experiment [Hz]")
        ax.set_ylabel("nearest prediction [Hz]")
        ax.legend(fontsize=6)
    save_figure(fig, path)


def fig_null_baseline(dist: xr.Dataset, summary: pd.DataFrame, variants: list[str], path: Path) -> None:
    """Null baseline: distribution of the mean error of random lines, with paper/ours/comb marked.

    Parameters
    ----------
    dist : xarray.Dataset
        Random-line distributions of :func:`brakefiv.paperb.stage.run_matching`.
    summary : pandas.DataFrame
        Per-speed summary of :func:`brakefiv.paperb.stage.run_matching`.
    variants : list of str
        Pad variants drawn.
    path : str or os.PathLike
        PNG to write.
    """
    speeds = list(dist["speed"].values)
    fig, axes = plt.subplots(1, len(speeds), figsize=(3 * len(speeds), 3.0))
    for ax, s in zip(np.atleast_1d(axes), speeds, strict=True):
        row = summary[summary["speed"] == s].iloc[0]
        d = dist["mean_error"].sel(density="paper", speed=s).values
        ax.hist(d, bins=50, color="0.7", density=True, label="random (paper density)")
        ax.axvline(row["paper_average_recomputed_percent"], color="k", lw=1.2, label="paper")
        ax.axvline(
            row["comb_paper_offset_mean_percent"], color="tab:purple", ls="--", label="comb (paper density)"
        )
        xmax = 1.3 * max(np.percentile(d, 99.5), row["paper_average_recomputed_percent"])
        off = []
        for v, ls in zip(variants, [":", "-."], strict=False):
            val = row[f"{v}_average_percent"]
            if np.isfinite(val) and val <= xmax:
                ax.axvline(val, ls=ls, lw=1.2, label=f"ours {v}", color=SPEED_COLOURS.get(s))
            else:
                off.append(f"ours {v}: {val:.0f} % (off scale)")
        if off:
            ax.text(0.98, 0.5, "\n".join(off), transform=ax.transAxes, ha="right", fontsize=6)
        ax.set_xlim(0, xmax)
        ax.set_xlabel("mean nearest-peak error [%]")
        ax.set_ylabel("density [1/%]")
        ax.set_title(s, fontsize=8)
        ax.legend(fontsize=5)
    save_figure(fig, path)
