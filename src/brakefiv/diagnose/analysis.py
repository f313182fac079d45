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

import numpy as np

from brakefiv.diagnose.candidates import CAUSES
from brakefiv.diagnose.friction import (
    FRICTION_CAUSES,
    FitResult,
    FrictionModel,
    fit_friction,
    level_scatter_estimate,
)
from brakefiv.diagnose.heldout import paired_gain
from brakefiv.diagnose.series import Condition

METRIC = "RMS error of mu(t) on held-out runs (stops and drags), 1"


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


def _metric(cfg: Mapping) -> str:
    if cfg["level_adjusted"]:
        return METRIC.replace("RMS error of mu(t)", "RMS error of mu(t), each run's level matched,")
    return METRIC


def _gain(base_err, ext_err, cfg, key) -> dict:
    b = {(e["temperature"], e["condition"], e["run"]): e["mse"] for e in base_err}
    x = {(e["temperature"], e["condition"], e["run"]): e["mse"] for e in ext_err}
    force = {(e["temperature"], e["condition"], e["run"]): e["nominal_force"] for e in base_err}
    keys = sorted(set(b) & set(x))
    return paired_gain(
        [b[k] for k in keys],
        [x[k] for k in keys],
        _metric(cfg),
        n_boot=cfg["bootstrap"],
        seed=cfg["seed"],
        key=key,
        min_relative_reduction=cfg["min_relative_reduction"],
        confidence=cfg["confidence"],
        # resample within every condition and clamp force: each resample keeps the design
        strata=[f"{k[0]:g}/{k[1]}/{force[k]:g}" for k in keys],
    )


def _estimate(name: str, fits: Mapping[float, FitResult]) -> tuple[dict, dict]:
    """Estimate of a cause's parameters (mean over temperatures) and the per-temperature values."""
    per_t: dict[str, dict[str, float]] = {}
    keys = {
        "viscous_friction": ["c_v"],
        "thermal_fade": ["gamma", "kappa", "tau_thermal"],
        "friction_memory": ["tau"],
    }[name]
    for temp, f in fits.items():
        per_t[f"{temp:g}"] = {k: f.params[k] for k in keys if k in f.params}
        per_t[f"{temp:g}"].update({f"{k}_stderr": f.stderr[k] for k in keys if k in f.stderr})
    est = {}
    for k in keys:
        vals = [f.params[k] for f in fits.values() if k in f.params]
        if vals:
            est[k] = float(np.exp(np.mean(np.log(vals)))) if k.startswith("tau") else float(np.mean(vals))
    return est, per_t


def _separate_thermal_memory(table: dict, singles: dict, cfg: Mapping) -> list[dict]:
    """Tell thermal fade and friction memory apart, or say that the programme cannot.

    In stops at one deceleration rate both lower mu at low speed and both move the stops off the
    drag runs; the separating evidence is the drift of mu with dissipated energy at constant
    speed (or with the recorded disc temperature). Thermal fade is *confirmed* when that drift is
    significant, and *ruled out* when the measured drift is significantly smaller than the one
    the fitted thermal extension predicts (slope -gamma or -kappa). When both extensions have a
    significant held-out gain and thermal fade is neither confirmed nor ruled out, neither is
    named and the separating test is reported.
    """
    th, mem = table["thermal_fade"], table["friction_memory"]
    sig = th["signature"]
    key = "gamma" if sig.get("slope_units") == "K-1" else "kappa"
    pred = [f.params[key] for f in singles["thermal_fade"].values() if key in f.params]
    predicted = -float(np.mean(pred)) if pred else float("nan")
    se = sig.get("slope_se", float("nan"))
    z_rule = (sig["slope"] - predicted) / se if np.isfinite(se) and se > 0 else float("nan")
    confirmed = bool(th["signature_passed"])
    ruled_out = bool(np.isfinite(z_rule) and z_rule >= cfg["signature_z"])
    sig["predicted_slope"] = predicted
    sig["z_ruled_out"] = float(z_rule)
    th["thermal_confirmed"], th["thermal_ruled_out"] = confirmed, ruled_out
    if not (th["gain"]["significant"] and mem["gain"]["significant"]):
        return []
    if mem["signature"].get("deceleration_rates"):
        # stops at several deceleration rates: memory's own signature (the shift of the mu-v
        # curve with deceleration rate, which fade does not produce) tells the two apart
        return []
    if confirmed:
        return []
    if ruled_out:
        return []
    mem["eligible"] = False
    th["eligible"] = False
    return [
        {
            "cause": "thermal_fade / friction_memory",
            "reason": "both extensions reduce the held-out error, and the drift of mu at constant "
            "speed can neither confirm nor rule out thermal fade: not separable with these runs",
            "separating_test": CAUSES["thermal_fade"].separating_test
            + "; "
            + CAUSES["friction_memory"].separating_test,
        }
    ]


