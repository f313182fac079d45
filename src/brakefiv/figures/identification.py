"""Figures of the identification stage: paper A Fig. 8 and the GA convergence plot."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from brakefiv.figures.style import plt, save_figure, temperature_colour
from brakefiv.identify.models import MODELS

__all__ = ["fig8", "ga_convergence"]


def fig8(
    data: Mapping[str, Mapping[str, Any]],
    summaries: Mapping[str, Mapping[str, Any]],
    path: str | os.PathLike[str],
) -> None:
    """Paper A Fig. 8: measured mu-v points (all stops) against the identified curve.

    ``data[temp]`` holds ``v`` [m/s] and ``mu`` [1]; ``summaries[temp]`` the stage
    summary (refined parameters and paper A's e and R2).

    Parameters
    ----------
    data : Mapping
        Temperature -> ``{'v': [m/s], 'mu': [1]}`` (all stops).
    summaries : Mapping
        Temperature -> the identify stage's summary (refined parameters, e and R2).
    path : str or os.PathLike
        PNG to write.
    """
    temps = list(data)
    fig, axes = plt.subplots(1, len(temps), figsize=(4.2 * len(temps), 3.4), squeeze=False, sharey=True)
    for ax, t in zip(axes[0], temps, strict=True):
        d, s = data[t], summaries[t]
        model = MODELS[s["model"]]
        col = temperature_colour(float(t))
        ax.plot(d["v"], d["mu"], ".", ms=2.5, alpha=0.35, color="0.45", label="measured (binned, all stops)")
        vv = np.geomspace(max(float(np.min(d["v"])), 1e-3), float(np.max(d["v"])), 400)
        th = [s["refined"]["params"][p] for p in model.params]
        fm = s["refined_fit"]
        ax.plot(vv, model(th, vv), "-", color=col, lw=1.8, label="identified eq. (1)")
        ax.set_xscale("log")
        ax.set_xlabel("sliding speed at friction radius v [m/s]")
        ax.set_title(f"{float(t):g} °C")
        ax.text(
            0.97,
            0.95,
            f"e = {fm['e_pct']:.2f} %\nR$^2$ = {fm['r2_pct']:.2f} %",
            transform=ax.transAxes,
            ha="right",
            va="top",
        )
        ax.legend(loc="best", fontsize=7)
    axes[0][0].set_ylabel("friction coefficient μ [1]")
    fig.tight_layout()
    save_figure(fig, path)


def ga_convergence(
    histories: Mapping[str, Sequence[Sequence[float]]],
    path: str | os.PathLike[str],
) -> None:
    """Best SSR against generation for every GA seed (stand-in for paper A Fig. 7).

    Parameters
    ----------
    histories : Mapping
        Temperature -> per GA seed the best SSR of every generation.
    path : str or os.PathLike
        PNG to write.
    """
    temps = list(histories)
    fig, axes = plt.subplots(1, len(temps), figsize=(4.2 * len(temps), 3.2), squeeze=False)
    for ax, t in zip(axes[0], temps, strict=True):
        col = temperature_colour(float(t))
        for h in histories[t]:
            ax.plot(np.arange(len(h)), h, "-", color=col, lw=0.7, alpha=0.6)
        ax.set_yscale("log")
        ax.set_xlabel("generation [1]")
        ax.set_title(f"{float(t):g} °C, {len(histories[t])} seeds")
    axes[0][0].set_ylabel("best SSR of eq. (3) [1]")
    fig.tight_layout()
    save_figure(fig, path)
