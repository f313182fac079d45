"""The friction-law registry: one definition of each law, one argument order.

Every consumer (virtual rig, identification, brake model, diagnosis, CLI) takes the
laws from here. A law is a :class:`FrictionLaw`: its parameters (name, kind, units
for friction-coefficient data and for force data), a vectorised numpy evaluator, a
scalar ``math`` evaluator that numba compiles for the kernels, its slope
``d y / d v`` and data-derived default bounds and starts.

Argument order is always ``(v, *params)`` with the parameters in the law's
``params`` order; for paper A's eq. (1) that is ``(v, mu_k, mu_s, alpha, beta)``
(the paper's order). ``v`` is the sliding speed [m/s]; ``y`` is a friction
coefficient [1] ("mu scale") or a friction force [N] ("force scale"): the level
parameters then carry the unit of ``y``, a viscous coefficient that of ``y`` per
m/s (s/m for mu, N s/m for force).

Laws
----
``stribeck``
    Wang et al. (2026) eq. (1): ``(mu_k + (mu_s - mu_k) exp(-alpha |v|)) tanh(beta v)``.
``stribeck_viscous``
    eq. (1) plus a viscous term ``sigma v``.
``coulomb_viscous``
    ``F_c sgn(v) + F_v v``.
``armstrong``
    the exponential Stribeck map of Armstrong-Helouvry (1991):
    ``(F_c + (F_s - F_c) exp(-|v / v_s|^delta)) sgn(v) + F_v v``.
``coulomb_viscous_asym``
    Coulomb plus viscous with separate parameters for ``v > 0`` and ``v < 0``
    (``F_c_pos, F_v_pos, F_c_neg, F_v_neg``; ``F_c_neg`` is the magnitude, the
    force at ``v < 0`` is ``-F_c_neg + F_v_neg v``).

Floating-point operation order of eq. (1) is the one every former copy used, so
moving to the registry changes no result bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.errors import ConfigError

__all__ = [
    "LAWS",
    "KINDS",
    "FrictionLaw",
    "Param",
    "data_scale",
    "get_law",
    "kernel_slots",
    "stribeck",
    "stribeck_jit",
    "stribeck_scalar",
    "stribeck_slope",
]

Array = NDArray[np.float64]

#: parameter kinds and how their scale follows the data (``Y`` = level of y, ``V`` = speed scale)
KINDS = {
    "level": "unit of y (1 or N); scale Y",
    "viscous": "unit of y per m/s (s/m or N s/m); scale Y / V",
    "inv_speed": "s/m; scale 1 / V",
    "speed": "m/s; scale V",
    "shape": "dimensionless exponent",
}


# ------------------------------------------------------------------ eq. (1) in its three forms
def stribeck(v: ArrayLike, mu_k: ArrayLike, mu_s: ArrayLike, alpha: ArrayLike, beta: ArrayLike) -> Array:
    """Paper A eq. (1) (Wang et al. 2026) in numpy; parameters broadcast against ``v``.

    Parameters
    ----------
    v
        sliding speed [m s-1].
    mu_k, mu_s
        kinetic and static level [1] (or [N] for force data).
    alpha
        decay rate of the Stribeck hump [s m-1].
    beta
        steepness of the ``tanh`` regularisation at ``v = 0`` [s m-1].

    Returns
    -------
    ``(mu_k + (mu_s - mu_k) exp(-alpha |v|)) tanh(beta v)``, float64.
    """
    v = np.asarray(v, dtype=float)
    return (mu_k + (mu_s - mu_k) * np.exp(-alpha * np.abs(v))) * np.tanh(beta * v)


def stribeck_scalar(v: float, mu_k: float, mu_s: float, alpha: float, beta: float) -> float:
    """Scalar eq. (1) with :mod:`math` (the body numba compiles into the kernels)."""
    return (mu_k + (mu_s - mu_k) * math.exp(-alpha * abs(v))) * math.tanh(beta * v)


def stribeck_slope(v: ArrayLike, mu_k: float, mu_s: float, alpha: float, beta: float) -> Array:
    """``d mu / d v`` [s m-1] of :func:`stribeck` (the linearisation of the brake model)."""
    v = np.asarray(v, dtype=float)
    e = np.exp(-alpha * np.abs(v))
    g = mu_k + (mu_s - mu_k) * e
    dg = -alpha * (mu_s - mu_k) * e * np.sign(v)
    th = np.tanh(beta * v)
    return dg * th + g * beta * (1.0 - th * th)


try:  # numba is in the locked environment
    import numba

    stribeck_jit = numba.njit(cache=True)(stribeck_scalar)
    """:func:`stribeck_scalar` compiled by numba (callable from compiled kernels)."""
except ImportError:  # pragma: no cover
    stribeck_jit = stribeck_scalar


# ------------------------------------------------------------------ other laws (numpy, vectorised)
def _cols(theta: ArrayLike, k: int) -> list[Array]:
    th = np.asarray(theta, dtype=float)
    if th.shape[-1] != k:
        raise ValueError(f"theta needs {k} parameters in its last axis, got shape {th.shape}")
    return [th[..., i, None] for i in range(k)]


def _stribeck_t(theta: ArrayLike, v: ArrayLike) -> Array:
    return stribeck(v, *_cols(theta, 4))


def _stribeck_viscous_t(theta: ArrayLike, v: ArrayLike) -> Array:
    th = np.asarray(theta, dtype=float)
    vv = np.asarray(v, dtype=float)
    return _stribeck_t(th[..., :4], vv) + th[..., 4, None] * vv


def _coulomb_viscous_t(theta: ArrayLike, v: ArrayLike) -> Array:
    f_c, f_v = _cols(theta, 2)
    vv = np.asarray(v, dtype=float)
    return f_c * np.sign(vv) + f_v * vv


def _armstrong_t(theta: ArrayLike, v: ArrayLike) -> Array:
    f_c, f_s, v_s, delta, f_v = _cols(theta, 5)
    vv = np.asarray(v, dtype=float)
    return (f_c + (f_s - f_c) * np.exp(-(np.abs(vv / v_s) ** delta))) * np.sign(vv) + f_v * vv


def _coulomb_viscous_asym_t(theta: ArrayLike, v: ArrayLike) -> Array:
    cp, vp, cn, vn = _cols(theta, 4)
    vv = np.asarray(v, dtype=float)
    return np.where(vv > 0, cp + vp * vv, np.where(vv < 0, -cn + vn * vv, 0.0))


def _stribeck_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    return stribeck_slope(v, *_cols(theta, 4))


def _stribeck_viscous_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    th = np.asarray(theta, dtype=float)
    return _stribeck_slope_t(th[..., :4], v) + th[..., 4, None]


def _coulomb_viscous_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    _, f_v = _cols(theta, 2)
    return f_v + 0.0 * np.asarray(v, dtype=float)


def _armstrong_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    f_c, f_s, v_s, delta, f_v = _cols(theta, 5)
    a = np.abs(np.asarray(v, dtype=float) / v_s)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = -(f_s - f_c) * np.exp(-(a**delta)) * delta * a ** (delta - 1.0) / v_s
    return np.where(np.isfinite(d), d, 0.0) + f_v


def _asym_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    _, vp, _, vn = _cols(theta, 4)
    return np.where(np.asarray(v, dtype=float) >= 0, vp, vn)


# ------------------------------------------------------------------ registry
@dataclass(frozen=True)
class Param:
    """One parameter of a law: name, kind (:data:`KINDS`) and meaning."""

    name: str
    kind: str
    description: str = ""

    def unit(self, quantity: str = "mu") -> str:
        """Unit for ``quantity`` = ``"mu"`` (friction coefficient) or ``"force"`` [N]."""
        force = quantity == "force"
        return {
            "level": "N" if force else "1",
            "viscous": "N s m-1" if force else "s m-1",
            "inv_speed": "s m-1",
            "speed": "m s-1",
            "shape": "1",
        }[self.kind]


@dataclass(frozen=True)
class DataScale:
    """Scales of a data set used for default bounds and starts.

    ``y`` = max |y| (level), ``v`` = max |v| [m/s], ``v_low`` = 2nd percentile of the
    non-zero |v| [m/s] (the finest speed the data resolve), ``two_sided`` = data on
    both sides of ``v = 0``.
    """

    y: float
    v: float
    v_low: float
    two_sided: bool


def data_scale(v: ArrayLike, y: ArrayLike) -> DataScale:
    """:class:`DataScale` of ``(v [m/s], y)``; raises :class:`ValueError` on zero scales."""
    v = np.asarray(v, dtype=float)
    y = np.asarray(y, dtype=float)
    av = np.abs(v)
    ys = float(np.max(np.abs(y))) if y.size else 0.0
    vs = float(np.max(av)) if av.size else 0.0
    if not (ys > 0 and math.isfinite(ys)):
        raise ValueError("the friction data are all zero: no scale to fit a law to")
    if not (vs > 0 and math.isfinite(vs)):
        raise ValueError("the velocities are all zero: no sliding to fit a law to")
    nz = av[av > 0]
    v_low = float(np.quantile(nz, 0.02)) if nz.size else vs
    v_low = max(v_low, 1e-4 * vs)
    return DataScale(y=ys, v=vs, v_low=v_low, two_sided=bool(np.any(v > 0) and np.any(v < 0)))


@dataclass(frozen=True)
class FrictionLaw:
    """One friction law of the registry.

    ``func(theta, v)`` evaluates with ``theta`` of shape ``(k,)`` or ``(P, k)`` (a GA
    population) and ``v`` of shape ``(n,)``, returning ``(n,)`` or ``(P, n)``;
    ``slope(theta, v)`` is ``d y / d v`` in the same shapes. ``scalar`` and ``jit``
    (eq. (1) only) are the ``math`` and numba-compiled scalar forms
    ``f(v, *params)``. ``greater`` lists order constraints ``(a, b)``: ``a > b``.
    ``nested_in`` names the law this one extends (it reduces to it for some values of
    its extra parameters, given by ``reduces_at``).
    """

    name: str
    params: tuple[Param, ...]
    func: Callable[[ArrayLike, ArrayLike], Array]
    slope: Callable[[ArrayLike, ArrayLike], Array]
    description: str
    reference: str
    greater: tuple[tuple[str, str], ...] = ()
    nested_in: str | None = None
    reduces_at: dict[str, str] = field(default_factory=dict)
    scalar: Callable[..., float] | None = None
    jit: Callable[..., float] | None = None

    @property
    def names(self) -> tuple[str, ...]:
        """Parameter names in argument order."""
        return tuple(p.name for p in self.params)

    @property
    def k(self) -> int:
        """Number of parameters."""
        return len(self.params)

    def units(self, quantity: str = "mu") -> dict[str, str]:
        """``{parameter: unit}`` for ``quantity`` ``"mu"`` or ``"force"``."""
        return {p.name: p.unit(quantity) for p in self.params}

    def __call__(self, theta: ArrayLike, v: ArrayLike) -> Array:
        return self.func(theta, v)

    def default_bounds(self, scale: DataScale) -> tuple[Array, Array]:
        """Search box ``(lo, hi)`` from the data's scale (:func:`data_scale`).

        level ``[0, 3 Y]`` (static/peak levels ``[0, 4 Y]``), viscous
        ``[-Y/V, 4 Y/V]``, inverse speeds ``[0.01/V, 20/v_low]``, speeds
        ``[v_low/20, 2 V]``, shape exponents ``[0.2, 5]``.
        """
        lo, hi = [], []
        for p in self.params:
            if p.kind == "level":
                top = 4.0 if p.name in ("mu_s", "F_s") else 3.0
                lo.append(0.0)
                hi.append(top * scale.y)
            elif p.kind == "viscous":
                lo.append(-scale.y / scale.v)
                hi.append(4.0 * scale.y / scale.v)
            elif p.kind == "inv_speed":
                lo.append(0.01 / scale.v)
                hi.append(max(20.0 / scale.v_low, 1.0 / scale.v))
            elif p.kind == "speed":
                lo.append(scale.v_low / 20.0)
                hi.append(2.0 * scale.v)
            else:
                lo.append(0.2)
                hi.append(5.0)
        return np.array(lo, dtype=float), np.array(hi, dtype=float)

    def starts(self, v: ArrayLike, y: ArrayLike, scale: DataScale | None = None) -> list[Array]:
        """Starting points from the data: levels from a Coulomb + viscous line, rates on a grid.

        The line ``y = F_c sgn(v) + F_v v`` (closed-form least squares) gives the
        kinetic level and the viscous slope; the static level starts at 1.3 times the
        peak of ``|y|`` among the slowest fifth of the points. Decay rates
        (``{1, 5, 25} / V``), ``tanh`` steepness (geometric from ``3/V`` to ``3/v_low``),
        Stribeck velocities (``{0.03, 0.15, 0.5} V``) and shape exponents (``{1, 2}``)
        are crossed, so a local optimiser starts from every regime the data can show.
        """
        import itertools

        v = np.asarray(v, dtype=float)
        y = np.asarray(y, dtype=float)
        sc = scale or data_scale(v, y)
        a = np.column_stack([np.sign(v), v])
        (f_c, f_v), *_ = np.linalg.lstsq(a, y, rcond=None)
        low = np.abs(v) <= np.quantile(np.abs(v), 0.2)
        peak = float(np.max(np.abs(y[low]))) if low.any() else sc.y
        lo, hi = self.default_bounds(sc)
        b_lo, b_hi = 3.0 / sc.v, 3.0 / sc.v_low
        grid = {
            "alpha": [1.0 / sc.v, 5.0 / sc.v, 25.0 / sc.v],
            "beta": sorted({b_lo, float(np.sqrt(b_lo * b_hi)), b_hi}),
            "speed": [0.03 * sc.v, 0.15 * sc.v, 0.5 * sc.v],
            "shape": [1.0, 2.0],
        }

        def key(p: Param) -> str | None:
            if p.name in ("alpha", "beta"):
                return p.name
            return p.kind if p.kind in ("speed", "shape") else None

        axes = [grid[k] if (k := key(p)) else [None] for p in self.params]
        eps = 1e-6 * (hi - lo)
        out: list[Array] = []
        for combo in itertools.product(*axes):
            x = []
            for p, g in zip(self.params, combo, strict=True):
                if g is not None:
                    x.append(g)
                elif p.name in ("mu_s", "F_s"):
                    x.append(max(1.3 * peak, abs(f_c) * 1.05))
                elif p.kind == "level":
                    x.append(max(abs(f_c), 1e-3 * sc.y))
                else:  # viscous
                    x.append(f_v)
            out.append(np.clip(np.array(x, dtype=float), lo + eps, hi - eps))
        return out


_L = Param  # short alias for the table below

LAWS: dict[str, FrictionLaw] = {
    "stribeck": FrictionLaw(
        name="stribeck",
        params=(
            _L("mu_k", "level", "kinetic level (v -> infinity)"),
            _L("mu_s", "level", "static level (v -> 0+, after the tanh)"),
            _L("alpha", "inv_speed", "decay rate of the Stribeck hump"),
            _L("beta", "inv_speed", "steepness of tanh(beta v) at v = 0"),
        ),
        func=_stribeck_t,
        slope=_stribeck_slope_t,
        description="(mu_k + (mu_s - mu_k) exp(-alpha|v|)) tanh(beta v)",
        reference="Wang et al. 2026, eq. (1)",
        greater=(("mu_s", "mu_k"),),
        scalar=stribeck_scalar,
        jit=stribeck_jit,
    ),
    "stribeck_viscous": FrictionLaw(
        name="stribeck_viscous",
        params=(
            _L("mu_k", "level", "kinetic level"),
            _L("mu_s", "level", "static level"),
            _L("alpha", "inv_speed", "decay rate of the Stribeck hump"),
            _L("beta", "inv_speed", "steepness of tanh(beta v) at v = 0"),
            _L("sigma", "viscous", "viscous coefficient"),
        ),
        func=_stribeck_viscous_t,
        slope=_stribeck_viscous_slope_t,
        description="eq. (1) + sigma v (viscous term linear in sliding speed)",
        reference="Wang et al. 2026, eq. (1), plus a viscous term",
        greater=(("mu_s", "mu_k"),),
        nested_in="stribeck",
        reduces_at={"sigma": "0"},
    ),
    "coulomb_viscous": FrictionLaw(
        name="coulomb_viscous",
        params=(_L("F_c", "level", "Coulomb level"), _L("F_v", "viscous", "viscous coefficient")),
        func=_coulomb_viscous_t,
        slope=_coulomb_viscous_slope_t,
        description="F_c sgn(v) + F_v v",
        reference="Coulomb + viscous friction (e.g. Armstrong-Helouvry 1991)",
    ),
    "coulomb_viscous_asym": FrictionLaw(
        name="coulomb_viscous_asym",
        params=(
            _L("F_c_pos", "level", "Coulomb level for v > 0"),
            _L("F_v_pos", "viscous", "viscous coefficient for v > 0"),
            _L("F_c_neg", "level", "Coulomb level magnitude for v < 0"),
            _L("F_v_neg", "viscous", "viscous coefficient for v < 0"),
        ),
        func=_coulomb_viscous_asym_t,
        slope=_asym_slope_t,
        description="v > 0: F_c_pos + F_v_pos v; v < 0: -F_c_neg + F_v_neg v",
        reference="direction-dependent Coulomb + viscous friction",
        nested_in="coulomb_viscous",
        reduces_at={"F_c_neg": "F_c_pos", "F_v_neg": "F_v_pos"},
    ),
    "armstrong": FrictionLaw(
        name="armstrong",
        params=(
            _L("F_c", "level", "Coulomb level"),
            _L("F_s", "level", "static (breakaway) level"),
            _L("v_s", "speed", "Stribeck velocity"),
            _L("delta", "shape", "Stribeck shape exponent"),
            _L("F_v", "viscous", "viscous coefficient"),
        ),
        func=_armstrong_t,
        slope=_armstrong_slope_t,
        description="(F_c + (F_s - F_c) exp(-|v/v_s|^delta)) sgn(v) + F_v v",
        reference="exponential Stribeck map, Armstrong-Helouvry 1991",
        nested_in="coulomb_viscous",
        reduces_at={"F_s": "F_c"},
    ),
}


def get_law(name: str) -> FrictionLaw:
    """Look a law up by name; raises :class:`ConfigError` naming the choices."""
    try:
        return LAWS[name]
    except KeyError:
        raise ConfigError(f"unknown friction law {name!r}; choose one of {sorted(LAWS)}") from None


def kernel_slots(name: str, start: int) -> dict[str, int]:
    """Indices of law ``name``'s parameters in a compiled kernel's parameter vector.

    The kernels keep their model parameters in one float vector; a law's parameters occupy
    ``len(law.params)`` consecutive slots from ``start``, in the law's argument order (for
    eq. (1): ``mu_k, mu_s, alpha, beta``), so that a kernel reads them in the order it passes
    them to the law's compiled evaluator.

    Parameters
    ----------
    name
        Registered law (:data:`LAWS`).
    start
        Index of the first slot.

    Returns
    -------
    dict
        Parameter name -> slot index.
    """
    return {p: start + i for i, p in enumerate(get_law(name).names)}
