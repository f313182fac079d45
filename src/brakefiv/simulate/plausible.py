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
   and the largest real part of the eigenvalues of the linearisation, batched over samples
   (same Jacobian as :func:`brakefiv.simulate.stability.jacobian_from_slope`, tested);
2. where steady sliding is linearly stable the start perturbation decays: "no sustained
   vibration" (RMS 0), nothing is simulated;
3. where it is unstable, the compiled kernel runs ``run.duration`` from a start with the pad
   velocity offset by ``run.start`` x v_r0 (the attractor is reached quickly, not the slow
   exponential growth from a tiny start), measures over ``t >= run.discard``; the vibration is
   sustained if the pad RMS reaches ``simulate.claims.rms_floor.pad``.

Samples whose braking demand exceeds the adhesion peak (wheel slide) or lock the wheel on the
sliding branch have no steady sliding; runs that end in a wheel skid (the wheelset speed reaches 0,
:func:`wheel_locked`: the falling adhesion beyond its peak decelerates the wheelset to a lock) have
left steady braking. Both are excluded (``valid = 0``) and counted (``wheel_lock``).
Subcritical stick-slip (a cycle coexisting with stable steady sliding, reached only from a large
start) is not searched: the figures' start is steady sliding.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv import laws
from brakefiv.errors import ConfigError, InputDataError
from brakefiv.simulate import kernel as K
from brakefiv.simulate import runs
from brakefiv.simulate.claims import CLAIMS, QUANTITIES, Claim, Quantity, holds, holds_at
from brakefiv.simulate.model import BrakeModel, Friction, G
from brakefiv.units import KMH_PER_MS, kmh_to_ms

