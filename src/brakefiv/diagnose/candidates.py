"""One small object per cause of the fixed vocabulary: its signature test and its extension.

Each :class:`Cause` knows

* ``name``: the cause's name, shared with the virtual rig's effect catalogue
  (:mod:`brakefiv.rig.effects`);
* ``kind``: ``friction`` (shows in the friction curve, extension = extra term of the friction
  law), ``vibration`` (shows in spectra, extension = change of the vibration model) or
  ``artefact`` (a measurement artefact, extension = removal in preprocessing);
* ``signature(...)``: a model-free or baseline-residual test that returns a z-like statistic
  judged against run-to-run scatter, and a plain-language description;
* ``separating_test``: the extra test that tells the cause apart from its look-alikes.

The friction causes' extensions are the terms of :class:`brakefiv.diagnose.friction.FrictionModel`;
the spectral causes' are in :mod:`brakefiv.diagnose.spectral`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from brakefiv.diagnose.friction import FitResult, FrictionModel, energy_state, fit_friction, stribeck
from brakefiv.diagnose.heldout import paired_gain
from brakefiv.diagnose.series import Condition

__all__ = [
    "CAUSES",
    "Cause",
    "FrictionCause",
    "FrictionMemoryCause",
    "ThermalFadeCause",
    "ViscousFrictionCause",
    "across_run_z",
    "friction_gain",
    "judge",
    "stop_shifts",
]


def _ols_slope(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Slope of y on x and its standard error (white-noise OLS)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if x.size < 3 or np.ptp(x) == 0:
        return float("nan"), float("nan")
    xc = x - x.mean()
    slope = float(np.sum(xc * (y - y.mean())) / np.sum(xc**2))
    res = y - y.mean() - slope * xc
    se = float(np.sqrt(np.sum(res**2) / (x.size - 2) / np.sum(xc**2)))
    return slope, se


def across_run_z(slopes: Sequence[float], ses: Sequence[float]) -> tuple[float, float, int]:
    """Combine per-run values with their within-run errors: (weighted mean, z, n).

    The mean is weighted by inverse within-run variance; its standard error is the larger of
    the within-run one (1 / sqrt(sum w)) and the weighted across-run scatter, so that neither
    run-to-run variation nor window noise alone can make a value look significant.
    """
    pairs = [(x, y) for x, y in zip(slopes, ses, strict=True) if np.isfinite(x) and np.isfinite(y) and y > 0]
    if not pairs:
        return float("nan"), float("nan"), 0
    s = np.array([p[0] for p in pairs])
    w = 1.0 / np.array([p[1] for p in pairs]) ** 2
    mean = float(np.sum(w * s) / np.sum(w))
    se_within = float(1.0 / np.sqrt(np.sum(w)))
    se_across = (
        float(np.sqrt(np.sum(w * (s - mean) ** 2) / ((s.size - 1) * np.sum(w)))) if s.size >= 3 else 0.0
    )
    se = max(se_within, se_across, 1e-300)
    return mean, mean / se, int(s.size)


def _test(name: str, role: str, z: float, what: str, value: float = float("nan")) -> dict:
    """One test of a cause: ``role`` direct (isolates the cause) or indirect.

    ``value`` is the test's statistic and ``z`` = value / its standard error; which sign
    supports the cause is measured on the campaign's own programme (:func:`judge`).
    """
    z = float(z)
    return {
        "name": name,
        "role": role,
        "z": z,
        "value": float(value),
        "testable": bool(np.isfinite(z)),
        "measures": what,
    }


def judge(sig: Mapping, cfg: Mapping, response: Mapping[str, float] | None = None) -> dict:
    """Verdict of a cause's tests: the direct test must agree and no test may contradict.

    ``response`` maps a test's name to its response per unit of the cause's parameter on this
    campaign's programme (:func:`brakefiv.diagnose.analysis.detectability`): its sign is the
    direction the cause moves the test, so z is read as ``sign(response) z`` (z > 0 supports the
    cause). The direct test agrees when it is testable, responds to the cause (|response| >=
    ``min_response``) and reaches ``signature_z``; any test contradicts when it lies at or
    beyond ``contradiction_z`` standard errors the other way. Tests are judged one by one: a
    combined statistic never averages a contradiction away.

    Returns ``{"passed", "direct", "direct_z", "direct_testable", "contradicted_by", "verdict",
    "z_oriented"}``.
    """
    tests = sig.get("tests", [])
    response = response or {}
    oriented = {}
    for t in tests:
        k = response.get(t["name"], 1.0)
        oriented[t["name"]] = float(np.sign(k) * t["z"]) if np.isfinite(k) and k != 0 else float("nan")
    direct = next((t for t in tests if t["role"] == "direct"), None)
    responsive = True
    if direct is not None:
        k = response.get(direct["name"], 1.0)
        responsive = bool(np.isfinite(k) and abs(k) >= cfg["min_response"])
    contra = [
        t["name"]
        for t in tests
        if t["testable"]
        and np.isfinite(oriented[t["name"]])
        and oriented[t["name"]] <= -cfg["contradiction_z"]
    ]
    testable = bool(direct is not None and direct["testable"] and responsive)
    dz = oriented.get(direct["name"], float("nan")) if direct is not None else float("nan")
    d_ok = bool(testable and dz >= cfg["signature_z"])
    if contra:
        verdict = "contradicted by " + ", ".join(contra)
    elif direct is None or not direct["testable"]:
        verdict = "direct test not possible with these runs"
    elif not responsive:
        verdict = "direct test does not respond to the cause with this programme"
    elif not d_ok:
        verdict = "direct test not significant"
    else:
        verdict = "direct test agrees, no test contradicts"
    return {
        "passed": bool(d_ok and not contra),
        "direct": None if direct is None else direct["name"],
        "direct_z": dz,
        "direct_testable": testable,
        "contradicted_by": contra,
        "verdict": verdict,
        "z_oriented": oriented,
    }


@dataclass(frozen=True)
class Cause:
    """A cause of the vocabulary (base class).

    Subclasses implement :meth:`signature` (its tests), :meth:`extend` (the baseline model
    extended by the cause), :meth:`gain` (the held-out gain of the extension) and
    :meth:`finding` (the ``findings`` entry when the cause is named). The registry of all
    causes is :data:`brakefiv.diagnose.registry.REGISTRY`.
    """

    name: str
    kind: str
    description: str
    separating_test: str

    def signature(self, *args: Any, **kwargs: Any) -> dict:
        """The cause's tests (``tests``: one direct, any indirect) and their statistics."""
        raise NotImplementedError

    def extend(self, *args: Any, **kwargs: Any) -> Any:
        """The baseline model extended by this cause."""
        raise NotImplementedError

    def gain(self, *args: Any, **kwargs: Any) -> dict:
        """Held-out gain of the extension over the baseline (``paired_gain`` record)."""
        raise NotImplementedError

    def finding(self, *args: Any, **kwargs: Any) -> dict:
        """The ``findings`` entry of the named cause."""
        raise NotImplementedError


