"""Testable claims of paper A sections 4.2 and 5 (Wang et al. 2026), checked on our runs.

Each claim compares the coldest with the warmest identified temperature of a campaign
(paper A: -20 and 20 degC). A claim that needs two temperatures, or a stop condition,
is "not testable" when the campaign lacks them. Nothing is tuned to make a claim hold.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv.simulate.model import Friction

RMSE_CLAIM = (
    "Simulation matches the measured stop vibration (paper: RMSE 6.08 % at 20 degC, 7.95 % at -20 degC)"
)
COLUMNS = [
    "id",
    "section",
    "claim",
    "quantity",
    "units",
    "T_warm",
    "value_warm",
    "T_cold",
    "value_cold",
    "criterion",
    "holds",
]


def _row(
    cid: str,
    section: str,
    claim: str,
    quantity: str,
    units: str,
    tw: float,
    vw: float,
    tc: float,
    vc: float,
    criterion: str,
    holds: Any,
) -> dict:
    if isinstance(holds, bool | np.bool_):
        holds = "yes" if holds else "no"
    return dict(
        zip(COLUMNS, [cid, section, claim, quantity, units, tw, vw, tc, vc, criterion, holds], strict=True)
    )


def build_claims(
    constant: dict[tuple[float, float], xr.Dataset],
    stops: dict[float, xr.Dataset],
    sweep: xr.Dataset,
    identified: dict[float, Friction],
    cfg: dict[str, Any],
    onset: list[dict[str, Any]] | None = None,
) -> pd.DataFrame:
    """Claims table. ``constant[(temp, speed)]`` are the constant-speed runs,
    ``stops[temp]`` the rig-configuration decelerations, ``cfg`` the simulate section."""
    cc = cfg["claims"]
    hi, lo = float(cfg["constant"]["high_speed"]), float(cfg["constant"]["low_speed"])
    temps = sorted(identified)
    rows: list[dict] = []
    nan = float("nan")
    two = len(temps) >= 2
    tw, tc = (temps[-1], temps[0]) if two else (temps[0], nan)

    def cmp(cid: str, section: str, claim: str, get, quantity: str, units: str) -> None:
        if not two:
            rows.append(
                _row(
                    cid,
                    section,
                    claim,
                    quantity,
                    units,
                    tw,
                    get(tw),
                    nan,
                    nan,
                    "cold > warm",
                    "not testable (one temperature)",
                )
            )
            return
        vw, vc = get(tw), get(tc)
        rows.append(_row(cid, section, claim, quantity, units, tw, vw, tc, vc, "cold > warm", bool(vc > vw)))

    # --- section 4.2, Fig. 11 (deceleration, rig configuration)
    def stop_rms(t: float) -> float:
        ds = stops.get(t)
        return float(np.sqrt(np.mean(ds["pad_acceleration"].values ** 2))) if ds is not None else nan

    if all(t in stops for t in temps[:1] + temps[-1:]):
        cmp(
            "A4.2-1",
            "4.2 / Fig. 11",
            "Simulated pad tangential vibration over the stop is more severe at low temperature",
            stop_rms,
            "RMS pad tangential acceleration over the whole stop",
            "m s-2",
        )
    for t in temps:
        ds = stops.get(t)
        if ds is None:
            rows.append(
                _row(
                    f"A4.2-2@{t:g}",
                    "4.2 / Fig. 11",
                    "Simulated stop vibration rises suddenly at low speed",
                    "ratio",
                    "1",
                    t,
                    nan,
                    nan,
                    nan,
                    "",
                    "not testable (no stop)",
                )
            )
            rows.append(
                _row(
                    f"A4.2-3@{t:g}",
                    "4.2 / Fig. 11",
                    RMSE_CLAIM,
                    "NRMSE",
                    "%",
                    t,
                    nan,
                    nan,
                    nan,
                    "",
                    "not testable (no stop)",
                )
            )
            continue
        v = ds["speed"].values
        a = ds["pad_acceleration"].values
        low = v < cc["low_speed_threshold"]
        ratio = (
            float(np.sqrt(np.mean(a[low] ** 2)) / np.sqrt(np.mean(a[~low] ** 2)))
            if low.any() and (~low).any()
            else nan
        )
        rows.append(
            _row(
                f"A4.2-2@{t:g}",
                "4.2 / Fig. 11",
                "Simulated stop vibration rises suddenly at low speed",
                f"RMS(v < {cc['low_speed_threshold']:g} km/h) / RMS(v >= {cc['low_speed_threshold']:g} km/h)",
                "1",
                t,
                ratio,
                nan,
                nan,
                f"> {cc['jump_ratio']:g}",
                bool(ratio > cc["jump_ratio"]),
            )
        )
        e = float(ds.attrs["nrmse_range_percent"])
        rows.append(
            _row(
                f"A4.2-3@{t:g}",
                "4.2 / Fig. 11",
                RMSE_CLAIM,
                "range-normalised RMSE of the RMS-vs-speed curve",
                "%",
                t,
                e,
                nan,
                nan,
                f"<= {cc['rmse_threshold']:g} %",
                bool(e <= cc["rmse_threshold"]),
            )
        )

    def meas(speed: float, name: str):
        return lambda t: float(constant[(t, speed)].attrs[name]) if (t, speed) in constant else nan

    cmp(
        "A4.2-4",
        "4.2 / Fig. 12",
        f"Pad tangential vibration at {hi:g} km/h increases at low temperature",
        meas(hi, "rms_pad"),
        "RMS pad tangential acceleration",
        "m s-2",
    )
    cmp(
        "A4.2-5",
        "4.2 / Fig. 13",
        f"Wheelset torsional vibration at {hi:g} km/h is greater at low temperature",
        meas(hi, "rms_wheel"),
        "RMS wheelset torsional acceleration",
        "rad s-2",
    )
    cmp(
        "A4.2-6",
        "4.2 / Fig. 13",
        f"Disc torsional vibration at {hi:g} km/h is greater at low temperature",
        meas(hi, "rms_disc"),
        "RMS disc torsional acceleration",
        "rad s-2",
    )
    for t in temps:
        sf = meas(lo, "stick_fraction")(t)
        rows.append(
            _row(
                f"A4.2-7@{t:g}",
                "4.2 / Fig. 14",
                f"The pad undergoes stick-slip at {lo:g} km/h",
                "stick fraction (|v_r| < tol v_r0)",
                "1",
                t,
                sf,
                nan,
                nan,
                "> 0",
                bool(sf > 0),
            )
        )
    cmp(
        "A4.2-8",
        "4.2 / Fig. 14",
        f"Sliding-phase velocity amplitude at {lo:g} km/h is larger at low temperature",
        meas(lo, "slide_amplitude"),
        "half peak-to-peak pad velocity",
        "m s-1",
    )
    cmp(
        "A4.2-9",
        "4.2 / Fig. 15",
        f"Pad tangential vibration at {lo:g} km/h is greater at low temperature",
        meas(lo, "rms_pad"),
        "RMS pad tangential acceleration",
        "m s-2",
    )
    cmp(
        "A4.2-10",
        "4.2 / Fig. 15",
        f"Wheelset torsional vibration at {lo:g} km/h is greater at low temperature",
        meas(lo, "rms_wheel"),
        "RMS wheelset torsional acceleration",
        "rad s-2",
    )
    cmp(
        "A4.2-11",
        "4.2 / Fig. 15",
        f"Disc torsional vibration at {lo:g} km/h is greater at low temperature",
        meas(lo, "rms_disc"),
        "RMS disc torsional acceleration",
        "rad s-2",
    )

    # --- section 5 (conclusions)
    for t in temps:
        rh, rl = meas(hi, "rms_pad")(t), meas(lo, "rms_pad")(t)
        rows.append(
            _row(
                f"A5-1@{t:g}",
                "5 (1), (3)",
                f"Vibration is much stronger at low speed ({lo:g} km/h) than at high speed ({hi:g} km/h)",
                f"RMS pad acc. at {lo:g} / at {hi:g} km/h",
                "1",
                t,
                rl / rh if rh > 0 else float("inf"),
                nan,
                nan,
                f"> {cc['jump_ratio']:g}",
                bool(rl > cc["jump_ratio"] * rh),
            )
        )
    for k, word, sign in (
        ("mu_k", "dynamic friction coefficient mu_k rises", 1),
        ("alpha", "decay factor alpha rises", 1),
        ("mu_s", "static friction coefficient mu_s falls", -1),
    ):
        if two:
            vw, vc = getattr(identified[tw], k), getattr(identified[tc], k)
            rows.append(
                _row(
                    f"A5-2-{k}",
                    "5 (2) (input)",
                    f"At low temperature the identified {word}",
                    k,
                    "s m-1" if k == "alpha" else "1",
                    tw,
                    vw,
                    tc,
                    vc,
                    "cold > warm" if sign > 0 else "cold < warm",
                    bool(sign * (vc - vw) > 0),
                )
            )
    for name, spd in (("rms_pad", hi), ("rms_pad", lo)):
        y = sweep[name].sel(speed=spd).values
        t = sweep["temperature"].values
        d = np.diff(y)
        mono = bool(np.all(d <= 0))
        rows.append(
            _row(
                f"A5-3@{spd:g}",
                "5 (3) / Figs 13, 15 sweep",
                f"A temperature drop raises the pad vibration at {spd:g} km/h (over the sweep)",
                f"RMS pad acc. at {t.min():g} / at {t.max():g} degC; monotone: {mono}",
                "1",
                float(t.max()),
                float(y[-1]),
                float(t.min()),
                float(y[0]),
                "non-increasing in T",
                mono,
            )
        )
    # --- sec. 4.1: linear stability vs onset of self-excited vibration (not shown in the paper)
    for o in onset or []:
        t = o["temperature"]
        sub = o["subcritical_speeds"]
        rows.append(
            _row(
                f"A4.1-1@{t:g}",
                "4.1 (stability, bifurcation)",
                "The linear stability boundary predicts the onset of self-excited vibration (small start)",
                "share of speeds where linear instability = nonlinear self-excitation"
                + (
                    f"; subcritical (large start only) at {', '.join(f'{x:g}' for x in sub)} km/h"
                    if sub
                    else ""
                ),
                "1",
                t,
                o["agree_small"],
                nan,
                nan,
                "= 1",
                bool(o["agree_small"] == 1.0),
            )
        )
    df = pd.DataFrame(rows, columns=COLUMNS)
    notes: dict[str, str] = {}
    groups = ((hi, ["A4.2-4", "A4.2-5", "A4.2-6"]), (lo, ["A4.2-8", "A4.2-9", "A4.2-10", "A4.2-11"]))
    for speed, ids in groups:
        tg = [(t, float(constant[(t, speed)].attrs["growth_rate"])) for t in temps if (t, speed) in constant]
        if not tg:
            continue
        g = [x for _, x in tg]
        rates = ", ".join(f"{x:.3g} at {t:g} degC" for t, x in tg)
        if all(x < 0 for x in g):
            note = (
                f"steady sliding linearly stable at all temperatures (max Re lambda {rates} 1/s): "
                "RMS is the decaying start transient"
            )
        elif all(x > 0 for x in g):
            note = f"self-excited at all temperatures (max Re lambda {rates} 1/s): limit cycles compared"
        else:
            note = f"stable at some temperatures, unstable at others (max Re lambda {rates} 1/s)"
        notes.update(dict.fromkeys(ids, note))
    df["note"] = df["id"].map(notes).fillna("")
    return df


def to_markdown(df: pd.DataFrame) -> str:
    """A plain markdown table (no optional dependency)."""

    def f(x: Any) -> str:
        if isinstance(x, float):
            return "" if np.isnan(x) else f"{x:.4g}"
        return str(x)

    lines = ["| " + " | ".join(df.columns) + " |", "|" + "---|" * len(df.columns)]
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(f(x).replace("|", "/") for x in r.values) + " |")
    return "# Paper A claims tested on the simulations\n\n" + "\n".join(lines) + "\n"
