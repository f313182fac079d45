"""The reproduction scorecard: one row for every figure and table of both papers.

Each row names the paper's item, our output file, the paper's numbers beside ours
(where the item has numbers), a **criterion** and a status. A criterion states the
test, the value measured against it and the threshold, and names the pipeline output
(``source``) the value is computed from. Statuses:

``reproduced``
    every check of the row's criterion holds and, where a chance or null baseline
    exists, that baseline fails the same criterion (for a figure, the check compares a
    number extracted from our figure's data with a statement of the paper);
``differs``
    the criterion fails (or a chance baseline passes it too); the note says why;
``analogue``
    we draw the item, but the paper states nothing that a number of ours could be
    tested against; the note says what we drew and how it differs;
``cannot be reproduced``
    the published information does not allow it (a schematic, a photograph);
    the note says what stands in for it;
``input``
    the item is a published input that we transcribed (``resources/``).

Thresholds come from the config section ``report.criteria`` (each with its reason in
the config and the schema) or, where the paper states its own criterion, from
``resources/``; temperatures come from the campaign. The rows are data
(:data:`ITEMS`); :func:`judge` turns checks into a verdict, :func:`build` runs them.
"""

from __future__ import annotations

import math
import operator
import os
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

#: the parameters of paper A Table 1 (eq. 1)
STRIBECK_PARAMETERS = ("mu_s", "mu_k", "alpha", "beta")

STATUSES = ("reproduced", "differs", "analogue", "cannot be reproduced", "input", "missing")


@dataclass
class Row:
    """One scorecard row."""

    paper: str
    item: str
    kind: str
    output: str
    status: str
    paper_value: str = ""
    ours: str = ""
    difference: str = ""
    note: str = ""
    criterion: str = ""  #: test, measured value, threshold (and chance baseline)
    source: str = ""  #: the pipeline outputs the criterion's values are computed from


_OPS: dict[str, Callable[[float, float], bool]] = {
    "<=": operator.le,
    "<": operator.lt,
    ">=": operator.ge,
    ">": operator.gt,
}


@dataclass(frozen=True)
class Check:
    """One test of a criterion: ``value op threshold``, ``value`` computed from ``source``.

    ``op`` is one of ``<=, <, >=, >`` (``threshold`` a number) or ``in`` (``threshold`` a
    closed interval (lo, hi)). A value that could not be measured (NaN) fails.
    """

    test: str
    value: float
    op: str
    threshold: float | tuple[float, float]
    source: str

    @property
    def holds(self) -> bool:
        if not math.isfinite(self.value):
            return False
        if self.op == "in":
            lo, hi = self.threshold  # type: ignore[misc]
            return lo <= self.value <= hi
        return _OPS[self.op](self.value, self.threshold)

    def text(self) -> str:
        verdict = "holds" if self.holds else "fails"
        value = _fmt(self.value) or "not measurable"
        if self.op == "in":
            lo, hi = self.threshold  # type: ignore[misc]
            return f"{self.test} = {value} in [{_fmt(lo)}, {_fmt(hi)}]: {verdict}"
        return f"{self.test} = {value} {self.op} {_fmt(self.threshold)}: {verdict}"


@dataclass
class Sources:
    """Where the scorecard reads from (paths relative to the working directory)."""

    campaign: str
    results: Path
    resources: Path
    stop_files: dict[str, str] = field(default_factory=dict)  # temperature -> PRE_COND stop file
    criteria: Mapping[str, Any] = field(default_factory=dict)  # config report.criteria

    @property
    def camp(self) -> Path:
        return self.results / self.campaign

    @property
    def paperb(self) -> Path:
        return self.results / "paperB"

    @property
    def warm(self) -> str:
        """The warmest stop temperature of the campaign (paper A's reference condition)."""
        return max(self.stop_files, key=float)

    @property
    def cold(self) -> str:
        """The coldest stop temperature of the campaign."""
        return min(self.stop_files, key=float)

    def c(self, key: str) -> float:
        """A threshold of ``report.criteria``; a missing key names itself."""
        if key not in self.criteria:
            raise KeyError(f"config report.criteria.{key}")
        return float(self.criteria[key])


