"""The diagnosis of one campaign: the ``brakefiv-diagnosis/1`` JSON document, the residual
Dataset for the figures, and a Markdown section for the report.

Schema (see ``docs/diagnosis.md``)::

    {"format": "brakefiv-diagnosis/1", "campaign": "<name>",
     "findings": [{"cause", "ambient_temperature", "estimate", "gain", "evidence"}],
     ... extra keys: "baseline", "candidates", "combined_gain", "lookalikes", "unexplained",
     "settings"}

``findings`` is empty when nothing is found. Extra top-level keys never change the meaning
of the required ones.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.diagnose import FORMAT, VOCABULARY
from brakefiv.diagnose.analysis import diagnose_friction
from brakefiv.diagnose.calibration import calibration_section, compare_drags, compare_vibration
from brakefiv.diagnose.registry import VibrationContext, evaluate_vibration
from brakefiv.diagnose.registry import names as cause_names
from brakefiv.diagnose.residuals import drag_residuals, drag_summary, mu_v_residuals
from brakefiv.diagnose.runs import mark_self_excited
from brakefiv.diagnose.series import condition_from_dataset, group_by_temperature
from brakefiv.errors import InputDataError
from brakefiv.io import read_json
from brakefiv.laws import V_UNITS, Friction, get_law

__all__ = [
    "combined_gains",
    "diagnose_campaign",
    "diagnose_vibration",
    "load_baseline",
    "markdown",
]


def _law_document(d: Mapping[str, Any], path: str) -> dict[str, Any]:
    """The law block of a ``params.json`` for :meth:`brakefiv.laws.Friction.from_document`.

    The identification stage writes ``velocity`` as a description ("sliding speed at the
    friction radius, m/s"): a linear sliding speed in the laws' terms.
    """
    out = {k: d[k] for k in ("model", "params", "quantity") if k in d}
    out.setdefault("model", "stribeck")
    vel = d.get("velocity", "linear")
    if vel not in V_UNITS:
        text = str(vel).lower()
        vel = (
            "rotary"
            if "rad/s" in text or "rad s-1" in text
            else "linear"
            if "m/s" in text or "m s-1" in text
            else vel
        )
    out["velocity"] = vel
    return out


def load_baseline(path: str | os.PathLike[str]) -> tuple[float | None, Friction, Friction, dict | None]:
    """Baseline friction law with its values from an identification ``params.json``.

    Any law of the registry (``model``: eq. (1), eq. (1) + viscous, Coulomb + viscous, ...),
    read by :meth:`brakefiv.laws.Friction.from_document`; the diagnosis fits mu(t), so the law
    must be on the friction-coefficient scale (``quantity: mu``) of the sliding speed.

    Parameters
    ----------
    path : path
        The identification stage's ``params.json``.

    Returns
    -------
    temperature : float or None
        Ambient temperature [degC] of the file, None when it does not say.
    friction : Friction
        The identified law and values.
    start : Friction
        The same law at the GA's best values (``ga_best``, when it names the law's parameters),
        the start of the refit.
    quality : dict or None
        The identification's quality gate (``passed``, ``reasons``), when the file has one.
    """
    src = os.fspath(path)
    d = read_json(path)
    friction = Friction.from_document(_law_document(d, src), src)
    if friction.quantity != "mu" or friction.velocity != "linear":
        raise InputDataError(
            f"{src}: the diagnosis fits the friction coefficient against sliding speed; the law is "
            f"on quantity {friction.quantity!r}, velocity {friction.velocity!r}"
        )
    ga = d.get("ga_best")
    start = friction
    if isinstance(ga, Mapping) and set(friction.names) <= set(ga):
        start = friction.replace(**{k: float(ga[k]) for k in friction.names})
    temp = d.get("temperature")
    gate = d.get("quality")
    quality = (
        None
        if gate is None
        else {"passed": bool(gate.get("passed")), "reasons": list(gate.get("reasons", []))}
    )
    return (None if temp is None else float(temp)), friction, start, quality


def _conditions(
    condition_paths: Sequence[str | os.PathLike[str]], cfg: Mapping[str, Any]
) -> dict[float, list]:
    """The preprocessed condition files, as conditions grouped by ambient temperature."""
    conds = []
    for p in condition_paths:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            ds = ds.load()
        conds.append(
            condition_from_dataset(
                ds, cfg["heldout_every"], cfg["min_sliding_speed"], cfg["min_force_fraction"], os.fspath(p)
            )
        )
    return group_by_temperature(conds)


def _config_baseline(cfg: Mapping[str, Any]) -> Friction | None:
    """The baseline start without an identification stage: law ``baseline_law`` (default eq. 1)
    at ``baseline_start``, or None (the law's data-derived starts) when those do not name its
    parameters."""
    law = get_law(str(cfg.get("baseline_law", "stribeck")))
    start = cfg.get("baseline_start") or {}
    if set(law.names) <= set(start):
        return Friction.of(law.name, {k: float(start[k]) for k in law.names}, where="diagnose.baseline_start")
    return None


def _baselines(
    by_t: Mapping[float, Sequence], params_paths: Sequence[str | os.PathLike[str]], cfg: Mapping[str, Any]
) -> tuple[dict[float, Friction | None], dict[float, Friction], dict[str, Any]]:
    """(start law per temperature, identified law per temperature, quality gates) from the
    identification's ``params.json`` files (empty: the config's start, identified = None)."""
    temps = list(by_t)
    starts: dict[float, Friction | None] = {}
    identified: dict[float, Friction] = {}
    quality: dict[str, Any] = {}
    for i, p in enumerate(params_paths):
        temp, friction, start, gate = load_baseline(p)
        temp = temps[i] if temp is None else temp
        identified[temp], starts[temp] = friction, start
        if gate is not None:
            # the identification stage's quality gate: a failed fit is reported, it does not
            # flow on silently as a baseline
            quality[f"{temp:g}"] = gate
    if not params_paths:
        starts = {t: _config_baseline(cfg) for t in temps}
    missing = [t for t in temps if t not in starts]
    if missing:
        raise InputDataError(f"no identification params.json for ambient temperature(s) {missing}")
    return starts, identified, quality


def _baseline_section(
    by_t: Mapping[float, Sequence],
    laws: Mapping[float, Friction],
    simulation_paths: Mapping[float, str | os.PathLike[str]],
    drag_paths: Mapping[float, str | os.PathLike[str]] | None,
    cfg: Mapping[str, Any],
    source: str,
) -> tuple[dict[str, Any], list[xr.Dataset], list[dict]]:
    """Step 1, what the baseline gets wrong: per temperature the mu-v and drag residuals of the
    baseline law and the vibration against the (calibrated) baseline; (section, residual
    datasets, unexplained residuals)."""
    baseline: dict[str, Any] = {"source": source}
    res_parts, unexplained = [], []
    for temp, cs in by_t.items():
        stop = next((c.ds for c in cs if c.mode == "stop"), None)
        drags = [c.ds for c in cs if c.mode == "drag"]
        law = laws[temp]
        entry: dict[str, Any] = {"params": law.as_dict(), "law": law.name}
        if stop is not None:
            rds, summ = mu_v_residuals(stop, law)
            entry["mu_v"] = summ
            vds, vib_entry, vib_unexplained = compare_vibration(stop, simulation_paths.get(temp), temp, cfg)
            entry.update(vib_entry)
            unexplained += vib_unexplained
            res_parts.append(xr.merge([rds, vds]).expand_dims(ambient_temperature=[temp]))
        rows = drag_residuals(drags, law)
        entry["drag"] = {"runs": rows, "summary": drag_summary(rows)}
        if drag_paths and temp in drag_paths:
            dv, drag_unexplained = compare_drags(drag_paths[temp], temp, cfg)
            if dv:
                entry["drag_vibration"] = dv
            unexplained += drag_unexplained
        excited = {
            c.name: [int(r) for r in c.runs[c.self_excited]]
            for c in cs
            if c.self_excited is not None and c.self_excited.any()
        }
        if excited:
            entry["self_excited_drags"] = excited
        baseline[f"{temp:g}"] = entry
    return baseline, res_parts, unexplained


def _refitted_laws(fr: Mapping[str, Any]) -> dict[float, Friction]:
    """The baseline law of every temperature at its refitted values (no identification stage)."""
    out = {}
    for t, f in fr["baseline_fits"].items():
        law = f.model.law
        out[t] = Friction.of(law.name, {k: f.params[k] for k in law.names})
    return out


def diagnose_campaign(
    campaign: str,
    condition_paths: Sequence[str | os.PathLike[str]],
    params_paths: Sequence[str | os.PathLike[str]],
    simulation_paths: Mapping[float, str | os.PathLike[str]],
    cfg: Mapping[str, Any],
    model_cfg: Mapping[str, Any] | None = None,
    drag_paths: Mapping[float, str | os.PathLike[str]] | None = None,
) -> tuple[dict, xr.Dataset, str]:
    """Diagnose one campaign from its preprocessed condition files and baseline outputs.

    Nothing here reads truth files or the virtual rig's configuration.

    Parameters
    ----------
    campaign : str
        Campaign name (written into the document).
    condition_paths : sequence of path
        Preprocessed per-condition files ``PRE_COND`` (``mu_t`` [1], ``sliding_speed_t``
        [m s-1], ``friction_power_t`` [W], ``normal_force_t`` [N], PSDs, ...).
    params_paths : sequence of path
        The identification stage's ``params.json`` per temperature (any law of the registry,
        :func:`load_baseline`); empty with ``baseline_from_identify: false``.
    simulation_paths : mapping of float to path
        Ambient temperature [degC] -> the simulate stage's ``stop.nc`` (may be empty).
    cfg : mapping
        The ``diagnose`` config section.
    model_cfg : mapping, optional
        The ``simulate`` section's ``rig`` and ``numerics``: lets the disc-runout extension
        re-simulate paper A's pad model; without it that extension is measured on the clamp
        force only.
    drag_paths : mapping of float to path, optional
        Ambient temperature [degC] -> the simulate stage's calibrated ``drags.nc``: the drag
        conditions are then compared with the calibrated baseline as the stops are.

    Returns
    -------
    doc : dict
        The ``brakefiv-diagnosis/1`` document (``docs/diagnosis.md``).
    residuals : xarray.Dataset
        Binned baseline residuals for the figures.
    markdown : str
        The report section.
    """
    by_t = _conditions(condition_paths, cfg)
    mark_self_excited(by_t, cfg["spectral"])
    starts, identified, quality = _baselines(by_t, params_paths, cfg)
    fr = diagnose_friction(by_t, starts, cfg)
    laws = identified if params_paths else _refitted_laws(fr)
    source = (
        "identification stage (GA + least squares)" if params_paths else "least-squares refit of fit runs"
    )
    baseline, res_parts, unexplained = _baseline_section(
        by_t, laws, simulation_paths, drag_paths, cfg, source
    )
    vib = diagnose_vibration(by_t, cfg, laws, model_cfg, _calibrations(simulation_paths))
    doc = _document(campaign, by_t, cfg, fr, vib, baseline, unexplained, quality, simulation_paths)
    resid = xr.concat(res_parts, dim="ambient_temperature") if res_parts else xr.Dataset()
    resid.attrs = {"campaign": campaign, "format": "brakefiv-diagnosis-residuals/1"}
    return doc, resid, markdown(doc)


def _document(
    campaign: str,
    by_t: Mapping[float, Sequence],
    cfg: Mapping[str, Any],
    fr: Mapping[str, Any],
    vib: Mapping[str, Any],
    baseline: Mapping[str, Any],
    unexplained: list[dict],
    quality: Mapping[str, Any],
    simulation_paths: Mapping[float, str | os.PathLike[str]],
) -> dict:
    """The ``brakefiv-diagnosis/1`` document: findings first, then every section."""
    findings = fr["findings"] + vib["findings"]
    assert all(f["cause"] in VOCABULARY for f in findings)
    candidates = {
        n: {k: v for k, v in c.items() if k != "params"} | {"params_per_temperature": c["params"]}
        for n, c in fr["candidates"].items()
    }
    candidates.update(vib["candidates"])
    return {
        "format": FORMAT,
        "campaign": campaign,
        "findings": findings,
        "baseline": baseline,
        "candidates": candidates,
        "combined_gain": fr["combined_gain"],
        "combined": combined_gains(findings, fr, vib),
        "lookalikes": fr["lookalikes"],
        "unresolved": fr["unresolved"],
        "detectability": {**fr["detectability"], **vib.get("detectability", {})},
        "unexplained": unexplained,
        "calibration": calibration_section(simulation_paths),
        "identification_quality": dict(quality),
        "uses_disc_temperature": fr["uses_disc_temperature"],
        "programme": asdict(fr["programme"]),
        "heldout_runs": {
            f"{t:g}": {c.name: [int(r) for r in c.runs[c.heldout]] for c in cs} for t, cs in by_t.items()
        },
        "settings": dict(cfg),
    }


def _spectral_cfg(cfg: Mapping[str, Any]) -> dict[str, Any]:
    keys = ("bootstrap", "seed", "min_relative_reduction", "confidence", "signature_z")
    return {**cfg["spectral"], **{k: cfg[k] for k in keys}}


def diagnose_vibration(
    by_t: Mapping[float, Sequence],
    cfg: Mapping[str, Any],
    friction: Mapping[float, Friction] | None = None,
    model_cfg: Mapping[str, Any] | None = None,
    calibration: Mapping[float, Mapping[str, Any]] | None = None,
) -> dict:
    """Spectral causes: sensor hum, disc runout, temperature-dependent pad stiffness.

    Every cause is a registry object (:mod:`brakefiv.diagnose.registry`), evaluated in order.

    Parameters
    ----------
    by_t : mapping of float to sequence of Condition
        Ambient temperature [degC] -> its conditions.
    cfg : mapping
        The ``diagnose`` config section.
    friction : mapping, optional
        The baseline law with its values per temperature (for the runout re-simulation).
    model_cfg : mapping, optional
        The ``simulate`` section's ``rig`` and ``numerics``.
    calibration : mapping, optional
        Ambient temperature [degC] -> the calibrated baseline's ``vibration.json`` document:
        the causes are judged against it.

    Returns
    -------
    dict
        ``findings``, ``candidates``, ``alone`` and ``detectability`` of the vibration causes.
    """
    ctx = VibrationContext(by_t, _spectral_cfg(cfg), friction, model_cfg, calibration=dict(calibration or {}))
    return evaluate_vibration(ctx)


def _calibrations(simulation_paths: Mapping[float, str | os.PathLike[str]]) -> dict[float, dict[str, Any]]:
    """The calibrated baseline per temperature: the ``vibration.json`` document each calibrated
    stop file carries (attribute ``calibration``); temperatures without one are left out."""
    import json

    out: dict[float, dict[str, Any]] = {}
    for temp, path in simulation_paths.items():
        with xr.open_dataset(path, engine="netcdf4") as ds:
            attrs = dict(ds.attrs)
        if attrs.get("prediction") == "calibrated" and "calibration" in attrs:
            out[float(temp)] = json.loads(attrs["calibration"])
    return out


def combined_gains(doc_findings: Sequence[Mapping], fr: Mapping, vib: Mapping) -> dict | None:
    """Gain of every named extension alone and of all of them together, on every metric.

    Each named cause has its own held-out metric (mu(t) for the friction causes, a spectral or
    order metric for the vibration causes and the artefact). "Together" is the model with all
    named extensions:

    * on the mu(t) metric, the joint fit of all named friction causes (``combined_gain``);
      the vibration extensions leave the predicted mu(t) unchanged (the hum removal acts on the
      accelerometer spectra, the runout forcing on clamp force and torque with mu = torque /
      (pads r N) unchanged, the stiffness on mode frequencies), so alone they give the
      baseline error, reduction 0;
    * on the dominant-frequency metric of ``pad_stiffness_temperature``, the analysis after the
      removal of a named sensor hum, against the same analysis without the removal (alone);
    * on the hum and runout metrics, no other extension changes the predicted quantity, so
      together equals alone.

    None with fewer than two named causes.
    """
    friction_names = cause_names("friction")
    names = [f["cause"] for f in doc_findings]
    if len(names) < 2:
        return None
    friction = [n for n in names if n in friction_names]
    rows = []

    def entry(g: Mapping) -> dict:
        return {k: g[k] for k in ("extended", "relative_reduction") if k in g} | {
            "relative_reduction_ci": g.get("relative_reduction_ci")
        }

    def unchanged(baseline: float) -> dict:
        """Entry of an extension that leaves this metric's prediction as the baseline's."""
        return {"extended": baseline, "relative_reduction": 0.0}

    if friction:
        together = fr["combined_gain"]
        alone = {
            n: entry(fr["candidates"][n]["gain"]) if n in friction else unchanged(together["baseline"])
            for n in names
        }
        rows.append(
            {
                "metric": together["metric"],
                "of": friction,
                "baseline": together["baseline"],
                "alone": alone,
                "together": entry(together),
            }
        )
    by_cause = {f["cause"]: f for f in doc_findings}
    for n in names:
        if n in friction:
            continue
        g = by_cause[n]["gain"]
        own = vib.get("alone", {}).get(n) or g
        alone = {m: entry(own) if m == n else unchanged(g["baseline"]) for m in names}
        rows.append(
            {
                "metric": g["metric"],
                "of": [n],
                "baseline": own["baseline"],
                "alone": alone,
                "together": entry(g),
            }
        )
    return {"causes": names, "metrics": rows}


def _fmt(x: Any) -> str:
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def _md_baseline(doc: Mapping[str, Any]) -> list[str]:
    """Step 1: the baseline's residuals per temperature, its quality gate, self-excited drags."""
    laws = sorted({e.get("law", "stribeck") for t, e in doc["baseline"].items() if t != "source"})
    lines = [
        f"Baseline: friction law {', '.join(laws)} per temperature ({doc['baseline']['source']}; "
        "eq. 1 of Wang et al. 2026 is `stribeck`).",
        "",
        "| T [degC] | mu-v RMS residual | chi2 / dof (p) | drag residual (z) | vibration level diff [dB] |",
        "|---|---|---|---|---|",
    ]
    nan = float("nan")
    for t, e in doc["baseline"].items():
        if t == "source":
            continue
        mv = e.get("mu_v", {})
        dr = e["drag"]["summary"]
        vr = e.get("vibration_rms", {})
        lines.append(
            f"| {t} | {_fmt(mv.get('rms_residual', nan))} | "
            f"{_fmt(mv.get('chi2', nan))} / {mv.get('dof', 0)} ({_fmt(mv.get('p_value', nan))}) | "
            f"{_fmt(dr.get('mean_residual', nan))} ({_fmt(dr.get('z_mean_residual', nan))}) | "
            f"{_fmt(vr.get('mean_level_difference_db', nan))} |"
        )
    lines.append("")
    for t, q in doc.get("identification_quality", {}).items():
        if not q["passed"]:
            lines.append(
                f"**The identified baseline law at {t} degC failed its quality gate** "
                f"({'; '.join(q['reasons'])}): its residuals may be the law's misfit, not a physical cause."
            )
            lines.append("")
    for t, e in doc["baseline"].items():
        if t != "source" and e.get("self_excited_drags"):
            runs = "; ".join(f"{c} runs {r}" for c, r in e["self_excited_drags"].items())
            lines.append(
                f"Self-excited drags at {t} degC (a limit cycle far above stable sliding; left out of "
                f"every friction fit and test): {runs}."
            )
            lines.append("")
    return lines


