"""Friction parameters between and beyond the identified temperatures.

Each Stribeck parameter is interpolated piecewise linearly in ambient temperature
between the identified temperatures, in the space chosen per parameter in config:
``linear`` (the value) or ``log`` (its logarithm, i.e. geometric interpolation; keeps
positive parameters positive). Beyond the identified range the method is
``extrapolation: linear`` (continue the end segment's line) or ``constant`` (hold the
nearest identified value); every such temperature is flagged ``extrapolated``. Results
are then clipped to physical bounds (mu_k >= 0, mu_s >= mu_k, alpha >= 0, beta > 0),
and a clipped point is flagged ``clipped``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from brakefiv.errors import ConfigError
from brakefiv.simulate.model import Friction

PARAMS = ("mu_s", "mu_k", "alpha", "beta")


def interpolate_friction(
    identified: dict[float, Friction], temps: np.ndarray, spaces: dict[str, str], extrapolation: str
) -> tuple[list[Friction], np.ndarray, np.ndarray]:
    """Friction parameters at ``temps`` [degC]; returns (frictions, extrapolated, clipped)."""
    if not identified:
        raise ConfigError("simulate.sweep: no identified temperatures to interpolate from")
    if extrapolation not in ("linear", "constant"):
        raise ConfigError(f"simulate.sweep.extrapolation: unknown method {extrapolation!r}")
    tk = np.array(sorted(identified))
    temps = np.asarray(temps, dtype=float)
    values: dict[str, np.ndarray] = {}
    for name in PARAMS:
        space = spaces.get(name, "linear")
        if space not in ("linear", "log"):
            raise ConfigError(f"simulate.sweep.space.{name}: unknown space {space!r}")
        y = np.array([getattr(identified[t], name) for t in tk], dtype=float)
        if space == "log":
            if np.any(y <= 0):
                raise ConfigError(f"simulate.sweep.space.{name}: 'log' needs positive values, got {y}")
            y = np.log(y)
        out = _interp1(tk, y, temps, extrapolation)
        values[name] = np.exp(out) if space == "log" else out
    extrap = (temps < tk[0] - 1e-9) | (temps > tk[-1] + 1e-9)
    frictions, clipped = [], np.zeros(temps.size, dtype=bool)
    for i in range(temps.size):
        knot = np.flatnonzero(np.abs(tk - temps[i]) < 1e-9)
        if extrapolation == "constant" and extrap[i]:
            knot = np.array([0 if temps[i] < tk[0] else tk.size - 1])
        if knot.size:  # identified temperature: the identified values, exactly
            frictions.append(identified[float(tk[knot[0]])])
            continue
        muk = max(values["mu_k"][i], 0.0)
        mus = max(values["mu_s"][i], muk)
        alpha = max(values["alpha"][i], 0.0)
        beta = max(values["beta"][i], 1e-6)
        clipped[i] = not np.allclose([mus, muk, alpha, beta], [values[n][i] for n in PARAMS])
        frictions.append(Friction(mu_s=float(mus), mu_k=float(muk), alpha=float(alpha), beta=float(beta)))
    return frictions, extrap, clipped


def _interp1(x: np.ndarray, y: np.ndarray, xi: np.ndarray, extrapolation: str) -> np.ndarray:
    if x.size == 1:
        return np.full(xi.shape, y[0])
    out = np.interp(xi, x, y)
    if extrapolation == "linear":
        lo = xi < x[0]
        hi = xi > x[-1]
        out[lo] = y[0] + (xi[lo] - x[0]) * (y[1] - y[0]) / (x[1] - x[0])
        out[hi] = y[-1] + (xi[hi] - x[-1]) * (y[-1] - y[-2]) / (x[-1] - x[-2])
    return out


def sweep_temperatures(cfg: dict[str, Any]) -> np.ndarray:
    """Temperature grid [degC] of the sweep from config {start, stop, step}."""
    start, stop, step = float(cfg["start"]), float(cfg["stop"]), float(cfg["step"])
    if step <= 0 or stop < start:
        raise ConfigError(f"simulate.sweep: need step > 0 and stop >= start, got {start}, {stop}, {step}")
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    return start + step * np.arange(n)
