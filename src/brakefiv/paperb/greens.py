"""Dynamic Green's function of a free-free Euler-Bernoulli beam (Hassan et al. 2016, eqs 14-20).

G(x, u; w) [m/N] is the steady harmonic deflection at x [m] of a uniform beam of
length L [m], mass per length rho*A [kg/m] and bending stiffness E*I [N m2], with free
ends, under a unit harmonic point force at u [m] and angular frequency w [rad/s]:

    EI G'''' - rho A w^2 G = delta(x - u),   G''(0) = G'''(0) = G''(L) = G'''(L) = 0   (eqs 15, 18)
    G, G', G'' continuous at x = u,  EI [G'''(u+) - G'''(u-)] = 1                     (eqs 19, 20)
    q^4 = rho A w^2 / (EI)   (eq. 17 as printed lost rho)

Closed form (eq. 14). We write G = g_inf(x - u) + sum_i c_i psi_i(x) with the bounded
fundamental solution g_inf(s) = -(exp(-q|s|) + sin(q|s|)) / (4 q^3 EI), which already
has the unit shear jump and continuity of eqs 19-20, and the well-scaled homogeneous
basis psi = (cos qx, sin qx, exp(-qx), exp(-q(L - x))). The four free-end conditions
(eq. 18) give a 4x4 system for c that depends on q only; :func:`paper_coefficients`
converts the result to the paper's A1..A4 (x <= u) and B1..B4 (x >= u) in the basis
(cos, sin, cosh, sinh). Everything is vectorised over frequencies, field points x and
load points u. :func:`greens_modal` is the modal-sum reference with the two rigid-body
modes included.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "wavenumber",
    "greens",
    "paper_coefficients",
    "eval_paper_form",
    "free_free_roots",
    "mode_shapes",
    "natural_frequencies",
    "greens_modal",
]


def wavenumber(omega: np.ndarray | float, rho_a: float, ei: float) -> np.ndarray:
    """Frequency parameter q [1/m] of eq. 17 (with rho restored): q^4 = rho A w^2 / (E I)."""
    om = np.asarray(omega)
    return (rho_a * om.astype(complex if np.iscomplexobj(om) else float) ** 2 / ei) ** 0.25


def _g_inf_hat(s: np.ndarray, q: np.ndarray, deriv: int, sign: np.ndarray | None = None):
    """4 q^3 EI x (d/dx)^deriv g_inf(s) divided by q^deriv, s = x - u.

    ``sign`` overrides sign(s) (used for one-sided limits at s = 0: the ends).
    """
    a = np.abs(s)
    sg = np.where(s >= 0, 1.0, -1.0) if sign is None else sign
    qa = q * a
    e, sn, cs = np.exp(-qa), np.sin(qa), np.cos(qa)
    if deriv == 0:
        return -(e + sn)
    if deriv == 1:
        return -sg * (-e + cs)
    if deriv == 2:
        return -(e - sn)
    if deriv == 3:
        return sg * (e + cs)
    raise ValueError(f"deriv must be 0..3, got {deriv}")


def _psi_hat(x: np.ndarray, q: np.ndarray, length: float, deriv: int) -> np.ndarray:
    """Homogeneous basis psi_i(x) differentiated ``deriv`` times, divided by q^deriv.

    ``x`` and ``q`` broadcast; the last axis of the result (size 4) is the basis index.
    """
    qx = q * x
    c, s = np.cos(qx), np.sin(qx)
    e1, e2 = np.exp(-qx), np.exp(-q * (length - x))
    table = {
        0: (c, s, e1, e2),
        1: (-s, c, -e1, e2),
        2: (-c, -s, e1, e2),
        3: (s, -c, -e1, e2),
    }
    return np.stack(np.broadcast_arrays(*table[deriv]), axis=-1)


def _coefficients(q: np.ndarray, u: np.ndarray, length: float) -> np.ndarray:
    """Scaled homogeneous coefficients c_hat, shape (F, U, 4), from the free-end conditions.

    Rows: G''(0-), G'''(0-), G''(L+), G'''(L+) = 0, evaluated on the outer side of the
    beam ends so that a load at an end (u = 0 or u = L, Table 5) is handled correctly.
    """
    qf = q[:, None]
    zero = np.zeros((q.size, 1))
    ell = np.full((q.size, 1), length)
    m = np.stack(
        [
            _psi_hat(zero, qf, length, 2)[:, 0],
            _psi_hat(zero, qf, length, 3)[:, 0],
            _psi_hat(ell, qf, length, 2)[:, 0],
            _psi_hat(ell, qf, length, 3)[:, 0],
        ],
        axis=1,
    )  # (F, 4, 4)
    uu = u[None, :]
    neg = -np.ones_like(uu)
    pos = np.ones_like(uu)
    rhs = -np.stack(
        np.broadcast_arrays(
            _g_inf_hat(0.0 - uu, qf, 2),
            _g_inf_hat(0.0 - uu, qf, 3, sign=neg),
            _g_inf_hat(length - uu, qf, 2),
            _g_inf_hat(length - uu, qf, 3, sign=pos),
        ),
        axis=-1,
    )  # (F, U, 4)
    return np.linalg.solve(m[:, None, :, :], rhs[..., None])[..., 0]


def greens(
    x: np.ndarray,
    u: np.ndarray,
    omega: np.ndarray,
    length: float,
    rho_a: float,
    ei: float,
    deriv: int = 0,
) -> np.ndarray:
    """Closed-form dynamic Green's function (eq. 14) or its x-derivative, shape (F, X, U).

    ``x``, ``u`` [m] (1-D), ``omega`` [rad/s] (1-D, > 0, not a free-free natural
    frequency). Units: G [m/N]; each x-derivative adds [1/m]. At x = u, G''' is the
    right-hand limit.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    u = np.atleast_1d(np.asarray(u, dtype=float))
    om = np.atleast_1d(np.asarray(omega))
    q = np.atleast_1d(wavenumber(om, rho_a, ei))
    c = _coefficients(q, u, length)  # (F, U, 4)
    psi = _psi_hat(x[None, :], q[:, None], length, deriv)  # (F, X, 4)
    hom = np.einsum("fxi,fui->fxu", psi, c)
    part = _g_inf_hat(x[None, :, None] - u[None, None, :], q[:, None, None], deriv)
    scale = q**deriv / (4.0 * q**3 * ei)
    return (hom + part) * scale[:, None, None]


def paper_coefficients(
    u: float, omega: float, length: float, rho_a: float, ei: float
) -> tuple[np.ndarray, np.ndarray]:
    """A1..A4 (0 <= x <= u) and B1..B4 (u <= x <= L) of eq. 14 in the basis
    (cos qx, sin qx, cosh qx, sinh qx), in [m/N]. For moderate qL only (cosh grows)."""
    q = (
        complex(wavenumber(omega, rho_a, ei))
        if np.iscomplexobj(omega)
        else float(wavenumber(omega, rho_a, ei))
    )
    c = _coefficients(np.array([q]), np.array([u], dtype=float), length)[0, 0]
    eql, equ, emqu = np.exp(-q * length), np.exp(q * u), np.exp(-q * u)
    squ, cqu = np.sin(q * u), np.cos(q * u)
    a = np.array(
        [
            c[0] - squ,
            c[1] + cqu,
            c[2] + c[3] * eql - emqu,
            -c[2] + c[3] * eql - emqu,
        ]
    )
    b = np.array(
        [
            c[0] + squ,
            c[1] - cqu,
            c[2] + c[3] * eql - equ,
            -c[2] + c[3] * eql + equ,
        ]
    )
    den = 4.0 * q**3 * ei
    return a / den, b / den


def eval_paper_form(
    x: np.ndarray, u: float, omega: float, length: float, rho_a: float, ei: float
) -> np.ndarray:
    """Evaluate eq. 14 literally from A1..A4, B1..B4 (a check of :func:`paper_coefficients`)."""
    a, b = paper_coefficients(u, omega, length, rho_a, ei)
    q = wavenumber(omega, rho_a, ei)
    x = np.asarray(x, dtype=float)
    basis = np.stack([np.cos(q * x), np.sin(q * x), np.cosh(q * x), np.sinh(q * x)], axis=-1)
    return np.where(x <= u, basis @ a, basis @ b)


# ---------------------------------------------------------------- modal reference
def free_free_roots(n: int) -> np.ndarray:
    """First ``n`` flexural roots beta_n L of cos(bL) cosh(bL) = 1 (4.730, 7.853, 10.996, ...)."""
    k = np.arange(1, n + 1)
    z = (k + 0.5) * np.pi
    for _ in range(60):
        # f(z) = cos z - 1/cosh z ; stable for large z
        sech = 2.0 * np.exp(-z) / (1.0 + np.exp(-2.0 * z))
        f = np.cos(z) - sech
        fp = -np.sin(z) + np.tanh(z) * sech
        step = f / fp
        z = z - step
        if np.all(np.abs(step) < 1e-15 * z):
            break
    return z


def mode_shapes(x: np.ndarray, length: float, n_flex: int, deriv: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Free-free modes normalised to int_0^L phi^2 dx = 1 [m^-1/2] (or their 2nd x-derivative).

    Returns (beta L values incl. two zeros for the rigid modes, shape (M,)) and the
    shapes, shape (M, X): heave 1/sqrt(L), pitch sqrt(12/L^3)(x - L/2), then flexural
    [cos bx + cosh bx - sigma (sin bx + sinh bx)] / sqrt(L), evaluated stably.
    ``deriv`` = 2 gives phi'' [m^-5/2] (zero for the rigid modes).
    """
    if deriv not in (0, 2):
        raise ValueError(f"deriv must be 0 or 2, got {deriv}")
    x = np.atleast_1d(np.asarray(x, dtype=float))
    bl = free_free_roots(n_flex)
    b = bl[:, None] / length
    bx = b * x[None, :]
    em = np.exp(-bl)[:, None]
    sn, cs = np.sin(bl)[:, None], np.cos(bl)[:, None]
    den = 1.0 - em**2 - 2.0 * sn * em  # (sinh bL - sin bL) * 2 exp(-bL)
    sigma = (1.0 + em**2 - 2.0 * cs * em) / den
    one_minus_sigma_growth = (cs - sn - em) * 2.0 * np.exp(bx - bl[:, None]) / den
    hyper = 0.5 * (one_minus_sigma_growth + (1.0 + sigma) * np.exp(-bx))  # cosh - sigma sinh
    if deriv == 0:
        flex = (np.cos(bx) - sigma * np.sin(bx) + hyper) / np.sqrt(length)
        rigid = np.stack(
            [np.full_like(x, 1.0 / np.sqrt(length)), np.sqrt(12.0 / length**3) * (x - length / 2)]
        )
    else:
        flex = b**2 * (-np.cos(bx) + sigma * np.sin(bx) + hyper) / np.sqrt(length)
        rigid = np.zeros((2, x.size))
    return np.concatenate([[0.0, 0.0], bl]), np.concatenate([rigid, flex])


def natural_frequencies(beta_l: np.ndarray, length: float, rho_a: float, ei: float) -> np.ndarray:
    """w_n = (beta_n L / L)^2 sqrt(EI / (rho A)) [rad/s]."""
    return (np.asarray(beta_l) / length) ** 2 * np.sqrt(ei / rho_a)


def greens_modal(
    x: np.ndarray,
    u: np.ndarray,
    omega: np.ndarray,
    length: float,
    rho_a: float,
    ei: float,
    n_flex: int = 2000,
) -> np.ndarray:
    """Modal-sum reference G = sum_i phi_i(x) phi_i(u) / (rho A (w_i^2 - w^2)), shape (F, X, U).

    Includes the rigid-body heave and pitch modes (w_i = 0) and ``n_flex`` flexural modes.
    """
    om = np.atleast_1d(np.asarray(omega))
    bl, phx = mode_shapes(x, length, n_flex)
    _, phu = mode_shapes(u, length, n_flex)
    wn = natural_frequencies(bl, length, rho_a, ei)
    den = rho_a * (wn[None, :] ** 2 - om[:, None] ** 2)  # (F, M)
    return np.einsum("mx,mu,fm->fxu", phx, phu, 1.0 / den)
