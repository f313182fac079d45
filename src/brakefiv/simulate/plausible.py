"""Paper A section 4.2 over the plausible parameter space of the train configuration.

Paper A (Wang et al. 2026) does not give the mechanical parameters of its 3-DOF train model
(it defers to its reference [36]). One parameter set shows little about the paper, so the
claims of Figs 12-15 and section 5 are evaluated over a sampled *plausible space*
(docs/plausible-space.md):

* the 14 mechanical parameters (m, k1, c1, k2, c2, J_d, J_w, W, R0, r, F_b, mu_m, s_m, k_mu)
  are drawn by a scrambled Sobol sequence (``scipy.stats.qmc``, seed from config) inside the
  ranges of ``simulate.plausible.ranges`` (linear or log scale per parameter);
* crossed with the *reading factors*: the split of Table 1's beta cell (``beta_splits``,
  the ``reading`` column of ``resources/paperA_table1.csv``), the velocity the friction law
  is applied to (``velocity_readings``: sliding speed or vehicle speed, in m/s or km/h; a law
  in ``u = c v_r`` is the law in ``v_r`` with ``alpha, beta`` multiplied by ``c``) and the
  adhesion branch of the mean slip (``branches``). One combination is a *reading*.

Method per sample, temperature and speed (constant speed, as Figs 12-15):

1. operating point (mean slip s0 by fixed-point iteration, friction slope, adhesion damping)
   and the eigenvalues of the linearisation, batched over samples (same Jacobian as
   :func:`brakefiv.simulate.stability.jacobian_from_slope`, tested);
2. every set with steady braking is integrated from two starts, a small perturbation of steady
   sliding (``constant.perturbation``) and the stuck pad (``run.start`` x v_r0, the pad moving
   with the disc), all runs of one (temperature, speed) in one compiled call
   (:mod:`brakefiv.simulate.batch`: structure of arrays, early stop once the envelope has
   converged, decayed below the floor, drifted or left steady braking);
3. a run is *sustained* when it does not decay (late-half RMS >= ``run.sustain_ratio`` x the
   early half's, the bifurcation stage's rule, where steady sliding is stable) and reaches
   ``simulate.claims.rms_floor.pad`` (:func:`brakefiv.simulate.batch.judge`); the two starts
   disagree in *bistable* sets (a subcritical cycle beside a stable steady sliding).

Samples whose braking demand exceeds the adhesion peak (wheel slide) or lock the wheel on the
sliding branch have no steady sliding; cells whose small start leaves steady braking (a wheel
skid, a spin-up, or a drift of a linearly unstable wheelset without pad vibration) have left it.
Both are excluded (``valid = 0``) and counted (``wheel_lock``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv import evidence
from brakefiv.errors import ConfigError, InputDataError
from brakefiv.laws import LAWS, Friction
from brakefiv.simulate import batch, runs
from brakefiv.simulate import claims as claims_mod
from brakefiv.simulate import kernel as K
from brakefiv.simulate.claims import CLAIMS, QUANTITIES, Claim, Quantity, holds, holds_at
from brakefiv.simulate.model import BrakeModel, G
from brakefiv.units import KMH_PER_MS, kmh_to_ms

__all__ = [
    "MEASURES",
    "PARAMETERS",
    "Reading",
    "SpaceContext",
    "STARTS",
    "adopted_reading",
    "batched_growth",
    "cell_runs",
    "run_starts",
    "best_runs",
    "best_set",
    "claim_fractions",
    "claim_holds",
    "dropped_claims",
    "evaluate_reading",
    "model_of",
    "open_readings",
    "read_table1",
    "reading_by_name",
    "reading_summary",
    "readings",
    "sample_parameters",
    "scaled_law",
    "space_claims",
    "table1_laws",
    "to_markdown",
    "verdict",
    "vibrating",
    "wheel_locked",
    "wilson",
]

#: sampled parameters (config key of simulate.plausible.ranges) in the order of the Sobol dimensions
PARAMETERS = (
    "pad_mass",
    "pad_stiffness",
    "pad_damping",
    "torsional_stiffness",
    "torsional_damping",
    "disc_inertia",
    "wheelset_inertia",
    "axle_load",
    "rolling_radius",
    "friction_radius",
    "clamp_force",
    "mu_m",
    "s_m",
    "k_mu",
)
UNITS = {
    "pad_mass": "kg",
    "pad_stiffness": "N m-1",
    "pad_damping": "N s m-1",
    "torsional_stiffness": "N m rad-1",
    "torsional_damping": "N m s rad-1",
    "disc_inertia": "kg m2",
    "wheelset_inertia": "kg m2",
    "axle_load": "kg",
    "rolling_radius": "m",
    "friction_radius": "m",
    "clamp_force": "N",
    "mu_m": "1",
    "s_m": "1",
    "k_mu": "1",
}
MEASURES = ("rms_pad", "rms_disc", "rms_wheel", "slide_amplitude", "stick_fraction")


# ----------------------------------------------------------------- readings
@dataclass(frozen=True)
class Reading:
    """One combination of the reading factors.

    ``split``: Table 1 beta reading (a ``reading`` of ``resources/paperA_table1.csv``:
    ``primary`` = the adopted split, or a named variant such as ``split_15.62_2.3361``);
    ``velocity``: name of a
    ``simulate.plausible.velocity_readings`` entry; ``variable``: ``sliding`` (v_r) or
    ``vehicle`` (train speed V = v_r R0 / r); ``unit``: ``m/s`` or ``km/h``; ``branch``:
    adhesion-regime or sliding-regime root of the mean slip.
    """

    split: str
    velocity: str
    variable: str
    unit: str
    branch: str

    @property
    def name(self) -> str:
        return f"{self.split}-{self.velocity}-{self.branch}"

    def factor(self, rolling_radius: np.ndarray, friction_radius: np.ndarray) -> np.ndarray:
        """c in u = c v_r: the law's velocity per unit sliding speed [1]."""
        c = np.ones_like(np.asarray(rolling_radius, dtype=float))
        if self.variable == "vehicle":
            c = c * np.asarray(rolling_radius) / np.asarray(friction_radius)
        return c * (KMH_PER_MS if self.unit == "km/h" else 1.0)


def readings(pcfg: dict[str, Any]) -> list[Reading]:
    """All readings of ``simulate.plausible`` (beta split x velocity x branch), in config order."""
    out = []
    for split in pcfg["beta_splits"]:
        for vname, v in pcfg["velocity_readings"].items():
            for branch in pcfg["branches"]:
                out.append(Reading(split, vname, v["variable"], v["unit"], branch))
    return out


def reading_by_name(pcfg: dict[str, Any], name: str) -> Reading:
    """The reading called ``name`` (``<split>-<velocity>-<branch>``); ConfigError if unknown."""
    for r in readings(pcfg):
        if r.name == name:
            return r
    raise ConfigError(f"simulate.plausible: unknown reading {name!r}")


def table1_laws(table1: pd.DataFrame, split: str, path: str = "<table1>") -> dict[float, Friction]:
    """Paper A Table 1 laws per temperature with the beta of reading ``split``.

    mu_s, mu_k, alpha are the ``primary`` rows; beta is the row of ``split``. Raises
    InputDataError naming the file, temperature and parameter when one is missing.
    """
    out = {}
    for t in sorted(table1["temperature"].unique()):
        sub = table1[table1["temperature"] == t]
        vals = {}
        for k in LAWS["stribeck"].names:
            want = split if k == "beta" else "primary"
            row = sub[(sub["parameter"] == k) & (sub["reading"] == want)]
            if row.empty:
                raise InputDataError(f"{path}: no {k} row with reading {want!r} at {t} degC")
            vals[k] = float(row["value"].iloc[0])
        out[float(t)] = Friction.of("stribeck", vals, where=path)
    return out


# ----------------------------------------------------------------- sampling
def sample_parameters(ranges: dict[str, dict[str, Any]], n: int, seed: int) -> dict[str, np.ndarray]:
    """``n`` parameter sets from a scrambled Sobol sequence inside ``ranges``.

    Parameters
    ----------
    ranges : dict
        ``name -> {low, high, scale}`` for every name of :data:`PARAMETERS` (units of
        :data:`UNITS`); ``scale`` is ``linear`` or ``log`` (uniform in the logarithm).
    n : int
        Number of sets (a power of 2 keeps the Sobol balance; others are allowed).
    seed : int
        Scrambling seed (config); the same seed gives bit-identical sets.

    Returns
    -------
    dict
        ``name -> array (n,)``.
    """
    from scipy.stats import qmc

    missing = [p for p in PARAMETERS if p not in ranges]
    if missing:
        raise ConfigError(f"simulate.plausible.ranges: missing {missing}")
    u = qmc.Sobol(d=len(PARAMETERS), scramble=True, seed=np.random.default_rng(int(seed))).random(int(n))
    out = {}
    for j, name in enumerate(PARAMETERS):
        r = ranges[name]
        lo, hi = float(r["low"]), float(r["high"])
        if not hi > lo:
            raise ConfigError(f"simulate.plausible.ranges.{name}: need high > low, got {lo}, {hi}")
        if r["scale"] == "log":
            if lo <= 0:
                raise ConfigError(f"simulate.plausible.ranges.{name}: log scale needs low > 0, got {lo}")
            out[name] = np.exp(np.log(lo) + u[:, j] * (np.log(hi) - np.log(lo)))
        else:
            out[name] = lo + u[:, j] * (hi - lo)
    return out


