"""Scorecard rows of the Fig. 11 validation: the calibration's ``validation.json`` as evidence records.

The calibration writes one document per campaign and temperature (schema
``brakefiv-validation/1``, docs/evidence.md "Fig. 11 and the drags"): the training and held-out
runs, what the friction law was fitted on, and a list of criteria, each with its value, unit,
threshold and ``pass_if``, its predictive interval, the nulls fitted on the training runs
and scored on the same held-out runs, and whether the held-out data are exchangeable with the
training data. :func:`records` turns every criterion into one :class:`brakefiv.evidence.Record`:

* the check is ``value pass_if threshold`` (``pass_if`` one of ``<=, <, >=, >``; ``in`` with
  ``threshold`` an interval ``[lo, hi]``, or the criterion's ``interval`` when the threshold is
  null);
* the model must beat the **strongest** of the criterion's nulls (:class:`brakefiv.evidence.Null`);
* a criterion scored on runs exchangeable with the training runs counts only if the friction
  law was fitted on the training runs alone (the document's ``friction.fitted_on``): a score
  that saw its own runs is in-sample and cannot be shown;
* the kind of evidence is the document's ``source``: ``synthetic`` (the virtual rig, whose truth
  is paper A's Table 1: "recovered on the virtual rig" at best) or ``files`` (measured data).

Until the calibration stage writes ``validation.json``, :func:`legacy_document` builds a
document of the same schema from the simulate stage's ``stop.nc`` and ``drags.nc`` and marks it
in-sample (its friction law was identified on all runs).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from brakefiv.errors import InputDataError
from brakefiv.evidence import Check, Null, Record, fmt

__all__ = ["SCHEMA", "item_name", "legacy_document", "out_of_sample", "records", "validate"]

SCHEMA = "brakefiv-validation/1"
_OPS = ("<=", "<", ">=", ">", "in")


def validate(doc: Mapping[str, Any], path: str = "<validation>") -> None:
    """Raise :class:`InputDataError` naming ``path`` and the key when ``doc`` is not a
    ``brakefiv-validation/1`` document with usable criteria."""
    if doc.get("schema") != SCHEMA:
        raise InputDataError(f"{path}: schema is {doc.get('schema')!r}, expected {SCHEMA!r}")
    for key in ("temperature", "source", "criteria", "friction"):
        if key not in doc:
            raise InputDataError(f"{path}: missing key {key!r}")
    if doc["source"] not in ("synthetic", "files"):
        raise InputDataError(f"{path}: source must be 'synthetic' or 'files', got {doc['source']!r}")
    for i, c in enumerate(doc["criteria"]):
        for key in ("id", "value", "pass_if"):
            if key not in c:
                raise InputDataError(f"{path}: criteria[{i}] misses {key!r}")
        if c["pass_if"] not in _OPS:
            raise InputDataError(f"{path}: criteria[{i}] ({c['id']}): pass_if {c['pass_if']!r} not in {_OPS}")
        if c["pass_if"] == "in" and c.get("threshold") is None and c.get("interval") is None:
            raise InputDataError(
                f"{path}: criteria[{i}] ({c['id']}): 'in' needs a threshold [lo, hi] or an interval"
            )


def out_of_sample(doc: Mapping[str, Any]) -> bool:
    """Whether the friction law behind the document was fitted on its training runs alone."""
    return "training" in str(doc.get("friction", {}).get("fitted_on", "")).lower() and not doc.get("legacy")


def item_name(cid: str, temperature: float) -> str:
    """Scorecard item of a criterion id (``stop_rms_nrmse_range`` -> ``Fig. 11 RMSE, range-normalised``)."""
    t = f"{temperature:g} degC"
    if cid == "stop_rms_nrmse_range":
        return f"Fig. 11 RMSE, range-normalised ({t})"
    if cid == "stop_rms_nrmse_mean":
        return f"Fig. 11 RMSE, mean-normalised ({t})"
    if cid == "stop_dominant_frequency":
        return f"Fig. 11 dominant frequency ({t})"
    if cid.startswith("stop_psd_band_"):
        lo, hi = cid.removeprefix("stop_psd_band_").split("_")[:2]
        return f"Fig. 11 PSD band {lo}-{hi} Hz ({t})"
    for kind in ("level", "frequency"):
        if cid.startswith(f"drag_{kind}_v"):
            return f"Fig. 11 drag {kind} at {cid.removeprefix(f'drag_{kind}_v')} km/h ({t})"
    return f"Fig. 11 {cid} ({t})"


def _threshold(c: Mapping[str, Any]) -> Any:
    if c["pass_if"] == "in":
        lo, hi = c["threshold"] if c.get("threshold") is not None else c["interval"]
        return (float(lo), float(hi))
    return float(c["threshold"])


def records(doc: Mapping[str, Any], source: str) -> list[tuple[Record, Mapping[str, Any]]]:
    """One evidence record per criterion of a validation document, with its criterion entry.

    ``source`` is the document's path as the scorecard names it. The headline of each record
    is the criterion's ``value`` (scored on the held-out runs or the never-fitted drags); a
    training value enters only through the fit and the nulls.
    """
    kind = "virtual_rig" if doc["source"] == "synthetic" else "measured"
    oos = out_of_sample(doc)
    out = []
    for c in doc["criteria"]:
        unit = str(c.get("unit", ""))
        value = float(c["value"]) if c["value"] is not None else float("nan")
        checks = [Check(str(c.get("description", c["id"])), value, c["pass_if"], _threshold(c), source, unit)]
        cal = doc.get("calibration")
        if cal is not None:
            # a failed calibration fails every criterion scored with it, whatever the value
            reasons = "; ".join(str(r) for r in cal.get("reasons", [])) or "none given"
            checks.append(
                Check(
                    "the calibration succeeded (1 = yes; "
                    + ("status ok" if cal.get("status", "ok") == "ok" else f"failed: {reasons}")
                    + ")",
                    1.0 if cal.get("status", "ok") == "ok" else 0.0,
                    ">=",
                    1.0,
                    source,
                )
            )
        if c.get("exchangeable", True):
            checks.append(
                Check(
                    "friction law fitted on the training runs only (1 = yes; the held-out runs are "
                    "exchangeable with them)",
                    1.0 if oos else 0.0,
                    ">=",
                    1.0,
                    source,
                )
            )
        nulls = tuple(
            Null(str(n["name"]), float(n["value"]) if n["value"] is not None else float("nan"), source)
            for n in c.get("nulls", [])
        )
        out.append((Record(c["id"], kind, tuple(checks), nulls), c))
    return out


def describe(c: Mapping[str, Any], doc: Mapping[str, Any]) -> tuple[str, str]:
    """(ours, note) of one criterion: the value with its interval, measured and predicted, and
    where it was scored."""
    unit = str(c.get("unit", ""))
    ours = f"{fmt(c['value'])} {unit}".strip()
    iv = c.get("interval")
    if iv is not None and all(x is not None for x in iv):
        ours += f" [{fmt(iv[0])}, {fmt(iv[1])}]"
        if c.get("inside_interval") is False:
            ours += " (outside its predictive interval)"
    parts = [f"scored on {c.get('scored_on', 'held-out runs')}"]
    if c.get("exchangeable", True):
        parts.append("held-out runs exchangeable with the training runs (same condition)")
    else:
        parts.append("out of sample: never fitted, not exchangeable with the training data")
    if c.get("measured") is not None or c.get("predicted") is not None:
        parts.append(
            f"measured {fmt(c.get('measured'))}, predicted {fmt(c.get('predicted'))} {unit}".rstrip()
        )
    if c.get("p_self_excited") is not None:
        parts.append(f"P(self-excited) = {fmt(c['p_self_excited'], 3)}")
    parts.append(f"friction law fitted on {doc.get('friction', {}).get('fitted_on', '?')}")
    if doc.get("legacy") and c.get("exchangeable", True):
        parts.append(
            "IN-SAMPLE: built from the simulate stage's outputs, whose friction law was identified on all "
            "runs of the condition"
        )
    if c.get("note"):
        parts.append(str(c["note"]))
    return ours, "; ".join(parts)


# ----------------------------------------------------------------- today's outputs as a document
def _published_document(a: Mapping[str, Any], path: str, source: str) -> dict[str, Any]:
    """The document of a stop simulated with the model as published (no calibration): its
    all-runs RMSE against the zero and constant-mean predictors."""
    crit = [
        {
            "id": f"stop_rms_nrmse_{norm}",
            "description": f"RMS against speed of all stops, model as published, RMSE / {norm} of the "
            "measured curve",
            "scored_on": "all stops (nothing of the model is fitted to them; its friction law is)",
            "exchangeable": True,
            "value": _attr(a, f"nrmse_{norm}_percent"),
            "unit": "%",
            "threshold": _attr(a, "rmse_threshold"),
            "pass_if": "<=",
            "nulls": [
                {"name": "zero", "value": _attr(a, f"nrmse_{norm}_percent_zero_all")},
                {"name": "constant_mean", "value": _attr(a, f"nrmse_{norm}_percent_constant_all")},
            ],
        }
        for norm in ("range", "mean")
        if f"nrmse_{norm}_percent" in a
    ]
    return {
        "schema": SCHEMA,
        "legacy": True,
        "campaign": a.get("campaign", ""),
        "temperature": float(a["ambient_temperature"]),
        "source": source,
        "training_runs": [],
        "heldout_runs": [],
        "friction": {"path": path, "fitted_on": "all runs of the condition (in-sample)"},
        "criteria": crit,
    }


def _attr(a: Mapping[str, Any], key: str) -> float:
    x = a.get(key)
    return float(x) if x is not None else float("nan")


def _band_db(f: np.ndarray, psd: np.ndarray, lo: float, hi: float) -> float:
    sel = (f >= lo) & (f < hi)
    p = float(np.nansum(psd[sel]))
    return 10.0 * math.log10(p) if p > 0 else float("-inf")


def _legacy_rms_criteria(a: Mapping[str, Any], heldout: str, thr: float) -> list[dict[str, Any]]:
    """The held-out stops' range- and mean-normalised RMSE of a legacy ``stop.nc`` (attributes
    ``a``), with the zero, constant and published nulls."""
    crit: list[dict[str, Any]] = []
    for norm, word in (("range", "range"), ("mean", "mean")):
        key = f"nrmse_{norm}_percent"
        crit.append(
            {
                "id": f"stop_rms_nrmse_{norm}",
                "description": f"RMS against speed of the held-out stops, RMSE / {word} of the measured "
                "curve",
                "scored_on": heldout,
                "exchangeable": True,
                "value": _attr(a, f"{key}_calibrated_heldout"),
                "unit": "%",
                "threshold": thr,
                "pass_if": "<=",
                "interval": None,
                "nulls": [
                    {"name": "zero", "value": _attr(a, f"{key}_zero_heldout")},
                    {"name": "constant_mean", "value": _attr(a, f"{key}_constant_heldout")},
                    {"name": "model_as_published", "value": _attr(a, f"{key}_published_heldout")},
                ],
            }
        )
    return crit


def _legacy_frequency_criterion(a: Mapping[str, Any], heldout: str, tol: float) -> dict[str, Any]:
    """The calibrated stops' dominant frequency against the held-out stops' of a legacy
    ``stop.nc``, with the published pad frequency as null; ``tol`` [%]."""
    f_meas = _attr(a, "dominant_frequency_measured_heldout")
    f_cal = _attr(a, "dominant_frequency_calibrated")
    f_pub = _attr(a, "published_pad_frequency")
    return {
        "id": "stop_dominant_frequency",
        "description": "dominant frequency of the calibrated stops' mean PSD, |predicted - measured| "
        "/ measured",
        "scored_on": heldout,
        "exchangeable": True,
        "value": 100.0 * abs(f_cal - f_meas) / f_meas,
        "unit": "%",
        "threshold": tol,
        "pass_if": "<=",
        "measured": f_meas,
        "predicted": f_cal,
        "measured_unit": "Hz",
        "nulls": [{"name": "published_pad_frequency", "value": 100.0 * abs(f_pub - f_meas) / f_meas}],
    }


def _legacy_band_criteria(ds: Any, a: Mapping[str, Any], criteria: Mapping[str, Any]) -> list[dict[str, Any]]:
    """PSD band levels of a legacy ``stop.nc``'s calibrated spectrum against the measured one,
    below, in and above the forcing band, with a flat spectrum of the measured power as null."""
    import json

    crit: list[dict[str, Any]] = []
    cal = json.loads(a.get("calibration", "{}"))
    tang = cal.get("tangential", {})
    if "psd_acc_tangential_sim" in ds and "band_low" in tang:
        f = ds["frequency"].values.astype(float)
        sim = ds["psd_acc_tangential_sim"].values.astype(float)
        meas = ds["psd_acc_tangential_exp"].values.astype(float)
        lo, hi = float(tang["band_low"]), float(tang["band_high"])
        top = float(f[-1])
        edges = [(f[1], lo), (lo, hi), (hi, min(2 * hi, top)), (min(2 * hi, top), top)]
        total = float(np.nansum(meas[f >= f[1]]))
        band_tol = float(criteria["psd_band_tolerance_db"])
        for b0, b1 in edges:
            if b1 <= b0:
                continue
            m = _band_db(f, meas, b0, b1)
            s = _band_db(f, sim, b0, b1)
            width = float(np.sum((f >= b0) & (f < b1)))
            flat = 10.0 * math.log10(total * width / max(1.0, float(np.sum(f >= f[1]))))
            where = (
                "in the forcing band" if (b0, b1) == (lo, hi) else ("below" if b1 <= lo else "above") + " it"
            )
            crit.append(
                {
                    "id": f"stop_psd_band_{b0:.0f}_{b1:.0f}",
                    "description": f"band level of the calibrated PSD {where}, |predicted - measured|",
                    "scored_on": "the mean PSD of all measured stops (training and held-out)",
                    "exchangeable": True,
                    "value": abs(s - m),
                    "unit": "dB",
                    "threshold": band_tol,
                    "pass_if": "<=",
                    "measured": m,
                    "predicted": s,
                    "measured_unit": "dB re 1 m2 s-4",
                    "nulls": [{"name": "flat_spectrum_of_the_measured_power", "value": abs(flat - m)}],
                }
            )
    return crit


def _legacy_drag_criteria(
    ds: Any, a: Mapping[str, Any], drags_path: str | Path | None, tol: float
) -> list[dict[str, Any]]:
    """Per drag speed of a legacy ``drags.nc``: the measured level in the calibrated drags'
    range widened by the run-to-run scatter, and the dominant frequency."""
    import xarray as xr

    crit: list[dict[str, Any]] = []
    if drags_path is None:
        return crit
    with xr.open_dataset(drags_path) as dd:
        dd = dd.load()
    stop_v = ds["speed_bin"].values.astype(float)
    stop_rms = ds["rms_acc_tangential_exp"].values.astype(float)
    f_stop = _attr(a, "dominant_frequency_measured_all")
    for i, v in enumerate(dd["drag_speed"].values.astype(float) if "drag_speed" in dd.dims else []):
        meas_runs = dd["rms_acc_tangential_exp_runs"].values[i].astype(float)
        sim_runs = dd["rms_acc_tangential_sim_runs"].values[i].astype(float)
        mdb = 20.0 * np.log10(meas_runs[np.isfinite(meas_runs) & (meas_runs > 0)])
        sdb = 20.0 * np.log10(sim_runs[np.isfinite(sim_runs) & (sim_runs > 0)])
        scatter = float(np.std(mdb, ddof=1)) if mdb.size > 1 else 0.0
        interval = [float(sdb.min()) - scatter, float(sdb.max()) + scatter] if sdb.size else [np.nan, np.nan]
        j = int(np.argmin(np.abs(stop_v - v)))
        crit.append(
            {
                "id": f"drag_level_v{v:g}",
                "description": f"mean measured 20 log10 RMS of the {v:g} km/h drags in the calibrated "
                "drags' "
                "range widened by the measured run-to-run scatter",
                "scored_on": f"{mdb.size} measured drags at {v:g} km/h",
                "exchangeable": False,
                "value": float(np.mean(mdb)) if mdb.size else float("nan"),
                "unit": "dB re 1 m s-2",
                "threshold": None,
                "pass_if": "in",
                "interval": interval,
                "measured": float(np.mean(mdb)) if mdb.size else float("nan"),
                "predicted": float(np.mean(sdb)) if sdb.size else float("nan"),
                "nulls": [
                    {
                        "name": "measured_stop_curve_at_the_drag_speed",
                        "value": 20.0 * math.log10(stop_rms[j]),
                    }
                ],
            }
        )
        fm = float(dd["dominant_frequency_exp"].values[i])
        fs_ = float(dd["dominant_frequency_sim"].values[i])
        crit.append(
            {
                "id": f"drag_frequency_v{v:g}",
                "description": f"dominant frequency of the {v:g} km/h drags, |predicted - measured| / "
                "measured",
                "scored_on": f"{mdb.size} measured drags at {v:g} km/h",
                "exchangeable": False,
                "value": 100.0 * abs(fs_ - fm) / fm,
                "unit": "%",
                "threshold": tol,
                "pass_if": "<=",
                "measured": fm,
                "predicted": fs_,
                "measured_unit": "Hz",
                "nulls": [{"name": "stop_dominant_frequency", "value": 100.0 * abs(f_stop - fm) / fm}],
            }
        )
    return crit


def legacy_document(
    stop_path: str | Path, drags_path: str | Path | None, criteria: Mapping[str, Any], source: str
) -> dict[str, Any]:
    """A ``brakefiv-validation/1`` document from the simulate stage's ``stop.nc`` (and
    ``drags.nc``), marked ``legacy`` (in-sample: its friction law was identified on all runs).

    Criteria: the range- and mean-normalised RMSE of the held-out stops (nulls: zero predictor,
    constant mean of the training runs, model as published), the dominant frequency (null: the
    published model's pad frequency), the PSD band levels of the calibrated against the measured
    spectrum in the forcing band, below and above it (null: a flat spectrum of the measured
    total power), and per drag speed the level (the measured mean inside the calibrated drags'
    range widened by the measured run-to-run scatter; null: the measured stop curve at that
    speed) and the dominant frequency (null: the stop's measured dominant frequency).
    ``criteria``: ``report.criteria`` (``frequency_tolerance`` [%], ``psd_band_tolerance_db``);
    ``source``: ``synthetic`` or ``files``.
    """
    import json

    import xarray as xr

    with xr.open_dataset(stop_path) as ds:
        ds = ds.load()
    a = dict(ds.attrs)
    if a.get("prediction") != "calibrated":
        return _published_document(a, str(stop_path), source)
    held = json.loads(a.get("heldout_runs", "[]"))
    runs = [int(x) for x in ds.attrs.get("runs", [])] if "runs" in ds.attrs else []
    thr = _attr(a, "rmse_threshold")
    crit: list[dict[str, Any]] = []
    heldout = f"held-out stops (runs {', '.join(str(r) for r in held[:3])}, ...)"
    crit += _legacy_rms_criteria(a, heldout, thr)
    tol = float(criteria["frequency_tolerance"])
    crit.append(_legacy_frequency_criterion(a, heldout, tol))
    crit += _legacy_band_criteria(ds, a, criteria)
    crit += _legacy_drag_criteria(ds, a, drags_path, tol)
    return {
        "schema": SCHEMA,
        "legacy": True,
        "campaign": a.get("campaign", ""),
        "temperature": float(a["ambient_temperature"]),
        "source": source,
        "training_runs": [r for r in runs if r not in held],
        "heldout_runs": held,
        "friction": {"path": str(stop_path), "fitted_on": "all runs of the condition (in-sample)"},
        "criteria": crit,
    }
