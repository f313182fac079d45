"""The reproduction scorecard: one row for every figure and table of both papers.

Each row names the paper's item, our output file, the paper's numbers beside ours
(where the item has numbers), a **criterion**, the **kind of evidence** and a **status**.
Every row is an evidence record of :mod:`brakefiv.evidence` (the project's one engine for
claims and checks): its checks (the test, the value measured against it, the threshold and
the pipeline output, ``source``, the value is computed from), the nulls it must beat (the
strongest competing predictor, a chance baseline with its Clopper-Pearson bound, or another
null test) and its kind of evidence. The status follows from the kind and the outcome alone
(:func:`brakefiv.evidence.evaluate`; docs/evidence.md defines every status):

* rows computed from a synthetic campaign (the virtual rig, whose truth is paper A's Table 1)
  are self-consistency: at best *recovered on the virtual rig*, never *reproduced*; the same
  rows on a files campaign (measured data) can be *reproduced*;
* a fit to the paper's printed outputs is at best a *description of printed values*, listing
  its free parameters against the values it matches;
* the paper's claims over its own model's plausible space are *reproduced*, *not supported by
  the paper's own model* or *differ* (depend on the parameters);
* the paper's numbers checked against each other: *reproduced* or *paper internally
  inconsistent*.

Thresholds come from the config section ``report.criteria`` (each with its reason in
the config and the schema) or, where the paper states its own criterion, from
``resources/``; temperatures come from the campaign. The rows are data (:data:`ITEMS`);
:func:`build` runs them, :func:`to_markdown` counts the statuses at the top.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv import evidence as E
from brakefiv import paths
from brakefiv.evidence import Baseline, Chance, Check, Record
from brakefiv.laws import LAWS
from brakefiv.report import validation as V

__all__ = [
    "EQ1_PARAMETERS",
    "STATUSES",
    "Row",
    "Sources",
    "SELF_CONSISTENCY",
    "row",
    "judged",
    "analogue",
    "ITEMS",
    "build",
    "to_frame",
    "status_counts",
    "to_markdown",
]

#: the parameters of paper A Table 1 (eq. 1), from the law registry
EQ1_PARAMETERS = LAWS["stribeck"].names

#: every status of the vocabulary (docs/evidence.md), in the order the counts are printed
STATUSES = tuple(E.STATUSES)


@dataclass
class Row:
    """One scorecard row (``evidence``: the kind of evidence, a key of :data:`brakefiv.evidence.KINDS`)."""

    paper: str
    item: str
    kind: str
    output: str
    status: str
    paper_value: str = ""
    ours: str = ""
    difference: str = ""
    note: str = ""
    criterion: str = ""  #: test, measured value, threshold (and the nulls)
    source: str = ""  #: the pipeline outputs the criterion's values are computed from
    evidence: str = ""


@dataclass
class Sources:
    """Where the scorecard reads from (paths relative to the working directory).

    ``campaign_source``: ``synthetic`` (the virtual rig) or ``files`` (measured rig files): it
    decides the kind of evidence of every row computed from the campaign.
    """

    campaign: str
    results: Path
    resources: Path
    stop_files: dict[str, str] = field(default_factory=dict)  # temperature -> PRE_COND stop file
    criteria: Mapping[str, Any] = field(default_factory=dict)  # config report.criteria
    campaign_source: str = "synthetic"

    def at(self, template: str, **wildcards: Any) -> Path:
        """The path of an output under :attr:`results` from its :mod:`brakefiv.paths` template
        (the one the rule that writes it uses; ``campaign`` is this scorecard's)."""
        return paths.at(self.results, template, campaign=self.campaign, **wildcards)

    @property
    def warm(self) -> str:
        """The warmest stop temperature of the campaign (paper A's reference condition)."""
        return max(self.stop_files, key=float)

    @property
    def cold(self) -> str:
        """The coldest stop temperature of the campaign."""
        return min(self.stop_files, key=float)

    @property
    def data_kind(self) -> str:
        """Kind of evidence of a row computed from the campaign's data."""
        if self.campaign_source not in ("synthetic", "files"):
            raise ValueError(f"scorecard: campaign source {self.campaign_source!r} (synthetic or files)")
        return "virtual_rig" if self.campaign_source == "synthetic" else "measured"

    def c(self, key: str) -> float:
        """A threshold of ``report.criteria``; a missing key names itself."""
        if key not in self.criteria:
            raise KeyError(f"config report.criteria.{key}")
        return float(self.criteria[key])


_fmt = E.fmt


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


#: note of every row computed from a synthetic campaign
SELF_CONSISTENCY = (
    "self-consistency: computed from the virtual rig, whose truth is paper A's Table 1 (docs/evidence.md)"
)


def row(
    src: Sources,
    paper: str,
    item: str,
    kind: str,
    output: Path | str,
    record: Record,
    paper_value: str = "",
    ours: str = "",
    difference: str = "",
    note: str = "",
) -> Row:
    """A row whose status follows from its evidence record (:func:`brakefiv.evidence.evaluate`)."""
    v = E.evaluate(record)
    if record.kind == "virtual_rig":
        note = f"{note}; {SELF_CONSISTENCY}" if note else SELF_CONSISTENCY
    return Row(
        paper,
        item,
        kind,
        _rel(src, output) if output else "",
        v.status,
        paper_value,
        ours,
        difference,
        note,
        v.criterion,
        v.source,
        record.kind,
    )


def judged(
    src: Sources,
    paper: str,
    item: str,
    kind: str,
    output: Path,
    checks: list[Check],
    evidence: str,
    null: Check | None = None,
    chance: tuple[Chance, ...] = (),
    paper_value: str = "",
    ours: str = "",
    difference: str = "",
    note: str = "",
) -> Row:
    """A row of kind of evidence ``evidence`` from its checks; ``null`` is a null test written as
    a check that holds when the null is beaten, ``chance`` chance baselines."""
    rec = Record(
        f"{paper} {item}",
        evidence,
        tuple(checks),
        chance=tuple(chance),
        baselines=(Baseline(null),) if null is not None else (),
    )
    return row(src, paper, item, kind, output, rec, paper_value, ours, difference, note)


def analogue(src: Sources, paper: str, item: str, output: Path, drew: str, why: str) -> Row:
    """A figure we draw that has no testable statement in the paper."""
    rec = Record(f"{paper} {item}", "untestable", none=why)
    r = row(
        src,
        paper,
        item,
        "figure",
        output,
        rec,
        "qualitative",
        drew,
        note=f"we drew: {drew}; differs from the paper: {why}",
    )
    return r


# ----------------------------------------------------------------- paper A
def _schematic(paper: str, item: str, stand_in: str, what: str) -> Callable[[Sources], list[Row]]:
    def rows(src: Sources) -> list[Row]:
        rec = Record(f"{paper} {item}", "schematic", none="a schematic or photograph has no data")
        return [row(src, paper, item, "schematic", stand_in, rec, note=f"{what}; stands in: {stand_in}")]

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
    out = src.at(paths.FIG_EXPERIMENT, n=3)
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
    r = judged(
        src,
        "A",
        "Fig. 3",
        "figure",
        out,
        checks,
        src.data_kind,
        paper_value="qualitative",
        ours=f"RMS({src.cold})/RMS({src.warm}) = {_fmt(cw, 3)}",
        note=note,
    )
    if r.status == E.DIFFERS:
        r.note += " (see docs/virtual-rig.md: which findings the virtual rig does not show, and why)"
    return [r]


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
    out = src.at(paths.FIG_EXPERIMENT, n=4)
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
        judged(
            src,
            "A",
            "Fig. 4",
            "figure",
            out,
            checks,
            src.data_kind,
            paper_value="qualitative",
            ours=ours,
            note=note,
        )
    ]


