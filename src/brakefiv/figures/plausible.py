"""Figure of the claims' fractions across the plausible parameter space (docs/plausible-space.md)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from brakefiv.figures.style import plt

__all__ = ["fig_claim_fractions"]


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
        One row per claim: the pooled fraction (black, with interval) and each reading (dots;
        hollow where the reading has fewer than 100 valid sets).
    """
    pooled = df[df["reading"] == "all"].reset_index(drop=True)
    per = df[df["reading"] != "all"]
    names = list(dict.fromkeys(per["reading"]))
    cmap = plt.get_cmap("tab20")
    fig, ax = plt.subplots(figsize=(9, 0.42 * len(pooled) + 1.8))
    y = np.arange(len(pooled))[::-1]
    v = pcfg["verdict"]
    ax.axvspan(100 * float(v["supported"]), 100, color="tab:green", alpha=0.12, lw=0, label="supported")
    ax.axvspan(0, 100 * float(v["not_supported"]), color="tab:red", alpha=0.12, lw=0, label="not supported")
    for j, name in enumerate(names):
        sub = per[per["reading"] == name].set_index("id").reindex(pooled["id"])
        few = int(sub["n"].max()) < 100  # few valid sets: a noisy fraction, drawn hollow
        ax.plot(
            100 * sub["fraction"].values,
            y + 0.3 * (j / max(len(names) - 1, 1) - 0.5),
            "o",
            ms=3,
            color=cmap(j % 20),
            mfc="none" if few else cmap(j % 20),
            label=f"{name} (n = {int(sub['n'].max())})",
        )
    f = 100 * pooled["fraction"].values
    err = np.vstack([f - 100 * pooled["ci_low"].values, 100 * pooled["ci_high"].values - f])
    ax.errorbar(f, y, xerr=err, fmt="ks", ms=5, capsize=3, label="pooled (Wilson interval)")
    ax.set_yticks(y)
    ax.set_yticklabels(
        [f"{i}: {str(c)[:55]}" for i, c in zip(pooled["id"], pooled["claim"], strict=True)], fontsize=7
    )
    ax.set_xlim(0, 100)
    ax.set_xlabel("share of the plausible parameter space in which the claim holds [%]")
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("Paper A Figs 12-15 and sec. 5 claims over the plausible space", fontsize=9)
    fig.tight_layout()
    return fig