def diagnose_friction(
    conds: Mapping[float, Sequence[Condition]],
    starts: Mapping[float, Mapping[str, float]],
    cfg: Mapping,
) -> dict:
    """Run the friction-law diagnosis; returns findings, candidate table and fitted models.

    ``conds`` maps ambient temperature -> its conditions, ``starts`` maps temperature -> the
    baseline Stribeck parameters of the identification stage (start of the refit).
    """
    use_temp = all(c.disc_temperature is not None for cs in conds.values() for c in cs)
    lvl = cfg["level_adjusted"]
    base = _fit_all((), conds, starts, use_temp, cfg)
    base_err = _errors(base, conds, lvl)
    starts2 = {t: base[t].params for t in conds}
    refits: dict[tuple, list] = {}

    def reference(terms) -> list[dict]:
        """Held-out errors of ``terms`` fitted with the run levels as a random effect, as the
        reference of a comparison with memory or fade (cached)."""
        key = tuple(sorted(terms))
        if key not in refits:
            refits[key] = _errors(_fit_all(key, conds, starts2, use_temp, cfg, free_levels=True), conds, lvl)
        return refits[key]

    table = {}
    singles = {}
    for name in FRICTION_CAUSES:
        cause = CAUSES[name]
        free = _free_levels((name,), cfg)
        fits = _fit_all((name,), conds, starts2, use_temp, cfg, free_levels=free)
        singles[name] = fits
        ref_err = reference(()) if free else base_err
        gain = _gain(ref_err, _errors(fits, conds, lvl), cfg, name)
        sig = cause.signature(conds, base, cfg)
        sig_ok = _signature_ok(sig, cfg)
        table[name] = {
            "gain": gain,
            "signature": sig,
            "signature_passed": bool(sig["testable"] and sig_ok),
            "eligible": bool(gain["significant"] and sig_ok),
            "params": {f"{t:g}": f.params for t, f in fits.items()},
        }
    ambiguous = _separate_thermal_memory(table, singles, cfg)
    order = sorted(
        (n for n in FRICTION_CAUSES if table[n]["eligible"]),
        key=lambda n: -table[n]["gain"]["relative_reduction"],
    )
    selected: list[str] = []
    current = base
    current_err = base_err
    added: dict[str, dict] = {}
    # an unresolved look-alike pair is not named, but its better member stays in the model, so
    # that no other cause is named for the residual that pair explains
    silent: list[str] = []
    if ambiguous:
        best = max(("thermal_fade", "friction_memory"), key=lambda n: table[n]["gain"]["relative_reduction"])
        silent = [best]
        current = singles[best]
        current_err = _errors(current, conds, lvl)
    for name in order:
        if not selected and not silent:
            selected.append(name)
            current = singles[name]
            current_err = _errors(current, conds, lvl)
            added[name] = table[name]["gain"]
            continue
        terms = (*silent, *selected, name)
        free = _free_levels(terms, cfg)
        trial = _fit_all(terms, conds, {t: current[t].params for t in conds}, use_temp, cfg, free_levels=free)
        trial_err = _errors(trial, conds, lvl)
        # the named model fitted the same way as the trial (free levels when memory enters)
        ref_err = current_err
        if free and not _free_levels((*silent, *selected), cfg):
            ref_err = reference((*silent, *selected))
        g = _gain(ref_err, trial_err, cfg, "+".join((*selected, name)))
        table[name]["gain_over_named"] = g
        # the signature must hold in what the named causes leave, not only against the
        # baseline: fade, for instance, also makes the baseline residual rise with speed
        sig = CAUSES[name].signature(conds, current, cfg)
        table[name]["signature_over_named"] = sig
        if g["significant"] and _signature_ok(sig, cfg):
            selected.append(name)
            current, current_err = trial, trial_err
            added[name] = g
    findings = []
    for name in selected:
        est, per_t = _estimate(name, current)
        ev = {
            "signature": table[name]["signature"],
            "signature_passed": table[name]["signature_passed"],
            "gain_added_to_named": added[name],
            "estimate_per_temperature": per_t,
            "extension": CAUSES[name].description,
            "rank_by_gain": order.index(name) + 1,
        }
        if not table[name]["signature"]["testable"]:
            ev["not_separable"] = (
                "the signature of this cause cannot be tested with the runs at hand; "
                f"extra test that separates it: {CAUSES[name].separating_test}"
            )
        gain = {k: table[name]["gain"][k] for k in ("metric", "baseline", "extended", "relative_reduction")}
        gain.update({k: v for k, v in table[name]["gain"].items() if k not in gain})
        findings.append(
            {"cause": name, "ambient_temperature": None, "estimate": est, "gain": gain, "evidence": ev}
        )
    # candidates with significant gain that were not named because their signature failed
    lookalikes = [
        {
            "cause": n,
            "reason": "held-out gain significant but signature test failed",
            "separating_test": CAUSES[n].separating_test,
        }
        for n in FRICTION_CAUSES
        if table[n]["gain"]["significant"]
        and not table[n]["eligible"]
        and not (ambiguous and n in ("thermal_fade", "friction_memory"))
    ]
    combined = None
    lookalikes += ambiguous
    if selected:
        final_terms = (*silent, *selected)
        ref_err = reference(()) if _free_levels(final_terms, cfg) else base_err
        combined = _gain(ref_err, current_err, cfg, "combined-friction")
    return {
        "findings": findings,
        "candidates": table,
        "lookalikes": lookalikes,
        "combined_gain": combined,
        "baseline_fits": base,
        "final_fits": current,
        "selected": selected,
        "uses_disc_temperature": use_temp,
    }