__all__ = [
    "MEASURES",
    "PARAMETERS",
    "Reading",
    "SpaceContext",
    "batched_growth",
    "best_runs",
    "best_set",
    "claim_fractions",
    "claim_holds",
    "evaluate_reading",
    "model_of",
    "open_readings",
    "read_table1",
    "reading_by_name",
    "readings",
    "sample_parameters",
    "scaled_law",
    "simulate_set",
    "space_claims",
    "table1_laws",
    "to_markdown",
    "verdict",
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
        for k in ("mu_s", "mu_k", "alpha", "beta"):
            want = split if k == "beta" else "primary"
            row = sub[(sub["parameter"] == k) & (sub["reading"] == want)]
            if row.empty:
                raise InputDataError(f"{path}: no {k} row with reading {want!r} at {t} degC")
            vals[k] = float(row["value"].iloc[0])
        if all(k in vals for k in ("mu_s", "mu_k", "alpha", "beta")):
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
def _stribeck(v, mus, muk, alpha, beta):
    """Eq. (1) from the law registry, in this module's argument order (arrays of sets)."""
    return laws.stribeck(v, mu_k=muk, mu_s=mus, alpha=alpha, beta=beta)


def _stribeck_slope(v, mus, muk, alpha, beta):
    """Slope of eq. (1) from the law registry (arrays of parameter sets)."""
    return laws.stribeck_slope(v, mu_k=muk, mu_s=mus, alpha=alpha, beta=beta)


def batched_growth(
    prm: dict[str, np.ndarray], law: Friction, c: np.ndarray, speed_kmh: float, discs: int, branch: str
) -> dict[str, np.ndarray]:
    """Operating point and largest real eigenvalue part of every sample at one speed.

    Parameters
    ----------
    prm : dict
        Sampled parameters (:func:`sample_parameters`).
    law : Friction
        Friction law in the reading's velocity ``u``; applied as ``mu(c v_r)``.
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
        ``adhesion_damping`` [N m s], ``vr0`` [m/s], ``valid`` (bool: steady sliding exists).
    """
    n = c.size
    mus, muk, al, be = law["mu_s"], law["mu_k"], law["alpha"] * c, law["beta"] * c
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
        mu0 = _stribeck(om * r, mus, muk, al, be)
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
    slope = c * _stribeck_slope(c * vr0, mus, muk, law["alpha"], law["beta"])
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
    growth = np.linalg.eigvals(a).real.max(axis=1)
    valid = ~slide & (om > 0)
    return {
        "growth": growth,
        "omega0": om,
        "s0": s0,
        "slope": slope,
        "adhesion_damping": gw,
        "vr0": vr0,
        "valid": valid,
    }


# ----------------------------------------------------------------- nonlinear runs
def wheel_locked(res: dict[str, Any], discard: float, skid_fraction: float = 0.5) -> bool:
    """The run left steady braking for a wheel skid: after ``discard`` [s] the mean wheelset speed
    ``omega0 + w2`` is below ``skid_fraction`` x ``omega0`` (``simulate.plausible.run.skid_fraction``),
    or the wheelset stops (slip ratio >= 1). Beyond the adhesion peak the falling adhesion law lets the
    wheelset decelerate towards a lock (a skid that wheel-slide protection would release), not a
    vibration about steady braking, so such runs are excluded like a wheel slide."""
    sel = res["t"] >= discard
    y = res["y"][sel]
    wheel = y[:, 5] + y[:, 4]
    return bool(np.min(wheel) <= 0.0 or np.mean(wheel) < skid_fraction * np.mean(y[:, 5]))


def simulate_set(
    model: BrakeModel,
    law: Friction,
    speed_kmh: float,
    run: dict[str, Any],
    numerics: runs.Numerics,
    tol: float,
) -> tuple[dict[str, Any], dict[str, float]]:
    """Run one set at constant speed from the start ``run.start`` x v_r0; (result, measures).

    ``law`` is the friction law in the sliding speed (already scaled to the reading).
    """
    y0 = model.equilibrium(speed_kmh, law)
    y0[1] += float(run["start"]) * y0[5] * model.friction_radius
    p = model.to_array(law)
    t, y, f, nsteps, nrej = K.integrate(
        y0, p, float(run["duration"]), numerics.dt_out, numerics.rtol, numerics.atol_vector(), numerics.h_max
    )
    res = {"t": t, "y": y, "f": f, "steps": int(nsteps), "rejected": int(nrej), "y0": y0}
    return res, runs.response_measures(model, res, float(run["discard"]), tol)


def evaluate_reading(
    table1: pd.DataFrame, cfg: dict[str, Any], reading: str, path: str = "<table1>"
) -> xr.Dataset:
    """Linear stability and, where unstable, nonlinear response of every sample of one reading.

    Parameters
    ----------
    table1 : pandas.DataFrame
        ``resources/paperA_table1.csv`` (paper A Table 1 with both beta readings).
    cfg : dict
        The ``simulate`` config section (``train.discs``, ``numerics``, ``constant`` speeds and
        ``stick_tolerance``, ``claims.rms_floor``, ``plausible``).
    reading : str
        Reading name ``<split>-<velocity>-<branch>`` (:func:`readings`).
    path : str
        Name of the Table 1 file for error messages.

    Returns
    -------
    xarray.Dataset
        dims (sample, temperature, speed): ``growth_rate`` [1/s], the measures of
        :data:`MEASURES` (0 where no sustained vibration), ``sustained``, ``simulated``,
        ``valid``; the sampled parameters on ``sample``.
    """
    pc = cfg["plausible"]
    rd = reading_by_name(pc, reading)
    prm = sample_parameters(pc["ranges"], pc["samples"], pc["seed"])
    laws = table1_laws(table1, rd.split, path)
    temps = np.array(sorted(laws))
    speeds = np.array([cfg["constant"]["high_speed"], cfg["constant"]["low_speed"]], dtype=float)
    discs = int(cfg["train"]["discs"])
    num = runs.Numerics.from_config(cfg["numerics"])
    tol = float(cfg["constant"]["stick_tolerance"])
    floor = float(cfg["claims"]["rms_floor"]["pad"])
    n = int(pc["samples"])
    c = rd.factor(prm["rolling_radius"], prm["friction_radius"])
    shape = (n, temps.size, speeds.size)
    growth = np.empty(shape)
    valid = np.zeros(shape, dtype=bool)
    simulated = np.zeros(shape, dtype=bool)
    sustained = np.zeros(shape, dtype=bool)
    locked = np.zeros(shape, dtype=bool)
    meas = {k: np.zeros(shape) for k in MEASURES}
    for it, t in enumerate(temps):
        for iv, v in enumerate(speeds):
            op = batched_growth(prm, laws[float(t)], c, float(v), discs, rd.branch)
            growth[:, it, iv] = op["growth"]
            valid[:, it, iv] = op["valid"]
            for i in np.flatnonzero(op["valid"] & (op["growth"] > 0)):
                model = model_of(prm, int(i), discs, rd.branch)
                res, m = simulate_set(
                    model, scaled_law(laws[float(t)], float(c[i])), float(v), pc["run"], num, tol
                )
                simulated[i, it, iv] = True
                if wheel_locked(res, float(pc["run"]["discard"]), float(pc["run"]["skid_fraction"])):
                    locked[i, it, iv] = True
                    valid[i, it, iv] = False
                    continue
                if m["rms_pad"] >= floor:
                    sustained[i, it, iv] = True
                    for k in MEASURES:
                        meas[k][i, it, iv] = m[k]
    dims = ("sample", "temperature", "speed")
    units = {"rms_pad": "m s-2", "rms_disc": "rad s-2", "rms_wheel": "rad s-2", "slide_amplitude": "m s-1"}
    ds = xr.Dataset(
        {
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
                        "long_name": f"{k.replace('_', ' ')} (0: no sustained vibration)",
                    },
                )
                for k in MEASURES
            },
            "sustained": (
                dims,
                sustained.astype(np.int8),
                {"units": "1", "long_name": "1: sustained vibration"},
            ),
            "simulated": (
                dims,
                simulated.astype(np.int8),
                {"units": "1", "long_name": "1: linearly unstable, simulated with the compiled kernel"},
            ),
            "valid": (
                dims,
                valid.astype(np.int8),
                {
                    "units": "1",
                    "long_name": "1: steady braking exists and holds (no wheel slide, no wheel lock)",
                },
            ),
            "wheel_lock": (
                dims,
                locked.astype(np.int8),
                {"units": "1", "long_name": "1: the run ends in a wheel skid (wheelset speed reaches 0)"},
            ),
            **{
                p: ("sample", prm[p], {"units": UNITS[p], "long_name": f"sampled {p.replace('_', ' ')}"})
                for p in PARAMETERS
            },
        },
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
    ds.attrs.update(
        {
            "reading": rd.name,
            "beta_split": rd.split,
            "velocity_reading": rd.velocity,
            "velocity_variable": rd.variable,
            "velocity_unit": rd.unit,
            "adhesion_branch": rd.branch,
            "seed": int(pc["seed"]),
            "rms_floor_pad": floor,
            "method": "linear stability for all samples; compiled DOPRI5 run only where linearly unstable",
        }
    )
    return ds


