"""Candidate laws of the selection: the registry's laws and every nested form their limits give.

A :class:`Candidate` is a law of :data:`brakefiv.laws.LAWS` with some parameters held at a value
(``F_v = 0``) or tied to another (``mu_s = mu_k``). Its nested forms come from the laws' own
data, :attr:`brakefiv.laws.FrictionLaw.limits` (no law is named in this module): a limit either
holds parameters of the same law (``F_v -> 0``: no viscous term) or turns the law into another
(``beta -> inf``: eq. (1) becomes Armstrong-Helouvry's map with ``delta = 1``; ``F_s -> F_c``:
Coulomb + viscous). :func:`lattice` closes the registry under its limits.

Coordinates (what the optimiser moves), with a box from the data's scale (``Y = max |y|``,
``V = max |v|``, ``v_min`` = the smallest non-zero ``|v|``):

=============  ======================  ==============================  ===================================
kind           coordinate              box                             sides that are physical limits
=============  ======================  ==============================  ===================================
level          the value               ``[0, 10 Y]``                   0 (a friction level is >= 0)
hump excess    ``F_s - F_c >= 0``      ``[0, 10 Y]``                   0 (no hump); the law's semantics
viscous        the value               ``[0, 10 Y / V]``               0 (viscous friction dissipates)
inverse speed  ``ln(alpha)``, ...      ``[1e-3 / V, 1e3 / v_min]``     0 and infinity where a limit says so
speed          ``ln(v_s)``             ``[1e-3 v_min, 1e3 V]``         0 and infinity where a limit says so
shape          ``ln(delta)``           ``[0.1, 10]``                   none
=============  ======================  ==============================  ===================================

Upper level and viscous bounds, and shape bounds, are no physical limits: they are wide, and a
fit that ends on one of them has failed (:mod:`brakefiv.identify.select`). A rate or speed box
spans six decades beyond the data, so its ends stand for 0 and infinity.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.laws import LAWS, FrictionLaw, Limit, get_law

__all__ = ["Candidate", "Coord", "Scale", "lattice", "reduce"]

Array = NDArray[np.float64]

#: widths of the boxes (see the module docstring)
LEVEL_TOP = 10.0
RATE_DECADES = 3.0
SHAPE_BOX = (0.1, 10.0)


@dataclass(frozen=True)
class Scale:
    """Scales of a record: ``y`` = max |y|, ``v`` = max |v|, ``v_min`` = smallest non-zero |v|."""

    y: float
    v: float
    v_min: float

    @classmethod
    def of(cls, v: ArrayLike, y: ArrayLike) -> Scale:
        av = np.abs(np.asarray(v, dtype=float))
        ys = float(np.max(np.abs(np.asarray(y, dtype=float))))
        vs = float(av.max())
        nz = av[av > 0]
        v_min = max(float(nz.min()) if nz.size else vs, 1e-9 * vs)
        return cls(y=ys, v=vs, v_min=v_min)


@dataclass(frozen=True)
class Coord:
    """One free coordinate of a candidate.

    ``param`` is the law parameter it sets; ``kind`` its :data:`brakefiv.laws.KINDS` kind or
    ``"excess"`` (``param = base + z``); ``log``: ``param = exp(z)``; ``lower`` / ``upper``: the
    limit (:class:`~brakefiv.laws.Limit`) each side of the box stands for, ``"physical"`` (a
    physical bound with no simpler law: a level at 0) or ``None`` (not physical: must not bind).
    """

    param: str
    kind: str
    log: bool
    base: str | None = None
    lower: Limit | str | None = None
    upper: Limit | str | None = None


def _fmt(x: float | str) -> str:
    return x if isinstance(x, str) else f"{x:g}"


@dataclass(frozen=True)
class Candidate:
    """A registry law with some parameters held.

    ``fixed``: parameter -> value, or -> the name of another parameter it equals (a tie).
    """

    law: FrictionLaw
    fixed: tuple[tuple[str, float | str], ...] = ()

    # -------------------------------------------------------------- identity
    @classmethod
    def of(cls, law: str | FrictionLaw, fixed: Mapping[str, float | str] | None = None) -> Candidate:
        lw = get_law(law) if isinstance(law, str) else law
        items = dict(fixed or {})
        bad = [p for p in items if p not in lw.names]
        if bad:
            raise ValueError(f"law {lw.name!r} has no parameters {bad}")
        order = {n: i for i, n in enumerate(lw.names)}
        return cls(lw, tuple(sorted(((p, _norm(x)) for p, x in items.items()), key=lambda kv: order[kv[0]])))

    @property
    def held(self) -> dict[str, float | str]:
        return dict(self.fixed)

    @property
    def name(self) -> str:
        """``law`` or ``law[p=value, q=r]`` (held parameters)."""
        if not self.fixed:
            return self.law.name
        return f"{self.law.name}[" + ", ".join(f"{p}={_fmt(x)}" for p, x in self.fixed) + "]"

    def __str__(self) -> str:
        return self.name

    # -------------------------------------------------------------- coordinates
    @property
    def free(self) -> tuple[str, ...]:
        """Law parameters the optimiser sets (in law order)."""
        held = self.held
        return tuple(n for n in self.law.names if n not in held)

    @property
    def k(self) -> int:
        """Number of free parameters."""
        return len(self.free)

    def hump(self) -> Limit | None:
        """The hump limit whose excess is a coordinate (both of its parameters free), else None."""
        free = set(self.free)
        for lim in self.law.limits:
            if lim.term == "hump" and lim.tie and lim.param in free and lim.at in free:
                return lim
        return None

    def coords(self, primary: str | None = None) -> tuple[Coord, ...]:
        """The free coordinates. ``primary`` = the hump parameter (``F_s``) makes it the
        coordinate and the kinetic level its base minus a deficit (for its profile)."""
        hump = self.hump()
        kinds = {p.name: p.kind for p in self.law.params}
        out = []
        for name in self.free:
            kind = kinds[name]
            lo: Limit | str | None
            if hump is not None and name == (hump.at if primary == hump.param else hump.param):
                if primary == hump.param:  # coordinate F_s, base F_c = F_s - deficit
                    out.append(Coord(name, "deficit", False, hump.param, hump, None))
                else:
                    out.append(Coord(name, "excess", False, hump.at, hump, None))
                continue
            if kind in ("level", "viscous"):
                lo = self._limit(name, "0") or "physical"
                out.append(Coord(name, kind, False, None, lo, None))
            elif kind in ("inv_speed", "speed"):
                out.append(Coord(name, kind, True, None, self._limit(name, "0"), self._limit(name, "inf")))
            else:
                out.append(Coord(name, kind, True, None, None, None))
        # a coordinate with a base needs its base set first
        return tuple(sorted(out, key=lambda c: c.base is not None))

    def _limit(self, name: str, at: str) -> Limit | None:
        for lim in self.law.limits:
            if lim.param == name and lim.at == at:
                return lim
        return None

    def box(self, scale: Scale, coords: tuple[Coord, ...] | None = None) -> tuple[Array, Array]:
        """``(lo, hi)`` of the coordinates (see the module docstring)."""
        lo, hi = [], []
        for c in coords or self.coords():
            if c.kind in ("level", "excess", "deficit"):
                lo.append(0.0)
                hi.append(LEVEL_TOP * scale.y)
            elif c.kind == "viscous":
                lo.append(0.0)
                hi.append(LEVEL_TOP * scale.y / scale.v)
            elif c.kind == "inv_speed":
                lo.append(math.log(10**-RATE_DECADES / scale.v))
                hi.append(math.log(10**RATE_DECADES / scale.v_min))
            elif c.kind == "speed":
                lo.append(math.log(10**-RATE_DECADES * scale.v_min))
                hi.append(math.log(10**RATE_DECADES * scale.v))
            else:
                lo.append(math.log(SHAPE_BOX[0]))
                hi.append(math.log(SHAPE_BOX[1]))
        return np.array(lo), np.array(hi)

    def theta(self, z: ArrayLike, coords: tuple[Coord, ...] | None = None) -> Array:
        """Law parameters (law order) of coordinates ``z``."""
        cs = coords or self.coords()
        z = np.asarray(z, dtype=float)
        idx = {n: i for i, n in enumerate(self.law.names)}
        th = np.zeros(self.law.k)
        for c, x in zip(cs, z, strict=True):
            if c.kind == "excess":
                th[idx[c.param]] = th[idx[c.base]] + x  # type: ignore[index]
            elif c.kind == "deficit":
                th[idx[c.param]] = th[idx[c.base]] - x  # type: ignore[index]
            else:
                th[idx[c.param]] = math.exp(x) if c.log else x
        for p, x in self.fixed:
            if not isinstance(x, str):
                th[idx[p]] = x
        for p, x in self.fixed:
            if isinstance(x, str):
                th[idx[p]] = th[idx[x]]
        return th

    def z_of(self, theta: ArrayLike, coords: tuple[Coord, ...] | None = None) -> Array:
        """Coordinates of law parameters ``theta`` (law order); the inverse of :meth:`theta`."""
        cs = coords or self.coords()
        th = np.asarray(theta, dtype=float)
        idx = {n: i for i, n in enumerate(self.law.names)}
        out = []
        for c in cs:
            x = th[idx[c.param]]
            if c.kind == "excess":
                out.append(x - th[idx[c.base]])  # type: ignore[index]
            elif c.kind == "deficit":
                out.append(th[idx[c.base]] - x)  # type: ignore[index]
            elif c.log:
                out.append(math.log(max(x, 1e-300)))
            else:
                out.append(x)
        return np.array(out)

    def __call__(self, z: ArrayLike, v: ArrayLike, coords: tuple[Coord, ...] | None = None) -> Array:
        """Friction at ``v`` for coordinates ``z``."""
        return np.asarray(self.law.func(self.theta(z, coords), np.asarray(v, dtype=float)), dtype=float)

    def starts(self, v: ArrayLike, y: ArrayLike, scale: Scale, extra: int = 3, seed: int = 0) -> list[Array]:
        """Starting coordinates: the law's data-derived starts (:meth:`FrictionLaw.starts`) projected
        onto this candidate, plus ``extra`` seeded perturbations of the first (at least 4 starts)."""
        from brakefiv.laws import data_scale

        lo, hi = self.box(scale)
        eps = 1e-6 * (hi - lo)
        seen: list[Array] = []
        for th in self.law.starts(v, y, data_scale(v, y)):
            th = np.array(th, dtype=float)
            for p, x in self.fixed:  # a held parameter keeps its value
                if not isinstance(x, str):
                    th[self.law.names.index(p)] = x
            z = np.clip(self.z_of(th), lo + eps, hi - eps)
            if not any(np.allclose(z, s) for s in seen):
                seen.append(z)
        rng = np.random.default_rng(seed)
        cs = self.coords()
        base = seen[0]
        n_extra = max(extra, 4 - len(seen))
        for _ in range(n_extra):
            z = base.copy()
            for i, c in enumerate(cs):
                if c.log:
                    z[i] += rng.normal(0.0, 1.5)
                else:
                    z[i] = max(z[i], 0.02 * scale.y) * rng.uniform(0.3, 1.7)
            seen.append(np.clip(z, lo + eps, hi - eps))
        return seen

    # -------------------------------------------------------------- semantics
    def terms(self) -> dict[str, bool]:
        """Which physical terms the candidate holds: ``hump``, ``viscous``, ``regularisation`` (tanh)."""
        free = set(self.free)
        law_terms: dict[str, bool] = {}
        for lim in self.law.limits:
            if lim.term in ("hump", "viscous", "regularisation"):
                present = lim.param in free and (not lim.tie or lim.at in free)
                law_terms[lim.term] = law_terms.get(lim.term, False) or present
        return {t: law_terms.get(t, False) for t in ("hump", "viscous", "regularisation")}

    def applicable(self) -> list[Limit]:
        """The limits of the law that reduce this candidate (their parameter is free)."""
        free = set(self.free)
        return [lim for lim in self.law.limits if lim.param in free and (not lim.tie or lim.at in free)]


def _norm(x: Any) -> float | str:
    if isinstance(x, str):
        return x
    return float(x)


def _holds(fixed: Mapping[str, float | str], lim: Limit) -> bool:
    """The held parameters already put ``lim.param`` at its limit."""
    if lim.param not in fixed:
        return False
    x = fixed[lim.param]
    if lim.tie:
        return x == lim.at
    return lim.at == "0" and x == 0.0


def reduce(c: Candidate, lim: Limit) -> Candidate:
    """The candidate ``c`` at the limit ``lim`` of its law, reduced as far as its held parameters say."""
    if not lim.law:
        return _canonical(c.law, c.held | dict(lim.fixed))
    target = get_law(lim.law)
    fixed: dict[str, float | str] = {}
    for p, x in c.fixed:
        if p not in lim.rename:
            continue  # loses its meaning at the limit
        if isinstance(x, str):
            if x not in lim.rename:
                continue
            fixed[lim.rename[p]] = lim.rename[x]
        else:
            fixed[lim.rename[p]] = x
    return _canonical(target, fixed | dict(lim.fixed))


def _canonical(law: FrictionLaw, fixed: dict[str, float | str]) -> Candidate:
    for lim in law.limits:
        if _holds(fixed, lim):
            if lim.law:
                return reduce(Candidate.of(law, fixed), lim)
            merged = fixed | dict(lim.fixed)
            if merged != fixed:
                return _canonical(law, merged)
    return Candidate.of(law, fixed)


def lattice(laws: list[str] | None = None) -> list[Candidate]:
    """Every candidate the registry's limits reach from ``laws`` (default all), simplest first.

    Ties in size are in registry order, then by name. A form without free parameters (no
    friction at all) is no candidate.
    """
    todo = [Candidate.of(LAWS[n]) for n in (laws or list(LAWS))]
    seen: dict[str, Candidate] = {}
    while todo:
        c = todo.pop()
        if c.name in seen:
            continue
        seen[c.name] = c
        for lim in c.applicable():
            todo.append(reduce(c, lim))
    order = {n: i for i, n in enumerate(LAWS)}
    return sorted((c for c in seen.values() if c.k > 0), key=lambda c: (c.k, order[c.law.name], c.name))