def _a_fig5(src: Sources) -> list[Row]:
    out = src.at(paths.FIG_EXPERIMENT, n=5)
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
            src.data_kind,
            paper_value=f"sound pressure higher and more scattered at {src.cold} degC",
            ours=ours,
        )
    ]


def _paper_a_table(src: Sources) -> pd.DataFrame:
    return _csv(src.resources / "paperA_table1.csv")


def _a_fig6(src: Sources) -> list[Row]:
    out = src.at(paths.FIG_EXPERIMENT, n=6)
    ref = _paper_a_table(src)
    split, tol = src.c("split_speed"), src.c("mu_max_tolerance")
    deciding = _deciding_statements(src)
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
        note = f"maximum of the across-run mean mu-v curve at {temp} degC; rise below {_fmt(split)} km/h"
        if src.data_kind == "virtual_rig" and ("fig6_max", float(temp)) in deciding:
            note += (
                f"; circular: the same statement (maximum {_fmt(paper)} at {temp} degC, 'fig6_max') chose "
                "the "
                "beta reading of Table 1 that is the virtual rig's truth (paperA_table1_readings.csv)"
            )
        r = judged(
            src,
            "A",
            f"Fig. 6 ({temp} degC)",
            "figure",
            out,
            checks,
            src.data_kind,
            paper_value=_fmt(paper),
            ours=_fmt(ours),
            difference=_fmt(ours - paper, 3),
            note=note,
        )
        if r.status == E.DIFFERS:
            r.note += "; tables/paperA_table1_readings.csv: the maximum of eq. (1) per beta reading"
        rows.append(r)
    return rows


def _deciding_statements(src: Sources) -> set[tuple[str, float]]:
    """(statement, temperature) pairs of paper A that decided the Table 1 beta reading (empty
    when the readings table is absent)."""
    path = src.at(paths.ID_TABLE1_READINGS)
    if not path.exists():
        return set()
    ev = _csv(path)
    dec = ev[ev["decides"].map(_truthy)]
    return {(str(a), float(b)) for a, b in zip(dec["statement"], dec["temperature"], strict=True)}


def _table1(src: Sources) -> pd.DataFrame:
    return _csv(src.at(paths.ID_TABLE1))


def _quality_gate(src: Sources, temperature: Any) -> Check | None:
    """The identification stage's quality gate at one temperature (``params.json``
    ``quality``: a parameter on a bound, R2 below the threshold, no convergence, ...) as a
    check; None when the file carries no gate."""
    path = src.at(paths.ID_PARAMS, temp=float(temperature))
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
    path = src.at(paths.ID_TABLE1)
    t1 = _table1(src)
    k, floor = src.c("table1_sd_factor"), src.c("table1_rel_floor")
    rows = []
    for _, r in t1[t1["parameter"].isin(EQ1_PARAMETERS)].iterrows():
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
        one = judged(
            src,
            "A",
            f"Table 1 {r['parameter']} ({r['temperature']} degC)",
            "table",
            path,
            checks,
            src.data_kind,
            paper_value=_fmt(paper),
            ours=_fmt(ours),
            difference=_fmt(ours - paper, 3),
        )
        if one.status == E.DIFFERS:
            one.note = "docs/identification.md discusses the difference; " + one.note
        rows.append(one)
    return rows