def model_of(prm: dict[str, np.ndarray], i: int, discs: int, branch: str) -> BrakeModel:
    """The train-configuration :class:`BrakeModel` of sample ``i``."""
    return BrakeModel(
        name="train",
        pad_mass=float(prm["pad_mass"][i]),
        pad_damping=float(prm["pad_damping"][i]),
        pad_stiffness=float(prm["pad_stiffness"][i]),
        disc_inertia=discs * float(prm["disc_inertia"][i]),
        wheel_inertia=float(prm["wheelset_inertia"][i]),
        torsional_damping=float(prm["torsional_damping"][i]),
        torsional_stiffness=float(prm["torsional_stiffness"][i]),
        friction_radius=float(prm["friction_radius"][i]),
        faces=2 * discs,
        clamp_force=float(prm["clamp_force"][i]),
        rolling_radius=float(prm["rolling_radius"][i]),
        adhesion=True,
        mu_m=float(prm["mu_m"][i]),
        s_m=float(prm["s_m"][i]),
        k_mu=float(prm["k_mu"][i]),
        axle_load=float(prm["axle_load"][i]) * G,
        branch=branch,
    )


def scaled_law(law: Friction, c: float) -> Friction:
    """The law mu(c v_r) as a law in v_r: alpha and beta multiplied by ``c``."""
    return law.replace(alpha=law["alpha"] * c, beta=law["beta"] * c)


# ----------------------------------------------------------------- batched linear stability
def batched_growth(
    prm: dict[str, np.ndarray], law: Any, c: np.ndarray, speed_kmh: float, discs: int, branch: str
) -> dict[str, np.ndarray]:
    """Operating point and largest real eigenvalue part of every sample at one speed.

    Parameters
    ----------
    prm : dict
        Sampled parameters (:func:`sample_parameters`).
    law : brakefiv.laws.Friction
        Friction law in the reading's velocity ``u``; applied as ``mu(c v_r)``, any law of the
        registry.
    c : array (n,)
        Velocity factor of the reading (:meth:`Reading.factor`).
    speed_kmh : float
        Train speed [km/h].
    discs : int
        Axle-mounted discs (pad faces = 2 discs).
    branch : str
        ``adhesion`` or ``sliding`` root of the mean slip.

    Returns
    -------
    dict
        ``growth`` [1/s], ``omega0`` [rad/s], ``s0`` [1], ``slope`` d mu/d v_r [s/m],
        ``adhesion_damping`` [N m s], ``vr0`` [m/s], ``valid`` (bool: steady sliding exists),
        ``eigen_modulus`` [1/s] (largest |eigenvalue|: the fastest time scale of the linearisation).
    """
    n = c.size
    f = law
    r, r0 = prm["friction_radius"], prm["rolling_radius"]
    fb, w = prm["clamp_force"], prm["axle_load"] * G
    mum, sm, kmu = prm["mu_m"], prm["s_m"], prm["k_mu"]
    nf = 2 * discs
    v0 = kmh_to_ms(speed_kmh)
    om = v0 / r0
    s0 = np.zeros(n)
    slide = np.zeros(n, dtype=bool)
    active = np.ones(n, dtype=bool)
    om = np.full(n, om) if np.ndim(om) else np.full(n, float(om))
    for _ in range(50):  # the fixed point of BrakeModel.omega0, per sample, same stopping rule
        mu0 = f.mu(c * om * r)
        demand = np.abs(nf * fb * r * mu0 / (w * r0))
        sl = demand > mum
        if branch == "sliding":
            s = np.where(kmu < 0, sm + (demand - mum) / np.where(kmu < 0, kmu, -1.0), sm * demand / mum)
            lock = s > 1.0
            s = np.where(lock, 1.0, s)
            sl = sl | lock
        else:
            s = sm * demand / mum
        s = np.where(demand > mum, sm, s)
        s0 = np.where(active, s, s0)
        slide = np.where(active, sl, slide)
        om_new = v0 * (1.0 - s) / r0
        conv = np.abs(om_new - om) < 1e-13 * np.maximum(om, 1.0)
        om = np.where(active, om_new, om)
        active = active & ~conv
        if not active.any():
            break
    vr0 = om * r
    slope = c * f.slope(c * vr0)
    a_s = np.abs(s0)
    adh_slope = np.where(a_s < sm, mum / sm, np.where(a_s <= 1.0, kmu, 0.0))
    gw = -(1.0 - s0) * w * r0 * adh_slope / np.where(om > 0, om, 1.0)
    m, c1, k1 = prm["pad_mass"], prm["pad_damping"], prm["pad_stiffness"]
    j1, j2 = discs * prm["disc_inertia"], prm["wheelset_inertia"]
    c2, k2 = prm["torsional_damping"], prm["torsional_stiffness"]
    a = np.zeros((n, 5, 5))
    a[:, 0, 1] = 1.0
    a[:, 1, 0] = -k1 / m
    a[:, 1, 1] = (-c1 - fb * slope) / m
    a[:, 1, 3] = fb * slope * r / m
    a[:, 2, 3] = 1.0
    a[:, 2, 4] = -1.0
    a[:, 3, 1] = nf * fb * r * slope / j1
    a[:, 3, 2] = -k2 / j1
    a[:, 3, 3] = -(c2 + nf * fb * r * r * slope) / j1
    a[:, 3, 4] = c2 / j1
    a[:, 4, 2] = k2 / j2
    a[:, 4, 3] = c2 / j2
    a[:, 4, 4] = (-c2 + gw) / j2
    ev = np.linalg.eigvals(a)
    growth = ev.real.max(axis=1)
    valid = ~slide & (om > 0)
    return {
        "growth": growth,
        "eigen_modulus": np.abs(ev).max(axis=1),
        "omega0": om,
        "s0": s0,
        "slope": slope,
        "adhesion_damping": gw,
        "vr0": vr0,
        "valid": valid,
    }


# ----------------------------------------------------------------- nonlinear runs
def wheel_locked(res: dict[str, Any], discard: float, skid_fraction: float = 0.5) -> bool:
    """The record ``res`` (``t``, ``y`` of :func:`brakefiv.simulate.kernel.integrate`) left steady
    braking after ``discard`` [s]: the wheelset stops or reaches twice its rolling speed (slip
    ``|s| >= 1``, beyond the adhesion law's range), or its mean speed ``omega0 + w2`` is below
    ``skid_fraction`` (a skid) or above ``2 - skid_fraction`` (a spin) times ``omega0``
    (``simulate.plausible.run.skid_fraction``). Beyond the adhesion peak the falling adhesion law
    lets the wheelset run away from the rolling speed (a skid that wheel-slide protection would
    release, or a spin-up against the braked disc): not a vibration about steady braking, so
    such runs are excluded like a wheel slide. The record form of the rule the batched runs
    apply (:func:`brakefiv.simulate.batch.judge`)."""
    sel = res["t"] >= discard
    y = res["y"][sel]
    rho = (y[:, 5] + y[:, 4]) / y[:, 5]
    top = 2.0 / (1.0 - res.get("s0", 0.0))
    mean = float(np.mean(rho))
    return bool(
        np.min(rho) <= 0.0 or np.max(rho) >= top or mean < skid_fraction or mean > 2.0 - skid_fraction
    )


def cell_runs(
    prm: dict[str, np.ndarray],
    idx: np.ndarray,
    op: dict[str, np.ndarray],
    law: Any,
    c: np.ndarray,
    discs: int,
    branch: str,
    pad_offset: np.ndarray,
    small: bool,
    stick_tolerance: float,
    max_step: float,
    stability_margin: float,
    regularisation_velocity: float = 0.0,
) -> tuple[np.ndarray, int, np.ndarray, np.ndarray]:
    """Inputs of :func:`brakefiv.simulate.batch.integrate_runs` for the sets ``idx`` at one
    operating point ``op`` (:func:`batched_growth`): steady sliding with the pad velocity offset
    by ``pad_offset`` [m s-1] (one per set). The largest step of a run is ``max_step`` [s] or
    ``stability_margin / |lambda|_max`` (``op["eigen_modulus"]``), whichever is smaller: far
    inside the stability region of the Dormand-Prince pair (about 3.3 on the imaginary axis), so
    that the error control sets the step; at the stability limit the controller's oscillation
    leaves a residue of the order of the tolerances that a decaying run would carry as a
    "vibration" (docs/plausible-space.md). ``regularisation_velocity`` [m s-1] is the brake
    model's ``sgn(v) -> tanh(v / v_e)`` for a law with a sign function (eq. (1) ignores it).

    Returns ``(par, law code, law parameters, y0)``.
    """
    n = idx.size
    f = law
    par = np.zeros((batch.N_FIELDS, n))
    col = batch.F
    par[col["m"]] = prm["pad_mass"][idx]
    par[col["c1"]] = prm["pad_damping"][idx]
    par[col["k1"]] = prm["pad_stiffness"][idx]
    par[col["j1"]] = discs * prm["disc_inertia"][idx]
    par[col["j2"]] = prm["wheelset_inertia"][idx]
    par[col["c2"]] = prm["torsional_damping"][idx]
    par[col["k2"]] = prm["torsional_stiffness"][idx]
    par[col["r"]] = prm["friction_radius"][idx]
    par[col["nf"]] = 2 * discs
    par[col["fb"]] = prm["clamp_force"][idx]
    par[col["mu_m"]] = prm["mu_m"][idx]
    par[col["s_m"]] = prm["s_m"][idx]
    par[col["k_mu"]] = prm["k_mu"][idx]
    par[col["wr0"]] = prm["axle_load"][idx] * G * prm["rolling_radius"][idx]
    par[col["branch"]] = 1.0 if branch == "sliding" else 0.0
    par[col["omega0"]] = op["omega0"][idx]
    par[col["c"]] = c[idx]
    par[col["stable"]] = op["growth"][idx] < 0
    par[col["small"]] = 1.0 if small else 0.0
    par[col["stick_tol"]] = stick_tolerance
    # largest step: the error control, not the stability limit of the explicit pair, sets the step
    par[col["h_max"]] = np.minimum(max_step, stability_margin / op["eigen_modulus"][idx])
    par[col["v_e"]] = regularisation_velocity
    lawp = np.repeat(f.kernel_vector()[:, None], n, axis=1)
    y0 = np.zeros((5, n))
    y0[0] = par[col["fb"]] * f.mu(c[idx] * op["vr0"][idx]) / par[col["k1"]]  # z0 = F_b mu(v_r0) / k1
    y0[1] = pad_offset
    return par, f.kernel_code, lawp, y0


