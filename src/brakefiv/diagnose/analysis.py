"""Steps 2-7 of the diagnosis for the friction-law causes: fits, tests, detection limits, naming.

Procedure (documented in ``docs/diagnosis.md``):

1. Refit the baseline law per temperature on the fit runs, starting from the identified law of
   the identification stage (any law of :data:`brakefiv.laws.LAWS`).
2. For every friction cause of the registry: fit baseline + its term on the fit runs, measure
   the error of mu(t) on the held-out runs of all temperatures (paired with the baseline) and
   run its tests (each on the runs it can use).
3. Measure how every test responds to every cause on this campaign's own programme (a probe),
   the detection limits (the strongest test, the held-out gain included) and whether each
   cause's own fitted extension predicts what its direct test measures.
4. Name causes (:mod:`brakefiv.diagnose.naming`): by their direct test, or by elimination of
   every rival that could produce their signature; report the rest as look-alikes or as
   "one of {...}" with the experiment the campaign lacks.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace

import numpy as np

from brakefiv.diagnose.candidates import FrictionCause, Programme, judge
from brakefiv.diagnose.friction import (
    ExtendedLaw,
    FitResult,
    FrictionTerm,
    fit_friction,
    level_scatter_estimate,
)
from brakefiv.diagnose.naming import name_causes
from brakefiv.diagnose.registry import FRICTION_REGISTRY
from brakefiv.diagnose.runs import mark_self_excited, steady_drag_runs
from brakefiv.diagnose.series import Condition
from brakefiv.diagnose.shape import ShapeTerm
from brakefiv.laws import Friction

__all__ = ["FitCache", "detectability", "diagnose_friction"]


class FitCache:
    """Fits of the baseline law plus any set of terms, per temperature, and their held-out errors.

    ``baselines``: the baseline law with its start values per temperature (None: the law's
    data-derived starts, law ``stribeck``); ``terms``: the terms by name (the registry's friction
    causes and the diagnosis' own rivals). Fits of the same set of terms and level treatment are
    made once.
    """

    def __init__(
        self,
        conds: Mapping[float, Sequence[Condition]],
        baselines: Mapping[float, Friction | None],
        terms: Mapping[str, FrictionTerm],
        use_temp: bool,
        cfg: Mapping,
    ) -> None:
        self.conds = conds
        self.terms = dict(terms)
        self.use_temp = use_temp
        self.cfg = cfg
        self.models = {
            t: ExtendedLaw(b.law if b is not None else ExtendedLaw().law, (), use_temp)
            for t, b in baselines.items()
        }
        self._starts: dict[float, dict[str, float] | None] = {
            t: (b.as_dict() if b is not None else None) for t, b in baselines.items()
        }
        self._cache: dict[tuple, tuple[dict[float, FitResult], list[dict]]] = {}
        self.base, self.base_err = self.get((), False)
        # every later fit starts from the refitted baseline
        self._starts = {t: dict(self.base[t].params) for t in conds}

    def free_levels(self, names: Iterable[str]) -> bool:
        """Whether a comparison involving ``names`` treats the run levels as a random effect.

        Terms whose evidence is the shape of each run's mu(t) (friction memory, thermal fade:
        ``free_levels``) do, with ``level_adjusted``: a chance level difference between groups
        of runs otherwise biases them (memory's tau 1.36 s fitted for a truth of 0.87 s). Viscous
        friction keeps the levels fixed: its evidence is the level of the drag runs against
        speed. Both sides of a comparison are fitted the same way.
        """
        return bool(self.cfg["level_adjusted"]) and any(
            getattr(self.terms[n], "free_levels", False) for n in names
        )

    def errors(self, fits: Mapping[float, FitResult]) -> list[dict]:
        """Held-out errors (level-adjusted with ``level_adjusted``) of ``fits``, all temperatures."""
        out = []
        for temp, cs in self.conds.items():
            for e in fits[temp].run_errors(cs, heldout=True, level_adjusted=self.cfg["level_adjusted"]):
                out.append({**e, "temperature": temp})
        return out

    def get(self, names: Iterable[str], free: bool) -> tuple[dict[float, FitResult], list[dict]]:
        """Fits and held-out errors of baseline + the terms ``names`` (cached)."""
        key = (tuple(sorted(set(names))), bool(free))
        if key not in self._cache:
            # nested: warm starts from the fitted models with one term fewer (that term neutral)
            subsets = (
                [self.get([n for n in key[0] if n != x], free)[0] for x in key[0]] if len(key[0]) > 1 else []
            )
            out = {}
            for temp, cs in self.conds.items():
                model = self.models[temp].with_terms([self.terms[n] for n in key[0]])
                scatter = level_scatter_estimate(cs, self.cfg["level_scatter_floor"]) if free else None
                warm = [f[temp].params for f in subsets]
                out[temp] = fit_friction(model, cs, self._starts[temp], level_scatter=scatter, warm=warm)
            self._cache[key] = (out, self.errors(out))
        return self._cache[key]

    def pair(self, ref: Iterable[str], ext: Iterable[str]) -> tuple[list[dict], list[dict]]:
        """Held-out errors of the reference and the extended set, fitted the same way."""
        ref, ext = tuple(ref), tuple(ext)
        free = self.free_levels((*ref, *ext))
        return self.get(ref, free)[1], self.get(ext, free)[1]


def _probe_conditions(model: ExtendedLaw, params: Mapping, cs: Sequence[Condition]) -> list[Condition]:
    """The conditions with mu replaced by the noise-free prediction of ``model``."""
    return [replace(c, mu=np.where(c.mask, model.predict(dict(params), c), np.nan)) for c in cs]


def _probe(
    cause: FrictionCause,
    par: str,
    value: float,
    conds: Mapping[float, Sequence[Condition]],
    base,
    use_temp: bool,
) -> tuple[dict, dict]:
    """The campaign's runs as the baseline predicts them plus ``cause`` at ``par`` = ``value``
    (noise free), and the baseline refitted to them: (probe conditions, probe baseline fits)."""
    probe_conds, probe_base = {}, {}
    for temp, cs in conds.items():
        model = base[temp].model.baseline().with_terms([cause])
        params = {**base[temp].params, **cause.probe_params(par, value, use_temp)}
        probe_conds[temp] = _probe_conditions(model, params, cs)
        probe_base[temp] = fit_friction(base[temp].model.baseline(), probe_conds[temp], base[temp].params)
    return probe_conds, probe_base


def _gain_limit(cause, par, value, probe_conds, probe_base, gain: Mapping, cfg: Mapping) -> dict:
    """Smallest effect whose extension would reach a significant held-out gain here.

    On the noise-free probe the baseline's held-out (level-adjusted) RMS error is k p (the
    cause's signal per unit of its parameter p on the held-out runs); on the campaign's own runs
    the extension leaves the error e0 (its held-out error). The relative reduction at size p is
    then r(p) = 1 - e0 / sqrt(e0^2 + (k p)^2); significant needs r >= r* = max(
    ``min_relative_reduction``, 1.96 x the bootstrap std of the measured reduction), so the
    limit is p* = (e0 / k) sqrt(1 / (1 - r*)^2 - 1).
    """
    errs = []
    for temp, cs in probe_conds.items():
        errs += [e["mse"] for e in probe_base[temp].run_errors(cs, True, cfg["level_adjusted"])]
    k = float(np.sqrt(np.mean(errs))) / value if errs else float("nan")
    e0 = float(gain.get("extended", float("nan")))
    sd = float(gain.get("relative_reduction_std", float("nan")))
    r_star = max(cfg["min_relative_reduction"], 1.96 * sd if np.isfinite(sd) else 0.0)
    lim = float("nan")
    if np.isfinite(k) and k > 0 and np.isfinite(e0) and r_star < 1:
        lim = float(e0 / k * np.sqrt(1.0 / (1.0 - r_star) ** 2 - 1.0))
    return {"limit": lim, "signal_per_unit": k, "heldout_error": e0, "relative_reduction_needed": r_star}


def detectability(
    name: str,
    conds: Mapping[float, Sequence[Condition]],
    base: Mapping[float, FitResult],
    sig: Mapping,
    use_temp: bool,
    cfg: Mapping,
    gain: Mapping | None = None,
) -> dict:
    """Smallest effect of cause ``name`` this campaign can detect, by its strongest test.

    Every test's statistic has a standard error measured on the campaign's own runs (run-to-run
    scatter, number of runs). Its response to the cause is measured on the campaign's own test
    programme: the baseline prediction of every run plus the cause at the probe magnitude
    (``detectability_probe``, else the cause's own ``probe``), noise free, the baseline
    refitted to it and every test rerun; the response per unit of the parameter is
    k = statistic / probe, and that test's limit is ``signature_z`` x se / |k| (a test whose
    |k| is below ``min_response`` has none). The held-out gain has a limit too
    (:func:`_gain_limit`). The cause's ``limit`` is the smallest of them (``limit_test`` says
    which); ``direct_limit`` is that of its direct test.

    Returns ``parameter``, ``units``, ``limit``, ``limit_test``, ``limits`` (per test),
    ``direct_limit``, ``statistic_se``, ``response_per_unit``, ``test_response_per_unit``,
    ``probe``, ``test`` and ``reason`` (why the direct test has no limit), and ``response``
    (per test, for :func:`~brakefiv.diagnose.candidates.judge`).
    """
    cause = FRICTION_REGISTRY[name]
    st = sig.get("statistic", {})
    par = st.get("parameter")
    value = {**cause.probe, **cfg.get("detectability_probe", {})}.get(par)
    direct = next((t for t in sig.get("tests", []) if t["role"] == "direct"), None)
    se = st.get("se", float("nan"))
    out = {
        "parameter": par,
        "units": st.get("units"),
        "limit": float("nan"),
        "limit_test": None,
        "limits": {},
        "direct_limit": float("nan"),
        "statistic_se": se,
        "response_per_unit": float("nan"),
        "probe": value,
        "test": None if direct is None else direct["measures"],
        "response": {},
    }
    if par is None or value is None:
        out["reason"] = "the cause has no parameter to probe"
        return out
    probe_conds, probe_base = _probe(cause, par, value, conds, base, use_temp)
    psig = cause.signature(probe_conds, probe_base, cfg)
    pvals = {t["name"]: t["value"] for t in psig.get("tests", [])}
    out["response"] = {n: float(v / value) for n, v in pvals.items()}
    out["test_response_per_unit"] = dict(out["response"])
    for t in sig.get("tests", []):
        k = out["response"].get(t["name"], float("nan"))
        z = t["z"]
        t_se = abs(t["value"] / z) if np.isfinite(z) and z != 0 and np.isfinite(t["value"]) else float("nan")
        if t["name"] == (direct or {}).get("name"):
            t_se = se if np.isfinite(se) else t_se
            out["response_per_unit"] = float(k)
        if np.isfinite(k) and abs(k) >= cfg["min_response"] and np.isfinite(t_se) and t_se > 0:
            out["limits"][t["name"]] = float(cfg["signature_z"] * t_se / abs(k))
    if direct is not None and direct["name"] in out["limits"]:
        out["direct_limit"] = out["limits"][direct["name"]]
    elif direct is None or not direct["testable"] or not np.isfinite(se) or se <= 0:
        why = (direct or {}).get("reason")
        out["reason"] = "the direct test cannot be run with these runs" + (f": {why}" if why else "")
    else:
        out["reason"] = "the direct test does not respond to the cause with this programme"
    if gain is not None:
        gl = _gain_limit(cause, par, value, probe_conds, probe_base, gain, cfg)
        out["heldout_gain"] = gl
        if np.isfinite(gl["limit"]):
            out["limits"]["heldout_gain"] = gl["limit"]
    if out["limits"]:
        best = min(out["limits"], key=out["limits"].get)
        out["limit"], out["limit_test"] = out["limits"][best], best
    return out


def fitted_prediction_test(
    name: str,
    conds: Mapping[float, Sequence[Condition]],
    fits: Mapping[float, FitResult],
    sig: dict,
    detect: Mapping,
    cfg: Mapping,
) -> None:
    """Add the test ``fitted_prediction`` to a cause's signature: does the direct test show
    what the cause's own fitted extension predicts?

    The direct test is rerun on the noise-free prediction of the fitted extension (the
    baseline refitted to it, as for :func:`detectability`); its z there (``fitted_prediction_z``)
    is the test's *power* against the fitted effect. When that predicted signal reaches
    ``contradiction_z`` standard errors of the measured test (the power to veto) while the
    measured one does not reach ``signature_z``, and the measured one lies ``contradiction_z``
    or more below the prediction, the fitted extension is ruled out by the test that isolates
    it: z = (measured - predicted) / se, read in the direction of the cause.
    """
    cause = FRICTION_REGISTRY[name]
    st = sig.get("statistic", {})
    se = st.get("se", float("nan"))
    direct = next((t for t in sig.get("tests", []) if t["role"] == "direct"), None)
    z = float("nan")
    z_pred = float("nan")
    if direct is not None and direct["testable"] and np.isfinite(se) and se > 0:
        k = detect.get("response", {}).get(direct["name"], float("nan"))
        if np.isfinite(k) and abs(k) >= cfg["min_response"]:
            probe, probe_base = {}, {}
            for temp, cs in conds.items():
                probe[temp] = _probe_conditions(fits[temp].model, fits[temp].params, cs)
                probe_base[temp] = fit_friction(fits[temp].model.baseline(), probe[temp], fits[temp].params)
            psig = cause.signature(probe, probe_base, cfg)
            pv = psig.get("statistic", {}).get("value", float("nan"))
            if np.isfinite(pv):
                z_pred = float(np.sign(k) * pv / se)
                z_meas = float(np.sign(k) * direct["z"])
                # a ruling-out test: when the test has the power to veto (the predicted signal
                # reaches contradiction_z) and does not itself agree (a large effect measured a
                # little below a prediction of another law is no contradiction)
                if z_pred >= cfg["contradiction_z"] and z_meas < cfg["signature_z"]:
                    z = z_meas - z_pred
    sig["fitted_prediction_z"] = z_pred
    sig["tests"] = [t for t in sig["tests"] if t["name"] != "fitted_prediction"] + [
        {
            "name": "fitted_prediction",
            "role": "indirect",
            "z": z,
            "value": z,
            "testable": bool(np.isfinite(z)),
            "measures": "the direct test against the signal the cause's fitted extension predicts in it",
        }
    ]


def _none_gain(reason: str) -> dict:
    nan = float("nan")
    return {
        "metric": "n/a",
        "baseline": nan,
        "extended": nan,
        "relative_reduction": 0.0,
        "relative_reduction_ci": [nan, nan],
        "significant": False,
        "reason": reason,
    }


def programme(
    conds: Mapping[float, Sequence[Condition]], base: Mapping[float, FitResult], use_temp: bool, cfg: Mapping
) -> Programme:
    """What the campaign's test programme has (for the separating tests it lacks)."""
    ratio, drag, steady, dur, end = 1.0, {}, {}, 0.0, {}
    for temp, cs in conds.items():
        rates = []
        for c in cs:
            if c.mode == "stop":
                f = np.unique(c.nominal_force)
                rates.append(float(f.max() / f.min()) if f.size and f.min() > 0 else 1.0)
            else:
                dur = max(dur, float(np.nansum(c.mask, axis=1).max() * c.dt) if c.runs.size else 0.0)
        ratio = max([ratio, *rates])
        use, rec = steady_drag_runs(cs, base[temp].model, base[temp].params, cfg)
        drag[temp] = tuple(sorted(c.nominal_speed for c in cs if c.mode == "drag"))
        steady[temp] = tuple(sorted(c.nominal_speed for c in cs if c.mode == "drag" and use[c.name].any()))
        attrs = cs[0].ds.attrs
        if "friction_radius" in attrs and "wheel_radius" in attrs:
            ratio_r = float(attrs["wheel_radius"]) / float(attrs["friction_radius"])
            end[temp] = float(rec["stribeck_region_end_m_s"]) * 3.6 * ratio_r
    return Programme(tuple(conds), use_temp, ratio, drag, steady, dur, cfg["memory_rate_ratio"], end)