def _truthy(x: Any) -> bool:
    return str(x).strip().lower() in ("true", "yes", "1", "1.0")


def _a_table1_readings(src: Sources) -> list[Row]:
    """Table 1's run-together beta cell: one row per reading of it (identify_consistency's
    ``paperA_table1_readings.csv``), with the statements of paper A that decide between them.

    A reading is our reading of a published input, so every such row is an *input*; its
    criterion says whether it satisfies the most deciding statements and more than any other
    reading (which is why ``primary`` is adopted), and it names the deciding statements that
    fail under it. Whether Table 1 agrees with the text at all is :func:`_a_table1_text`.
    """
    path = src.at(paths.ID_TABLE1_READINGS)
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
        one = judged(
            src,
            "A",
            f"Table 1 beta reading {reading} ({split})",
            "reading",
            path,
            [check],
            "input",
            null,
            paper_value="'15.622.3361' (extracted)",
            ours=f"{k} of {n[reading]} hold",
            note=f"{role}; {fails}; docs/identification.md",
        )
        shown = all(c.holds for c in (check, null))
        if reading != "primary" and shown:
            one.note += "; the text supports this reading better than the adopted one"
        rows.append(one)
    return rows


def _a_table1_text(src: Sources) -> list[Row]:
    """Table 1 (adopted reading) against every statement of paper A's text that it can be
    tested on (``paperA_table1_readings.csv``): the paper's numbers against each other.

    *Reproduced* when every statement holds under the adopted reading, otherwise *paper
    internally inconsistent*; the note names the statements that fail under every reading
    (no reading of the cell resolves them).
    """
    path = src.at(paths.ID_TABLE1_READINGS)
    ev = _csv(path)
    ev["ok"] = ev["holds"].map(_truthy)
    adopted = ev[ev["reading"] == "primary"]
    where = _rel(src, path)
    checks = [
        Check(
            f"{r['statement']} ({r['temperature']:g} degC): {r['quantity']} = {_fmt(r['value'])}, "
            f"{r['criterion']} (1 = holds)",
            1.0 if r["ok"] else 0.0,
            ">=",
            1.0,
            where,
        )
        for _, r in adopted.iterrows()
    ]
    by = ev.groupby(["statement", "temperature"])["ok"]
    never = [f"{a} ({b:g} degC)" for (a, b), v in by.any().items() if not v]
    split = str(adopted["split"].iloc[0])
    k, n = int(adopted["ok"].sum()), len(adopted)
    rec = Record("A Table 1 against the text", "consistency", tuple(checks))
    note = (
        f"adopted reading {split}; statements that fail under every reading of the beta cell: "
        + (", ".join(never) if never else "none")
        + "; docs/identification.md"
    )
    return [
        row(
            src,
            "A",
            "Table 1 against the text (adopted reading)",
            "reading",
            path,
            rec,
            "statements of the text",
            f"{k} of {n} hold",
            note=note,
        )
    ]


def _a_fig8(src: Sources) -> list[Row]:
    out = src.at(paths.ID_FIG8)
    path = src.at(paths.ID_TABLE1)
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
                src.data_kind,
                paper_value=_fmt(paper),
                ours=_fmt(ours),
                difference=_fmt(ours - paper, 3),
                note="the paper's own criterion (resources/paperA_reported.csv), measured on the campaign's "
                "data; a constant-mean fit has R2 = 0 and fails it",
            )
        )
    return rows


def _validation_document(src: Sources, temp: str) -> tuple[dict[str, Any], Path]:
    """The Fig. 11 validation document of one temperature and its path: the calibration's
    ``calibrate/T<t>/validation.json`` where it exists, else the in-sample document built from
    the simulate stage's ``stop.nc`` and ``drags.nc`` (:func:`brakefiv.report.validation.legacy_document`)."""
    path = src.at(paths.CAL_VALIDATION, temp=float(temp))
    if path.exists():
        doc = json.loads(path.read_text())
        V.validate(doc, _rel(src, path))
        return doc, path
    stop = src.at(paths.SIM_STOP, temp=float(temp))
    drags = src.at(paths.SIM_DRAGS, temp=float(temp))
    if drags.exists():
        with xr.open_dataset(drags) as dd:
            has = "drag_speed" in dd.dims and dd.sizes["drag_speed"] > 0
        drags_path: Path | None = drags if has else None
    else:
        drags_path = None
    return V.legacy_document(stop, drags_path, src.criteria, src.campaign_source), stop


