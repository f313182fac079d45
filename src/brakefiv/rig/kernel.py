"""Time-stepping kernel of the virtual rig (the hot loop), compiled and reference versions.

The mechanics are described in ``docs/virtual-rig.md``. State (per pad ``i`` = 0, 1):
tangential pad displacement ``x_i`` [m] and velocity, normal pad displacement ``y_i`` [m]
(positive away from the disc) and velocity, friction state ``m_i`` [1] (only used by
``friction_memory``); disc: angle ``theta`` [rad], angular speed ``omega`` [rad s-1],
out-of-plane modal coordinate ``q`` [m] and velocity, rubbing-track temperature ``T_d``
[degC].

Equations (per internal step ``dt``, semi-implicit/symplectic Euler):

* sliding speed ``v_r = omega R - xdot_i`` [m s-1] (Wang et al. 2026, eq. 7 reading);
* contact force ``N_i = F_b (1 + c(theta)) + k_c (s_i(theta) - y_i)`` (>= 0), with the
  clamp modulation ``c`` (``disc_runout``) and the surface height ``s_i`` (roughness);
* steady friction ``mu_ss = g (1 + d(t)) (1 + e_i(theta)) mu_L(v_r) + c_v v_r`` with the
  campaign's friction law ``mu_L`` of the registry (:mod:`brakefiv.laws`; by default the
  Stribeck law of Wang et al. (2026) eq. (1),
  ``mu_L = (mu_k + (mu_s - mu_k) exp(-alpha |v_r|)) tanh(beta v_r)``), evaluated by
  :func:`brakefiv.laws.law_smooth_jit` from the law's code and values in the parameter vector;
  the sign function of a Coulomb law is ``tanh(v_r / v_e)`` (regularisation velocity ``v_e``,
  ``docs/virtual-rig.md``); run factor ``g``, slow drift ``d`` and track fluctuation ``e_i``;
* ``friction_memory``: ``dm_i/dt = (mu_ss - m_i) / tau`` and ``mu = m_i`` (else ``mu = mu_ss``);
* ``thermal_fade``: ``mu <- mu (1 - gamma (T_d - T_amb))``;
* friction force ``F_i = mu N_i``; pad tangential ``m_t xddot = F_i - c_t xdot - k_t x``;
* pad normal ``m_n yddot = k_c (s_i - y_i) - c_n ydot - k_n y`` (caliper stiffness ``k_n``);
* disc mode ``m_d qddot = (N_0 - N_1) + kappa (F_0 + F_1) - c_d qdot - k_d q``;
* stop: ``J omegadot = -R (F_0 + F_1)``; drag: ``omega`` held by the drive;
* rubbing track: ``C dT_d/dt = sum_i F_i v_r,i - h (T_d - T_amb)``.

Recorded at the internal rate: pad-0 tangential and normal acceleration, contact force
of pad 0, friction torque ``R (F_0 + F_1)``, disc modal acceleration, ``omega`` and ``T_d``.

:func:`integrate_reference` is the plain Python/NumPy version; :func:`integrate` is the
same function compiled with numba (``tests/test_rig_virtual.py`` ties them together).
"""

from __future__ import annotations

import math

import numpy as np

from brakefiv.laws import MAX_LAW_PARAMS, Friction, law_smooth_jit, stribeck_jit

__all__ = [
    "LAW_SLOTS",
    "N_OUT",
    "OUT_NAMES",
    "P",
    "P_NAMES",
    "friction_slots",
    "integrate",
    "integrate_reference",
]

#: names of the friction law's value slots (the law's argument order, padded with 0)
LAW_SLOTS = tuple(f"law_{i}" for i in range(MAX_LAW_PARAMS))

