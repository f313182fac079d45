"""Wheel-rail adhesion law of paper A (Wang et al. 2026).

The disc-pad friction law ``mu(v_r)`` of eqs (1), (8)-(9) is a law of the registry with its
values (:class:`brakefiv.laws.Friction`, any law; eq. (1) by default).

Adhesion, eqs (10)-(18): the piecewise law (13) of the creep (slip) ratio ``s`` [1]::

    mu_a(s) = mu_m s / s_m                    0 <= s <= s_m   (adhesion regime, OA)
    mu_a(s) = mu_m + k_mu (s - s_m)           s_m < s <= 1    (sliding regime, AB)

extended as an odd function to ``s < 0`` (traction) and held constant beyond
``|s| = 1``. The adhesion torque is ``T_g = mu_a(s) W R0`` (eq 14-15); its static
part ``T_g0 = T_g(s0)`` (eq 16) and its dynamic part ``T_w = T_g(s) - T_g(s0)``
(eqs 17-18, which are exactly this difference written out branch by branch).
All functions are plain numpy and work on scalars and arrays.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "adhesion_coefficient",
    "adhesion_slope",
    "adhesion_torque",
    "slip_ratio",
    "static_slip",
]


def adhesion_coefficient(s: ArrayLike, mu_m: float, s_m: float, k_mu: float) -> np.ndarray:
    """Wheel-rail adhesion coefficient [1] at slip ratio ``s`` (paper A eq. 13, Fig. 10).

    Continuous at ``s = s_m`` by construction (both branches give ``mu_m``).

    Parameters
    ----------
    s : array_like
        Slip ratio [1].
    mu_m : float
        Peak adhesion coefficient [1].
    s_m : float
        Slip ratio of the peak [1].
    k_mu : float
        Slope of the branch beyond ``s_m`` [1] (negative: falling).

    Returns
    -------
    numpy.ndarray
        Adhesion coefficient [1] at ``s``.
    """
    s = np.asarray(s, dtype=float)
    a = np.minimum(np.abs(s), 1.0)
    mu = np.where(a <= s_m, mu_m * a / s_m, mu_m + k_mu * (a - s_m))
    return np.sign(s) * mu


def adhesion_slope(s: ArrayLike, mu_m: float, s_m: float, k_mu: float) -> np.ndarray:
    """d mu_a / d s [1] of :func:`adhesion_coefficient` (right derivative at the kink)."""
    s = np.asarray(s, dtype=float)
    a = np.abs(s)
    return np.where(a < s_m, mu_m / s_m, np.where(a <= 1.0, k_mu, 0.0))


def adhesion_torque(s: ArrayLike, mu_m: float, s_m: float, k_mu: float, load: float, r0: float) -> np.ndarray:
    """Instantaneous adhesion torque T_g = mu_a(s) W R0 [N m] (paper A eqs 14-15).

    ``load`` is the axle load W [N], ``r0`` the rolling radius R0 [m].
    """
    return adhesion_coefficient(s, mu_m, s_m, k_mu) * load * r0


def slip_ratio(omega: ArrayLike, v0: ArrayLike, r0: float) -> np.ndarray:
    """Slip ratio s = 1 - omega R0 / V0 [1] (paper A eqs 10-12)."""
    return 1.0 - np.asarray(omega, dtype=float) * r0 / np.asarray(v0, dtype=float)


def static_slip(
    demand: float, mu_m: float, s_m: float, k_mu: float, branch: str = "adhesion"
) -> tuple[float, bool]:
    """Mean slip ratio s0 at which the adhesion coefficient equals ``demand`` [1].

    ``demand = T_g0 / (W R0)`` is the adhesion the mean braking torque asks for. Below
    the peak ``mu_m`` there are two roots, one in the adhesion regime (s0 <= s_m) and
    one in the sliding regime (s0 > s_m, needs k_mu < 0); ``branch`` selects it. If the
    demand exceeds the peak, the wheel slides: s0 is set to ``s_m`` and the returned
    flag is True (the caller reports it).
    """
    if demand < 0:
        raise ValueError(f"adhesion demand must be >= 0, got {demand}")
    if demand > mu_m:
        return s_m, True
    if branch == "adhesion" or k_mu >= 0:
        return s_m * demand / mu_m, False
    s0 = s_m + (demand - mu_m) / k_mu
    if s0 > 1.0:
        return 1.0, True
    return s0, False