#: the two starts of every set: a small perturbation of steady sliding, and the stuck pad
STARTS = ("perturbed", "stuck")


def run_starts(
    prm: dict[str, np.ndarray],
    idx: np.ndarray,
    op: dict[str, np.ndarray],
    law: Any,
    c: np.ndarray,
    cfg: dict[str, Any],
    branch: str,
) -> dict[str, dict[str, np.ndarray]]:
    """Both starts of the sets ``idx`` at one operating point, integrated in one batched call.

    *perturbed*: steady sliding with the pad velocity offset by ``constant.perturbation``
    [m s-1] (the figures' start); *stuck*: the pad moving with the disc (offset
    ``plausible.run.start`` x v_r0, v_r = 0). Returns ``{start: judge(...) + steps}``
    (:func:`brakefiv.simulate.batch.judge`).
    """
    pc = cfg["plausible"]
    rules = batch.Rules.from_config(pc["run"], float(cfg["claims"]["rms_floor"]["pad"]))
    num = runs.Numerics.from_config(cfg["numerics"])
    tol = float(cfg["constant"]["stick_tolerance"])
    discs = int(cfg["train"]["discs"])
    offsets = {
        "perturbed": np.full(idx.size, float(cfg["constant"]["perturbation"])),
        "stuck": float(pc["run"]["start"]) * op["vr0"][idx],
    }
    parts = [
        cell_runs(
            prm,
            idx,
            op,
            law,
            c,
            discs,
            branch,
            offsets[s],
            s == "perturbed",
            tol,
            float(pc["run"]["max_step"]),
            float(pc["run"]["stability_margin"]),
            float(cfg["numerics"].get("regularisation_velocity", 0.0)),
        )
        for s in STARTS
    ]
    par = np.concatenate([x[0] for x in parts], axis=1)
    lawp = np.concatenate([x[2] for x in parts], axis=1)
    y0 = np.concatenate([x[3] for x in parts], axis=1)
    small = par[batch.F["small"]] > 0.5
    stable = par[batch.F["stable"]] > 0.5
    stats, status, nwin, steps = batch.integrate(
        par, parts[0][1], lawp, y0, rules, num.rtol, num.atol_vector()
    )
    verdict_ = batch.judge(stats, status, nwin, rules, small, stable)
    out = {}
    for j, start in enumerate(STARTS):
        sl = slice(j * idx.size, (j + 1) * idx.size)
        out[start] = {k: v[sl] for k, v in verdict_.items()}
        out[start]["status"] = status[sl]
        out[start]["steps"] = steps[sl].sum(axis=1)
    return out


def _reading_runs(
    prm: dict[str, np.ndarray],
    tab: dict[float, Friction],
    temps: np.ndarray,
    speeds: np.ndarray,
    rd: Reading,
    cfg: dict[str, Any],
) -> tuple[np.ndarray, np.ndarray, dict[str, dict[str, np.ndarray]]]:
    """Linear stability of every sample at every (temperature, speed) and the batched runs from
    both starts (:func:`run_starts`) of the samples with steady braking.

    Returns the growth rate [1/s], whether steady braking exists, and per start the verdicts,
    measures and run statistics (dims sample, temperature, speed; not-run cells keep their fill).
    """
    discs = int(cfg["train"]["discs"])
    n = int(cfg["plausible"]["samples"])
    c = rd.factor(prm["rolling_radius"], prm["friction_radius"])
    shape = (n, temps.size, speeds.size)
    growth = np.empty(shape)
    static = np.zeros(shape, dtype=bool)
    per = {
        s: {
            "sustained": np.zeros(shape, dtype=bool),
            "left_braking": np.zeros(shape, dtype=bool),
            "decay_ratio": np.full(shape, np.nan),
            "rms_pad": np.full(shape, np.nan),
            "status": np.full(shape, -1, dtype=np.int8),
            "duration": np.zeros(shape),
            "steps": np.zeros(shape, dtype=np.int64),
            **{k: np.zeros(shape) for k in MEASURES if k != "rms_pad"},
        }
        for s in STARTS
    }
    for it, t in enumerate(temps):
        for iv, v in enumerate(speeds):
            op = batched_growth(prm, tab[float(t)], c, float(v), discs, rd.branch)
            growth[:, it, iv] = op["growth"]
            static[:, it, iv] = op["valid"]
            idx = np.flatnonzero(op["valid"])
            if idx.size == 0:
                continue
            res = run_starts(prm, idx, op, tab[float(t)], c, cfg, rd.branch)
            for s in STARTS:
                for k, arr in per[s].items():
                    arr[idx, it, iv] = res[s][k]
    return growth, static, per


def _start_variables(
    s: str,
    dims: tuple[str, ...],
    sus: np.ndarray,
    per: dict[str, np.ndarray],
    static: np.ndarray,
) -> dict[str, tuple]:
    """The variables of one start ``s`` of a reading dataset: its verdict (``sus``, valid cells
    only), decay ratio, pad RMS, wheel lock, how the run ended, run time and steps."""
    flag = {
        "flag_values": np.array([-1, *batch.STATUS], dtype=np.int8),
        "flag_meanings": " ".join(
            ["not_run"] + [v.split(" (")[0].replace(" ", "_") for v in batch.STATUS.values()]
        ),
    }
    what = f"{s} start (" + (
        "steady sliding, pad velocity + constant.perturbation)"
        if s == "perturbed"
        else "pad moving with the disc)"
    )
    return {
        f"sustained_{s}": (
            dims,
            sus.astype(np.int8),
            {"units": "1", "long_name": f"1: sustained (non-decaying) vibration from the {what}"},
        ),
        f"decay_ratio_{s}": (
            dims,
            per["decay_ratio"],
            {
                "units": "1",
                "long_name": f"pad RMS of the late over the early half of the judged span, {s} start "
                "(sustained needs >= plausible.run.sustain_ratio)",
            },
        ),
        f"rms_pad_{s}": (
            dims,
            per["rms_pad"],
            {
                "units": "m s-2",
                "long_name": f"pad RMS over the late half of the judged span, {s} start "
                f"(not floored: a decaying run's residue; see sustained_{s})",
            },
        ),
        f"wheel_lock_{s}": (
            dims,
            (static & per["left_braking"]).astype(np.int8),
            {
                "units": "1",
                "long_name": f"1: the {s} start leaves steady braking (skid or spin)",
            },
        ),
        f"stop_{s}": (
            dims,
            per["status"],
            {"long_name": f"how the {s} start's run ended", **flag},
        ),
        f"run_time_{s}": (
            dims,
            per["duration"],
            {"units": "s", "long_name": f"time integrated from the {s} start (early stop)"},
        ),
        f"steps_{s}": (
            dims,
            per["steps"].astype(np.int32),
            {"units": "1", "long_name": f"integrator steps (accepted + rejected), {s} start"},
        ),
    }


def _reading_outcome(
    static: np.ndarray, per: dict[str, dict[str, np.ndarray]]
) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray], np.ndarray, dict[str, np.ndarray]]:
    """The judgement of every cell of a reading: wheel lock (the perturbed start leaves steady
    braking), validity (steady braking that holds), sustained per start and from either start on
    the valid cells, and the measures of the sustained vibration (the stuck start's where it is
    sustained, else the perturbed start's, else 0)."""
    lock = static & per["perturbed"]["left_braking"]
    valid = static & ~lock
    sus = {s: valid & per[s]["sustained"] for s in STARTS}
    sustained = sus["perturbed"] | sus["stuck"]
    meas = {}
    for k in MEASURES:
        meas[k] = np.where(
            sus["stuck"],
            per["stuck"][k],
            np.where(sus["perturbed"], per["perturbed"][k], 0.0),
        )
    return lock, valid, sus, sustained, meas


