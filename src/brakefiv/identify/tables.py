"""Paper A Table 1 reproduction, ground-truth lookup and the paper's consistency check.

Only :func:`truth_friction` reads virtual-rig truth files, and only the table rule
calls it: the identification itself never sees the truth.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from brakefiv.errors import InputDataError
from brakefiv.identify.models import stribeck
from brakefiv.units import KMH_PER_MS

__all__ = [
    "MEASURES",
    "PARAMS",
    "consistency",
    "consistency_outputs",
    "eq1_max",
    "methods_table",
    "onset_speed",
    "paper_value",
    "read_paper_table",
    "table1",
    "table1_outputs",
    "to_markdown",
    "truth_friction",
    "velocity_readings",
]

PARAMS = ("mu_s", "mu_k", "alpha", "beta")
MEASURES = ("e_pct", "e_sum_pct", "r2_pct")


def read_paper_table(path: str | Path) -> pd.DataFrame:
    """Transcribed paper A Table 1 (``resources/paperA_table1.csv``)."""
    df = pd.read_csv(path)
    need = {"temperature", "parameter", "value", "reading"}
    if not need <= set(df.columns):
        raise InputDataError(f"{path}: needs columns {sorted(need)}, has {list(df.columns)}")
    return df


def paper_value(df: pd.DataFrame, temp: float, name: str, reading: str = "primary") -> float:
    sel = df[
        (df["temperature"].astype(float) == float(temp))
        & (df["parameter"] == name)
        & (df["reading"] == reading)
    ]
    return float(sel["value"].iloc[0]) if len(sel) else float("nan")


def _find_params(obj: Any) -> dict[str, float] | None:
    """First mapping (depth-first, preferring 'friction'/'stribeck' keys) holding all four parameters."""
    if isinstance(obj, Mapping):
        if all(p in obj and isinstance(obj[p], int | float) for p in PARAMS):
            return {p: float(obj[p]) for p in PARAMS}
        keys = sorted(
            obj, key=lambda k: 0 if any(s in str(k).lower() for s in ("stribeck", "friction")) else 1
        )
        for k in keys:
            found = _find_params(obj[k])
            if found:
                return found
    elif isinstance(obj, list):
        for x in obj:
            found = _find_params(x)
            if found:
                return found
    return None


def truth_friction(paths: Iterable[str | Path]) -> dict[str, Any] | None:
    """Mean (and spread) of the Stribeck parameters in the truth files of the stops.

    Returns ``None`` when there are no truth files (``files`` campaign) or they hold
    no Stribeck parameters.
    """
    found = []
    for p in paths:
        got = _find_params(json.loads(Path(p).read_text()))
        if got:
            found.append(got)
    if not found:
        return None
    return {
        "params": {p: float(np.mean([f[p] for f in found])) for p in PARAMS},
        "std": {p: float(np.std([f[p] for f in found])) for p in PARAMS},
        "n_files": len(found),
    }


def table1(
    summaries: Mapping[str, Mapping[str, Any]],
    paper: pd.DataFrame,
    truth: Mapping[str, Mapping[str, Any] | None],
) -> pd.DataFrame:
    """Rows (temperature, parameter) with paper value, ours with both spreads, truth, differences.

    ``ours`` is the refined estimate (the ``params.json`` contract); ``ga_best`` the
    best GA individual of the seed spread; e and R2 rows hold the fit measures.
    """
    rows = []
    for temp, s in summaries.items():
        tr = truth.get(temp)
        for name in (*PARAMS, *MEASURES):
            pv = paper_value(paper, float(temp), name)
            if name in PARAMS:
                ours = s["refined"]["params"][name]
                ga_best = s["ga_best"]["params"][name]
                seed = s["seed_spread"]["params"][name]
                run = s["run_spread"]["params"].get(name, {})
                boot = (s.get("bootstrap") or {}).get("params", {}).get(name, {})
                prof = (s.get("profile") or {}).get(name, {})
                ident = s["identifiability"][name]["identifiable"]
                tv = tr["params"][name] if tr else float("nan")
            else:
                ours = s["refined_fit"][name]
                ga_best = s["ga_best"]["fit"][name]
                seed = s["seed_spread"][name]
                run = s["run_spread"].get(name, {})
                boot, prof, ident, tv = {}, {}, None, float("nan")
            rows.append(
                {
                    "temperature": float(temp),
                    "parameter": name,
                    "paper": pv,
                    "ours": ours,
                    "ga_best": ga_best,
                    "seed_mean": seed.get("mean", math.nan),
                    "seed_std": seed.get("std", math.nan),
                    "seed_min": seed.get("min", math.nan),
                    "seed_max": seed.get("max", math.nan),
                    "seed_best": seed.get("best", math.nan),
                    "run_mean": run.get("mean", math.nan),
                    "run_std": run.get("std", math.nan),
                    "run_min": run.get("min", math.nan),
                    "run_max": run.get("max", math.nan),
                    "run_best": run.get("best", math.nan),
                    "bootstrap_std": boot.get("std", math.nan),
                    "profile_low": prof.get("low", math.nan),
                    "profile_high": prof.get("high", math.nan),
                    "identifiable": "" if ident is None else bool(ident),
                    "truth": tv,
                    "ours_minus_paper": ours - pv,
                    "ours_minus_truth": ours - tv,
                    "paper_minus_truth": pv - tv,
                }
            )
    return pd.DataFrame(rows)


def to_markdown(
    df: pd.DataFrame, digits: int = 4, title: str | None = None, notes: Iterable[str] = ()
) -> str:
    """Plain GitHub Markdown rendering of a table (no extra dependency)."""

    def cell(x: Any) -> str:
        if isinstance(x, bool | np.bool_):
            return "yes" if x else "no"
        if isinstance(x, float | np.floating):
            return "" if not np.isfinite(x) else f"{x:.{digits}g}"
        return str(x)

    lines = [f"## {title}", ""] if title else []
    cols = list(df.columns)
    lines.append("| " + " | ".join(cols) + " |")
    lines.append("|" + "|".join("---" for _ in cols) + "|")
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(cell(r[c]) for c in cols) + " |")
    notes = list(notes)
    if notes:
        lines += ["", *notes]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ consistency
def velocity_readings(friction_radius: float, wheel_radius: float) -> dict[str, float]:
    """Factors ``v = factor * V`` from vehicle speed ``V`` [km/h] to each reading of eq. (1)'s v."""
    return {
        "sliding speed at friction radius [m/s]": friction_radius / (KMH_PER_MS * wheel_radius),
        "vehicle speed [m/s]": 1.0 / KMH_PER_MS,
        "vehicle speed [km/h]": 1.0,
        "disc angular speed [rad/s]": 1.0 / (KMH_PER_MS * wheel_radius),
        "disc speed [rpm]": 60.0 / (2.0 * math.pi * KMH_PER_MS * wheel_radius),
    }


