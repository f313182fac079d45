"""Friction-law families for identification (Wang et al. 2026, eq. 1).

Every model is a :class:`FrictionModel`: a name, ordered parameter names, default
bounds (lower bound ``L`` and span ``U`` as in paper A eq. 2), order constraints
(``mu_s > mu_k``) and a vectorised evaluator. The evaluator takes parameters of
shape ``(k,)`` or ``(P, k)`` (a whole GA population) and velocities of shape
``(n,)`` and returns ``(n,)`` or ``(P, n)``.

Velocity ``v`` is the sliding speed at the friction radius in m/s (see
``docs/identification.md`` for why this reading).

Adding a model: write its evaluator and register a :class:`FrictionModel` in
:data:`MODELS`; the GA, refinement, uncertainty, comparison and CLI pick it up.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.errors import ConfigError

Array = NDArray[np.float64]


def stribeck(theta: ArrayLike, v: ArrayLike) -> Array:
    """Stribeck law of paper A eq. (1) (Wang et al. 2026).

    ``mu(v) = (mu_k + (mu_s - mu_k) exp(-alpha |v|)) tanh(beta v)``

    Parameters
    ----------
    theta
        ``[mu_k, mu_s, alpha, beta]`` (paper's order; ``[1], [1], [s m-1], [s m-1]``),
        shape ``(4,)`` or ``(P, 4)``.
    v
        sliding speed [m s-1], shape ``(n,)``.

    Returns
    -------
    Friction coefficient [1], shape ``(n,)`` or ``(P, n)``.
    """
    th = np.asarray(theta, dtype=float)
    vv = np.asarray(v, dtype=float)
    mu_k, mu_s, alpha, beta = (th[..., i, None] for i in range(4))
    out = (mu_k + (mu_s - mu_k) * np.exp(-alpha * np.abs(vv))) * np.tanh(beta * vv)
    return out


def stribeck_viscous(theta: ArrayLike, v: ArrayLike) -> Array:
    """Paper A eq. (1) plus a viscous term linear in ``v``.

    ``mu(v) = (mu_k + (mu_s - mu_k) exp(-alpha |v|)) tanh(beta v) + sigma v``

    ``theta = [mu_k, mu_s, alpha, beta, sigma]``, sigma in [s m-1].
    """
    th = np.asarray(theta, dtype=float)
    vv = np.asarray(v, dtype=float)
    return stribeck(th[..., :4], vv) + th[..., 4, None] * vv


@dataclass(frozen=True)
class FrictionModel:
    """One friction-law family with its parameter space.

    ``lower`` and ``span`` are the defaults of paper A eq. (2): an initial
    individual is ``lower + span * R`` with ``R ~ U(0, 1)``; the search box is
    ``[lower, lower + span]``. ``greater`` lists pairs ``(a, b)`` meaning
    parameter ``a`` must exceed parameter ``b`` (``mu_s > mu_k``).
    """

    name: str
    params: tuple[str, ...]
    units: tuple[str, ...]
    lower: tuple[float, ...]
    span: tuple[float, ...]
    func: Callable[[ArrayLike, ArrayLike], Array]
    greater: tuple[tuple[str, str], ...] = ()
    description: str = ""
    nested_in: str | None = None
    extra: dict[str, str] = field(default_factory=dict)

    @property
    def k(self) -> int:
        """Number of parameters."""
        return len(self.params)

    def __call__(self, theta: ArrayLike, v: ArrayLike) -> Array:
        return self.func(theta, v)

    def index(self, name: str) -> int:
        return self.params.index(name)

    def bounds(self, overrides: dict[str, tuple[float, float]] | None = None) -> tuple[Array, Array]:
        """Search box ``(lo, hi)``; ``overrides`` maps a parameter to ``(lo, hi)``."""
        lo = np.array(self.lower, dtype=float)
        hi = lo + np.array(self.span, dtype=float)
        for name, (a, b) in (overrides or {}).items():
            if name not in self.params:
                raise ConfigError(
                    f"bounds: unknown parameter {name!r} for model {self.name!r} (has {list(self.params)})"
                )
            if not (np.isfinite(a) and np.isfinite(b) and b > a):
                raise ConfigError(f"bounds: parameter {name!r} needs finite lower < upper, got {a}, {b}")
            i = self.index(name)
            lo[i], hi[i] = float(a), float(b)
        return lo, hi

    def as_dict(self, theta: ArrayLike) -> dict[str, float]:
        th = np.asarray(theta, dtype=float)
        return {p: float(x) for p, x in zip(self.params, th, strict=True)}


MODELS: dict[str, FrictionModel] = {
    "stribeck": FrictionModel(
        name="stribeck",
        params=("mu_k", "mu_s", "alpha", "beta"),
        units=("1", "1", "s m-1", "s m-1"),
        lower=(0.3, 0.5, 0.1, 0.1),
        span=(0.2, 1.5, 9.9, 29.9),
        func=stribeck,
        greater=(("mu_s", "mu_k"),),
        description="(mu_k + (mu_s - mu_k) exp(-alpha|v|)) tanh(beta v), Wang et al. 2026 eq. (1)",
    ),
    "stribeck_viscous": FrictionModel(
        name="stribeck_viscous",
        params=("mu_k", "mu_s", "alpha", "beta", "sigma"),
        units=("1", "1", "s m-1", "s m-1", "s m-1"),
        lower=(0.3, 0.5, 0.1, 0.1, -0.05),
        span=(0.2, 1.5, 9.9, 29.9, 0.15),
        func=stribeck_viscous,
        greater=(("mu_s", "mu_k"),),
        description="eq. (1) + sigma v (viscous term linear in sliding speed)",
        nested_in="stribeck",
    ),
}


def get_model(name: str) -> FrictionModel:
    """Look a model up by name; raises :class:`ConfigError` naming the choices."""
    try:
        return MODELS[name]
    except KeyError:
        raise ConfigError(f"unknown friction model {name!r}; choose one of {sorted(MODELS)}") from None


def with_bounds(
    model: FrictionModel, lower: ArrayLike | None = None, span: ArrayLike | None = None
) -> FrictionModel:
    """Copy of ``model`` with other default ``lower``/``span`` vectors (config overrides)."""
    lo = tuple(float(x) for x in (model.lower if lower is None else lower))
    sp = tuple(float(x) for x in (model.span if span is None else span))
    if len(lo) != model.k or len(sp) != model.k:
        raise ConfigError(
            f"model {model.name!r}: lower/span need {model.k} entries ({list(model.params)}), "
            f"got {len(lo)} and {len(sp)}"
        )
    if any(s <= 0 for s in sp):
        raise ConfigError(f"model {model.name!r}: every span must be > 0, got {list(sp)}")
    return FrictionModel(
        name=model.name,
        params=model.params,
        units=model.units,
        lower=lo,
        span=sp,
        func=model.func,
        greater=model.greater,
        description=model.description,
        nested_in=model.nested_in,
    )