def _a_fig11(src: Sources) -> list[Row]:
    """Fig. 11 and the drags: one row per criterion of the validation document of each stop
    temperature (held-out stops, exchangeable with the training runs; drags, never fitted); the
    model must beat the strongest null of each; the RMSE rows carry the paper's values."""
    out = src.at(paths.SIM_FIG, name="paperA_fig11")
    rep = _csv(src.resources / "paperA_reported.csv")
    rep = rep[rep["item"] == "Fig. 11"]
    paper = {float(t): float(v) for t, v in zip(rep["temperature"], rep["value"], strict=True)}
    rows = []
    for temp in sorted(src.stop_files, key=float, reverse=True):
        doc, path = _validation_document(src, temp)
        for rec, c in V.records(doc, _rel(src, path)):
            ours, note = V.describe(c, doc)
            pv = paper.get(float(temp)) if c["id"].startswith("stop_rms_nrmse") else None
            if pv is not None:
                note += "; the paper does not define its RMSE's normalisation"
            diff = _fmt(float(c["value"]) - pv, 3) if pv is not None and c["value"] is not None else ""
            rows.append(
                row(
                    src,
                    "A",
                    V.item_name(c["id"], float(temp)),
                    "figure",
                    out,
                    rec,
                    _fmt(pv) if pv is not None else "not in the paper",
                    ours,
                    diff,
                    note,
                )
            )
    return rows


def _plausible_claims(src: Sources) -> pd.DataFrame:
    """The plausible-space claims table (``results/plausible/claims.csv``), every reading."""
    return _csv(src.at(paths.PLAUSIBLE_CLAIMS))


def _repeats() -> dict[str, str]:
    """``{repeated claim id: the id of the claim dropped as its repeat}`` on two temperatures."""
    from brakefiv.simulate.claims import CLAIMS, duplicates

    return {b: a.split("@")[0] for a, b in duplicates(CLAIMS, 2).items()}


def _plausible_note(r: pd.Series, others: pd.DataFrame) -> str:
    """The note of a plausible-space claim: the adopted reading, the share without sustained
    vibration, drivers, the other readings' range and the pooled fraction, repeats."""
    note = (
        f"{r['id']}: {r['claim']}; adopted reading {r['reading']} (n = {r['n']} valid sets); "
        f"no sustained vibration in {100 * r['no_vibration']:.1f} %"
    )
    if isinstance(r.get("drivers"), str) and r["drivers"]:
        note += f"; drivers: {r['drivers']}"
    if isinstance(r.get("argument"), str) and r["argument"]:
        note += f"; {r['argument']}"
    rest = others[(others["id"] == r["id"]) & (others["reading"] != "all") & (others["n"] > 0)]
    pooled = others[(others["id"] == r["id"]) & (others["reading"] == "all")]
    if len(rest):
        note += (
            f"; sensitivity, the {len(rest)} readings the pipeline rejects: "
            f"{100 * rest['fraction'].min():.1f}"
            f"-{100 * rest['fraction'].max():.1f} %"
        )
    if len(pooled):
        note += f", pooled over all readings {100 * float(pooled['fraction'].iloc[0]):.1f} %"
    rep = _repeats().get(str(r["id"]))
    if rep:
        note += (
            f"; also tests {rep} (section 5 (3)), dropped as the same check on the two Table 1 temperatures"
        )
    return note


def _plausible_checks(
    src: Sources, r: pd.Series, where: str
) -> tuple[list[Check], tuple[Baseline, ...], list[Check]]:
    """The checks of a plausible-space claim: the Wilson interval's lower bound against the
    support threshold, the chance baseline of a temperature comparison, and the refutations
    (upper bound, the opposite order)."""
    conf = src.c("plausible_confidence")
    pct = f"{100 * conf:g} %"
    checks = [
        Check(
            f"lower bound of the {pct} Wilson interval of the share of the plausible space where it holds",
            float(r["ci_low"]),
            ">=",
            src.c("plausible_supported"),
            where,
        )
    ]
    baselines: tuple[Baseline, ...] = ()
    both = r.get("both_vibrating", float("nan"))
    if isinstance(both, float | int) and math.isfinite(float(both)):
        baselines = (
            Baseline(
                Check(
                    f"one-sided binomial p of holding in {100 * r['fraction_both']:.1f} % of the "
                    f"{int(both)} sets "
                    "that vibrate at both temperatures (chance 1/2)"
                    if both > 0
                    else "one-sided binomial p (no set vibrates at both temperatures: not testable)",
                    float(r["p_null"]),
                    "<",
                    1.0 - conf,
                    where,
                )
            ),
        )
    refutes = [
        Check(
            f"upper bound of the {pct} Wilson interval",
            float(r["ci_high"]),
            "<=",
            src.c("plausible_not_supported"),
            where,
        )
    ]
    if isinstance(both, float | int) and math.isfinite(float(both)) and both > 0 and "p_opposite" in r:
        refutes.append(
            Check(
                f"one-sided binomial p of the opposite order among the {int(both)} sets vibrating at both "
                "temperatures",
                float(r["p_opposite"]),
                "<",
                1.0 - conf,
                where,
            )
        )
    return checks, baselines, refutes


def _plausible_row(src: Sources, item: str, out: str, r: pd.Series, others: pd.DataFrame) -> Row:
    """One claim over the plausible space, headline = the adopted reading: fraction, Wilson
    interval, the chance baseline of a temperature comparison and the refutation bound; the
    other readings as its sensitivity."""
    where = _rel(src, src.at(paths.PLAUSIBLE_CLAIMS))
    interval = f"[{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}] %"
    note = _plausible_note(r, others)
    checks, baselines, refutes = _plausible_checks(src, r, where)
    rec = Record(
        f"A {item} {r['id']}", "own_model", tuple(checks), baselines=baselines, refutes=tuple(refutes)
    )
    return row(
        src,
        "A",
        f"{item} {r['id']}",
        "claim",
        out,
        rec,
        "holds (qualitative)",
        f"{100 * r['fraction']:.1f} % {interval}: {r['verdict']}",
        "",
        note + "; docs/plausible-space.md",
    )