#: the metric of the friction causes' held-out gain
METRIC = "RMS error of mu(t) on held-out runs (stops and drags), 1"


def friction_metric(cfg: Mapping) -> str:
    """Name of the held-out mu(t) metric (level-adjusted or not)."""
    if cfg["level_adjusted"]:
        return METRIC.replace("RMS error of mu(t)", "RMS error of mu(t), each run's level matched,")
    return METRIC


def friction_gain(base_err: Sequence[Mapping], ext_err: Sequence[Mapping], cfg: Mapping, key: str) -> dict:
    """Paired held-out gain of per-run mu(t) errors, resampled within condition and force.

    Parameters
    ----------
    base_err, ext_err : sequence of mapping
        Per held-out run: ``temperature`` [degC], ``condition``, ``run``, ``mse`` [1],
        ``nominal_force`` [N] (from :meth:`FitResult.run_errors`), of the reference and the
        extended model.
    cfg : mapping
        The ``diagnose`` config section (bootstrap, seed, thresholds).
    key : str
        Label of the comparison (seeds the bootstrap).

    Returns
    -------
    dict
        The :func:`brakefiv.diagnose.heldout.paired_gain` record (relative reduction [1] ...).
    """
    b = {(e["temperature"], e["condition"], e["run"]): e["mse"] for e in base_err}
    x = {(e["temperature"], e["condition"], e["run"]): e["mse"] for e in ext_err}
    force = {(e["temperature"], e["condition"], e["run"]): e["nominal_force"] for e in base_err}
    keys = sorted(set(b) & set(x))
    return paired_gain(
        [b[k] for k in keys],
        [x[k] for k in keys],
        friction_metric(cfg),
        n_boot=cfg["bootstrap"],
        seed=cfg["seed"],
        key=key,
        min_relative_reduction=cfg["min_relative_reduction"],
        confidence=cfg["confidence"],
        # resample within every condition and clamp force: each resample keeps the design
        strata=[f"{k[0]:g}/{k[1]}/{force[k]:g}" for k in keys],
    )


