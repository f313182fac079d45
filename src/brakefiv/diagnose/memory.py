"""Friction cause ``friction_memory``: mu lags the steady curve with a first-order lag.

Term (stage ``dynamic``): d mu / dt = (S(v) - mu) / tau, tau [s], starting on the steady curve
at the first window (exact discretisation, :func:`first_order_lag`).

Tests. A lag of time constant tau gives, during a stop, mu(v) ~ S(v + tau |dv/dt|): the curve is
displaced along v by tau times the deceleration rate.

* ``deceleration_shift`` (direct, stops at two or more deceleration rates spanning at least
  ``memory_rate_ratio``): each stop's speed shift against the baseline curve
  (:func:`stop_shifts`) regressed on its deceleration rate across runs; the slope estimates tau.
  Thermal fade does not produce the slope (a stop dissipates the same energy at any
  deceleration rate, so the disc is about as hot at the same speed), nor does viscous friction.
* ``drag_offset`` (indirect, one deceleration rate): the drag runs (not self-excited) against the
  curve of the stops alone, per unit of -dS/dv; thermal fade passes it too (its look-alike).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from brakefiv.diagnose.candidates import FrictionCause, Programme, across_run_z, make_test, ols_slope
from brakefiv.diagnose.friction import FitResult, Parameter, fit_friction
from brakefiv.diagnose.series import Condition, nan_as_zero

__all__ = ["MEMORY", "FrictionMemoryCause", "first_order_lag", "stop_shifts"]


def first_order_lag(s: np.ndarray, dt: float, tau: float) -> np.ndarray:
    """Exact first-order lag of ``s`` (run, t) with time constant tau [s], y(0) = s(0)."""
    from scipy.signal import lfilter

    s = nan_as_zero(s)
    a = 1.0 - np.exp(-dt / tau)
    zi = (1.0 - a) * s[..., :1]
    y, _ = lfilter([a], [1.0, -(1.0 - a)], s, axis=-1, zi=zi)
    return y


def stop_shifts(conds: Mapping[float, Sequence[Condition]], base: Mapping[float, FitResult]) -> list[dict]:
    """Speed shift of every stop's mu-v curve against the baseline law, and its deceleration rate.

    Each stop run's fitted windows are matched to the baseline curve displaced along v and
    scaled, mu = g S(v + shift) (least squares over g and ``shift``): ``g`` absorbs the run's
    friction level and ``shift`` [m s-1] is how far the run's curve lies along v from the
    baseline. The deceleration ``rate`` [m s-2] is the run's mean -dv_r/dt over the same
    windows.
    """
    from scipy.optimize import least_squares

    out = []
    for temp, cs in conds.items():
        fit = base[temp]
        for c in cs:
            if c.mode != "stop":
                continue
            for i in range(c.runs.size):
                m = c.mask[i]
                if m.sum() < 10:
                    continue
                v, mu, t = c.v[i, m], c.mu[i, m], c.t[m]

                def resid(x: np.ndarray, v=v, mu=mu, fit=fit) -> np.ndarray:
                    return x[0] * fit.model.steady_curve(fit.params, np.maximum(v + x[1], 0.0)) - mu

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
    """mu lags the steady curve: a stop's mu-v curve shifts with its deceleration rate."""

    stage = "dynamic"
    estimate_keys = ("tau",)
    #: with one deceleration rate, fade also moves the drag runs off the stops' curve
    lookalikes = ("thermal_fade",)
    free_levels = True
    probe = {"tau": 0.5}

    def parameters(self, use_disc_temperature: bool) -> dict[str, Parameter]:
        return {"tau": Parameter("tau", 1e-3, 30.0, True, "s", (0.05, 0.3, 1.5), neutral=1e-3)}

    def apply(self, s, params, cond: Condition, use_disc_temperature: bool) -> np.ndarray:
        return first_order_lag(s, cond.dt, params["tau"])

    def separating_tests(self, programme: Programme) -> list[str]:
        if programme.rate_ratio < programme.min_rate_ratio:
            return ["stops at a second deceleration rate (clamp force): the mu-v curve shifts by tau dv/dt"]
        return ["more stops at each deceleration rate, or a wider span of deceleration rates"]

    def signature(self, conds, base, cfg) -> dict:
        rows = stop_shifts(conds, base)
        # temperatures whose stops span deceleration rates of at least memory_rate_ratio
        groups = {}
        for temp in conds:
            sub = [r for r in rows if r["temperature"] == temp]
            x = np.array([r["rate"] for r in sub])
            if len(sub) >= 4 and x.min() > 0 and x.max() / x.min() >= cfg["memory_rate_ratio"]:
                groups[temp] = sub
        if groups:
            return self._shift_signature(groups)
        sig = self._drag_offset(conds, base, cfg)
        sig["deceleration_rates"] = False
        sig["tests"] = [
            make_test(
                "deceleration_shift",
                "direct",
                float("nan"),
                "shift of the stops' mu-v curve with their deceleration rate (needs stops at two "
                "or more deceleration rates)",
                reason="the stops have one deceleration rate",
            ),
            make_test(
                "drag_offset",
                "indirect",
                sig["z"],
                "drag-run mu against the stops' curve",
                sig["offset_per_slope_m_s"],
            ),
        ]
        sig["statistic"] = {"value": float("nan"), "se": float("nan"), "units": "s", "parameter": "tau"}
        return sig

    def _shift_signature(self, groups: Mapping[float, list[dict]]) -> dict:
        rates = np.array([r["rate"] for sub in groups.values() for r in sub])
        zs, slopes, ses, n = [], [], [], 0
        for sub in groups.values():
            x = np.array([r["rate"] for r in sub])
            y = np.array([r["shift"] for r in sub])
            sl, se = ols_slope(x, y)
            if np.isfinite(sl) and se > 0:
                slopes.append(sl)
                ses.append(se)
                zs.append(sl / se)
                n += len(sub)
        z = float(np.sum(zs) / np.sqrt(len(zs))) if zs else float("nan")
        tau_s = float(np.mean(slopes)) if slopes else float("nan")
        tau_se = float(np.sqrt(np.sum(np.square(ses))) / len(ses)) if ses else float("nan")
        used = {f"{t:g}": sorted({r["condition"] for r in sub}) for t, sub in groups.items()}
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
                make_test(
                    "deceleration_shift",
                    "direct",
                    z,
                    "shift of the stops' mu-v curve with their deceleration rate",
                    tau_s,
                    runs={"used": used},
                )
            ],
            "statistic": {"value": tau_s, "se": tau_se, "units": "s", "parameter": "tau"},
        }

    def _drag_offset(self, conds, base, cfg) -> dict:
        vals, ses = [], []
        for temp, cs in conds.items():
            stops = [c for c in cs if c.mode == "stop"]
            drags = [c for c in cs if c.mode == "drag"]
            if not stops or not drags:
                continue
            fs = fit_friction(base[temp].model.baseline(), stops, base[temp].params)
            p = fs.params
            for c in drags:
                pred = fs.model.predict(p, c)
                for i in range(c.runs.size):
                    m = c.mask[i]
                    if m.sum() < 5 or (c.self_excited is not None and c.self_excited[i]):
                        continue
                    v = float(np.mean(c.v[i, m]))
                    slope = float(fs.model.steady_slope(p, np.array([v]))[0])
                    d = c.mu[i, m] - pred[i, m]
                    # matched filter: a lag offsets the steady level by ~ tau |dv/dt| (-dS/dv), so
                    # each run's offset is divided by -dS/dv (runs where the curve is flat weigh little)
                    x = -slope if abs(slope) > 1e-6 else 1e-6
                    vals.append(float(np.mean(d)) / x)
                    ses.append(float(np.std(d, ddof=1) / np.sqrt(m.sum())) / abs(x))
        mean, z, n = across_run_z(vals, ses)
        return {
            "test": "drag-run mu against the baseline curve of the stops alone, per unit of -dS/dv "
            "(one deceleration rate)",
            "offset_per_slope_m_s": mean,
            "z": z,
            "runs": n,
            "testable": n >= 2,
        }


#: the cause object of the registry
MEMORY = FrictionMemoryCause(
    "friction_memory",
    "friction",
    "mu relaxes to the steady curve with a first-order lag of time constant tau",
    "stops at a second deceleration rate (normal force): the mu-v curve shifts by tau dv/dt",
)
