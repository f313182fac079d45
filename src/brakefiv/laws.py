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
    eq. (1) plus a viscous term ``c_v v``.
``coulomb_viscous``
    ``F_c sgn(v) + F_v v``.
``armstrong``
    the exponential Stribeck map of Armstrong-Helouvry (1991):
    ``(F_c + (F_s - F_c) exp(-|v / v_s|^delta)) sgn(v) + F_v v``.
``coulomb_viscous_asym``
    Coulomb plus viscous with separate parameters for ``v > 0`` and ``v < 0``
    (``F_c_pos, F_v_pos, F_c_neg, F_v_neg``; ``F_c_neg`` is the magnitude, the
    force at ``v < 0`` is ``-F_c_neg + F_v_neg v``).

A law with values is a :class:`Friction`: the registry entry, its parameter values in
argument order, and the units of ``y`` (``quantity``: mu [1], force [N], torque [N m]) and of
``v`` (``velocity``: linear [m/s] or rotary [rad/s]). It evaluates itself and its slope, reads
and writes the ``{"model", "params"}`` document of ``params.json``, and gives compiled kernels
its code and padded parameter vector for :func:`law_jit` / :func:`law_slope_jit`, which
evaluate any registered law inside numba code.

Floating-point operation order of eq. (1) is the one every former copy used, so
moving to the registry changes no result bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.errors import ConfigError