def _md_candidates(doc: Mapping[str, Any]) -> list[str]:
    """Every candidate's held-out gain and signature, and whether (and how) it is named."""
    lines = [
        "### Candidate causes (held-out gain, signature)",
        "",
        "| cause | held-out baseline | extended | relative reduction [95% CI] | signature z | named |",
        "|---|---|---|---|---|---|",
    ]
    named = {f["cause"]: f for f in doc["findings"]}
    for n, c in doc["candidates"].items():
        g = c["gain"]
        ci = g.get("relative_reduction_ci", [float("nan")] * 2)
        how = named[n]["evidence"].get("named_by") if n in named else None
        mark = (
            ("yes" + (f" ({how})" if how else ""))
            if n in named
            else ("in baseline" if c.get("in_baseline") else "no")
        )
        lines.append(
            f"| {n} | {_fmt(g['baseline'])} | {_fmt(g['extended'])} | {_fmt(g['relative_reduction'])} "
            f"[{_fmt(ci[0])}, {_fmt(ci[1])}] | {_fmt(c['signature']['z'])} | {mark} |"
        )
    lines.append("")
    return lines


def _md_findings(doc: Mapping[str, Any]) -> list[str]:
    """The named causes with their verdicts and confidence, and the gains alone and together."""
    lines = ["### Findings", ""]
    for f in doc["findings"]:
        est = ", ".join(f"{k} = {_fmt(v)}" for k, v in f["estimate"].items())
        g = f["gain"]
        ev = f["evidence"]
        art = " Measurement artefact, not physics." if ev.get("artefact") else ""
        how = ""
        if ev.get("verdict"):
            conf = ev.get("confidence") or {}
            how = f" Named: {ev['verdict']}"
            if conf:
                how += f"; confidence {conf['value']:.4g} (limited by {conf['limited_by']})"
            how += "."
        lines.append(
            f"- **{f['cause']}** ({est}).{art} Extension: {ev.get('extension', '')}. Gain on held-out runs: "
            f"{g['metric']} {_fmt(g['baseline'])} -> {_fmt(g['extended'])} "
            f"(relative reduction {_fmt(g['relative_reduction'])}).{how}"
        )
    comb = doc.get("combined")
    if comb:
        lines += ["", "### Each extension alone and all together (held-out relative reduction)", ""]
        heads = " | ".join(f"{n} alone" for n in comb["causes"])
        lines.append(f"| metric | baseline | {heads} | together |")
        lines.append("|---|---|" + "---|" * len(comb["causes"]) + "---|")
        for r in comb["metrics"]:
            cells = " | ".join(
                _fmt((r["alone"].get(n) or {}).get("relative_reduction", float("nan")))
                for n in comb["causes"]
            )
            together = _fmt(r["together"]["relative_reduction"])
            lines.append(f"| {r['metric']} | {_fmt(r['baseline'])} | {cells} | {together} |")
        lines.append("")
    return lines