def _fmt(x: float, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    return f"{float(x):.{digits}g}"


def _csv(path: Path) -> pd.DataFrame:
    return pd.read_csv(path)


def _rel(src: Sources, path: Path | str) -> str:
    """Path as a reader of the repository sees it (results/..., resources/...)."""
    path = Path(path)
    if path.is_relative_to(src.resources):
        return (Path("resources") / path.relative_to(src.resources)).as_posix()
    if not path.is_absolute():
        return path.as_posix()
    return os.path.relpath(path, src.results.parent)


def judge(checks: list[Check], null: Check | None = None) -> tuple[str, str, str]:
    """Verdict of a row: (status, criterion text, sources).

    ``reproduced`` when every check holds and the chance baseline ``null`` (a check that
    holds when the baseline does *not* reach the criterion) holds; else ``differs``.
    """
    if not checks:
        raise ValueError("judge: a verdict needs at least one check")
    ok = all(c.holds for c in checks) and (null is None or null.holds)
    parts = [c.text() for c in checks]
    if null is not None:
        parts.append(f"chance baseline: {null.text()}")
    named = [c.source for c in checks] + ([null.source] if null else [])
    srcs = sorted({p.strip() for x in named for p in x.split(",") if p.strip()})
    return ("reproduced" if ok else "differs"), "; ".join(parts), "; ".join(srcs)


def judged(
    src: Sources,
    paper: str,
    item: str,
    kind: str,
    output: Path,
    checks: list[Check],
    null: Check | None = None,
    paper_value: str = "",
    ours: str = "",
    difference: str = "",
    note: str = "",
) -> Row:
    """A row whose status follows from its checks (:func:`judge`)."""
    status, crit, srcs = judge(checks, null)
    return Row(paper, item, kind, _rel(src, output), status, paper_value, ours, difference, note, crit, srcs)


def analogue(src: Sources, paper: str, item: str, output: Path, drew: str, why: str) -> Row:
    """A figure we draw that has no testable statement in the paper."""
    return Row(
        paper,
        item,
        "figure",
        _rel(src, output),
        "analogue",
        "qualitative",
        drew,
        note=f"we drew: {drew}; differs from the paper: {why}",
        criterion=f"none: {why}",
    )


# ----------------------------------------------------------------- paper A
def _schematic(paper: str, item: str, stand_in: str, what: str) -> Callable[[Sources], list[Row]]:
    def rows(_src: Sources) -> list[Row]:
        return [
            Row(
                paper,
                item,
                "schematic",
                stand_in,
                "cannot be reproduced",
                note=f"{what}; stands in: {stand_in}",
                criterion="none: a schematic or photograph has no data",
            )
        ]

    return rows


def _open_stops(src: Sources) -> dict[str, xr.Dataset]:
    """The campaign's preprocessed stop condition per temperature (loaded, closed)."""
    out = {}
    for temp, path in src.stop_files.items():
        with xr.open_dataset(path) as ds:
            out[temp] = ds.load()
    return out


def _low_high_ratio(values: np.ndarray, speed_kmh: np.ndarray, split_kmh: float) -> float:
    low = np.nanmean(values[speed_kmh < split_kmh])
    high = np.nanmean(values[speed_kmh >= split_kmh])
    return float(low / high)


def _rise_speed(values: np.ndarray, speed_kmh: np.ndarray, split_kmh: float, ratio: float) -> float:
    """Highest speed [km/h] at which the curve exceeds ``ratio`` x its mean above the split."""
    high = np.nanmean(values[speed_kmh >= split_kmh])
    above = np.flatnonzero(np.isfinite(values) & (values > ratio * high))
    return float(speed_kmh[above].max()) if above.size else float("nan")


def _stop_source(src: Sources, temp: str) -> str:
    return _rel(src, src.stop_files[temp])


def _a_fig3(src: Sources) -> list[Row]:
    out = src.camp / "figures" / "paperA_fig3.png"
    stops = _open_stops(src)
    split, ratio, window = src.c("split_speed"), src.c("rise_ratio"), src.c("rise_window")
    checks = []
    for t, ds in stops.items():
        v = ds["speed_bin"].values
        y = ds["rms_acc_tangential_mean"].values
        checks.append(
            Check(
                f"RMS(<{_fmt(split)})/RMS(>={_fmt(split)} km/h) at {t} degC",
                _low_high_ratio(y, v, split),
                ">",
                ratio,
                _stop_source(src, t),
            )
        )
        rs = _rise_speed(y, v, split, ratio)
        checks.append(
            Check(
                f"rise speed [km/h] at {t} degC",
                rs,
                "in",
                (split / window, split * window),
                _stop_source(src, t),
            )
        )
    cw = float(
        np.nanmean(stops[src.cold]["rms_acc_tangential_mean"].values)
        / np.nanmean(stops[src.warm]["rms_acc_tangential_mean"].values)
    )
    checks.append(
        Check(
            f"mean RMS({src.cold})/RMS({src.warm} degC)",
            cw,
            ">",
            src.c("cold_warm_ratio"),
            f"{_stop_source(src, src.cold)}, {_stop_source(src, src.warm)}",
        )
    )
    note = (
        f"paper: stable amplitude at high speed, abrupt rise below about {_fmt(split)} km/h, stronger at "
        f"{src.cold} degC; rise speed = highest speed bin above {_fmt(ratio)} x the mean above the split"
    )
    row = judged(
        src,
        "A",
        "Fig. 3",
        "figure",
        out,
        checks,
        paper_value="qualitative",
        ours=f"RMS({src.cold})/RMS({src.warm}) = {_fmt(cw, 3)}",
        note=note,
    )
    if row.status == "differs":
        row.note += " (see docs/virtual-rig.md: which findings the virtual rig does not show, and why)"
    return [row]


def _dominant_share(
    power: np.ndarray, f: np.ndarray, sel: np.ndarray, half_band: float
) -> tuple[float, float]:
    """Dominant frequency [Hz] of the mean power spectrum of the frames ``sel`` and the share of
    its power within +-``half_band`` Hz of that line (1 = a single line); NaN without frames."""
    if not sel.any():
        return float("nan"), float("nan")
    spec = np.nanmean(power[:, sel], axis=1)
    if not np.isfinite(spec).any():
        return float("nan"), float("nan")
    i = int(np.nanargmax(spec))
    band = np.abs(f - f[i]) <= half_band
    return float(f[i]), float(np.nansum(spec[band]) / np.nansum(spec))


def _stft_concentration(ds: xr.Dataset, split: float, half_band: float) -> dict[str, float]:
    """Dominant line and its power share above / below the split speed (STFT of the
    representative run), and the null: the share difference between the first and the second
    half of the frames above the split, a difference that arises within one condition."""
    run = int(ds.attrs.get("stft_run", int(ds["run"].values[0])))
    speed = np.interp(ds["stft_time"].values, ds["t"].values, ds["speed_t"].sel(run=run).values)
    power = 10.0 ** (ds["stft_acc_tangential"].values.astype(float) / 10.0)  # (F, T) from dB
    f = ds["stft_frequency"].values
    high, low = speed >= split, (speed < split) & (speed > 0)
    out: dict[str, float] = {}
    out["f_high"], out["share_high"] = _dominant_share(power, f, high, half_band)
    out["f_low"], out["share_low"] = _dominant_share(power, f, low, half_band)
    idx = np.flatnonzero(high)
    first = np.zeros_like(high)
    first[idx[: idx.size // 2]] = True
    _, a = _dominant_share(power, f, first, half_band)
    _, b = _dominant_share(power, f, high & ~first, half_band)
    out["null"] = abs(a - b)
    return out


def _a_fig4(src: Sources) -> list[Row]:
    out = src.camp / "figures" / "paperA_fig4.png"
    split, half = src.c("split_speed"), src.c("stft_band_halfwidth")
    conc = {t: _stft_concentration(ds, split, half) for t, ds in _open_stops(src).items()}
    w, c = conc[src.warm], conc[src.cold]
    null = max(x["null"] for x in conc.values())
    both = f"{_stop_source(src, src.warm)}, {_stop_source(src, src.cold)}"
    checks = [
        Check(
            f"share of STFT power within +-{_fmt(half)} Hz of the dominant line above {_fmt(split)} km/h, "
            f"{src.warm} minus {src.cold} degC (threshold: the largest share difference between the two "
            "halves of one condition's frames)",
            w["share_high"] - c["share_high"],
            ">",
            null,
            both,
        ),
    ]
    for t, x in conc.items():
        checks.append(
            Check(
                f"that share above minus below {_fmt(split)} km/h at {t} degC",
                x["share_high"] - x["share_low"],
                ">",
                null,
                both,
            )
        )
    ours = "; ".join(
        f"{t} degC: dominant {_fmt(x['f_high'])} Hz above, {_fmt(x['f_low'])} Hz below; share "
        f"{_fmt(x['share_high'], 3)} above, {_fmt(x['share_low'], 3)} below"
        for t, x in conc.items()
    )
    note = (
        f"paper: above {_fmt(split)} km/h one dominant frequency at {src.warm} degC, additional "
        f"components at {src.cold} degC; below, a more complex spectrum (STFT of the representative run)"
    )
    return [
        judged(src, "A", "Fig. 4", "figure", out, checks, paper_value="qualitative", ours=ours, note=note)
    ]


def _a_fig5(src: Sources) -> list[Row]:
    out = src.camp / "figures" / "paperA_fig5.png"
    stops = _open_stops(src)
    means = {t: float(np.nanmean(ds["rms_sound_pressure_mean"].values)) for t, ds in stops.items()}
    stds = {t: float(np.nanmean(ds["rms_sound_pressure_std"].values)) for t, ds in stops.items()}
    both = f"{_stop_source(src, src.cold)}, {_stop_source(src, src.warm)}"
    thr = src.c("cold_warm_ratio")
    checks = [
        Check(
            f"mean sound-pressure RMS {src.cold}/{src.warm} degC",
            means[src.cold] / means[src.warm],
            ">",
            thr,
            both,
        ),
        Check(
            f"mean s.d. over runs {src.cold}/{src.warm} degC", stds[src.cold] / stds[src.warm], ">", thr, both
        ),
    ]
    ours = "; ".join(
        f"{t} degC: mean RMS {_fmt(means[t], 3)} Pa, mean s.d. {_fmt(stds[t], 3)} Pa" for t in means
    )
    return [
        judged(
            src,
            "A",
            "Fig. 5",
            "figure",
            out,
            checks,
            paper_value=f"sound pressure higher and more scattered at {src.cold} degC",
            ours=ours,
        )
    ]


def _paper_a_table(src: Sources) -> pd.DataFrame:
    return _csv(src.resources / "paperA_table1.csv")


def _a_fig6(src: Sources) -> list[Row]:
    out = src.camp / "figures" / "paperA_fig6.png"
    ref = _paper_a_table(src)
    split, tol = src.c("split_speed"), src.c("mu_max_tolerance")
    rows = []
    for temp, ds in _open_stops(src).items():
        mu = ds["mu_v_mean"].values
        ours = float(np.nanmax(mu))
        # mu against the vehicle-equivalent speed over time (window means of all runs)
        mu_t, v = ds["mu_t"].values.ravel(), ds["speed_t"].values.ravel()
        checks = [
            Check(
                f"mu(<{_fmt(split)})/mu(>={_fmt(split)} km/h)",
                _low_high_ratio(mu_t, v, split),
                ">",
                src.c("mu_rise_ratio"),
                _stop_source(src, temp),
            )
        ]
        sel = ref[(ref["parameter"] == "mu_max_measured") & (ref["temperature"].astype(float) == float(temp))]
        paper = float(sel["value"].iloc[0]) if not sel.empty else float("nan")
        if not sel.empty:
            checks.append(Check("|max mu - paper|", abs(ours - paper), "<=", tol, _stop_source(src, temp)))
        row = judged(
            src,
            "A",
            f"Fig. 6 ({temp} degC)",
            "figure",
            out,
            checks,
            paper_value=_fmt(paper),
            ours=_fmt(ours),
            difference=_fmt(ours - paper, 3),
            note=f"maximum of the across-run mean mu-v curve at {temp} degC; rise below {_fmt(split)} km/h",
        )
        if row.status == "differs":
            row.note += "; tables/paperA_table1_readings.csv: the maximum of eq. (1) per beta reading"
        rows.append(row)
    return rows


def _table1(src: Sources) -> pd.DataFrame:
    return _csv(src.camp / "tables" / "paperA_table1.csv")


def _quality_gate(src: Sources, temperature: Any) -> Check | None:
    """The identification stage's quality gate at one temperature (``params.json``
    ``quality``: a parameter on a bound, R2 below the threshold, no convergence, ...) as a
    check; None when the file carries no gate."""
    path = src.camp / "identify" / f"T{float(temperature):g}" / "params.json"
    if not path.exists():
        return None
    import json

    gate = json.loads(path.read_text()).get("quality")
    if gate is None:
        return None
    reasons = "; ".join(gate.get("reasons", [])) or "none"
    return Check(
        f"identification quality gate passed (1 = yes; reasons: {reasons})",
        float(bool(gate.get("passed"))),
        ">=",
        1.0,
        _rel(src, path),
    )


def _a_table1(src: Sources) -> list[Row]:
    """Table 1: every Stribeck parameter against the paper within max(k s.d., floor x paper)."""
    path = src.camp / "tables" / "paperA_table1.csv"
    t1 = _table1(src)
    k, floor = src.c("table1_sd_factor"), src.c("table1_rel_floor")
    rows = []
    for _, r in t1[t1["parameter"].isin(STRIBECK_PARAMETERS)].iterrows():
        paper, ours = float(r["paper"]), float(r["ours"])
        # uncertainty of the pooled estimate: bootstrap over test runs (else the per-run spread)
        spread = float(r.get("bootstrap_std", float("nan")))
        label = "bootstrap s.d."
        if not math.isfinite(spread):
            spread, label = float(r.get("run_std", float("nan"))), "run s.d."
        tol = max(k * spread if math.isfinite(spread) else 0.0, floor * abs(paper))
        checks = [
            Check(
                f"|ours - paper| (tolerance max({_fmt(k)} {label}, {_fmt(100 * floor)} % of paper))",
                abs(ours - paper),
                "<=",
                tol,
                _rel(src, path),
            )
        ]
        gate = _quality_gate(src, r["temperature"])
        if gate is not None:
            checks.append(gate)
        ident = str(r.get("identifiable", "yes"))
        checks.append(
            Check(
                "identifiable from the data (1 = yes)",
                float(ident in ("yes", "True", "true")),
                ">=",
                1.0,
                _rel(src, path),
            )
        )
        row = judged(
            src,
            "A",
            f"Table 1 {r['parameter']} ({r['temperature']} degC)",
            "table",
            path,
            checks,
            paper_value=_fmt(paper),
            ours=_fmt(ours),
            difference=_fmt(ours - paper, 3),
        )
        if row.status == "differs":
            row.note = "docs/identification.md discusses the difference"
        rows.append(row)
    return rows


def _truthy(x: Any) -> bool:
    return str(x).strip().lower() in ("true", "yes", "1", "1.0")


def _a_table1_readings(src: Sources) -> list[Row]:
    """Table 1's run-together beta cell: one row per reading of it (identify_consistency's
    ``paperA_table1_readings.csv``), with the statements of paper A that decide between them.

    The adopted reading (``primary``) is "reproduced" when it satisfies the most deciding
    statements and every other reading (the alternatives, its null baseline) satisfies fewer;
    each row names the deciding statements that fail under that reading (what it implies).
    """
    path = src.camp / "tables" / "paperA_table1_readings.csv"
    ev = _csv(path)
    dec = ev[ev["decides"].map(_truthy)]
    counts = {r: int(g["holds"].map(_truthy).sum()) for r, g in dec.groupby("reading", sort=False)}
    n = {r: len(g) for r, g in dec.groupby("reading", sort=False)}
    rows = []
    best = float(max(counts.values()))
    for reading, k in counts.items():
        g = dec[dec["reading"] == reading]
        failing = [
            f"{st} ({t} degC)"
            for st, t, h in zip(g["statement"], g["temperature"], g["holds"], strict=True)
            if not _truthy(h)
        ]
        others = max((v for r, v in counts.items() if r != reading), default=-1)
        where = _rel(src, path)
        check = Check(f"deciding statements holding (of {n[reading]})", float(k), ">=", best, where)
        null = Check("the most that another reading satisfies", float(others), "<", float(k), where)
        split = str(ev[ev["reading"] == reading]["split"].iloc[0])
        role = "adopted as the truth of the synthetic campaigns" if reading == "primary" else "named variant"
        fails = "fails: " + ", ".join(failing) if failing else "no deciding statement fails"
        row = judged(
            src,
            "A",
            f"Table 1 beta reading {reading} ({split})",
            "reading",
            path,
            [check],
            null,
            paper_value="'15.622.3361' (extracted)",
            ours=f"{k} of {n[reading]} hold",
            note=f"{role}; {fails}; docs/identification.md",
        )
        if reading != "primary" and row.status == "reproduced":
            row.note += "; the text supports this reading better than the adopted one"
        rows.append(row)
    return rows


def _a_fig8(src: Sources) -> list[Row]:
    out = src.camp / "figures" / "paperA_fig8.png"
    path = src.camp / "tables" / "paperA_table1.csv"
    t1 = _table1(src)
    rep = _csv(src.resources / "paperA_reported.csv")
    rep = rep[rep["item"] == "Fig. 8"]
    limits = {
        "e_pct": ("<", float(rep[rep["quantity"].str.contains("error")]["value"].iloc[0])),
        "r2_pct": (">", float(rep[rep["quantity"].str.contains("R2")]["value"].iloc[0])),
    }
    rows = []
    for _, r in t1[t1["parameter"].isin(list(limits))].iterrows():
        paper, ours = float(r["paper"]), float(r["ours"])
        name = "relative error e [%]" if r["parameter"] == "e_pct" else "R2 [%]"
        op, lim = limits[r["parameter"]]
        rows.append(
            judged(
                src,
                "A",
                f"Fig. 8 {name} ({r['temperature']} degC)",
                "figure",
                out,
                [Check(name, ours, op, lim, _rel(src, path))],
                paper_value=_fmt(paper),
                ours=_fmt(ours),
                difference=_fmt(ours - paper, 3),
                note="the paper's own criterion (resources/paperA_reported.csv); ours measured on the "
                "virtual rig's data; a constant-mean fit has R2 = 0 and fails it",
            )
        )
    return rows


def _claims(src: Sources) -> pd.DataFrame:
    return _csv(src.camp / "tables" / "paperA_claims.csv")


def _a_fig11(src: Sources) -> list[Row]:
    """Fig. 11 rows: the model's RMSE next to the zero and constant-mean predictors (and the
    model as published), read from the simulate stage's stop.nc; the criterion (config
    simulate.claims.rmse_threshold and zero_margin) is recorded in the file."""
    out = _rel(src, src.camp / "figures" / "paperA_fig11.png")
    rep = _csv(src.resources / "paperA_reported.csv")
    rep = rep[rep["item"] == "Fig. 11"]
    rows = []
    for _, r in rep.iterrows():
        temp = float(r["temperature"])
        paper = float(r["value"])
        path = src.camp / "simulate" / f"T{temp:g}" / "stop.nc"
        if not path.exists():
            rows.append(Row("A", f"Fig. 11 RMSE ({_fmt(temp)} degC)", "figure", out, "missing", _fmt(paper)))
            continue
        with xr.open_dataset(path) as ds:
            a = dict(ds.attrs)
        ours = float(a["nrmse_range_percent"])
        zero = float(a.get("nrmse_range_percent_zero_all", float("nan")))
        const = float(a.get("nrmse_range_percent_constant_all", float("nan")))
        pub = float(a.get("nrmse_range_percent_published_all", float("nan")))
        held = float(a.get("nrmse_range_percent_calibrated_heldout", float("nan")))
        thr, margin = float(a.get("rmse_threshold", float("nan"))), float(a.get("zero_margin", float("nan")))
        ok = math.isfinite(ours) and ours <= thr and ours < margin * zero and not const <= thr
        rows.append(
            Row(
                "A",
                f"Fig. 11 RMSE ({_fmt(temp)} degC)",
                "figure",
                out,
                "reproduced" if ok else "differs",
                _fmt(paper),
                _fmt(ours),
                _fmt(ours - paper, 3),
                f"{a.get('prediction', '?')} model {_fmt(ours, 3)} % (held-out runs {_fmt(held, 3)} %) vs "
                f"zero predictor {_fmt(zero, 3)} %, constant-mean {_fmt(const, 3)} %, model as published "
                f"{_fmt(pub, 3)} %; criterion <= {_fmt(thr)} % and < {_fmt(margin)} x zero; RMSE range-"
                "normalised (docs/brake-model.md), the paper does not define its normalisation",
                criterion="; ".join(
                    c.text()
                    for c in (  # the model, against the zero and the constant-mean predictors
                        Check("model RMSE [% of the measured range]", ours, "<=", thr, ""),
                        Check("RMSE / zero predictor's", ours / zero if zero else math.nan, "<", margin, ""),
                        Check("constant-mean predictor RMSE (null baseline, must fail)", const, ">", thr, ""),
                    )
                ),
                source=_rel(src, path),
            )
        )
    return rows


def _plausible_claims(src: Sources) -> pd.DataFrame:
    """Pooled rows of the plausible-space claims table (``results/plausible/claims.csv``)."""
    df = _csv(src.results / "plausible" / "claims.csv")
    return df[df["reading"] == "all"]


def _plausible_row(src: Sources, item: str, out: str, r: pd.Series) -> Row:
    """One claim over the plausible space: fraction, Wilson interval and verdict."""
    interval = f"[{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}] %"
    note = (
        f"{r['id']}: {r['claim']}; criterion: the claim's predicate holds in the share of the "
        f"plausible space shown (n = {r['n']} valid sets; verdict thresholds simulate.plausible.verdict); "
        f"no sustained vibration in {100 * r['no_vibration']:.1f} %"
    )
    if isinstance(r.get("drivers"), str) and r["drivers"]:
        note += f"; drivers: {r['drivers']}"
    both = r.get("both_vibrating", float("nan"))
    if isinstance(both, float) and math.isfinite(both) and both > 0:
        note += (
            f"; among the {int(both)} sets vibrating at both temperatures it holds in "
            f"{100 * r['fraction_both']:.1f} % (chance 50 %, one-sided binomial p = {r['p_null']:.2g})"
        )
    if isinstance(r.get("argument"), str) and r["argument"]:
        note += f"; {r['argument']}"
    check = Check(
        "lower bound of the 95 % Wilson interval of the share of the plausible space where it holds",
        float(r["ci_low"]),
        ">=",
        src.c("plausible_supported"),
        "",
    )
    return Row(
        "A",
        f"{item} {r['id']}",
        "claim",
        out,
        "reproduced" if r["verdict"] == "supported" and check.holds else "differs",
        "holds (qualitative)",
        f"{100 * r['fraction']:.1f} % {interval}: {r['verdict']}",
        "",
        note + "; docs/plausible-space.md",
        criterion=check.text(),
        source=_rel(src, src.results / "plausible" / "claims.csv"),
    )


def _a_claims(src: Sources, item: str, figure: str, pattern: str) -> list[Row]:
    """Rows of the claims of one figure (or of section 5): the fraction of the plausible
    parameter space in which each holds, its interval and verdict; the one-set claims table of
    the campaign is named beside it."""
    out = (
        _rel(src, src.camp / "figures" / figure)
        if figure
        else _rel(src, src.results / "plausible" / "figures" / "claim_fractions.png")
    )
    pl = _plausible_claims(src)
    sel = pl[pl["section"].astype(str).str.contains(pattern, regex=False)]
    if sel.empty:
        return [
            Row(
                "A",
                item,
                "figure",
                out,
                "analogue",
                note="figure drawn; no testable claim",
                criterion="none: no testable claim",
            )
        ]
    return [_plausible_row(src, item, out, r) for _, r in sel.iterrows()]


def _a_fig10(src: Sources) -> list[Row]:
    out = src.camp / "figures" / "paperA_fig10.png"
    return [
        analogue(
            src,
            "A",
            "Fig. 10",
            out,
            "piecewise adhesion law, eq. (13), with the paper's parameters",
            "the paper prints no number read off its curve to compare with",
        )
    ]


# ----------------------------------------------------------------- paper B
def _b_input(item: str, resource: str, what: str) -> Callable[[Sources], list[Row]]:
    def rows(src: Sources) -> list[Row]:
        path = src.resources / resource
        return [
            Row(
                "B",
                item,
                "table",
                _rel(src, path),
                "input",
                note=f"{what}, transcribed with its source",
                criterion="none: a published input",
            )
        ]

    return rows


def _b_schematic(item: str, name: str, what: str) -> Callable[[Sources], list[Row]]:
    def rows(src: Sources) -> list[Row]:
        out = _rel(src, src.paperb / "figures" / name)
        if not (src.paperb / "figures" / name).exists():
            raise FileNotFoundError(out)
        return [
            Row(
                "B",
                item,
                "schematic",
                out,
                "cannot be reproduced",
                note=f"{what}; stands in: {out}",
                criterion="none: a schematic or photograph has no data",
            )
        ]

    return rows


def _pb_files(src: Sources, sub: str) -> dict[str, Path]:
    """Per-speed result files of paper B (``disc`` or ``pad/<variant>``), speed -> path."""
    return {p.stem: p for p in sorted((src.paperb / sub).glob("R*.nc"))}


def _variants(src: Sources) -> list[str]:
    return sorted(p.name for p in (src.paperb / "pad").iterdir() if p.is_dir())


def _b_table3(src: Sources) -> list[Row]:
    path = src.paperb / "tables" / "paperB_table3.csv"
    t = _csv(path)
    hand = ("wavenumber_match_hand", "wavelength_match_truncated")
    naive = ("wavenumber_match_rounded", "wavelength_match_rounded")

    def count(cols: tuple[str, ...]) -> int:
        return int(sum(t[c].astype(str).str.lower().eq("true").sum() for c in cols))

    n = 2 * len(t)
    checks = [
        Check(
            "printed wavenumbers and wavelengths reproduced (pi = pi_hand, truncated)",
            count(hand),
            ">=",
            n,
            _rel(src, path),
        )
    ]
    return [
        judged(
            src,
            "B",
            "Table 3",
            "table",
            path,
            checks,
            paper_value=f"{len(t)} modes",
            ours=f"{count(hand)} of {n} printed values; exact pi and rounding: {count(naive)} of {n}",
            note="recomputed from the disc diameter and mode orders; docs/greens-function.md",
        )
    ]


def _b_fig2(src: Sources) -> list[Row]:
    out = src.paperb / "figures" / "paperB_fig2.png"
    return [
        analogue(
            src,
            "B",
            "Fig. 2",
            out,
            "w_d(x_obs, t) of eq. (5) per speed",
            "the paper shows the time signal without a number or feature to compare",
        )
    ]


def _table4_bins(src: Sources) -> float:
    """Resolution [Hz] of the paper's Table 4 grid, from the paper-procedure summary."""
    s = _csv(src.paperb / "tables" / "paperB_paper_procedure_summary.csv")
    return float(s.loc[s["table"] == "Table 4", "resolution_hz"].iloc[0])


def _b_fig3(src: Sources) -> list[Row]:
    """Per speed: the paper's Table 4 peaks against the peaks of our disc spectrum."""
    out = src.paperb / "figures" / "paperB_fig3.png"
    paper = _csv(src.resources / "paperB_table4.csv")
    res = _table4_bins(src)
    rows = []
    for s, p in _pb_files(src, "disc").items():
        with xr.open_dataset(p) as ds:
            pk = ds["peak_frequency"].values
        v = paper[f"{s}_hz"].to_numpy(float)
        dist = np.abs(v[:, None] - pk[None, :]).min(axis=1)
        hits = int((dist <= res).sum())
        checks = [
            Check(
                f"share of the paper's {s} peaks within one paper bin ({_fmt(res)} Hz) of a peak of ours",
                hits / v.size,
                ">=",
                src.c("figure_match_fraction"),
                _rel(src, p),
            ),
            Check(
                "mean distance [Hz] of the paper's peaks to our nearest",
                float(dist.mean()),
                "<=",
                res,
                _rel(src, p),
            ),
        ]
        rows.append(
            judged(
                src,
                "B",
                f"Fig. 3 ({s})",
                "figure",
                out,
                checks,
                paper_value=f"{v.size} peaks (Table 4)",
                ours=f"{hits} of {v.size}",
                note="our disc spectra have lines at f_n -/+ w1/2pi",
            )
        )
    return rows


def _b_fig4(src: Sources) -> list[Row]:
    """The paper: the whole spectrum shifts up with speed; ours: centroid per speed."""
    out = src.paperb / "figures" / "paperB_fig4.png"
    cent, files = {}, _pb_files(src, "disc")
    for s, p in files.items():
        with xr.open_dataset(p) as ds:
            a, f = ds["amplitude"].values, ds["frequency"].values
            df = float(f[1] - f[0])
        cent[s] = float((a * f).sum() / a.sum())
    names = list(files)
    checks = [
        Check(
            f"amplitude-weighted spectral centroid {b} minus {a} [Hz] (threshold one bin)",
            cent[b] - cent[a],
            ">",
            df,
            f"{_rel(src, files[a])}, {_rel(src, files[b])}",
        )
        for a, b in zip(names, names[1:], strict=False)
    ]
    return [
        judged(
            src,
            "B",
            "Fig. 4",
            "figure",
            out,
            checks,
            paper_value="the whole spectrum shifts to higher frequency with speed",
            ours="; ".join(f"{s}: {_fmt(c)} Hz" for s, c in cent.items()),
            note="eq. (5) moves the two sidebands of each mode apart symmetrically",
        )
    ]


def _t4_checks(src: Sources) -> tuple[pd.DataFrame, list[Check], Path]:
    path = src.paperb / "tables" / "paperB_table4.csv"
    t = _csv(path)
    tol = src.c("table4_mean_tolerance")
    checks = []
    for speed, g in t.groupby("speed", sort=True):
        d = float(g["ours_error_percent"].mean() - g["paper_error_percent"].mean())
        checks.append(
            Check(f"|mean error ours - paper| {speed} [% points]", abs(d), "<=", tol, _rel(src, path))
        )
    return t, checks, path


def _b_fig5(src: Sources) -> list[Row]:
    out = src.paperb / "figures" / "paperB_fig5.png"
    t, checks, _ = _t4_checks(src)
    return [
        judged(
            src,
            "B",
            "Fig. 5",
            "figure",
            out,
            checks,
            paper_value="errors of Table 4",
            ours=f"mean error {_fmt(float(t['ours_error_percent'].mean()))} %",
            note="we plot our errors against EMA (Table 4 analogue), not the paper's",
        )
    ]


def _b_table4(src: Sources) -> list[Row]:
    t, checks, path = _t4_checks(src)
    rows = []
    for (speed, g), chk in zip(t.groupby("speed", sort=True), checks, strict=True):
        paper = float(g["paper_error_percent"].mean())
        ours = float(g["ours_error_percent"].mean())
        rows.append(
            judged(
                src,
                "B",
                f"Table 4 mean error vs EMA ({speed})",
                "table",
                path,
                [chk],
                paper_value=_fmt(paper),
                ours=_fmt(ours),
                difference=_fmt(ours - paper, 3),
                note="ours: spectral lines of eq. (5) at f_n +- f_rot; docs/greens-function.md "
                "explains the paper's values",
            )
        )
    return rows


def _b_procedure(table: str) -> Callable[[Sources], list[Row]]:
    def rows(src: Sources) -> list[Row]:
        path = src.paperb / "tables" / "paperB_paper_procedure_summary.csv"
        s = _csv(path)
        r = s[s["table"] == table].iloc[0]
        n, rep = int(r["n_values"]), int(r["reproduced"])
        params = ", ".join(
            f"{c.removeprefix('param_')} = {_fmt(float(r[c]), 6)}"
            for c in s.columns
            if c.startswith("param_") and math.isfinite(float(r[c]))
        )
        checks = [
            Check(
                "share of printed values reproduced (bin centre to the printed digits)",
                rep / n,
                ">=",
                src.c("procedure_min_fraction"),
                _rel(src, path),
            )
        ]
        null = Check(
            f"share of {int(r['null_draws'])} random printed tables the same search fits as well",
            float(r["null_fraction_ge"]),
            "<=",
            src.c("chance_fraction"),
            _rel(src, path),
        )
        return [
            judged(
                src,
                "B",
                f"{table} paper procedure",
                "table",
                path,
                checks,
                null,
                paper_value=f"{n} values",
                ours=f"{rep} reproduced, {int(r['within_one_bin'])} within one bin",
                note=f"{r['procedure']}; fs = {_fmt(float(r['sample_rate_hz']))} Hz, "
                f"n_fft = {int(r['n_fft'])}{', ' + params if params else ''}; docs/greens-function.md",
            )
        ]

    return rows


def _t7_check(src: Sources, r: pd.Series, col: str, v: str, path: Path) -> tuple[Check, Check]:
    paper = float(r["paper_average_printed_percent"])
    ours = float(r[col])
    tol = max(src.c("table7_abs_tolerance"), src.c("table7_rel_tolerance") * paper)
    chk = Check(
        f"|average error ours - paper| {r['speed']} [% points]", abs(ours - paper), "<=", tol, _rel(src, path)
    )
    null = Check(
        f"share of random line sets at least as good as ours ({r['speed']})",
        float(r[f"random_{v}_fraction_le_{v}"]),
        "<=",
        src.c("chance_fraction"),
        _rel(src, path),
    )
    return chk, null


def _b_table7(src: Sources) -> list[Row]:
    path = src.paperb / "tables" / "paperB_table7_summary.csv"
    t = _csv(path)
    rows = []
    for _, r in t.iterrows():
        paper = float(r["paper_average_printed_percent"])
        for v in _variants(src):
            col = f"{v}_average_percent"
            chk, null = _t7_check(src, r, col, v, path)
            ours = float(r[col])
            rows.append(
                judged(
                    src,
                    "B",
                    f"Table 7 average error ({r['speed']}, {v} parameters)",
                    "table",
                    path,
                    [chk],
                    null,
                    paper_value=_fmt(paper),
                    ours=_fmt(ours),
                    difference=_fmt(ours - paper, 3),
                    note="nearest-peak rule of the paper; null baselines in paperB_null_baseline.csv; "
                    "docs/greens-function.md",
                )
            )
    return rows


def _b_fig9(src: Sources) -> list[Row]:
    out = src.paperb / "figures" / "paperB_fig9.png"
    base = src.paperb / "tables" / "paperB_null_baseline.csv"
    spacing = float(_csv(base)["paper_density_spacing_hz"].median())
    pred = _csv(src.resources / "paperB_table7.csv")
    rows = []
    for v in _variants(src):
        files = _pb_files(src, f"pad/{v}")
        gaps, counts, dist = [], [], []
        for s, p in files.items():
            with xr.open_dataset(p) as ds:
                pk = np.sort(ds["peak_frequency"].values)
            counts.append(pk.size)
            gaps.extend(np.diff(pk).tolist())
            lines = pred.loc[pred["speed"] == s, "prediction_hz"].to_numpy(float)
            if pk.size:
                dist.extend(np.abs(lines[:, None] - pk[None, :]).min(axis=1).tolist())
        med = float(np.median(gaps)) if gaps else float("nan")
        srcs = ", ".join(_rel(src, p) for p in files.values())
        checks = [
            Check(
                f"|median peak spacing / paper comb spacing ({_fmt(spacing)} Hz) - 1|",
                abs(med / spacing - 1.0) if gaps else float("nan"),
                "<=",
                src.c("comb_spacing_tolerance"),
                f"{srcs}, {_rel(src, base)}",
            ),
            Check(
                "mean distance of the paper's Fig. 9 lines (Table 7 predictions) to our nearest peak "
                "/ paper comb spacing",
                float(np.mean(dist)) / spacing if dist else float("nan"),
                "<=",
                src.c("comb_spacing_tolerance"),
                f"{srcs}, {_rel(src, base)}",
            ),
        ]
        rows.append(
            judged(
                src,
                "B",
                f"Fig. 9 ({v} parameters)",
                "figure",
                out,
                checks,
                paper_value=f"comb of spacing {_fmt(spacing)} Hz (Table 7 predictions)",
                ours=f"{min(counts)}-{max(counts)} peaks per speed, median spacing {_fmt(med)} Hz",
                note="FFT of the closed-loop pad signal; docs/greens-function.md section 3",
            )
        )
    return rows


def _b_fig11(src: Sources) -> list[Row]:
    out = src.paperb / "figures" / "paperB_fig11.png"
    path = src.paperb / "tables" / "paperB_table7_summary.csv"
    t = _csv(path)
    rows = []
    for v in _variants(src):
        pairs = [_t7_check(src, r, f"{v}_average_percent", v, path) for _, r in t.iterrows()]
        checks = [chk for chk, _ in pairs]
        worst = max((null for _, null in pairs), key=lambda c: c.value)  # the chance level nearest to ours
        ok = sum(int(chk.holds and null.holds) for chk, null in pairs)
        null = Check(
            f"largest {worst.test.split(' (')[0]} over the speeds",
            worst.value,
            worst.op,
            worst.threshold,
            worst.source,
        )
        rows.append(
            judged(
                src,
                "B",
                f"Fig. 11 ({v} parameters)",
                "figure",
                out,
                checks,
                null,
                paper_value=f"{len(t)} speeds",
                ours=f"{ok} of {len(t)}",
                note="accuracy against the dynamometer, as the Table 7 rows",
            )
        )
    return rows


def _b_audit(src: Sources) -> list[Row]:
    path = src.paperb / "tables" / "paperB_audit.csv"
    t = _csv(path).set_index("quantity")
    ratio = float(t.loc["mass_ratio", "printed"])
    tol = src.c("mass_ratio_tolerance")
    checks = [
        Check(
            "|rho A L / stated pad mass - 1| with Table 6 as printed",
            abs(ratio - 1.0),
            "<=",
            tol,
            _rel(src, path),
        )
    ]
    desc = "; ".join(
        f"{q}: printed {_fmt(float(t.loc[q, 'printed']))}, consistent {_fmt(float(t.loc[q, 'consistent']))}"
        for q in ("rho_A_L_kg", "radius_of_gyration_m", "flexural_1_hz")
    )
    return [
        judged(
            src,
            "B",
            "Table 6 (audit)",
            "table",
            path,
            checks,
            ours=desc,
            note="Table 6 is internally inconsistent; a physically consistent variant is run beside it",
        )
    ]


ITEMS: list[Callable[[Sources], list[Row]]] = [
    _schematic("A", "Fig. 1", "docs/virtual-rig.md", "experimental set-up (schematic)"),
    _schematic("A", "Fig. 2", "docs/virtual-rig.md", "specimen geometry (the rig settings are in config)"),
    _a_fig3,
    _a_fig4,
    _a_fig5,
    _a_fig6,
    _schematic("A", "Fig. 7", "results/<campaign>/figures/ga_convergence.png", "GA flowchart"),
    _a_fig8,
    _a_table1,
    _a_table1_readings,
    _schematic("A", "Fig. 9", "docs/brake-model.md", "brake-system model (schematic)"),
    _a_fig10,
    _a_fig11,
    lambda s: _a_claims(s, "Fig. 12", "paperA_fig12.png", "Fig. 12"),
    lambda s: _a_claims(s, "Fig. 13", "paperA_fig13.png", "Fig. 13"),
    lambda s: _a_claims(s, "Fig. 14", "paperA_fig14.png", "Fig. 14"),
    lambda s: _a_claims(s, "Fig. 15", "paperA_fig15.png", "Fig. 15"),
    lambda s: _a_claims(s, "Sec. 5", "", "5 ("),
    _b_schematic("Fig. 1", "paperB_fig1.png", "disc-pad set-up (schematic)"),
    _b_input("Table 1", "paperB_table1.csv", "EMA modes"),
    _b_input("Table 2", "paperB_table2.csv", "rotational speeds"),
    _b_table3,
    _b_fig2,
    _b_fig3,
    _b_fig4,
    _b_fig5,
    _b_table4,
    _b_procedure("Table 4"),
    _b_input("Table 5", "paperB_table5.csv", "selected points u"),
    _b_input("Table 6", "paperB_table6.csv", "pad parameters"),
    _b_audit,
    _b_schematic("Fig. 6", "paperB_fig6.png", "friction-pair modelling (schematic)"),
    _b_schematic("Fig. 7", "paperB_fig7.png", "closed-loop block diagram (schematic)"),
    _b_schematic("Fig. 8", "paperB_fig8.png", "dynamometer overview (picture)"),
    _b_fig9,
    _b_schematic(
        "Fig. 10",
        "paperB_fig10.png",
        "dynamometer spectra, published as a picture only; "
        "the Table 7 experimental lines drawn as a spectrum",
    ),
    _b_table7,
    _b_procedure("Table 7"),
    _b_fig11,
]


def build(src: Sources) -> list[Row]:
    """All scorecard rows; an item whose output cannot be read becomes a ``missing`` row.

    Raises ``ValueError`` if a row is ``reproduced`` without a criterion (an engine guard).
    """
    rows: list[Row] = []
    for fn in ITEMS:
        try:
            rows.extend(fn(src))
        except (OSError, KeyError, ValueError, IndexError) as err:
            name = getattr(fn, "__name__", "item")
            rows.append(Row("?", name, "?", "", "missing", note=f"{type(err).__name__}: {err}"))
    bad = [r.item for r in rows if r.status == "reproduced" and not r.criterion]
    if bad:
        raise ValueError(f"scorecard rows 'reproduced' without a criterion: {bad}")
    return rows


def to_frame(rows: list[Row]) -> pd.DataFrame:
    return pd.DataFrame([asdict(r) for r in rows])


def to_markdown(rows: list[Row], campaign: str) -> str:
    df = to_frame(rows)
    counts = df["status"].value_counts()
    head = [
        "# Reproduction scorecard",
        "",
        f"Campaign `{campaign}` (paper A) and `paperB`. Generated from the pipeline's outputs "
        "(`workflow/rules/report.smk`, `brakefiv.report.scorecard`); paper values from `resources/`; "
        "thresholds from the config section `report.criteria`. A row is *reproduced* only when every "
        "check of its criterion holds and a chance baseline, where one exists, fails it.",
        "",
        "Status counts: " + ", ".join(f"{k}: {int(v)}" for k, v in counts.items()),
        "",
        "| paper | item | kind | output | paper's value | ours | difference | status | criterion | note |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]

    def cell(x: str) -> str:
        return str(x).replace("|", "\\|")

    body = [
        f"| {r.paper} | {cell(r.item)} | {r.kind} | `{r.output}` | {cell(r.paper_value)} | {cell(r.ours)} | "
        f"{r.difference} | {r.status} | {cell(r.criterion)} | {cell(r.note)} |"
        for r in rows
    ]
    return "\n".join(head + body) + "\n"