def _reading_variables(
    dims: tuple[str, ...],
    growth: np.ndarray,
    static: np.ndarray,
    per: dict[str, dict[str, np.ndarray]],
    prm: dict[str, np.ndarray],
) -> dict[str, tuple]:
    """The data variables of a reading dataset, in the dataset's order: growth rate, the measures
    of the sustained vibration, the verdicts from either start and per start
    (:func:`_start_variables`), the validity masks (:func:`_reading_outcome`) and the sampled
    parameters."""
    lock, valid, sus, sustained, meas = _reading_outcome(static, per)
    units = {"rms_pad": "m s-2", "rms_disc": "rad s-2", "rms_wheel": "rad s-2", "slide_amplitude": "m s-1"}
    start_vars: dict[str, tuple] = {}
    for s in STARTS:
        start_vars.update(_start_variables(s, dims, sus[s], per[s], static))
    return {
        "growth_rate": (
            dims,
            growth,
            {"units": "s-1", "long_name": "largest real part of the eigenvalues"},
        ),
        **{
            k: (
                dims,
                meas[k],
                {
                    "units": units.get(k, "1"),
                    "long_name": f"{k.replace('_', ' ')} of the sustained vibration (stuck start's "
                    "where sustained, else perturbed start's; 0: no sustained vibration)",
                },
            )
            for k in MEASURES
        },
        "sustained": (
            dims,
            sustained.astype(np.int8),
            {"units": "1", "long_name": "1: sustained (non-decaying) vibration from either start"},
        ),
        "bistable": (
            dims,
            (valid & (sus["perturbed"] != sus["stuck"])).astype(np.int8),
            {
                "units": "1",
                "long_name": "1: the two starts disagree (one decays, the other ends on a sustained "
                "vibration: coexisting attractors)",
            },
        ),
        **start_vars,
        "simulated": (
            dims,
            static.astype(np.int8),
            {"units": "1", "long_name": "1: steady braking exists; integrated from both starts"},
        ),
        "valid": (
            dims,
            valid.astype(np.int8),
            {
                "units": "1",
                "long_name": "1: steady braking exists and holds from the perturbed start (no wheel "
                "slide, skid or spin)",
            },
        ),
        "wheel_lock": (
            dims,
            lock.astype(np.int8),
            {
                "units": "1",
                "long_name": "1: the perturbed start leaves steady braking (skid or spin; excluded)",
            },
        ),
        **{
            p: ("sample", prm[p], {"units": UNITS[p], "long_name": f"sampled {p.replace('_', ' ')}"})
            for p in PARAMETERS
        },
    }


def evaluate_reading(
    table1: pd.DataFrame, cfg: dict[str, Any], reading: str, path: str = "<table1>"
) -> xr.Dataset:
    """Linear stability and the nonlinear response from two starts of every sample of one reading.

    Parameters
    ----------
    table1 : pandas.DataFrame
        ``resources/paperA_table1.csv`` (paper A Table 1 with both beta readings).
    cfg : dict
        The ``simulate`` config section (``train.discs``, ``numerics``, ``constant`` speeds,
        ``perturbation`` and ``stick_tolerance``, ``claims.rms_floor``, ``plausible``).
    reading : str
        Reading name ``<split>-<velocity>-<branch>`` (:func:`readings`).
    path : str
        Name of the Table 1 file for error messages.

    Returns
    -------
    xarray.Dataset
        dims (sample, temperature, speed): ``growth_rate`` [1/s]; per start (``perturbed``,
        ``stuck``, :data:`STARTS`) ``sustained_<start>``, ``decay_ratio_<start>``,
        ``rms_pad_<start>``, ``wheel_lock_<start>``, ``stop_<start>``, ``run_time_<start>``,
        ``steps_<start>``; ``sustained`` (either start), ``bistable`` (the starts disagree); the
        measures of :data:`MEASURES` of the sustained vibration (the stuck start's cycle where
        it is sustained, else the perturbed start's; 0 where neither is); ``simulated``,
        ``valid``, ``wheel_lock``; the sampled parameters on ``sample``.
    """
    pc = cfg["plausible"]
    rd = reading_by_name(pc, reading)
    prm = sample_parameters(pc["ranges"], pc["samples"], pc["seed"])
    tab = table1_laws(table1, rd.split, path)
    temps = np.array(sorted(tab))
    speeds = np.array([cfg["constant"]["high_speed"], cfg["constant"]["low_speed"]], dtype=float)
    n = int(pc["samples"])
    growth, static, per = _reading_runs(prm, tab, temps, speeds, rd, cfg)
    dims = ("sample", "temperature", "speed")
    ds = xr.Dataset(
        _reading_variables(dims, growth, static, per, prm),
        coords={
            "sample": ("sample", np.arange(n), {"long_name": "Sobol sample index"}),
            "temperature": (
                "temperature",
                temps,
                {"units": "degC", "long_name": "paper A Table 1 temperature"},
            ),
            "speed": ("speed", speeds, {"units": "km/h", "long_name": "train speed"}),
        },
    )
    rules = batch.Rules.from_config(pc["run"], float(cfg["claims"]["rms_floor"]["pad"]))
    ds.attrs.update(
        {
            "reading": rd.name,
            "beta_split": rd.split,
            "velocity_reading": rd.velocity,
            "velocity_variable": rd.variable,
            "velocity_unit": rd.unit,
            "adhesion_branch": rd.branch,
            "seed": int(pc["seed"]),
            "rms_floor_pad": rules.floor,
            "sustain_ratio": rules.sustain_ratio,
            "window": rules.window,
            "max_duration": rules.duration,
            "method": "linear stability for all samples; every set with steady braking integrated from a "
            "perturbed and a stuck start by the batched DOPRI5 kernel with early stop "
            "(brakefiv.simulate.batch)",
        }
    )
    return ds


# ----------------------------------------------------------------- claims over the space
def adopted_reading(cfg: dict[str, Any]) -> str:
    """The reading the pipeline itself adopts; the others are a sensitivity analysis.

    * beta split ``primary``: the split of Table 1's beta cell that the identification adopts
      (``identify.tables.reading_evidence``: most deciding statements of the text hold) and the
      truth of the synthetic campaigns;
    * the velocity reading whose law variable is the sliding speed in m/s (``variable:
      sliding``, ``unit: m/s``): eq. (1)'s v as every other stage of the pipeline applies it
      (the contract of ``params.json``);
    * the adhesion branch of the train model, ``simulate.train.adhesion.branch``.

    The readings the pipeline rejects stay in the tables as sensitivity rows, each with the
    measured reason (:func:`reading_summary`: e.g. a branch on which most sets skid, a velocity
    reading in which no set vibrates). Raises ConfigError when the adopted reading is not
    among the configured ones.
    """
    pc = cfg["plausible"]
    if "primary" not in pc["beta_splits"]:
        raise ConfigError("simulate.plausible.beta_splits: the adopted split 'primary' is missing")
    vel = [k for k, v in pc["velocity_readings"].items() if (v["variable"], v["unit"]) == ("sliding", "m/s")]
    if not vel:
        raise ConfigError(
            "simulate.plausible.velocity_readings: no reading {variable: sliding, unit: m/s} (the pipeline's "
            "contract for eq. (1)'s v)"
        )
    branch = str(cfg["train"]["adhesion"]["branch"])
    if branch not in pc["branches"]:
        raise ConfigError(
            f"simulate.plausible.branches: the train model's branch {branch!r} "
            "(simulate.train.adhesion.branch) is missing"
        )
    return Reading("primary", vel[0], "sliding", "m/s", branch).name


def vibrating(ds: xr.Dataset, channel: str, cfg: dict[str, Any]) -> np.ndarray:
    """Where ``channel`` vibrates: (sample, temperature, speed) bool.

    The RMS reaches its floor (``claims.rms_floor``: ``pad`` for the pad channels, ``angular``
    for ``rms_disc`` and ``rms_wheel``) and, where the reading carries the per-set variable
    ``sustained`` (the vibration does not decay, from either start), that holds too.
    """
    floors = cfg["claims"]["rms_floor"]
    floor = float(floors["angular" if channel in ("rms_disc", "rms_wheel") else "pad"])
    ok = ds[channel].values.astype(float) >= floor
    if "sustained" in ds:
        ok &= ds["sustained"].values.astype(bool)
    return ok


def _channel(q: Quantity) -> str:
    """The RMS channel that decides whether quantity ``q`` vibrates."""
    return "rms_pad" if q.vibration == "pad" else q.name


class SpaceContext:
    """Quantities of one reading's samples for the claims engine (arrays over samples).

    A vibration quantity is 0 where its channel does not vibrate (:func:`vibrating`: below the
    floor, or not sustained), so the claims' checks (:func:`brakefiv.simulate.claims.checks`)
    see silence as silence.
    """

    def __init__(self, ds: xr.Dataset, cfg: dict[str, Any]):
        self.ds = ds
        self.cfg = cfg
        t = ds["temperature"].values
        self.warm, self.cold = float(t.max()), float(t.min())
        self._vib: dict[str, np.ndarray] = {}

    def _speed(self, key: str) -> float:
        return float(self.cfg["constant"]["high_speed" if key == "hi" else "low_speed"])

    def _get(self, q: Quantity, name: str, t: float, speed: float) -> np.ndarray:
        ch = _channel(q) if q.vibration else name
        if ch not in self._vib:
            self._vib[ch] = vibrating(self.ds, ch, self.cfg)
        it = int(np.flatnonzero(self.ds["temperature"].values == t)[0])
        iv = int(np.flatnonzero(self.ds["speed"].values == speed)[0])
        y = self.ds[name].values[:, it, iv].astype(float)
        return np.where(self._vib[ch][:, it, iv], y, 0.0) if q.vibration else y

    def value(self, q: Quantity, t: float) -> np.ndarray:
        if q.source not in ("constant", "sweep"):
            raise KeyError(q.source)
        if not q.speed:
            rh = self._get(q, q.name, t, self._speed("hi"))
            rl = self._get(q, q.name, t, self._speed("lo"))
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(rh > 0, rl / np.where(rh > 0, rh, 1.0), np.where(rl > 0, np.inf, np.nan))
        return self._get(q, q.name, t, self._speed(q.speed))

    def series(self, q: Quantity) -> np.ndarray:
        return np.stack([self.value(q, float(t)) for t in np.sort(self.ds["temperature"].values)], axis=-1)


