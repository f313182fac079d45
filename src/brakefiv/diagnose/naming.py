"""Which friction causes the evidence names, and with what confidence (docs/diagnosis.md).

Every candidate has, against the baseline, a held-out gain, tests judged one by one
(:func:`brakefiv.diagnose.candidates.judge`: the direct test agrees, a test contradicts) and
the power of its direct test against its own fitted effect. Its *status*:

* ``supported``: the direct test agrees and no test contradicts;
* ``contradicted``: some test contradicts it (its own fitted prediction included), or its
  fitted term has the wrong sign for the cause;
* ``open``: no test contradicts, and the direct test is inconclusive (cannot run, does not
  respond with this programme, or is not significant).

Naming, the careful experimentalist's rules:

1. **By the direct test.** The supported causes with a significant held-out gain are fitted
   together; each must still pass its tests against the model of the *other supported* causes
   and keep a significant gain when dropped from their joint model (drop-one). A cause no test
   supports never enters these comparisons: direct evidence outranks a rival that cannot be
   tested.
2. **By elimination.** An open cause with a significant gain is named when every rival that
   could produce its signature is eliminated by a test and it still adds a significant gain to
   what is already named. Its rivals are its declared look-alikes, every other cause whose
   extension has a significant gain, and the shape of the baseline law itself
   (:mod:`brakefiv.diagnose.shape`). A rival is eliminated when a test contradicts it, when its
   extension explains significantly less than the cause's (its gain interval lies below the
   cause's), or, for the baseline's shape, when the cause's gain survives against the baseline
   with a reshaped falling branch. A rival already named is accounted for by requiring the
   cause's gain over the named model. Such a cause is named "by elimination; direct test
   inconclusive (z, power)".
3. **The rest** with a significant gain are look-alikes (with the reason) or, when no test
   separates them and together they still add a significant gain, "one of {...}", with the
   experiments the campaign lacks.

The confidence of a named cause follows from its tests: one minus the largest of the p-values
of the links of its argument (the direct test, the held-out gain, the drop-one gain, every
rival's elimination), with the link that limits it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from brakefiv.diagnose.candidates import Programme, friction_gain, judge
from brakefiv.diagnose.friction import FitResult
from brakefiv.diagnose.registry import FRICTION_REGISTRY

__all__ = ["name_causes", "status"]

SHAPE = "baseline_shape"
SHAPE_TEXT = "the shape of the baseline law (its falling branch)"


def _phi(x: float) -> float:
    """Standard normal distribution function."""
    return 0.5 * math.erfc(-x / math.sqrt(2.0))


def _p_gain(g: Mapping) -> float:
    """One-sided p of a held-out gain (normal approximation of its bootstrap)."""
    r, sd = g.get("relative_reduction", float("nan")), g.get("relative_reduction_std", float("nan"))
    if not (np.isfinite(r) and np.isfinite(sd)):
        return 1.0
    return 0.0 if sd <= 0 and r > 0 else (_phi(-r / sd) if sd > 0 else 1.0)


def status(entry: Mapping) -> str:
    """``supported``, ``contradicted`` or ``open`` (module docstring)."""
    v = entry["tests"]
    if v["contradicted_by"] or not v.get("physical_sign", True):
        return "contradicted"
    return "supported" if v["passed"] else "open"


def _direct_text(entry: Mapping) -> str:
    """The direct test's reading: z and power (the z the cause's own fitted effect would give)."""
    v = entry["tests"]
    power = entry["signature"].get("fitted_prediction_z", float("nan"))
    if not v["direct_testable"]:
        return v["verdict"]
    return (
        f"direct test {v['direct']} inconclusive (z = {v['direct_z']:.3g}, power: predicted z = {power:.3g})"
    )


class Namer:
    """The naming of one campaign's friction causes (module docstring)."""

    def __init__(
        self, table: dict, singles: Mapping, detect: Mapping, fits: Any, prog: Programme, cfg: Mapping
    ):
        self.table, self.singles, self.detect = table, singles, detect
        self.fits, self.prog, self.cfg = fits, prog, cfg
        self.cands = [n for n in table if "in_baseline" not in table[n]]
        for n in self.cands:
            table[n]["status"] = status(table[n])
        self.order = sorted(
            (n for n in self.cands if table[n]["gain"]["significant"]),
            key=lambda n: -table[n]["gain"]["relative_reduction"],
        )

    # ------------------------------------------------------------------ helpers
    def gain(self, ref: Sequence[str], ext: Sequence[str], key: str) -> dict:
        b, e = self.fits.pair(ref, ext)
        return friction_gain(b, e, self.cfg, key)

    def tests_over(self, name: str, others: Sequence[str]) -> tuple[dict, dict]:
        """The cause's tests against the model of ``others`` (signature, verdict)."""
        o_fits, _ = self.fits.get(others, self.fits.free_levels((*others, name)))
        sig = FRICTION_REGISTRY[name].signature(self.fits.conds, o_fits, self.cfg)
        return sig, judge(sig, self.cfg, self.detect[name].get("response"))

    # ------------------------------------------------------------------ rule 1
    def by_direct_test(self) -> list[str]:
        """Supported causes that keep their tests and a drop-one gain among the supported ones."""
        t = self.table
        plausible = [n for n in self.order if t[n]["status"] == "supported"]
        while len(plausible) >= 2:
            worst = None
            for name in plausible:
                others = [n for n in plausible if n != name]
                sig, v = self.tests_over(name, others)
                t[name]["signature_over_others"], t[name]["tests_over_others"] = sig, v
                if not v["passed"]:
                    z = v["direct_z"] if np.isfinite(v["direct_z"]) else -np.inf
                    if worst is None or z < worst[1]:
                        worst = (name, z)
            if worst is None:
                break
            plausible.remove(worst[0])
        named = []
        for name in plausible:
            others = [n for n in plausible if n != name]
            g = self.gain(others, (*others, name), "drop-one:" + name) if others else t[name]["gain"]
            if others:
                t[name]["gain_drop_one"] = g
            if g["significant"]:
                named.append(name)
        return named

    # ------------------------------------------------------------------ rule 2
    def rival_record(self, name: str, rival: str, named: Sequence[str]) -> dict:
        """Is ``rival`` eliminated as a source of ``name``'s signature? (with the test and its p)"""
        t, g = self.table, self.table[name]["gain"]
        r = t[rival]
        if rival in named:
            return {"eliminated": True, "by": "named: the cause's gain is measured over it", "p": 0.0}
        if r["status"] == "contradicted":
            v = r["tests"]
            if v["contradicted_by"]:
                z = min(v["z_oriented"][x] for x in v["contradicted_by"])
                return {
                    "eliminated": True,
                    "by": f"contradicted by {', '.join(v['contradicted_by'])} (z = {z:.3g})",
                    "p": _phi(z),
                }
            return {"eliminated": True, "by": "its fitted term has the wrong sign for the cause", "p": 0.0}
        gr = r["gain"]
        lo_c, hi_r = g["relative_reduction_ci"][0], gr.get("relative_reduction_ci", [np.nan, np.nan])[1]
        sd = math.hypot(
            g.get("relative_reduction_std", 0.0) or 0.0, gr.get("relative_reduction_std", 0.0) or 0.0
        )
        if not gr["significant"] and np.isfinite(hi_r) and np.isfinite(lo_c) and hi_r < lo_c:
            diff = g["relative_reduction"] - gr["relative_reduction"]
            return {
                "eliminated": True,
                "by": (
                    f"held-out gain: its extension explains at most {hi_r:.3g} of the error, "
                    f"this cause's at least {lo_c:.3g}"
                ),
                "p": _phi(-diff / sd) if sd > 0 else 0.0,
            }
        return {
            "eliminated": False,
            "by": None,
            "why_not": f"{r['status']}: {r['tests']['verdict']}; "
            f"held-out gain {gr['relative_reduction']:.3g}",
            "p": 1.0,
        }

    def by_elimination(self, name: str, named: Sequence[str]) -> tuple[bool, dict]:
        """Whether ``name`` is named by elimination of its rivals (after ``named``), and the record."""
        t = self.table
        cause = FRICTION_REGISTRY[name]
        rivals = [
            n for n in self.cands if n != name and (n in cause.lookalikes or t[n]["gain"]["significant"])
        ]
        rec: dict[str, Any] = {"rivals": {r: self.rival_record(name, r, named) for r in rivals}}
        g_shape = self.gain((*named, SHAPE), (*named, SHAPE, name), "shape:" + name)
        rec["rivals"][SHAPE] = {
            "eliminated": bool(g_shape["significant"]),
            "by": (
                "held-out gain over the baseline with a reshaped falling branch "
                f"{g_shape['relative_reduction']:.3g} "
                f"[{g_shape['relative_reduction_ci'][0]:.3g}, {g_shape['relative_reduction_ci'][1]:.3g}]"
            ),
            "p": _p_gain(g_shape),
            "gain": g_shape,
        }
        if not rec["rivals"][SHAPE]["eliminated"]:
            rec["rivals"][SHAPE]["why_not"] = (
                "the baseline with a reshaped falling branch explains it as well"
            )
        fits, errs = self.fits.get((*named, name), self.fits.free_levels((*named, name)))
        rms = float(np.sqrt(np.mean([e["mse"] for e in errs]))) if errs else float("nan")
        beyond = cause.beyond_shape(fits, self.fits.conds, rms)
        if beyond is not None:
            rec["rivals"][SHAPE]["beyond_shape"] = beyond
            if beyond["eliminated"]:
                rec["rivals"][SHAPE]["by"] += "; " + beyond["by"]
            else:
                rec["rivals"][SHAPE].update(
                    eliminated=False,
                    p=1.0,
                    why_not="the fitted term only bends the falling branch: " + beyond["by"],
                )
        ok = all(r["eliminated"] for r in rec["rivals"].values())
        if named:
            g = self.gain(named, (*named, name), "over-named:" + name)
            sig, v = self.tests_over(name, named)
            rec["gain_over_named"], rec["tests_over_named"] = g, v
            t[name]["signature_over_others"], t[name]["tests_over_others"] = sig, v
            ok = ok and bool(g["significant"]) and not v["contradicted_by"]
        return ok, rec

    # ------------------------------------------------------------------ confidence
    def confidence(self, name: str) -> dict:
        """1 - the largest p-value of the links of the argument, and the link that limits it."""
        t = self.table[name]
        p = {"held-out gain": _p_gain(t["gain"])}
        if "gain_drop_one" in t:
            p["drop-one gain"] = _p_gain(t["gain_drop_one"])
        if t["tests"]["named_by"] == "direct test":
            p[f"direct test {t['tests']['direct']}"] = _phi(-t["tests"]["direct_z"])
        else:
            for r, rec in t["elimination"]["rivals"].items():
                p[f"elimination of {SHAPE_TEXT if r == SHAPE else r}"] = rec["p"]
            if "gain_over_named" in t["elimination"]:
                p["gain over the named causes"] = _p_gain(t["elimination"]["gain_over_named"])
        worst = max(p, key=p.get)
        return {
            "value": float(1.0 - p[worst]),
            "limited_by": worst,
            "p_values": {k: float(v) for k, v in p.items()},
        }

    # ------------------------------------------------------------------ all together
    def run(self) -> dict:
        t = self.table
        named = self.by_direct_test()
        for n in self.cands:
            t[n]["tests"]["named_by"] = "direct test" if n in named else None
        for n in self.order:
            if n in named or t[n]["status"] != "open":
                continue
            ok, rec = self.by_elimination(n, named)
            t[n]["elimination"] = rec
            t[n]["tests"]["eliminated"] = ok
            if ok:
                named.append(n)
                t[n]["tests"]["named_by"] = "elimination"
                t[n]["tests"]["verdict"] = "by elimination; " + _direct_text(t[n])
        for n in self.cands:
            t[n]["tests"].setdefault("eliminated", False)
            t[n]["eligible"] = n in named
        return {"selected": named, **self._unresolved(named), **self._findings(named)}

    def _unresolved(self, named: list[str]) -> dict:
        t = self.table
        rest = [n for n in self.order if n not in named]
        open_set = [n for n in rest if t[n]["status"] != "contradicted"]
        also = []
        for n in open_set:
            for r, rec in t[n].get("elimination", {}).get("rivals", {}).items():
                if not rec["eliminated"] and r not in open_set and r != SHAPE and r not in also:
                    also.append(r)
        one_of = open_set + also
        shape = any(
            not t[n].get("elimination", {}).get("rivals", {}).get(SHAPE, {"eliminated": True})["eliminated"]
            for n in open_set
        )
        unresolved = []
        if one_of and (len(one_of) >= 2 or shape):
            g = self.gain(tuple(named), (*named, *open_set), "unresolved:" + "+".join(open_set))
            if g["significant"]:
                tests = []
                for n in one_of:
                    tests += [x for x in FRICTION_REGISTRY[n].separating_tests(self.prog) if x not in tests]
                unresolved.append(
                    {
                        "one_of": one_of,
                        "or": [SHAPE_TEXT] if shape else [],
                        "gain": g,
                        "reason": "the data cannot separate these: "
                        + "; ".join(f"{n}: {self.why_not(n)}" for n in one_of),
                        "separating_test": "; ".join(tests),
                    }
                )
        lookalikes = [
            {
                "cause": n,
                "reason": "held-out gain significant but not named: " + self.why_not(n),
                "separating_test": "; ".join(FRICTION_REGISTRY[n].separating_tests(self.prog)),
            }
            for n in rest
        ]
        for u in unresolved:
            members = u["one_of"] + u["or"]
            lookalikes.append(
                {
                    "cause": " / ".join(members),
                    "reason": "together they reduce the held-out error, and no test tells them apart: "
                    "not separable with these runs",
                    "separating_test": u["separating_test"],
                }
            )
        return {"unresolved": unresolved, "lookalikes": lookalikes}

    def why_not(self, name: str) -> str:
        """Plain-language reason why a cause with a significant gain was not named."""
        e = self.table[name]
        v = e["tests"]
        if not v.get("physical_sign", True):
            return "the fitted extension has the wrong sign for this cause"
        if e["status"] == "contradicted":
            return v["verdict"] + f" (direct test {v['direct']}, z = {v['direct_z']:.3g})"
        if e["status"] == "supported":
            if "tests_over_others" in e and not e["tests_over_others"]["passed"]:
                return "against the model of the other supported causes: " + e["tests_over_others"]["verdict"]
            if "gain_drop_one" in e and not e["gain_drop_one"]["significant"]:
                return "no significant held-out gain with the other supported causes in the model (drop-one)"
            return "not named"
        rec = e.get("elimination", {})
        left = [
            (SHAPE_TEXT if r == SHAPE else r) + (f" ({x['why_not']})" if x.get("why_not") else "")
            for r, x in rec.get("rivals", {}).items()
            if not x["eliminated"]
        ]
        parts = [_direct_text(e)]
        if left:
            parts.append("rivals not eliminated: " + "; ".join(left))
        g = rec.get("gain_over_named")
        if g is not None and not g["significant"]:
            parts.append(f"no significant gain over the named causes ({g['relative_reduction']:.3g})")
        tv = rec.get("tests_over_named")
        if tv is not None and tv["contradicted_by"]:
            parts.append("against the named causes' model: " + tv["verdict"])
        return "; ".join(parts)

    def _findings(self, named: list[str]) -> dict:
        t, fits = self.table, self.fits
        final: Mapping[float, FitResult] = fits.base
        if named:
            final = self.singles[named[0]] if len(named) == 1 else fits.get(named, fits.free_levels(named))[0]
        findings = []
        for name in named:
            t[name]["confidence"] = self.confidence(name)
            ev = {
                "signature": t[name]["signature"],
                "signature_passed": t[name]["signature_passed"],
                "tests": t[name]["tests"],
                "named_by": t[name]["tests"]["named_by"],
                "verdict": t[name]["tests"]["verdict"],
                "confidence": t[name]["confidence"],
                "gain_added_to_named": t[name].get(
                    "gain_drop_one", t[name].get("elimination", {}).get("gain_over_named", t[name]["gain"])
                ),
                "rank_by_gain": self.order.index(name) + 1,
            }
            if "elimination" in t[name]:
                ev["elimination"] = t[name]["elimination"]
            findings.append(FRICTION_REGISTRY[name].finding(final, t[name]["gain"], ev))
        combined = self.gain((), tuple(named), "combined-friction") if named else None
        return {"findings": findings, "final_fits": final, "combined_gain": combined}


def name_causes(
    table: dict, singles: Mapping, detect: Mapping, fits: Any, prog: Programme, cfg: Mapping
) -> dict:
    """Name the friction causes of one campaign (module docstring).

    Parameters
    ----------
    table : dict
        Cause -> its candidate row (``gain``, ``signature``, ``tests``), updated in place with
        ``status``, ``eligible``, the comparisons and ``confidence``.
    singles : mapping
        Cause -> its fits alone per temperature.
    detect : mapping
        Cause -> its detection-limit record (with the tests' responses).
    fits : FitCache
        The campaign's fits (:class:`brakefiv.diagnose.analysis.FitCache`).
    prog : Programme
        What the campaign's programme has (for the separating tests it lacks).
    cfg : mapping
        The ``diagnose`` config section.

    Returns
    -------
    dict
        ``selected``, ``findings``, ``unresolved``, ``lookalikes``, ``final_fits``,
        ``combined_gain``.
    """
    return Namer(table, singles, detect, fits, prog, cfg).run()