def _a_claims(src: Sources, item: str, figure: str, pattern: str) -> list[Row]:
    """Rows of the claims of one figure (or of section 5): the share of the plausible parameter
    space in which each holds under the adopted reading, its interval, chance baseline and the
    other readings as sensitivity."""
    out = _rel(src, src.at(paths.SIM_FIG, name=figure)) if figure else _rel(src, src.at(paths.PLAUSIBLE_FIG))
    pl = _plausible_claims(src)
    head = pl[pl["adopted"].map(_truthy)]
    sel = head[head["section"].astype(str).str.contains(pattern, regex=False)]
    if sel.empty:
        rec = Record(f"A {item}", "untestable", none="no testable claim")
        return [row(src, "A", item, "figure", out, rec, note="figure drawn; no testable claim")]
    return [_plausible_row(src, item, out, r, pl[~pl["adopted"].map(_truthy)]) for _, r in sel.iterrows()]


def _a_fig10(src: Sources) -> list[Row]:
    out = src.at(paths.SIM_FIG, name="paperA_fig10")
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
        rec = Record(f"B {item}", "input", none="a published input")
        return [row(src, "B", item, "table", path, rec, note=f"{what}, transcribed with its source")]

    return rows


def _b_schematic(item: str, n: int, what: str) -> Callable[[Sources], list[Row]]:
    def rows(src: Sources) -> list[Row]:
        path = src.at(paths.PAPERB_FIG, n=n)
        out = _rel(src, path)
        if not path.exists():
            raise FileNotFoundError(out)
        rec = Record(f"B {item}", "schematic", none="a schematic or photograph has no data")
        return [row(src, "B", item, "schematic", out, rec, note=f"{what}; stands in: {out}")]

    return rows


def _pb_files(src: Sources, variant: str | None = None) -> dict[str, Path]:
    """Per-speed result files of paper B (the disc's, or a pad variant's), speed -> path."""
    if variant is None:
        files = src.at(paths.PAPERB_DISC, rspeed="R*")
    else:
        files = src.at(paths.PAPERB_PAD, variant=variant, rspeed="R*")
    return {p.stem: p for p in sorted(files.parent.glob(files.name))}


def _variants(src: Sources) -> list[str]:
    """The pad variants of paper B (the directories of :data:`brakefiv.paths.PAPERB_PAD`)."""
    pad = src.at(paths.PAPERB_PAD, variant="*", rspeed="*").parent.parent
    return sorted(p.name for p in pad.iterdir() if p.is_dir())


def _b_table3(src: Sources) -> list[Row]:
    path = src.at(paths.PAPERB_TABLE3)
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
            "published",
            paper_value=f"{len(t)} modes",
            ours=f"{count(hand)} of {n} printed values; exact pi and rounding: {count(naive)} of {n}",
            note="recomputed from the disc diameter and mode orders; docs/greens-function.md",
        )
    ]


def _b_fig2(src: Sources) -> list[Row]:
    out = src.at(paths.PAPERB_FIG, n=2)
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
    s = _csv(src.at(paths.PAPERB_PROCEDURE_SUMMARY))
    return float(s.loc[s["table"] == "Table 4", "resolution_hz"].iloc[0])


def _b_fig3(src: Sources) -> list[Row]:
    """Per speed: the paper's Table 4 peaks against the peaks of our disc spectrum."""
    out = src.at(paths.PAPERB_FIG, n=3)
    paper = _csv(src.resources / "paperB_table4.csv")
    res = _table4_bins(src)
    rows = []
    for s, p in _pb_files(src).items():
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
                "published",
                paper_value=f"{v.size} peaks (Table 4)",
                ours=f"{hits} of {v.size}",
                note="our disc spectra have lines at f_n -/+ w1/2pi",
            )
        )
    return rows


def _b_fig4(src: Sources) -> list[Row]:
    """The paper: the whole spectrum shifts up with speed; ours: centroid per speed."""
    out = src.at(paths.PAPERB_FIG, n=4)
    cent, files = {}, _pb_files(src)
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
            "published",
            paper_value="the whole spectrum shifts to higher frequency with speed",
            ours="; ".join(f"{s}: {_fmt(c)} Hz" for s, c in cent.items()),
            note="eq. (5) moves the two sidebands of each mode apart symmetrically",
        )
    ]


def _t4_checks(src: Sources) -> tuple[pd.DataFrame, list[Check], Path]:
    path = src.at(paths.PAPERB_TABLE4)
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
    out = src.at(paths.PAPERB_FIG, n=5)
    t, checks, _ = _t4_checks(src)
    return [
        judged(
            src,
            "B",
            "Fig. 5",
            "figure",
            out,
            checks,
            "published",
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
                "published",
                paper_value=_fmt(paper),
                ours=_fmt(ours),
                difference=_fmt(ours - paper, 3),
                note="ours: spectral lines of eq. (5) at f_n +- f_rot; docs/greens-function.md "
                "explains the paper's values",
            )
        )
    return rows


