"""Batched constant-speed runs of the train model with early stop (plausible space, paper A sec. 4.2).

One compiled call integrates many runs (parameter set x temperature x speed x start) of the
3-DOF train model of :mod:`brakefiv.simulate.kernel` at constant mean speed: the same equations
(paper A eqs 6-11 and 17-18, no clamp-force or pad forcing, wheelset free, adhesion on), the same
Dormand-Prince 5(4) pair, error norm, step controller and tolerances. With the state
``z, z', q, w1, w2`` [m, m s-1, rad, rad s-1, rad s-1] and the constant mean speed ``omega0``::

    v_r  = (omega0 + w1) r - z'                                   sliding speed [m s-1]
    z''  = (F_b mu(c v_r) - c1 z' - k1 z) / m
    q'   = w1 - w2
    w1'  = (-n F_b r (mu(c v_r) - mu(c v_r0)) - c2 (w1 - w2) - k2 q) / J1
    w2'  = ((mu_a(s) - mu_a(s0)) W R0 + c2 (w1 - w2) + k2 q) / J2,   s = s0 - (1 - s0) w2 / omega0

(``mu_a``: the adhesion law, eq. 13). What differs from the general kernel:

* **structure of arrays**: the parameters of all runs travel as one ``(N_FIELDS, n)`` array (one
  row per quantity, one column per run), the friction law as its registry code and a
  ``(MAX_LAW_PARAMS, n)`` array, so that any law of :data:`brakefiv.laws.LAWS` works through
  :func:`brakefiv.laws.law_jit`; the law is applied to ``c v_r`` (``c``: the reading's velocity
  factor, :meth:`brakefiv.simulate.plausible.Reading.factor`);
* **no output grid**: instead of a 10 kHz record, each run accumulates per *window* of
  ``window`` seconds the integrals (trapezoidal rule over the accepted steps, the step clipped
  at each window's end) of the squared pad, disc and wheelset accelerations, the stick time, the
  extremes of the pad velocity, of the sliding speed and of the wheelset speed ratio (see
  :data:`STATS`); the accelerations at the step ends are the FSAL stage, so no extra evaluation;
* **early stop** at the end of each window (``status``, :data:`STATUS`): the run *left steady
  braking* as soon as the wheelset speed reaches 0 or twice the rolling speed (slip ``|s| >= 1``,
  beyond the adhesion law's range); it *converged* on a cycle when the pad RMS of the last
  ``2 m`` windows (the start window excluded) varies by at most ``tol`` (max / min <= 1 + tol)
  and reaches the floor (a small start must also have grown ``grow`` times above its first window: a
  self-excited vibration grows); where steady sliding is linearly stable (``stable``) it
  *decayed* once a window's pad RMS is below ``floor`` or, for a small start, once it has fallen
  to ``decay`` x its first window and still falls (a small start is in the linear regime, where
  a stable equilibrium attracts); where it is linearly unstable, a pad RMS that falls below the
  floor means the growing mode does not vibrate the pad: the wheelset *drifts* away from steady
  braking (the adhesion instability beyond the adhesion peak), which leaves steady braking as
  a skid does; so do two windows with a mean wheelset speed below ``skid`` (or above ``2 - skid``)
  times the steady speed. Otherwise the run goes on to ``n_windows`` windows.

A set that finishes leaves the loop; the next starts. The reference is the general kernel
:func:`brakefiv.simulate.kernel.integrate` (dense 10 kHz output, fixed duration), whose record,
cut into the same windows, gives the same window statistics to the integration tolerance
(``tests/test_simulate_plausible.py``); :func:`reference_windows` is that slow path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from brakefiv.laws import MAX_LAW_PARAMS, law_jit

__all__ = [
    "FIELDS",
    "Rules",
    "STATS",
    "STATUS",
    "integrate",
    "integrate_runs",
    "judge",
    "reference_windows",
    "window_stats_of_record",
]

#: rows of the parameter array (one column per run); units in brackets
FIELDS = (
    "m",  # pad-calliper mass [kg]
    "c1",  # pad tangential damping [N s m-1]
    "k1",  # pad tangential stiffness [N m-1]
    "j1",  # equivalent disc inertia n_discs J_d [kg m2]
    "j2",  # wheelset inertia [kg m2]
    "c2",  # torsional damping [N m s rad-1]
    "k2",  # torsional stiffness [N m rad-1]
    "r",  # friction radius [m]
    "nf",  # pad faces [1]
    "fb",  # clamp force per face [N]
    "mu_m",  # peak adhesion [1]
    "s_m",  # critical slip [1]
    "k_mu",  # sliding-regime slope [1]
    "wr0",  # axle load x rolling radius W R0 [N m]
    "branch",  # 0: adhesion-regime root of s0, 1: sliding-regime root
    "omega0",  # mean disc angular velocity [rad s-1]
    "c",  # velocity factor of the friction law: mu(c v_r) [1]
    "stable",  # 1: steady sliding linearly stable (decay may end the run)
    "small",  # 1: small start (must grow to count as converged; may stop on its linear decay)
    "stick_tol",  # stick when |v_r| < stick_tol x omega0 r [1]
    "h_max",  # largest step [s]
)
N_FIELDS = len(FIELDS)
F = {k: i for i, k in enumerate(FIELDS)}

#: per-window statistics (last axis of the ``stats`` output)
STATS = (
    "pad_acc2",  # integral of (d2z/dt2)^2 dt [m2 s-3]
    "disc_acc2",  # integral of (d2theta1/dt2)^2 dt [rad2 s-3]
    "wheel_acc2",  # integral of (d2theta2/dt2)^2 dt [rad2 s-3]
    "stick_time",  # time with |v_r| < stick_tol v_r0 [s]
    "pad_vel_min",  # min dz/dt at the step ends [m s-1]
    "pad_vel_max",
    "wheel_ratio_int",  # integral of (omega0 + dtheta2/dt) / omega0 dt [s]
    "wheel_ratio_min",  # min of (omega0 + dtheta2/dt) / omega0 [1]
    "wheel_ratio_max",
    "sliding_min",  # min v_r [m s-1]
    "sliding_max",
)
N_STATS = len(STATS)

#: run status codes
STATUS = {
    0: "ran to the end",
    1: "converged on a cycle",
    2: "decayed (steady sliding linearly stable)",
    3: "left steady braking (wheelset locked or at twice its rolling speed)",
    4: "step size underflow",
    5: "drifts away (steady sliding linearly unstable, no pad vibration above the floor)",
}

# Dormand-Prince 5(4), as brakefiv.simulate.kernel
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


@numba.njit(cache=True, inline="always")
def _adh(s, mum, sm, kmu):
    """Adhesion coefficient mu_a(s), paper A eq. (13), odd, held beyond |s| = 1."""
    a = min(abs(s), 1.0)
    mu = mum * a / sm if a <= sm else mum + kmu * (a - sm)
    return mu if s >= 0.0 else -mu


@numba.njit(cache=True, inline="always")
def _adh_fast(s, mum, sm, ksm, kmu):
    """:func:`_adh` with ``ksm = mu_m / s_m`` precomputed (no division)."""
    a = min(abs(s), 1.0)
    mu = ksm * a if a <= sm else mum + kmu * (a - sm)
    return mu if s >= 0.0 else -mu


@numba.njit(cache=True, inline="always")
def _static_slip(demand, mum, sm, kmu, branch):
    """Mean slip s0 of T_g(s0) = braking torque (eq. 17 or 18), as the general kernel."""
    if demand > mum:
        return sm
    if branch < 0.5 or kmu >= 0.0:
        return sm * demand / mum
    return min(sm + (demand - mum) / kmu, 1.0)


@numba.njit(cache=True, inline="always")
def _rhs(z, zd, q, w1, w2, cst):
    """d/dt of (z, z', q, w1, w2) at constant mean speed; also the sliding speed v_r.

    ``cst``: the run's constants, as packed in :func:`integrate_runs`.
    """
    code, lp, cv, om0, iom0, r, fbm, c1m, k1m, a1, ij1, c2, k2, ij2, mu0, s0, a0, wr0, mum, sm, ksm, kmu = cst
    vr = (om0 + w1) * r - zd
    mu = law_jit(code, cv * vr, lp, 0)
    tq = c2 * (w1 - w2) + k2 * q
    s = s0 - (1.0 - s0) * w2 * iom0
    tw = (_adh_fast(s, mum, sm, ksm, kmu) - a0) * wr0
    return zd, fbm * mu - c1m * zd - k1m * z, w1 - w2, (-a1 * (mu - mu0) - tq) * ij1, (tw + tq) * ij2, vr


@numba.njit(cache=True)
def integrate_runs(par, code, law, y0, window, n_windows, rtol, atol, floor, tol, m_conv, grow, decay, skid):
    """Integrate every run (column) of ``par`` with early stop; see the module docstring.

    Parameters
    ----------
    par : (N_FIELDS, n) float array
        Run parameters, rows :data:`FIELDS`.
    code : int
        Friction law code (:data:`brakefiv.laws.KERNEL_CODES`).
    law : (MAX_LAW_PARAMS, n) float array
        Law parameters per run in the law's argument order.
    y0 : (5, n) float array
        Start states ``z, z', q, w1, w2`` [m, m s-1, rad, rad s-1, rad s-1].
    window : float
        Window length [s]; ``n_windows`` windows at most.
    rtol, atol
        Error control as :func:`brakefiv.simulate.kernel.integrate` (``atol``: 5 components); the
        largest step is the run's ``h_max`` field.
    floor, tol, m_conv, grow, decay, skid
        Early-stop rules: RMS floor of the pad acceleration [m s-2]; relative band of a converged
        envelope; half the number of windows tested for convergence; growth factor a small start
        needs before it can converge; relative fall that ends a small start's linear decay; the
        skid fraction (two windows with a mean wheelset speed below ``skid`` or above ``2 - skid``
        times the steady speed leave steady braking).

    Returns
    -------
    stats : (n, n_windows, N_STATS) float array
        :data:`STATS` per window (windows after the stop are 0).
    status : (n,) int8
        :data:`STATUS` code.
    windows : (n,) int32
        Windows integrated.
    steps : (n, 2) int64
        Accepted and rejected steps.
    """
    n = par.shape[1]
    stats = np.zeros((n, n_windows, N_STATS))
    status = np.zeros(n, dtype=np.int8)
    nwin = np.zeros(n, dtype=np.int32)
    steps = np.zeros((n, 2), dtype=np.int64)
    lp = np.empty(MAX_LAW_PARAMS)
    rms = np.empty(n_windows)
    at0, at1, at2, at3, at4 = atol[0], atol[1], atol[2], atol[3], atol[4]
    for i in range(n):
        for k in range(MAX_LAW_PARAMS):
            lp[k] = law[k, i]
        m = par[0, i]
        c1m, k1m = par[1, i] / m, par[2, i] / m
        j1, j2, c2, k2, r = par[3, i], par[4, i], par[5, i], par[6, i], par[7, i]
        nf, fb = par[8, i], par[9, i]
        mum, sm, kmu, wr0, branch = par[10, i], par[11, i], par[12, i], par[13, i], par[14, i]
        om0, cv = par[15, i], par[16, i]
        stable, small, stol, h_max = par[17, i] > 0.5, par[18, i] > 0.5, par[19, i], par[20, i]
        fbm = fb / m
        a1 = nf * fb * r
        ij1, ij2 = 1.0 / j1, 1.0 / j2
        vr0 = om0 * r
        mu0 = law_jit(code, cv * vr0, lp, 0)
        s0 = _static_slip(nf * fb * r * mu0 / wr0, mum, sm, kmu, branch)
        a0 = _adh(s0, mum, sm, kmu)
        rho_top = 2.0 / (1.0 - s0)  # wheelset speed ratio at slip -1
        iom0 = 1.0 / om0
        ksm = mum / sm
        cst = (
            code,
            lp,
            cv,
            om0,
            iom0,
            r,
            fbm,
            c1m,
            k1m,
            a1,
            ij1,
            c2,
            k2,
            ij2,
            mu0,
            s0,
            a0,
            wr0,
            mum,
            sm,
            ksm,
            kmu,
        )
        z, zd, q, w1, w2 = y0[0, i], y0[1, i], y0[2, i], y0[3, i], y0[4, i]
        f0, f1, f2, f3, f4, vr = _rhs(
            z,
            zd,
            q,
            w1,
            w2,
            cst,
        )
        t = 0.0
        h = min(h_max, window)
        nacc = 0
        nrej = 0
        st = 0
        rho = 1.0 + w2 * iom0
        for w in range(n_windows):
            sp = sd = sw = stk = sr = 0.0
            zmin = zmax = zd
            rmin = rmax = rho
            vmin = vmax = vr
            lim = stol * vr0
            t_end = (w + 1) * window
            while t < t_end - 1e-12 * window and st == 0:
                h_prop = h
                clipped = t + h > t_end
                if clipped:
                    h = t_end - t
                # stages 2-7 (FSAL: f0..f4 is stage 1)
                g0, g1, g2, g3, g4, _ = _rhs(
                    z + h * _A21 * f0,
                    zd + h * _A21 * f1,
                    q + h * _A21 * f2,
                    w1 + h * _A21 * f3,
                    w2 + h * _A21 * f4,
                    cst,
                )
                p0, p1, p2, p3, p4, _ = _rhs(
                    z + h * (_A31 * f0 + _A32 * g0),
                    zd + h * (_A31 * f1 + _A32 * g1),
                    q + h * (_A31 * f2 + _A32 * g2),
                    w1 + h * (_A31 * f3 + _A32 * g3),
                    w2 + h * (_A31 * f4 + _A32 * g4),
                    cst,
                )
                u0, u1, u2, u3, u4, _ = _rhs(
                    z + h * (_A41 * f0 + _A42 * g0 + _A43 * p0),
                    zd + h * (_A41 * f1 + _A42 * g1 + _A43 * p1),
                    q + h * (_A41 * f2 + _A42 * g2 + _A43 * p2),
                    w1 + h * (_A41 * f3 + _A42 * g3 + _A43 * p3),
                    w2 + h * (_A41 * f4 + _A42 * g4 + _A43 * p4),
                    cst,
                )
                v0, v1, v2, v3, v4, _ = _rhs(
                    z + h * (_A51 * f0 + _A52 * g0 + _A53 * p0 + _A54 * u0),
                    zd + h * (_A51 * f1 + _A52 * g1 + _A53 * p1 + _A54 * u1),
                    q + h * (_A51 * f2 + _A52 * g2 + _A53 * p2 + _A54 * u2),
                    w1 + h * (_A51 * f3 + _A52 * g3 + _A53 * p3 + _A54 * u3),
                    w2 + h * (_A51 * f4 + _A52 * g4 + _A53 * p4 + _A54 * u4),
                    cst,
                )
                x0, x1, x2, x3, x4, _ = _rhs(
                    z + h * (_A61 * f0 + _A62 * g0 + _A63 * p0 + _A64 * u0 + _A65 * v0),
                    zd + h * (_A61 * f1 + _A62 * g1 + _A63 * p1 + _A64 * u1 + _A65 * v1),
                    q + h * (_A61 * f2 + _A62 * g2 + _A63 * p2 + _A64 * u2 + _A65 * v2),
                    w1 + h * (_A61 * f3 + _A62 * g3 + _A63 * p3 + _A64 * u3 + _A65 * v3),
                    w2 + h * (_A61 * f4 + _A62 * g4 + _A63 * p4 + _A64 * u4 + _A65 * v4),
                    cst,
                )
                nz = z + h * (_B1 * f0 + _B3 * p0 + _B4 * u0 + _B5 * v0 + _B6 * x0)
                nzd = zd + h * (_B1 * f1 + _B3 * p1 + _B4 * u1 + _B5 * v1 + _B6 * x1)
                nq = q + h * (_B1 * f2 + _B3 * p2 + _B4 * u2 + _B5 * v2 + _B6 * x2)
                nw1 = w1 + h * (_B1 * f3 + _B3 * p3 + _B4 * u3 + _B5 * v3 + _B6 * x3)
                nw2 = w2 + h * (_B1 * f4 + _B3 * p4 + _B4 * u4 + _B5 * v4 + _B6 * x4)
                e0, e1, e2, e3, e4, nvr = _rhs(
                    nz,
                    nzd,
                    nq,
                    nw1,
                    nw2,
                    cst,
                )
                err = abs(h * (_E1 * f0 + _E3 * p0 + _E4 * u0 + _E5 * v0 + _E6 * x0 + _E7 * e0)) / (
                    at0 + rtol * max(abs(z), abs(nz))
                )
                err = max(
                    err,
                    abs(h * (_E1 * f1 + _E3 * p1 + _E4 * u1 + _E5 * v1 + _E6 * x1 + _E7 * e1))
                    / (at1 + rtol * max(abs(zd), abs(nzd))),
                )
                err = max(
                    err,
                    abs(h * (_E1 * f2 + _E3 * p2 + _E4 * u2 + _E5 * v2 + _E6 * x2 + _E7 * e2))
                    / (at2 + rtol * max(abs(q), abs(nq))),
                )
                err = max(
                    err,
                    abs(h * (_E1 * f3 + _E3 * p3 + _E4 * u3 + _E5 * v3 + _E6 * x3 + _E7 * e3))
                    / (at3 + rtol * max(abs(w1), abs(nw1))),
                )
                err = max(
                    err,
                    abs(h * (_E1 * f4 + _E3 * p4 + _E4 * u4 + _E5 * v4 + _E6 * x4 + _E7 * e4))
                    / (at4 + rtol * max(abs(w2), abs(nw2))),
                )
                if err <= 1.0:
                    # trapezoidal window integrals over [t, t + h]
                    hh = 0.5 * h
                    sp += hh * (f1 * f1 + e1 * e1)
                    sd += hh * (f3 * f3 + e3 * e3)
                    sw += hh * (f4 * f4 + e4 * e4)
                    stk += hh * ((1.0 if abs(vr) < lim else 0.0) + (1.0 if abs(nvr) < lim else 0.0))
                    nrho = 1.0 + nw2 * iom0
                    sr += hh * (rho + nrho)
                    zmin = min(zmin, nzd)
                    zmax = max(zmax, nzd)
                    rmin = min(rmin, nrho)
                    rmax = max(rmax, nrho)
                    vmin = min(vmin, nvr)
                    vmax = max(vmax, nvr)
                    t += h
                    z, zd, q, w1, w2, vr, rho = nz, nzd, nq, nw1, nw2, nvr, nrho
                    f0, f1, f2, f3, f4 = e0, e1, e2, e3, e4
                    nacc += 1
                    if nrho <= 0.0 or nrho >= rho_top:
                        st = 3
                    fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-0.2))
                    h = min(h * fac, h_max)
                    if clipped:  # do not let the window's end shrink the next step
                        h = max(h, min(h_prop, h_max))
                else:
                    nrej += 1
                    h = min(h * max(0.2, 0.9 * err**-0.2), h_max)
                if h < 1e-14:
                    st = 4
            out = stats[i, w]
            out[0], out[1], out[2], out[3] = sp, sd, sw, stk
            out[4], out[5], out[6], out[7], out[8], out[9], out[10] = zmin, zmax, sr, rmin, rmax, vmin, vmax
            nwin[i] = w + 1
            if st != 0:
                break
            # ------------------------------------------------ early stop at the window's end
            a = math.sqrt(sp / window)
            rms[w] = a
            rho_w = sr / window
            away = rho_w < skid or rho_w > 2.0 - skid
            if away and w >= 1:
                prev = stats[i, w - 1, 6] / window
                if prev < skid or prev > 2.0 - skid:
                    st = 3  # 0.1 s at less than half (or 1.5 times) the steady wheelset speed
            if st != 0:
                pass
            elif stable and w >= 1:
                if a < floor:
                    st = 2
                elif small and a <= decay * rms[0] and a < rms[w - 1]:
                    st = 2
            elif not stable and w >= 2 and a < floor and a < rms[w - 1]:
                st = 5  # the instability grows without vibrating the pad: a drift of the wheelset
            if st == 0 and w >= 2 * m_conv and a >= floor:
                lo = rms[w]
                hi = rms[w]
                for j in range(w - 2 * m_conv + 1, w + 1):
                    lo = min(lo, rms[j])
                    hi = max(hi, rms[j])
                if hi <= (1.0 + tol) * lo and (not small or lo >= grow * rms[0]):
                    st = 1
            if st != 0:
                break
        status[i] = st
        steps[i, 0] = nacc
        steps[i, 1] = nrej
    return stats, status, nwin, steps


def window_stats_of_record(
    t: np.ndarray,
    y: np.ndarray,
    f: np.ndarray,
    r: float,
    window: float,
    n_windows: int,
    stick_tol: float,
) -> np.ndarray:
    """:data:`STATS` per window from a dense record of :func:`brakefiv.simulate.kernel.integrate`.

    ``y``/``f``: states ``[z, z', q, w1, w2, omega0]`` and their derivatives on the uniform
    grid ``t`` (the trapezoidal rule on the grid). The slow reference of :func:`integrate_runs`.
    """
    out = np.zeros((n_windows, N_STATS))
    om0 = y[0, 5]
    vr = (y[:, 5] + y[:, 3]) * r - y[:, 1]
    rho = (om0 + y[:, 4]) / om0
    stick = (np.abs(vr) < stick_tol * om0 * r).astype(float)
    for w in range(n_windows):
        sel = (t >= w * window - 1e-12) & (t <= (w + 1) * window + 1e-12)
        tt = t[sel]
        if tt.size < 2:
            break
        out[w, 0] = np.trapezoid(f[sel, 1] ** 2, tt)
        out[w, 1] = np.trapezoid(f[sel, 3] ** 2, tt)
        out[w, 2] = np.trapezoid(f[sel, 4] ** 2, tt)
        out[w, 3] = np.trapezoid(stick[sel], tt)
        out[w, 4], out[w, 5] = y[sel, 1].min(), y[sel, 1].max()
        out[w, 6] = np.trapezoid(rho[sel], tt)
        out[w, 7], out[w, 8] = rho[sel].min(), rho[sel].max()
        out[w, 9], out[w, 10] = vr[sel].min(), vr[sel].max()
    return out


def reference_windows(
    p: np.ndarray, y0: np.ndarray, duration: float, numerics, window: float, stick_tol: float
) -> tuple[np.ndarray, int]:
    """Slow reference: :func:`brakefiv.simulate.kernel.integrate` for ``duration`` [s] from ``y0``
    (6 states, parameter vector ``p`` of :meth:`BrakeModel.to_array`), cut into windows.

    Returns ``(stats (n_windows, N_STATS), accepted steps)``.
    """
    from brakefiv.simulate import kernel as K

    t, y, f, nsteps, _ = K.integrate(
        y0, p, float(duration), numerics.dt_out, numerics.rtol, numerics.atol_vector(), numerics.h_max
    )
    n_windows = int(round(duration / window))
    return window_stats_of_record(t, y, f, float(p[K.P_R]), window, n_windows, stick_tol), int(nsteps)


# ----------------------------------------------------------------- the verdict of a run
@dataclass(frozen=True)
class Rules:
    """Early-stop and verdict rules of the runs (config ``simulate.plausible.run``).

    ``duration`` [s]: longest run; ``window`` [s]: window of the envelope; ``discard`` [s]: a
    run that reaches ``duration`` is judged over ``t >= discard``; ``converge_windows`` (m):
    a converged envelope spans 2 m windows within ``1 +- converge_tolerance``;
    ``sustain_ratio``: the late half of the judged span must keep at least this share of the
    early half's RMS (the bifurcation stage's ``late >= 0.9 early``); ``grow``: a small start
    converges only after growing by this factor over its first window; ``decay``: a small start
    of a linearly stable set has decayed once it falls to this share of its first window;
    ``floor`` [m s-2]: pad RMS floor (``simulate.claims.rms_floor.pad``); ``skid_fraction``: a
    mean wheelset speed below this share of the steady speed (or above ``2 -`` it) is a skid
    (or a spin).
    """

    duration: float
    window: float
    discard: float
    converge_windows: int
    converge_tolerance: float
    sustain_ratio: float
    grow: float
    decay: float
    floor: float
    skid_fraction: float

    @classmethod
    def from_config(cls, run: dict, floor: float) -> Rules:
        return cls(
            duration=float(run["duration"]),
            window=float(run["window"]),
            discard=float(run["discard"]),
            converge_windows=int(run["converge_windows"]),
            converge_tolerance=float(run["converge_tolerance"]),
            sustain_ratio=float(run["sustain_ratio"]),
            grow=float(run["grow"]),
            decay=float(run["decay"]),
            floor=float(floor),
            skid_fraction=float(run["skid_fraction"]),
        )

    @property
    def n_windows(self) -> int:
        return int(round(self.duration / self.window))

    @property
    def first_judged(self) -> int:
        """First window of the judged span of a run that reaches ``duration``."""
        return int(round(self.discard / self.window))


def integrate(
    par: np.ndarray, code: int, law: np.ndarray, y0: np.ndarray, rules: Rules, rtol: float, atol: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`integrate_runs` with the early-stop settings of ``rules``; ``atol``: the 6-state
    vector of :meth:`brakefiv.simulate.runs.Numerics.atol_vector` (its first 5 components)."""
    return integrate_runs(
        par,
        int(code),
        np.ascontiguousarray(law, dtype=float),
        np.ascontiguousarray(y0, dtype=float),
        rules.window,
        rules.n_windows,
        float(rtol),
        np.ascontiguousarray(np.asarray(atol, dtype=float)[:5]),
        rules.floor,
        rules.converge_tolerance,
        rules.converge_windows,
        rules.grow,
        rules.decay,
        rules.skid_fraction,
    )


def judge(
    stats: np.ndarray,
    status: np.ndarray,
    nwin: np.ndarray,
    rules: Rules,
    small: np.ndarray,
    stable: np.ndarray,
) -> dict:
    """Verdict and response measures of each run from its window statistics.

    The judged span: the last ``2 m`` windows of a converged run, the windows after ``discard``
    of a run that reached ``duration``, the last ``2 m`` windows after the start window (or as
    many as exist) of a run that decayed or left steady braking. Its late half gives the
    measures; ``decay_ratio`` = RMS(late half) / RMS(early half) of the pad acceleration.

    *Sustained* = the run neither decayed nor left steady braking, its late RMS reaches the
    floor and, where steady sliding is linearly stable (``stable``), ``decay_ratio >=
    sustain_ratio`` (no decay) and a small start has grown above its first window (a
    self-excited vibration grows from a small start; a slowly decaying one need not fall by
    10 % between two halves). Where steady sliding is linearly unstable it repels: a run that
    stays in steady braking cannot decay onto it, however its envelope fluctuates or however
    slowly it grows within the run (its ``decay_ratio`` is still reported). *Left steady braking* =
    status 3 or 5 (a drift: linearly unstable without pad vibration, also at the end of the run),
    or a mean wheelset speed over the late half below ``skid_fraction`` (a skid) or
    above ``2 - skid_fraction`` (a spin) of the steady speed.

    Returns a dict of arrays over runs: ``sustained``, ``left_braking``, ``decay_ratio``,
    ``rms_pad`` [m s-2], ``rms_disc``, ``rms_wheel`` [rad s-2], ``slide_amplitude`` [m s-1],
    ``stick_fraction`` [1], ``min_sliding_speed``, ``max_sliding_speed`` [m s-1], ``duration`` [s].
    """
    n = status.size
    w = rules.window
    m = rules.converge_windows
    out = {
        k: np.full(n, np.nan)
        for k in (
            "decay_ratio",
            "rms_pad",
            "rms_disc",
            "rms_wheel",
            "slide_amplitude",
            "stick_fraction",
            "min_sliding_speed",
            "max_sliding_speed",
            "wheel_ratio",
        )
    }
    sustained = np.zeros(n, dtype=bool)
    left = (status == 3) | (status == 5)
    for i in range(n):
        k = int(nwin[i])
        if status[i] == 0:
            lo = rules.first_judged
        elif status[i] == 1:
            lo = k - 2 * m
        else:
            lo = max(1, k - 2 * m) if k >= 3 else 0
        span = np.arange(lo, k)
        if span.size < 2:
            continue
        half = span.size // 2
        early, late = span[: span.size - half], span[span.size - half :]
        s = stats[i]
        e_rms = np.sqrt(s[early, 0].sum() / (early.size * w))
        l_rms = np.sqrt(s[late, 0].sum() / (late.size * w))
        tl = late.size * w
        out["decay_ratio"][i] = l_rms / e_rms if e_rms > 0 else (np.inf if l_rms > 0 else np.nan)
        out["rms_pad"][i] = l_rms
        out["rms_disc"][i] = np.sqrt(s[late, 1].sum() / tl)
        out["rms_wheel"][i] = np.sqrt(s[late, 2].sum() / tl)
        out["stick_fraction"][i] = s[late, 3].sum() / tl
        out["slide_amplitude"][i] = 0.5 * (s[late, 5].max() - s[late, 4].min())
        out["min_sliding_speed"][i] = s[late, 9].min()
        out["max_sliding_speed"][i] = s[late, 10].max()
        rho = s[late, 6].sum() / tl
        out["wheel_ratio"][i] = rho
        if status[i] in (0, 1):
            if rho < rules.skid_fraction or rho > 2.0 - rules.skid_fraction:
                left[i] = True
                continue
            if not stable[i]:  # steady sliding repels: the vibration cannot decay onto it
                sustained[i] = l_rms >= rules.floor
                left[i] = not sustained[i]  # ... and without pad vibration the run drifts away
                continue
            grown = (not small[i]) or l_rms > np.sqrt(s[0, 0] / w)
            sustained[i] = l_rms >= rules.floor and out["decay_ratio"][i] >= rules.sustain_ratio and grown
    out["sustained"] = sustained & ~left
    out["left_braking"] = left
    out["duration"] = nwin.astype(float) * w
    return out
