"""Friction cause ``viscous_friction``: mu gains a term linear in sliding speed, c_v v_r.

Term (stage ``steady``): S(v) + c_v v with c_v [s m-1]. Tests:

* ``drag_levels`` (direct): the friction level of drag runs at different constant speeds
  against the steady curve the stops imply (the baseline law fitted to the stops alone, so
  that the drags are out of sample and no refit absorbs their levels), regressed on the drag
  speed. Only the drags a steady-level test can use count
  (:func:`brakefiv.diagnose.runs.steady_drag_runs`): outside the Stribeck region of the
  baseline law, where the stops' fitted shape errs by less than the term (on the falling
  branch a wrong law family leaves its own residual), and not self-excited (a limit cycle
  moves a drag's mean friction). With fewer than two such speeds the test cannot run and
  says why.
* ``stop_slope`` (indirect): the slope of the baseline residual against v_r within each stop,
  above the Stribeck region. Thermal fade and friction memory also make it rise (a stop's cold
  start lies above its hot end; a lag keeps mu above the curve while it falls), hence their
  role as look-alikes.
"""

from __future__ import annotations

import numpy as np

from brakefiv.diagnose.candidates import FrictionCause, Programme, across_run_z, make_test, ols_slope
from brakefiv.diagnose.friction import Parameter, fit_friction
from brakefiv.diagnose.runs import steady_drag_runs, stribeck_region_end
from brakefiv.diagnose.series import Condition
from brakefiv.laws import FrictionLaw

__all__ = ["ViscousFrictionCause", "VISCOUS"]


