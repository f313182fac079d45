"""Paper A Table 1 reproduction, ground-truth lookup and the paper's consistency check.

:func:`reading_evidence` evaluates every split of the run-together beta cell of Table 1
(:func:`beta_splits`) against the quoted statements of the text (:data:`STATEMENTS`), one small
test per statement (:data:`STATEMENT_TESTS`) written as checks of the evidence engine
(:mod:`brakefiv.evidence`); the reading most statements support is the ``primary`` row of
``resources/paperA_table1.csv`` and the truth of campaign ``paper`` (docs/identification.md).

Only :func:`truth_friction` reads virtual-rig truth files, and only the table rule
calls it: the identification itself never sees the truth.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from brakefiv import laws
from brakefiv.errors import InputDataError
from brakefiv.evidence import Check
from brakefiv.units import KMH_PER_MS, sliding_speed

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

#: paper A's eq. (1) in the law registry; its parameters are those of Table 1
EQ1 = laws.LAWS["stribeck"]
#: Table 1's parameters: those of eq. (1)
PARAMS = EQ1.names
MEASURES = ("e_pct", "e_sum_pct", "r2_pct")


def read_paper_table(path: str | Path) -> pd.DataFrame:
    """Transcribed paper A Table 1 (``resources/paperA_table1.csv``).

    Parameters
    ----------
    path : str or pathlib.Path
        ``resources/paperA_table1.csv``.

    Returns
    -------
    pandas.DataFrame
        Columns ``temperature``, ``parameter``, ``reading``, ``value`` (and the text's statements).
    """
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
        order = [p for p in dict.fromkeys(paper["parameter"]) if p in PARAMS]  # the paper's row order
        for name in (*order, *MEASURES):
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


def _law(theta: laws.Friction | Iterable[float]) -> laws.Friction:
    """Eq. (1) as a law object; a sequence is ``[mu_s, mu_k, alpha, beta]`` (Table 1's order)."""
    if isinstance(theta, laws.Friction):
        return theta
    mu_s, mu_k, alpha, beta = (float(x) for x in theta)
    return laws.Friction.of("stribeck", {"mu_s": mu_s, "mu_k": mu_k, "alpha": alpha, "beta": beta})


def eq1_max(theta: laws.Friction | Iterable[float]) -> tuple[float, float]:
    """Maximum of eq. (1) over v >= 0 and its location (unit-free: scaling v rescales alpha, beta).

    ``theta``: the law (:class:`brakefiv.laws.Friction`) or ``[mu_s, mu_k, alpha, beta]``.
    """
    law = _law(theta)
    alpha, beta = law["alpha"], law["beta"]
    # dimensionless grid in beta v covers the tanh rise and the exponential decay
    x = np.concatenate([np.linspace(0.0, 10.0 / beta, 200001), np.linspace(10.0 / beta, 50.0 / alpha, 20001)])
    mu = law(x)
    i = int(np.argmax(mu))
    return float(mu[i]), float(x[i])


def onset_speed(
    theta: laws.Friction | Iterable[float], factor: float, top_speed: float, fraction: float
) -> float:
    """Highest vehicle speed [km/h] below ``top_speed`` where the Stribeck excess reaches ``fraction``.

    Excess ``mu(V) - mu(V_top)`` relative to ``max mu - mu(V_top)``; ``fraction = 0.1``
    marks where the rise towards the static level becomes visible. ``factor``: v of eq. (1)
    per km/h of vehicle speed.
    """
    law = _law(theta)
    vv = np.linspace(0.0, top_speed, 70001)
    mu = law(factor * vv)
    span = mu.max() - mu[-1]
    if span <= 0:
        return float("nan")
    above = np.flatnonzero(mu - mu[-1] >= fraction * span)
    return float(vv[above.max()]) if above.size else float("nan")


def _held(check: Check) -> dict[str, Any]:
    """The ``criterion`` and ``holds`` columns of a consistency row from its engine check."""
    return {"criterion": check.rule(), "holds": bool(check.holds)}


def _maximum_checks(
    paper: pd.DataFrame, temps: list[float], max_tolerance: float
) -> tuple[list[dict[str, Any]], dict[tuple[float, str], float]]:
    """The maximum of eq. (1) per temperature and beta reading against the measured maximum
    friction coefficient (within ``max_tolerance``); returns the rows and the maxima."""
    rows: list[dict[str, Any]] = []
    maxima: dict[tuple[float, str], float] = {}
    for t in temps:
        for rd in table_readings(paper):
            if not np.isfinite(paper_value(paper, t, "beta", rd)):
                continue
            th = reading_theta(paper, t, rd)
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
                    **_held(Check("max of eq. (1)", m, "in", (meas - max_tolerance, meas + max_tolerance))),
                    "note": (
                        f"difference {m - meas:+.3f} (tolerance {max_tolerance}); "
                        f"maximum at beta v = {x * th[3]:.3g}"
                    ),
                }
            )
    return rows, maxima


