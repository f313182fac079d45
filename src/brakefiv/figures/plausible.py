"""Figure of the claims' fractions across the plausible parameter space (docs/plausible-space.md)."""

from __future__ import annotations

import textwrap
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.transforms import blended_transform_factory

from brakefiv.figures.style import plt

__all__ = ["fig_claim_fractions"]

#: readings with fewer valid sets than this are left out of the sensitivity range (noisy fractions)
MIN_SETS = 100


def _sensitivity_marks(
    ax: Any, head: pd.DataFrame, others: pd.DataFrame, pooled: pd.DataFrame, y: np.ndarray
) -> None:
    """Per claim, below the headline: the range over the other readings (grey bar) and the
    pooled fraction (open diamond)."""
    for i, cid in enumerate(head["id"]):
        o = 100 * others.loc[others["id"] == cid, "fraction"].to_numpy(float)
        if o.size:
            ax.plot(
                [o.min(), o.max()],
                [y[i] - 0.22] * 2,
                color="0.55",
                lw=5,
                solid_capstyle="butt",
                marker="|",
                ms=12,
                mew=2,
                label=f"range over the other readings (>= {MIN_SETS} valid sets)" if i == 0 else None,
            )
        if cid in pooled.index:
            ax.plot(
                100 * float(pooled.loc[cid, "fraction"]),
                y[i] - 0.22,
                "D",
                mfc="white",
                mec="k",
                ms=6,
                label="pooled over all readings" if i == 0 else None,
            )


def fig_claim_fractions(df: pd.DataFrame, pcfg: dict[str, Any]) -> Any:
    """Fraction (with Wilson interval) of the plausible space where each claim holds.

    Parameters
    ----------
    df : pandas.DataFrame
        Output of :func:`brakefiv.simulate.plausible.claim_fractions`.
    pcfg : dict
        ``simulate.plausible`` config section (the verdict thresholds are drawn).

    Returns
    -------
    matplotlib.figure.Figure
        One row per claim, its full text as the label: the adopted reading's fraction (black
        square, Wilson interval as a bar with caps, and its value and interval written at the
        right, since an interval of a few tenths of a percent is too narrow to see on 0-100 %),
        the range over the other readings with at least :data:`MIN_SETS` valid sets (grey
        bar) and the pooled fraction (open diamond); the verdict bands shaded. The legend sits
        below the axes.
    """
    head = df[df["adopted"].astype(bool)].reset_index(drop=True)
    others = df[~df["adopted"].astype(bool) & (df["reading"] != "all") & (df["n"] >= MIN_SETS)]
    pooled = df[df["reading"] == "all"].set_index("id")
    reading = str(head["reading"].iloc[0]) if len(head) else "?"
    n = len(head)
    height = 0.62 * n + 2.6
    fig, ax = plt.subplots(figsize=(10.0, height))
    y = np.arange(n)[::-1].astype(float)
    v = pcfg["verdict"]
    ax.axvspan(
        100 * float(v["supported"]), 100, color="tab:green", alpha=0.15, lw=0, label="'supported' band"
    )
    ax.axvspan(
        0, 100 * float(v["not_supported"]), color="tab:red", alpha=0.25, lw=0, label="'not supported' band"
    )
    _sensitivity_marks(ax, head, others, pooled, y)
    f = 100 * head["fraction"].to_numpy(float)
    lo, hi = 100 * head["ci_low"].to_numpy(float), 100 * head["ci_high"].to_numpy(float)
    ax.errorbar(
        f,
        y + 0.12,
        xerr=np.vstack([f - lo, hi - f]),
        fmt="s",
        color="k",
        ms=6,
        elinewidth=2.5,
        capsize=5,
        capthick=2,
        label=f"adopted reading {reading} (Wilson interval)",
    )
    right = blended_transform_factory(ax.transAxes, ax.transData)
    for yi, fi, a, b, nn in zip(y, f, lo, hi, head["n"], strict=True):
        ax.text(
            1.01, yi, f"{fi:.1f} % [{a:.1f}, {b:.1f}]\nn = {nn}", transform=right, va="center", fontsize=8
        )
    labels = [
        "\n".join(textwrap.wrap(f"{i}: {c}", 46)) for i, c in zip(head["id"], head["claim"], strict=True)
    ]
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=8)
    ax.set_ylim(-0.7, n - 0.3)
    ax.set_xlim(0, 100)
    ax.set_xlabel("share of the plausible parameter space in which the claim holds [%]")
    ax.set_title("Paper A Figs 12-15 and sec. 5 claims over the plausible parameter space", fontsize=10)
    fig.legend(*ax.get_legend_handles_labels(), fontsize=8, loc="lower center", ncol=2, frameon=False)
    fig.tight_layout(rect=(0.0, 0.75 / height, 0.88, 1.0))
    return fig
