"""Friction parameters between and beyond the identified temperatures.

Each parameter of the identified law (:class:`brakefiv.laws.Friction`, any law of the
registry, the same law at every identified temperature) is interpolated piecewise linearly
in ambient temperature between the identified temperatures, in the space chosen per
parameter in config (``simulate.sweep.space``): ``linear`` (the value) or ``log`` (its
logarithm, i.e. geometric interpolation; keeps positive parameters positive). A parameter
the config does not name takes the default of its kind (:data:`DEFAULT_SPACE`: levels and
viscous coefficients linear, inverse speeds and speeds log, shape exponents linear); config
names of other laws' parameters are ignored. Beyond the identified range the method is
``extrapolation: linear`` (continue the end segment's line) or ``constant`` (hold the
nearest identified value); every such temperature is flagged ``extrapolated``. Results are
then clipped to the law's physical bounds (:meth:`brakefiv.laws.FrictionLaw.clip`; for
eq. (1): mu_k >= 0, mu_s >= mu_k, alpha >= 0, beta > 0), and a clipped point is flagged
``clipped``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction

__all__ = ["DEFAULT_SPACE", "interpolate_friction", "parameter_spaces", "sweep_temperatures"]

#: interpolation space of a parameter the config does not name, by its kind (brakefiv.laws.KINDS)
DEFAULT_SPACE = {
    "level": "linear",
    "viscous": "linear",
    "inv_speed": "log",
    "speed": "log",
    "shape": "linear",
}


def parameter_spaces(friction: Friction, spaces: Mapping[str, str]) -> dict[str, str]:
    """Interpolation space of each parameter of ``friction``'s law (argument order).

    Parameters
    ----------
    friction
        A law with its values (only the law is used).
    spaces
        ``simulate.sweep.space``: ``{parameter: "linear" | "log"}``; a missing parameter takes
        :data:`DEFAULT_SPACE` of its kind, names of other laws' parameters are ignored.

    Returns
    -------
    dict
        ``{parameter: space}`` for every parameter of the law.

    Raises
    ------
    ConfigError
        An unknown space, naming ``simulate.sweep.space.<parameter>``.
    """
    out = {}
    for p in friction.law.params:
        space = spaces.get(p.name, DEFAULT_SPACE[p.kind])
        if space not in ("linear", "log"):
            raise ConfigError(f"simulate.sweep.space.{p.name}: unknown space {space!r}")
        out[p.name] = space
    return out


def interpolate_friction(
    identified: dict[float, Friction], temps: np.ndarray, spaces: Mapping[str, str], extrapolation: str
) -> tuple[list[Friction], np.ndarray, np.ndarray]:
    """The identified law's parameters at ``temps`` [degC].

    Parameters
    ----------
    identified
        Temperature [degC] -> identified law with its values (one law at every temperature).
    temps
        Temperatures of the sweep [degC].
    spaces
        ``simulate.sweep.space`` (:func:`parameter_spaces`).
    extrapolation
        ``"linear"`` or ``"constant"`` beyond the identified temperatures.

    Returns
    -------
    (frictions, extrapolated, clipped)
        One :class:`~brakefiv.laws.Friction` per temperature (an identified temperature gets its
        identified law exactly), and two boolean flags per temperature.

    Raises
    ------
    ConfigError
        No identified temperature, an unknown method or space, a ``log`` space for a
        non-positive value, or different laws (or units) at different temperatures.
    """
    if not identified:
        raise ConfigError("simulate.sweep: no identified temperatures to interpolate from")
    if extrapolation not in ("linear", "constant"):
        raise ConfigError(f"simulate.sweep.extrapolation: unknown method {extrapolation!r}")
    tk = np.array(sorted(identified))
    first = identified[float(tk[0])]
    kinds = {(f.name, f.quantity, f.velocity) for f in identified.values()}
    if len(kinds) > 1:
        found = {float(t): f"{f.name} ({f.quantity}, {f.velocity})" for t, f in sorted(identified.items())}
        raise ConfigError(
            f"simulate.sweep: the identified laws differ between temperatures ({found}); the sweep "
            "interpolates the parameters of one law: identify every temperature with the same "
            "identify.model"
        )
    law = first.law
    space = parameter_spaces(first, spaces)
    temps = np.asarray(temps, dtype=float)
    values: dict[str, np.ndarray] = {}
    for name in law.names:
        y = np.array([identified[t][name] for t in tk], dtype=float)
        if space[name] == "log":
            if np.any(y <= 0):
                raise ConfigError(f"simulate.sweep.space.{name}: 'log' needs positive values, got {y}")
            y = np.log(y)
        out = _interp1(tk, y, temps, extrapolation)
        values[name] = np.exp(out) if space[name] == "log" else out
    extrap = (temps < tk[0] - 1e-9) | (temps > tk[-1] + 1e-9)
    frictions, clipped = [], np.zeros(temps.size, dtype=bool)
    for i in range(temps.size):
        knot = np.flatnonzero(np.abs(tk - temps[i]) < 1e-9)
        if extrapolation == "constant" and extrap[i]:
            knot = np.array([0 if temps[i] < tk[0] else tk.size - 1])
        if knot.size:  # identified temperature: the identified values, exactly
            frictions.append(identified[float(tk[knot[0]])])
            continue
        raw = [float(values[n][i]) for n in law.names]
        vals = law.clip(raw)
        clipped[i] = not np.allclose(vals, raw)
        frictions.append(Friction(law, vals, first.quantity, first.velocity))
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


def sweep_temperatures(cfg: Mapping[str, float]) -> np.ndarray:
    """Temperature grid [degC] of the sweep from config {start, stop, step}."""
    start, stop, step = float(cfg["start"]), float(cfg["stop"]), float(cfg["step"])
    if step <= 0 or stop < start:
        raise ConfigError(f"simulate.sweep: need step > 0 and stop >= start, got {start}, {stop}, {step}")
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    return start + step * np.arange(n)
