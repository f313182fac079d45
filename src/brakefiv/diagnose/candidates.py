"""What every cause object shares: the base classes, the tests' bookkeeping and their verdict.

Each :class:`Cause` of the fixed vocabulary knows

* ``name``: the cause's name, shared with the virtual rig's effect catalogue
  (:mod:`brakefiv.rig.effects`);
* ``kind``: ``friction`` (shows in the friction curve, extension = extra term of the friction
  law), ``vibration`` (shows in spectra, extension = change of the vibration model) or
  ``artefact`` (a measurement artefact, extension = removal in preprocessing);
* ``signature(...)``: its tests (one *direct* test that isolates it, any *indirect* ones), each
  a statistic judged against run-to-run scatter;
* ``extend(...)``, ``gain(...)``, ``finding(...)``: the extended model, its held-out gain and
  the ``findings`` entry;
* ``separating_test``: the experiment that would tell it apart from its look-alikes.

A friction cause (:class:`FrictionCause`) is one self-contained object: its term of the
friction model (stage, parameters with bounds and start values, :meth:`FrictionCause.apply`),
its tests, the runs each test can use, the rivals that produce its indirect pattern, its
probe magnitude for the detection limit and the experiments that would separate it. The
causes live one per module (:mod:`.viscous`, :mod:`.fade`, :mod:`.memory`) and are listed in
:mod:`brakefiv.diagnose.registry`; adding one touches that registry and its own module only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from brakefiv.diagnose.friction import ExtendedLaw, FitResult, Parameter
from brakefiv.diagnose.heldout import paired_gain
from brakefiv.diagnose.series import Condition
from brakefiv.laws import FrictionLaw

__all__ = [
    "Cause",
    "FrictionCause",
    "Programme",
    "across_run_z",
    "friction_gain",
    "friction_metric",
    "judge",
    "make_test",
    "ols_slope",
]


def ols_slope(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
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


def make_test(
    name: str,
    role: str,
    z: float,
    what: str,
    value: float = float("nan"),
    runs: Mapping[str, Any] | None = None,
    reason: str | None = None,
) -> dict:
    """One test of a cause: ``role`` direct (isolates the cause) or indirect.

    ``value`` is the test's statistic and ``z`` = value / its standard error; which sign
    supports the cause is measured on the campaign's own programme (:func:`judge`). ``runs``
    says which of the campaign's runs the test used (and which it left out, and why);
    ``reason`` why the test cannot run, when it cannot.
    """
    z = float(z)
    out = {
        "name": name,
        "role": role,
        "z": z,
        "value": float(value),
        "testable": bool(np.isfinite(z)),
        "measures": what,
    }
    if runs is not None:
        out["runs"] = dict(runs)
    if reason and not np.isfinite(z):
        out["reason"] = reason
    return out


def judge(sig: Mapping, cfg: Mapping, response: Mapping[str, float] | None = None) -> dict:
    """Verdict of a cause's tests: does the direct test agree, does any test contradict?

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
        if direct is not None and direct.get("reason"):
            verdict += f" ({direct['reason']})"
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


@dataclass(frozen=True)
class Programme:
    """What the campaign's test programme has, for the separating tests it lacks.

    ``temperatures`` [degC]; ``disc_temperature``: the channel is recorded; ``rate_ratio``: the
    largest span of the stops' deceleration rates within a temperature (max / min, 1 with one
    clamp force); ``drag_speeds``: the distinct drag sliding speeds [m s-1] per temperature;
    ``steady_drag_speeds``: those a steady-level test can use (outside the Stribeck region,
    not self-excited); ``drag_duration``: the longest drag run [s]; ``min_rate_ratio``: the span
    of deceleration rates a rate test needs (``memory_rate_ratio``).
    """

    temperatures: tuple[float, ...]
    disc_temperature: bool
    rate_ratio: float
    drag_speeds: Mapping[float, tuple[float, ...]]
    steady_drag_speeds: Mapping[float, tuple[float, ...]]
    drag_duration: float
    min_rate_ratio: float = 1.3
    #: per temperature: the end of the baseline law's Stribeck region, as a vehicle speed [km/h]
    region_end_km_h: Mapping[float, float] = field(default_factory=dict)


class FrictionCause(Cause):
    """A friction-law cause: one term of the friction model, with its tests.

    Class attributes a cause sets: ``stage`` (where its term enters, :data:`~.friction.STAGES`),
    ``estimate_keys`` (the parameters reported when it is named), ``lookalikes`` (causes whose
    extensions produce the same indirect pattern: its rivals beyond those with a significant
    gain), ``free_levels`` (comparisons involving it treat the run levels as a random effect:
    its evidence is the shape of each run's mu(t), not the run levels), ``probe`` (the probe
    magnitude of its direct test's parameter, ``detectability_probe`` overrides it).
    """

    stage: str = "steady"
    estimate_keys: tuple[str, ...] = ()
    lookalikes: tuple[str, ...] = ()
    free_levels: bool = False
    probe: Mapping[str, float] = {}

    # ------------------------------------------------------------------ the model term
    def parameters(self, use_disc_temperature: bool) -> dict[str, Parameter]:
        """The term's fitted parameters (bounds, start values)."""
        raise NotImplementedError

    def apply(
        self, s: np.ndarray, params: Mapping[str, float], cond: Condition, use_disc_temperature: bool
    ) -> np.ndarray:
        """The prediction (run, t) with this cause's term applied at its stage."""
        raise NotImplementedError

    def in_baseline(self, law: FrictionLaw) -> str | None:
        """Why the baseline law already contains this cause (then it is no discrepancy), or None."""
        return None

    def probe_params(self, parameter: str, value: float, use_disc_temperature: bool) -> dict[str, float]:
        """The term's parameters of the detection-limit probe (``parameter`` at ``value``)."""
        return {parameter: value}

    def physical_sign(self, estimate: Mapping[str, float]) -> bool:
        """Whether the fitted term is the cause it names (sign of its parameters)."""
        return bool(estimate) and all(v > 0 for v in estimate.values())

    def separating_tests(self, programme: Programme) -> list[str]:
        """The experiments that would isolate this cause and that the campaign lacks."""
        return [self.separating_test]

    def beyond_shape(
        self, fits: Mapping[float, FitResult], conds: Mapping[float, Sequence[Condition]], heldout_rms: float
    ) -> dict | None:
        """What the fitted term shows that no reshaping of the baseline's falling branch can
        (``{"eliminated", "by"}``), for causes whose term is itself a steady curve; None: the
        held-out gain over the reshaped baseline decides alone."""
        return None

    # ------------------------------------------------------------------ the cause
    def extend(self, model: ExtendedLaw) -> ExtendedLaw:
        """``model`` with this cause's term added."""
        if self.name in model.names:
            return model
        return model.with_terms((*model.terms, self))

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