class ViscousFrictionCause(FrictionCause):
    """mu grows linearly with sliding speed: the drag levels rise with speed above the Stribeck region."""

    stage = "steady"
    estimate_keys = ("c_v",)
    #: causes that also make the stops' residual rise with speed (the indirect test)
    lookalikes = ("thermal_fade", "friction_memory")
    probe = {"c_v": 0.02}

    def parameters(self, use_disc_temperature: bool) -> dict[str, Parameter]:
        return {"c_v": Parameter("c_v", -0.2, 0.2, False, "s m-1", (0.0,))}

    def apply(self, s, params, cond: Condition, use_disc_temperature: bool) -> np.ndarray:
        return s + params["c_v"] * cond.v_filled

    def in_baseline(self, law: FrictionLaw) -> str | None:
        visc = [p.name for p in law.params if p.kind == "viscous"]
        if visc:
            return f"the baseline law {law.name!r} has a viscous term ({', '.join(visc)})"
        return None

    def separating_tests(self, programme: Programme) -> list[str]:
        short = [t for t in programme.temperatures if len(programme.steady_drag_speeds.get(t, ())) < 2]
        if short:
            ends = [programme.region_end_km_h[t] for t in short if t in programme.region_end_km_h]
            above = f" (above {max(ends):.0f} km/h)" if ends else ""
            return [
                f"drag runs at two or more speeds above the Stribeck region{above}, free of stick-slip "
                f"(at {', '.join(f'{t:g}' for t in short)} degC the campaign has "
                f"{min(len(programme.steady_drag_speeds.get(t, ())) for t in short)})"
            ]
        return ["more drag runs at the speeds above the Stribeck region, or a wider span of drag speeds"]

    def beyond_shape(self, fits, conds, heldout_rms: float) -> dict:
        """Does the fitted curve rise with speed within the measured speeds?

        Viscous friction is friction that rises with sliding speed. A fitted c_v v that only
        bends the falling branch (the curve still falls, or rises by less than the extended
        model's own held-out RMS error, at every measured speed) is a reshaped branch, which a
        wrong law family leaves too (c_v up to 0.035 s m-1 with a rise below 0.002 on the second
        generator's fade and null campaigns). Per temperature: the rise of the fitted steady
        curve from its minimum beyond its peak to the fastest stop speed.
        """
        rises = {}
        for temp, f in fits.items():
            vs = [c.v[c.mask] for c in conds[temp] if c.mode == "stop" and c.mask.any()]
            if not vs:
                continue
            v_all = np.concatenate(vs)
            v = np.geomspace(max(float(v_all.min()), 1e-3), float(v_all.max()), 400)
            s = f.model.steady_curve(f.params, v) + f.params.get("c_v", 0.0) * v
            ip = int(np.argmax(s))
            rises[f"{temp:g}"] = float(s[-1] - s[ip:].min())
        ok = bool(rises) and all(r >= heldout_rms for r in rises.values())
        text = ", ".join(f"{r:.3g} at {t} degC" for t, r in rises.items())
        return {
            "eliminated": ok,
            "by": f"the fitted curve rises with speed by {text} (resolved above {heldout_rms:.3g}, "
            "the extended model's held-out RMS error)",
            "rise": rises,
        }

    def _stop_slopes(self, conds, base, cfg) -> tuple[list[float], list[float]]:
        slopes, ses = [], []
        for temp, cs in conds.items():
            fit = base[temp]
            stops = [c for c in cs if c.mode == "stop"]
            if not stops:
                continue
            vs = np.concatenate([c.v[c.mask] for c in stops])
            if not vs.size:
                continue
            v_end = stribeck_region_end(
                fit.model, fit.params, float(vs.min()), float(vs.max()), cfg["kinetic_speed_factor"]
            )
            for c in stops:
                pred = fit.model.predict(fit.params, c)
                for i in range(c.runs.size):
                    m = c.mask[i]
                    if m.sum() < 5:
                        continue
                    r = c.mu[i, m] - pred[i, m]
                    hi = c.v[i, m] > v_end
                    if hi.sum() >= 5:
                        s, e = ols_slope(c.v[i, m][hi], r[hi])
                        slopes.append(s)
                        ses.append(e)
        return slopes, ses

    def _drag_points(self, conds, base, cfg) -> tuple[list[tuple[float, float, str]], dict]:
        """(mean v_r, mean residual against the stops' curve, condition) of every usable drag run."""
        pts: list[tuple[float, float, str]] = []
        runs: dict = {}
        for temp, cs in conds.items():
            stops = [c for c in cs if c.mode == "stop"]
            drags = [c for c in cs if c.mode == "drag"]
            if not stops or not drags:
                continue
            # the steady curve the stops imply (the model passed in: the baseline, or the model
            # of other causes), fitted to the stops alone
            fs = fit_friction(base[temp].model, stops, base[temp].params)
            use, rec = steady_drag_runs(cs, fs.model, fs.params, cfg)
            runs[f"{temp:g}"] = rec
            for c in drags:
                pred = fs.model.predict(fs.params, c)
                for i in range(c.runs.size):
                    m = c.mask[i]
                    if m.sum() < 5 or not use[c.name][i]:
                        continue
                    pts.append(
                        (
                            float(np.mean(c.v[i, m])),
                            float(np.mean(c.mu[i, m] - pred[i, m])),
                            f"{temp:g}/{c.name}",
                        )
                    )
        return pts, runs

    def signature(self, conds, base, cfg) -> dict:
        slopes, ses = self._stop_slopes(conds, base, cfg)
        pts, runs = self._drag_points(conds, base, cfg)
        mean, z, n = across_run_z(slopes, ses)
        zd, sd, ed = float("nan"), float("nan"), float("nan")
        # a slope needs two drag speeds within a temperature (the residuals are against that
        # temperature's own curve); temperatures with one usable speed do not enter
        per_t: dict[str, set[str]] = {}
        for p in pts:
            t, name = p[2].split("/", 1)
            per_t.setdefault(t, set()).add(name)
        pts = [p for p in pts if len(per_t[p[2].split("/", 1)[0]]) >= 2]
        speeds = {p[2] for p in pts}
        reason = None
        if len(speeds) >= 2 and len(pts) >= 3:
            x = np.array([p[0] for p in pts])
            y = np.array([p[1] for p in pts])
            sd, ed = ols_slope(x, y)
            zd = sd / ed if ed > 0 else float("nan")
        else:
            reason = (
                "no temperature has drags at two speeds outside the Stribeck region and free of "
                "self-excitation"
            )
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
                make_test(
                    "drag_levels",
                    "direct",
                    zd,
                    "friction level of drags at different constant speeds (outside the Stribeck region, "
                    "not self-excited)",
                    sd,
                    runs=runs,
                    reason=reason,
                ),
                make_test("stop_slope", "indirect", z, "residual slope against v_r within the stops", mean),
            ],
            "statistic": {"value": sd, "se": ed, "units": "s m-1", "parameter": "c_v"},
        }


def _make() -> ViscousFrictionCause:
    return ViscousFrictionCause(
        "viscous_friction",
        "friction",
        "mu gains a term linear in sliding speed, c_v v_r",
        "drag runs at two or more speeds above the Stribeck region",
    )


#: the cause object of the registry
VISCOUS = _make()