__all__ = [
    "KERNEL_CODES",
    "LAWS",
    "KINDS",
    "MAX_LAW_PARAMS",
    "VELOCITY_DESCRIPTIONS",
    "V_UNITS",
    "Y_UNITS",
    "Friction",
    "FrictionLaw",
    "LawParam",
    "LIMIT_TERMS",
    "Limit",
    "law_jit",
    "law_slope_jit",
    "law_smooth_jit",
    "law_smooth_slope_jit",
    "sign_smooth",
    "param_unit",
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


#: beyond this |x|, tanh(x) rounds to +-1 in double precision (1 - tanh x < 2 e^-2x < 2^-54 for x > 19.06):
#: returning +-1 there is bit-identical and skips the library call (a fifth of a kernel step)
TANH_SATURATION = 19.1


def stribeck_scalar(v: float, mu_k: float, mu_s: float, alpha: float, beta: float) -> float:
    """Scalar eq. (1) with :mod:`math` (the body numba compiles into the kernels)."""
    x = beta * v
    th = 1.0 if x >= TANH_SATURATION else (-1.0 if x <= -TANH_SATURATION else math.tanh(x))
    return (mu_k + (mu_s - mu_k) * math.exp(-alpha * abs(v))) * th


def stribeck_slope(v: ArrayLike, mu_k: float, mu_s: float, alpha: float, beta: float) -> Array:
    """``d mu / d v`` [s m-1] of :func:`stribeck` (the linearisation of the brake model)."""
    v = np.asarray(v, dtype=float)
    e = np.exp(-alpha * np.abs(v))
    g = mu_k + (mu_s - mu_k) * e
    dg = -alpha * (mu_s - mu_k) * e * np.sign(v)
    th = np.tanh(beta * v)
    return dg * th + g * beta * (1.0 - th * th)


def _sgn(v: float) -> float:
    """``np.sign`` for a scalar: 1, -1, or 0 at ``v = 0``."""
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


def stribeck_viscous_scalar(
    v: float, mu_k: float, mu_s: float, alpha: float, beta: float, c_v: float
) -> float:
    """Scalar eq. (1) + ``c_v v``."""
    return (mu_k + (mu_s - mu_k) * math.exp(-alpha * abs(v))) * math.tanh(beta * v) + c_v * v


def coulomb_viscous_scalar(v: float, f_c: float, f_v: float) -> float:
    """Scalar ``F_c sgn(v) + F_v v``."""
    return f_c * _sgn(v) + f_v * v


def coulomb_viscous_asym_scalar(v: float, cp: float, vp: float, cn: float, vn: float) -> float:
    """Scalar direction-dependent Coulomb + viscous."""
    if v > 0.0:
        return cp + vp * v
    if v < 0.0:
        return -cn + vn * v
    return 0.0


def armstrong_scalar(v: float, f_c: float, f_s: float, v_s: float, delta: float, f_v: float) -> float:
    """Scalar exponential Stribeck map of Armstrong-Helouvry (1991)."""
    return (f_c + (f_s - f_c) * math.exp(-(abs(v / v_s) ** delta))) * _sgn(v) + f_v * v


try:  # numba is in the locked environment
    import numba

    _njit = numba.njit(cache=True)
except ImportError:  # pragma: no cover

    def _njit(f):  # type: ignore[no-redef]
        return f


stribeck_jit = _njit(stribeck_scalar)
""":func:`stribeck_scalar` compiled by numba (callable from compiled kernels)."""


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


def sign_smooth(v: ArrayLike, v_e: float = 0.0) -> Array:
    """The sign function of the Coulomb laws: ``np.sign(v)``, or ``tanh(v / v_e)`` for ``v_e > 0``.

    ``v_e`` [m s-1] is the regularisation velocity of the brake model and the virtual rig
    (``docs/brake-model.md``, "Laws with a sign function"): the jump of ``sgn`` at ``v = 0``
    becomes a steep, smooth ramp of width ``~v_e``, the form eq. (1) has with ``tanh(beta v)``.
    """
    vv = np.asarray(v, dtype=float)
    return np.tanh(vv / v_e) if v_e > 0.0 else np.sign(vv)


def _sign_smooth_slope(v: ArrayLike, v_e: float) -> Array:
    """``d/dv tanh(v / v_e)`` [s m-1] (0 for the exact sign, away from ``v = 0``)."""
    vv = np.asarray(v, dtype=float)
    if v_e <= 0.0:
        return np.zeros_like(vv)
    th = np.tanh(vv / v_e)
    return (1.0 - th * th) / v_e


def _coulomb_viscous_t(theta: ArrayLike, v: ArrayLike, v_e: float = 0.0) -> Array:
    f_c, f_v = _cols(theta, 2)
    vv = np.asarray(v, dtype=float)
    return f_c * sign_smooth(vv, v_e) + f_v * vv


def _armstrong_level(f_c: Array, f_s: Array, v_s: Array, delta: Array, v: Array) -> Array:
    return f_c + (f_s - f_c) * np.exp(-(np.abs(v / v_s) ** delta))


def _armstrong_t(theta: ArrayLike, v: ArrayLike, v_e: float = 0.0) -> Array:
    f_c, f_s, v_s, delta, f_v = _cols(theta, 5)
    vv = np.asarray(v, dtype=float)
    return _armstrong_level(f_c, f_s, v_s, delta, vv) * sign_smooth(vv, v_e) + f_v * vv


def _coulomb_viscous_asym_t(theta: ArrayLike, v: ArrayLike, v_e: float = 0.0) -> Array:
    cp, vp, cn, vn = _cols(theta, 4)
    vv = np.asarray(v, dtype=float)
    if v_e > 0.0:  # blend of the two branches with weight (1 + tanh(v / v_e)) / 2
        w = 0.5 * (1.0 + sign_smooth(vv, v_e))
        return w * (cp + vp * vv) + (1.0 - w) * (-cn + vn * vv)
    return np.where(vv > 0, cp + vp * vv, np.where(vv < 0, -cn + vn * vv, 0.0))


def _stribeck_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    return stribeck_slope(v, *_cols(theta, 4))


def _stribeck_viscous_slope_t(theta: ArrayLike, v: ArrayLike) -> Array:
    th = np.asarray(theta, dtype=float)
    return _stribeck_slope_t(th[..., :4], v) + th[..., 4, None]


def _coulomb_viscous_slope_t(theta: ArrayLike, v: ArrayLike, v_e: float = 0.0) -> Array:
    f_c, f_v = _cols(theta, 2)
    return f_v + f_c * _sign_smooth_slope(v, v_e)


def _armstrong_slope_t(theta: ArrayLike, v: ArrayLike, v_e: float = 0.0) -> Array:
    f_c, f_s, v_s, delta, f_v = _cols(theta, 5)
    vv = np.asarray(v, dtype=float)
    a = np.abs(vv / v_s)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = -(f_s - f_c) * np.exp(-(a**delta)) * delta * a ** (delta - 1.0) / v_s
    d = np.where(np.isfinite(d), d, 0.0)  # d level / d |v|
    if v_e <= 0.0:  # sgn(v)^2 = 1 away from v = 0
        return d + f_v
    level = _armstrong_level(f_c, f_s, v_s, delta, vv)
    return d * np.sign(vv) * sign_smooth(vv, v_e) + level * _sign_smooth_slope(vv, v_e) + f_v


def _asym_slope_t(theta: ArrayLike, v: ArrayLike, v_e: float = 0.0) -> Array:
    cp, vp, cn, vn = _cols(theta, 4)
    vv = np.asarray(v, dtype=float)
    if v_e > 0.0:
        w = 0.5 * (1.0 + sign_smooth(vv, v_e))
        dw = 0.5 * _sign_smooth_slope(vv, v_e)
        return w * vp + (1.0 - w) * vn + (cp + vp * vv + cn - vn * vv) * dw
    return np.where(vv >= 0, vp, vn)


# ------------------------------------------------------------------ registry
@dataclass(frozen=True)
class LawParam:
    """One parameter of a law: name, kind (:data:`KINDS`), meaning and physical lower bound.

    ``floor`` is the smallest physical value (``None``: any sign, e.g. a viscous coefficient);
    the temperature sweep clips interpolated values to it (:meth:`FrictionLaw.clip`) and the
    simulate stage rejects an identified value below it (:meth:`FrictionLaw.violations`).
    Not to be confused with :class:`brakefiv.rig.effects.EffectParam` (a rig effect's
    parameter, with fixed units, default and detectable range).
    """

    name: str
    kind: str
    description: str = ""
    floor: float | None = None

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
    """:class:`DataScale` of ``(v [m/s], y)``; raises :class:`ValueError` on zero scales.

    Parameters
    ----------
    v : array_like
        Velocities [m/s].
    y : array_like
        Friction values (coefficient, force or torque).

    Returns
    -------
    DataScale
        The velocity and friction scales of the data.
    """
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
class Limit:
    """A limit of one parameter at which a law becomes a simpler law (a nested law).

    Data, not code: the identification (:mod:`brakefiv.identify.candidates`) builds every
    reduced form of a law from these entries, fits it, and tests the reduction with a
    likelihood-ratio test; a fitted parameter that runs to one of these limits is the finding
    ``term`` absent, not a failed fit.

    Attributes
    ----------
    param
        The parameter that goes to its limit.
    at
        ``"0"``, ``"inf"`` or the name of another parameter of the law (``F_s -> F_c``). A
        ``hump`` limit at another parameter is also the law's physical semantics,
        ``param >= at`` (a Stribeck hump needs ``F_s > F_c``): the identification fits the
        excess ``param - at >= 0``, so that eq. (1) with ``mu_k > mu_s`` is never a Stribeck law.
    term
        What vanishes at the limit (:data:`LIMIT_TERMS`): ``hump`` (the Stribeck hump),
        ``viscous`` (the viscous term), ``regularisation`` (``tanh(beta v)`` becomes the sign
        function), ``coulomb`` (the Coulomb level), ``asymmetry`` (direction dependence).
    law
        The registry law of the reduced form; ``""``: this law with some parameters held.
    fixed
        Parameters of the reduced form's law held at a value (``{"F_v": 0.0}``) or tied to
        another of its parameters (``{"mu_s": "mu_k"}``), in that law's names.
    rename
        For ``law != ""``: this law's parameter -> the reduced law's parameter (same meaning;
        parameters not named lose their meaning at the limit).
    requires
        Pairs ``(a, b)``: the term is physical only with ``a > b`` (eq. (1): the hump is seen only
        where ``tanh(beta v)`` has risen before ``exp(-alpha |v|)`` has decayed, ``beta > alpha``;
        with ``beta < alpha`` the static level ``mu_s`` is never approached).
    """

    param: str
    at: str
    term: str
    law: str = ""
    fixed: Mapping[str, float | str] = field(default_factory=dict)
    rename: Mapping[str, str] = field(default_factory=dict)
    requires: tuple[tuple[str, str], ...] = ()

    @property
    def tie(self) -> bool:
        """The limit is another parameter (``param -> at``), not 0 or infinity."""
        return self.at not in ("0", "inf")


#: what a :class:`Limit` removes from a law
LIMIT_TERMS = {
    "hump": "Stribeck hump above the Coulomb level",
    "viscous": "viscous term linear in v",
    "regularisation": "tanh regularisation at v = 0 resolved (the sign function)",
    "coulomb": "Coulomb level",
    "asymmetry": "direction dependence",
}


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

    ``sign``: the law contains ``sgn(v)`` and jumps at ``v = 0``; then ``func`` and ``slope``
    take a third argument ``v_e`` [m s-1], the regularisation velocity of
    :func:`sign_smooth` (0: the exact sign), which the brake model and the virtual rig set
    (:meth:`Friction.smooth`, :func:`law_smooth_jit`). ``table_order``: the order in which
    tables and data files list the parameters (paper A's Table 1 lists ``mu_s`` first);
    empty: argument order. ``label``: a short name for tables and data files (:attr:`title`).

    ``limits`` lists the parameter limits at which the law becomes a simpler one
    (:class:`Limit`): the nested laws of the identification.
    """

    name: str
    params: tuple[LawParam, ...]
    func: Callable[..., Array]
    slope: Callable[..., Array]
    description: str
    reference: str
    greater: tuple[tuple[str, str], ...] = ()
    nested_in: str | None = None
    reduces_at: dict[str, str] = field(default_factory=dict)
    scalar: Callable[..., float] | None = None
    jit: Callable[..., float] | None = None
    sign: bool = False
    table_order: tuple[str, ...] = ()
    label: str = ""

    @property
    def title(self) -> str:
        """Short human name of the law (``label``, else the registry name)."""
        return self.label or self.name

    @property
    def table_names(self) -> tuple[str, ...]:
        """Parameter names in table order (:attr:`table_order`, else argument order)."""
        return self.table_order or self.names

    def clip(self, values: Sequence[float]) -> tuple[float, ...]:
        """``values`` (argument order) clipped to the physical bounds of the law.

        Each parameter first to its :attr:`LawParam.floor`, then every order constraint
        ``(a, b)`` of :attr:`greater` as ``a = max(a, b)`` (for eq. (1): ``mu_k >= 0``,
        ``mu_s >= mu_k``, ``alpha >= 0``, ``beta >= 1e-6 s m-1``).
        """
        out = {
            p.name: (float(x) if p.floor is None else max(float(x), p.floor))
            for p, x in zip(self.params, values, strict=True)
        }
        for a, b in self.greater:
            out[a] = max(out[a], out[b])
        return tuple(out[n] for n in self.names)

    def violations(self, values: Sequence[float]) -> list[str]:
        """The parameters of ``values`` below their physical floor, as ``"name = x < floor"``."""
        return [
            f"{p.name} = {x:g} < {p.floor:g}"
            for p, x in zip(self.params, values, strict=True)
            if p.floor is not None and x < p.floor
        ]

    limits: tuple[Limit, ...] = ()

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

        def key(p: LawParam) -> str | None:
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


_L = LawParam  # short alias for the table below
#: floor of a strictly positive parameter (tanh steepness, Stribeck velocity, shape exponent)
_POSITIVE = 1e-6

# eq. (1) without its hump: mu_k tanh(beta v) (alpha has no meaning once mu_s = mu_k)
_EQ1_FLAT = {"mu_s": "mu_k", "alpha": 0.0}
_EQ1_TO_EXP = {"mu_k": "F_c", "mu_s": "F_s"}  # eq. (1) as beta -> inf: Armstrong's map, delta = 1
_EXP_TO_CV = {"F_c": "F_c", "F_v": "F_v"}

LAWS: dict[str, FrictionLaw] = {
    "stribeck": FrictionLaw(
        name="stribeck",
        params=(
            _L("mu_k", "level", "kinetic level (v -> infinity)", 0.0),
            _L("mu_s", "level", "static level (v -> 0+, after the tanh)", 0.0),
            _L("alpha", "inv_speed", "decay rate of the Stribeck hump", 0.0),
            _L("beta", "inv_speed", "steepness of tanh(beta v) at v = 0", _POSITIVE),
        ),
        func=_stribeck_t,
        slope=_stribeck_slope_t,
        description="(mu_k + (mu_s - mu_k) exp(-alpha|v|)) tanh(beta v)",
        reference="Wang et al. 2026, eq. (1)",
        greater=(("mu_s", "mu_k"),),
        scalar=stribeck_scalar,
        jit=stribeck_jit,
        table_order=("mu_s", "mu_k", "alpha", "beta"),
        label="Stribeck",
        limits=(
            Limit("mu_s", "mu_k", "hump", fixed=_EQ1_FLAT, requires=(("beta", "alpha"),)),
            Limit("alpha", "inf", "hump", fixed=_EQ1_FLAT),
            Limit("alpha", "0", "hump", fixed=_EQ1_FLAT),
            # exp(-alpha |v|) = exp(-|v / v_s|) with v_s = 1 / alpha
            Limit("beta", "inf", "regularisation", "armstrong", {"delta": 1.0, "F_v": 0.0}, _EQ1_TO_EXP),
        ),
    ),
    "stribeck_viscous": FrictionLaw(
        name="stribeck_viscous",
        params=(
            _L("mu_k", "level", "kinetic level", 0.0),
            _L("mu_s", "level", "static level", 0.0),
            _L("alpha", "inv_speed", "decay rate of the Stribeck hump", 0.0),
            _L("beta", "inv_speed", "steepness of tanh(beta v) at v = 0", _POSITIVE),
            _L("c_v", "viscous", "viscous coefficient"),
        ),
        func=_stribeck_viscous_t,
        slope=_stribeck_viscous_slope_t,
        description="eq. (1) + c_v v (viscous term linear in sliding speed)",
        reference="Wang et al. 2026, eq. (1), plus a viscous term",
        greater=(("mu_s", "mu_k"),),
        nested_in="stribeck",
        reduces_at={"c_v": "0"},
        table_order=("mu_s", "mu_k", "alpha", "beta", "c_v"),
        label="Stribeck + viscous",
        limits=(
            Limit(
                "c_v", "0", "viscous", "stribeck", rename={n: n for n in ("mu_k", "mu_s", "alpha", "beta")}
            ),
            Limit("mu_s", "mu_k", "hump", fixed=_EQ1_FLAT, requires=(("beta", "alpha"),)),
            Limit("alpha", "inf", "hump", fixed=_EQ1_FLAT),
            Limit("alpha", "0", "hump", fixed=_EQ1_FLAT),
            Limit("beta", "inf", "regularisation", "armstrong", {"delta": 1.0}, _EQ1_TO_EXP | {"c_v": "F_v"}),
        ),
    ),
    "coulomb_viscous": FrictionLaw(
        name="coulomb_viscous",
        params=(_L("F_c", "level", "Coulomb level", 0.0), _L("F_v", "viscous", "viscous coefficient")),
        func=_coulomb_viscous_t,
        slope=_coulomb_viscous_slope_t,
        description="F_c sgn(v) + F_v v",
        reference="Coulomb + viscous friction (e.g. Armstrong-Helouvry 1991)",
        sign=True,
        label="Coulomb + viscous",
        limits=(
            Limit("F_v", "0", "viscous", fixed={"F_v": 0.0}),
            Limit("F_c", "0", "coulomb", fixed={"F_c": 0.0}),
        ),
    ),
    "coulomb_viscous_asym": FrictionLaw(
        name="coulomb_viscous_asym",
        params=(
            _L("F_c_pos", "level", "Coulomb level for v > 0", 0.0),
            _L("F_v_pos", "viscous", "viscous coefficient for v > 0"),
            _L("F_c_neg", "level", "Coulomb level magnitude for v < 0", 0.0),
            _L("F_v_neg", "viscous", "viscous coefficient for v < 0"),
        ),
        func=_coulomb_viscous_asym_t,
        slope=_asym_slope_t,
        description="v > 0: F_c_pos + F_v_pos v; v < 0: -F_c_neg + F_v_neg v",
        reference="direction-dependent Coulomb + viscous friction",
        nested_in="coulomb_viscous",
        reduces_at={"F_c_neg": "F_c_pos", "F_v_neg": "F_v_pos"},
        sign=True,
        label="direction-dependent Coulomb + viscous",
        limits=(
            Limit(
                "F_c_neg",
                "F_c_pos",
                "asymmetry",
                "coulomb_viscous",
                rename={"F_c_pos": "F_c", "F_v_pos": "F_v"},
            ),
            Limit("F_v_pos", "0", "viscous", fixed={"F_v_pos": 0.0}),
            Limit("F_v_neg", "0", "viscous", fixed={"F_v_neg": 0.0}),
        ),
    ),
    "armstrong": FrictionLaw(
        name="armstrong",
        params=(
            _L("F_c", "level", "Coulomb level", 0.0),
            _L("F_s", "level", "static (breakaway) level", 0.0),
            _L("v_s", "speed", "Stribeck velocity", _POSITIVE),
            _L("delta", "shape", "Stribeck shape exponent", _POSITIVE),
            _L("F_v", "viscous", "viscous coefficient"),
        ),
        func=_armstrong_t,
        slope=_armstrong_slope_t,
        description="(F_c + (F_s - F_c) exp(-|v/v_s|^delta)) sgn(v) + F_v v",
        reference="exponential Stribeck map, Armstrong-Helouvry 1991",
        nested_in="coulomb_viscous",
        reduces_at={"F_s": "F_c"},
        sign=True,
        label="Armstrong",
        limits=(
            Limit("F_s", "F_c", "hump", "coulomb_viscous", rename=_EXP_TO_CV),
            Limit("v_s", "0", "hump", "coulomb_viscous", rename=_EXP_TO_CV),
            # the hump's level holds over the whole range: a Coulomb level F_s
            Limit("v_s", "inf", "hump", "coulomb_viscous", rename={"F_s": "F_c", "F_v": "F_v"}),
            Limit("F_v", "0", "viscous", fixed={"F_v": 0.0}),
        ),
    ),
}


def get_law(name: str) -> FrictionLaw:
    """Look a law up by name; raises :class:`ConfigError` naming the choices.

    Parameters
    ----------
    name : str
        Registry name of the law.

    Returns
    -------
    FrictionLaw
        The registry entry.
    """
    try:
        return LAWS[name]
    except KeyError:
        raise ConfigError(f"unknown friction law {name!r}; choose one of {sorted(LAWS)}") from None


# ------------------------------------------------------------------ compiled dispatch
#: the code of each law in compiled kernels (:func:`law_jit`, :func:`law_slope_jit`); stable numbers
KERNEL_CODES: dict[str, int] = {
    "stribeck": 0,
    "stribeck_viscous": 1,
    "coulomb_viscous": 2,
    "coulomb_viscous_asym": 3,
    "armstrong": 4,
}
#: slots a kernel reserves for a law's parameters (the largest law of the registry)
MAX_LAW_PARAMS = 5


@_njit
def law_smooth_jit(code: int, v: float, p: Array, i0: int, v_e: float) -> float:
    """Friction of law ``code`` (:data:`KERNEL_CODES`) at sliding speed ``v``, compiled.

    ``p[i0 : i0 + k]`` hold the law's parameters in its argument order
    (:meth:`Friction.kernel_vector`). ``v_e`` [m s-1] regularises the sign function of the
    Coulomb laws (:func:`sign_smooth`: ``tanh(v / v_e)``; 0: ``np.sign``, 0 at ``v = 0``); eq. (1)
    has its own ``tanh(beta v)`` and ignores it. Eq. (1) calls :func:`stribeck_jit` with the
    operation order of every former kernel, so that moving a kernel to this dispatch changes no
    result bit.

    Parameters
    ----------
    code : int
        Kernel code of the law (:data:`KERNEL_CODES`).
    v : float
        Sliding speed [m s-1].
    p : numpy.ndarray
        Parameter slots (law values from ``i0``).
    i0 : int
        First slot of the law's values.
    v_e : float
        Regularisation velocity [m s-1] of the sign function (0: exact).

    Returns
    -------
    float
        The friction value (coefficient or force, as the law's quantity).
    """
    if code == 0:
        return stribeck_jit(v, p[i0], p[i0 + 1], p[i0 + 2], p[i0 + 3])
    if code == 1:
        return stribeck_jit(v, p[i0], p[i0 + 1], p[i0 + 2], p[i0 + 3]) + p[i0 + 4] * v
    if v_e > 0.0:
        sg = math.tanh(v / v_e)
    else:
        sg = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    if code == 2:
        return p[i0] * sg + p[i0 + 1] * v
    if code == 3:
        if v_e > 0.0:
            w = 0.5 * (1.0 + sg)
            return w * (p[i0] + p[i0 + 1] * v) + (1.0 - w) * (-p[i0 + 2] + p[i0 + 3] * v)
        if v > 0.0:
            return p[i0] + p[i0 + 1] * v
        if v < 0.0:
            return -p[i0 + 2] + p[i0 + 3] * v
        return 0.0
    if code == 4:
        level = p[i0] + (p[i0 + 1] - p[i0]) * math.exp(-(abs(v / p[i0 + 2]) ** p[i0 + 3]))
        return level * sg + p[i0 + 4] * v
    return math.nan


@_njit
def law_smooth_slope_jit(code: int, v: float, p: Array, i0: int, v_e: float) -> float:
    """``d y / d v`` of :func:`law_smooth_jit` at ``v``, compiled (the numpy ``slope`` of each law).

    With ``v_e = 0`` the Coulomb laws' sign jump contributes nothing (the slope away from
    ``v = 0``); with ``v_e > 0`` the ramp contributes ``level (1 - tanh^2(v / v_e)) / v_e``.
    """
    if code == 0 or code == 1:
        mu_k, mu_s, alpha, beta = p[i0], p[i0 + 1], p[i0 + 2], p[i0 + 3]
        e = math.exp(-alpha * abs(v))
        sg = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
        g = mu_k + (mu_s - mu_k) * e
        th = math.tanh(beta * v)
        d = -alpha * (mu_s - mu_k) * e * sg * th + g * beta * (1.0 - th * th)
        return d + (p[i0 + 4] if code == 1 else 0.0)
    sgn = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    sm = sgn
    dsm = 0.0
    if v_e > 0.0:
        sm = math.tanh(v / v_e)
        dsm = (1.0 - sm * sm) / v_e
    if code == 2:
        return p[i0 + 1] + p[i0] * dsm
    if code == 3:
        if v_e > 0.0:
            w = 0.5 * (1.0 + sm)
            ramp = (p[i0] + p[i0 + 1] * v + p[i0 + 2] - p[i0 + 3] * v) * 0.5 * dsm
            return w * p[i0 + 1] + (1.0 - w) * p[i0 + 3] + ramp
        return p[i0 + 1] if v >= 0.0 else p[i0 + 3]
    if code == 4:
        f_c, f_s, v_s, delta = p[i0], p[i0 + 1], p[i0 + 2], p[i0 + 3]
        a = abs(v / v_s)
        ea = math.exp(-(a**delta))
        d = 0.0 if a == 0.0 else -(f_s - f_c) * ea * delta * a ** (delta - 1.0) / v_s
        if v_e <= 0.0:
            return d + p[i0 + 4]
        return d * sgn * sm + (f_c + (f_s - f_c) * ea) * dsm + p[i0 + 4]
    return math.nan


@_njit
def law_jit(code: int, v: float, p: Array, i0: int) -> float:
    """Friction of law ``code`` at ``v`` with the exact sign function (:func:`law_smooth_jit`, ``v_e = 0``).

    ``p[i0 : i0 + k]`` hold the law's parameters in its argument order (:meth:`Friction.kernel_vector`).

    Parameters
    ----------
    code : int
        Kernel code of the law (:data:`KERNEL_CODES`).
    v : float
        Sliding speed [m s-1].
    p : numpy.ndarray
        Parameter slots (law values from ``i0``).
    i0 : int
        First slot of the law's values.

    Returns
    -------
    float
        The friction value (coefficient or force, as the law's quantity).
    """
    return law_smooth_jit(code, v, p, i0, 0.0)


@_njit
def law_slope_jit(code: int, v: float, p: Array, i0: int) -> float:
    """``d y / d v`` of law ``code`` at ``v`` (:func:`law_smooth_slope_jit`, ``v_e = 0``)."""
    return law_smooth_slope_jit(code, v, p, i0, 0.0)


# ------------------------------------------------------------------ a law with its values
#: unit of the friction quantity y
Y_UNITS = {"mu": "1", "force": "N", "torque": "N m"}
#: unit of the velocity v
V_UNITS = {"linear": "m s-1", "rotary": "rad s-1"}
#: the ``velocity`` of a document: its key, or a description the pipeline writes (sliding speed in m/s)
VELOCITY_DESCRIPTIONS = {
    "linear": "linear",
    "rotary": "rotary",
    "sliding speed at the friction radius, m/s": "linear",
    "sliding speed, m/s": "linear",
}


def param_unit(kind: str, quantity: str = "mu", velocity: str = "linear") -> str:
    """Unit of a parameter of ``kind`` (:data:`KINDS`) for ``y`` in ``quantity``, ``v`` in ``velocity``.

    Parameters
    ----------
    kind
        ``level``, ``viscous``, ``inv_speed``, ``speed`` or ``shape``.
    quantity
        ``"mu"`` (friction coefficient [1]), ``"force"`` [N] or ``"torque"`` [N m].
    velocity
        ``"linear"`` (sliding speed [m s-1]) or ``"rotary"`` (angular speed [rad s-1]).

    Returns
    -------
    str
        UDUNITS-style unit, e.g. ``"N s m-1"``, ``"N m s rad-1"``, ``"s m-1"``.
    """
    try:
        y, vu = Y_UNITS[quantity], V_UNITS[velocity]
    except KeyError:
        raise ConfigError(
            f"unknown quantity {quantity!r} or velocity {velocity!r}; "
            f"choose {sorted(Y_UNITS)} and {sorted(V_UNITS)}"
        ) from None
    inv = "s m-1" if velocity == "linear" else "s rad-1"
    if kind == "level":
        return y
    if kind == "viscous":
        return inv if y == "1" else f"{y} {inv}"
    if kind == "inv_speed":
        return inv
    if kind == "speed":
        return vu
    if kind == "shape":
        return "1"
    raise ConfigError(f"unknown parameter kind {kind!r}; choose one of {sorted(KINDS)}")


@dataclass(frozen=True)
class Friction:
    """A law of the registry together with its parameter values and units.

    The one object every stage passes around once a law has values: the virtual rig's truth,
    the identification's result (``params.json``), the brake model's friction, the calibration
    and the diagnosis. ``values`` are in the law's argument order (:attr:`FrictionLaw.names`).

    Parameters
    ----------
    law
        The registry entry (:data:`LAWS`).
    values
        Parameter values in ``law.names`` order.
    quantity
        What ``y`` is: ``"mu"`` (friction coefficient [1], the pipeline's contract),
        ``"force"`` [N] or ``"torque"`` [N m].
    velocity
        ``"linear"``: ``v`` is the sliding speed [m s-1] (the pipeline's contract);
        ``"rotary"``: ``v`` is an angular speed [rad s-1].

    Examples
    --------
    >>> f = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.1, "beta": 15.6})
    >>> round(float(f(1.0)), 4), f.units["alpha"]
    (0.5665, 's m-1')
    """

    law: FrictionLaw
    values: tuple[float, ...]
    quantity: str = "mu"
    velocity: str = "linear"

    def __post_init__(self) -> None:
        if len(self.values) != self.law.k:
            raise ConfigError(
                f"friction law {self.law.name!r} needs {self.law.k} values ({list(self.law.names)}), "
                f"got {len(self.values)}"
            )
        for n, x in zip(self.law.names, self.values, strict=True):
            if not (isinstance(x, float) and math.isfinite(x)):
                raise ConfigError(
                    f"friction law {self.law.name!r}: parameter {n!r} must be a finite number, got {x!r}"
                )
        param_unit("level", self.quantity, self.velocity)  # validates quantity and velocity

    # -------------------------------------------------------------- construction
    @classmethod
    def of(
        cls,
        name: str,
        values: Mapping[str, float] | Sequence[float] | ArrayLike,
        quantity: str = "mu",
        velocity: str = "linear",
        where: str = "friction",
    ) -> Friction:
        """Law ``name`` with ``values`` (a mapping by parameter name, or a vector in argument order).

        A mapping must name every parameter of the law and nothing else; ``where`` (a file or a
        config key) is put in front of the error message. Raises :class:`ConfigError` naming
        the law and the parameter.
        """
        law = get_law(name)
        if isinstance(values, Mapping):
            missing = [n for n in law.names if n not in values]
            extra = [n for n in values if n not in law.names]
            if missing or extra:
                raise ConfigError(
                    f"{where}: law {name!r} has parameters {list(law.names)}; "
                    + (f"missing {missing}" if missing else "")
                    + ("; " if missing and extra else "")
                    + (f"unknown {extra}" if extra else "")
                )
            raw = [values[n] for n in law.names]
        else:
            raw = list(np.asarray(values, dtype=float).ravel())
        vals = []
        for n, x in zip(law.names, raw, strict=False):
            if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating):
                raise ConfigError(f"{where}: parameter {n!r} of law {name!r} must be a number, got {x!r}")
            vals.append(float(x))
        try:
            return cls(law, tuple(vals), quantity, velocity)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None

    @classmethod
    def from_document(cls, doc: Mapping[str, object], path: str = "<params>") -> Friction:
        """From a ``params.json``-style document ``{"model", "params"[, "quantity", "velocity"]}``.

        ``velocity`` is ``"linear"`` or ``"rotary"``, or one of the descriptions the pipeline's
        writers give the sliding speed in m/s (:data:`VELOCITY_DESCRIPTIONS`: the identification's
        ``params.json``, the identify CLI, the virtual rig's truth file), read as ``"linear"``.
        Raises :class:`~brakefiv.errors.InputDataError` naming ``path`` and the key.
        """
        from brakefiv.errors import InputDataError

        name = doc.get("model")
        if not isinstance(name, str) or name not in LAWS:
            raise InputDataError(f"{path}: key 'model' must be one of {sorted(LAWS)}, got {name!r}")
        prm = doc.get("params")
        if not isinstance(prm, Mapping):
            raise InputDataError(f"{path}: missing object 'params'")
        try:
            return cls.of(
                name,
                dict(prm),
                quantity=str(doc.get("quantity", "mu")),
                velocity=VELOCITY_DESCRIPTIONS.get(
                    str(doc.get("velocity", "linear")), str(doc.get("velocity"))
                ),
                where=f"{path}: params",
            )
        except ConfigError as exc:
            raise InputDataError(str(exc)) from None

    @classmethod
    def from_config(
        cls, cfg: Mapping[str, object], where: str = "friction", default: str = "stribeck"
    ) -> Friction:
        """From a config block ``{law: <name>, <parameter>: <value>, ...}`` (a friction coefficient law of
        the sliding speed [m s-1]).

        ``law`` may be omitted: then the law is ``default`` (eq. (1) for the virtual rig, so that
        ``{mu_s, mu_k, alpha, beta}`` stays valid). Raises :class:`ConfigError` naming ``where``, the law
        and the parameter.
        """
        if not isinstance(cfg, Mapping):
            raise ConfigError(
                f"{where}: expected a mapping {{law: <name>, <parameter>: <value>}}, got {cfg!r}"
            )
        values = dict(cfg)
        name = values.pop("law", default)
        if not isinstance(name, str) or name not in LAWS:
            raise ConfigError(f"{where}.law: unknown friction law {name!r}; choose one of {sorted(LAWS)}")
        return cls.of(name, values, where=where)

    def to_document(self) -> dict[str, object]:
        """``{"model", "params", "units", "quantity", "velocity"}``: the inverse of :meth:`from_document`."""
        return {
            "model": self.law.name,
            "params": self.as_dict(),
            "units": self.units,
            "quantity": self.quantity,
            "velocity": self.velocity,
        }

    def replace(self, **values: float) -> Friction:
        """Copy with some parameters changed (by name); raises :class:`ConfigError` for an unknown name."""
        return Friction.of(self.law.name, self.as_dict() | values, self.quantity, self.velocity)

    # -------------------------------------------------------------- access
    @property
    def name(self) -> str:
        """The law's registry name."""
        return self.law.name

    @property
    def names(self) -> tuple[str, ...]:
        """Parameter names in argument order."""
        return self.law.names

    @property
    def theta(self) -> Array:
        """Parameter vector in argument order (the evaluators' ``theta``)."""
        return np.array(self.values, dtype=float)

    @property
    def units(self) -> dict[str, str]:
        """``{parameter: unit}`` (:func:`param_unit`)."""
        return {p.name: param_unit(p.kind, self.quantity, self.velocity) for p in self.law.params}

    def as_dict(self) -> dict[str, float]:
        """``{parameter: value}`` in argument order."""
        return dict(zip(self.law.names, self.values, strict=True))

    def __getitem__(self, name: str) -> float:
        try:
            return self.values[self.law.names.index(name)]
        except ValueError:
            raise KeyError(
                f"law {self.law.name!r} has no parameter {name!r} (has {list(self.law.names)})"
            ) from None

    def __contains__(self, name: object) -> bool:
        return name in self.law.names

    def get(self, name: str, default: float | None = None) -> float | None:
        """Value of ``name``, or ``default`` when the law has no such parameter."""
        return self[name] if name in self.law.names else default

    # -------------------------------------------------------------- evaluation
    def __call__(self, v: ArrayLike) -> Array:
        """Friction ``y(v)`` (numpy, any shape of ``v``)."""
        vv = np.asarray(v, dtype=float)
        return np.asarray(self.law.func(self.theta, vv.ravel()), dtype=float).reshape(vv.shape)

    mu = __call__

    def slope(self, v: ArrayLike) -> Array:
        """``d y / d v`` at ``v`` (numpy, any shape of ``v``)."""
        vv = np.asarray(v, dtype=float)
        return np.asarray(self.law.slope(self.theta, vv.ravel()), dtype=float).reshape(vv.shape)

    def smooth(self, v: ArrayLike, v_e: float) -> Array:
        """``y(v)`` with the sign function regularised at ``v_e`` [m s-1] (:func:`sign_smooth`).

        What the brake model and the virtual rig integrate. A law without a sign function
        (eq. (1) and its viscous extension) is evaluated exactly as :meth:`__call__`.
        """
        if not self.law.sign:
            return self(v)
        vv = np.asarray(v, dtype=float)
        y = self.law.func(self.theta, vv.ravel(), float(v_e))
        return np.asarray(y, dtype=float).reshape(vv.shape)

    def smooth_slope(self, v: ArrayLike, v_e: float) -> Array:
        """``d y / d v`` of :meth:`smooth` at ``v`` (as :meth:`slope` for a law without a sign function)."""
        if not self.law.sign:
            return self.slope(v)
        vv = np.asarray(v, dtype=float)
        d = self.law.slope(self.theta, vv.ravel(), float(v_e))
        return np.asarray(d, dtype=float).reshape(vv.shape)

    def table(self) -> dict[str, float]:
        """``{parameter: value}`` in table order (:attr:`FrictionLaw.table_names`)."""
        return {n: self[n] for n in self.law.table_names}

    def clip(self) -> Friction:
        """Copy with the values clipped to the law's physical bounds (:meth:`FrictionLaw.clip`)."""
        return Friction(self.law, self.law.clip(self.values), self.quantity, self.velocity)

    # -------------------------------------------------------------- compiled kernels
    @property
    def kernel_code(self) -> int:
        """The law's code in :func:`law_jit` / :func:`law_slope_jit`."""
        return KERNEL_CODES[self.law.name]

    def kernel_vector(self) -> Array:
        """The values padded to :data:`MAX_LAW_PARAMS` slots (unused: 0), for a kernel's parameter vector."""
        out = np.zeros(MAX_LAW_PARAMS)
        out[: self.law.k] = self.values
        return out

    def __repr__(self) -> str:
        return f"Friction({self.describe(17)}; quantity={self.quantity!r}, velocity={self.velocity!r})"

    def describe(self, digits: int = 4) -> str:
        """One line: ``law: name = value unit, ...``."""
        u = self.units
        parts = [
            f"{n} = {x:.{digits}g}" + ("" if u[n] == "1" else f" {u[n]}") for n, x in self.as_dict().items()
        ]
        return f"{self.law.name}: " + ", ".join(parts)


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
