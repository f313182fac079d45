"""``--plot``: data, fitted law and residuals against velocity (matplotlib, Agg backend)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["plot_fit"]

_LABEL = {
    "mu": "friction coefficient μ",
    "friction_force": "friction force",
    "friction_torque": "friction torque",
}


def plot_fit(
    path: str | Path,
    v: ArrayLike,
    y: ArrayLike,
    fits: list[tuple[str, Callable[[np.ndarray], np.ndarray]]],
    quantity: str,
    units: dict[str, str],
    title: str = "",
    max_points: int = 20000,
) -> None:
    """Write a two-panel PNG: ``y`` and the fitted laws against ``v``, residuals of the first fit.

    Parameters
    ----------
    path
        output file (PNG); written atomically.
    v, y
        velocity and friction (coefficient, force or torque), in the units ``units``.
    fits
        ``(name, f)`` pairs with ``f(v)`` the fitted law; the first is the reported fit, its
        residuals are plotted.
    quantity
        ``"mu"``, ``"friction_force"`` or ``"friction_torque"`` (axis label).
    units
        ``{"velocity": ..., "friction": ...}`` (axis labels).
    title
        figure title (e.g. the verdict).
    max_points
        at most this many data points are drawn (evenly strided), every point is used in the fit.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from brakefiv.io import atomic_path

    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    step = max(1, v.size // max_points)
    vs, ys = v[::step], y[::step]
    grid = np.linspace(v.min(), v.max(), 801)
    if v.min() < 0 < v.max():
        grid = np.union1d(grid, [-1e-9, 1e-9])
    label = f"{_LABEL.get(quantity, quantity)} [{units.get('friction', '1')}]"
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True, height_ratios=(2, 1))
    ax.plot(vs, ys, ".", ms=2, alpha=0.4, color="0.5", label=f"data ({v.size} points)")
    for i, (name, f) in enumerate(fits):
        ax.plot(grid, f(grid), lw=2.0 if i == 0 else 1.2, ls="-" if i == 0 else "--", label=name)
    ax.set_ylabel(label)
    ax.legend(fontsize=8)
    if title:
        import textwrap

        ax.set_title(textwrap.shorten(title, 270, placeholder=" ..."), fontsize=8, wrap=True)
    name0, f0 = fits[0]
    axr.plot(vs, ys - f0(vs), ".", ms=2, alpha=0.4, color="C0")
    axr.axhline(0.0, color="k", lw=0.8)
    axr.set_xlabel(f"velocity v [{units.get('velocity', 'm s-1')}]")
    axr.set_ylabel(f"residual of {name0}")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
