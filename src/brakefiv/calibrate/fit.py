"""Fit of the pad mode, its structural damping and a forcing family to a stop's training runs.

Data (docs/calibration.md, "Fit"): the training runs' mean Welch PSD of ``acc_tangential``
over the band and their mean rms^2 per speed bin. The model (:mod:`brakefiv.calibrate.model`)
gives both from ``f_n``, ``zeta_s``, the forcing's shape, the normal-mode share ``w`` (and the
normal mode itself, started from the normal channel's estimate), the
measurement floor ``N_0`` and the speed laws, with the slope of the identified friction law.

* **Shape step**: ``f_n``, the shape parameters, ``w`` and ``N_0`` from the PSD's *shape*,
  the measured-energy-weighted mixture of the bins' spectra ``sum_b E_b PSD_b(f) / rms_b^2``
  (level free: the residual's mean is removed), on the Welch grid, each frequency weighted by
  one over the frequencies of its fractional-octave band (``psd_bands_per_octave``), so that
  every band counts once: neighbouring Welch bins share their window's leakage, and a smooth
  misfit would make hundreds of them err together, yet the peak keeps the grid's resolution.
* **Law step**: the speed laws from the bins' rms^2 (``L(v_b) int <|H_a|^2>_b Phi df + N_0 B``),
  through a soft-L1 loss beyond three times the residual scale, over the bins of ``rms_mask``:
  the calibration leaves out the bins where the mode self-excites (a limit cycle, which the
  linear response cannot give: :mod:`brakefiv.calibrate.condition`).
* **Damping**: ``zeta_s`` profiled on a log grid (the steps alternated twice at each point,
  warm-started along the grid), refined at the vertex of the parabola through the best point
  and its neighbours and finally jointly with every other parameter, for the
  joint Gaussian likelihood of the two sets of log residuals, ``n_1 ln s_1^2 + n_2 ln s_2^2``.

:func:`laplace` gives the parameters' covariance from the Jacobian of the stacked, scaled
residuals, and their sensitivity to the friction law's parameters.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from brakefiv.calibrate.forcing import (
    FAMILIES,
    LOG_LEVEL_BOUNDS,
    SHAPES,
    SPEED_EXPONENT_BOUNDS,
    Forcing,
    parse_family,
)
from brakefiv.calibrate.model import Mode, StopGeometry, combine, stop_gains
from brakefiv.errors import InputDataError
from brakefiv.laws import Friction

__all__ = [
    "SHARE_BOUNDS",
    "octave_groups",
    "band_mean",
    "StopData",
    "Layout",
    "FitResult",
    "rms",
    "Problem",
    "start_vector",
    "fit_at",
    "objective",
    "profile_fit",
    "joint",
    "binding",
    "stacked",
    "laplace",
]

#: bounds of the logit of the normal-mode share w [1] (w from 6e-6 to 1 - 6e-6; either end is a
#: physical limit, not a failed fit)
SHARE_BOUNDS = (-12.0, 12.0)


def octave_groups(
    f: np.ndarray, per_octave: float, fine_band: tuple[float, float] | None = None, refine: float = 1.0
) -> np.ndarray:
    """Index of the fractional-octave band (``per_octave`` bands per octave from the lowest
    frequency; ``refine`` times finer inside ``fine_band`` [Hz]) of every frequency of ``f``,
    renumbered 0..K-1 over the bands that hold a frequency."""
    f = np.asarray(f, dtype=float)
    oct_ = np.log2(f / float(f[0]))
    k = np.floor(per_octave * oct_).astype(np.int64) * int(round(refine * 4))
    if fine_band is not None and refine > 1.0:
        inside = (f >= fine_band[0]) & (f <= fine_band[1])
        k = np.where(inside, np.floor(per_octave * refine * oct_).astype(np.int64) * 4 + 1, k)
    _, idx = np.unique(k, return_inverse=True)
    return idx


def band_mean(x: np.ndarray, groups: np.ndarray) -> np.ndarray:
    """Mean of ``x`` (last axis) over each band of ``groups`` (:func:`octave_groups`)."""
    n = int(groups.max()) + 1
    m = np.zeros((groups.size, n))
    m[np.arange(groups.size), groups] = 1.0
    return (x @ m) / m.sum(axis=0)


@dataclass
class StopData:
    """What the fit sees of a set of training runs (one estimate's data)."""

    geom: StopGeometry
    f: np.ndarray  # Welch grid inside the band [Hz]
    df: float  # Welch bin width [Hz]
    window: str
    band: tuple[float, float]  # fit and forcing band [Hz]
    log_psd: np.ndarray  # ln of the runs' mean PSD on f
    rms2: np.ndarray  # (bins,) runs' mean rms^2 [m2 s-4] (NaN where no run has a window)
    energy: np.ndarray  # (bins,) sum over runs of rms^2 x windows (mixture weights)
    normal: tuple[float, float] | None  # (f_nn, zeta_n) of the normal mode: the normal channel's estimate
    groups: np.ndarray  # (nf,) fractional-octave band of each frequency of f
    fn_start: float
    zeta_start: float
    rho_start: float = 1e-2
    rms_mask: np.ndarray | None = None  # bins whose rms^2 the fit uses (None: every measured bin)
    weights: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        # each frequency weighs 1 / (frequencies of its band): every band counts once, yet the
        # mode's peak keeps the Welch grid's resolution
        counts = np.bincount(self.groups)
        self.weights = 1.0 / counts[self.groups]

    @property
    def speed_range(self) -> tuple[float, float] | None:
        """Lowest and highest bin centre [km/h] the RMS fit uses: the laws hold their values
        beyond them (no extrapolation into self-excited or unmeasured speeds)."""
        m = self.measured
        if not m.any():
            return None
        v = np.asarray(self.geom.v_bin, dtype=float)[m]
        return float(v.min()), float(v.max())

    @property
    def n_bands(self) -> int:
        return int(self.groups.max()) + 1

    @property
    def measured(self) -> np.ndarray:
        """Bins whose measured rms^2 the fit uses: measured, and in ``rms_mask``."""
        m = np.isfinite(self.rms2) & (self.rms2 > 0)
        return m if self.rms_mask is None else m & np.asarray(self.rms_mask, dtype=bool)


@dataclass(frozen=True)
class Layout:
    """The parameter vector of a family: ``[ln f_n, ln zeta_s | shape..., (logit w), (ln N_0) |
    laws...]``; :attr:`shape_idx` and :attr:`law_idx` index the two steps' parts."""

    family: str
    normal: bool
    band: tuple[float, float]
    zeta_bounds: tuple[float, float]

    @property
    def base(self) -> str:
        return parse_family(self.family)[0]

    @property
    def floor(self) -> bool:
        return parse_family(self.family)[1]

    @property
    def shape_kind(self) -> str:
        return FAMILIES[self.base][0]

    @property
    def law_kind(self) -> str:
        return FAMILIES[self.base][1]

    @property
    def names(self) -> list[str]:
        out = ["log_frequency", "log_structural_damping_ratio"]
        out += [f"shape.{n}" for n in SHAPES[self.shape_kind][0]]
        if self.normal:
            out += ["logit_normal_share", "log_normal_frequency_ratio", "log_normal_damping_ratio"]
        if self.floor:
            out.append("log_floor")
        if self.law_kind == "two":
            out += ["log_level_1", "speed_exponent_1", "log_level_2", "speed_exponent_2"]
        elif self.law_kind == "one":
            out += ["log_level_1", "speed_exponent_1"]
        else:
            out += ["log_level_1"]
        return out

    @property
    def size(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)

    @property
    def shape_idx(self) -> np.ndarray:
        """The shape step's parameters: f_n, shape, normal share, floor."""
        return np.array(
            [i for i, n in enumerate(self.names) if not n.startswith(("log_level", "speed_exp")) and i != 1]
        )

    @property
    def law_idx(self) -> np.ndarray:
        return np.array([i for i, n in enumerate(self.names) if n.startswith(("log_level", "speed_exp"))])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = [], []
        for n in self.names:
            if n == "log_frequency":
                a, b = math.log(self.band[0]), math.log(self.band[1])
            elif n == "log_structural_damping_ratio":
                a, b = math.log(self.zeta_bounds[0]), math.log(self.zeta_bounds[1])
            elif n.startswith("shape."):
                k = SHAPES[self.shape_kind][0].index(n[6:])
                a, b = SHAPES[self.shape_kind][1][k], SHAPES[self.shape_kind][2][k]
            elif n == "logit_normal_share":
                a, b = SHARE_BOUNDS
            elif n == "log_normal_frequency_ratio":  # f_nn / the normal channel's estimate
                a, b = math.log(0.8), math.log(1.25)
            elif n == "log_normal_damping_ratio":
                a, b = math.log(self.zeta_bounds[0]), math.log(self.zeta_bounds[1])
            elif n.startswith(("log_level", "log_floor")):
                a, b = LOG_LEVEL_BOUNDS
            else:
                a, b = SPEED_EXPONENT_BOUNDS
            lo.append(a)
            hi.append(b)
        return np.array(lo), np.array(hi)

    def bound_checked(self) -> list[int]:
        """Indices whose value at a bound fails the calibration: the damping ratio, the levels
        and the floor (the normal share's ends, 0 and 1, are physical limits; a speed exponent or
        a shape parameter at its bound is reported, not a failure: the laws are not extrapolated
        beyond the fitted speeds, :attr:`brakefiv.calibrate.forcing.Forcing.speed_range`)."""
        return [
            i
            for i, n in enumerate(self.names)
            if n in ("log_structural_damping_ratio", "log_floor") or n.startswith("log_level")
        ]

    def forcing(
        self,
        x: np.ndarray,
        normal: tuple[float, float] | None,
        v_ref: float,
        speed_range: tuple[float, float] | None = None,
    ) -> Forcing:
        nm = self.names
        fn = math.exp(x[0])
        shape = tuple(float(x[nm.index(f"shape.{n}")]) for n in SHAPES[self.shape_kind][0])
        imprint = None
        if self.normal and normal is not None:
            imprint = (
                float(normal[0]) * math.exp(x[nm.index("log_normal_frequency_ratio")]),
                math.exp(x[nm.index("log_normal_damping_ratio")]),
                1.0 / (1.0 + math.exp(-x[nm.index("logit_normal_share")])),
            )
        floor = math.exp(x[nm.index("log_floor")]) if self.floor else 0.0
        if self.law_kind == "two":
            laws = (
                (math.exp(x[nm.index("log_level_1")]), float(x[nm.index("speed_exponent_1")])),
                (math.exp(x[nm.index("log_level_2")]), float(x[nm.index("speed_exponent_2")])),
            )
        elif self.law_kind == "one":
            laws = ((math.exp(x[nm.index("log_level_1")]), float(x[nm.index("speed_exponent_1")])),)
        else:  # tied: a surface process with wavenumber spectrum k^-w: S ~ v^(w - 1) f^-w
            laws = ((math.exp(x[nm.index("log_level_1")]), float(x[nm.index("shape.exponent")]) - 1.0),)
        return Forcing(self.family, shape, laws, floor, fn, v_ref, self.band, imprint, speed_range)

    def mode(
        self,
        x: np.ndarray,
        friction: Friction,
        normal: tuple[float, float] | None,
        v_ref: float,
        speed_range: tuple[float, float] | None = None,
    ) -> Mode:
        return Mode(math.exp(x[0]), math.exp(x[1]), self.forcing(x, normal, v_ref, speed_range), friction)


@dataclass
class FitResult:
    """One fit: parameters, objective and its parts, the damping profile, the failure flags."""

    layout: Layout
    x: np.ndarray
    mode: Mode
    objective: float
    s_psd: float
    s_rms: float
    n_psd: int
    n_rms: int
    at_bound: list[str]
    profile: dict[str, list[float]] = field(default_factory=dict)


def rms(r: np.ndarray, n: float | None = None) -> float:
    """Root mean square of ``r`` (``sqrt(sum r^2 / n)``, n default its size; floored at 1e-6;
    1 for an empty array)."""
    r = np.asarray(r, dtype=float)
    if not r.size:
        return 1.0
    return max(float(np.sqrt(np.sum(r**2) / (r.size if n is None else n))), 1e-6)


class Problem:
    """The residuals of one data set under one family and friction law (:meth:`psd_residuals`,
    :meth:`rms_residuals`), with the response of the last shape evaluation cached."""

    def __init__(self, data: StopData, layout: Layout, friction: Friction) -> None:
        self.data, self.layout, self.friction = data, layout, friction
        self.slopes = data.geom.slopes(friction)
        self._gains: dict[tuple[float, float], Any] = {}
        if not (data.energy > 0).any():
            raise InputDataError("no speed bin with measured vibration energy inside the records")

    #: gains kept per ``(f_n, zeta_s)``: a finite-difference Jacobian steps ``f_n`` and then
    #: returns to the base point for the other parameters; with one cached key it recomputed
    #: the base point's gains after every step in ``f_n`` (the same numbers, twice the work)
    GAIN_CACHE = 4

    def response(self, x: np.ndarray) -> Any:
        """The response at ``x``; the gains are cached on ``(f_n, zeta_s)`` (the other
        parameters change only the forcing: a finite-difference Jacobian then costs one gain
        evaluation per step in ``f_n`` or ``zeta_s``), the last :attr:`GAIN_CACHE` of them."""
        d = self.data
        mode = self.layout.mode(x, self.friction, d.normal, d.geom.v_ref, d.speed_range)
        key = (float(x[0]), float(x[1]))
        g = self._gains.pop(key, None)
        if g is None:
            g = stop_gains(
                mode.frequency,
                mode.structural_damping_ratio,
                mode.coupling(d.geom),
                d.geom,
                self.slopes,
                d.f,
                d.df,
                d.band,
                d.window,
            )
        self._gains[key] = g  # most recent last
        while len(self._gains) > self.GAIN_CACHE:
            self._gains.pop(next(iter(self._gains)))
        return combine(g, mode.forcing, d.geom, d.f, d.band)

    def psd_residuals(self, x: np.ndarray, resp: Any | None = None) -> np.ndarray:
        d = self.data
        resp = self.response(x) if resp is None else resp
        use = (d.energy > 0) & np.isfinite(resp.rms2) & (resp.rms2 > 0)
        mix = (d.energy[use] / resp.rms2[use]) @ resp.psd_bins[use]
        r = np.log(np.maximum(mix, 1e-300)) - d.log_psd
        r = r - np.sum(d.weights * r) / d.n_bands
        return r * np.sqrt(d.weights)

    def rms_residuals(self, x: np.ndarray, resp: Any) -> np.ndarray:
        """ln(model / measured) rms^2 of the measured bins, from a response's gain integrals
        (the laws and floor of ``x``: no new response needed)."""
        d = self.data
        forcing = self.layout.forcing(x, d.normal, d.geom.v_ref, d.speed_range)
        model = forcing.law(d.geom.v_bin) * resp.gain_integral + forcing.floor * (d.band[1] - d.band[0])
        m = d.measured
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.log(np.maximum(model[m], 1e-300)) - np.log(d.rms2[m])
        return np.where(np.isfinite(r), r, 30.0)


def start_vector(problem: Problem) -> np.ndarray:
    """Start of a fit: the single-SDOF mode, mid-range shape, levels from the RMS."""
    d, lay = problem.data, problem.layout
    lo, hi = lay.bounds()
    x = np.zeros(lay.size)
    nm = lay.names
    x[0] = math.log(d.fn_start)
    x[1] = math.log(np.clip(d.zeta_start, *lay.zeta_bounds))
    if lay.shape_kind == "power":
        x[nm.index("shape.exponent")] = 1.0 if lay.law_kind == "tied" else 0.0
    else:
        x[nm.index("shape.log_corner_low")] = math.log(d.band[0])
        x[nm.index("shape.log_corner_high")] = math.log(d.band[1])
        x[nm.index("shape.rolloff")] = 2.0
    if lay.normal:
        w = float(np.clip(d.rho_start / (1.0 + d.rho_start), 1e-4, 1.0 - 1e-4))
        x[nm.index("logit_normal_share")] = math.log(w / (1.0 - w))
        x[nm.index("log_normal_damping_ratio")] = math.log(np.clip(d.normal[1], *lay.zeta_bounds))
    if lay.floor:
        x[nm.index("log_floor")] = float(np.min(d.log_psd)) + math.log(0.1)
    if lay.law_kind == "two":
        x[nm.index("speed_exponent_1")] = 1.0
        x[nm.index("speed_exponent_2")] = -1.0
        x[nm.index("log_level_2")] = math.log(0.1)
    x = np.clip(x, lo + 1e-9, hi - 1e-9)
    resp = problem.response(x)
    r = problem.rms_residuals(x, resp)
    off = -float(np.median(r)) if r.size else 0.0
    for i, n in enumerate(nm):
        if n.startswith("log_level"):
            x[i] += off
    return np.clip(x, lo + 1e-9, hi - 1e-9)


def _lsq(
    fun: Any, x0: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_nfev: int, loss: str = "linear"
) -> np.ndarray:
    from scipy.optimize import least_squares

    sol = least_squares(
        fun,
        np.clip(x0, lo + 1e-12, hi - 1e-12),
        bounds=(lo, hi),
        method="trf",
        x_scale="jac",
        loss=loss,
        f_scale=3.0,
        max_nfev=max_nfev,
    )
    return sol.x


def fit_at(
    problem: Problem, x0: np.ndarray, passes: int = 2, max_nfev: int = 40
) -> tuple[np.ndarray, float, float, Any]:
    """The shape and law steps alternated ``passes`` times at the damping of ``x0``: (x, s_psd,
    s_rms, response)."""
    lay = problem.layout
    lo, hi = lay.bounds()
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    si, li = lay.shape_idx, lay.law_idx
    resp = problem.response(x)
    for _ in range(passes):

        def shape_res(xs: np.ndarray) -> np.ndarray:
            y = x.copy()
            y[si] = xs
            return problem.psd_residuals(y)

        x[si] = _lsq(shape_res, x[si], lo[si], hi[si], max_nfev)
        resp = problem.response(x)
        scale = rms(problem.rms_residuals(x, resp))

        def law_res(xl: np.ndarray, scale: float = scale, resp: Any = resp) -> np.ndarray:
            y = x.copy()
            y[li] = xl
            return problem.rms_residuals(y, resp) / scale

        x[li] = _lsq(law_res, x[li], lo[li], hi[li], 4 * max_nfev, loss="soft_l1")
    return (
        x,
        rms(problem.psd_residuals(x, resp), problem.data.n_bands),
        rms(problem.rms_residuals(x, resp)),
        resp,
    )


def objective(problem: Problem, s_psd: float, s_rms: float) -> float:
    d = problem.data
    return float(d.n_bands * math.log(s_psd**2) + int(d.measured.sum()) * math.log(s_rms**2))


def profile_fit(problem: Problem, grid: Sequence[float], x0: np.ndarray | None = None) -> FitResult:
    """Central fit of a family: ``zeta_s`` profiled on ``grid`` (the steps at each point,
    warm-started along the grid; extended by its spacing while the minimum is at an end),
    refined at the vertex of the parabola through the best point and its neighbours, then
    every parameter together (:func:`joint`)."""
    lay = problem.layout
    lo, hi = lay.bounds()
    x = start_vector(problem) if x0 is None else np.asarray(x0, dtype=float).copy()
    lg = np.clip(np.log(np.asarray(grid, dtype=float)), lo[1], hi[1])
    prof, xs = [], []
    for z in lg:
        x[1] = z
        x, s1, s2, _ = fit_at(problem, x)
        prof.append(objective(problem, s1, s2))
        xs.append(x.copy())
    # a minimum at an end of the grid: the grid is extended by its spacing until it is inside
    step = float(lg[1] - lg[0]) if lg.size > 1 else math.log(1.5)
    for _ in range(8):
        i = int(np.argmin(prof))
        if 0 < i < lg.size - 1:
            break
        z = lg[0] - step if i == 0 else lg[-1] + step
        if not lo[1] <= z <= hi[1]:
            break
        y = xs[i].copy()
        y[1] = z
        y, s1, s2, _ = fit_at(problem, y)
        if i == 0:
            lg, prof, xs = np.concatenate([[z], lg]), [objective(problem, s1, s2), *prof], [y, *xs]
        else:
            lg, prof, xs = np.concatenate([lg, [z]]), [*prof, objective(problem, s1, s2)], [*xs, y]
    i = int(np.argmin(prof))
    best_x, best = xs[i], prof[i]
    if 0 < i < lg.size - 1:
        # the vertex of the parabola through the best point and its neighbours (log zeta)
        y0, y1, y2 = prof[i - 1], prof[i], prof[i + 1]
        den = y0 - 2.0 * y1 + y2
        if den > 0:
            h = lg[i + 1] - lg[i]
            z = float(np.clip(lg[i] + 0.5 * h * (y0 - y2) / den, lg[i - 1], lg[i + 1]))
            y = best_x.copy()
            y[1] = z
            y, s1, s2, _ = fit_at(problem, y)
            if objective(problem, s1, s2) < best:
                best_x = y
    x, s1, s2, _ = fit_at(problem, best_x)
    x, s1, s2 = joint(problem, x, s1, s2)
    return FitResult(
        layout=lay,
        x=x,
        mode=lay.mode(
            x, problem.friction, problem.data.normal, problem.data.geom.v_ref, problem.data.speed_range
        ),
        objective=objective(problem, s1, s2),
        s_psd=s1,
        s_rms=s2,
        n_psd=problem.data.n_bands,
        n_rms=int(problem.data.measured.sum()),
        at_bound=binding(lay, x),
        profile={"grid": [float(math.exp(z)) for z in lg], "objective": [float(v) for v in prof]},
    )


def joint(
    problem: Problem, x0: np.ndarray, s1: float, s2: float, max_nfev: int = 60
) -> tuple[np.ndarray, float, float]:
    """Every parameter refined together from ``x0`` (the profile's best point: the alternated
    steps at a fixed damping stop short of the joint optimum), the residuals scaled by that
    point's ``s_1``, ``s_2`` (soft-L1 beyond three of them); kept if the objective improves.
    Returns (x, s_psd, s_rms)."""
    lay = problem.layout
    lo, hi = lay.bounds()
    x = _lsq(lambda y: stacked(problem, y, s1, s2), x0, lo, hi, max_nfev, loss="soft_l1")
    resp = problem.response(x)
    n1, n2 = rms(problem.psd_residuals(x, resp), problem.data.n_bands), rms(problem.rms_residuals(x, resp))
    if objective(problem, n1, n2) < objective(problem, s1, s2):
        return x, n1, n2
    return np.asarray(x0, dtype=float), s1, s2


def binding(layout: Layout, x: np.ndarray, rtol: float = 1e-3) -> list[str]:
    """Names of the damping ratio, levels and floor within ``rtol`` of the bound
    width of a bound (a calibration whose fit needs them there has failed)."""
    lo, hi = layout.bounds()
    out = []
    for i in layout.bound_checked():
        tol = rtol * (hi[i] - lo[i])
        if x[i] - lo[i] <= tol or hi[i] - x[i] <= tol:
            out.append(layout.names[i])
    return out


def stacked(problem: Problem, x: np.ndarray, s_psd: float, s_rms: float) -> np.ndarray:
    """The scaled residual vector ``[r_1 / s_1, r_2 / s_2]`` whose sum of squares the fit's
    objective linearises (at fixed scales)."""
    resp = problem.response(x)
    return np.concatenate([problem.psd_residuals(x, resp) / s_psd, problem.rms_residuals(x, resp) / s_rms])


def laplace(
    data: StopData,
    fitted: FitResult,
    friction: Friction,
    friction_step: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Covariance of the fitted parameters and their sensitivity to the friction law.

    With ``J_v`` the Jacobian of :func:`stacked` in the model's parameters and ``J_f`` in the
    friction law's: ``cov = (J_v^T J_v)^-1`` (the residuals are scaled to unit variance) and
    ``sensitivity = -(J_v^T J_v)^-1 J_v^T J_f`` (how the optimum moves when the law moves:
    ``x(theta_f) ~ x + sensitivity (theta_f - theta_f0)``). Forward differences, steps
    1e-4 in the log parameters and ``friction_step`` (default 1e-4 x max(|theta_f|, 1e-3)). A
    parameter at a bound is held there (zero rows).
    """
    lay = fitted.layout
    prob = Problem(data, lay, friction)
    r0 = stacked(prob, fitted.x, fitted.s_psd, fitted.s_rms)
    lo, hi = lay.bounds()
    # a parameter at a bound is held there: the curvature says nothing about the other side
    tol = 1e-3 * (hi - lo)
    free = np.flatnonzero((fitted.x - lo > tol) & (hi - fitted.x > tol))
    jv = np.zeros((r0.size, lay.size))
    for i in free:
        y = fitted.x.copy()
        h = 1e-4 * max(1.0, abs(y[i]))
        if y[i] + h > hi[i]:
            h = -h
        y[i] += h
        jv[:, i] = (stacked(prob, y, fitted.s_psd, fitted.s_rms) - r0) / h
    theta = friction.theta
    step = 1e-4 * np.maximum(np.abs(theta), 1e-3) if friction_step is None else np.asarray(friction_step)
    jf = np.empty((r0.size, theta.size))
    for k in range(theta.size):
        th = theta.copy()
        th[k] += step[k]
        fk = Friction(friction.law, tuple(float(v) for v in th), friction.quantity, friction.velocity)
        jf[:, k] = (stacked(Problem(data, lay, fk), fitted.x, fitted.s_psd, fitted.s_rms) - r0) / step[k]
    cov = np.zeros((lay.size, lay.size))
    sens = np.zeros((lay.size, theta.size))
    if free.size:
        a = jv[:, free].T @ jv[:, free]
        c = np.linalg.pinv(a)
        cov[np.ix_(free, free)] = c
        sens[free] = -c @ (jv[:, free].T @ jf)
    return {"covariance": cov, "sensitivity": sens, "jacobian": jv}
