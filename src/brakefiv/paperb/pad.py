"""Paper B pad model: free-free Euler-Bernoulli pad on a Pasternak foundation driven by the
disc wave, solved with the dynamic Green's function (Hassan et al. 2016, eqs 6-20).

Eq. 12 (our reading, see docs/greens-function.md):

    rho A w_b,tt + EI w_b,xxxx = F_n + f(x, t) + f_f(x, t)
    F_n = p A_p [delta(x - x_a) + delta(x - x_b)]                                (eq. 6)
    f   = k_p (w_d - w_b) + c_d (w_d - w_b),t - K_G (w_d - w_b),xx
          - c_ds (w_d - w_b),txx                                                (eqs 7-10)
    f_f(u) = -(mu / L) int_u^L F_T(u') du',   F_T = F_n + f                      (eq. 11)

The loads are lumped at the 18 points u_j of Table 5 with trapezoidal weights and the
pad response is the superposition w_b(x) = sum_j G(x, u_j) P_j + G(x, x_a) F_a +
G(x, x_b) F_b (eq. 13 superposed). Two solvers share this discretisation:

* :func:`line_response` -- steady harmonic response at one frequency with the closed-form
  Green's function: the closed loop of Fig. 7 at its fixed point, a linear solve;
* :func:`simulate` -- the closed-loop time simulation of Fig. 7 in modal coordinates of
  the free-free pad (rigid-body modes included): forces from the relative disc-pad motion
  -> pad motion -> fed back, integrated exactly over each step (matrix exponential,
  first-order hold on the disc input).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from brakefiv.errors import ConfigError
from brakefiv.paperb import greens

__all__ = [
    "PadModelError",
    "PadModel",
    "friction_operator",
    "piston_friction",
    "line_response",
    "line_response_full",
    "disc_line_amplitudes",
    "ModalSystem",
    "modal_system",
    "closed_loop_eigenvalues",
    "simulate",
]


class PadModelError(ConfigError):
    """The pad model parameters are unusable (e.g. non-positive stiffness, points off the pad)."""


@dataclass(frozen=True)
class PadModel:
    """Parameters of eq. 12 in SI units (per-unit-length foundation constants)."""

    length: float  #: L [m]
    rho_a: float  #: rho A_cs [kg/m]
    ei: float  #: E I [N m2]
    k_p: float  #: foundation stiffness per unit length [N m-2]
    c_d: float  #: foundation damping per unit length [N s m-2]
    k_g: float  #: Pasternak shear stiffness K_G [N]
    c_ds: float  #: shear damping c_ds [N s]
    mu: float  #: friction coefficient [1]
    x_a: float  #: piston point a [m]
    x_b: float  #: piston point b [m]
    piston_force: float  #: p A_p per piston [N]
    points: tuple[float, ...]  #: Table 5 points u_j [m]

    def __post_init__(self) -> None:
        for name in ("length", "rho_a", "ei"):
            if not getattr(self, name) > 0:
                raise PadModelError(f"pad parameter {name!r} must be > 0, got {getattr(self, name)}")
        for name in ("k_p", "c_d", "k_g", "c_ds", "mu"):
            if getattr(self, name) < 0:
                raise PadModelError(f"pad parameter {name!r} must be >= 0, got {getattr(self, name)}")
        u = np.asarray(self.points)
        if u.size < 2 or u.min() < 0 or u.max() > self.length + 1e-12 or np.any(np.diff(u) <= 0):
            raise PadModelError("pad points u must increase and lie in [0, L]")
        for name in ("x_a", "x_b"):
            if not 0 <= getattr(self, name) <= self.length:
                raise PadModelError(f"pad parameter {name!r} must lie in [0, L]")

    @property
    def u(self) -> np.ndarray:
        return np.asarray(self.points, dtype=float)

    @property
    def weights(self) -> np.ndarray:
        """Trapezoidal weights of the points [m] (sum = span of the points)."""
        u = self.u
        w = np.zeros_like(u)
        d = np.diff(u)
        w[:-1] += d / 2
        w[1:] += d / 2
        return w

    def with_(self, **kw: float) -> PadModel:
        return replace(self, **kw)


def friction_operator(model: PadModel) -> np.ndarray:
    """Matrix R with (R F)_j = F_j - (mu/L) sum_{i: u_i >= u_j} w_i F_i (eq. 11 on the points)."""
    u, w = model.u, model.weights
    upper = (u[None, :] >= u[:, None]).astype(float) * w[None, :]
    return np.eye(u.size) - model.mu / model.length * upper


def piston_friction(model: PadModel) -> np.ndarray:
    """Friction load density at the points from the piston forces, -(mu/L) sum over x >= u_j [N/m]."""
    u = model.u
    cnt = (model.x_a >= u).astype(float) + (model.x_b >= u).astype(float)
    return -model.mu / model.length * model.piston_force * cnt


# ---------------------------------------------------------------- frequency domain
def line_response(
    model: PadModel,
    omega: float,
    wd: np.ndarray,
    x_obs: np.ndarray,
) -> np.ndarray:
    """Steady pad response to one harmonic disc line, with the closed-form Green's function.

    ``wd`` is the complex amplitude C_j of the disc motion Re[C_j e^{i w t}] at the points
    (shape (P,) or (P, K) for K lines at the same w); ``omega`` > 0 [rad/s]. The disc
    curvature is taken as -k^2 wd only through ``wd_xx`` = 0 here (the default K_G =
    c_ds = 0); see :func:`line_response_full`. Returns complex w_b at ``x_obs``.
    """
    return line_response_full(model, omega, wd, np.zeros_like(wd), x_obs)


def line_response_full(
    model: PadModel,
    omega: float,
    wd: np.ndarray,
    wd_xx: np.ndarray,
    x_obs: np.ndarray,
) -> np.ndarray:
    """As :func:`line_response` with the disc curvature amplitude ``wd_xx`` [1/m] given.

    Solves (I + (z G0 - y G2) W R) f = z wd - y wd_xx for the load density f at the
    points, with z = k_p + i w c_d, y = K_G + i w c_ds, G0 = G(u_i, u_j), G2 = G''(u_i, u_j),
    and returns w_b(x_obs) = G(x_obs, u) W R f.
    """
    u, w = model.u, model.weights
    om = np.array([omega], dtype=float)
    g0 = greens.greens(u, u, om, model.length, model.rho_a, model.ei)[0]
    g2 = greens.greens(u, u, om, model.length, model.rho_a, model.ei, deriv=2)[0]
    gx = greens.greens(np.atleast_1d(x_obs), u, om, model.length, model.rho_a, model.ei)[0]
    z = model.k_p + 1j * omega * model.c_d
    y = model.k_g + 1j * omega * model.c_ds
    wr = w[:, None] * friction_operator(model)
    lhs = np.eye(u.size) + (z * g0 - y * g2) @ wr
    f = np.linalg.solve(lhs, z * wd - y * wd_xx)
    return gx @ (wr @ f)


def disc_line_amplitudes(
    u: np.ndarray, amplitudes: np.ndarray, wavenumbers: np.ndarray, freqs_hz: np.ndarray, omega1: float
) -> list[tuple[float, int, np.ndarray, np.ndarray]]:
    """Split eq. 5 into its 2N harmonic lines (f_n -/+ w1/2pi) as complex amplitudes.

    (1/2) A sin(k x - W t) = Re[C(x) e^{i W t}] with C = (i/2) A e^{-i k x}. Returns a list
    of (angular frequency W [rad/s], mode index n, C at ``u`` [m], C_xx = -k^2 C [1/m]).
    """
    out = []
    for i, (a, k, f) in enumerate(zip(amplitudes, wavenumbers, freqs_hz, strict=True)):
        for sgn in (-1.0, 1.0):
            big_w = 2 * np.pi * f + sgn * omega1
            c = 0.5j * a * np.exp(-1j * k * u)
            out.append((big_w, i + 1, c, -(k**2) * c))
    return out


# ---------------------------------------------------------------- time domain
@dataclass(frozen=True)
class ModalSystem:
    """Closed-loop pad in modal coordinates: z = [eta, eta_t], z_t = A z + B r(t)."""

    a: np.ndarray  #: (2M, 2M) state matrix [1/s, 1/s^2]
    phi_u: np.ndarray  #: (M, P) modes at the points
    phi2_u: np.ndarray  #: (M, P) curvature of the modes at the points
    load: np.ndarray  #: (M, P) projection of load density at the points on the modes / (rho A)
    static: np.ndarray  #: (M,) modal piston load (incl. its friction) / (rho A) [m/s^2]
    omegas: np.ndarray  #: (M,) free-free natural frequencies [rad/s]


def modal_system(model: PadModel, n_flex: int) -> ModalSystem:
    """Assemble the closed loop of Fig. 7 in the free-free modes (heave, pitch, n_flex flexural).

    rho A (eta_tt + W^2 eta) = Phi W R f + Phi W f_piston_friction + phi(x_a) F_a + phi(x_b) F_b
    with f the foundation load density of the relative motion (eqs 7-10); the terms of f
    that depend on the pad motion are moved into the state matrix.
    """
    u, w = model.u, model.weights
    bl, phi = greens.mode_shapes(u, model.length, n_flex)
    _, phi2 = greens.mode_shapes(u, model.length, n_flex, deriv=2)
    _, phi_ab = greens.mode_shapes(np.array([model.x_a, model.x_b]), model.length, n_flex)
    om = greens.natural_frequencies(bl, model.length, model.rho_a, model.ei)
    load = phi @ (w[:, None] * friction_operator(model)) / model.rho_a  # (M, P)
    k_fb = load @ (model.k_p * phi.T - model.k_g * phi2.T)  # (M, M)
    c_fb = load @ (model.c_d * phi.T - model.c_ds * phi2.T)
    m = om.size
    a = np.zeros((2 * m, 2 * m))
    a[:m, m:] = np.eye(m)
    a[m:, :m] = -np.diag(om**2) - k_fb
    a[m:, m:] = -c_fb
    static = (phi @ (w * piston_friction(model)) + phi_ab.sum(axis=1) * model.piston_force) / model.rho_a
    return ModalSystem(a=a, phi_u=phi, phi2_u=phi2, load=load, static=static, omegas=om)


def closed_loop_eigenvalues(system: ModalSystem) -> np.ndarray:
    """Eigenvalues [1/s] of the closed-loop state matrix (growth rate = real part)."""
    return np.linalg.eigvals(system.a)


def simulate(
    model: PadModel,
    system: ModalSystem,
    t: np.ndarray,
    wd: np.ndarray,
    wd_t: np.ndarray,
    wd_xx: np.ndarray,
    wd_xxt: np.ndarray,
    x_obs: np.ndarray,
) -> np.ndarray:
    """Closed-loop time simulation (Fig. 7) from rest, returns w_b(x_obs, t) [m], shape (X, T).

    ``wd``, ``wd_t``, ``wd_xx``, ``wd_xxt`` are the disc motion at the points, its time
    derivative, curvature and curvature rate, shape (P, T), on the uniform grid ``t`` [s].
    Each step is exact for a disc input that is linear within the step.
    """
    from scipy.linalg import expm

    dt = float(t[1] - t[0])
    m = system.omegas.size
    n = 2 * m
    # modal input r(t) = load @ (k_p wd + c_d wd_t - K_G wd_xx - c_ds wd_xxt) + static
    r = (
        system.load @ (model.k_p * wd + model.c_d * wd_t - model.k_g * wd_xx - model.c_ds * wd_xxt)
        + system.static[:, None]
    )
    bmat = np.zeros((n, m))
    bmat[m:, :] = np.eye(m)
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = system.a * dt
    big[:n, n : n + m] = bmat * dt
    big[n : n + m, n + m :] = np.eye(m)
    e = expm(big)
    ad, g1, g2 = e[:n, :n], e[:n, n : n + m], e[:n, n + m :]
    b0 = g1 - g2
    b1 = g2
    z = np.zeros(n)
    states = np.empty((t.size, m))
    states[0] = 0.0
    rt = r.T
    for k in range(t.size - 1):
        z = ad @ z + b0 @ rt[k] + b1 @ rt[k + 1]
        states[k + 1] = z[:m]
    _, phi_x = greens.mode_shapes(np.atleast_1d(x_obs), model.length, m - 2)
    return phi_x.T @ states.T
