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

import numpy as np

from brakefiv.diagnose.friction import FitResult, energy_state
from brakefiv.diagnose.series import Condition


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


@dataclass(frozen=True)
class Cause:
    """A cause of the vocabulary (base class; subclasses implement :meth:`signature`)."""

    name: str
    kind: str
    description: str
    separating_test: str

    def signature(
        self, conds: Mapping[float, Sequence[Condition]], base: Mapping[float, FitResult], cfg: Mapping
    ) -> dict:
        raise NotImplementedError


class ViscousFriction(Cause):
    """mu grows linearly with sliding speed: baseline residual rises with v at high speed."""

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
                    else:
                        drag_pts.append((float(np.mean(c.v[i, m])), float(np.mean(r)), temp))
        mean, z, n = across_run_z(slopes, ses)
        zd = float("nan")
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
            "z": zc,
            "runs": n,
            "testable": bool(zs),
        }


class ThermalFade(Cause):
    """mu drifts down at constant speed with the dissipated energy (or with disc temperature)."""

    def signature(self, conds, base, cfg):
        slopes, ses = [], []
        use_temp = all(c.disc_temperature is not None for cs in conds.values() for c in cs)
        for temp, cs in conds.items():
            fit = base[temp]
            for c in cs:
                if not use_temp and c.mode != "drag":
                    continue
                pred = fit.model.predict(fit.params, c)
                q = energy_state(c.power, c.dt, 1e12)
                for i in range(c.runs.size):
                    m = c.mask[i] & (c.t - c.t[0] >= cfg["drift_skip"])
                    if m.sum() < 5:
                        continue
                    if use_temp:
                        x = c.disc_temperature[i, m] - c.ambient_temperature
                        y = (c.mu[i, m] - pred[i, m]) / np.maximum(pred[i, m], 1e-6)
                    else:
                        x = q[i, m]
                        y = c.mu[i, m] / np.mean(c.mu[i, m])
                    s, e = _ols_slope(x, y)
                    slopes.append(s)
                    ses.append(e)
        mean, z, n = across_run_z(slopes, ses)
        return {
            "test": (
                "relative baseline residual against recorded disc temperature rise"
                if use_temp
                else "relative drift of mu at constant speed against dissipated energy (drag runs)"
            ),
            "slope": mean,
            "slope_se": float(abs(mean / z)) if np.isfinite(z) and z != 0 else float("nan"),
            "slope_units": "K-1" if use_temp else "kJ-1",
            "z": -z if np.isfinite(z) else z,
            "runs": n,
            "testable": n >= 2,
        }


class FrictionMemory(Cause):
    """mu lags the steady curve: the stops' mu-v curve lies off the steady (drag-run) level.

    A lag shifts the mu-v curve of a stop to mu(v) = S(v + tau |dv/dt|), below the steady
    value where the Stribeck slope is negative; drag runs at constant speed sit on the steady
    curve. The test fits the Stribeck law to the stops alone and measures how far every drag
    run lies from it, signed by the expected direction (-dS/dv), against run-to-run scatter.
    Thermal fade moves the stop curve in the same direction; it is told apart by the drift of
    mu at constant speed (its own signature), which memory does not produce.
    """

    def signature(self, conds, base, cfg):
        from brakefiv.diagnose.friction import FrictionModel, fit_friction, stribeck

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
            "test": "drag-run mu against the Stribeck curve of the stops alone, per unit of -dS/dv",
            "offset_per_slope_m_s": mean,
            "z": z,
            "runs": n,
            "testable": n >= 2,
        }


CAUSES: dict[str, Cause] = {
    c.name: c
    for c in (
        ViscousFriction(
            "viscous_friction",
            "friction",
            "mu gains a term linear in sliding speed, c_v v_r",
            "drag runs at two or more speeds above the Stribeck region",
        ),
        ThermalFade(
            "thermal_fade",
            "friction",
            "mu falls with disc temperature, which rises with the dissipated friction energy",
            "longer drag runs at constant speed (mu drifts with energy), or recording disc_temperature",
        ),
        FrictionMemory(
            "friction_memory",
            "friction",
            "mu relaxes to the steady Stribeck curve with a first-order lag of time constant tau",
            "stops at a second deceleration rate (normal force): the mu-v curve shifts by tau dv/dt",
        ),
    )
}
