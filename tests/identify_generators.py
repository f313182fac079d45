"""Friction records with known answers for the identification tests and benchmarks.

A generator family of its own, independent of the virtual rig and of the laws' code: every
curve is written out here in numpy (the registry's evaluators are not called), so that a
mistake in a registered law cannot hide in its own test data.

Curves (``CURVES``): the laws of the registry (paper A's eq. (1), eq. (1) + viscous, Coulomb +
viscous, its direction-dependent variant, Armstrong-Helouvry's exponential map with delta = 1)
and curves outside it: the steady state of the LuGre model with a Gaussian Stribeck curve
(delta = 2), a power law ``F_c + k |v|^n`` (lubricated contact, no linear viscous term), an
offset exponential that *rises* to its sliding level (no hump), a Lorentzian Stribeck decay.

Velocity profiles (``PROFILES``): a two-sided sinusoidal sweep, a one-sided sweep, constant
speed set-points (a robot joint), back-and-forth positioning moves (trapezoidal), a single
decreasing pass (a stop) and a sparse set in random order.

Noise: white or AR(1) (coefficient ``phi``), scaled to a target R2 of the record. Units: the
record is generated in SI (linear m/s and N, or rotary rad/s and N m) and written to CSV in the
unit asked for (a units row, or none).

Ground truth is returned apart from the data (``Record.truth``); the analysis never sees it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

Array = np.ndarray


# ------------------------------------------------------------------ curves (written out, not the registry's)
def _sgn(v: Array) -> Array:
    return np.sign(v)


def eq1(v, mu_k, mu_s, alpha, beta):
    return (mu_k + (mu_s - mu_k) * np.exp(-alpha * np.abs(v))) * np.tanh(beta * v)


def eq1_viscous(v, mu_k, mu_s, alpha, beta, c_v):
    return eq1(v, mu_k, mu_s, alpha, beta) + c_v * v


def coulomb_viscous(v, F_c, F_v):
    return F_c * _sgn(v) + F_v * v


def asym(v, F_c_pos, F_v_pos, F_c_neg, F_v_neg):
    return np.where(v > 0, F_c_pos + F_v_pos * v, np.where(v < 0, -F_c_neg + F_v_neg * v, 0.0))


def exp_map(v, F_c, F_s, v_s, delta, F_v):
    return (F_c + (F_s - F_c) * np.exp(-(np.abs(v / v_s) ** delta))) * _sgn(v) + F_v * v


def power_law(v, F_c, k, n):
    return (F_c + k * np.abs(v) ** n) * _sgn(v)


def offset_exponential(v, F_0, F_e, v_e):
    """Rises from ``F_0`` at rest to ``F_0 + F_e`` (velocity strengthening, no hump)."""
    return (F_0 + F_e * (1.0 - np.exp(-np.abs(v) / v_e))) * _sgn(v)


def lorentzian(v, F_d, F_0, v_s, F_v):
    return (F_d + (F_0 - F_d) / (1.0 + (v / v_s) ** 2)) * _sgn(v) + F_v * v


@dataclass(frozen=True)
class Curve:
    """A friction curve with its parameters and what a correct identification should find.

    ``law`` names the registry law that holds it exactly (``None``: outside the registry);
    ``hump`` / ``viscous``: whether the curve has a Stribeck hump above its sliding level and a
    viscous term linear in v (the physics a selected law must agree with).
    """

    name: str
    func: Callable[..., Array]
    params: dict[str, float]
    law: str | None
    hump: bool
    viscous: bool
    quantity: str = "force"  # "force" (N), "torque" (N m) or "mu" (1)
    v_max: float = 0.4  # velocity scale of the profiles [m/s or rad/s]
    two_sided_only: bool = False

    def __call__(self, v: Array) -> Array:
        return self.func(np.asarray(v, dtype=float), **self.params)


_F = "force"
CURVES: dict[str, Curve] = {
    c.name: c
    for c in [
        Curve("eq1", eq1, dict(mu_k=0.40, mu_s=0.90, alpha=1.1, beta=15.6), "stribeck", True, False,
              "mu", 6.0),
        Curve("eq1_viscous", eq1_viscous, dict(mu_k=0.35, mu_s=0.70, alpha=2.0, beta=30.0, c_v=0.03),
              "stribeck_viscous", True, True, "mu", 6.0),
        Curve("coulomb_viscous", coulomb_viscous, dict(F_c=12.0, F_v=150.0), "coulomb_viscous", False, True),
        Curve("coulomb", coulomb_viscous, dict(F_c=25.0, F_v=0.0), "coulomb_viscous", False, False),
        Curve("asym", asym, dict(F_c_pos=30.0, F_v_pos=110.0, F_c_neg=22.0, F_v_neg=90.0),
              "coulomb_viscous_asym", False, True, two_sided_only=True),
        Curve("exp_stribeck", exp_map, dict(F_c=20.0, F_s=32.0, v_s=0.03, delta=1.0, F_v=80.0),
              "armstrong", True, True),
        # outside the registry
        Curve("lugre_gauss", exp_map, dict(F_c=18.0, F_s=30.0, v_s=0.05, delta=2.0, F_v=60.0),
              None, True, True),
        Curve("power_law", power_law, dict(F_c=8.0, k=30.0, n=0.5), None, False, False),
        Curve("offset_exp", offset_exponential, dict(F_0=10.0, F_e=8.0, v_e=0.08), None, False, False),
        Curve("lorentzian", lorentzian, dict(F_d=15.0, F_0=24.0, v_s=0.04, F_v=50.0), None, True, True),
    ]
}  # fmt: skip


# ------------------------------------------------------------------ velocity profiles
def sweep(n: int, v_max: float, rng: np.random.Generator, cycles: float = 6.0) -> Array:
    """Two-sided sinusoidal sweep (a reversing rig, a linear axis)."""
    t = np.arange(n)
    return v_max * np.sin(2 * np.pi * cycles * t / n + 0.1)


def one_sided(n: int, v_max: float, rng: np.random.Generator, cycles: float = 6.0) -> Array:
    """One-sided sweep between 1 % and 100 % of ``v_max`` (a rig that never reverses)."""
    t = np.arange(n)
    return v_max * (0.505 + 0.495 * np.sin(2 * np.pi * cycles * t / n))


def setpoints(n: int, v_max: float, rng: np.random.Generator, levels: int = 14) -> Array:
    """Constant speed set-points (geometric from 2 % of ``v_max``), each held once, in random order."""
    speeds = v_max * np.geomspace(0.02, 1.0, levels)
    order = rng.permutation(levels)
    return np.repeat(speeds[order], int(math.ceil(n / levels)))[:n]


def positioning(n: int, v_max: float, rng: np.random.Generator, moves: int = 16) -> Array:
    """Back-and-forth trapezoidal moves at speeds between 10 % and 100 % of ``v_max``."""
    per = int(math.ceil(n / moves))
    out = []
    for i in range(moves):
        top = v_max * rng.uniform(0.1, 1.0) * (1 if i % 2 == 0 else -1)
        ramp = max(per // 5, 1)
        prof = np.concatenate(
            [np.linspace(0, top, ramp), np.full(per - 2 * ramp, top), np.linspace(top, 0, ramp)]
        )
        out.append(prof)
    return np.concatenate(out)[:n]


def stop(n: int, v_max: float, rng: np.random.Generator) -> Array:
    """One decreasing pass from ``v_max`` to 1 % of it (a brake stop)."""
    return np.linspace(v_max, 0.01 * v_max, n)


def sparse(n: int, v_max: float, rng: np.random.Generator) -> Array:
    """Speeds drawn log-uniformly over two decades, both signs, in random order (a hand-made table)."""
    return rng.choice([-1.0, 1.0], n) * v_max * np.exp(rng.uniform(math.log(0.01), 0.0, n))


PROFILES: dict[str, Callable[[int, float, np.random.Generator], Array]] = {
    "sweep": sweep,
    "one_sided": one_sided,
    "setpoints": setpoints,
    "positioning": positioning,
    "stop": stop,
    "sparse": sparse,
}
TWO_SIDED = {"sweep", "positioning", "sparse"}


# ------------------------------------------------------------------ noise and records
def ar1(n: int, phi: float, rng: np.random.Generator) -> Array:
    """Unit-variance AR(1) noise (white for ``phi = 0``)."""
    w = rng.normal(0.0, 1.0, n)
    if phi == 0.0:
        return w
    e = np.empty(n)
    e[0] = w[0]
    c = math.sqrt(1.0 - phi * phi)
    for t in range(1, n):
        e[t] = phi * e[t - 1] + c * w[t]
    return e


@dataclass
class Record:
    """A generated record: data in SI (v [m/s or rad/s], y [N, N m or 1]) and its truth apart."""

    v: Array
    y: Array
    curve: Curve
    profile: str
    phi: float
    r2: float
    sigma: float
    rotary: bool
    truth: dict[str, object] = field(default_factory=dict)


def make_record(
    curve: str | Curve,
    profile: str = "sweep",
    n: int = 1500,
    r2: float = 0.99,
    phi: float = 0.0,
    seed: int = 0,
    rotary: bool = False,
    v_max: float | None = None,
) -> Record:
    """One record of ``curve`` over ``profile`` with noise scaled to the coefficient of determination ``r2``.

    The noise standard deviation is ``sigma = std(y_true) sqrt((1 - r2) / r2)``, so that the
    true law explains the fraction ``r2`` of the record's variance; a curve without variance over
    the record (Coulomb friction on one side) takes its mean level instead of ``std(y_true)``.
    """
    c = CURVES[curve] if isinstance(curve, str) else curve
    rng = np.random.default_rng(seed)
    vm = c.v_max if v_max is None else v_max
    v = PROFILES[profile](n, vm, rng)
    f = c(v)
    spread = float(np.std(f))
    if spread <= 1e-9 * float(np.max(np.abs(f))):
        spread = float(np.mean(np.abs(f)))
    sigma = spread * math.sqrt((1.0 - r2) / r2)
    y = f + sigma * ar1(v.size, phi, rng)
    truth = {"curve": c.name, "law": c.law, "params": dict(c.params), "hump": c.hump, "viscous": c.viscous}
    truth |= {"sigma": sigma, "phi": phi, "r2": r2}
    return Record(v, y, c, profile, phi, r2, sigma, rotary, truth)


#: velocity units of the CSV: factor from the SI unit (m/s or rad/s) to the written unit
V_WRITE = {
    "m/s": 1.0,
    "mm/s": 1e3,
    "km/h": 3.6,
    "rad/s": 1.0,
    "deg/s": 180.0 / math.pi,
    "rpm": 30.0 / math.pi,
}
Y_WRITE = {"N": 1.0, "kN": 1e-3, "N m": 1.0, "N·m": 1.0, "mN m": 1e3, "1": 1.0}


def write_csv(
    rec: Record,
    path: Path,
    v_unit: str | None = None,
    y_unit: str | None = None,
    units_row: bool = True,
    runs: Array | None = None,
) -> Path:
    """Write ``rec`` as CSV (columns velocity and mu, friction_force or friction_torque).

    ``v_unit`` / ``y_unit`` convert the SI data to that unit; ``units_row`` writes them as
    a units row below the header (else the file does not say).
    """
    q = rec.curve.quantity
    if q == "mu":
        col, y_default = "mu", "1"
    elif rec.rotary or q == "torque":
        col, y_default = "friction_torque", "N m"
    else:
        col, y_default = "friction_force", "N"
    vu = v_unit or ("rad/s" if rec.rotary else "m/s")
    yu = y_unit or y_default
    v = rec.v * V_WRITE[vu]
    y = rec.y * Y_WRITE[yu]
    header = ["velocity", col] + (["run"] if runs is not None else [])
    lines = [",".join(header)]
    if units_row:
        lines.append(",".join([vu, yu] + ([""] if runs is not None else [])))
    cols = [v, y] + ([runs] if runs is not None else [])
    for row in zip(*cols, strict=True):
        lines.append(",".join(f"{x:.9g}" if not isinstance(x, str) else x for x in row))
    path.write_text("\n".join(lines) + "\n")
    return path
