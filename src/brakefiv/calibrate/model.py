"""The calibrated pad mode over a stop and at constant speed: linear response with the friction
feedback (docs/calibration.md, "Model").

Linearising paper A's pad equation (Wang et al. 2026, eq. 6a: ``m z'' + c1 z' + k1 z =
F_b mu(v_r)``, ``v_r = omega r - z'``) about steady sliding gives the pad an extra damping
``F_b mu'(v_r)``, so at vehicle speed ``v`` the mode's effective damping ratio is::

    zeta_eff(v) = zeta_s + F_b mu'(v_r(v)) / (2 m w_n)

with ``zeta_s`` the structural damping ratio, ``mu'`` the slope of the identified friction
law (any law of :mod:`brakefiv.laws`, through :meth:`brakefiv.laws.Friction.slope`) and
``m`` the pad mass of the model (config ``simulate.rig.pad_mass``: the accelerometer data fix
``w_n``, ``zeta`` and the force per unit mass, not the mass). ``zeta_eff < 0`` is a
self-excited mode (a limit cycle the linear response cannot give: the time-domain model
does, :mod:`brakefiv.simulate.calibrated`).

A speed bin of a stop is the mean over ``speed_subdivisions`` speeds spread over it (the
slope changes sign within the lowest bin), its damping floored at the build-up limit
``1 / (2 w_n T_b)`` (``T_b`` the time a stop spends in the bin: the stationary variance
grows as ``1 / zeta`` only if the mode has ``1 / (2 zeta w_n)`` to build it up); a drag of
duration ``T`` likewise at ``1 / (2 w_n T)``. Per bin ``b``::

    PSD_b(f)  = <|H_a(f; zeta_eff)|^2>_b S_u(f, v_b) + N_0           (expected Welch PSD)
    rms_b^2   = int_band <|H_a|^2>_b S_u(f, v_b) df + N_0 (f_hi - f_lo)
    PSD_stop  = sum_b tau_b PSD_b        (tau_b the fraction of the stop spent in bin b)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from brakefiv.calibrate.forcing import Forcing
from brakefiv.calibrate.spectra import fine_grid, sdof_gain, trapezoid_weights, welch_gain
from brakefiv.laws import Friction
from brakefiv.units import sliding_speed

__all__ = [
    "StopGeometry",
    "sub_speeds",
    "build_up_floor",
    "Mode",
    "Response",
    "Gains",
    "stop_gains",
    "combine",
    "stop_response",
    "stop_psd",
    "drag_response",
]


@dataclass
class StopGeometry:
    """The speed bins of a stop condition and the rig numbers the model needs.

    ``v_sub`` (bins, speeds) [km/h]: the speeds each bin's response is averaged over (NaN for
    bins the records do not reach); ``bin_time`` [s]: time per run in each bin; ``tau`` [1]:
    fraction of the analysed record in each bin; ``v_bin`` [km/h] the bin centres.
    """

    v_bin: np.ndarray
    v_sub: np.ndarray
    bin_time: np.ndarray
    tau: np.ndarray
    friction_radius: float
    wheel_radius: float
    clamp_force: float
    mass: float
    v_ref: float

    @property
    def vr_sub(self) -> np.ndarray:
        """Sliding speeds [m s-1] of ``v_sub``."""
        return sliding_speed(self.v_sub, self.friction_radius, self.wheel_radius)

    def slopes(self, friction: Friction) -> np.ndarray:
        """``d mu / d v_r`` [s m-1] at ``v_sub`` (NaN where ``v_sub`` is)."""
        vr = self.vr_sub
        out = np.full(vr.shape, np.nan)
        ok = np.isfinite(vr)
        out[ok] = friction.slope(vr[ok])
        return out

    def slope_at(self, friction: Friction, v_kmh: float) -> float:
        return float(
            friction.slope(sliding_speed(np.array([v_kmh]), self.friction_radius, self.wheel_radius))[0]
        )


def sub_speeds(lower: np.ndarray, upper: np.ndarray, span: tuple[float, float], n: int) -> np.ndarray:
    """``n`` speeds spread evenly over each bin ``[lower, upper]`` [km/h] clipped to the speeds
    the records cover (``span``), shape (bins, n); NaN for bins outside ``span``."""
    lo = np.maximum(np.asarray(lower, dtype=float), span[0])
    hi = np.minimum(np.asarray(upper, dtype=float), span[1])
    frac = (np.arange(n) + 0.5) / n
    v = lo[:, None] + frac[None, :] * (hi - lo)[:, None]
    inside = (hi > lo) | ((hi == lo) & (lo >= span[0]) & (lo <= span[1]))
    return np.where(inside[:, None], v, np.nan)


def build_up_floor(wn: float, time: np.ndarray) -> np.ndarray:
    """``1 / (2 w_n T)`` [1]: the lowest damping ratio a response of duration ``T`` [s] shows
    (0 where T <= 0)."""
    t = np.asarray(time, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(t > 0, 1.0 / (2.0 * wn * np.where(t > 0, t, 1.0)), 0.0)


@dataclass
class Mode:
    """The pad tangential mode and its forcing: one parameter set of the calibration (a draw)."""

    frequency: float  # f_n [Hz]
    structural_damping_ratio: float  # zeta_s [1]
    forcing: Forcing
    friction: Friction
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def wn(self) -> float:
        return 2.0 * math.pi * self.frequency

    def coupling(self, geom: StopGeometry) -> float:
        """``F_b / (2 m w_n)`` [m s-1]: effective damping ratio per unit friction slope."""
        return geom.clamp_force / (2.0 * geom.mass * self.wn)

    def zeta_eff(self, geom: StopGeometry, slopes: np.ndarray) -> np.ndarray:
        return self.structural_damping_ratio + self.coupling(geom) * slopes


@dataclass
class Response:
    """Linear response of the mode over a stop's bins: per-bin rms^2 [m2 s-4], the bins' mean
    Welch gains on ``f`` and damping, and the stop's mixture PSD helpers."""

    rms2: np.ndarray  # (bins,) predicted rms^2 (NaN for bins without speeds)
    psd_bins: np.ndarray  # (bins, nf) expected Welch PSD of each bin [m2 s-4 Hz-1]
    zeta_min: np.ndarray  # (bins,) smallest effective damping ratio within the bin (unfloored)
    zeta: np.ndarray  # (bins, speeds) floored effective damping ratios
    gain_integral: np.ndarray  # (bins,) int <|H_a|^2>_b Phi df [Hz]: rms^2 per unit law
    law: np.ndarray  # (bins,) L(v_b) [m2 s-4 Hz-1]


