"""Linear stability of steady sliding (paper A sec. 4.1, named but not shown there).

The fluctuating subsystem x = [z, z', q, w1, w2] at constant mean speed is linearised
about steady sliding (z = F_b mu(v_r0)/k1, z' = q = w1 = w2 = 0). With
mu' = d mu/d v_r at v_r0 = omega0 r (friction slope, s/m) and
g_w = d T_w / d w2 = -(1 - s0) W R0 mu_a'(s0) / omega0 (adhesion damping, N m s)::

    d z'  = [-k1 z + (-c1 - F_b mu') z' + F_b mu' r w1] / m
    d q   = w1 - w2
    d w1  = [-k2 q - (c2 + n F_b r^2 mu') w1 + (c2) w2 + n F_b r mu' z'] / J1
    d w2  = [ k2 q + c2 w1 - (c2 - g_w) w2] / J2

For a held flywheel (rig drag) the w2 row/column is removed. The system is linearly
unstable when an eigenvalue has a positive real part.
"""

from __future__ import annotations

import numpy as np

from brakefiv.laws import Friction
from brakefiv.simulate import adhesion as adh
from brakefiv.simulate import kernel as K
from brakefiv.simulate.model import BrakeModel

__all__ = [
    "critical_slope",
    "eigenvalues",
    "growth_rate",
    "jacobian",
    "jacobian_fd",
    "jacobian_from_slope",
    "operating_point",
    "slope_damping_map",
]


def operating_point(model: BrakeModel, friction: Friction, speed_kmh: float) -> dict[str, float]:
    """Steady sliding of ``model`` with ``friction`` at ``speed_kmh`` [km/h].

    Parameters
    ----------
    model
        The brake model.
    friction
        The law with its values (its slope is taken as the model integrates it,
        :meth:`~brakefiv.simulate.model.BrakeModel.mu_slope`).
    speed_kmh
        Speed [km/h].

    Returns
    -------
    dict
        ``omega0`` [rad/s], mean slip ``s0``, friction ``slope`` d mu/d v_r at ``vr0`` [s/m],
        ``adhesion_damping`` g_w [N m s], ``wheel_slide`` (0/1), sliding speed ``vr0`` [m/s].

    Raises
    ------
    ValueError
        If the wheel locks (no steady sliding).
    """
    om, s0, slide = model.omega0(speed_kmh, friction)
    vr0 = om * model.friction_radius
    slope = float(model.mu_slope(friction, vr0))
    gw = 0.0
    if model.adhesion and om <= 0:
        raise ValueError(
            f"{model.name}: wheel locked at {speed_kmh} km/h (mean slip s0 = {s0}); no steady sliding"
        )
    if model.adhesion:
        wr = model.axle_load * model.rolling_radius
        gw = -(1.0 - s0) * wr * float(adh.adhesion_slope(s0, model.mu_m, model.s_m, model.k_mu)) / om
    return {
        "omega0": om,
        "s0": s0,
        "slope": slope,
        "adhesion_damping": gw,
        "wheel_slide": float(slide),
        "vr0": vr0,
    }


def jacobian_from_slope(model: BrakeModel, slope: float, gw: float) -> np.ndarray:
    """Analytic Jacobian for a given friction slope mu' [s/m] and adhesion term g_w."""
    m, c1, k1 = model.pad_mass, model.pad_damping, model.pad_stiffness
    j1, j2, c2, k2 = (
        model.disc_inertia,
        model.wheel_inertia,
        model.torsional_damping,
        model.torsional_stiffness,
    )
    r, fb, n = model.friction_radius, model.clamp_force, model.faces
    a = np.zeros((5, 5))
    a[0, 1] = 1.0
    a[1, 0] = -k1 / m
    a[1, 1] = (-c1 - fb * slope) / m
    a[1, 3] = fb * slope * r / m
    a[2, 3] = 1.0
    a[2, 4] = -1.0
    a[3, 1] = n * fb * r * slope / j1
    a[3, 2] = -k2 / j1
    a[3, 3] = -(c2 + n * fb * r * r * slope) / j1
    a[3, 4] = c2 / j1
    a[4, 2] = k2 / j2
    a[4, 3] = c2 / j2
    a[4, 4] = (-c2 + gw) / j2
    if model.held:
        a = a[:4, :4]
    return a


def jacobian(model: BrakeModel, friction: Friction, speed_kmh: float) -> np.ndarray:
    """Analytic Jacobian of the fluctuating subsystem at steady sliding."""
    op = operating_point(model, friction, speed_kmh)
    return jacobian_from_slope(model, op["slope"], op["adhesion_damping"])


def jacobian_fd(model: BrakeModel, friction: Friction, speed_kmh: float, eps: float = 1e-7) -> np.ndarray:
    """Central finite-difference Jacobian of the compiled right-hand side (check)."""
    y0 = model.equilibrium(speed_kmh, friction)
    p = model.to_array(friction)
    nst = 4 if model.held else 5
    jac = np.zeros((nst, nst))
    fp = np.empty(K.NSTATE)
    fm = np.empty(K.NSTATE)
    for j in range(nst):
        h = eps * max(1.0, abs(y0[j]))
        yp, ym = y0.copy(), y0.copy()
        yp[j] += h
        ym[j] -= h
        K.rhs(0.0, yp, p, fp)
        K.rhs(0.0, ym, p, fm)
        jac[:, j] = (fp[:nst] - fm[:nst]) / (2 * h)
    return jac


def eigenvalues(model: BrakeModel, friction: Friction, speed_kmh: float) -> np.ndarray:
    """Eigenvalues [1/s] of the linearised system, sorted by decreasing real part."""
    ev = np.linalg.eigvals(jacobian(model, friction, speed_kmh))
    return ev[np.argsort(-ev.real)]


def growth_rate(model: BrakeModel, friction: Friction, speed_kmh: float) -> float:
    """Largest real part of the eigenvalues [1/s] (> 0: unstable).

    Parameters
    ----------
    model, friction, speed_kmh
        As :func:`operating_point`.

    Returns
    -------
    float
        Growth rate of the least stable mode of steady sliding [1/s].
    """
    return float(eigenvalues(model, friction, speed_kmh)[0].real)


def slope_damping_map(model: BrakeModel, slopes: np.ndarray, dampings: np.ndarray, gw: float) -> np.ndarray:
    """Largest real eigenvalue part over friction slope mu' [s/m] x pad damping c1 [N s/m]."""
    out = np.empty((len(slopes), len(dampings)))
    for i, s in enumerate(slopes):
        for j, c in enumerate(dampings):
            a = jacobian_from_slope(model.replace(pad_damping=float(c)), float(s), gw)
            out[i, j] = np.linalg.eigvals(a).real.max()
    return out


def critical_slope(model: BrakeModel, gw: float = 0.0) -> float:
    """Friction slope mu' [s/m] at which steady sliding loses stability (bisection)."""
    lo, hi = -10.0, 0.0  # unstable at lo (strongly falling friction), stable at hi
    f = lambda s: np.linalg.eigvals(jacobian_from_slope(model, s, gw)).real.max()  # noqa: E731
    if f(lo) <= 0:
        return float("nan")
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if f(mid) > 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