# ----------------------------------------------------------------- claims over the space
class SpaceContext:
    """Quantities of one reading's samples for the claims engine (arrays over samples).

    Vibration quantities are 0 where not sustained (``evaluate_reading`` already wrote 0),
    and the angular channels are additionally floored with ``claims.rms_floor.angular``.
    """

    def __init__(self, ds: xr.Dataset, cfg: dict[str, Any]):
        self.ds = ds
        self.cfg = cfg
        t = ds["temperature"].values
        self.warm, self.cold = float(t.max()), float(t.min())

    def _speed(self, key: str) -> float:
        return float(self.cfg["constant"]["high_speed" if key == "hi" else "low_speed"])

    def _get(self, name: str, t: float, speed: float) -> np.ndarray:
        y = self.ds[name].sel(temperature=t, speed=speed).values.astype(float)
        if name in ("rms_disc", "rms_wheel"):
            y = np.where(y >= float(self.cfg["claims"]["rms_floor"]["angular"]), y, 0.0)
        return y

    def value(self, q: Quantity, t: float) -> np.ndarray:
        if q.source != "constant":
            raise KeyError(q.source)
        if not q.speed:
            rh, rl = self._get(q.name, t, self._speed("hi")), self._get(q.name, t, self._speed("lo"))
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(rh > 0, rl / np.where(rh > 0, rh, 1.0), np.where(rl > 0, np.inf, np.nan))
        return self._get(q.name, t, self._speed(q.speed))

    def series(self, q: Quantity) -> np.ndarray:
        spd = self._speed(q.speed)
        return np.stack([self._get(q.name, float(t), spd) for t in self.ds["temperature"].values], axis=-1)