def eq1_max(theta: Iterable[float]) -> tuple[float, float]:
    """Maximum of eq. (1) over v >= 0 and its location (unit-free: scaling v rescales alpha, beta)."""
    mu_s, mu_k, alpha, beta = theta
    th = [mu_k, mu_s, alpha, beta]
    # dimensionless grid in beta v covers the tanh rise and the exponential decay
    x = np.concatenate([np.linspace(0.0, 10.0 / beta, 200001), np.linspace(10.0 / beta, 50.0 / alpha, 20001)])
    mu = stribeck(th, x)
    i = int(np.argmax(mu))
    return float(mu[i]), float(x[i])


def onset_speed(theta: Iterable[float], factor: float, top_speed: float, fraction: float) -> float:
    """Highest vehicle speed [km/h] below ``top_speed`` where the Stribeck excess reaches ``fraction``.

    Excess ``mu(V) - mu(V_top)`` relative to ``max mu - mu(V_top)``; ``fraction = 0.1``
    marks where the rise towards the static level becomes visible.
    """
    mu_s, mu_k, alpha, beta = theta
    th = [mu_k, mu_s, alpha, beta]
    vv = np.linspace(0.0, top_speed, 70001)
    mu = stribeck(th, factor * vv)
    span = mu.max() - mu[-1]
    if span <= 0:
        return float("nan")
    above = np.flatnonzero(mu - mu[-1] >= fraction * span)
    return float(vv[above.max()]) if above.size else float("nan")