# indices of the scalar parameter vector ``p``
P_NAMES = (
    "dt",  # internal time step [s]
    "substeps",  # internal steps per recorded sample [1]
    "drag",  # 1 = speed held (drag run), 0 = free deceleration (stop)
    "omega0",  # initial disc angular speed [rad s-1]
    "omega_end",  # stop ends when omega <= omega_end [rad s-1]
    "R",  # friction radius [m]
    "J",  # disc + flywheel inertia [kg m2]
    "F_b",  # clamp force per pad [N]
    "m_t",
    "c_t",
    "k_t",  # pad tangential mass [kg], damping [N s m-1], stiffness [N m-1]
    "m_n",
    "c_n",
    "k_n",  # pad normal mass, damping, caliper stiffness
    "k_c",  # contact stiffness [N m-1]
    "m_d",
    "c_d",
    "k_d",  # disc modal mass, damping, stiffness
    "kappa",  # friction -> disc-mode coupling (half thickness / friction radius) [1]
    "law",  # code of the friction law (brakefiv.laws.KERNEL_CODES)
    *LAW_SLOTS,  # its values in argument order (eq. (1): mu_k, mu_s [1], alpha, beta [s m-1])
    "v_e",  # regularisation velocity of a law's sign function [m s-1] (eq. (1): unused)
    "g",  # run friction factor [1]
    "c_v",  # viscous friction coefficient [s m-1]
    "tau",  # friction memory time constant [s] (0 = off)
    "gamma",  # thermal fade coefficient [K-1] (0 = off)
    "C_th",  # rubbing-track heat capacity [J K-1]
    "h_th",  # convective/conductive cooling [W K-1]
    "T_amb",  # ambient temperature [degC]
)
P = {name: i for i, name in enumerate(P_NAMES)}
# slots (compile-time constants of the kernel)
_LAW, _LAW0, _V_E = P["law"], P["law_0"], P["v_e"]
_G, _C_V, _TAU, _GAMMA, _C_TH, _H_TH, _T_AMB = (
    P[n] for n in ("g", "c_v", "tau", "gamma", "C_th", "h_th", "T_amb")
)
N_OUT = 7


def friction_slots(friction: Friction) -> dict[str, float]:
    """The kernel parameters of a friction law by name: ``{"law": code, "law_0": ..., "law_4": ...}``.

    ``friction`` is a friction coefficient [1] of the sliding speed [m s-1]
    (:class:`brakefiv.laws.Friction`); unused value slots are 0.
    """
    if friction.quantity != "mu" or friction.velocity != "linear":
        raise ValueError(
            f"the virtual rig needs a friction coefficient law of the sliding speed, got quantity "
            f"{friction.quantity!r}, velocity {friction.velocity!r}"
        )
    values = (float(x) for x in friction.kernel_vector())
    return {"law": float(friction.kernel_code), **dict(zip(LAW_SLOTS, values, strict=True))}


OUT_NAMES = ("acc_t", "acc_n", "normal_force", "torque", "acc_disc", "omega", "disc_temperature")