class FrictionCause(Cause):
    """A friction-law cause: its extension is a term of :class:`FrictionModel` of its name."""

    #: the parameters of the term, estimated when the cause is named
    estimate_keys: tuple[str, ...] = ()
    #: causes that produce the same indirect pattern (see ``analysis._eliminated``)
    lookalikes: tuple[str, ...] = ()

    def extend(self, model: FrictionModel) -> FrictionModel:
        """``model`` with this cause's term added."""
        return FrictionModel(model.terms | {self.name}, use_disc_temperature=model.use_disc_temperature)

    def gain(
        self, ref_err: Sequence[Mapping], ext_err: Sequence[Mapping], cfg: Mapping, key: str = ""
    ) -> dict:
        """Held-out gain of the extended model's errors over the reference's (:func:`friction_gain`)."""
        return friction_gain(ref_err, ext_err, cfg, key or self.name)

    def estimate(self, fits: Mapping[float, FitResult]) -> tuple[dict, dict]:
        """(estimate, per-temperature values): the mean over temperatures (geometric for times)."""
        per_t: dict[str, dict[str, float]] = {}
        for temp, f in fits.items():
            per_t[f"{temp:g}"] = {k: f.params[k] for k in self.estimate_keys if k in f.params}
            per_t[f"{temp:g}"].update(
                {f"{k}_stderr": f.stderr[k] for k in self.estimate_keys if k in f.stderr}
            )
        est = {}
        for k in self.estimate_keys:
            vals = [f.params[k] for f in fits.values() if k in f.params]
            if vals:
                est[k] = float(np.exp(np.mean(np.log(vals)))) if k.startswith("tau") else float(np.mean(vals))
        return est, per_t

    def finding(self, fits: Mapping[float, FitResult], gain: Mapping, evidence: Mapping) -> dict:
        """The ``findings`` entry: estimate from ``fits``, the gain alone, the evidence."""
        est, per_t = self.estimate(fits)
        g = {k: gain[k] for k in ("metric", "baseline", "extended", "relative_reduction")}
        g.update({k: v for k, v in gain.items() if k not in g})
        ev = {**evidence, "estimate_per_temperature": per_t, "extension": self.description}
        return {"cause": self.name, "ambient_temperature": None, "estimate": est, "gain": g, "evidence": ev}