def _md_limits(doc: Mapping[str, Any]) -> list[str]:
    """The detection limit of every cause, by its strongest test."""
    det = doc.get("detectability", {})
    if not det:
        return []
    lines = [
        "",
        "### Detection limits (smallest effect this campaign can detect, by the strongest test)",
        "",
        "| cause | parameter | limit | by | direct test |",
        "|---|---|---|---|---|",
    ]
    for n, d in det.items():
        lim = d.get("limit")
        lim_s = "-" if lim is None or not np.isfinite(lim) else f"{_fmt(float(lim))} {d.get('units', '')}"
        why = f" ({d['reason']})" if d.get("reason") else ""
        lines.append(
            f"| {n} | {d.get('parameter')} | {lim_s} | {d.get('limit_test') or '-'} | {d.get('test')}{why} |"
        )
    return lines


def markdown(doc: Mapping[str, Any]) -> str:
    """Markdown section of the report for one diagnosis document."""
    lines = [f"## Discrepancy analysis: campaign `{doc['campaign']}`", ""]
    lines += _md_baseline(doc)
    lines += _md_candidates(doc)
    if doc["findings"]:
        lines += _md_findings(doc)
    elif not any(r for cs in doc.get("heldout_runs", {}).values() for r in cs.values()):
        lines.append(
            "No held-out gain can be measured: no condition has enough runs to hold one out "
            "(`calibrate.heldout_every`), so no cause is named. Record more runs per condition."
        )
    else:
        lines.append("No cause of the catalogue improves the held-out error significantly: none is named.")
    for lk in doc.get("lookalikes", []):
        lines.append(f"- {lk['cause']}: {lk['reason']}; separating test: {lk['separating_test']}.")
    for u in doc.get("unresolved", []):
        g = u["gain"]
        members = u["one_of"] + u.get("or", [])
        lines.append(
            f"- **one of {{{', '.join(members)}}}** (not separable with these runs): held-out "
            f"relative reduction {_fmt(g['relative_reduction'])}; separating test: {u['separating_test']}."
        )
    lines += _md_limits(doc)
    if doc.get("unexplained"):
        lines += ["", "### Unexplained residuals", ""]
        for u in doc["unexplained"]:
            size = ", ".join(f"{k} = {_fmt(v)}" for k, v in u["size"].items())
            where = f"T = {u['ambient_temperature']:g} degC, {u['quantity']}"
            lines.append(f"- {where}: {size}; no catalogue cause explains it.")
    lines.append("")
    return "\n".join(lines)
