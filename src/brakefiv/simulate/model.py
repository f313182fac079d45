"""The 3-DOF brake model of paper A (Wang et al. 2026, sec. 4.1, eqs 6-18, Fig. 9).

Equations as implemented (our reading, see docs/brake-model.md)::

    m z''  + c1 z' + k1 z                  = F_f = F_b mu(v_r)                       (6a, 8)
    J1 w1' + c2 (w1 - w2) + k2 q           = -n F_b r [mu(v_r) - mu(v_r0)]           (6b, 9)
    J2 w2' + c2 (w2 - w1) - k2 q           = T_w = T_g(s) - T_g(s0)                  (6c, 17-18)
    q' = w1 - w2,   v_r = (omega0 + w1) r - z',   v_r0 = omega0 r                     (7)
    s  = 1 - (omega0 + w2) R0 / V0 = s0 - (1 - s0) w2 / omega0                       (11)
    T_g(s0) = n F_b r mu(v_r0)   (mean braking torque carried by mean adhesion)    (16)

with ``J1 = n_discs J_d`` (3 J_d in the paper), ``n`` the pad faces (6), ``q`` the
disc-wheelset twist relative to its static value. The mean motion (omega0, V0) is
prescribed: constant speed, or (rig configuration, ``deceleration=True``) the free
rigid-body deceleration ``(J1 + J2) omega0' = -n F_b r mu(v_r)`` with the inertial
load shared exactly between the two fluctuating equations. The rig configuration has
no wheel-rail contact (``adhesion=False``); during a drag run the rig drive holds the
flywheel speed (``held=True``).

Optional clamp-force forcing (disc runout, paper B's travelling wave, docs/brake-model.md
section 8): ``F_b(t) = F_b (1 + A cos(n theta + phi))`` with ``theta = omega0 t`` at constant
speed, set by :meth:`BrakeModel.with_runout` (``runout_amplitude = 0`` = off, the default)::

    m z'' + c1 z' + k1 z         = F_b(t) mu(v_r)
    J1 w1' + c2 (w1 - w2) + k2 q = -n r [F_b(t) mu(v_r) - F_b mu(v_r0)]
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.laws import MAX_LAW_PARAMS, Friction
from brakefiv.paperb.disc import disc_response
from brakefiv.simulate import adhesion as adh
from brakefiv.simulate import kernel as K
from brakefiv.units import kmh_to_ms

__all__ = [
    "G",
    "BrakeModel",
    "ForcingError",
    "pad_forcing_at",
    "rhs_reference",
    "rig_model",
    "runout_wave",
    "train_model",
]

G = 9.81  # standard gravity [m s-2]


class ForcingError(ConfigError, ValueError):
    """Invalid clamp-force forcing (runout order, amplitude, phase, or an unsupported run).

    A :class:`~brakefiv.errors.ConfigError` and a ``ValueError``; the message names the
    parameter and the problem.
    """


def runout_wave(
    t: float | np.ndarray,
    order: int,
    omega0: float,
    amplitude: float,
    phase: float,
    friction_radius: float,
) -> np.ndarray:
    """Disc surface wave under the pad, ``a cos(n omega0 t + phi)``, from paper B's eq. 5.

    Reading (Hassan et al. 2016, eqs 1-5): w_d(x, t) = A sin(k x - w2 t) cos(w1 t). A runout or
    thickness-variation wave of ``n`` nodal diameters is frozen in the disc and convected by
    the rotation: along the friction circle its wavelength is 2 pi r / n, so k = n / r (eq. 4);
    it passes a pad at arc position x with the surface speed r omega0, i.e. w2 = k r omega0 =
    n omega0 (f = n f_rot in place of the EMA frequency f_n); and it has no vibration of its
    own, so paper B's rotation factor cos(w1 t) is 1 (w1 = 0: the rotation is already in the
    travelling wave). The pad position x = ((pi/2 - phi) mod 2 pi) / k makes
    sin(k x - n omega0 t) = cos(n omega0 t + phi). Evaluated with
    :func:`brakefiv.paperb.disc.disc_response`.

    ``t`` [s]; ``omega0`` [rad/s]; ``amplitude`` in the unit of the wave (m for a height, 1
    for the relative clamp-force ripple A = k_c a / F_b); ``phase`` [rad];
    ``friction_radius`` [m]. Returns the wave at ``t`` (same shape as ``t``).
    """
    k = order / friction_radius
    x = ((0.5 * math.pi - phase) % (2.0 * math.pi)) / k
    tt = np.atleast_1d(np.asarray(t, dtype=float))
    w = disc_response(
        x,
        tt,
        np.array([amplitude], dtype=float),
        np.array([k]),
        np.array([order * omega0 / (2.0 * math.pi)]),
        0.0,
    )
    return w.reshape(np.shape(t))


def _check_runout(order: Any, amplitude: Any, phase: Any) -> tuple[int, float, float]:
    """Validate a clamp-force forcing; raise ForcingError naming the parameter."""
    for name, v in (("order", order), ("amplitude", amplitude), ("phase", phase)):
        if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
            raise ForcingError(f"runout {name} must be a number, got {v!r}")
        if not math.isfinite(float(v)):
            raise ForcingError(f"runout {name} must be finite, got {v!r}")
    if float(order) != int(order) or int(order) < 1:
        raise ForcingError(f"runout order must be an integer >= 1, got {order!r}")
    if not 0.0 <= float(amplitude) < 1.0:
        raise ForcingError(
            f"runout amplitude (relative clamp-force ripple A) must satisfy 0 <= A < 1, got {amplitude!r}"
        )
    return int(order), float(amplitude), float(phase)


@dataclass(frozen=True)
class BrakeModel:
    """Mechanical parameters of one configuration (train or rig) of the model."""

    name: str
    pad_mass: float  # m [kg]
    pad_damping: float  # c1 [N s/m]
    pad_stiffness: float  # k1 [N/m]
    disc_inertia: float  # J1 = n_discs * J_d [kg m2]
    wheel_inertia: float  # J2 (wheelset, or rig flywheel) [kg m2]
    torsional_damping: float  # c2 [N m s/rad]
    torsional_stiffness: float  # k2 [N m/rad]
    friction_radius: float  # r [m]
    faces: int  # pad faces n
    clamp_force: float  # F_b per face [N]
    rolling_radius: float  # R0 [m] (rig: wheel_radius of the speed conversion)
    adhesion: bool = False
    mu_m: float = 0.0
    s_m: float = 1.0
    k_mu: float = 0.0
    axle_load: float = 0.0  # W [N]
    branch: str = "adhesion"
    held: bool = False
    runout_order: int = 0  # n: clamp-force forcing at n x rotation frequency (0 with A = 0: off)
    runout_amplitude: float = 0.0  # A: relative clamp-force ripple, 0 <= A < 1 (0 = off)
    runout_phase: float = 0.0  # phi [rad]: phase of the forcing at t = 0
    regularisation_velocity: float = 0.0  # v_e [m/s] of sgn(v) -> tanh(v / v_e) (laws with a sign; 0: unset)

    def replace(self, **kw: Any) -> BrakeModel:
        return dataclasses.replace(self, **kw)

    def with_runout(self, order: int, amplitude: float, phase: float = 0.0) -> BrakeModel:
        """Copy with the clamp-force forcing F_b (1 + A cos(n omega0 t + phi)).

        Raises :class:`ForcingError` (a ValueError) for order < 1 or not an integer,
        amplitude outside [0, 1), or non-finite values.
        """
        n, a, ph = _check_runout(order, amplitude, phase)
        return self.replace(runout_order=n, runout_amplitude=a, runout_phase=ph)

    def mu(self, friction: Friction, v: Any) -> np.ndarray:
        """The friction coefficient the model integrates at sliding speed ``v`` [m/s].

        ``friction(v)`` for a law without a sign function (eq. (1): bit-identical to the law);
        for a law with one (Coulomb + viscous, Armstrong) the sign is regularised,
        ``sgn(v) -> tanh(v / v_e)`` with ``v_e`` = :attr:`regularisation_velocity`
        (:meth:`brakefiv.laws.Friction.smooth`, docs/brake-model.md "Laws with a sign function").
        """
        return friction.smooth(v, self.regularisation_velocity)

    def mu_slope(self, friction: Friction, v: Any) -> np.ndarray:
        """``d mu / d v`` [s/m] of :meth:`mu` at ``v`` [m/s] (the linearisation's friction slope)."""
        return friction.smooth_slope(v, self.regularisation_velocity)

    def check_friction(self, friction: Friction) -> None:
        """Raise :class:`ConfigError` unless the model can integrate ``friction``.

        The model needs a friction coefficient [1] of the sliding speed [m/s] (``quantity``
        ``mu``, ``velocity`` ``linear``), and a law with a sign function needs a regularisation
        velocity > 0 (``simulate.numerics.regularisation_velocity``).
        """
        if friction.quantity != "mu" or friction.velocity != "linear":
            raise ConfigError(
                f"model {self.name!r}: the brake model needs a friction coefficient law (quantity 'mu') "
                f"of the sliding speed in m/s (velocity 'linear'), got {friction.describe()} with "
                f"quantity {friction.quantity!r}, velocity {friction.velocity!r}"
            )
        if friction.law.sign and not self.regularisation_velocity > 0.0:
            raise ConfigError(
                f"model {self.name!r}: friction law {friction.name!r} has a sign function; set "
                "simulate.numerics.regularisation_velocity > 0 [m/s] (docs/brake-model.md, "
                "'Laws with a sign function')"
            )

    def omega0(self, speed_kmh: float, friction: Friction) -> tuple[float, float, bool]:
        """Mean disc angular velocity [rad/s], mean slip s0 and wheel-slide flag at a speed.

        Train: omega0 = V0 (1 - s0) / R0 with s0 from T_g(s0) = n F_b r mu(omega0 r),
        solved by fixed-point iteration (s0 ~ 1e-3, converges in a few steps). Rig:
        omega0 = V / wheel_radius, s0 = 0.
        """
        v0 = kmh_to_ms(speed_kmh)
        om = v0 / self.rolling_radius
        if not self.adhesion:
            return om, 0.0, False
        s0, slide = 0.0, False
        for _ in range(50):
            s0, slide = self.static_slip(om, friction)
            om_new = v0 * (1.0 - s0) / self.rolling_radius
            if abs(om_new - om) < 1e-13 * max(om, 1.0):
                om = om_new
                break
            om = om_new
        if om <= 0.0:
            raise ConfigError(
                f"model {self.name!r} at {speed_kmh} km/h: mean slip s0 = {s0:g} locks the wheel; check "
                "simulate.train.adhesion (branch 'sliding' needs a root s0 < 1, i.e. a steeper k_mu)"
            )
        return om, s0, slide

    def static_slip(self, omega0: float, friction: Friction) -> tuple[float, bool]:
        """Mean slip s0 (eq 12, 16): adhesion demand = mean friction torque / (W R0)."""
        mu0 = float(self.mu(friction, omega0 * self.friction_radius))
        demand = (
            self.faces
            * self.clamp_force
            * self.friction_radius
            * mu0
            / (self.axle_load * self.rolling_radius)
        )
        return adh.static_slip(abs(demand), self.mu_m, self.s_m, self.k_mu, self.branch)

    def to_array(self, friction: Friction, deceleration: bool = False, omega_end: float = 0.0) -> np.ndarray:
        """Flat parameter vector for :mod:`brakefiv.simulate.kernel` (layout: its ``P_*`` slots).

        The friction law goes in as its code (``P_LAW_CODE``) and values (``P_LAW`` ...,
        :meth:`brakefiv.laws.Friction.kernel_vector`), with the regularisation velocity in
        ``P_VE``. Raises :class:`ConfigError` for a law the model cannot integrate
        (:meth:`check_friction`) or a deceleration run of the train configuration.
        """
        self.check_friction(friction)
        if deceleration and self.adhesion:
            raise ConfigError(
                f"model {self.name!r}: deceleration runs are implemented for the rig configuration "
                "(no wheel-rail contact) only"
            )
        p = np.zeros(K.N_PARAMS)
        p[K.P_M] = self.pad_mass
        p[K.P_C1] = self.pad_damping
        p[K.P_K1] = self.pad_stiffness
        p[K.P_J1] = self.disc_inertia
        p[K.P_J2] = self.wheel_inertia
        p[K.P_C2] = self.torsional_damping
        p[K.P_K2] = self.torsional_stiffness
        p[K.P_R] = self.friction_radius
        p[K.P_NF] = self.faces
        p[K.P_FB] = self.clamp_force
        p[K.P_LAW_CODE] = friction.kernel_code
        p[K.P_LAW : K.P_LAW + MAX_LAW_PARAMS] = friction.kernel_vector()
        p[K.P_VE] = self.regularisation_velocity
        p[K.P_ADH] = 1.0 if self.adhesion else 0.0
        p[K.P_MUM] = self.mu_m
        p[K.P_SM] = self.s_m
        p[K.P_KMU] = self.k_mu
        p[K.P_W] = self.axle_load
        p[K.P_R0] = self.rolling_radius
        p[K.P_BRANCH] = 1.0 if self.branch == "sliding" else 0.0
        p[K.P_MODE] = 1.0 if deceleration else 0.0
        p[K.P_HELD] = 1.0 if (self.held and not deceleration) else 0.0
        p[K.P_OMEND] = omega_end
        if self.runout_amplitude != 0.0:
            if deceleration:
                raise ForcingError(
                    f"model {self.name!r}: clamp-force (runout) forcing is only supported at constant "
                    "speed (theta = omega0 t); set runout_amplitude = 0 for a deceleration run"
                )
            n, a, ph = _check_runout(self.runout_order, self.runout_amplitude, self.runout_phase)
            p[K.P_RO_ORDER] = n
            p[K.P_RO_AMP] = a
            p[K.P_RO_PHASE] = ph
        return p

    def equilibrium(self, speed_kmh: float, friction: Friction) -> np.ndarray:
        """Steady sliding state [z, z', q, w1, w2, omega0] at constant speed."""
        om, _, _ = self.omega0(speed_kmh, friction)
        z0 = self.clamp_force * float(self.mu(friction, om * self.friction_radius)) / self.pad_stiffness
        return np.array([z0, 0.0, 0.0, 0.0, 0.0, om])

    def energy(self, y: np.ndarray) -> np.ndarray:
        """Mechanical energy of the fluctuating motion [J] (for the conservation test)."""
        y = np.atleast_2d(y)
        return 0.5 * (
            self.pad_mass * y[:, 1] ** 2
            + self.pad_stiffness * y[:, 0] ** 2
            + self.torsional_stiffness * y[:, 2] ** 2
            + self.disc_inertia * y[:, 3] ** 2
            + self.wheel_inertia * y[:, 4] ** 2
        )


def train_model(cfg: dict[str, Any], regularisation_velocity: float = 0.0) -> BrakeModel:
    """Train configuration (three axle-mounted discs, wheel-rail adhesion) from config.

    Parameters
    ----------
    cfg
        ``simulate.train`` (SI units as documented in the schema; ``axle_load`` as mass [kg]).
    regularisation_velocity
        ``simulate.numerics.regularisation_velocity`` [m/s] (needed by laws with a sign function only).

    Returns
    -------
    BrakeModel
        ``name="train"``, adhesion on, wheelset free.
    """
    a = cfg["adhesion"]
    return BrakeModel(
        name="train",
        pad_mass=cfg["pad_mass"],
        pad_damping=cfg["pad_damping"],
        pad_stiffness=cfg["pad_stiffness"],
        disc_inertia=cfg["discs"] * cfg["disc_inertia"],
        wheel_inertia=cfg["wheelset_inertia"],
        torsional_damping=cfg["torsional_damping"],
        torsional_stiffness=cfg["torsional_stiffness"],
        friction_radius=cfg["friction_radius"],
        faces=2 * cfg["discs"],
        clamp_force=cfg["clamp_force"],
        rolling_radius=cfg["rolling_radius"],
        adhesion=True,
        mu_m=a["mu_m"],
        s_m=a["s_m"],
        k_mu=a["k_mu"],
        axle_load=cfg["axle_load"] * G,
        branch=a["branch"],
        held=False,
        regularisation_velocity=float(regularisation_velocity),
    )


def rig_model(
    cfg: dict[str, Any], attrs: dict[str, Any], path: str = "<rig>", regularisation_velocity: float = 0.0
) -> BrakeModel:
    """Rig configuration: geometry from the rig attributes, the rest from config.

    Parameters
    ----------
    cfg
        ``simulate.rig``.
    attrs
        Global attributes of a preprocessed condition (PRE_COND): ``friction_radius``,
        ``wheel_radius`` [m], ``pads``, ``nominal_normal_force`` [N].
    path
        The file of ``attrs``, for the error message.
    regularisation_velocity
        As in :func:`train_model`.

    Returns
    -------
    BrakeModel
        ``name="rig"``, no adhesion, flywheel held by the drive (drag).

    Raises
    ------
    InputDataError
        A missing attribute, naming ``path``.
    """
    missing = [
        k for k in ("friction_radius", "wheel_radius", "pads", "nominal_normal_force") if k not in attrs
    ]
    if missing:
        raise InputDataError(f"{path}: missing global attribute(s) {missing}")
    return BrakeModel(
        name="rig",
        pad_mass=cfg["pad_mass"],
        pad_damping=cfg["pad_damping"],
        pad_stiffness=cfg["pad_stiffness"],
        disc_inertia=cfg["disc_inertia"],
        wheel_inertia=cfg["flywheel_inertia"],
        torsional_damping=cfg["shaft_damping"],
        torsional_stiffness=cfg["shaft_stiffness"],
        friction_radius=float(attrs["friction_radius"]),
        faces=int(attrs["pads"]),
        clamp_force=float(attrs["nominal_normal_force"]),
        rolling_radius=float(attrs["wheel_radius"]),
        adhesion=False,
        held=True,
        regularisation_velocity=float(regularisation_velocity),
    )


def pad_forcing_at(t: float, dt: float, u: np.ndarray) -> float:
    """Stochastic pad forcing [m s-2] at ``t`` [s]: linear interpolation of the samples ``u``
    taken every ``dt`` [s] from t = 0, held at the end values outside them (the kernel's rule)."""
    x = t / dt
    i = math.floor(x)
    if i < 0:
        return float(u[0])
    if i >= u.size - 1:
        return float(u[-1])
    w = x - i
    return float(u[i] + w * (u[i + 1] - u[i]))


def rhs_reference(
    t: float,
    y: np.ndarray,
    model: BrakeModel,
    friction: Friction,
    deceleration: bool = False,
    forcing: tuple[float, np.ndarray] | None = None,
) -> np.ndarray:
    """Pure-Python right-hand side of the model equations (readable reference of the kernel).

    Parameters
    ----------
    t
        Time [s].
    y
        State ``[z, z', q, w1, w2, omega0]`` (SI units, module doc).
    model
        The brake model.
    friction
        The law with its values, evaluated with numpy as the model integrates it
        (:meth:`BrakeModel.mu`: the sign of a Coulomb law regularised at the model's velocity).
    deceleration
        Free deceleration (mode 1) instead of constant mean speed.
    forcing
        ``(dt, u)``: the calibrated stochastic pad forcing, acceleration-equivalent samples ``u``
        [m s-2] every ``dt`` [s], added to z'' (:func:`pad_forcing_at`); None: none.

    Returns
    -------
    numpy.ndarray
        ``dy/dt`` (6,). With a clamp-force forcing (``model.runout_amplitude`` != 0, constant
        speed only) the clamp force is ``F_b (1 + w(t))`` with ``w`` paper B's travelling wave
        (:func:`runout_wave`, amplitude A); a deceleration run with forcing raises ForcingError.
    """
    z, zd, q, w1, w2, om0 = (float(v) for v in y)
    r, fb, n = model.friction_radius, model.clamp_force, model.faces
    vr = (om0 + w1) * r - zd
    mu = float(model.mu(friction, vr))
    forced = model.runout_amplitude != 0.0
    if forced and deceleration:
        raise ForcingError(
            f"model {model.name!r}: clamp-force (runout) forcing is only supported at constant speed"
        )
    fbt = fb
    if forced:
        wave = runout_wave(float(t), model.runout_order, om0, model.runout_amplitude, model.runout_phase, r)
        fbt = fb * (1.0 + float(wave))
    coupling = model.torsional_damping * (w1 - w2) + model.torsional_stiffness * q
    zdd = (fbt * mu - model.pad_damping * zd - model.pad_stiffness * z) / model.pad_mass
    if forcing is not None and len(forcing[1]) > 0:
        zdd += pad_forcing_at(float(t), float(forcing[0]), np.asarray(forcing[1], dtype=float))
    if deceleration:
        torque = n * fb * r * mu
        jt = model.disc_inertia + model.wheel_inertia
        om0d = -torque / jt
        w1d = (-torque * model.wheel_inertia / jt - coupling) / model.disc_inertia
        w2d = (torque * model.wheel_inertia / jt + coupling) / model.wheel_inertia
        return np.array([zd, zdd, w1 - w2, w1d, w2d, om0d])
    mu0 = float(model.mu(friction, om0 * r))
    if forced:
        w1d = (-n * r * (fbt * mu - fb * mu0) - coupling) / model.disc_inertia
    else:
        w1d = (-n * fb * r * (mu - mu0) - coupling) / model.disc_inertia
    tw = 0.0
    if model.adhesion and om0 > 0:
        s0, _ = model.static_slip(om0, friction)
        s = s0 - (1.0 - s0) * w2 / om0
        wr = model.axle_load * model.rolling_radius
        tw = (
            float(
                adh.adhesion_torque(
                    s, model.mu_m, model.s_m, model.k_mu, model.axle_load, model.rolling_radius
                )
            )
            - float(adh.adhesion_coefficient(s0, model.mu_m, model.s_m, model.k_mu)) * wr
        )
    w2d = 0.0 if model.held else (tw + coupling) / model.wheel_inertia
    return np.array([zd, zdd, w1 - w2, w1d, w2d, 0.0])
