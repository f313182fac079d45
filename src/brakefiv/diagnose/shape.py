"""The rival outside the vocabulary: the shape of the baseline law's falling branch.

A cause named without its own direct test (by elimination, :mod:`brakefiv.diagnose.naming`)
must beat every rival that could leave its signature, and one rival is not a cause at all: the
baseline law may simply have the wrong shape. On the second generator, whose friction law decays
as a rational function (a long tail), the exponential branch of eq. (1) leaves a residual that a
viscous term absorbs by trading off against the decay rate (held-out gain 0.05 on a null case,
c_v 0.006 s m-1, with a fitted curve that still falls over every measured speed). This module
gives that rival a term of its own, a second, stretched decay of the steady curve,

    S(v) + d exp(-(v / v_d)^delta),   d >= 0, v_d within the stops' speeds, 0.25 <= delta <= 2,

which adds any monotonically falling shape (short or long tail) but never makes friction rise
with speed. A cause whose held-out gain survives against the baseline with this term is more
than a reshaped falling branch: a steady curve that rises (viscous friction), or an effect no
steady curve has (a drift at constant speed, a lag).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from brakefiv.diagnose.friction import Parameter
from brakefiv.diagnose.series import Condition

__all__ = ["ShapeTerm"]


@dataclass(frozen=True)
class ShapeTerm:
    """A falling term d exp(-(v / v_d)^delta) of the steady curve, v_d in [``v_lo``, ``v_hi``] [m s-1]."""

    v_lo: float
    v_hi: float
    name: str = "baseline_shape"
    stage: str = "steady"
    free_levels: bool = False
    description: str = "the baseline law's falling branch has another shape (d exp(-(v / v_d)^delta), d >= 0)"

    def parameters(self, use_disc_temperature: bool) -> dict[str, Parameter]:
        mid = float(np.sqrt(self.v_lo * self.v_hi))
        return {
            "shape_amplitude": Parameter("shape_amplitude", 0.0, 1.0, False, "1", (0.02,), neutral=0.0),
            # a short and a long tail: the fit of a second decay has local optima
            "shape_speed": Parameter(
                "shape_speed", self.v_lo, self.v_hi, True, "m s-1", (mid, 0.5 * self.v_hi)
            ),
            "shape_exponent": Parameter("shape_exponent", 0.25, 2.0, False, "1", (0.5, 1.5)),
        }

    def apply(
        self, s, params: Mapping[str, float], cond: Condition, use_disc_temperature: bool
    ) -> np.ndarray:
        x = np.maximum(cond.v_filled, 0.0) / params["shape_speed"]
        return s + params["shape_amplitude"] * np.exp(-(x ** params["shape_exponent"]))

    @classmethod
    def for_campaign(cls, conds: Mapping[float, Sequence[Condition]]) -> ShapeTerm:
        """The term with v_d between the lowest fitted and the highest sliding speed of the stops."""
        vs = [c.v[c.mask] for cs in conds.values() for c in cs if c.mode == "stop" and c.mask.any()]
        v = np.concatenate(vs) if vs else np.array([0.05, 5.0])
        v_lo = max(float(v.min()), 1e-3)
        return cls(v_lo, max(float(v.max()), 2.0 * v_lo))