def _informative_counts(
    r: pd.Series, k: int, n: int, n_par: int, hits: int
) -> tuple[int, int, int, int, str]:
    """Counts of a paper-procedure row on the informative speeds (those with more values than
    parameters; all values when the row has no speeds): matched, values, parameters, chance
    hits, and the per-speed text."""
    k_inf, n_inf, p_inf = k, n, n_par
    per_speed = ""
    if isinstance(r.get("speeds"), str) and r["speeds"]:
        speeds = r["speeds"].split()
        inform = str(r.get("informative_speeds", "") or "").split()
        k_inf, n_inf = int(r["informative_reproduced"]), int(r["informative_values"])
        p_inf = int(r["informative_parameters"])
        hits = int(r["null_hits_ge_informative"])
        per_speed = "; ".join(
            f"{sp}: {int(r[f'speed_{sp}_reproduced'])} of {int(r[f'speed_{sp}_values'])} with "
            f"{int(r[f'speed_{sp}_parameters'])} parameters (chance mean "
            f"{_fmt(float(r[f'speed_{sp}_null_mean']), 3)}, max {int(r[f'speed_{sp}_null_max'])})"
            for sp in speeds
        )
        empty = [sp for sp in speeds if sp not in inform]
        if empty:
            nv = sum(int(r[f"speed_{sp}_values"]) for sp in empty)
            npar = sum(int(r[f"speed_{sp}_parameters"]) for sp in empty)
            per_speed += (
                f"; {' and '.join(empty)} carry no information: {nv} values against {npar} parameters, "
                "left out of the count below"
            )
    return k_inf, n_inf, p_inf, hits, per_speed


def _b_procedure(table: str) -> Callable[[Sources], list[Row]]:
    """The "paper procedure" of Table 4 or 7 as what it is: a fit to the printed values. Its
    status is at best *description of printed values*; the row lists the free parameters
    (continuous and discrete) against the values matched, says which speeds carry no
    information (no more values than parameters), and must beat chance: the same search on
    random printed tables (drawn per speed), certified by a Clopper-Pearson bound."""

    def rows(src: Sources) -> list[Row]:
        path = src.at(paths.PAPERB_PROCEDURE_SUMMARY)
        where = _rel(src, path)
        s = _csv(path)
        r = s[s["table"] == table].iloc[0]
        n, k = int(r["n_values"]), int(r["reproduced"])
        n_par = int(r["n_parameters"])
        params = ", ".join(
            f"{c.removeprefix('param_')} = {_fmt(float(r[c]), 6)}"
            for c in s.columns
            if c.startswith("param_") and math.isfinite(float(r[c]))
        )
        hits, draws = int(r["null_hits_ge"]), int(r["null_draws"])
        k_inf, n_inf, p_inf, hits, per_speed = _informative_counts(r, k, n, n_par, hits)
        checks = [
            Check(
                f"printed values matched beyond the fit's {p_inf} continuous and grid parameters "
                f"({k_inf} of {n_inf} matched)",
                float(k_inf - p_inf),
                ">",
                0.0,
                where,
            )
        ]
        chance = Chance(
            f"random printed tables (drawn per speed, range {r['null_range_bins']} bins) in which the same "
            "search "
            f"matches at least {k_inf} values",
            hits,
            draws,
            src.c("chance_fraction"),
            src.c("chance_confidence"),
            where,
        )
        rec = Record(f"B {table} paper procedure", "printed", tuple(checks), chance=(chance,))
        frac = k / n if n else float("nan")
        note = (
            f"a fit to the printed values, not a recovered procedure: {r['procedure']}; free continuous "
            f"parameters: {r['free_continuous']}{' (' + params + ')' if params else ''}; free discrete "
            "choices: "
            f"{r['free_discrete']}; {k} of {n} printed values matched ({100 * frac:.0f} %; a procedure that "
            f"explained the table would match at least {100 * src.c('procedure_min_fraction'):.0f} %, "
            "report.criteria.procedure_min_fraction)"
        )
        if per_speed:
            note += f"; per speed: {per_speed}"
        return [
            row(
                src,
                "B",
                f"{table} paper procedure",
                "table",
                path,
                rec,
                f"{n} values",
                f"{k} matched, {int(r['within_one_bin'])} within one bin, {n_par} parameters",
                note=note + "; docs/greens-function.md",
            )
        ]

    return rows


def _random_hits(src: Sources, density: str, speed: str, value: float) -> tuple[int, int]:
    """(draws at least as good as ``value``, draws) of the random-line baseline of one density and
    speed (``matching/random_baseline.nc``: mean nearest-peak errors [%] per draw)."""
    with xr.open_dataset(src.at(paths.PAPERB_RANDOM_BASELINE)) as ds:
        d = ds["mean_error"].sel(density=density, speed=speed).values
    return int(np.sum(d <= value)), int(d.size)


def _t7_check(src: Sources, r: pd.Series, col: str, v: str, path: Path) -> tuple[Check, Chance]:
    paper = float(r["paper_average_printed_percent"])
    ours = float(r[col])
    tol = max(src.c("table7_abs_tolerance"), src.c("table7_rel_tolerance") * paper)
    chk = Check(
        f"|average error ours - paper| {r['speed']} [% points]", abs(ours - paper), "<=", tol, _rel(src, path)
    )
    hits, draws = _random_hits(src, v, str(r["speed"]), ours)
    chance = Chance(
        f"random line sets of our density at least as good as ours ({r['speed']})",
        hits,
        draws,
        src.c("chance_fraction"),
        src.c("chance_confidence"),
        _rel(src, src.at(paths.PAPERB_RANDOM_BASELINE)),
    )
    return chk, chance


