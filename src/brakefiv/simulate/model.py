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
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.simulate import adhesion as adh
from brakefiv.simulate import kernel as K

G = 9.81  # standard gravity [m s-2]


@dataclass(frozen=True)
class Friction:
    """Stribeck parameters (paper A eq. 1); velocity = sliding speed [m/s]."""

    mu_s: float
    mu_k: float
    alpha: float  # [s/m]
    beta: float  # [s/m]

    @classmethod
    def from_identify(cls, data: dict[str, Any], path: str = "<params>") -> Friction:
        """From an identify ``params.json`` document; raises InputDataError naming the key."""
        if data.get("model") != "stribeck":
            raise InputDataError(f"{path}: key 'model' must be 'stribeck', got {data.get('model')!r}")
        prm = data.get("params")
        if not isinstance(prm, dict):
            raise InputDataError(f"{path}: missing object 'params'")
        vals = {}
        for k in ("mu_s", "mu_k", "alpha", "beta"):
            v = prm.get(k)
            if not isinstance(v, int | float) or not math.isfinite(v):
                raise InputDataError(f"{path}: params.{k} must be a finite number, got {v!r}")
            vals[k] = float(v)
        if vals["alpha"] < 0 or vals["beta"] <= 0 or vals["mu_k"] < 0:
            raise InputDataError(f"{path}: params need alpha >= 0, beta > 0, mu_k >= 0, got {vals}")
        return cls(**vals)

    def mu(self, v: Any) -> np.ndarray:
        return adh.stribeck(v, self.mu_s, self.mu_k, self.alpha, self.beta)

    def slope(self, v: Any) -> np.ndarray:
        return adh.stribeck_slope(v, self.mu_s, self.mu_k, self.alpha, self.beta)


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

    def replace(self, **kw: Any) -> BrakeModel:
        return dataclasses.replace(self, **kw)

    def omega0(self, speed_kmh: float, friction: Friction) -> tuple[float, float, bool]:
        """Mean disc angular velocity [rad/s], mean slip s0 and wheel-slide flag at a speed.

        Train: omega0 = V0 (1 - s0) / R0 with s0 from T_g(s0) = n F_b r mu(omega0 r),
        solved by fixed-point iteration (s0 ~ 1e-3, converges in a few steps). Rig:
        omega0 = V / wheel_radius, s0 = 0.
        """
        v0 = speed_kmh / 3.6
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
        mu0 = float(friction.mu(omega0 * self.friction_radius))
        demand = (
            self.faces
            * self.clamp_force
            * self.friction_radius
            * mu0
            / (self.axle_load * self.rolling_radius)
        )
        return adh.static_slip(abs(demand), self.mu_m, self.s_m, self.k_mu, self.branch)

    def to_array(self, friction: Friction, deceleration: bool = False, omega_end: float = 0.0) -> np.ndarray:
        """Flat parameter vector for :mod:`brakefiv.simulate.kernel`."""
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
        p[K.P_MUS] = friction.mu_s
        p[K.P_MUK] = friction.mu_k
        p[K.P_ALPHA] = friction.alpha
        p[K.P_BETA] = friction.beta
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
        return p

    def equilibrium(self, speed_kmh: float, friction: Friction) -> np.ndarray:
        """Steady sliding state [z, z', q, w1, w2, omega0] at constant speed."""
        om, _, _ = self.omega0(speed_kmh, friction)
        z0 = self.clamp_force * float(friction.mu(om * self.friction_radius)) / self.pad_stiffness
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


def train_model(cfg: dict[str, Any]) -> BrakeModel:
    """Train configuration (three axle-mounted discs, wheel-rail adhesion) from config."""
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
    )


def rig_model(cfg: dict[str, Any], attrs: dict[str, Any], path: str = "<rig>") -> BrakeModel:
    """Rig configuration: geometry from the rig attributes (PRE_COND global attributes
    friction_radius, wheel_radius, pads, nominal_normal_force), the rest from config."""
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
    )


def rhs_reference(
    t: float, y: np.ndarray, model: BrakeModel, friction: Friction, deceleration: bool = False
) -> np.ndarray:
    """Pure-Python right-hand side of the model equations (readable reference of the kernel)."""
    z, zd, q, w1, w2, om0 = (float(v) for v in y)
    r, fb, n = model.friction_radius, model.clamp_force, model.faces
    vr = (om0 + w1) * r - zd
    mu = float(friction.mu(vr))
    coupling = model.torsional_damping * (w1 - w2) + model.torsional_stiffness * q
    zdd = (fb * mu - model.pad_damping * zd - model.pad_stiffness * z) / model.pad_mass
    if deceleration:
        torque = n * fb * r * mu
        jt = model.disc_inertia + model.wheel_inertia
        om0d = -torque / jt
        w1d = (-torque * model.wheel_inertia / jt - coupling) / model.disc_inertia
        w2d = (torque * model.wheel_inertia / jt + coupling) / model.wheel_inertia
        return np.array([zd, zdd, w1 - w2, w1d, w2d, om0d])
    mu0 = float(friction.mu(om0 * r))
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