def _integrate(
    p: np.ndarray,
    n_samples: int,
    surface: np.ndarray,
    mu_track: np.ndarray,
    clamp_mod: np.ndarray,
    drift: np.ndarray,
    out: np.ndarray,
) -> int:
    """Advance the rig for up to ``n_samples`` recorded samples; fill ``out``.

    Parameters
    ----------
    p
        Scalar parameters in the order of :data:`P_NAMES` (SI units as listed there).
    n_samples
        Most recorded samples.
    surface
        (2, L) surface height of each pad's track over one disc revolution [m].
    mu_track
        (2, L) relative friction fluctuation over one revolution [1].
    clamp_mod
        (L,) relative clamp-force modulation over one revolution [1].
    drift
        (n_samples,) slow friction drift at the sample rate [1].
    out
        (N_OUT, n_samples * substeps) float32, receives the internal-rate channels
        (:data:`OUT_NAMES`: accelerations [m s-2], force [N], torque [N m], omega
        [rad s-1], temperature [degC]).

    Returns
    -------
    The number of internal steps taken (a stop ends early once ``omega <= omega_end``).
    """
    dt = p[0]
    sub = int(p[1])
    drag = p[2] > 0.5
    omega = p[3]
    omega_end = p[4]
    R = p[5]
    J = p[6]
    F_b = p[7]
    m_t = p[8]
    c_t = p[9]
    k_t = p[10]
    m_n = p[11]
    c_n = p[12]
    k_n = p[13]
    k_c = p[14]
    m_d = p[15]
    c_d = p[16]
    k_d = p[17]
    kappa = p[18]
    law = int(p[_LAW])
    # eq. (1), the default law, is evaluated unconditionally with its values in locals (the former
    # kernel's expression and result bits) and replaced by the general dispatch for any other law:
    # a branch between the two in the loop cost 20 % of the step, this form nothing measurable
    # (docs/performance-rig.md)
    general = law != 0
    mu_k, mu_s, alpha, beta = p[_LAW0], p[_LAW0 + 1], p[_LAW0 + 2], p[_LAW0 + 3]
    v_e = p[_V_E]
    g = p[_G]
    c_v = p[_C_V]
    tau = p[_TAU]
    gamma = p[_GAMMA]
    C_th = p[_C_TH]
    h_th = p[_H_TH]
    T_amb = p[_T_AMB]

    L = surface.shape[1]
    two_pi = 2.0 * math.pi
    theta = 0.0
    T_d = T_amb
    # start at static equilibrium under the initial friction force
    v0 = omega * R
    mu0 = g * (1.0 + drift[0]) * law_smooth_jit(law, v0, p, _LAW0, v_e)
    mu0 += c_v * v0
    x = np.full(2, F_b * mu0 / k_t)
    xd = np.zeros(2)
    y = np.zeros(2)
    yd = np.zeros(2)
    m_state = np.full(2, mu0)
    q = kappa * 2.0 * F_b * mu0 / k_d
    qd = 0.0
    N = np.zeros(2)
    F = np.zeros(2)
    step = 0
    for k in range(n_samples):
        d_k = 1.0 + drift[k]
        for _ in range(sub):
            # periodic linear interpolation in the per-revolution tables (0 <= theta < 2 pi)
            pos = (theta / two_pi) * L
            i0 = int(pos)
            if i0 >= L:
                i0 = L - 1
            fr = pos - i0
            i1 = i0 + 1
            if i1 >= L:
                i1 = 0
            cm = clamp_mod[i0] * (1.0 - fr) + clamp_mod[i1] * fr
            f_cl = F_b * (1.0 + cm)
            power = 0.0
            fade = 1.0 - gamma * (T_d - T_amb)
            acc_t0 = 0.0
            acc_n0 = 0.0
            for i in range(2):
                s = surface[i, i0] * (1.0 - fr) + surface[i, i1] * fr
                n_i = f_cl + k_c * (s - y[i])
                if n_i < 0.0:
                    n_i = 0.0
                vr = omega * R - xd[i]
                e = mu_track[i, i0] * (1.0 - fr) + mu_track[i, i1] * fr
                mu_st = stribeck_jit(vr, mu_k, mu_s, alpha, beta)
                if general:  # any other law of the registry
                    mu_st = law_smooth_jit(law, vr, p, _LAW0, v_e)
                mu_ss = g * d_k * (1.0 + e) * mu_st + c_v * vr
                if tau > 0.0:
                    m_state[i] += dt * (mu_ss - m_state[i]) / tau
                    mu = m_state[i]
                else:
                    mu = mu_ss
                mu *= fade
                f_i = mu * n_i
                a_t = (f_i - c_t * xd[i] - k_t * x[i]) / m_t
                a_n = (k_c * (s - y[i]) - c_n * yd[i] - k_n * y[i]) / m_n
                xd[i] += a_t * dt
                x[i] += xd[i] * dt
                yd[i] += a_n * dt
                y[i] += yd[i] * dt
                N[i] = n_i
                F[i] = f_i
                power += f_i * vr
                if i == 0:
                    acc_t0 = a_t
                    acc_n0 = a_n
            a_d = ((N[0] - N[1]) + kappa * (F[0] + F[1]) - c_d * qd - k_d * q) / m_d
            qd += a_d * dt
            q += qd * dt
            torque = R * (F[0] + F[1])
            if not drag:
                omega -= torque / J * dt
                if omega < 0.0:
                    omega = 0.0
            theta += omega * dt
            while theta >= two_pi:
                theta -= two_pi
            T_d += (power - h_th * (T_d - T_amb)) / C_th * dt
            out[0, step] = acc_t0
            out[1, step] = acc_n0
            out[2, step] = N[0]
            out[3, step] = torque
            out[4, step] = a_d
            out[5, step] = omega
            out[6, step] = T_d
            step += 1
        if not drag and omega <= omega_end:
            break
    return step


integrate_reference = _integrate
"""Plain Python/NumPy version of the kernel (slow; the reference for tests)."""

try:  # numba is in the locked environment; fall back to the reference without it
    import numba

    integrate = numba.njit(cache=True, nogil=True)(_integrate)
    """Compiled (numba) version of :func:`integrate_reference`; same arguments."""
except ImportError:  # pragma: no cover
    integrate = _integrate
