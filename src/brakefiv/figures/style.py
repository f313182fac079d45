"""Shared matplotlib set-up: Agg backend, fixed style, reproducible PNG output."""

from __future__ import annotations

import os
from typing import Any

import matplotlib

__all__ = ["TEMPERATURE_COLOURS", "temperature_colour", "save_figure"]

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from brakefiv.io import atomic_path  # noqa: E402

#: colours used for ambient temperatures throughout the figures
TEMPERATURE_COLOURS = {20.0: "tab:red", -20.0: "tab:blue"}

plt.rcParams.update(
    {
        "figure.dpi": 100,
        "savefig.dpi": 120,
        "font.size": 9,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "svg.hashsalt": "brakefiv",
        "path.simplify": True,
    }
)


def temperature_colour(temp: float) -> str:
    """Colour for an ambient temperature (red warm, blue cold, viridis otherwise)."""
    if float(temp) in TEMPERATURE_COLOURS:
        return TEMPERATURE_COLOURS[float(temp)]
    x = min(max((float(temp) + 40.0) / 60.0, 0.0), 1.0)
    return matplotlib.colors.to_hex(plt.get_cmap("coolwarm")(x))


def save_figure(fig: Any, path: str | os.PathLike[str]) -> None:
    """Save ``fig`` atomically as PNG with fixed metadata (bit-identical rebuilds).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (closed after saving).
    path : str or os.PathLike
        PNG to write.
    """
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", metadata={"Software": None})
    plt.close(fig)