def consistency(
    paper: pd.DataFrame,
    friction_radius: float,
    wheel_radius: float,
    top_speed: float = 70.0,
    max_tolerance: float = 0.03,
    rise_fraction: float = 0.1,
    rise_factor: float = 1.5,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Check Table 1 against the paper's own statements (issue 3, 'Consistency of the paper').

    Returns the table of checks and a summary (supported velocity reading, beta reading).
    """
    rows: list[dict[str, Any]] = []
    temps = sorted({float(t) for t in paper["temperature"]}, reverse=True)
    readings = velocity_readings(friction_radius, wheel_radius)
    maxima: dict[tuple[float, str], float] = {}
    for t in temps:
        for rd in ("primary", "alternative"):
            th = [paper_value(paper, t, p, rd if p == "beta" else "primary") for p in PARAMS]
            if not np.isfinite(th[3]):
                continue
            m, x = eq1_max(th)
            maxima[(t, rd)] = m
            meas = paper_value(paper, t, "mu_max_measured", "statement")
            rows.append(
                {
                    "check": "max of eq. (1) = measured maximum friction coefficient",
                    "temperature": t,
                    "reading": f"beta {rd} ({th[3]:g})",
                    "value": m,
                    "reference": meas,
                    "unit": "1",
                    "holds": bool(abs(m - meas) <= max_tolerance),
                    "note": (
                        f"difference {m - meas:+.3f} (tolerance {max_tolerance}); "
                        f"maximum at beta v = {x * th[3]:.3g}"
                    ),
                }
            )
    cold, warm = min(temps), max(temps)
    ms_w, ms_c = paper_value(paper, warm, "mu_s"), paper_value(paper, cold, "mu_s")
    rows.append(
        {
            "check": "low temperature reduces the static friction coefficient (Table 1 mu_s)",
            "temperature": cold,
            "reading": "Table 1",
            "value": ms_c - ms_w,
            "reference": 0.0,
            "unit": "1",
            "holds": bool(ms_c < ms_w),
            "note": f"mu_s {ms_w:g} at {warm:g} degC -> {ms_c:g} at {cold:g} degC",
        }
    )
    mm_w = paper_value(paper, warm, "mu_max_measured", "statement")
    mm_c = paper_value(paper, cold, "mu_max_measured", "statement")
    rows.append(
        {
            "check": "low temperature reduces the measured maximum friction coefficient (text)",
            "temperature": cold,
            "reading": "text",
            "value": mm_c - mm_w,
            "reference": 0.0,
            "unit": "1",
            "holds": bool(mm_c < mm_w),
            "note": f"{mm_w:g} -> {mm_c:g}",
        }
    )
    for rd in ("primary", "alternative"):
        if (warm, rd) in maxima and (cold, rd) in maxima:
            rows.append(
                {
                    "check": "low temperature reduces the maximum of eq. (1)",
                    "temperature": cold,
                    "reading": f"beta {rd}",
                    "value": maxima[(cold, rd)] - maxima[(warm, rd)],
                    "reference": 0.0,
                    "unit": "1",
                    "holds": bool(maxima[(cold, rd)] < maxima[(warm, rd)]),
                    "note": f"{maxima[(warm, rd)]:.3f} -> {maxima[(cold, rd)]:.3f}",
                }
            )
    for p in ("mu_k", "alpha"):
        a, b = paper_value(paper, warm, p), paper_value(paper, cold, p)
        rows.append(
            {
                "check": f"low temperature increases {p} (text)",
                "temperature": cold,
                "reading": "Table 1",
                "value": b - a,
                "reference": 0.0,
                "unit": "1" if p == "mu_k" else "velocity^-1",
                "holds": bool(b > a),
                "note": f"{a:g} -> {b:g}",
            }
        )
    score: dict[str, list[float]] = {}
    for t in temps:
        th = [paper_value(paper, t, p) for p in PARAMS]
        ref = paper_value(paper, t, "sharp_rise_speed", "statement")
        for name, f in readings.items():
            vq = onset_speed(th, f, top_speed, rise_fraction)
            ok = bool(np.isfinite(vq) and ref / rise_factor <= vq <= ref * rise_factor)
            score.setdefault(name, []).append(
                abs(math.log(vq / ref)) if np.isfinite(vq) and vq > 0 else math.inf
            )
            rows.append(
                {
                    "check": "sharp rise of mu near 30 km/h",
                    "temperature": t,
                    "reading": name,
                    "value": vq,
                    "reference": ref,
                    "unit": "km/h",
                    "holds": ok,
                    "note": (
                        f"speed below which mu exceeds mu(V={top_speed:g}) by {rise_fraction:.0%} of the "
                        f"Stribeck excess; holds within a factor {rise_factor}"
                    ),
                }
            )
    best = min(score, key=lambda k: float(np.mean(score[k])))
    beta_ok = {
        rd: float(
            np.mean(
                [abs(maxima[(t, rd)] - paper_value(paper, t, "mu_max_measured", "statement")) for t in temps]
            )
        )
        for rd in ("primary", "alternative")
        if all((t, rd) in maxima for t in temps)
    }
    info = {
        "supported_velocity_reading": best,
        "velocity_reading_scores": {k: float(np.mean(v)) for k, v in score.items()},
        "beta_reading_mean_abs_max_error": beta_ok,
        "friction_radius": friction_radius,
        "wheel_radius": wheel_radius,
    }
    return pd.DataFrame(rows), info


# ------------------------------------------------------------------ rule outputs
def methods_table(summaries: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """GA vs GA + least squares vs differential evolution, and the model comparison, per temperature."""
    rows = []
    for temp, s in summaries.items():
        g = s["ga_vs_de"]
        sp = s["seed_spread"]
        rows += [
            {
                "temperature": float(temp),
                "item": "GA best of seeds",
                "ssr": g["ga_best_ssr"],
                "evaluations": g["ga_evaluations"],
                "heldout_rmse": math.nan,
                "aic": math.nan,
                "bic": math.nan,
                "note": f"{sp['n']} seeds; SSR mean {sp['ssr']['mean']:.6g}, max {sp['ssr']['max']:.6g}",
            },
            {
                "temperature": float(temp),
                "item": "GA + least squares (params.json)",
                "ssr": g["refined_ssr"],
                "evaluations": math.nan,
                "heldout_rmse": math.nan,
                "aic": s["refined_fit"]["aic"],
                "bic": s["refined_fit"]["bic"],
                "note": "scipy.optimize.least_squares from the GA best",
            },
            {
                "temperature": float(temp),
                "item": "differential_evolution",
                "ssr": g["de_ssr"],
                "evaluations": g["de_evaluations"],
                "heldout_rmse": math.nan,
                "aic": math.nan,
                "bic": math.nan,
                "note": "same SSR and bounds, polish=False",
            },
        ]
        mc = s["model_comparison"]
        for name, rmse in mc["heldout_rmse"].items():
            rows.append(
                {
                    "temperature": float(temp),
                    "item": f"model {name}",
                    "ssr": math.nan,
                    "evaluations": math.nan,
                    "heldout_rmse": rmse,
                    "aic": math.nan,
                    "bic": math.nan,
                    "note": ("preferred on held-out " + mc["unit"] + "s") if name == mc["preferred"] else "",
                }
            )
    return pd.DataFrame(rows)


def table1_outputs(
    summaries: Mapping[str, Mapping[str, Any]],
    paper: pd.DataFrame,
    truth_files: list[str],
    outputs: Mapping[str, str],
    campaign: str,
) -> None:
    """Write ``paperA_table1.csv/.md`` and ``identify_methods.csv/.md`` (rule identify_table1)."""
    from brakefiv.io import write_csv, write_text

    truth: dict[str, Any] = {}
    for temp, s in summaries.items():
        mine = [p for p in truth_files if f"/T{temp}/" in str(p)]
        truth[temp] = truth_friction(mine) if mine else None
        _ = s
    df = table1(summaries, paper, truth)
    write_csv(df, outputs["csv"])
    notes = [
        "paper: Wang et al. 2026, Table 1 (resources/paperA_table1.csv; beta read as 15.62 | 2.3361).",
        "ours: least-squares refinement of the best GA seed on the pooled mu-v data (params.json);",
        "seed_*: spread over independent GA seeds (algorithm);",
        "run_*: spread over one identification per stop (data).",
        "truth: virtual-rig ground truth (mean over the stops' truth files; empty for a files campaign).",
        "e_pct / r2_pct: paper A's fit measures; e_sum_pct: sum|r| / sum|mu| (docs/identification.md).",
    ]
    show = df[
        [
            "temperature",
            "parameter",
            "paper",
            "ours",
            "seed_mean",
            "seed_std",
            "run_mean",
            "run_std",
            "bootstrap_std",
            "identifiable",
            "truth",
            "ours_minus_paper",
            "ours_minus_truth",
        ]
    ]
    write_text(
        outputs["md"], to_markdown(show, title=f"Paper A Table 1 reproduction ({campaign})", notes=notes)
    )
    mt = methods_table(summaries)
    write_csv(mt, outputs["methods"])
    write_text(outputs["methods_md"], to_markdown(mt, digits=6, title=f"Identification methods ({campaign})"))


def consistency_outputs(paper: pd.DataFrame, settings: Mapping[str, Any], outputs: Mapping[str, str]) -> None:
    """Write ``paperA_consistency.csv/.md`` (rule identify_consistency)."""
    from brakefiv.io import write_csv, write_text

    df, info = consistency(
        paper,
        friction_radius=float(settings["friction_radius"]),
        wheel_radius=float(settings["wheel_radius"]),
        top_speed=float(settings["top_speed"]),
        max_tolerance=float(settings["max_tolerance"]),
        rise_fraction=float(settings["rise_fraction"]),
        rise_factor=float(settings["rise_factor"]),
    )
    write_csv(df, outputs["csv"])
    scores = ", ".join(f"{k}: {v:.3g}" for k, v in info["velocity_reading_scores"].items())
    betas = ", ".join(f"{k}: {v:.3g}" for k, v in info["beta_reading_mean_abs_max_error"].items())
    notes = [
        f"Velocity reading best supported by the 30 km/h statement: **{info['supported_velocity_reading']}** "
        f"(mean |ln(V_onset / 30 km/h)|: {scores}).",
        f"Mean |max eq. (1) - measured maximum| per beta reading: {betas}.",
        f"Geometry: friction radius {info['friction_radius']} m (paper A sec. 2.2), wheel radius "
        f"{info['wheel_radius']} m (config identify.consistency; not given in paper A).",
    ]
    write_text(outputs["md"], to_markdown(df, title="Consistency of paper A Table 1", notes=notes))