def _cause_entry(name: str, fc: FitCache, cfg: Mapping) -> tuple[dict, dict]:
    """A cause's row of the candidate table (alone against the baseline) and its fits."""
    cause = FRICTION_REGISTRY[name]
    free = fc.free_levels((name,))
    fits, err = fc.get((name,), free)
    gain = cause.gain(fc.get((), free)[1], err, cfg)
    sig = cause.signature(fc.conds, fc.base, cfg)
    return {"gain": gain, "signature": sig, "params": {f"{t:g}": f.params for t, f in fits.items()}}, fits


def diagnose_friction(
    conds: Mapping[float, Sequence[Condition]],
    baselines: Mapping[float, Friction | None],
    cfg: Mapping,
) -> dict:
    """Run the friction-law diagnosis; returns findings, candidate table and fitted models.

    Parameters
    ----------
    conds : mapping of float to sequence of Condition
        Ambient temperature [degC] -> its conditions.
    baselines : mapping of float to Friction or None
        Ambient temperature -> the baseline law with its start values (the identification
        stage's ``params.json``); None: law ``stribeck`` from its data-derived starts.
    cfg : mapping
        The ``diagnose`` config section.

    Returns
    -------
    dict
        ``findings``, ``candidates``, ``lookalikes``, ``unresolved``, ``detectability``,
        ``combined_gain``, ``baseline_fits``, ``final_fits``, ``selected``,
        ``uses_disc_temperature``, ``programme``.
    """
    use_temp = all(c.disc_temperature is not None for cs in conds.values() for c in cs)
    if any(c.self_excited is None for cs in conds.values() for c in cs):
        mark_self_excited(conds, cfg["spectral"])
    terms: dict[str, FrictionTerm] = dict(FRICTION_REGISTRY)
    fc0 = FitCache(conds, baselines, terms, use_temp, cfg)
    terms["baseline_shape"] = ShapeTerm.for_campaign(conds)
    fc0.terms = terms
    prog = programme(conds, fc0.base, use_temp, cfg)
    laws = {m.law.name: m.law for m in fc0.models.values()}.values()
    table: dict[str, dict] = {}
    singles: dict[str, dict[float, FitResult]] = {}
    detect: dict[str, dict] = {}
    for name, cause in FRICTION_REGISTRY.items():
        why = next((r for law in laws if (r := cause.in_baseline(law))), None)
        if why:
            table[name] = {
                "gain": _none_gain(why),
                "signature": {"z": float("nan"), "testable": False, "tests": []},
                "params": {},
                "in_baseline": why,
            }
            detect[name] = {"parameter": None, "limit": float("nan"), "reason": why, "response": {}}
            continue
        table[name], singles[name] = _cause_entry(name, fc0, cfg)
        detect[name] = detectability(
            name, conds, fc0.base, table[name]["signature"], use_temp, cfg, table[name]["gain"]
        )
        fitted_prediction_test(name, conds, singles[name], table[name]["signature"], detect[name], cfg)
        v = judge(table[name]["signature"], cfg, detect[name]["response"])
        est, _ = cause.estimate(singles[name])
        v["physical_sign"] = cause.physical_sign(est)
        table[name]["tests"] = v
        table[name]["signature_passed"] = v["passed"]
    named = name_causes(table, singles, detect, fc0, prog, cfg)
    detect = {n: {k: v for k, v in d.items() if k != "response"} for n, d in detect.items()}
    return {
        **named,
        "candidates": table,
        "detectability": detect,
        "baseline_fits": fc0.base,
        "uses_disc_temperature": use_temp,
        "programme": prog,
    }
