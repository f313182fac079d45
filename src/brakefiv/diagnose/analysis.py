"""Steps 2-5 of the diagnosis for the friction-law causes: candidate tests, forward selection,
extension and held-out gain.

Procedure (documented in ``docs/diagnosis.md``):

1. Refit the baseline Stribeck law per temperature on the fit runs, starting from the
   GA-identified parameters of the identification stage.
2. For every friction cause: fit baseline + extension on the fit runs, measure the error of
   mu(t) on the held-out runs of all temperatures (paired with the baseline) and run the cause's
   signature test.
3. A cause is *eligible* when its held-out gain is significant and its signature test passes
   (z >= ``signature_z``) or cannot be run with the test programme at hand (then it is flagged).
4. Forward selection: the eligible cause with the largest gain is named first; every further
   eligible cause is named only if adding it to the named ones gives a further significant
   held-out gain and its signature still passes against the named model.
5. Nothing eligible -> no cause is named.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np

from brakefiv.diagnose.candidates import CAUSES, friction_gain, judge
from brakefiv.diagnose.friction import (
    FRICTION_CAUSES,
    FitResult,
    FrictionModel,
    fit_friction,
    level_scatter_estimate,
)
from brakefiv.diagnose.series import Condition

__all__ = ["detectability", "diagnose_friction"]


def _errors(
    fits: Mapping[float, FitResult], conds: Mapping[float, Sequence[Condition]], level_adjusted: bool
) -> list[dict]:
    out = []
    for temp, cs in conds.items():
        for e in fits[temp].run_errors(cs, heldout=True, level_adjusted=level_adjusted):
            out.append({**e, "temperature": temp})
    return out


def _free_levels(terms, cfg: Mapping) -> bool:
    """Whether the fits of a comparison involving ``terms`` profile the run levels out.

    Models with friction memory or thermal fade do, as a random effect (with
    ``level_adjusted``; run-to-run scatter measured on the drag runs,
    :func:`level_scatter_estimate`): their evidence is the shape of each run's mu(t) (the shift
    of a stop's curve with deceleration, the drift at constant speed), while a chance level
    difference between groups of runs biases them (memory's tau 1.36 s fitted for a truth of
    0.87 s; fade's held-out gain interval reaching below zero in one of three seeds). Viscous
    friction keeps the levels fixed: its evidence is the level of the drag runs against speed,
    which free levels would absorb (its c_v at -20 degC then traded off against the Stribeck
    alpha: 0.049 for a truth of 0.03). Both sides of a comparison are fitted the same way, so
    that a gain is that of the extension, not of the fitting method.
    """
    return bool(cfg["level_adjusted"]) and bool({"friction_memory", "thermal_fade"} & set(terms))


def _signature_ok(sig: Mapping, cfg: Mapping) -> bool:
    """A signature passes (z >= ``signature_z``) or cannot be tested with the runs at hand."""
    return (not sig["testable"]) or bool(np.isfinite(sig["z"]) and sig["z"] >= cfg["signature_z"])


def _fit_all(terms, conds, starts, use_temp, cfg, free_levels: bool = False) -> dict[float, FitResult]:
    """Fit baseline + ``terms`` per temperature (run levels fixed, or a random effect)."""
    model = FrictionModel(frozenset(terms), use_disc_temperature=use_temp)
    out = {}
    for temp, cs in conds.items():
        scatter = level_scatter_estimate(cs, cfg["level_scatter_floor"]) if free_levels else None
        out[temp] = fit_friction(model, cs, starts[temp], level_scatter=scatter)
    return out


def _predicted_drift_test(table: dict, singles: dict, cfg: Mapping) -> None:
    """Add fade's contradiction test: the measured drift against the one its fit predicts.

    The fitted thermal extension predicts a drift of mu at constant speed of slope -gamma (per K
    of the recorded disc temperature rise) or -kappa (per kJ). When the measured drift is
    significantly smaller (z_ruled_out = (measured - predicted) / se), the data contradict the
    fitted fade (``thermal_ruled_out``, reported; fade's own direct test is the drift).
    """
    th = table["thermal_fade"]
    sig = th["signature"]
    key = "gamma" if sig.get("slope_units") == "K-1" else "kappa"
    pred = [f.params[key] for f in singles["thermal_fade"].values() if key in f.params]
    predicted = -float(np.mean(pred)) if pred else float("nan")
    se = sig.get("slope_se", float("nan"))
    z_rule = (sig["slope"] - predicted) / se if np.isfinite(se) and se > 0 else float("nan")
    sig["predicted_slope"] = predicted
    sig["z_ruled_out"] = float(z_rule)
    th["thermal_confirmed"] = bool(
        sig["testable"] and np.isfinite(sig["z"]) and sig["z"] >= cfg["signature_z"]
    )
    th["thermal_ruled_out"] = bool(np.isfinite(z_rule) and z_rule >= cfg["signature_z"])


def _probe_conditions(model: FrictionModel, params: Mapping, cs: Sequence[Condition]) -> list[Condition]:
    """The conditions with mu replaced by the noise-free prediction of ``model``."""
    return [replace(c, mu=np.where(c.mask, model.predict(dict(params), c), np.nan)) for c in cs]


def detectability(
    name: str,
    conds: Mapping[float, Sequence[Condition]],
    base: Mapping[float, FitResult],
    sig: Mapping,
    use_temp: bool,
    cfg: Mapping,
) -> dict:
    """Smallest effect of cause ``name`` that its direct test can detect in this campaign.

    The direct test's statistic (``sig["statistic"]``: drag-level slope for viscous friction,
    drift per K or kJ for thermal fade, the deceleration-shift slope for friction memory) has a
    standard error measured on the campaign's own runs (run-to-run scatter, number of runs).
    Its response to the cause is measured on the campaign's own test programme: the baseline
    prediction of every run plus the extension at the probe magnitude
    ``detectability_probe[<parameter>]``, noise free, the baseline refitted to it and the test
    rerun; the response per unit of the parameter is k = statistic / probe. The limit is
    ``signature_z`` x se / |k|, in the parameter's units: an effect below it is "not named"
    because it is below the limit, not because it is absent.

    Parameters
    ----------
    name : str
        A friction cause of the vocabulary.
    conds : mapping of float to sequence of Condition
        Conditions per ambient temperature [degC].
    base : mapping of float to FitResult
        The baseline fit per temperature.
    sig : mapping
        The cause's signature against the baseline (with ``statistic``).
    use_temp : bool
        Whether the campaign records the disc temperature.
    cfg : mapping
        The ``diagnose`` config section.

    Returns
    -------
    dict
        ``parameter``, ``units``, ``limit`` (NaN when the direct test cannot run),
        ``statistic_se``, ``response_per_unit``, ``probe`` and a plain-language ``test``.
    """
    st = sig.get("statistic", {})
    par = st.get("parameter")
    probe_cfg = cfg["detectability_probe"]
    out = {
        "parameter": par,
        "units": st.get("units"),
        "limit": float("nan"),
        "statistic_se": st.get("se", float("nan")),
        "response_per_unit": float("nan"),
        "probe": probe_cfg.get(par),
        "test": next((t["measures"] for t in sig.get("tests", []) if t["role"] == "direct"), None),
    }
    se = st.get("se", float("nan"))
    out["response"] = {}
    if par is None or not np.isfinite(se) or se <= 0:
        out["reason"] = "the direct test cannot be run with these runs"
        return out
    model = FrictionModel(frozenset((name,)), use_disc_temperature=use_temp)
    probe_conds, probe_base = {}, {}
    for temp, cs in conds.items():
        params = {**base[temp].params, par: probe_cfg[par]}
        if name == "thermal_fade" and not use_temp:
            # the drift test integrates the dissipated energy without cooling
            params["tau_thermal"] = 1e12
        probe_conds[temp] = _probe_conditions(model, params, cs)
        probe_base[temp] = fit_friction(FrictionModel(), probe_conds[temp], base[temp].params)
    psig = CAUSES[name].signature(probe_conds, probe_base, cfg)
    value = psig.get("statistic", {}).get("value", float("nan"))
    k = value / probe_cfg[par] if np.isfinite(value) else float("nan")
    out["response_per_unit"] = float(k)
    out["response"] = {t["name"]: float(t["value"] / probe_cfg[par]) for t in psig.get("tests", [])}
    out["test_response_per_unit"] = dict(out["response"])
    if np.isfinite(k) and abs(k) >= cfg["min_response"]:
        out["limit"] = float(cfg["signature_z"] * se / abs(k))
    else:
        out["reason"] = "the direct test does not respond to the cause with this programme"
    return out


def diagnose_friction(
    conds: Mapping[float, Sequence[Condition]],
    starts: Mapping[float, Mapping[str, float]],
    cfg: Mapping,
) -> dict:
    """Run the friction-law diagnosis; returns findings, candidate table and fitted models.

    Naming rule (``docs/diagnosis.md``): every friction cause is fitted alone (its held-out gain
    against the baseline) and its tests are judged one by one (:func:`judge`: the direct test
    agrees, no test contradicts beyond ``contradiction_z``). The causes with a significant gain
    alone are the competitors; they are fitted jointly, and each competitor is named only if
    (a) its tests pass against the baseline, (b) dropping it from the joint model loses a
    significant held-out gain, and (c) its tests still pass against the model of the other
    competitors. Competitors that are not named and whose tests are not contradicted, while
    together they add a significant gain to the named model, are reported as ``unresolved``:
    "one of {A, B}" with the gain and the tests that would separate them.

    Parameters
    ----------
    conds : mapping of float to sequence of Condition
        Ambient temperature [degC] -> its conditions.
    starts : mapping of float to mapping of str to float
        Ambient temperature -> start values of the baseline Stribeck refit (mu_k, mu_s [1];
        alpha, beta [s m-1]).
    cfg : mapping
        The ``diagnose`` config section.

    Returns
    -------
    dict
        ``findings``, ``candidates``, ``lookalikes``, ``unresolved``, ``detectability``,
        ``combined_gain``, ``baseline_fits``, ``final_fits``, ``selected``,
        ``uses_disc_temperature``.
    """
    use_temp = all(c.disc_temperature is not None for cs in conds.values() for c in cs)
    lvl = cfg["level_adjusted"]
    base = _fit_all((), conds, starts, use_temp, cfg)
    base_err = _errors(base, conds, lvl)
    starts2 = {t: base[t].params for t in conds}
    fits_cache: dict[tuple, tuple[dict, list]] = {}

    def fitted(terms, free: bool) -> tuple[dict[float, FitResult], list[dict]]:
        """Fits and held-out errors of baseline + ``terms`` (cached)."""
        key = (tuple(sorted(terms)), bool(free))
        if not key[0]:
            if not free:
                return base, base_err
        if key not in fits_cache:
            f = _fit_all(key[0], conds, starts2, use_temp, cfg, free_levels=free)
            fits_cache[key] = (f, _errors(f, conds, lvl))
        return fits_cache[key]

    table = {}
    singles = {}
    for name in FRICTION_CAUSES:
        cause = CAUSES[name]
        free = _free_levels((name,), cfg)
        fits, err = fitted((name,), free)
        singles[name] = fits
        ref_err = fitted((), free)[1]
        gain = cause.gain(ref_err, err, cfg)
        sig = cause.signature(conds, base, cfg)
        params = {f"{t:g}": f.params for t, f in fits.items()}
        table[name] = {"gain": gain, "signature": sig, "params": params}
    _predicted_drift_test(table, singles, cfg)
    # the direction and size of every test's response to each cause, on this programme
    detect = {n: detectability(n, conds, base, table[n]["signature"], use_temp, cfg) for n in FRICTION_CAUSES}
    for name in FRICTION_CAUSES:
        _fitted_prediction_test(name, conds, singles[name], table[name]["signature"], detect[name], cfg)
    for name in FRICTION_CAUSES:
        v = judge(table[name]["signature"], cfg, detect[name]["response"])
        table[name]["tests"] = v
        table[name]["signature_passed"] = v["passed"]
    for name in FRICTION_CAUSES:
        # the fitted extension must be the cause it names: c_v > 0 (friction rising with speed),
        # gamma or kappa > 0 (friction falling as the disc heats); tau is positive by its bounds
        est, _ = CAUSES[name].estimate(singles[name])
        table[name]["tests"]["physical_sign"] = bool(est) and all(v > 0 for v in est.values())
    for name in FRICTION_CAUSES:
        # named by its direct test, or by elimination of its look-alikes (see _eliminated)
        v = table[name]["tests"]
        v["eliminated"] = _eliminated(name, table, cfg)
        v["named_by"] = "direct test" if v["passed"] else ("elimination" if v["eliminated"] else None)
        table[name]["eligible"] = bool(
            table[name]["gain"]["significant"] and v["named_by"] and v["physical_sign"]
        )
    competitors = [n for n in FRICTION_CAUSES if table[n]["gain"]["significant"]]
    order = sorted(competitors, key=lambda n: -table[n]["gain"]["relative_reduction"])
    selected: list[str] = []
    # look-alikes no test can exclude (direct test impossible or unresponsive) stay in every
    # reference model; causes a test has excluded do not
    untestable = [
        n
        for n in competitors
        if not table[n]["tests"]["direct_testable"] and not table[n]["tests"]["contradicted_by"]
    ]
    plausible = [n for n in order if table[n]["eligible"]]
    while plausible:
        # every plausible cause's tests against the model of the other competitors still in play;
        # the one whose direct test fails worst there leaves, and the rest are judged again
        worst: tuple[str, float] | None = None
        for name in plausible:
            others = [n for n in (*plausible, *untestable) if n != name]
            if not others:
                continue
            o_fits, _ = fitted(others, _free_levels((*others, name), cfg))
            sig = CAUSES[name].signature(conds, o_fits, cfg)
            v = judge(sig, cfg, detect[name]["response"])
            v["eliminated"] = _eliminated(name, {**table, name: {**table[name], "tests": v}}, cfg)
            table[name]["signature_over_others"] = sig
            table[name]["tests_over_others"] = v
            if not (v["passed"] or v["eliminated"]):
                z = v["direct_z"] if np.isfinite(v["direct_z"]) else -np.inf
                if worst is None or z < worst[1]:
                    worst = (name, z)
        if worst is None:
            break
        plausible.remove(worst[0])
    for name in plausible:
        # drop-one: the cause must keep a significant held-out gain with the others in the model
        others = [n for n in (*plausible, *untestable) if n != name]
        if others:
            free = _free_levels((*others, name), cfg)
            g = friction_gain(
                fitted(others, free)[1], fitted((*others, name), free)[1], cfg, "drop-one:" + name
            )
            table[name]["gain_drop_one"] = g
        else:
            g = table[name]["gain"]
        if g["significant"]:
            selected.append(name)
    if selected:
        final, final_err = fitted(selected, _free_levels(selected, cfg))
        if len(selected) == 1:
            final = singles[selected[0]]
            final_err = _errors(final, conds, lvl)
    else:
        final, final_err = base, base_err
    # competitors not named: contradicted ones are look-alikes; the others, when together they
    # still add a significant gain to the named model, are "one of {...}"
    rest = [n for n in order if n not in selected]
    open_set = [n for n in rest if not table[n]["tests"]["contradicted_by"]]
    unresolved = []
    if len(open_set) >= 2:
        terms = (*selected, *open_set)
        free = _free_levels(terms, cfg)
        ref_err = fitted(tuple(selected), free)[1]
        g = friction_gain(ref_err, fitted(terms, free)[1], cfg, "unresolved:" + "+".join(open_set))
        if g["significant"]:
            unresolved.append(
                {
                    "one_of": open_set,
                    "gain": g,
                    "reason": (
                        "the data cannot separate these causes: "
                        + "; ".join(f"{n}: {_why_not(table[n])}" for n in open_set)
                    ),
                    "separating_test": "; ".join(CAUSES[n].separating_test for n in open_set),
                }
            )
    findings = []
    for name in selected:
        ev = {
            "signature": table[name]["signature"],
            "signature_passed": table[name]["signature_passed"],
            "tests": table[name]["tests"],
            "gain_added_to_named": table[name].get("gain_drop_one", table[name]["gain"]),
            "rank_by_gain": order.index(name) + 1,
        }
        findings.append(CAUSES[name].finding(final, table[name]["gain"], ev))
    lookalikes = [
        {
            "cause": n,
            "reason": "held-out gain significant but not named: " + _why_not(table[n]),
            "separating_test": CAUSES[n].separating_test,
        }
        for n in rest
    ]
    for u in unresolved:
        if len(u["one_of"]) >= 2:
            lookalikes.append(
                {
                    "cause": " / ".join(u["one_of"]),
                    "reason": "together they reduce the held-out error, and no test tells them apart: "
                    "not separable with these runs",
                    "separating_test": u["separating_test"],
                }
            )
    combined = None
    if selected:
        ref_err = fitted((), _free_levels(selected, cfg))[1]
        combined = friction_gain(ref_err, final_err, cfg, "combined-friction")
    detect = {n: {k: v for k, v in d.items() if k != "response"} for n, d in detect.items()}
    return {
        "findings": findings,
        "candidates": table,
        "lookalikes": lookalikes,
        "unresolved": unresolved,
        "detectability": detect,
        "combined_gain": combined,
        "baseline_fits": base,
        "final_fits": final,
        "selected": selected,
        "uses_disc_temperature": use_temp,
    }


def _fitted_prediction_test(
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
    baseline refitted to it, as for :func:`detectability`). When that predicted signal reaches
    ``signature_z`` standard errors of the measured test while the measured one does not, and
    the measured one lies ``contradiction_z`` or more below the prediction, the fitted extension
    is ruled out by the test that isolates it: z = (measured - predicted) / se, read in the
    direction of the cause.
    """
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
                probe_base[temp] = fit_friction(FrictionModel(), probe[temp], fits[temp].params)
            psig = CAUSES[name].signature(probe, probe_base, cfg)
            pv = psig.get("statistic", {}).get("value", float("nan"))
            if np.isfinite(pv):
                z_pred = float(np.sign(k) * pv / se)
                z_meas = float(np.sign(k) * direct["z"])
                # a ruling-out test: only when the direct test does not itself agree (a large
                # effect measured a little below a prediction of another law is no contradiction)
                if z_pred >= cfg["signature_z"] and z_meas < cfg["signature_z"]:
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


def _eliminated(name: str, table: Mapping, cfg: Mapping) -> bool:
    """Whether ``name`` may be named by elimination when its direct test does not agree.

    Allowed only when (a) no test contradicts it and its fitted extension has the cause's
    sign; (b) its direct test can be run and responds to the cause, and what it measures
    agrees in sign and size (within ``contradiction_z``) with what the fitted extension
    predicts there (predicted z > 0); (c) its indirect tests that can be run all reach
    ``signature_z`` (at least one); and (d) every look-alike (the causes that produce the
    same indirect pattern, ``CAUSES[name].lookalikes``) either has no significant held-out
    gain alone (its extension does not explain the residual) or is contradicted by its own
    direct test (``fitted_prediction``: its fitted extension predicts a signal there that the
    data do not show).
    """
    v = table[name]["tests"]
    if v["contradicted_by"] or v["passed"] or not table[name]["tests"].get("physical_sign", True):
        return False
    # the direct test must be able to see the cause, and see what the fitted extension
    # predicts there (same sign, within contradiction_z)
    z_pred = table[name]["signature"].get("fitted_prediction_z", float("nan"))
    z_meas = v["direct_z"]
    if not (v["direct_testable"] and np.isfinite(z_pred) and np.isfinite(z_meas)):
        return False
    if not (z_pred > 0 and z_meas >= 0 and abs(z_meas - z_pred) < cfg["contradiction_z"]):
        return False
    ind = [
        z
        for t, z in v["z_oriented"].items()
        if t != v["direct"] and t != "fitted_prediction" and np.isfinite(z)
    ]
    if not ind or min(ind) < cfg["signature_z"]:
        return False
    for other in CAUSES[name].lookalikes:
        o = table[other]
        if o["gain"]["significant"] and "fitted_prediction" not in o["tests"]["contradicted_by"]:
            return False
    return True


def _why_not(entry: Mapping) -> str:
    """Plain-language reason why a competitor with a significant gain was not named."""
    v = entry["tests"]
    if not v.get("physical_sign", True):
        return "the fitted extension has the wrong sign for this cause"
    if not v["passed"] and not v.get("eliminated"):
        return v["verdict"] + f" (direct test {v['direct']}, z = {v['direct_z']:.3g})"
    if "gain_drop_one" in entry and not entry["gain_drop_one"]["significant"]:
        return "no significant held-out gain with the other candidates in the model (drop-one)"
    if "tests_over_others" in entry and not entry["tests_over_others"]["passed"]:
        return "against the model of the other candidates: " + entry["tests_over_others"]["verdict"]
    return "not named"