def space_claims(n_temperatures: int = 2) -> list[Claim]:
    """The claims evaluable on the train model at constant speed (Figs 12-15, section 5), less
    those that repeat another claim's test on ``n_temperatures`` temperatures
    (:func:`brakefiv.simulate.claims.duplicates`: on Table 1's two temperatures A5-3 at 30 and
    8 km/h is A4.2-4 and A4.2-9)."""
    ok = [c for c in CLAIMS if QUANTITIES[c.quantity].source in ("constant", "sweep")]
    dup = claims_mod.duplicates(ok, n_temperatures)
    return [c for c in ok if c.id not in dup]


def dropped_claims(cfg: dict[str, Any], n_temperatures: int = 2) -> dict[str, str]:
    """``{dropped id: the id of the claim it repeats}`` (speeds formatted), see :func:`space_claims`.

    Parameters
    ----------
    cfg : dict
        The ``simulate`` config section.
    n_temperatures : int
        Number of temperatures of the readings.

    Returns
    -------
    dict
        Dropped claim id -> the id of the claim it repeats.
    """
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    ok = [c for c in CLAIMS if QUANTITIES[c.quantity].source in ("constant", "sweep")]
    return {
        a.format(hi=hi, lo=lo): b.format(hi=hi, lo=lo)
        for a, b in claims_mod.duplicates(ok, n_temperatures).items()
    }


def claim_holds(ds: xr.Dataset, cfg: dict[str, Any]) -> dict[str, np.ndarray]:
    """Per-sample truth of every :func:`space_claims` record on one reading (id -> bool array)."""
    ctx = SpaceContext(ds, cfg)
    hi, lo = ctx._speed("hi"), ctx._speed("lo")
    out: dict[str, np.ndarray] = {}
    for c in space_claims(int(ds["temperature"].size)):
        if c.per_temperature:
            for t in ds["temperature"].values:
                out[f"{c.id}@{float(t):g}"] = np.asarray(holds_at(c, ctx, float(t)), dtype=bool)
        else:
            out[c.id.format(hi=hi, lo=lo)] = np.asarray(holds(c, ctx), dtype=bool)
    return out


