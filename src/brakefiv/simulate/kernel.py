"""Compiled right-hand side and adaptive Dormand-Prince 5(4) integrator (numba).

The state of the brake model (paper A eqs 6-11, see :mod:`brakefiv.simulate.model`)
is ``y = [z, z', q, w1, w2, omega0]``:

* ``z`` [m], ``z'`` [m/s]: pad tangential displacement and velocity;
* ``q = theta1 - theta2`` [rad]: disc-wheelset twist; ``w1 = theta1'``, ``w2 = theta2'``
  [rad/s]: fluctuating angular velocities of the equivalent disc and of the wheelset
  (or rig flywheel), relative to the mean motion;
* ``omega0`` [rad/s]: mean angular velocity of the disc (mean motion).

Parameters travel as one float64 vector ``p`` (layout: the ``P_*`` indices below),
built by :meth:`brakefiv.simulate.model.BrakeModel.to_array`. The friction law ``mu(v_r)`` is
any law of the registry (:mod:`brakefiv.laws`): its code in ``P_LAW_CODE``, its values in
``P_LAW ... P_LAW + MAX_LAW_PARAMS - 1`` (argument order, padded with 0), evaluated by
:func:`brakefiv.laws.law_smooth_jit` with the regularisation velocity ``p[P_VE]`` of a sign
function (``sgn(v) -> tanh(v / v_e)``; eq. (1) ignores it and is evaluated bit-identically to
the former eq. (1)-only kernel). The pure-Python
reference of the same equations is :func:`brakefiv.simulate.model.rhs_reference`;
``tests/test_simulate_kernel.py`` ties the two together.

Integrator: explicit embedded Runge-Kutta 5(4) of Dormand & Prince (FSAL), error
control on ``max_i |err_i| / (atol_i + rtol |y_i|)`` with per-component absolute
tolerances, step-size controller ``h *= clip(0.9 err^-1/5, 0.2, 5)``, step capped at
``h_max``. Output on a uniform grid by cubic Hermite interpolation between accepted
steps (4th order, consistent with the 5th-order solution). Accelerations at the
output times are evaluated from the right-hand side. At constant mean speed (mode 0)
``integrate`` evaluates the steady-sliding terms mu(omega0 r), s0 and mu_a(s0) once and
passes them to ``rhs`` in the ``P_MU0``/``P_S0``/``P_TG0`` slots (``P_CACHED`` = 1); called
on its own, ``rhs`` computes them.

Optional clamp-force forcing (disc runout as paper B's travelling wave, see
:mod:`brakefiv.simulate.forcing` and docs/brake-model.md section 8): with
``p[P_RO_AMP] = A != 0`` the clamp force per face is
``F_b(t) = F_b (1 + A cos(n theta + phi))``, ``n = p[P_RO_ORDER]``, ``phi = p[P_RO_PHASE]``,
with the disc angle approximated by the mean rotation ``theta = omega0 t`` (constant mean
speed, mode 0 only; ``integrate`` and ``rhs`` raise ValueError in mode 1). The pad sees
``F_b(t) mu(v_r)`` and the disc the fluctuating torque ``-n_f r (F_b(t) mu(v_r) - F_b mu(v_r0))``
(the mean torque ``n_f r F_b mu(v_r0)`` stays carried by the mean motion). With ``A = 0`` the
arithmetic is exactly the unforced one (bit-identical results).

Optional stochastic pad forcing (calibrated vibration baseline, docs/brake-model.md section
"Calibrated vibration baseline"): :func:`integrate_forced` takes an extra array ``u``
[m s-2] of an acceleration-equivalent force on the pad tangential degree of freedom
(roughness / friction fluctuation, ``F_ex / m``), sampled every ``p[P_FX_DT]`` seconds from
t = 0 and linearly interpolated (held at its last value beyond the end)::

    z'' = (F_b(t) mu(v_r) - c1 z' - k1 z) / m + u(t)

``u = None`` (what :func:`integrate` and :func:`rhs` pass: numba compiles that case without
the forcing branch) or an empty ``u`` adds nothing: the arithmetic is exactly the unforced
one (bit-identical results).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from brakefiv.laws import MAX_LAW_PARAMS, law_smooth_jit, stribeck_jit

__all__ = [
    "N_PARAMS",
    "NSTATE",
    "P_ADH",
    "P_BRANCH",
    "P_C1",
    "P_C2",
    "P_CACHED",
    "P_FB",
    "P_FX_DT",
    "P_HELD",
    "P_J1",
    "P_J2",
    "P_K1",
    "P_K2",
    "P_KMU",
    "P_LAW",
    "P_LAW_CODE",
    "P_M",
    "P_MODE",
    "P_MU0",
    "P_MUM",
    "P_NF",
    "P_OMEND",
    "P_R",
    "P_R0",
    "P_RO_AMP",
    "P_RO_ORDER",
    "P_RO_PHASE",
    "P_S0",
    "P_SM",
    "P_TG0",
    "P_VE",
    "P_W",
    "integrate",
    "integrate_forced",
    "rhs",
    "rhs_forced",
]

# ----------------------------------------------------------------- parameter layout
P_M = 0  # pad-calliper mass m [kg]
P_C1 = 1  # pad tangential damping c1 [N s/m]
P_K1 = 2  # pad tangential stiffness k1 [N/m]
P_J1 = 3  # equivalent disc inertia (n_discs * J_d) [kg m2]
P_J2 = 4  # wheelset (train) or flywheel (rig) inertia [kg m2]
P_C2 = 5  # disc-wheelset torsional damping c2 [N m s/rad]
P_K2 = 6  # disc-wheelset torsional stiffness k2 [N m/rad]
P_R = 7  # friction radius r [m]
P_NF = 8  # number of pad faces on the discs (6 for three discs)
P_FB = 9  # clamp force per pad face F_b [N]
# the friction law (brakefiv.laws): its code, then its values in argument order, padded with 0
P_LAW_CODE = 10  # brakefiv.laws.KERNEL_CODES of the law
P_LAW = 11  # first of MAX_LAW_PARAMS value slots (eq. (1): mu_k, mu_s [1], alpha, beta [s/m])
P_VE = P_LAW + MAX_LAW_PARAMS  # regularisation velocity v_e of a sign function [m/s] (eq. (1): unused)
P_ADH = P_VE + 1  # 1: wheel-rail adhesion acts on the wheelset, 0: none
P_MUM = P_ADH + 1  # peak adhesion mu_m
P_SM = P_ADH + 2  # critical slip s_m
P_KMU = P_ADH + 3  # sliding-regime slope k_mu
P_W = P_ADH + 4  # axle load W [N]
P_R0 = P_ADH + 5  # rolling radius R0 (train) / wheel radius (rig) [m]
P_BRANCH = P_ADH + 6  # 0: adhesion-regime root s0 <= s_m, 1: sliding-regime root
P_MODE = P_ADH + 7  # 0: constant mean speed, 1: free deceleration (exact inertia split)
P_HELD = P_ADH + 8  # 1: wheelset/flywheel speed held by the drive (w2 = 0)
P_OMEND = P_ADH + 9  # mode 1: stop when omega0 falls below this [rad/s]
P_CACHED = P_ADH + 10  # set by integrate (mode 0): 1 when P_MU0 / P_S0 / P_TG0 hold the steady values
P_MU0 = P_ADH + 11  # cached mu(omega0 r)
P_S0 = P_ADH + 12  # cached mean slip s0
P_TG0 = P_ADH + 13  # cached mu_a(s0)
P_RO_ORDER = P_ADH + 14  # clamp-force forcing: order n (multiples of the rotation frequency) [1]
P_RO_AMP = P_ADH + 15  # clamp-force forcing: relative amplitude A [1] (0 = off)
P_RO_PHASE = P_ADH + 16  # clamp-force forcing: phase phi at t = 0 [rad]
P_FX_DT = P_ADH + 17  # stochastic pad forcing: sample step of u [s] (used only with a non-empty u)
N_PARAMS = P_ADH + 18

NSTATE = 6


@numba.njit(cache=True)
def _mu(v, p, general):
    """The friction law of ``p`` at sliding speed ``v`` [m/s].

    ``general`` is None for eq. (1) (code 0: :func:`brakefiv.laws.stribeck_jit`, the former
    kernel's expression and result bits) or any array for every other law
    (:func:`brakefiv.laws.law_smooth_jit`); numba resolves the ``is None`` at compile time, so each
    specialisation of the integrator has only its own branch: eq. (1) runs as fast as in the former
    eq. (1)-only kernel, where a run-time branch cost 10-18 % of a step (docs/performance-simulate.md).
    Not inlined at numba-IR level (``inline="always"`` defeats the pruning).
    """
    if general is None:
        return stribeck_jit(v, p[P_LAW], p[P_LAW + 1], p[P_LAW + 2], p[P_LAW + 3])
    return law_smooth_jit(int(p[P_LAW_CODE]), v, p, P_LAW, p[P_VE])


@numba.njit(cache=True)
def _adh(s, mum, sm, kmu):
    a = min(abs(s), 1.0)
    if a <= sm:
        mu = mum * a / sm
    else:
        mu = mum + kmu * (a - sm)
    return mu if s >= 0.0 else -mu


@numba.njit(cache=True)
def _static_slip(demand, mum, sm, kmu, branch):
    if demand > mum:
        return sm
    if branch < 0.5 or kmu >= 0.0:
        return sm * demand / mum
    s0 = sm + (demand - mum) / kmu
    return min(s0, 1.0)


@numba.njit(cache=True)
def _forcing_at(t, u, dt):
    """Linear interpolation of the forcing samples ``u`` (step ``dt`` [s]) at ``t`` [s]."""
    x = t / dt
    i = int(math.floor(x))
    if i < 0:
        return u[0]
    if i >= u.shape[0] - 1:
        return u[u.shape[0] - 1]
    w = x - i
    return u[i] + w * (u[i + 1] - u[i])


@numba.njit(cache=True)
def rhs(t, y, p, out):
    """Right-hand side dy/dt of paper A eqs (6)-(11) and (17)-(18) (see module doc)."""
    rhs_forced(t, y, p, None, out)


@numba.njit(cache=True)
def rhs_forced(t, y, p, u, out):
    """:func:`rhs` plus the pad forcing ``u`` [m s-2] (step ``p[P_FX_DT]``; empty: none)."""
    if p[P_LAW_CODE] == 0.0:
        _rhs(t, y, p, u, None, out)
    else:
        _rhs(t, y, p, u, _GENERAL, out)


_GENERAL = np.zeros(0)  # the marker of a law other than eq. (1) (compile-time constant of _rhs)


@numba.njit(cache=True)
def _rhs(t, y, p, u, general, out):
    """:func:`rhs_forced` for eq. (1) (``general`` None) or any other law (an array)."""
    zd = y[1]
    q = y[2]
    w1 = y[3]
    w2 = y[4]
    om0 = y[5]
    r = p[P_R]
    fb = p[P_FB]
    nf = p[P_NF]
    vr = (om0 + w1) * r - zd
    mu = _mu(vr, p, general)
    forced = p[P_RO_AMP] != 0.0
    fbt = fb
    if forced:
        # clamp force F_b (1 + A cos(n omega0 t + phi)); theta = omega0 t (mean rotation)
        fbt = fb * (1.0 + p[P_RO_AMP] * math.cos(p[P_RO_ORDER] * om0 * t + p[P_RO_PHASE]))
    ff = fbt * mu
    c2 = p[P_C2] * (w1 - w2) + p[P_K2] * q
    out[0] = zd
    out[1] = (ff - p[P_C1] * zd - p[P_K1] * y[0]) / p[P_M]
    if u is not None:  # resolved at compile time: the unforced specialisation has no branch
        if u.shape[0] > 0:
            out[1] += _forcing_at(t, u, p[P_FX_DT])
    out[2] = w1 - w2
    j1 = p[P_J1]
    j2 = p[P_J2]
    if p[P_MODE] > 0.5:
        if forced:
            raise ValueError("clamp-force forcing (P_RO_AMP != 0): constant speed (mode 0) only")
        # free deceleration: omega0 carries the rigid-body rotation exactly
        torque = nf * fb * r * mu
        jt = j1 + j2
        out[5] = -torque / jt
        out[3] = (-torque * j2 / jt - c2) / j1
        out[4] = (torque * j2 / jt + c2) / j2
    else:
        cached = p[P_CACHED] > 0.5
        if cached:
            mu0 = p[P_MU0]
        else:
            mu0 = _mu(om0 * r, p, general)
        out[5] = 0.0
        if forced:
            out[3] = (-nf * r * (fbt * mu - fb * mu0) - c2) / j1
        else:
            out[3] = (-nf * fb * r * (mu - mu0) - c2) / j1
        tw = 0.0
        if p[P_ADH] > 0.5 and om0 > 0.0:
            wr = p[P_W] * p[P_R0]
            if cached:
                s0 = p[P_S0]
                a0 = p[P_TG0]
            else:
                s0 = _static_slip(nf * fb * r * mu0 / wr, p[P_MUM], p[P_SM], p[P_KMU], p[P_BRANCH])
                a0 = _adh(s0, p[P_MUM], p[P_SM], p[P_KMU])
            s = s0 - (1.0 - s0) * w2 / om0
            tw = (_adh(s, p[P_MUM], p[P_SM], p[P_KMU]) - a0) * wr
        if p[P_HELD] > 0.5:
            out[4] = 0.0
        else:
            out[4] = (tw + c2) / j2


# Dormand-Prince 5(4) tableau
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = (
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
)
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4, _E5, _E6, _E7 = (
    71.0 / 57600.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
)


@numba.njit(cache=True)
def integrate(y0, p, t_end, dt_out, rtol, atol, h_max):
    """Integrate from t = 0 to ``t_end`` [s]; return (t, y, dydt, n_steps, n_rejected).

    Unforced: :func:`integrate_forced` with an empty forcing array (see there).
    """
    return integrate_forced(y0, p, None, t_end, dt_out, rtol, atol, h_max)


@numba.njit(cache=True)
def integrate_forced(y0, p, u, t_end, dt_out, rtol, atol, h_max):
    """Integrate from t = 0 to ``t_end`` [s]; return (t, y, dydt, n_steps, n_rejected).

    ``u``: pad forcing samples [m s-2] every ``p[P_FX_DT]`` s (None or empty: unforced). The
    forcing is piecewise linear, so ``h_max`` should not exceed its sample step.

    ``atol`` is an array of absolute tolerances per state; output every ``dt_out`` [s].
    In mode 1 (deceleration) integration ends early when omega0 < p[P_OMEND]; the
    returned arrays are then truncated to the last output time reached.
    """
    if p[P_LAW_CODE] == 0.0:
        return _integrate(y0, p, u, None, t_end, dt_out, rtol, atol, h_max)
    return _integrate(y0, p, u, _GENERAL, t_end, dt_out, rtol, atol, h_max)


@numba.njit(cache=True)
def _integrate(y0, p, u, general, t_end, dt_out, rtol, atol, h_max):
    """:func:`integrate_forced` for eq. (1) (``general`` None) or any other law (an array)."""
    n = y0.shape[0]
    if p[P_MODE] > 0.5 and p[P_RO_AMP] != 0.0:
        raise ValueError("clamp-force forcing (P_RO_AMP != 0) is only supported at constant speed (mode 0)")
    if p[P_MODE] < 0.5:
        # constant mean speed: the steady-sliding terms are constants of the run
        p = p.copy()
        om0 = y0[5]
        r = p[P_R]
        p[P_MU0] = _mu(om0 * r, p, general)
        if p[P_ADH] > 0.5:
            wr = p[P_W] * p[P_R0]
            demand = p[P_NF] * p[P_FB] * r * p[P_MU0] / wr
            p[P_S0] = _static_slip(demand, p[P_MUM], p[P_SM], p[P_KMU], p[P_BRANCH])
            p[P_TG0] = _adh(p[P_S0], p[P_MUM], p[P_SM], p[P_KMU])
        p[P_CACHED] = 1.0
    n_out = int(math.floor(t_end / dt_out + 1e-9)) + 1
    tout = np.empty(n_out)
    yout = np.empty((n_out, n))
    fout = np.empty((n_out, n))
    y = y0.copy()
    f = np.empty(n)
    _rhs(0.0, y, p, u, general, f)
    tout[0] = 0.0
    yout[0] = y
    fout[0] = f
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    k6 = np.empty(n)
    k7 = np.empty(n)
    yt = np.empty(n)
    ynew = np.empty(n)
    t = 0.0
    h = min(h_max, dt_out)
    i_out = 1
    nsteps = 0
    nrej = 0
    stop = False
    while i_out < n_out and not stop:
        if t + h > t_end:
            h = t_end - t
        for i in range(n):
            yt[i] = y[i] + h * _A21 * f[i]
        _rhs(t + _C2 * h, yt, p, u, general, k2)
        for i in range(n):
            yt[i] = y[i] + h * (_A31 * f[i] + _A32 * k2[i])
        _rhs(t + _C3 * h, yt, p, u, general, k3)
        for i in range(n):
            yt[i] = y[i] + h * (_A41 * f[i] + _A42 * k2[i] + _A43 * k3[i])
        _rhs(t + _C4 * h, yt, p, u, general, k4)
        for i in range(n):
            yt[i] = y[i] + h * (_A51 * f[i] + _A52 * k2[i] + _A53 * k3[i] + _A54 * k4[i])
        _rhs(t + _C5 * h, yt, p, u, general, k5)
        for i in range(n):
            yt[i] = y[i] + h * (_A61 * f[i] + _A62 * k2[i] + _A63 * k3[i] + _A64 * k4[i] + _A65 * k5[i])
        _rhs(t + h, yt, p, u, general, k6)
        for i in range(n):
            ynew[i] = y[i] + h * (_B1 * f[i] + _B3 * k3[i] + _B4 * k4[i] + _B5 * k5[i] + _B6 * k6[i])
        _rhs(t + h, ynew, p, u, general, k7)
        err = 0.0
        for i in range(n):
            e = h * (_E1 * f[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i] + _E6 * k6[i] + _E7 * k7[i])
            sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
            e = abs(e) / sc
            if e > err:
                err = e
        if err <= 1.0:
            tn = t + h
            # dense output on the uniform grid: cubic Hermite on [t, tn]
            while i_out < n_out and i_out * dt_out <= tn + 1e-12:
                to = i_out * dt_out
                th = (to - t) / h
                h00 = (1.0 + 2.0 * th) * (1.0 - th) ** 2
                h10 = th * (1.0 - th) ** 2
                h01 = th * th * (3.0 - 2.0 * th)
                h11 = th * th * (th - 1.0)
                for i in range(n):
                    yt[i] = h00 * y[i] + h10 * h * f[i] + h01 * ynew[i] + h11 * h * k7[i]
                tout[i_out] = to
                yout[i_out] = yt
                _rhs(to, yt, p, u, general, k2)
                fout[i_out] = k2
                i_out += 1
            t = tn
            for i in range(n):
                y[i] = ynew[i]
                f[i] = k7[i]
            nsteps += 1
            if p[P_MODE] > 0.5 and y[5] < p[P_OMEND]:
                stop = True
            fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-0.2))
        else:
            nrej += 1
            fac = max(0.2, 0.9 * err**-0.2)
        h = min(h * fac, h_max)
        if h < 1e-14:
            break
    return tout[:i_out], yout[:i_out], fout[:i_out], nsteps, nrej