class ViscousFrictionCause(FrictionCause):
    """mu grows linearly with sliding speed: baseline residual rises with v at high speed."""

    estimate_keys = ("c_v",)
    #: causes that also make the stops' residual rise with speed (the indirect test)
    lookalikes = ("thermal_fade", "friction_memory")

    def signature(self, conds, base, cfg):
        slopes, ses = [], []
        drag_pts: list[tuple[float, float, float]] = []
        for temp, cs in conds.items():
            fit = base[temp]
            for c in cs:
                pred = fit.model.predict(fit.params, c)
                for i in range(c.runs.size):
                    m = c.mask[i]
                    if m.sum() < 5:
                        continue
                    r = c.mu[i, m] - pred[i, m]
                    if c.mode == "stop":
                        hi = c.v[i, m] > cfg["kinetic_speed_factor"] / max(fit.params["alpha"], 1e-3)
                        if hi.sum() >= 5:
                            s, e = _ols_slope(c.v[i, m][hi], r[hi])
                            slopes.append(s)
                            ses.append(e)
        for temp, cs in conds.items():
            # drag levels against the steady curve the stops imply (a Stribeck law fitted to the
            # stops alone): the drags are then out of sample, and no refit absorbs their levels
            stops = [c for c in cs if c.mode == "stop"]
            drags = [c for c in cs if c.mode == "drag"]
            if not stops or not drags:
                continue
            # (the model passed in: the baseline, or the model of other causes)
            fs = fit_friction(base[temp].model, stops, base[temp].params)
            for c in drags:
                pred = fs.model.predict(fs.params, c)
                for i in range(c.runs.size):
                    m = c.mask[i]
                    if m.sum() < 5:
                        continue
                    drag_pts.append(
                        (float(np.mean(c.v[i, m])), float(np.mean(c.mu[i, m] - pred[i, m])), temp)
                    )
        mean, z, n = across_run_z(slopes, ses)
        zd, sd, ed = float("nan"), float("nan"), float("nan")
        if len({round(p[0], 6) for p in drag_pts}) >= 2 and len(drag_pts) >= 3:
            x = np.array([p[0] for p in drag_pts])
            y = np.array([p[1] for p in drag_pts])
            sd, ed = _ols_slope(x, y)
            zd = sd / ed if ed > 0 else float("nan")
        zs = [x for x in (z, zd) if np.isfinite(x)]
        zc = float(np.sum(zs) / np.sqrt(len(zs))) if zs else float("nan")
        return {
            "test": "baseline residual against sliding speed (stops above the Stribeck region; drag levels)",
            "residual_slope_per_m_s": mean,
            "z_stops": z,
            "z_drag_levels": zd,
            "drag_level_slope": sd,
            "drag_level_slope_se": ed,
            "z": zc,
            "runs": n,
            "testable": bool(zs),
            "tests": [
                _test(
                    "drag_levels", "direct", zd, "friction level of drags at different constant speeds", sd
                ),
                _test("stop_slope", "indirect", z, "residual slope against v_r within the stops", mean),
            ],
            "statistic": {"value": sd, "se": ed, "units": "s m-1", "parameter": "c_v"},
        }


class ThermalFadeCause(FrictionCause):
    """mu drifts down at constant speed with the dissipated energy (or with disc temperature).

    Only drag runs are tested: at constant speed the Stribeck curve cannot absorb a drift, while
    in a stop the disc temperature is a smooth function of the falling speed, which a Stribeck
    curve of other parameters largely absorbs. The regressor is the recorded disc temperature
    rise when the campaign has the channel, else the dissipated energy of the run (the drift of
    mu per kJ).
    """

    estimate_keys = ("gamma", "kappa", "tau_thermal")
    lookalikes: tuple[str, ...] = ()  # no indirect test: named by its direct test only

    def signature(self, conds, base, cfg):
        slopes, ses = [], []
        use_temp = all(c.disc_temperature is not None for cs in conds.values() for c in cs)
        for cs in conds.values():
            for c in cs:
                if c.mode != "drag":
                    continue
                q = None if use_temp else energy_state(c.power, c.dt, 1e12)
                for i in range(c.runs.size):
                    m = c.mask[i] & (c.t - c.t[0] >= cfg["drift_skip"])
                    if m.sum() < 5:
                        continue
                    x = c.disc_temperature[i, m] - c.ambient_temperature if use_temp else q[i, m]
                    y = c.mu[i, m] / np.mean(c.mu[i, m])
                    s, e = _ols_slope(x, y)
                    slopes.append(s)
                    ses.append(e)
        mean, z, n = across_run_z(slopes, ses)
        zf = -z if np.isfinite(z) else z
        se = float(abs(mean / z)) if np.isfinite(z) and z != 0 else float("nan")
        return {
            "test": (
                "relative drift of mu at constant speed against the recorded disc temperature rise "
                "(drag runs)"
                if use_temp
                else "relative drift of mu at constant speed against dissipated energy (drag runs)"
            ),
            "slope": mean,
            "slope_se": se,
            "slope_units": "K-1" if use_temp else "kJ-1",
            "z": zf,
            "runs": n,
            "testable": n >= 2,
            "tests": [
                _test(
                    "drift",
                    "direct",
                    zf if n >= 2 else float("nan"),
                    "drift of mu at constant speed with the disc temperature"
                    + (" (recorded channel)" if use_temp else " (dissipated energy)"),
                    -mean,
                )
            ],
            "statistic": {
                "value": -mean,
                "se": se,
                "units": "K-1" if use_temp else "kJ-1",
                "parameter": "gamma" if use_temp else "kappa",
            },
        }