def space_claims() -> list[Claim]:
    """The claims evaluable on the train model at constant speed (Figs 12-15, section 5)."""
    ok = []
    for c in CLAIMS:
        src = QUANTITIES[c.quantity].source
        if src in ("constant", "sweep"):
            ok.append(c)
    return ok


def claim_holds(ds: xr.Dataset, cfg: dict[str, Any]) -> dict[str, np.ndarray]:
    """Per-sample truth of every :func:`space_claims` record on one reading (id -> bool array)."""
    ctx = SpaceContext(ds, cfg)
    hi, lo = ctx._speed("hi"), ctx._speed("lo")
    out: dict[str, np.ndarray] = {}
    for c in space_claims():
        if c.per_temperature:
            for t in ds["temperature"].values:
                out[f"{c.id}@{float(t):g}"] = np.asarray(holds_at(c, ctx, float(t)), dtype=bool)
        else:
            out[c.id.format(hi=hi, lo=lo)] = np.asarray(holds(c, ctx), dtype=bool)
    return out


def wilson(k: int, n: int, confidence: float) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion ``k / n`` (scipy), nan if n = 0."""
    from scipy import stats

    if n == 0:
        return float("nan"), float("nan")
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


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


def claim_fractions(datasets: list[xr.Dataset], cfg: dict[str, Any]) -> pd.DataFrame:
    """Fraction of the plausible space in which each claim holds, per reading and pooled.

    A sample counts where steady sliding exists at every temperature and speed of the reading
    (``valid``). The interval is Wilson's at ``plausible.confidence``; the drivers are the
    parameters with the largest |Spearman rank correlation| between the parameter and the
    claim's truth (pooled over readings), and the fraction at each level of each reading factor.

    Returns
    -------
    pandas.DataFrame
        One row per (claim, reading) and per claim for ``reading = all``: ``id``, ``section``,
        ``claim``, ``reading``, ``n``, ``holds``, ``fraction``, ``ci_low``, ``ci_high``,
        ``verdict``, ``drivers``, ``factors``, ``no_vibration`` (share of valid samples with no
        sustained vibration in the claim's quantity at every temperature).
    """
    pc = cfg["plausible"]
    conf = float(pc["confidence"])
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    meta = {}
    for c in space_claims():
        q = QUANTITIES[c.quantity]
        text = c.text.format(hi=hi, lo=lo)
        if c.per_temperature:
            for t in datasets[0]["temperature"].values:
                meta[f"{c.id}@{float(t):g}"] = (c, q, text, float(t))
        else:
            meta[c.id.format(hi=hi, lo=lo)] = (c, q, text, None)
    per: dict[str, list[tuple[str, tuple, np.ndarray, np.ndarray, dict]]] = {k: [] for k in meta}
    rows = []
    for ds in datasets:
        ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
        h = claim_holds(ds, cfg)
        prm = {p: ds[p].values for p in PARAMETERS}
        for cid, (_c, q, _text, t) in meta.items():
            quiet = _quiet(ds, q, cfg, t)
            levels = (
                f"beta {ds.attrs['beta_split']}",
                f"velocity {ds.attrs['velocity_reading']}",
                f"branch {ds.attrs['adhesion_branch']}",
            )
            per[cid].append(
                (ds.attrs["reading"], levels, h[cid][ok], quiet[ok], {p: v[ok] for p, v in prm.items()})
            )
    top = int(pc["drivers"])
    for cid, (c, _q, text, _) in meta.items():
        pooled_h, pooled_p, pooled_q = [], {p: [] for p in PARAMETERS}, []
        factor_counts: dict[str, list[int]] = {}
        for rname, levels, hv, qv, pv in per[cid]:
            k, n = int(hv.sum()), int(hv.size)
            lo_, hi_ = wilson(k, n, conf)
            frac = k / n if n else float("nan")
            rows.append(_row(cid, c, text, rname, n, k, frac, lo_, hi_, pc, [], "", qv))
            pooled_h.append(hv)
            pooled_q.append(qv)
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
                n,
                k,
                k / n if n else float("nan"),
                lo_,
                hi_,
                pc,
                _drivers(hv, pv, top),
                factors,
                np.concatenate(pooled_q),
            )
        )
    df = pd.DataFrame(rows)
    return _null_baseline(df, datasets, cfg, meta)


def _null_baseline(
    df: pd.DataFrame, datasets: list[xr.Dataset], cfg: dict[str, Any], meta: dict[str, tuple]
) -> pd.DataFrame:
    """Chance baseline of the temperature comparisons (pooled rows).

    Among the valid sets that vibrate (sustained) at both temperatures, a claim "cold > warm"
    would hold in half of them if temperature did not order the vibration. ``both_vibrating``
    is that count, ``fraction_both`` the claim's fraction among them and ``p_null`` the one-sided
    binomial p-value against 1/2 (small: the model orders the vibration as the paper says). A
    "supported" verdict needs ``p_null < 1 - confidence`` as well.
    """
    from scipy import stats

    df = df.copy()
    df["both_vibrating"] = np.nan
    df["fraction_both"] = np.nan
    df["p_null"] = np.nan
    for cid, (c, q, _text, t) in meta.items():
        if t is not None or c.predicate not in ("cold_gt_warm", "cold_lt_warm", "raised_by_cooling"):
            continue
        k = n = 0
        for ds in datasets:
            ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
            temps = [float(x) for x in ds["temperature"].values]
            both = ok & ~_quiet(ds, q, cfg, temps[0]) & ~_quiet(ds, q, cfg, temps[-1])
            h = claim_holds(ds, cfg)[cid]
            k += int(h[both].sum())
            n += int(both.sum())
        sel = (df["id"] == cid) & (df["reading"] == "all")
        df.loc[sel, "both_vibrating"] = n
        if n:
            p_null = float(stats.binomtest(k, n, 0.5, alternative="greater").pvalue)
            df.loc[sel, "fraction_both"] = k / n
            df.loc[sel, "p_null"] = p_null
            # "supported" must also beat chance where the model vibrates at both temperatures
            if p_null >= 1.0 - float(cfg["plausible"]["confidence"]):
                for i in df.index[sel & (df["verdict"] == "supported")]:
                    df.loc[i, "verdict"] = f"depends on the parameters ({100 * df.loc[i, 'fraction']:.1f} %)"
    return df


def _quiet(ds: xr.Dataset, q: Quantity, cfg: dict[str, Any], t: float | None) -> np.ndarray:
    """Samples with no sustained vibration in ``q`` at every temperature (or at ``t``)."""
    spd = [
        float(cfg["constant"]["high_speed" if k == "hi" else "low_speed"])
        for k in ([q.speed] if q.speed else ["hi", "lo"])
    ]
    ch = "rms_pad" if q.vibration == "pad" else q.name
    floor = float(cfg["claims"]["rms_floor"][q.vibration or "pad"])
    y = ds[ch].sel(speed=spd).values  # (sample, temperature, speed)
    if t is not None:
        y = ds[ch].sel(speed=spd, temperature=[t]).values
    return np.all(y < floor, axis=(1, 2))


def _row(cid, c, text, reading, n, k, frac, lo, hi, pc, drivers, factors, quiet) -> dict[str, Any]:
    return {
        "id": cid,
        "section": c.section,
        "claim": text,
        "reading": reading,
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


def _argument(k: int, n: int, quiet: np.ndarray) -> str:
    """Why a claim holds nowhere: the share of sets that do not vibrate at all in its quantity."""
    if k > 0 or n == 0:
        return ""
    share = 100.0 * float(np.mean(quiet)) if quiet.size else float("nan")
    return (
        f"holds in none of {n} valid sets: {share:.1f} % have no sustained vibration in the quantity "
        "(steady sliding linearly stable), in the others the model does not order it as the paper says"
    )


def best_set(datasets: list[xr.Dataset], cfg: dict[str, Any]) -> dict[str, Any]:
    """The most claim-consistent plausible set: most Figs 12-15 claims holding, then most
    section-5 claims, then the first reading in config order and the lowest sample index.

    Returns ``{reading, sample, fig_claims, section5_claims, parameters}``.
    """
    best: tuple | None = None
    for ir, ds in enumerate(datasets):
        ok = ds["valid"].values.astype(bool).all(axis=(1, 2))
        h = claim_holds(ds, cfg)
        fig = sum(v.astype(int) for k, v in h.items() if k.startswith("A4.2"))
        sec5 = sum(v.astype(int) for k, v in h.items() if k.startswith("A5"))
        score = np.where(ok, fig * 1000 + sec5, -1)
        i = int(np.argmax(score))  # first maximum: lowest sample index
        key = (int(score[i]), -ir, -i)
        if best is None or key > best[0]:
            best = (key, ir, i, int(fig[i]), int(sec5[i]))
    assert best is not None
    _, ir, i, nf, n5 = best
    ds = datasets[ir]
    return {
        "reading": ds.attrs["reading"],
        "sample": i,
        "fig_claims": nf,
        "section5_claims": n5,
        "parameters": {p: float(ds[p].values[i]) for p in PARAMETERS},
    }


def best_runs(
    table1: pd.DataFrame, cfg: dict[str, Any], best: dict[str, Any], path: str = "<table1>"
) -> xr.Dataset:
    """Time signals of the chosen set at each Table 1 temperature and both speeds (Figs 12-15)."""
    pc = cfg["plausible"]
    rd = reading_by_name(pc, best["reading"])
    prm = {p: np.array([v]) for p, v in best["parameters"].items()}
    laws = table1_laws(table1, rd.split, path)
    discs = int(cfg["train"]["discs"])
    model = model_of(prm, 0, discs, rd.branch)
    c = float(rd.factor(prm["rolling_radius"], prm["friction_radius"])[0])
    num = runs.Numerics.from_config(cfg["numerics"])
    tol = float(cfg["constant"]["stick_tolerance"])
    floor = cfg["claims"]["rms_floor"]
    speeds = [float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])]
    temps = sorted(laws)
    sig = ("pad_acceleration", "pad_velocity", "sliding_speed", "disc_acceleration", "wheel_acceleration")
    data: dict[str, list] = {k: [] for k in sig}
    mv: dict[str, np.ndarray] = {k: np.zeros((len(temps), 2)) for k in (*MEASURES, "growth_rate")}
    sus = np.zeros((len(temps), 2), dtype=np.int8)
    tt = None
    for it, t in enumerate(temps):
        rows = {k: [] for k in sig}
        for iv, v in enumerate(speeds):
            law = scaled_law(laws[t], c)
            op = batched_growth(prm, laws[t], np.array([c]), v, discs, rd.branch)
            g = float(op["growth"][0])
            mv["growth_rate"][it, iv] = g
            if g > 0:
                res, m = simulate_set(model, law, v, pc["run"], num, tol)
            else:  # the figures' own start (small perturbation) for a stable set
                res = runs.run_constant(
                    model, law, v, float(pc["run"]["duration"]), num, cfg["constant"]["perturbation"]
                )
                m = runs.response_measures(model, res, float(pc["run"]["discard"]), tol)
            tt = res["t"]
            ok = (
                m["rms_pad"] >= float(floor["pad"])
                and g > 0
                and not wheel_locked(res, float(pc["run"]["discard"]), float(pc["run"]["skid_fraction"]))
            )
            sus[it, iv] = int(ok)
            for k in MEASURES:
                mv[k][it, iv] = m[k]
            rows["pad_acceleration"].append(res["f"][:, 1])
            rows["pad_velocity"].append(res["y"][:, 1])
            rows["sliding_speed"].append(runs.sliding_speed(model, res["y"]))
            rows["disc_acceleration"].append(res["f"][:, 3])
            rows["wheel_acceleration"].append(res["f"][:, 4])
        for k in sig:
            data[k].append(np.stack(rows[k], axis=-1))
    dims = ("temperature", "time", "speed")
    units = {
        "pad_acceleration": "m s-2",
        "pad_velocity": "m s-1",
        "sliding_speed": "m s-1",
        "disc_acceleration": "rad s-2",
        "wheel_acceleration": "rad s-2",
    }
    ds = xr.Dataset(
        {k: (dims, np.stack(data[k]), {"units": units[k], "long_name": k.replace("_", " ")}) for k in sig},
        coords={
            "temperature": (
                "temperature",
                np.array(temps),
                {"units": "degC", "long_name": "Table 1 temperature"},
            ),
            "time": ("time", tt, {"units": "s", "long_name": "time"}),
            "speed": ("speed", np.array(speeds), {"units": "km/h", "long_name": "train speed"}),
        },
    )
    mu = {
        "rms_pad": "m s-2",
        "rms_disc": "rad s-2",
        "rms_wheel": "rad s-2",
        "slide_amplitude": "m s-1",
        "growth_rate": "s-1",
    }
    for k, v in mv.items():
        ds[k] = (
            ("temperature", "speed"),
            v,
            {"units": mu.get(k, "1"), "long_name": f"{k.replace('_', ' ')} (measured)"},
        )
    ds["sustained"] = (("temperature", "speed"), sus, {"units": "1", "long_name": "1: sustained vibration"})
    ds.attrs.update(
        {
            "reading": best["reading"],
            "sample": int(best["sample"]),
            "fig_claims_holding": int(best["fig_claims"]),
            "section5_claims_holding": int(best["section5_claims"]),
            "discard": float(pc["run"]["discard"]),
            "rms_floor_pad": float(floor["pad"]),
            "rms_floor_angular": float(floor["angular"]),
            **{f"param_{p}": float(v) for p, v in best["parameters"].items()},
        }
    )
    return ds


# ----------------------------------------------------------------- stage functions (one per rule)
def read_table1(path: str) -> pd.DataFrame:
    """``resources/paperA_table1.csv``; InputDataError naming the file and the missing column."""
    try:
        t = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise InputDataError(f"{path}: cannot read paper A Table 1 ({exc})") from exc
    missing = [c for c in ("temperature", "parameter", "value", "reading") if c not in t.columns]
    if missing:
        raise InputDataError(f"{path}: missing column(s) {missing}")
    return t


def open_readings(paths: list[str]) -> list[xr.Dataset]:
    """The per-reading datasets, in the order given."""
    out = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            out.append(ds.load())
    return out


def to_markdown(df: pd.DataFrame, best: dict[str, Any]) -> str:
    """The pooled rows of :func:`claim_fractions` and the chosen set, as markdown."""
    pooled = df[df["reading"] == "all"]
    lines = [
        "# Paper A sec. 4.2 and 5 claims over the plausible parameter space",
        "",
        "Fraction of the valid (reading x sample) cells in which the claim holds, Wilson interval;",
        "'no vibration': share with no sustained vibration in the claim's quantity",
        "(docs/plausible-space.md).",
        "",
        "| id | claim | n | fraction | interval | verdict | no vibration | among sets vibrating at both "
        "temperatures (chance 50 %) | drivers (Spearman rho) | by factor level |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in pooled.iterrows():
        both = ""
        if np.isfinite(r.get("both_vibrating", np.nan)):
            both = f"{int(r['both_vibrating'])} sets"
            if r["both_vibrating"] > 0:
                both += f": {100 * r['fraction_both']:.1f} % (p = {r['p_null']:.2g})"
        lines.append(
            f"| {r['id']} | {r['claim']} | {r['n']} | {100 * r['fraction']:.1f} % | "
            f"[{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}] % | {r['verdict']} | "
            f"{100 * r['no_vibration']:.1f} % | {both} | {r['drivers']} | {r['factors']} |"
        )
    lines += [
        "",
        f"Figs 12-15 are drawn with reading `{best['reading']}`, sample {best['sample']}: "
        f"{best['fig_claims']} claims of Figs 12-15 and {best['section5_claims']} of section 5 hold there.",
        "",
    ]
    return "\n".join(lines)