def wilson(k: int, n: int, confidence: float) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion ``k / n`` (scipy), nan if n = 0."""
    return evidence.wilson(k, n, confidence)


def verdict(lo: float, hi: float, frac: float, k: int, vcfg: dict[str, Any]) -> str:
    """Verdict of a claim from its interval (thresholds ``simulate.plausible.verdict``).

    "not supported by the paper's own model" when it holds in no sampled set or the upper bound
    is at most ``not_supported``; "supported" when the lower bound is at least ``supported``;
    otherwise "depends on the parameters (X %)" with X the fraction.
    """
    if k == 0:
        return "not supported by the paper's own model"
    if lo >= float(vcfg["supported"]):
        return "supported"
    if hi <= float(vcfg["not_supported"]):
        return "not supported by the paper's own model"
    return f"depends on the parameters ({100 * frac:.1f} %)"


def _drivers(holds_: np.ndarray, prm: dict[str, np.ndarray], top: int) -> list[tuple[str, float]]:
    from scipy import stats

    if holds_.all() or not holds_.any():
        return []
    rho = []
    for p in PARAMETERS:
        r = stats.spearmanr(prm[p], holds_.astype(float)).statistic
        rho.append((p, float(r)))
    rho.sort(key=lambda x: -abs(x[1]))
    return rho[:top]


def _claim_meta(
    cfg: dict[str, Any], temps: np.ndarray
) -> dict[str, tuple[Claim, Quantity, str, float | None]]:
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    meta = {}
    for c in space_claims(int(np.size(temps))):
        q = QUANTITIES[c.quantity]
        text = c.text.format(hi=hi, lo=lo)
        if c.per_temperature:
            for t in temps:
                meta[f"{c.id}@{float(t):g}"] = (c, q, text, float(t))
        else:
            meta[c.id.format(hi=hi, lo=lo)] = (c, q, text, None)
    return meta


def _claim_samples(
    datasets: list[xr.Dataset], cfg: dict[str, Any], meta: dict[str, Any]
) -> dict[str, list[tuple]]:
    """Per claim and reading: the reading's name and factor levels, and over its valid sets the
    claim's truth, whether the quantity is quiet, the parameters, and the chance baseline's
    counts of the temperature comparison."""
    per: dict[str, list[tuple[str, tuple, np.ndarray, np.ndarray, dict, tuple[int, int]]]] = {
        k: [] for k in meta
    }
    for ds in datasets:
        ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
        h = claim_holds(ds, cfg)
        prm = {p: ds[p].values for p in PARAMETERS}
        for cid, (c, q, _text, t) in meta.items():
            quiet = _quiet(ds, q, cfg, t)
            levels = (
                f"beta {ds.attrs['beta_split']}",
                f"velocity {ds.attrs['velocity_reading']}",
                f"branch {ds.attrs['adhesion_branch']}",
            )
            per[cid].append(
                (
                    ds.attrs["reading"],
                    levels,
                    h[cid][ok],
                    quiet[ok],
                    {p: v[ok] for p, v in prm.items()},
                    _both(ds, c, q, cfg, h[cid], ok),
                )
            )
    return per


def _claim_rows(
    cid: str,
    c: Any,
    text: str,
    per: list[tuple],
    adopted: str,
    conf: float,
    pc: dict[str, Any],
    top: int,
) -> list[dict[str, Any]]:
    """The rows of one claim: one per reading (drivers on the adopted one) and the pooled row
    (``reading = all``) with the fraction at each level of each reading factor."""
    rows = []
    pooled_h, pooled_p, pooled_q = [], {p: [] for p in PARAMETERS}, []
    factor_counts: dict[str, list[int]] = {}
    kb = nb = 0
    for rname, levels, hv, qv, pv, (k2, n2) in per:
        k, n = int(hv.sum()), int(hv.size)
        lo_, hi_ = wilson(k, n, conf)
        frac = k / n if n else float("nan")
        drivers = _drivers(hv, pv, top) if rname == adopted else []
        rows.append(
            _row(cid, c, text, rname, rname == adopted, n, k, frac, lo_, hi_, pc, drivers, "", qv, (k2, n2))
        )
        pooled_h.append(hv)
        pooled_q.append(qv)
        if n2 >= 0:
            kb, nb = kb + k2, nb + n2
        for p in PARAMETERS:
            pooled_p[p].append(pv[p])
        for lev in levels:
            fc = factor_counts.setdefault(lev, [0, 0])
            fc[0] += k
            fc[1] += n
    hv = np.concatenate(pooled_h)
    pv = {p: np.concatenate(v) for p, v in pooled_p.items()}
    k, n = int(hv.sum()), int(hv.size)
    lo_, hi_ = wilson(k, n, conf)
    factors = "; ".join(f"{lev}: {100 * a / b:.1f} %" for lev, (a, b) in factor_counts.items() if b)
    rows.append(
        _row(
            cid,
            c,
            text,
            "all",
            False,
            n,
            k,
            k / n if n else float("nan"),
            lo_,
            hi_,
            pc,
            _drivers(hv, pv, top),
            factors,
            np.concatenate(pooled_q),
            (kb, nb) if any(b[1] >= 0 for *_, b in per) else (0, -1),
        )
    )
    return rows


def claim_fractions(datasets: list[xr.Dataset], cfg: dict[str, Any]) -> pd.DataFrame:
    """Fraction of the plausible space in which each claim holds, per reading and pooled.

    A sample counts where steady sliding exists at every temperature and speed of the reading
    (``valid``). The interval is Wilson's at ``plausible.confidence``. The **headline** of a
    claim is its row of the adopted reading (:func:`adopted_reading`, column ``adopted``); the
    rows of the other readings and the pooled row (``reading = all``, every valid (reading,
    set) cell weighing the same) are its sensitivity to the readings the pipeline rejects.
    The drivers are the parameters with the largest |Spearman rank correlation| between the
    parameter and the claim's truth, and ``factors`` the fraction at each level of each
    reading factor (pooled row).

    Returns
    -------
    pandas.DataFrame
        One row per (claim, reading) and per claim for ``reading = all``: ``id``, ``section``,
        ``claim``, ``reading``, ``adopted``, ``n``, ``holds``, ``fraction``, ``ci_low``,
        ``ci_high``, ``verdict``, ``drivers``, ``factors``, ``no_vibration`` (share of valid
        samples with no sustained vibration in the claim's quantity at every temperature),
        ``argument``, and the chance baseline of the temperature comparisons
        (``both_vibrating``, ``fraction_both``, ``p_null``, :func:`_null_baseline`).

    Parameters
    ----------
    datasets : list of xarray.Dataset
        The per-reading datasets (:func:`open_readings`).
    cfg : dict
        The ``simulate`` config section (``plausible``, ``claims``, ``train``).
    """
    pc = cfg["plausible"]
    conf = float(pc["confidence"])
    adopted = adopted_reading(cfg)
    meta = _claim_meta(cfg, datasets[0]["temperature"].values)
    per = _claim_samples(datasets, cfg, meta)
    top = int(pc["drivers"])
    rows = []
    for cid, (c, _q, text, _) in meta.items():
        rows += _claim_rows(cid, c, text, per[cid], adopted, conf, pc, top)
    return pd.DataFrame(rows)


#: predicates that order two temperatures: their chance level is 1/2 among sets vibrating at both
_ORDERING = ("cold_gt_warm", "cold_lt_warm", "raised_by_cooling")


def _both(
    ds: xr.Dataset, c: Claim, q: Quantity, cfg: dict[str, Any], h: np.ndarray, ok: np.ndarray
) -> tuple[int, int]:
    """(holds, n) among the valid sets vibrating at both temperatures (the chance baseline of a
    temperature comparison); ``(0, -1)`` for a claim that does not compare temperatures."""
    if c.per_temperature or c.predicate not in _ORDERING:
        return 0, -1
    temps = [float(x) for x in ds["temperature"].values]
    both = ok & ~_quiet(ds, q, cfg, temps[0]) & ~_quiet(ds, q, cfg, temps[-1])
    return int(h[both].sum()), int(both.sum())


def _null_baseline(row: dict[str, Any], k: int, n: int, confidence: float) -> dict[str, Any]:
    """Chance baseline of a temperature comparison.

    Among the valid sets that vibrate (sustained) at both temperatures, a claim "cold > warm"
    would hold in half of them if temperature did not order the vibration. ``both_vibrating``
    is that count, ``fraction_both`` the claim's fraction among them and ``p_null`` the one-sided
    binomial p-value against 1/2 (small: the model orders the vibration as the paper says),
    ``p_opposite`` the one-sided p-value of the opposite order. A "supported" verdict needs
    ``p_null < 1 - confidence`` as well; a claim that "depends on the parameters" is "not
    supported by the paper's own model" when ``p_opposite < 1 - confidence``: where the model
    vibrates at both temperatures it orders them the other way.
    """
    from scipy import stats

    nan = float("nan")
    out = {"both_vibrating": nan, "fraction_both": nan, "p_null": nan, "p_opposite": nan}
    if n < 0:
        return out
    out["both_vibrating"] = n
    if n:
        p_null = float(stats.binomtest(k, n, 0.5, alternative="greater").pvalue)
        p_opp = float(stats.binomtest(k, n, 0.5, alternative="less").pvalue)
        out.update(fraction_both=k / n, p_null=p_null, p_opposite=p_opp)
        if p_null >= 1.0 - confidence and row["verdict"] == "supported":
            out["verdict"] = f"depends on the parameters ({100 * row['fraction']:.1f} %)"
        elif p_opp < 1.0 - confidence and row["verdict"].startswith("depends"):
            out["verdict"] = (
                f"not supported by the paper's own model: reversed where it vibrates at both temperatures "
                f"({100 * k / n:.1f} % of {n} sets)"
            )
    return out


def _quiet(ds: xr.Dataset, q: Quantity, cfg: dict[str, Any], t: float | None) -> np.ndarray:
    """Samples with no sustained vibration in ``q`` at every temperature (or at ``t``), at the
    claim's speed(s)."""
    spd = [
        float(cfg["constant"]["high_speed" if k == "hi" else "low_speed"])
        for k in ([q.speed] if q.speed else ["hi", "lo"])
    ]
    vib = vibrating(ds, _channel(q), cfg)
    iv = np.isin(ds["speed"].values, spd)
    it = np.ones(ds["temperature"].size, dtype=bool) if t is None else ds["temperature"].values == t
    return ~np.any(vib[:, it][:, :, iv], axis=(1, 2))


def _row(
    cid, c, text, reading, adopted, n, k, frac, lo, hi, pc, drivers, factors, quiet, both
) -> dict[str, Any]:
    row = {
        "id": cid,
        "section": c.section,
        "claim": text,
        "reading": reading,
        "adopted": bool(adopted),
        "n": n,
        "holds": k,
        "fraction": frac,
        "ci_low": lo,
        "ci_high": hi,
        "verdict": verdict(lo, hi, frac, k, pc["verdict"]) if n else "not testable (no valid sample)",
        "drivers": "; ".join(f"{p} (rho {r:+.2f})" for p, r in drivers),
        "factors": factors,
        "no_vibration": float(np.mean(quiet)) if quiet.size else float("nan"),
        "argument": _argument(k, n, quiet),
    }
    row.update(_null_baseline(row, *both, float(pc["confidence"])))
    return row


def _argument(k: int, n: int, quiet: np.ndarray) -> str:
    """Why a claim holds nowhere: the share of sets that do not vibrate at all in its quantity."""
    if k > 0 or n == 0:
        return ""
    share = 100.0 * float(np.mean(quiet)) if quiet.size else float("nan")
    return (
        f"holds in none of {n} valid sets: {share:.1f} % have no sustained vibration in the quantity "
        "(steady sliding linearly stable), in the others the model does not order it as the paper says"
    )


def reading_summary(datasets: list[xr.Dataset], cfg: dict[str, Any]) -> pd.DataFrame:
    """The measured reasons for which the pipeline adopts one reading and rejects the others.

    Per reading: ``adopted``, the sets and the ``valid`` ones (steady braking exists and holds
    at every temperature and speed), ``skid_share`` (of the sets run with the kernel anywhere,
    the share whose run ends in a wheel skid somewhere), ``vibrating_share`` (of the valid sets,
    the share with sustained pad vibration somewhere, :func:`vibrating`) and, where the reading
    carries the per-set variable ``bistable``, ``bistable_share`` (of the valid sets, the share
    with two coexisting states somewhere; NaN otherwise).

    Parameters
    ----------
    datasets : list of xarray.Dataset
        The per-reading datasets.
    cfg : dict
        The ``simulate`` config section.

    Returns
    -------
    pandas.DataFrame
        One row per reading (columns above).
    """
    adopted = adopted_reading(cfg)
    rows = []
    for ds in datasets:
        ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
        run = ds["simulated"].values.astype(bool).any(axis=(1, 2)) if "simulated" in ds else ok
        skid = ds["wheel_lock"].values.astype(bool).any(axis=(1, 2)) if "wheel_lock" in ds else ~ok
        vib = vibrating(ds, "rms_pad", cfg).any(axis=(1, 2))
        bis = ds["bistable"].values.astype(bool).any(axis=(1, 2)) if "bistable" in ds else None
        rows.append(
            {
                "reading": ds.attrs["reading"],
                "adopted": ds.attrs["reading"] == adopted,
                "sets": int(ds["sample"].size),
                "valid": int(ok.sum()),
                "simulated": int(run.sum()),
                "skid_share": float(skid[run].mean()) if run.any() else float("nan"),
                "vibrating_share": float(vib[ok].mean()) if ok.any() else float("nan"),
                "bistable_share": float(bis[ok].mean()) if bis is not None and ok.any() else float("nan"),
            }
        )
    return pd.DataFrame(rows)


def best_set(datasets: list[xr.Dataset], cfg: dict[str, Any]) -> dict[str, Any]:
    """The set that Figs 12-15 draw: chosen among the sets *sustained* under the adopted reading.

    Candidates: the valid sets of :func:`adopted_reading` (steady braking at every temperature
    and speed) that are sustained (``sustained``: non-decaying from either start) at the largest
    number of the (temperature, speed) conditions, all of them where any set is. Among them the
    most claim-consistent: most Figs 12-15 claims holding, then most section-5 claims, then the
    lowest sample index. A set sustained nowhere is drawn only when no candidate vibrates
    anywhere; the figures then say "no sustained vibration".

    Returns ``{reading, sample, rank, candidates, valid_sets, conditions_sustained, conditions,
    fig_claims, fig_claims_total, section5_claims, claims, sustained_sets, parameters}``: ``rank``
    1 of ``candidates`` sets; ``claims``: per claim id whether it holds in the set and the share
    of the reading's valid sets in which it holds; ``sustained_sets``: per condition
    ``"<temperature>@<speed>"`` how many valid sets are sustained there.

    Parameters
    ----------
    datasets : list of xarray.Dataset
        The per-reading datasets (:func:`open_readings`); the adopted reading's must be among
        them.
    cfg : dict
        The ``simulate`` config section (``plausible``, ``claims``, ``train``).

    Returns
    -------
    dict
        The chosen set (keys above; ``sample`` its index in the reading, ``parameters`` its
        values of :data:`PARAMETERS`).

    Raises
    ------
    ConfigError
        The adopted reading is not among ``datasets``, or none of its sets has steady braking.
    """
    name = adopted_reading(cfg)
    ds = next((d for d in datasets if d.attrs.get("reading") == name), None)
    if ds is None:
        raise ConfigError(
            f"simulate.plausible: the adopted reading {name!r} is not among the readings evaluated"
        )
    ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
    if not ok.any():
        raise ConfigError(f"simulate.plausible: no set of the adopted reading {name!r} has steady braking")
    sus = ds["sustained"].values.astype(bool)
    nsus = np.where(ok, sus.sum(axis=(1, 2)), -1)
    pool = nsus == nsus.max()
    h = claim_holds(ds, cfg)
    fig_ids = [k for k in h if k.startswith("A4.2")]
    fig = sum(h[k].astype(int) for k in fig_ids)
    sec5 = sum(v.astype(int) for k, v in h.items() if k.startswith("A5"))
    score = np.where(pool, fig * 1000 + sec5, -1)
    i = int(np.argmax(score))  # first maximum: lowest sample index
    temps, speeds = ds["temperature"].values, ds["speed"].values
    return {
        "reading": name,
        "sample": i,
        "rank": 1,
        "candidates": int(pool.sum()),
        "valid_sets": int(ok.sum()),
        "conditions_sustained": int(nsus[i]),
        "conditions": int(temps.size * speeds.size),
        "fig_claims": int(fig[i]),
        "fig_claims_total": len(fig_ids),
        "section5_claims": int(sec5[i]),
        "claims": {
            k: {"holds": bool(v[i]), "fraction": float(np.mean(v[ok])), "n": int(ok.sum())}
            for k, v in h.items()
        },
        "sustained_sets": {
            f"{float(t):g}@{float(v):g}": int((sus[:, it, iv] & ok).sum())
            for it, t in enumerate(temps)
            for iv, v in enumerate(speeds)
        },
        "parameters": {p: float(ds[p].values[i]) for p in PARAMETERS},
    }


#: time signals of :func:`best_runs` and their units
SIGNALS = {
    "pad_acceleration": "m s-2",
    "pad_velocity": "m s-1",
    "sliding_speed": "m s-1",
    "disc_acceleration": "rad s-2",
    "wheel_acceleration": "rad s-2",
}


def _signal_record(
    model: BrakeModel, law: Friction, y: np.ndarray, duration: float, num: runs.Numerics
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The dense record of one run of the general kernel from ``y``: its time grid and the
    signals of :data:`SIGNALS`."""
    tt, yy, ff, _, _ = K.integrate(
        y, model.to_array(law), duration, num.dt_out, num.rtol, num.atol_vector(), num.h_max
    )
    rec = {
        "pad_acceleration": ff[:, 1],
        "pad_velocity": yy[:, 1],
        "sliding_speed": runs.sliding_speed(model, yy),
        "disc_acceleration": ff[:, 3],
        "wheel_acceleration": ff[:, 4],
    }
    return tt, rec


def _best_conditions(
    prm: dict[str, np.ndarray],
    tab: dict[float, Friction],
    temps: list[float],
    speeds: list[float],
    rd: Reading,
    cfg: dict[str, Any],
    duration: float,
) -> tuple[dict[str, list], dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray, np.ndarray, Any]:
    """Both starts of one set at every (temperature, speed): the batched verdicts and measures
    (:func:`run_starts`) and the dense records (:func:`_signal_record`) where steady braking exists.

    Returns the records (``None`` where not run), the per-start measures and decay ratio, the
    per-start sustained and wheel-lock flags (dims temperature, start, speed), the growth rate
    and validity (temperature, speed), and the records' time grid (``None`` if nothing ran).
    """
    pc = cfg["plausible"]
    discs = int(cfg["train"]["discs"])
    model = model_of(prm, 0, discs, rd.branch)
    c = rd.factor(prm["rolling_radius"], prm["friction_radius"])
    num = runs.Numerics.from_config(cfg["numerics"])
    nt, nv, ns = len(temps), len(speeds), len(STARTS)
    data = {k: [[[None] * nv for _ in range(ns)] for _ in range(nt)] for k in SIGNALS}
    per = {k: np.zeros((nt, ns, nv)) for k in ("decay_ratio", *MEASURES)}
    sus = np.zeros((nt, ns, nv), dtype=np.int8)
    left = np.zeros((nt, ns, nv), dtype=np.int8)
    growth = np.zeros((nt, nv))
    valid = np.zeros((nt, nv), dtype=np.int8)
    tt = None
    for it, t in enumerate(temps):
        law = scaled_law(tab[t], float(c[0]))
        for iv, v in enumerate(speeds):
            op = batched_growth(prm, tab[t], c, v, discs, rd.branch)
            growth[it, iv] = float(op["growth"][0])
            if not op["valid"][0]:
                continue
            res = run_starts(prm, np.array([0]), op, tab[t], c, cfg, rd.branch)
            valid[it, iv] = int(not res["perturbed"]["left_braking"][0])
            y0 = model.equilibrium(v, law)
            offsets = {
                "perturbed": float(cfg["constant"]["perturbation"]),
                "stuck": float(pc["run"]["start"]) * y0[5] * model.friction_radius,
            }
            for js, start in enumerate(STARTS):
                r = res[start]
                sus[it, js, iv] = int(valid[it, iv] and r["sustained"][0])
                left[it, js, iv] = int(r["left_braking"][0])
                for k in per:
                    per[k][it, js, iv] = r[k][0]
                y = y0.copy()
                y[1] += offsets[start]
                tt, rec = _signal_record(model, law, y, duration, num)
                for k in SIGNALS:
                    data[k][it][js][iv] = rec[k]
    return data, per, sus, left, growth, valid, tt


def _signal_dataset(
    data: dict[str, list], temps: list[float], speeds: list[float], tt: np.ndarray
) -> xr.Dataset:
    """The records of :data:`SIGNALS` on (temperature, start, time, speed); conditions without
    steady braking get NaN records."""
    nt, nv, ns = len(temps), len(speeds), len(STARTS)
    for k in SIGNALS:  # conditions without steady braking: NaN records
        for it in range(nt):
            for js in range(ns):
                for iv in range(nv):
                    if data[k][it][js][iv] is None:
                        data[k][it][js][iv] = np.full(tt.size, np.nan)
    dims = ("temperature", "start", "time", "speed")
    return xr.Dataset(
        {
            k: (
                dims,
                np.array([[np.stack(data[k][it][js], axis=-1) for js in range(ns)] for it in range(nt)]),
                {"units": u, "long_name": k.replace("_", " ")},
            )
            for k, u in SIGNALS.items()
        },
        coords={
            "temperature": (
                "temperature",
                np.array(temps),
                {"units": "degC", "long_name": "Table 1 temperature"},
            ),
            "start": (
                "start",
                list(STARTS),
                {"long_name": "initial condition: perturbed steady sliding or stuck pad"},
            ),
            "time": ("time", tt, {"units": "s", "long_name": "time"}),
            "speed": ("speed", np.array(speeds), {"units": "km/h", "long_name": "train speed"}),
        },
    )


def _add_verdicts(
    ds: xr.Dataset,
    per: dict[str, np.ndarray],
    sus: np.ndarray,
    left: np.ndarray,
    growth: np.ndarray,
    valid: np.ndarray,
) -> None:
    """Add to ``ds`` the verdicts of the batched runs: per start, per condition (either start,
    the starts disagree, the start the figures draw), the growth rate, validity and the measures
    of the sustained vibration (the drawn start's)."""
    mu = {
        "rms_pad": "m s-2",
        "rms_disc": "rad s-2",
        "rms_wheel": "rad s-2",
        "slide_amplitude": "m s-1",
    }
    for k, v in per.items():
        ds[k] = (
            ("temperature", "start", "speed"),
            v,
            {"units": mu.get(k, "1"), "long_name": f"{k.replace('_', ' ')} of the batched run (late half)"},
        )
    ds["sustained_start"] = (
        ("temperature", "start", "speed"),
        sus,
        {"units": "1", "long_name": "1: sustained (non-decaying) vibration from this start"},
    )
    ds["wheel_lock_start"] = (
        ("temperature", "start", "speed"),
        left,
        {"units": "1", "long_name": "1: this start leaves steady braking (wheel skid or spin)"},
    )
    ds["sustained"] = (
        ("temperature", "speed"),
        sus.max(axis=1),
        {"units": "1", "long_name": "1: sustained vibration from either start"},
    )
    ds["bistable"] = (
        ("temperature", "speed"),
        (sus[:, 0, :] != sus[:, 1, :]).astype(np.int8),
        {"units": "1", "long_name": "1: the two starts disagree (coexisting attractors)"},
    )
    drawn = np.where(sus[:, 1, :] > 0, 1, 0)
    ds["drawn"] = (
        ("temperature", "speed"),
        drawn.astype(np.int8),
        {
            "long_name": "start whose record the figures draw",
            "flag_values": np.array([0, 1], dtype=np.int8),
            "flag_meanings": " ".join(STARTS),
        },
    )
    ds["growth_rate"] = (
        ("temperature", "speed"),
        growth,
        {"units": "s-1", "long_name": "largest real part of the eigenvalues"},
    )
    ds["valid"] = (
        ("temperature", "speed"),
        valid,
        {"units": "1", "long_name": "1: steady braking exists and holds"},
    )
    for k in MEASURES:  # the set's measures as in the reading dataset (drawn start where sustained)
        sel = np.take_along_axis(per[k], drawn[:, None, :], axis=1)[:, 0, :]
        ds[k] = (
            ("temperature", "speed"),
            np.where(ds["sustained"].values > 0, sel, 0.0),
            {
                "units": mu.get(k, "1"),
                "long_name": f"{k.replace('_', ' ')} of the sustained vibration (0: none)",
            },
        )


def best_runs(
    table1: pd.DataFrame, cfg: dict[str, Any], best: dict[str, Any], path: str = "<table1>"
) -> xr.Dataset:
    """Time signals of the chosen set (:func:`best_set`) from both starts at each Table 1
    temperature and both speeds (Figs 12-15).

    The verdicts and measures are those of the reading (:func:`run_starts`, the same batched
    runs); the signals are dense records of the general kernel
    (:func:`brakefiv.simulate.kernel.integrate`) over ``plausible.run.duration`` from the same
    starts. ``drawn`` names the start whose record a figure draws: the stuck start where it is
    sustained, else the perturbed start.

    Parameters
    ----------
    table1 : pandas.DataFrame
        Paper A's Table 1 (:func:`read_table1`).
    cfg : dict
        The ``simulate`` config section (``plausible``, ``constant``, ``claims``).
    best : dict
        The chosen set (:func:`best_set`).
    path : str
        The Table 1 file, named in errors.

    Returns
    -------
    xarray.Dataset
        The signals of :data:`SIGNALS` on (temperature, start, time, speed), the batched runs'
        verdicts and measures, and the set's choice, claims and parameters as attributes.

    Raises
    ------
    ConfigError
        The set has no steady braking at any condition.
    InputDataError
        Table 1 lacks a parameter of a temperature (:func:`table1_laws`).
    """
    pc = cfg["plausible"]
    rd = reading_by_name(pc, best["reading"])
    prm = {p: np.array([v]) for p, v in best["parameters"].items()}
    tab = table1_laws(table1, rd.split, path)
    speeds = [float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])]
    temps = sorted(tab)
    duration = float(pc["run"]["duration"])
    data, per, sus, left, growth, valid, tt = _best_conditions(prm, tab, temps, speeds, rd, cfg, duration)
    if tt is None:
        raise ConfigError(
            f"simulate.plausible: set {best['sample']} of {best['reading']!r} has no steady braking"
        )
    ds = _signal_dataset(data, temps, speeds, tt)
    _add_verdicts(ds, per, sus, left, growth, valid)
    floor = cfg["claims"]["rms_floor"]
    ds.attrs.update(
        {
            "reading": best["reading"],
            "sample": int(best["sample"]),
            "rank": int(best.get("rank", 1)),
            "candidates": int(best.get("candidates", 0)),
            "valid_sets": int(best.get("valid_sets", 0)),
            "conditions_sustained": int(best.get("conditions_sustained", 0)),
            "conditions": int(best.get("conditions", 4)),
            "fig_claims_holding": int(best["fig_claims"]),
            "fig_claims_total": int(best.get("fig_claims_total", 9)),
            "section5_claims_holding": int(best["section5_claims"]),
            "claims_json": json.dumps(best.get("claims", {}), sort_keys=True),
            "sustained_sets_json": json.dumps(best.get("sustained_sets", {}), sort_keys=True),
            "duration": duration,
            "rms_floor_pad": float(floor["pad"]),
            "rms_floor_angular": float(floor["angular"]),
            **{f"param_{p}": float(v) for p, v in best["parameters"].items()},
        }
    )
    return ds


# ----------------------------------------------------------------- stage functions (one per rule)
def read_table1(path: str) -> pd.DataFrame:
    """``resources/paperA_table1.csv``; InputDataError naming the file and the missing column.

    Parameters
    ----------
    path : str
        ``resources/paperA_table1.csv``.

    Returns
    -------
    pandas.DataFrame
        The transcribed Table 1.
    """
    try:
        t = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{path}: cannot read paper A Table 1 ({exc})") from exc
    missing = [c for c in ("temperature", "parameter", "value", "reading") if c not in t.columns]
    if missing:
        raise InputDataError(f"{path}: missing column(s) {missing}")
    return t


def open_readings(paths: list[str]) -> list[xr.Dataset]:
    """The per-reading datasets, in the order given.

    Parameters
    ----------
    paths : list of str
        Per-reading NetCDF files.

    Returns
    -------
    list of xarray.Dataset
        The datasets, loaded, in the order given.
    """
    out = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            out.append(ds.load())
    return out


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %" if np.isfinite(x) else "-"


def _sensitivity_lines(df: pd.DataFrame) -> list[str]:
    """Markdown table of every claim's fraction under every reading (adopted first) and pooled."""
    lines: list[str] = []
    ids = list(dict.fromkeys(df["id"]))
    lines += [
        "",
        "## Sensitivity: the readings the pipeline rejects",
        "",
        "Fraction in which each claim holds under every reading (adopted first) and pooled over all",
        "readings (every valid (reading, set) cell weighing the same; cells of one set are not",
        "independent). A reading with few valid sets gives a noisy fraction: see its `n`.",
        "",
        "| reading | n | " + " | ".join(ids) + " |",
        "|---|---|" + "---|" * len(ids),
    ]
    order = list(dict.fromkeys(df.sort_values("adopted", ascending=False, kind="stable")["reading"]))
    order = [r for r in order if r != "all"] + ["all"]
    for name in order:
        g = df[df["reading"] == name].set_index("id")
        cells = [f"{100 * g.loc[i, 'fraction']:.1f} %" if g.loc[i, "n"] else "" for i in ids]
        label = "pooled" if name == "all" else f"{name}{' (adopted)' if bool(g['adopted'].iloc[0]) else ''}"
        lines.append(f"| {label} | {int(g['n'].max())} | " + " | ".join(cells) + " |")
    return lines


def _reading_lines(summary: pd.DataFrame) -> list[str]:
    """Markdown table of the readings with the measured reasons the pipeline rejects the others."""
    lines: list[str] = []
    lines += [
        "",
        "## The readings and why the pipeline rejects the others",
        "",
        "| reading | adopted | valid sets | simulated sets ending in a wheel skid "
        "| valid sets that vibrate | bistable valid sets |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in summary.iterrows():
        bi = f"{100 * r['bistable_share']:.1f} %" if np.isfinite(r["bistable_share"]) else "not evaluated"
        vib = f"{100 * r['vibrating_share']:.1f} %" if np.isfinite(r["vibrating_share"]) else ""
        lines.append(
            f"| {r['reading']} | {'yes' if r['adopted'] else ''} | {r['valid']} of {r['sets']} | "
            f"{_pct(r['skid_share'])} of {r['simulated']} | {vib} | {bi} |"
        )
    return lines


def to_markdown(
    df: pd.DataFrame,
    best: dict[str, Any],
    summary: pd.DataFrame | None = None,
    dropped: dict[str, str] | None = None,
) -> str:
    """The claims of :func:`claim_fractions` as markdown: the headline (adopted reading), the
    sensitivity to the readings the pipeline rejects, the readings' measured reasons
    (:func:`reading_summary`), the claims dropped as repeats and the chosen set.

    Parameters
    ----------
    df : pandas.DataFrame
        Output of :func:`claim_fractions`.
    best : dict
        The set Figs 12-15 are drawn with (``reading``, ``sample``, claim counts).
    summary : pandas.DataFrame or None
        Output of :func:`reading_summary`.
    dropped : dict or None
        Output of :func:`dropped_claims`.

    Returns
    -------
    str
        The Markdown text.
    """
    head = df[df["adopted"].astype(bool)]
    reading = str(head["reading"].iloc[0]) if len(head) else "?"
    lines = [
        "# Paper A sec. 4.2 and 5 claims over the plausible parameter space",
        "",
        f"Headline: the adopted reading `{reading}` (docs/plausible-space.md). Fraction of its valid sets in",
        "which the claim holds, Wilson interval; 'no vibration': share with no sustained vibration in the",
        "claim's quantity; 'both': among the sets vibrating at both temperatures, the share in which a",
        "temperature comparison holds (chance 50 %, one-sided binomial p).",
        "",
        "| id | claim | n | fraction | interval | verdict | no vibration | both | drivers (Spearman rho) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]

    def both(r: pd.Series) -> str:
        if not np.isfinite(r.get("both_vibrating", np.nan)):
            return ""
        out = f"{int(r['both_vibrating'])} sets"
        if r["both_vibrating"] > 0:
            out += f": {100 * r['fraction_both']:.1f} % (p = {r['p_null']:.2g})"
        return out

    for _, r in head.iterrows():
        lines.append(
            f"| {r['id']} | {r['claim']} | {r['n']} | {100 * r['fraction']:.1f} % | "
            f"[{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}] % | {r['verdict']} | "
            f"{100 * r['no_vibration']:.1f} % | {both(r)} | {r['drivers']} |"
        )
    lines += _sensitivity_lines(df)
    if summary is not None and len(summary):
        lines += _reading_lines(summary)
    if dropped:
        lines += [
            "",
            "Dropped as repeats on the two Table 1 temperatures: "
            + ", ".join(f"{a} (the test of {b})" for a, b in dropped.items())
            + ".",
        ]
    lines += [
        "",
        f"Figs 12-15 are drawn with reading `{best['reading']}`, sample {best['sample']}: "
        f"{best['fig_claims']} claims of Figs 12-15 and {best['section5_claims']} of section 5 hold there.",
        "",
    ]
    return "\n".join(lines)