def stop_shifts(conds: Mapping[float, Sequence[Condition]], base: Mapping[float, FitResult]) -> list[dict]:
    """Speed shift of every stop's mu-v curve against the baseline, and its deceleration rate.

    Each stop run's fitted windows are matched to the baseline curve displaced along v and
    scaled, mu = g S(v + shift) (least squares over g and ``shift``): ``g`` absorbs the run's
    friction level and ``shift`` [m s-1] is how far the run's curve lies along v from the
    baseline. The deceleration ``rate`` [m s-2] is the run's mean -dv_r/dt over the same
    windows.
    """
    from scipy.optimize import least_squares

    out = []
    for temp, cs in conds.items():
        p = {k: base[temp].params[k] for k in ("mu_k", "mu_s", "alpha", "beta")}
        for c in cs:
            if c.mode != "stop":
                continue
            for i in range(c.runs.size):
                m = c.mask[i]
                if m.sum() < 10:
                    continue
                v, mu, t = c.v[i, m], c.mu[i, m], c.t[m]

                def resid(x: np.ndarray, v=v, mu=mu, p=p) -> np.ndarray:
                    return x[0] * stribeck(np.maximum(v + x[1], 0.0), **p) - mu

                sol = least_squares(resid, np.array([1.0, 0.0]), x_scale=np.array([0.1, 0.1]))
                s2 = 2.0 * float(sol.cost) / max(v.size - 2, 1)
                try:
                    cov = np.linalg.inv(sol.jac.T @ sol.jac) * s2
                    se = float(np.sqrt(max(cov[1, 1], 0.0)))
                except np.linalg.LinAlgError:
                    se = float("nan")
                out.append(
                    {
                        "temperature": temp,
                        "condition": c.name,
                        "run": int(c.runs[i]),
                        "rate": float((v[0] - v[-1]) / max(t[-1] - t[0], 1e-9)),
                        "shift": float(sol.x[1]),
                        "shift_se": se,
                        "level": float(sol.x[0]),
                    }
                )
    return out