def _temperature_order_checks(
    paper: pd.DataFrame, temps: list[float], maxima: Mapping[tuple[float, str], float]
) -> list[dict[str, Any]]:
    """The paper's statements on the effect of low temperature (mu_s, measured maximum, maximum
    of eq. (1), mu_k, alpha), cold against warm."""
    rows: list[dict[str, Any]] = []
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
            **_held(Check("mu_s cold - warm", ms_c - ms_w, "<", 0.0)),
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
            **_held(Check("measured maximum cold - warm", mm_c - mm_w, "<", 0.0)),
            "note": f"{mm_w:g} -> {mm_c:g}",
        }
    )
    for rd in table_readings(paper):
        if (warm, rd) in maxima and (cold, rd) in maxima:
            rows.append(
                {
                    "check": "low temperature reduces the maximum of eq. (1)",
                    "temperature": cold,
                    "reading": f"beta {rd}",
                    "value": maxima[(cold, rd)] - maxima[(warm, rd)],
                    "reference": 0.0,
                    "unit": "1",
                    **_held(
                        Check("max eq. (1) cold - warm", maxima[(cold, rd)] - maxima[(warm, rd)], "<", 0.0)
                    ),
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
                **_held(Check(f"{p} cold - warm", b - a, ">", 0.0)),
                "note": f"{a:g} -> {b:g}",
            }
        )
    return rows


