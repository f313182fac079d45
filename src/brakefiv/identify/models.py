"""Friction-law families for identification, built on the registry :mod:`brakefiv.laws`.

Every model is a :class:`FrictionModel`: a law of the registry (its evaluator,
parameter names and order constraints) plus a search box. The evaluator takes
parameters of shape ``(k,)`` or ``(P, k)`` (a whole GA population) and velocities
of shape ``(n,)`` and returns ``(n,)`` or ``(P, n)``.

Search boxes: paper A's eq. (2) gives a lower bound ``L`` and a span ``U`` for
eq. (1) on friction-coefficient data (``stribeck``, ``stribeck_viscous``; used by
the workflow with the values of the config). Every other fit takes its box from
the data's scale (:meth:`FrictionModel.data_bounds`, :meth:`FrictionLaw.default_bounds`).

Velocity ``v`` is the sliding speed at the friction radius in m/s (see
``docs/identification.md`` for why this reading).

Adding a model: register its law in :data:`brakefiv.laws.LAWS`; the GA,
refinement, uncertainty, comparison and CLI pick it up.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from brakefiv.errors import ConfigError
from brakefiv.laws import LAWS, FrictionLaw, data_scale

__all__ = [
    "MODELS",
    "PAPER_MODELS",
    "FrictionModel",
    "get_model",
    "stribeck",
    "stribeck_viscous",
    "with_bounds",
]

Array = NDArray[np.float64]


def stribeck(theta: ArrayLike, v: ArrayLike) -> Array:
    """Paper A eq. (1) with ``theta = [mu_k, mu_s, alpha, beta]`` (registry law ``stribeck``).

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
    return LAWS["stribeck"].func(theta, v)


def stribeck_viscous(theta: ArrayLike, v: ArrayLike) -> Array:
    """Paper A eq. (1) plus ``c_v v``; ``theta = [mu_k, mu_s, alpha, beta, c_v]``, c_v [s m-1]."""
    return LAWS["stribeck_viscous"].func(theta, v)


@dataclass(frozen=True)
class FrictionModel:
    """One friction-law family with its parameter space.

    ``lower`` and ``span`` are the defaults of paper A eq. (2) when the model has
    them: an initial individual is ``lower + span * R`` with ``R ~ U(0, 1)``; the
    search box is ``[lower, lower + span]``. Models without paper defaults
    (``lower = None``) take their box from the data (:meth:`data_bounds`).
    ``greater`` lists pairs ``(a, b)`` meaning parameter ``a`` must exceed ``b``.
    """

    name: str
    params: tuple[str, ...]
    units: tuple[str, ...]
    lower: tuple[float, ...] | None
    span: tuple[float, ...] | None
    func: Callable[[ArrayLike, ArrayLike], Array]
    greater: tuple[tuple[str, str], ...] = ()
    description: str = ""
    nested_in: str | None = None
    extra: dict[str, str] = field(default_factory=dict)

    @property
    def k(self) -> int:
        """Number of parameters."""
        return len(self.params)

    @property
    def law(self) -> FrictionLaw:
        """The registry law behind this model."""
        return LAWS[self.name]

    def __call__(self, theta: ArrayLike, v: ArrayLike) -> Array:
        return self.func(theta, v)

    def index(self, name: str) -> int:
        """Position of parameter ``name`` in ``params``."""
        return self.params.index(name)

    def units_for(self, quantity: str) -> dict[str, str]:
        """``{parameter: unit}`` for ``quantity`` ``"mu"`` or ``"force"``."""
        return self.law.units("force" if quantity in ("force", "friction_force") else "mu")

    def _override(
        self, lo: Array, hi: Array, overrides: dict[str, tuple[float, float]] | None
    ) -> tuple[Array, Array]:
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

    def bounds(self, overrides: dict[str, tuple[float, float]] | None = None) -> tuple[Array, Array]:
        """Paper A's search box ``(lo, hi)``; ``overrides`` maps a parameter to ``(lo, hi)``.

        Raises :class:`ConfigError` for a model without paper defaults (use
        :meth:`data_bounds`).
        """
        if self.lower is None or self.span is None:
            raise ConfigError(
                f"model {self.name!r} has no fixed default bounds; they come from the data (data_bounds)"
            )
        lo = np.array(self.lower, dtype=float)
        hi = lo + np.array(self.span, dtype=float)
        return self._override(lo, hi, overrides)

    def data_bounds(
        self, v: ArrayLike, y: ArrayLike, overrides: dict[str, tuple[float, float]] | None = None
    ) -> tuple[Array, Array]:
        """Search box from the data's scale (:meth:`brakefiv.laws.FrictionLaw.default_bounds`)."""
        lo, hi = self.law.default_bounds(data_scale(v, y))
        return self._override(lo, hi, overrides)

    def as_dict(self, theta: ArrayLike) -> dict[str, float]:
        """``{parameter: value}`` of a parameter vector."""
        th = np.asarray(theta, dtype=float)
        return {p: float(x) for p, x in zip(self.params, th, strict=True)}


#: paper A eq. (2) defaults (lower L, span U) of the laws the paper's GA searches
PAPER_BOX: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "stribeck": ((0.3, 0.5, 0.1, 0.1), (0.2, 1.5, 9.9, 29.9)),
    "stribeck_viscous": ((0.3, 0.5, 0.1, 0.1, -0.05), (0.2, 1.5, 9.9, 29.9, 0.15)),
}


def _model(law: FrictionLaw) -> FrictionModel:
    box = PAPER_BOX.get(law.name)
    return FrictionModel(
        name=law.name,
        params=law.names,
        units=tuple(p.unit("mu") for p in law.params),
        lower=box[0] if box else None,
        span=box[1] if box else None,
        func=law.func,
        greater=law.greater,
        description=f"{law.description}, {law.reference}",
        nested_in=law.nested_in,
    )


MODELS: dict[str, FrictionModel] = {name: _model(law) for name, law in LAWS.items()}

#: the models of the workflow's identification stage (paper A's law and its viscous extension)
PAPER_MODELS = ("stribeck", "stribeck_viscous")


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
    if (lower is None and model.lower is None) or (span is None and model.span is None):
        raise ConfigError(f"model {model.name!r}: lower and span are both needed (no paper defaults)")
    lo = tuple(float(x) for x in (model.lower if lower is None else lower))
    sp = tuple(float(x) for x in (model.span if span is None else span))
    if len(lo) != model.k or len(sp) != model.k:
        raise ConfigError(
            f"model {model.name!r}: lower/span need {model.k} entries ({list(model.params)}), "
            f"got {len(lo)} and {len(sp)}"
        )
    if any(s <= 0 for s in sp):
        raise ConfigError(f"model {model.name!r}: every span must be > 0, got {list(sp)}")
    return replace(model, lower=lo, span=sp)