class FrictionMemoryCause(FrictionCause):
    """mu lags the steady curve: a stop's mu-v curve shifts with its deceleration rate.

    A first-order lag of time constant tau gives, during a stop, mu(v) ~ S(v + tau |dv/dt|):
    the curve is displaced along v by tau times the deceleration rate. With stops at two or more
    deceleration rates (clamp forces) the test regresses each stop's speed shift against the
    baseline (:func:`stop_shifts`) on its deceleration rate across runs; the slope estimates tau
    and is judged against the across-run scatter of the shifts. Thermal fade does not produce
    this slope (a stop dissipates the same energy at any deceleration rate, so the disc is about
    as hot at the same speed), nor does viscous friction. With one deceleration rate the test
    falls back to the drag runs: their mu against the Stribeck curve of the stops alone, per
    unit of -dS/dv (a weaker test that thermal fade also passes).
    """

    estimate_keys = ("tau",)
    #: with one deceleration rate, fade also moves the drag runs off the stops' curve
    lookalikes = ("thermal_fade",)

    def signature(self, conds, base, cfg):
        rows = stop_shifts(conds, base)
        # temperatures whose stops span deceleration rates of at least memory_rate_ratio
        groups = {}
        for temp in conds:
            sub = [r for r in rows if r["temperature"] == temp]
            x = np.array([r["rate"] for r in sub])
            if len(sub) >= 4 and x.min() > 0 and x.max() / x.min() >= cfg["memory_rate_ratio"]:
                groups[temp] = sub
        if groups:
            rates = np.array([r["rate"] for sub in groups.values() for r in sub])
            zs, slopes, ses, n = [], [], [], 0
            for sub in groups.values():
                x = np.array([r["rate"] for r in sub])
                y = np.array([r["shift"] for r in sub])
                sl, se = _ols_slope(x, y)
                if np.isfinite(sl) and se > 0:
                    slopes.append(sl)
                    ses.append(se)
                    zs.append(sl / se)
                    n += len(sub)
            z = float(np.sum(zs) / np.sqrt(len(zs))) if zs else float("nan")
            tau_s = float(np.mean(slopes)) if slopes else float("nan")
            tau_se = float(np.sqrt(np.sum(np.square(ses))) / len(ses)) if ses else float("nan")
            return {
                "test": "speed shift of each stop's mu-v curve against its deceleration rate (slope = tau)",
                "tau_from_slope_s": tau_s,
                "tau_from_slope_se_s": tau_se,
                "deceleration_rates_m_s2": [float(rates.min()), float(rates.max())],
                "z": z,
                "runs": n,
                "testable": bool(zs),
                "deceleration_rates": True,
                "tests": [
                    _test(
                        "deceleration_shift",
                        "direct",
                        z,
                        "shift of the stops' mu-v curve with their deceleration rate",
                        tau_s,
                    )
                ],
                "statistic": {"value": tau_s, "se": tau_se, "units": "s", "parameter": "tau"},
            }
        sig = self._drag_offset(conds, base, cfg)
        sig["deceleration_rates"] = False
        sig["tests"] = [
            _test(
                "deceleration_shift",
                "direct",
                float("nan"),
                "shift of the stops' mu-v curve with their deceleration rate (needs stops at two "
                "or more deceleration rates)",
            ),
            _test(
                "drag_offset",
                "indirect",
                sig["z"],
                "drag-run mu against the stops' Stribeck curve",
                sig["offset_per_slope_m_s"],
            ),
        ]
        sig["statistic"] = {"value": float("nan"), "se": float("nan"), "units": "s", "parameter": "tau"}
        return sig

    def _drag_offset(self, conds, base, cfg):
        vals, ses = [], []
        for temp, cs in conds.items():
            stops = [c for c in cs if c.mode == "stop"]
            drags = [c for c in cs if c.mode == "drag"]
            if not stops or not drags:
                continue
            fs = fit_friction(FrictionModel(), stops, base[temp].params)
            p = fs.params
            for c in drags:
                pred = fs.model.predict(p, c)
                for i in range(c.runs.size):
                    m = c.mask[i]
                    if m.sum() < 5:
                        continue
                    v = float(np.mean(c.v[i, m]))
                    h = 1e-4
                    slope = (
                        stribeck(v + h, **{k: p[k] for k in ("mu_k", "mu_s", "alpha", "beta")})
                        - stribeck(v - h, **{k: p[k] for k in ("mu_k", "mu_s", "alpha", "beta")})
                    ) / (2 * h)
                    d = c.mu[i, m] - pred[i, m]
                    # matched filter: a lag offsets the steady level by ~ tau |dv/dt| (-dS/dv), so
                    # each run's offset is divided by -dS/dv (runs where the curve is flat weigh little)
                    x = -slope if abs(slope) > 1e-6 else 1e-6
                    vals.append(float(np.mean(d)) / x)
                    ses.append(float(np.std(d, ddof=1) / np.sqrt(m.sum())) / abs(x))
        mean, z, n = across_run_z(vals, ses)
        return {
            "test": "drag-run mu against the Stribeck curve of the stops alone, per unit of -dS/dv "
            "(one deceleration rate)",
            "offset_per_slope_m_s": mean,
            "z": z,
            "runs": n,
            "testable": n >= 2,
        }


CAUSES: dict[str, Cause] = {
    c.name: c
    for c in (
        ViscousFrictionCause(
            "viscous_friction",
            "friction",
            "mu gains a term linear in sliding speed, c_v v_r",
            "drag runs at two or more speeds above the Stribeck region",
        ),
        ThermalFadeCause(
            "thermal_fade",
            "friction",
            "mu falls with disc temperature, which rises with the dissipated friction energy",
            "longer drag runs at constant speed (mu drifts with energy), or recording disc_temperature",
        ),
        FrictionMemoryCause(
            "friction_memory",
            "friction",
            "mu relaxes to the steady Stribeck curve with a first-order lag of time constant tau",
            "stops at a second deceleration rate (normal force): the mu-v curve shifts by tau dv/dt",
        ),
    )
}