def _rise_checks(
    paper: pd.DataFrame,
    temps: list[float],
    readings: Mapping[str, float],
    top_speed: float,
    rise_fraction: float,
    rise_factor: float,
) -> tuple[list[dict[str, Any]], dict[str, list[float]]]:
    """The sharp rise of mu near 30 km/h per temperature and velocity reading; returns the rows
    and per reading the log errors of the onset speed."""
    rows: list[dict[str, Any]] = []
    score: dict[str, list[float]] = {}
    for t in temps:
        th = reading_law(paper, t, "primary")
        ref = paper_value(paper, t, "sharp_rise_speed", "statement")
        for name, f in readings.items():
            vq = onset_speed(th, f, top_speed, rise_fraction)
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
                    **_held(Check("rise speed", vq, "in", (ref / rise_factor, ref * rise_factor))),
                    "note": (
                        f"speed below which mu exceeds mu(V={top_speed:g}) by {rise_fraction:.0%} of the "
                        f"Stribeck excess; holds within a factor {rise_factor}"
                    ),
                }
            )
    return rows, score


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
    maxima_rows, maxima = _maximum_checks(paper, temps, max_tolerance)
    rows += maxima_rows
    rows += _temperature_order_checks(paper, temps, maxima)
    rise_rows, score = _rise_checks(paper, temps, readings, top_speed, rise_fraction, rise_factor)
    rows += rise_rows
    best = min(score, key=lambda k: float(np.mean(score[k])))
    beta_ok = {
        rd: float(
            np.mean(
                [abs(maxima[(t, rd)] - paper_value(paper, t, "mu_max_measured", "statement")) for t in temps]
            )
        )
        for rd in table_readings(paper)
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
    """Write ``paperA_table1.csv/.md`` and ``identify_methods.csv/.md`` (rule identify_table1).

    Parameters
    ----------
    summaries : Mapping
        Temperature -> the identify stage's summary.
    paper : pandas.DataFrame
        Transcribed Table 1 (:func:`read_paper_table`).
    truth_files : list of str
        Ground-truth files of a synthetic campaign (scorecard only; may be empty).
    outputs : Mapping[str, str]
        Paths of the CSV and Markdown outputs.
    campaign : str
        Campaign name.
    """
    from brakefiv.io import write_csv, write_text

    truth: dict[str, Any] = {}
    for temp, s in summaries.items():
        mine = [p for p in truth_files if f"/T{temp}/" in str(p)]
        truth[temp] = truth_friction(mine) if mine else None
        _ = s
    df = table1(summaries, paper, truth)
    write_csv(df, outputs["csv"])
    notes = [
        "paper: Wang et al. 2026, Table 1 (resources/paperA_table1.csv; beta: the adopted reading "
        + " / ".join(f"{paper_value(paper, float(t), 'beta'):g}" for t in summaries)
        + ", see paperA_table1_readings.csv).",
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


def consistency_outputs(
    paper: pd.DataFrame,
    settings: Mapping[str, Any],
    outputs: Mapping[str, str],
    beta_box: tuple[float, float],
) -> None:
    """Write ``paperA_consistency.csv/.md`` and ``paperA_table1_readings.csv/.md``.

    Rule ``identify_consistency``.

    Parameters
    ----------
    paper
        Transcribed Table 1 (:func:`read_paper_table`).
    settings
        Config ``identify.consistency``.
    outputs
        Paths ``csv``, ``md``, ``readings_csv``, ``readings_md``.
    beta_box
        GA interval of beta ``(L, L + U)`` [s m-1].
    """
    from brakefiv.io import write_csv, write_text

    ev, ev_info = reading_evidence(paper, settings, beta_box)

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
    write_csv(ev, outputs["readings_csv"])
    write_text(outputs["readings_md"], readings_markdown(ev, ev_info))


# ------------------------------------------------------------------ Table 1 readings
#: quoted statements of paper A (Wang et al. 2026) that the readings of Table 1 are tested on
STATEMENTS: dict[str, tuple[str, str]] = {
    "fig6_max": (
        "sec. 3.2 (Fig. 6)",
        "the maximum friction coefficients (static friction) during braking under the two temperature "
        "conditions are 0.81 and 0.71, respectively",
    ),
    "fig6_max_order": (
        "sec. 3.2 (Fig. 6)",
        "indicating that low environmental temperature reduces the braking friction coefficient",
    ),
    "fig6_sharp_rise": (
        "sec. 3.2 (Fig. 6)",
        "when the speed drops to approximately 30 km/h, the friction coefficient increases sharply",
    ),
    "negative_slope": (
        "abstract",
        "During the relatively low-speed braking phase, the friction coefficient exhibits an obvious "
        "negative-slope relationship with vehicle speed",
    ),
    "slope_cold_steepest": (
        "sec. 3.2 (Table 1)",
        "its increase indicates that the negative slope effect is more pronounced under low-temperature "
        "conditions",
    ),
    "slope_cold_below_30": (
        "sec. 3.1 (Fig. 3)",
        "Once the vehicle speed decreased to approximately 30 km/h, an abrupt rise in vibration amplitude "
        "was observed, with the enhancement being more pronounced under the low-temperature condition",
    ),
    "fig3_fig5_cold_stronger": (
        "sec. 3.1 (Figs 3, 5) and sec. 5",
        "the braking friction-induced vibration and noise under the low-temperature condition of -20 degC "
        "exhibit higher intensity",
    ),
    "fig14_stick_slip": (
        "sec. 4.2 (Fig. 14)",
        "the brake pad undergoes stick-slip oscillation at both environmental temperatures",
    ),
    "fig14_cold_stronger": (
        "sec. 4.2 (Fig. 14)",
        "low temperatures intensify disc-pad stick-slip vibration in the low-speed regime",
    ),
    "fig12_high_speed_mu": (
        "sec. 4.2 (Fig. 12)",
        "a decrease in environmental temperature leads to an increase in the dynamic friction coefficient "
        "mu_k during the high-speed braking phase",
    ),
    "abstract_high_speed_mu": (
        "abstract",
        "as the environmental temperature decreases, the dynamic friction coefficient increases during the "
        "relatively high-speed braking phase",
    ),
    "ga_box": (
        "sec. 3.2 (eq. 2)",
        "the lower bounds L = [0.3, 0.5, 0.1, 0.1] and parameter ranges were predefined as "
        "U = [0.2, 1.5, 9.9, 29.9]",
    ),
    "fig8_fit": (
        "sec. 3.2 (Fig. 8, Table 1)",
        "the relative error remains consistently below 5%, while the coefficient of determination R2 "
        "exceeds 90%",
    ),
    "table_decimals": (
        "Table 1",
        "mu_s, mu_k and alpha are printed with four decimals in both columns",
    ),
}


def beta_splits(cell: str) -> list[tuple[str, str]]:
    """Every split of a run-together table cell into two numbers (left column, right column).

    ``"15.622.3361"`` gives ``15. | 622.3361``, ``15.6 | 22.3361``, ``15.62 | 2.3361`` and
    ``15.622 | .3361``: each part must parse as a number with at most one decimal point.
    """
    out = []
    for i in range(1, len(cell)):
        a, b = cell[:i], cell[i:]
        if a.count(".") > 1 or b.count(".") > 1:
            continue
        try:
            float(a), float(b)
        except ValueError:
            continue
        if a.strip(".") and b.strip("."):
            out.append((a, b))
    return out


def table_readings(paper: pd.DataFrame) -> list[str]:
    """Readings of the beta row in the transcribed table: ``primary`` first, then the named variants."""
    names = list(dict.fromkeys(paper.loc[paper["parameter"] == "beta", "reading"].astype(str)))
    return sorted(names, key=lambda n: (n != "primary", n))


def reading_theta(paper: pd.DataFrame, temp: float, reading: str) -> list[float]:
    """``[mu_s, mu_k, alpha, beta]`` of one temperature with the beta of ``reading``."""
    law = reading_law(paper, temp, reading)
    return [law["mu_s"], law["mu_k"], law["alpha"], law["beta"]]


def reading_law(paper: pd.DataFrame, temp: float, reading: str) -> laws.Friction:
    """Eq. (1) of one temperature of Table 1 with the beta of ``reading`` (the other parameters
    from the ``primary`` rows), as a law object (v = sliding speed in m/s)."""
    vals = {p: paper_value(paper, temp, p, reading if p == "beta" else "primary") for p in EQ1.names}
    return laws.Friction.of("stribeck", vals)


def eq1_slope(theta: laws.Friction | Iterable[float], v: np.ndarray) -> np.ndarray:
    """Slope ``d mu / d v`` of eq. (1) [velocity^-1] at ``v > 0``."""
    return _law(theta).slope(v)


def _decimals(s: str) -> int:
    return len(s.split(".", 1)[1]) if "." in s else 0


@dataclass
class _ReadingContext:
    """What the statement tests of one Table 1 reading see: its laws per temperature (v of
    eq. (1) = sliding speed in m/s), the grid of vehicle speeds and the settings."""

    paper: pd.DataFrame
    laws: dict[float, laws.Friction]
    split: str
    kmh: float  #: sliding speed [m/s] per km/h of vehicle speed
    speeds: np.ndarray  #: vehicle speeds [km/h] of the slope scans
    top: float
    tol: float
    frac: float
    fac: float
    beta_box: tuple[float, float]

    @property
    def temps(self) -> list[float]:
        return sorted(self.laws, reverse=True)

    @property
    def warm(self) -> float:
        return max(self.laws)

    @property
    def cold(self) -> float:
        return min(self.laws)

    def statement(self, name: str, temp: float) -> float:
        return paper_value(self.paper, temp, name, "statement")

    def mu(self, temp: float, v_kmh: float) -> float:
        return float(self.laws[temp](np.array([v_kmh * self.kmh]))[0])

    def slope(self, temp: float, v_kmh: np.ndarray) -> np.ndarray:
        return np.asarray(self.laws[temp].slope(np.asarray(v_kmh) * self.kmh), dtype=float)

    def steepest(self, temp: float, below_kmh: float | None = None) -> float:
        v = self.speeds if below_kmh is None else self.speeds[self.speeds <= below_kmh]
        return float(max(0.0, -self.slope(temp, v).min()))


#: one evidence row of a statement: (temperature, quantity, unit, the paper's number, the check)
_Row = tuple[float, str, str, float, Check]


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0 else float("nan")


def _t_fig6_max(c: _ReadingContext) -> list[_Row]:
    out = []
    for t in c.temps:
        ref = c.statement("mu_max_measured", t)
        mx = eq1_max(c.laws[t])[0]
        out.append(
            (
                t,
                "max of eq. (1) over v",
                "1",
                ref,
                Check("max of eq. (1)", mx, "in", (ref - c.tol, ref + c.tol)),
            )
        )
    return out


def _t_fig6_max_order(c: _ReadingContext) -> list[_Row]:
    ref = c.statement("mu_max_measured", c.cold) - c.statement("mu_max_measured", c.warm)
    d = eq1_max(c.laws[c.cold])[0] - eq1_max(c.laws[c.warm])[0]
    return [(c.cold, "max eq. (1) cold - warm", "1", ref, Check("max eq. (1) cold - warm", d, "<", 0.0))]


def _t_fig6_sharp_rise(c: _ReadingContext) -> list[_Row]:
    out = []
    for t in c.temps:
        ref = c.statement("sharp_rise_speed", t)
        vq = onset_speed(c.laws[t], c.kmh, c.top, c.frac)
        q = f"speed below which mu exceeds mu({c.top:g} km/h) by {c.frac:.0%} of the Stribeck excess"
        out.append(
            (t, q, "km/h", ref, Check("rise speed", vq, "in", (ref / c.fac, ref * c.fac), unit="km/h"))
        )
    return out


def _t_negative_slope(c: _ReadingContext) -> list[_Row]:
    q = f"steepest negative slope -d mu/dv below {c.top:g} km/h"
    return [(t, q, "s m-1", float("nan"), Check(q, c.steepest(t), ">", 0.0, unit="s m-1")) for t in c.temps]


def _t_slope_cold_steepest(c: _ReadingContext) -> list[_Row]:
    r = _ratio(c.steepest(c.cold), c.steepest(c.warm))
    q = "steepest negative slope, cold / warm"
    return [(c.cold, q, "1", float("nan"), Check(q, r, ">", 1.0))]


def _low_stage(c: _ReadingContext) -> tuple[float, float]:
    """The low-speed stage of Figs 3 and 14: from the Figs 14-15 speed to the sharp-rise speed [km/h]."""
    return c.statement("stick_slip_speed", c.cold), c.statement("sharp_rise_speed", c.cold)


def _t_slope_cold_below_30(c: _ReadingContext) -> list[_Row]:
    v_lo, v_hi = _low_stage(c)
    mean = {t: (c.mu(t, v_lo) - c.mu(t, v_hi)) / ((v_hi - v_lo) * c.kmh) for t in c.temps}
    q = f"mean negative slope (mu({v_lo:g}) - mu({v_hi:g} km/h)) / dv, cold / warm"
    return [(c.cold, q, "1", float("nan"), Check(q, _ratio(mean[c.cold], mean[c.warm]), ">", 1.0))]


def _t_fig3_fig5_cold_stronger(c: _ReadingContext) -> list[_Row]:
    _, v_hi = _low_stage(c)
    r = _ratio(c.steepest(c.cold, v_hi), c.steepest(c.warm, v_hi))
    q = f"pad-mode de-damping N max|d mu/dv| below {v_hi:g} km/h, cold / warm"
    return [(c.cold, q, "1", float("nan"), Check(q, r, ">", 1.0))]


def _t_fig14_stick_slip(c: _ReadingContext) -> list[_Row]:
    v_lo, _ = _low_stage(c)
    q = f"d mu/dv at {v_lo:g} km/h"
    return [
        (
            t,
            q,
            "s m-1",
            float("nan"),
            Check(q, float(c.slope(t, np.array([v_lo]))[0]), "<", 0.0, unit="s m-1"),
        )
        for t in c.temps
    ]


def _t_fig14_cold_stronger(c: _ReadingContext) -> list[_Row]:
    v_lo, _ = _low_stage(c)
    s8 = {t: float(c.slope(t, np.array([v_lo]))[0]) for t in c.temps}
    ratio = s8[c.cold] / s8[c.warm] if s8[c.warm] < 0 else float("nan")
    q = f"d mu/dv at {v_lo:g} km/h, cold / warm"
    # a ratio > 1 with a negative warm slope means both are negative and the cold one is steeper
    return [(c.cold, q, "1", float("nan"), Check(q, ratio, ">", 1.0))]


def _t_high_speed_mu(speed: Callable[[_ReadingContext], float]) -> Callable[[_ReadingContext], list[_Row]]:
    def test(c: _ReadingContext) -> list[_Row]:
        vq = speed(c)
        d = c.mu(c.cold, vq) - c.mu(c.warm, vq)
        q = f"mu({vq:g} km/h) cold - warm"
        return [(c.cold, q, "1", float("nan"), Check(q, d, ">", 0.0))]

    return test


def _t_ga_box(c: _ReadingContext) -> list[_Row]:
    return [
        (t, "beta", "s m-1", float("nan"), Check("beta", c.laws[t]["beta"], "in", c.beta_box))
        for t in c.temps
    ]


def _t_fig8_fit(c: _ReadingContext) -> list[_Row]:
    q = "Table 1 e (not computable from eq. (1) alone)"
    return [(t, q, "%", 5.0, Check("Table 1 e", paper_value(c.paper, t, "e_pct"), "<", 5.0)) for t in c.temps]


def _t_table_decimals(c: _ReadingContext) -> list[_Row]:
    a, b = c.split.split(" / ")
    q = "decimals of the warm | cold parts (warm * 10 + cold)"
    return [(c.cold, q, "1", 44.0, Check(q, 10 * _decimals(a) + _decimals(b), "==", 44.0))]


#: statement id -> its test on one reading (every statement of :data:`STATEMENTS` has one)
STATEMENT_TESTS: dict[str, Callable[[_ReadingContext], list[_Row]]] = {
    "fig6_max": _t_fig6_max,
    "fig6_max_order": _t_fig6_max_order,
    "fig6_sharp_rise": _t_fig6_sharp_rise,
    "negative_slope": _t_negative_slope,
    "slope_cold_steepest": _t_slope_cold_steepest,
    "slope_cold_below_30": _t_slope_cold_below_30,
    "fig3_fig5_cold_stronger": _t_fig3_fig5_cold_stronger,
    "fig14_stick_slip": _t_fig14_stick_slip,
    "fig14_cold_stronger": _t_fig14_cold_stronger,
    "fig12_high_speed_mu": _t_high_speed_mu(lambda c: c.statement("high_speed", c.cold)),
    "abstract_high_speed_mu": _t_high_speed_mu(lambda c: c.top),
    "ga_box": _t_ga_box,
    "fig8_fit": _t_fig8_fit,
    "table_decimals": _t_table_decimals,
}


def _split_of(
    paper: pd.DataFrame,
    readings: list[str],
    cell: str,
    splits: list[tuple[str, str]],
    warm: float,
    cold: float,
) -> dict[str, str]:
    """The split of the extracted beta cell that each reading of Table 1 is; InputDataError
    for a reading that is no split, or a split without a reading."""
    split_of: dict[str, str] = {}
    for rd in readings:
        bw, bc = paper_value(paper, warm, "beta", rd), paper_value(paper, cold, "beta", rd)
        match = [s for s in splits if float(s[0]) == bw and float(s[1]) == bc]
        if not match:
            raise InputDataError(
                f"Table 1 reading {rd!r}: beta {bw:g} / {bc:g} is not a split of the cell {cell!r}"
            )
        split_of[rd] = f"{match[0][0]} / {match[0][1]}"
    missing = [f"{a} / {b}" for a, b in splits if f"{a} / {b}" not in split_of.values()]
    if missing:
        raise InputDataError(f"resources Table 1: no reading for the split(s) {missing} of {cell!r}")
    return split_of


def _statement_rows(
    paper: pd.DataFrame,
    rd: str,
    split: str,
    temps: list[float],
    settings: Mapping[str, Any],
    beta_box: tuple[float, float],
) -> list[dict[str, Any]]:
    """The rows of one reading ``rd``: every statement's checks (:data:`STATEMENT_TESTS`) on
    the reading's laws."""
    top = float(settings["top_speed"])
    rows: list[dict[str, Any]] = []
    ctx = _ReadingContext(
        paper=paper,
        laws={t: reading_law(paper, t, rd) for t in temps},
        split=split,
        kmh=float(sliding_speed(1.0, float(settings["friction_radius"]), float(settings["wheel_radius"]))),
        speeds=np.linspace(top / 70000.0, top, 70000),
        top=top,
        tol=float(settings["max_tolerance"]),
        frac=float(settings["rise_fraction"]),
        fac=float(settings["rise_factor"]),
        beta_box=(float(beta_box[0]), float(beta_box[1])),
    )
    for sid, test in STATEMENT_TESTS.items():
        src, quote = STATEMENTS[sid]
        for temp, qty, unit, ref, chk in test(ctx):
            rows.append(
                {
                    "reading": rd,
                    "split": split,
                    "statement": sid,
                    "source": src,
                    "quote": quote,
                    "temperature": temp,
                    "quantity": qty,
                    "unit": unit,
                    "value": float(chk.value),
                    "paper_value": float(ref),
                    "criterion": chk.rule(),
                    "holds": bool(chk.holds),
                }
            )
    return rows


def reading_evidence(
    paper: pd.DataFrame,
    settings: Mapping[str, Any],
    beta_box: tuple[float, float],
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Evaluate every beta reading of Table 1 against every statement of :data:`STATEMENTS`.

    Each statement's test (:data:`STATEMENT_TESTS`) gives checks of the evidence engine
    (:class:`brakefiv.evidence.Check`); a row holds when its check does.

    Parameters
    ----------
    paper
        Transcribed Table 1 with its readings and the text's numbers
        (``resources/paperA_table1.csv``, :func:`read_paper_table`).
    settings
        Config ``identify.consistency``: ``friction_radius`` and ``wheel_radius`` [m] (v of
        eq. (1) = sliding speed at the friction radius [m s-1]), ``top_speed`` [km/h],
        ``max_tolerance`` [1], ``rise_fraction``, ``rise_factor`` and ``beta_cell`` (the
        extracted text of the beta row).
    beta_box
        GA search interval of beta ``(L, L + U)`` [s m-1] (config ``identify.bounds.stribeck``).

    Returns
    -------
    table
        One row per reading x statement (x temperature where the statement is per
        temperature): ``reading, split, statement, source, quote, temperature, quantity, unit,
        value, paper_value, criterion, holds, decides`` (``decides``: the statement holds for
        some readings and fails for others).
    info
        ``holds`` and ``decides`` counts per reading, the ``adopted`` reading (most
        deciding statements hold) and the splits of ``beta_cell``.

    Raises
    ------
    InputDataError
        If a split of ``beta_cell`` has no reading in the table, or a reading's beta values
        are not a split of the cell.
    """
    cell = str(settings["beta_cell"])
    splits = beta_splits(cell)
    temps = sorted({float(t) for t in paper["temperature"]}, reverse=True)
    warm, cold = max(temps), min(temps)
    readings = table_readings(paper)
    split_of = _split_of(paper, readings, cell, splits, warm, cold)
    rows: list[dict[str, Any]] = []
    for rd in readings:
        rows += _statement_rows(paper, rd, split_of[rd], temps, settings, beta_box)

    df = pd.DataFrame(rows)
    # a statement decides between readings when it holds for some and fails for others
    split_holds = df.groupby(["statement", "temperature"])["holds"].transform("nunique") > 1
    df["decides"] = split_holds.to_numpy()
    dec = df[df["decides"]]
    score = {rd: int(dec.loc[dec["reading"] == rd, "holds"].sum()) for rd in readings}
    adopted = max(readings, key=lambda r: (score[r], r == "primary"))
    info = {
        "beta_cell": cell,
        "splits": [f"{a} / {b}" for a, b in splits],
        "split_of": split_of,
        "holds": score,
        "deciding_statements": int(len(dec) / max(1, len(readings))),
        "non_deciding": sorted(set(df["statement"]) - set(dec["statement"])),
        "adopted": adopted,
        "adopted_split": split_of[adopted],
    }
    return df, info


def readings_markdown(ev: pd.DataFrame, info: Mapping[str, Any]) -> str:
    """Markdown of :func:`reading_evidence`: holds per reading x statement, then every row."""
    key = ev["statement"] + ev["temperature"].map(lambda t: f" ({t:g} degC)")
    piv = (
        ev.assign(item=key, mark=ev["holds"].map({True: "holds", False: "fails"}))
        .pivot_table(index="item", columns="split", values="mark", aggfunc="first", sort=False)
        .reset_index()
    )
    counts = ", ".join(f"{info['split_of'][r]}: {n}" for r, n in info["holds"].items())
    notes = [
        f"Extracted beta cell {info['beta_cell']!r}; its splits: {', '.join(info['splits'])}.",
        f"Deciding statements that hold ({info['deciding_statements']} per reading): {counts}.",
        f"Adopted (most deciding statements hold): **{info['adopted_split']}** "
        f"(reading {info['adopted']!r}).",
        "Statements that hold for all readings or for none do not decide: "
        + ", ".join(info["non_deciding"])
        + ".",
    ]
    full = ev[["split", "statement", "temperature", "quantity", "value", "paper_value", "criterion", "holds"]]
    return (
        to_markdown(piv, title="Paper A Table 1: beta readings against the text", notes=notes)
        + "\n"
        + to_markdown(full, title="Evidence rows")
    )