def _zeta_table(
    zr: np.ndarray, ratio: float = 1.04, max_points: int = 400
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A log grid of damping ratios spanning ``zr`` (neighbours ``ratio`` apart) and, for each
    value of ``zr``, its left grid index and linear weight in ``log zeta``."""
    lo, hi = float(np.min(zr)), float(np.max(zr))
    n = int(min(max(math.ceil(math.log(max(hi / lo, 1.0)) / math.log(ratio)) + 1, 2), max_points))
    grid = np.geomspace(lo, max(hi, lo * (1.0 + 1e-9)), n)
    lg = np.log(grid)
    j = np.clip(np.searchsorted(lg, np.log(zr)) - 1, 0, n - 2)
    a = np.clip((np.log(zr) - lg[j]) / (lg[j + 1] - lg[j]), 0.0, 1.0)
    return grid, j, a


@dataclass
class Gains:
    """The mode's gains over a stop's bins, for one ``f_n``, ``zeta_s`` and friction slope (what
    does not depend on the forcing: :func:`stop_gains`)."""

    zeta_min: np.ndarray  # (bins,) unfloored smallest effective damping ratio
    zeta: np.ndarray  # (bins, speeds) floored
    has: np.ndarray  # (bins,) bins with speeds
    fine: np.ndarray  # integration grid [Hz]
    w_fine: np.ndarray  # its trapezoid weights
    gain_fine: np.ndarray  # (bins, fine) bin-mean |H_a|^2
    gain_welch: np.ndarray  # (bins, f) bin-mean expected Welch gain


def stop_gains(
    fn: float,
    zeta_s: float,
    coupling: float,
    geom: StopGeometry,
    slopes: np.ndarray,
    f: np.ndarray,
    df: float,
    band: tuple[float, float],
    window: str = "hann",
) -> Gains:
    """The bins' mean gains (module docstring): the sub-speeds' gains interpolated (linearly in
    ``log zeta``, grid points 12 % apart) from a table over the damping ratios that occur."""
    wn = 2.0 * math.pi * fn
    z_raw = zeta_s + coupling * slopes
    floor = build_up_floor(wn, geom.bin_time)
    z = np.maximum(z_raw, np.maximum(floor, 1e-7)[:, None])
    valid = np.isfinite(z)
    nb = z.shape[0]
    counts = valid.sum(axis=1)
    has = counts > 0
    with np.errstate(invalid="ignore"):
        zmin = np.where(has, np.nanmin(np.where(valid, z_raw, np.inf), axis=1), np.nan)
    if not has.any():
        fine = np.asarray(band, dtype=float)
        return Gains(
            zmin,
            np.where(valid, z, np.nan),
            has,
            fine,
            trapezoid_weights(fine),
            np.zeros((nb, 2)),
            np.zeros((nb, f.size)),
        )
    rows_b, _ = np.nonzero(valid)
    zr = z[valid]
    grid, j, a = _zeta_table(zr)
    # per bin, weights of the table's damping values (the mean over the bin's speeds)
    wts = np.zeros((nb, grid.size))
    np.add.at(wts, (rows_b, j), (1.0 - a) / counts[rows_b])
    np.add.at(wts, (rows_b, j + 1), a / counts[rows_b])
    fine = fine_grid(band, fn, f, float(grid[0]))
    gain_fine = wts @ sdof_gain(fine[None, :], fn, grid[:, None])
    gain_welch = wts @ welch_gain(f, fn, grid, df, window)
    return Gains(zmin, np.where(valid, z, np.nan), has, fine, trapezoid_weights(fine), gain_fine, gain_welch)


def combine(
    g: Gains, forcing: Forcing, geom: StopGeometry, f: np.ndarray, band: tuple[float, float]
) -> Response:
    """The response of the gains ``g`` to ``forcing``."""
    gi = g.gain_fine @ (forcing.shape(g.fine) * g.w_fine)
    law = forcing.law(geom.v_bin)
    n0 = forcing.floor
    rms2 = np.where(g.has, law * gi + n0 * (band[1] - band[0]), np.nan)
    psd = np.where(g.has[:, None], law[:, None] * g.gain_welch * forcing.shape(f)[None, :] + n0, np.nan)
    return Response(rms2, psd, g.zeta_min, g.zeta, np.where(g.has, gi, np.nan), law)


def stop_response(
    mode: Mode,
    geom: StopGeometry,
    f: np.ndarray,
    df: float,
    band: tuple[float, float],
    slopes: np.ndarray | None = None,
    window: str = "hann",
) -> Response:
    """The model's response over the stop's bins (module docstring); ``f`` the Welch grid [Hz]
    on which the bins' PSDs are returned, ``df`` [Hz] its bin width, ``band`` [Hz] of the RMS
    integral (:func:`stop_gains`, then :func:`combine`)."""
    if slopes is None:
        slopes = geom.slopes(mode.friction)
    g = stop_gains(
        mode.frequency, mode.structural_damping_ratio, mode.coupling(geom), geom, slopes, f, df, band, window
    )
    return combine(g, mode.forcing, geom, f, band)


def stop_psd(resp: Response, tau: np.ndarray) -> np.ndarray:
    """The stop's expected Welch PSD [m2 s-4 Hz-1]: ``sum_b tau_b PSD_b``."""
    ok = np.isfinite(resp.rms2)
    return np.sum(np.asarray(tau)[ok, None] * resp.psd_bins[ok], axis=0)


def drag_response(
    mode: Mode,
    geom: StopGeometry,
    v_kmh: float,
    duration: float,
    f: np.ndarray,
    df: float,
    band: tuple[float, float],
    window: str = "hann",
) -> dict[str, Any]:
    """Linear response at constant speed ``v_kmh`` over a record of ``duration`` [s]:
    ``zeta_eff`` (unfloored; < 0: self-excited), rms^2 [m2 s-4] and expected Welch PSD on
    ``f`` (with the damping floored at ``1 / (2 w_n T)``)."""
    slope = geom.slope_at(mode.friction, v_kmh)
    z_raw = mode.structural_damping_ratio + mode.coupling(geom) * slope
    z = max(z_raw, float(build_up_floor(mode.wn, np.array([duration]))[0]))
    fine = fine_grid(band, mode.frequency, f, z)
    s_f = mode.forcing.psd(fine, v_kmh)
    n0 = mode.forcing.floor
    rms2 = float(np.sum(sdof_gain(fine, mode.frequency, z) * s_f * trapezoid_weights(fine))) + n0 * (
        band[1] - band[0]
    )
    psd = welch_gain(f, mode.frequency, np.array([z]), df, window)[0] * mode.forcing.psd(f, v_kmh) + n0
    return {"zeta_eff": float(z_raw), "zeta": z, "rms2": rms2, "psd": psd, "slope": slope}