def _b_table7(src: Sources) -> list[Row]:
    path = src.at(paths.PAPERB_TABLE7_SUMMARY)
    t = _csv(path)
    rows = []
    for _, r in t.iterrows():
        paper = float(r["paper_average_printed_percent"])
        for v in _variants(src):
            col = f"{v}_average_percent"
            chk, chance = _t7_check(src, r, col, v, path)
            ours = float(r[col])
            rows.append(
                judged(
                    src,
                    "B",
                    f"Table 7 average error ({r['speed']}, {v} parameters)",
                    "table",
                    path,
                    [chk],
                    "published",
                    chance=(chance,),
                    paper_value=_fmt(paper),
                    ours=_fmt(ours),
                    difference=_fmt(ours - paper, 3),
                    note="nearest-peak rule of the paper; null baselines in paperB_null_baseline.csv; "
                    "docs/greens-function.md",
                )
            )
    return rows


def _b_table7_headline(src: Sources) -> list[Row]:
    """Paper B's own headline (about 5 % agreement in Table 7), per speed, against chance:
    random line sets with the density of the paper's predictions, drawn per speed and scored
    by the paper's nearest-peak rule, must do as well in fewer than ``chance_fraction`` of
    the draws (one-sided Clopper-Pearson bound)."""
    path = src.at(paths.PAPERB_TABLE7_SUMMARY)
    base = _rel(src, src.at(paths.PAPERB_RANDOM_BASELINE))
    t = _csv(path)
    rows = []
    for _, r in t.iterrows():
        paper = float(r["paper_average_printed_percent"])
        recomputed = float(r["paper_average_recomputed_percent"])
        hits, draws = _random_hits(src, "paper", str(r["speed"]), recomputed)
        check = Check(
            f"|the paper's average error recomputed from its own pairs - printed| ({r['speed']}) [% points]",
            abs(recomputed - paper),
            "<=",
            max(src.c("table7_abs_tolerance"), src.c("table7_rel_tolerance") * paper),
            _rel(src, path),
        )
        chance = Chance(
            f"random line sets of the paper's density at least as good as the paper's predictions "
            f"({r['speed']})",
            hits,
            draws,
            src.c("chance_fraction"),
            src.c("chance_confidence"),
            base,
        )
        rec = Record(f"B Table 7 headline {r['speed']}", "published", (check,), chance=(chance,))
        rows.append(
            row(
                src,
                "B",
                f"Table 7 paper's agreement against chance ({r['speed']})",
                "table",
                path,
                rec,
                _fmt(paper),
                f"recomputed {_fmt(recomputed)}; random lines as good in {100 * hits / draws:.0f} % of "
                f"{draws} draws",
                _fmt(recomputed - paper, 3),
                note="paper B's own predictions and dynamometer lines (resources/paperB_table7.csv); random "
                "lines uniform in the band at the density of the paper's predictions "
                "(paperB_null_baseline.csv); "
                "docs/greens-function.md section 5",
            )
        )
    return rows


def _b_fig9(src: Sources) -> list[Row]:
    out = src.at(paths.PAPERB_FIG, n=9)
    base = src.at(paths.PAPERB_NULL_BASELINE)
    spacing = float(_csv(base)["paper_density_spacing_hz"].median())
    pred = _csv(src.resources / "paperB_table7.csv")
    rows = []
    for v in _variants(src):
        files = _pb_files(src, v)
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
                "published",
                paper_value=f"comb of spacing {_fmt(spacing)} Hz (Table 7 predictions)",
                ours=f"{min(counts)}-{max(counts)} peaks per speed, "
                + (
                    f"median spacing {_fmt(med)} Hz"
                    if gaps
                    else "median spacing not measurable (one peak per speed)"
                ),
                note="FFT of the closed-loop pad signal; docs/greens-function.md section 3",
            )
        )
    return rows


def _b_fig11(src: Sources) -> list[Row]:
    out = src.at(paths.PAPERB_FIG, n=11)
    path = src.at(paths.PAPERB_TABLE7_SUMMARY)
    t = _csv(path)
    rows = []
    for v in _variants(src):
        pairs = [_t7_check(src, r, f"{v}_average_percent", v, path) for _, r in t.iterrows()]
        checks = [chk for chk, _ in pairs]
        ok = sum(int(chk.holds and ch.beaten) for chk, ch in pairs)
        rows.append(
            judged(
                src,
                "B",
                f"Fig. 11 ({v} parameters)",
                "figure",
                out,
                checks,
                "published",
                chance=tuple(ch for _, ch in pairs),
                paper_value=f"{len(t)} speeds",
                ours=f"{ok} of {len(t)}",
                note="accuracy against the dynamometer, as the Table 7 rows",
            )
        )
    return rows


def _b_audit(src: Sources) -> list[Row]:
    path = src.at(paths.PAPERB_AUDIT)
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
            "consistency",
            ours=desc,
            note="the printed A and I contradict the stated pad mass and the pad's length; a physically "
            "consistent variant is run beside it (docs/greens-function.md section 4)",
        )
    ]


ITEMS: list[Callable[[Sources], list[Row]]] = [
    _schematic("A", "Fig. 1", "docs/virtual-rig.md", "experimental set-up (schematic)"),
    _schematic("A", "Fig. 2", "docs/virtual-rig.md", "specimen geometry (the rig settings are in config)"),
    _a_fig3,
    _a_fig4,
    _a_fig5,
    _a_fig6,
    _schematic("A", "Fig. 7", paths.pattern(paths.ID_CONVERGENCE_FIG, campaign="<campaign>"), "GA flowchart"),
    _a_fig8,
    _a_table1,
    _a_table1_readings,
    _a_table1_text,
    _schematic("A", "Fig. 9", "docs/brake-model.md", "brake-system model (schematic)"),
    _a_fig10,
    _a_fig11,
    lambda s: _a_claims(s, "Fig. 12", "paperA_fig12", "Fig. 12"),
    lambda s: _a_claims(s, "Fig. 13", "paperA_fig13", "Fig. 13"),
    lambda s: _a_claims(s, "Fig. 14", "paperA_fig14", "Fig. 14"),
    lambda s: _a_claims(s, "Fig. 15", "paperA_fig15", "Fig. 15"),
    lambda s: _a_claims(s, "Sec. 5", "", "5 ("),
    _b_schematic("Fig. 1", 1, "disc-pad set-up (schematic)"),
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
    _b_schematic("Fig. 6", 6, "friction-pair modelling (schematic)"),
    _b_schematic("Fig. 7", 7, "closed-loop block diagram (schematic)"),
    _b_schematic("Fig. 8", 8, "dynamometer overview (picture)"),
    _b_fig9,
    _b_schematic(
        "Fig. 10",
        10,
        "dynamometer spectra, published as a picture only; "
        "the Table 7 experimental lines drawn as a spectrum",
    ),
    _b_table7,
    _b_procedure("Table 7"),
    _b_table7_headline,
    _b_fig11,
]


def build(src: Sources) -> list[Row]:
    """All scorecard rows; an item whose output cannot be read becomes a ``missing`` row.

    Raises ``ValueError`` (an engine guard) if a row is ``reproduced`` without a criterion, or
    if a row of the virtual rig is ``reproduced``.

    Parameters
    ----------
    src : Sources
        Where the outputs are and the criteria (``report.criteria``).

    Returns
    -------
    list of Row
        Every scorecard row, in the scorecard's order.
    """
    rows: list[Row] = []
    for fn in ITEMS:
        try:
            rows.extend(fn(src))
        except (OSError, KeyError, ValueError, IndexError) as err:
            name = getattr(fn, "__name__", "item")
            rows.append(Row("?", name, "?", "", E.MISSING, note=f"{type(err).__name__}: {err}"))
    bad = [
        r.item
        for r in rows
        if r.status == E.REPRODUCED and (not r.criterion or r.criterion.startswith("none"))
    ]
    if bad:
        raise ValueError(f"scorecard rows 'reproduced' without a criterion: {bad}")
    rig = [r.item for r in rows if r.status == E.REPRODUCED and r.evidence == "virtual_rig"]
    if rig:
        raise ValueError(f"scorecard rows of the virtual rig called 'reproduced': {rig}")
    return rows


def to_frame(rows: list[Row]) -> pd.DataFrame:
    """The scorecard rows as a table (``scorecard.csv``), one column per field of :class:`Row`.

    Parameters
    ----------
    rows : list of Row
        Rows of :func:`build`.

    Returns
    -------
    pandas.DataFrame
        One line per row (``scorecard.csv``).
    """
    return pd.DataFrame([asdict(r) for r in rows], columns=[f.name for f in fields(Row)])


def status_counts(rows: list[Row]) -> dict[str, int]:
    """Rows per status, every status of the vocabulary (zeros included) in :data:`STATUSES` order."""
    counts = dict.fromkeys(STATUSES, 0)
    for r in rows:
        counts[r.status] = counts.get(r.status, 0) + 1
    return counts


def to_markdown(rows: list[Row], campaign: str) -> str:
    """``results/REPRODUCTION.md``: the status counts and their definitions, then every row.

    Parameters
    ----------
    rows : list of Row
        Rows of :func:`build`.
    campaign : str
        Campaign of the headline rows.

    Returns
    -------
    str
        The Markdown text.
    """
    counts = status_counts(rows)
    head = [
        "# Reproduction scorecard",
        "",
        f"Campaign `{campaign}` (paper A) and `paperB`. Generated from the pipeline's outputs "
        "(`workflow/rules/report.smk`, `brakefiv.report.scorecard`, the evidence engine "
        "`brakefiv.evidence`); paper values from `resources/`; thresholds from the config section "
        "`report.criteria`. Every row states "
        "its criterion (each check and each null it must beat, with the value measured and the threshold), "
        "its kind of evidence and a status that follows from the two (docs/evidence.md).",
        "",
        "| status | rows | meaning |",
        "|---|---|---|",
    ]
    head += [f"| {k} | {n} | {E.STATUSES[k]} |" for k, n in counts.items() if n or k != E.MISSING]
    head += [
        "",
        "| paper | item | kind | output | paper's value | ours | difference | evidence | status | criterion "
        "| note |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]

    def cell(x: str) -> str:
        return str(x).replace("|", "\\|")

    body = [
        f"| {r.paper} | {cell(r.item)} | {r.kind} | `{r.output}` | {cell(r.paper_value)} | {cell(r.ours)} | "
        f"{r.difference} | {r.evidence} | {r.status} | {cell(r.criterion)} | {cell(r.note)} |"
        for r in rows
    ]
    return "\n".join(head + body) + "\n"
