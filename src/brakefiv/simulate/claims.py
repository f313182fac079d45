"""Testable claims of paper A sections 4.1, 4.2 and 5 (Wang et al. 2026), as data.

Each claim is one :class:`Claim` record (its id, the paper's statement, the quantity it is
about, the predicate and the config key of its threshold) in :data:`CLAIMS`. :func:`checks`
turns a record into checks of the project's one evidence engine (:mod:`brakefiv.evidence`) on a
*context* that supplies the quantities, and :func:`evaluate` writes them as the claims table:

* :class:`RunContext` - one parameter set: the constant-speed runs, the rig stops, the
  temperature sweep, the identified laws and the onset table of one campaign
  (``tables/paperA_claims.csv``, :func:`build_claims`);
* ``plausible.SpaceContext`` - arrays over the sampled plausible parameter space (one value
  per sample), the same predicates evaluated element-wise (:mod:`brakefiv.simulate.plausible`).

Adding a claim is one entry in :data:`CLAIMS` (plus, for a new quantity, one entry in
:data:`QUANTITIES`). A claim that compares temperatures compares the coldest with the warmest
temperature of the context (paper A: -20 and 20 degC).

**No sustained vibration.** A vibration quantity (RMS accelerations, sliding-velocity amplitude,
stick fraction) counts only where the vibration is sustained: where its RMS is at least the
floor ``simulate.claims.rms_floor`` (pad: m s-2, disc and wheelset: rad s-2). Below the floor the
value is the decaying start transient, numerical residue; the engine treats it as 0 (no
vibration) in the predicates and the table says "no sustained vibration". So "cold > warm" with
silence at both temperatures does not hold, and a ratio of two residues is never a claim's
evidence. Nothing is tuned to make a claim hold.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brakefiv.evidence import Check, holds_all
from brakefiv.simulate.model import Friction

__all__ = [
    "CLAIMS",
    "COLUMNS",
    "EXTRA_COLUMNS",
    "NO_VIBRATION",
    "PREDICATES",
    "Claim",
    "Quantity",
    "QUANTITIES",
    "RunContext",
    "build_claims",
    "checks",
    "duplicates",
    "evaluate",
    "holds",
    "holds_at",
    "to_markdown",
]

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
#: columns after COLUMNS in paperA_claims.csv: the sustained-vibration statement and the stability note
EXTRA_COLUMNS = ["vibration", "note"]
NO_VIBRATION = "no sustained vibration"


# ----------------------------------------------------------------- records
@dataclass(frozen=True)
class Quantity:
    """A measured quantity a claim is about.

    ``label`` and ``units`` are written to the table (``label`` may use ``{hi}``, ``{lo}``,
    ``{threshold}`` of the claims config); ``source`` names what the context must provide
    (``constant``, ``stop``, ``sweep``, ``identified``, ``onset``); ``vibration`` names the
    floor channel (``pad`` or ``angular``) of a vibration quantity, "" for other quantities;
    ``speed`` is ``hi`` or ``lo`` for a constant-speed quantity.
    """

    label: str
    units: str
    source: str
    name: str = ""
    speed: str = ""
    vibration: str = ""


@dataclass(frozen=True)
class Claim:
    """One testable claim of paper A.

    Parameters
    ----------
    id : str
        Claim id (``A4.2-4``; a per-temperature claim gets ``@<T>`` appended).
    section : str
        Section / figure of paper A the claim is from.
    text : str
        The paper's statement in our words (may use ``{hi}``/``{lo}``, the speeds in km/h).
    quantity : str
        Key of :data:`QUANTITIES`.
    predicate : str
        Key of :data:`PREDICATES`: ``cold_gt_warm``, ``cold_lt_warm``, ``above``, ``at_most``,
        ``positive``, ``equals_one``, ``raised_by_cooling``.
    threshold : str, optional
        Key of ``simulate.claims`` holding the predicate's threshold (``above``, ``at_most``).
    per_temperature : bool
        Evaluated at each temperature on its own (one row each) instead of cold vs warm.
    """

    id: str
    section: str
    text: str
    quantity: str
    predicate: str
    threshold: str | None = None
    per_temperature: bool = False


def _stop_rms(ctx: RunContext, t: float) -> float:
    ds = ctx.stops.get(t)
    return float(np.sqrt(np.mean(ds["pad_acceleration"].values ** 2))) if ds is not None else np.nan


def _stop_jump(ctx: RunContext, t: float) -> float:
    ds = ctx.stops[t]
    v, a = ds["speed"].values, ds["pad_acceleration"].values
    low = v < ctx.cfg["claims"]["low_speed_threshold"]
    if not (low.any() and (~low).any()):
        return np.nan
    return float(np.sqrt(np.mean(a[low] ** 2)) / np.sqrt(np.mean(a[~low] ** 2)))


def _stop_nrmse(ctx: RunContext, t: float) -> float:
    """Range-normalised RMSE [%] of the stop: the held-out runs' score where the stop is
    calibrated (the headline is out of sample), the all-runs score of the model as published
    otherwise (nothing of it is fitted to the runs)."""
    a = ctx.stops[t].attrs
    return float(a.get("nrmse_range_percent_calibrated_heldout", a["nrmse_range_percent"]))


QUANTITIES: dict[str, Quantity] = {
    "stop_rms_pad": Quantity("RMS pad tangential acceleration over the whole stop", "m s-2", "stop"),
    "stop_jump": Quantity(
        "RMS(v < {low_speed_threshold:g} km/h) / RMS(v >= {low_speed_threshold:g} km/h)", "1", "stop"
    ),
    "stop_nrmse": Quantity(
        "range-normalised RMSE of the RMS-vs-speed curve (held-out runs where the stop is calibrated)",
        "%",
        "stop",
    ),
    "rms_pad@hi": Quantity("RMS pad tangential acceleration", "m s-2", "constant", "rms_pad", "hi", "pad"),
    "rms_wheel@hi": Quantity(
        "RMS wheelset torsional acceleration", "rad s-2", "constant", "rms_wheel", "hi", "angular"
    ),
    "rms_disc@hi": Quantity(
        "RMS disc torsional acceleration", "rad s-2", "constant", "rms_disc", "hi", "angular"
    ),
    "stick_fraction@lo": Quantity(
        "stick fraction (|v_r| < tol v_r0)", "1", "constant", "stick_fraction", "lo", "pad"
    ),
    "slide_amplitude@lo": Quantity(
        "half peak-to-peak pad velocity", "m s-1", "constant", "slide_amplitude", "lo", "pad"
    ),
    "rms_pad@lo": Quantity("RMS pad tangential acceleration", "m s-2", "constant", "rms_pad", "lo", "pad"),
    "rms_wheel@lo": Quantity(
        "RMS wheelset torsional acceleration", "rad s-2", "constant", "rms_wheel", "lo", "angular"
    ),
    "rms_disc@lo": Quantity(
        "RMS disc torsional acceleration", "rad s-2", "constant", "rms_disc", "lo", "angular"
    ),
    "rms_pad_ratio": Quantity(
        "RMS pad acc. at {lo:g} / at {hi:g} km/h", "1", "constant", "rms_pad", "", "pad"
    ),
    "mu_k": Quantity("mu_k", "1", "identified", "mu_k"),
    "alpha": Quantity("alpha", "s m-1", "identified", "alpha"),
    "mu_s": Quantity("mu_s", "1", "identified", "mu_s"),
    "sweep_rms_pad@hi": Quantity("RMS pad acc. over the sweep", "1", "sweep", "rms_pad", "hi", "pad"),
    "sweep_rms_pad@lo": Quantity("RMS pad acc. over the sweep", "1", "sweep", "rms_pad", "lo", "pad"),
    "onset_agreement": Quantity(
        "share of speeds where linear instability = nonlinear self-excitation", "1", "onset"
    ),
}

CLAIMS: list[Claim] = [
    # --- section 4.2, Fig. 11 (deceleration, rig configuration)
    Claim(
        "A4.2-1",
        "4.2 / Fig. 11",
        "Simulated pad tangential vibration over the stop is more severe at low temperature",
        "stop_rms_pad",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-2",
        "4.2 / Fig. 11",
        "Simulated stop vibration rises suddenly at low speed",
        "stop_jump",
        "above",
        "jump_ratio",
        per_temperature=True,
    ),
    Claim(
        "A4.2-3", "4.2 / Fig. 11", RMSE_CLAIM, "stop_nrmse", "at_most", "rmse_threshold", per_temperature=True
    ),
    # --- section 4.2, Figs 12-15 (train configuration, constant speed)
    Claim(
        "A4.2-4",
        "4.2 / Fig. 12",
        "Pad tangential vibration at {hi:g} km/h increases at low temperature",
        "rms_pad@hi",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-5",
        "4.2 / Fig. 13",
        "Wheelset torsional vibration at {hi:g} km/h is greater at low temperature",
        "rms_wheel@hi",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-6",
        "4.2 / Fig. 13",
        "Disc torsional vibration at {hi:g} km/h is greater at low temperature",
        "rms_disc@hi",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-7",
        "4.2 / Fig. 14",
        "The pad undergoes stick-slip at {lo:g} km/h",
        "stick_fraction@lo",
        "positive",
        per_temperature=True,
    ),
    Claim(
        "A4.2-8",
        "4.2 / Fig. 14",
        "Sliding-phase velocity amplitude at {lo:g} km/h is larger at low temperature",
        "slide_amplitude@lo",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-9",
        "4.2 / Fig. 15",
        "Pad tangential vibration at {lo:g} km/h is greater at low temperature",
        "rms_pad@lo",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-10",
        "4.2 / Fig. 15",
        "Wheelset torsional vibration at {lo:g} km/h is greater at low temperature",
        "rms_wheel@lo",
        "cold_gt_warm",
    ),
    Claim(
        "A4.2-11",
        "4.2 / Fig. 15",
        "Disc torsional vibration at {lo:g} km/h is greater at low temperature",
        "rms_disc@lo",
        "cold_gt_warm",
    ),
    # --- section 5 (conclusions)
    Claim(
        "A5-1",
        "5 (1), (3)",
        "Vibration is much stronger at low speed ({lo:g} km/h) than at high speed ({hi:g} km/h)",
        "rms_pad_ratio",
        "above",
        "jump_ratio",
        per_temperature=True,
    ),
    Claim(
        "A5-2-mu_k",
        "5 (2) (input)",
        "At low temperature the identified dynamic friction coefficient mu_k rises",
        "mu_k",
        "cold_gt_warm",
    ),
    Claim(
        "A5-2-alpha",
        "5 (2) (input)",
        "At low temperature the identified decay factor alpha rises",
        "alpha",
        "cold_gt_warm",
    ),
    Claim(
        "A5-2-mu_s",
        "5 (2) (input)",
        "At low temperature the identified static friction coefficient mu_s falls",
        "mu_s",
        "cold_lt_warm",
    ),
    Claim(
        "A5-3@{hi:g}",
        "5 (3) / Figs 13, 15 sweep",
        "A temperature drop raises the pad vibration at {hi:g} km/h (over the sweep)",
        "sweep_rms_pad@hi",
        "raised_by_cooling",
    ),
    Claim(
        "A5-3@{lo:g}",
        "5 (3) / Figs 13, 15 sweep",
        "A temperature drop raises the pad vibration at {lo:g} km/h (over the sweep)",
        "sweep_rms_pad@lo",
        "raised_by_cooling",
    ),
    # --- sec. 4.1: linear stability vs onset of self-excited vibration (not shown in the paper)
    Claim(
        "A4.1-1",
        "4.1 (stability, bifurcation)",
        "The linear stability boundary predicts the onset of self-excited vibration (small start)",
        "onset_agreement",
        "equals_one",
        per_temperature=True,
    ),
]


# ----------------------------------------------------------------- predicates
#: predicate name -> (criterion text of the claims table, operator of the engine's check).
#: Pair predicates compare the coldest with the warmest temperature (the warm value is the
#: check's threshold), single ones a value with the claim's threshold; the checks of
#: :func:`checks` work element-wise on arrays too (plausible space).
PREDICATES: dict[str, tuple[str, str]] = {
    "cold_gt_warm": ("cold > warm", ">"),
    "cold_lt_warm": ("cold < warm", "<"),
    "above": ("> {threshold:g}", ">"),
    "at_most": ("<= {threshold:g} %", "<="),
    "positive": ("> 0", ">"),
    "equals_one": ("= 1", "=="),
}
PAIR_PREDICATES = ("cold_gt_warm", "cold_lt_warm")
#: the fixed thresholds of predicates without a config key
_FIXED = {"positive": 0.0, "equals_one": 1.0}


def checks(claim: Claim, ctx: Any, t: float | None = None) -> list[Check]:
    """The claim as checks of the evidence engine (:mod:`brakefiv.evidence`) on a context.

    A pair predicate gives one check ``value(cold) op value(warm)``; ``raised_by_cooling`` two
    (the largest step towards a warmer temperature is <= 0, the coldest value exceeds the
    warmest); a single predicate one check at temperature ``t``. Values are floats on one
    parameter set and arrays over the plausible space. Raises KeyError when the context lacks
    the claim's quantity, ValueError when a single predicate gets no temperature.
    """
    q = QUANTITIES[claim.quantity]
    if claim.predicate == "raised_by_cooling":
        y = np.asarray(ctx.series(q), dtype=float)  # (..., temperature) ascending, residue = 0
        return [
            Check(
                f"largest rise of {q.label} towards a warmer temperature",
                np.max(np.diff(y, axis=-1), axis=-1),
                "<=",
                0.0,
                unit=q.units,
            ),
            Check(
                f"{q.label} at the coldest temperature",
                y[..., 0],
                ">",
                y[..., -1],
                unit=q.units,
                reference="the warmest",
            ),
        ]
    op = PREDICATES[claim.predicate][1]
    if claim.predicate in PAIR_PREDICATES:
        return [
            Check(
                f"{q.label} at {ctx.cold:g} degC",
                ctx.value(q, ctx.cold),
                op,
                ctx.value(q, ctx.warm),
                unit=q.units,
                reference=f"at {ctx.warm:g} degC",
            )
        ]
    if t is None:
        raise ValueError(f"claim {claim.id}: predicate {claim.predicate!r} needs a temperature")
    thr = _FIXED.get(claim.predicate)
    if thr is None:
        thr = float(ctx.cfg["claims"][claim.threshold])
    return [Check(f"{q.label} at {t:g} degC", ctx.value(q, t), op, thr, unit=q.units)]


def holds(claim: Claim, ctx: Any) -> Any:
    """Truth of ``claim`` on a context: bool (one set) or bool array (one per sample).

    Raises KeyError when the context lacks the claim's quantity (the caller reports it).
    """
    return holds_all(checks(claim, ctx))


def holds_at(claim: Claim, ctx: Any, t: float) -> Any:
    """Truth of a per-temperature claim at temperature ``t``."""
    return holds_all(checks(claim, ctx, t))


def duplicates(claims: list[Claim], n_temperatures: int) -> dict[str, str]:
    """Claims that repeat another claim's test on a context with ``n_temperatures`` temperatures.

    With two temperatures, "a temperature drop raises X" (``raised_by_cooling`` over a sweep
    quantity) is "X is larger at the cold temperature" (``cold_gt_warm`` on the constant-speed
    quantity of the same variable and speed): the same check on the same values. Returns
    ``{repeating id: repeated id}`` (ids as written, ``{hi}``/``{lo}`` unformatted).

    Parameters
    ----------
    claims : list of Claim
        The claim records.
    n_temperatures : int
        Temperatures of the context.

    Returns
    -------
    dict
        Repeating claim id -> the id of the claim it repeats.
    """
    if n_temperatures != 2:
        return {}
    out = {}
    for c in claims:
        if c.predicate != "raised_by_cooling":
            continue
        q = QUANTITIES[c.quantity]
        for d in claims:
            p = QUANTITIES[d.quantity]
            if (
                d.predicate == "cold_gt_warm"
                and p.source == "constant"
                and (p.name, p.speed, p.vibration) == (q.name, q.speed, q.vibration)
            ):
                out[c.id] = d.id
                break
    return out


# ----------------------------------------------------------------- one parameter set
@dataclass
class RunContext:
    """Quantities of one parameter set (one campaign's runs), for :func:`evaluate`.

    ``constant[(temp, speed)]`` are the constant-speed runs (attributes ``rms_pad`` ...),
    ``stops[temp]`` the rig-configuration decelerations, ``sweep`` the temperature sweep,
    ``identified`` the identified laws, ``onset`` the rows of ``stage.onset_table``, ``cfg``
    the simulate config section (``constant``, ``claims``).
    """

    constant: dict[tuple[float, float], xr.Dataset]
    stops: dict[float, xr.Dataset]
    sweep: xr.Dataset | None
    identified: dict[float, Friction]
    cfg: dict[str, Any]
    onset: list[dict[str, Any]] | None = None

    @property
    def temps(self) -> list[float]:
        return sorted(self.identified)

    @property
    def warm(self) -> float:
        return self.temps[-1]

    @property
    def cold(self) -> float:
        return self.temps[0]

    def speed(self, key: str) -> float:
        return float(self.cfg["constant"]["high_speed" if key == "hi" else "low_speed"])

    def floor(self, channel: str) -> float:
        return float(self.cfg["claims"]["rms_floor"][channel])

    def _attr(self, t: float, speed: float, name: str) -> float:
        ds = self.constant.get((t, speed))
        return float(ds.attrs[name]) if ds is not None else np.nan

    def sustained(self, q: Quantity, t: float, speed_key: str | None = None) -> bool:
        """Vibration of ``q`` at ``t`` is sustained (its RMS channel reaches the floor)."""
        speed = self.speed(speed_key or q.speed)
        rms = "rms_pad" if q.vibration == "pad" else q.name
        return bool(self._attr(t, speed, rms) >= self.floor(q.vibration))

    def raw(self, q: Quantity, t: float) -> float:
        """The measured value (residue included), as written to the table."""
        if q.source == "constant":
            if q.name == "rms_pad" and not q.speed:
                return self._ratio(t, residue=False)  # a ratio of residues is never shown
            return self._attr(t, self.speed(q.speed), q.name)
        if q.source == "stop":
            if t not in self.stops:
                raise KeyError("no stop")
            return {
                "stop_rms_pad": _stop_rms,
                "stop_jump": _stop_jump,
                "stop_nrmse": _stop_nrmse,
            }[_qkey(q)](self, t)
        if q.source == "identified":
            return float(self.identified[t][q.name])
        if q.source == "onset":
            row = next((o for o in self.onset or [] if o["temperature"] == t), None)
            if row is None:
                raise KeyError("no onset table")
            return float(row["agree_small"])
        raise KeyError(q.source)

    def _ratio(self, t: float, residue: bool) -> float:
        """Low- over high-speed pad RMS; with ``residue=False`` a run below the floor is 0
        (inf: vibration at low speed only; nan: none at either speed)."""
        hi, lo = self.speed("hi"), self.speed("lo")
        rh, rl = self._attr(t, hi, "rms_pad"), self._attr(t, lo, "rms_pad")
        if not residue:
            fl = self.floor("pad")
            rh, rl = (rh if rh >= fl else 0.0), (rl if rl >= fl else 0.0)
            if rh == 0.0 and rl == 0.0:
                return np.nan
        return rl / rh if rh > 0 else float("inf")

    def value(self, q: Quantity, t: float) -> float:
        """The value the predicate sees: a vibration quantity below the floor is 0."""
        if q.vibration and q.source == "constant":
            if not q.speed:
                return self._ratio(t, residue=False)
            return self.raw(q, t) if self.sustained(q, t) else 0.0
        return self.raw(q, t)

    def series(self, q: Quantity) -> np.ndarray:
        if self.sweep is None:
            raise KeyError("no sweep")
        y = np.asarray(self.sweep[q.name].sel(speed=self.speed(q.speed)).values, dtype=float)
        return np.where(y >= self.floor(q.vibration), y, 0.0)

    def vibration_note(self, q: Quantity, temps: list[float]) -> str:
        """ "no sustained vibration at ..." for the temperatures where ``q`` is residue."""
        if not (q.vibration and q.source in ("constant", "sweep")):
            return ""
        speeds = ("hi", "lo") if not q.speed else (q.speed,)
        parts = []
        for sk in speeds:
            quiet = [
                t for t in temps if (t, self.speed(sk)) in self.constant and not self.sustained(q, t, sk)
            ]
            if quiet:
                fl = self.floor(q.vibration)
                unit = "m s-2" if q.vibration == "pad" else "rad s-2"
                parts.append(
                    f"{NO_VIBRATION} at {self.speed(sk):g} km/h, "
                    f"{', '.join(f'{t:g}' for t in quiet)} degC (RMS < floor {fl:g} {unit})"
                )
        return "; ".join(parts)


def _qkey(q: Quantity) -> str:
    return next(k for k, v in QUANTITIES.items() if v is q)


def _fmt_cfg(text: str, ctx: RunContext, thr: float | None = None) -> str:
    c = ctx.cfg["claims"]
    return text.format(
        hi=ctx.speed("hi"),
        lo=ctx.speed("lo"),
        threshold=thr if thr is not None else float("nan"),
        low_speed_threshold=float(c["low_speed_threshold"]),
    )


def _yes(x: Any) -> str:
    return "yes" if bool(x) else "no"


def _sweep_row(cl: Claim, q: Quantity, ctx: RunContext, base: dict[str, Any]) -> dict[str, Any]:
    """The row of a ``raised_by_cooling`` claim on the temperature sweep: the quantity at the
    cold and warm ends and whether it is monotone."""
    t = ctx.sweep["temperature"].values
    y = ctx.sweep[q.name].sel(speed=ctx.speed(q.speed)).values
    mono = bool(np.all(np.diff(y) <= 0))
    row = {
        **base,
        "id": _fmt_cfg(cl.id, ctx),
        "quantity": f"RMS pad acc. at {t.min():g} / at {t.max():g} degC; monotone: {mono}",
        "T_warm": float(t.max()),
        "value_warm": float(y[-1]),
        "T_cold": float(t.min()),
        "value_cold": float(y[0]),
        "holds": _yes(holds(cl, ctx)),
        "vibration": _sweep_note(ctx, q, t, y),
    }
    return row


def _per_temperature_rows(
    cl: Claim, q: Quantity, ctx: RunContext, base: dict[str, Any]
) -> list[dict[str, Any]]:
    """The rows of a per-temperature claim, one per temperature (not testable where the
    quantity is missing)."""
    nan = float("nan")
    rows: list[dict[str, Any]] = []
    for t in ctx.temps:
        row = {**base, "id": f"{cl.id}@{t:g}", "T_warm": t, "T_cold": nan, "value_cold": nan}
        try:
            row["value_warm"] = ctx.raw(q, t)
        except KeyError as err:
            why = "no stop" if q.source == "stop" else str(err).strip("'")
            rows.append({**row, "value_warm": nan, "criterion": "", "holds": f"not testable ({why})"})
            continue
        if cl.quantity == "onset_agreement":
            sub = next(o for o in ctx.onset or [] if o["temperature"] == t)["subcritical_speeds"]
            if sub:
                row["quantity"] += (
                    f"; subcritical (large start only) at {', '.join(f'{x:g}' for x in sub)} km/h"
                )
        v = ctx.value(q, t)
        row["holds"] = _yes(holds_at(cl, ctx, t)) if np.isfinite(v) or np.isinf(v) else "no"
        row["vibration"] = ctx.vibration_note(q, [t])
        rows.append(row)
    return rows


def evaluate(claims: list[Claim], ctx: RunContext) -> pd.DataFrame:
    """Evaluate claim records on one parameter set: one table row per claim (and temperature).

    Parameters
    ----------
    claims : list of Claim
        The records (usually :data:`CLAIMS`).
    ctx : RunContext
        The runs of one campaign.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS` + ``vibration``: values in the quantity's units, ``holds``
        ``yes``/``no`` or ``not testable (...)``, ``vibration`` the "no sustained vibration"
        statement where a vibration quantity is below the RMS floor.
    """
    nan = float("nan")
    temps = ctx.temps
    two = len(temps) >= 2
    rows: list[dict[str, Any]] = []
    for cl in claims:
        q = QUANTITIES[cl.quantity]
        thr = float(ctx.cfg["claims"][cl.threshold]) if cl.threshold else None
        pred = "non-increasing in T, cold end higher" if cl.predicate == "raised_by_cooling" else None
        crit = pred or _fmt_cfg(PREDICATES[cl.predicate][0], ctx, thr)
        base = {
            "section": cl.section,
            "claim": _fmt_cfg(cl.text, ctx),
            "quantity": _fmt_cfg(q.label, ctx),
            "units": q.units,
            "criterion": crit,
        }
        if q.source == "onset" and not ctx.onset:
            continue
        if (
            q.source == "stop"
            and not cl.per_temperature
            and not all(t in ctx.stops for t in {temps[0], temps[-1]})
        ):
            continue
        if cl.predicate == "raised_by_cooling":
            if ctx.sweep is not None:
                rows.append(_sweep_row(cl, q, ctx, base))
            continue
        if cl.per_temperature:
            rows += _per_temperature_rows(cl, q, ctx, base)
            continue
        if q.source == "identified" and not two:
            continue
        tw = ctx.warm
        row = {**base, "id": cl.id, "T_warm": tw, "value_warm": ctx.raw(q, tw)}
        if not two:
            rows.append({**row, "T_cold": nan, "value_cold": nan, "holds": "not testable (one temperature)"})
            continue
        tc = ctx.cold
        row.update({"T_cold": tc, "value_cold": ctx.raw(q, tc), "holds": _yes(holds(cl, ctx))})
        row["vibration"] = ctx.vibration_note(q, [tw, tc])
        rows.append(row)
    df = pd.DataFrame(rows, columns=COLUMNS + ["vibration"])
    df["vibration"] = df["vibration"].fillna("")
    return df


def _sweep_note(ctx: RunContext, q: Quantity, t: np.ndarray, y: np.ndarray) -> str:
    quiet = t[y < ctx.floor(q.vibration)]
    if quiet.size == 0:
        return ""
    return (
        f"{NO_VIBRATION} at {ctx.speed(q.speed):g} km/h, {', '.join(f'{x:g}' for x in quiet)} degC "
        f"(RMS < floor {ctx.floor(q.vibration):g} m s-2)"
    )


def _stability_notes(ctx: RunContext) -> dict[str, str]:
    """Linear-stability note per constant-speed claim (from the runs' ``growth_rate``)."""
    notes: dict[str, str] = {}
    for sk in ("hi", "lo"):
        speed = ctx.speed(sk)
        ids = [
            c.id
            for c in CLAIMS
            if not c.per_temperature
            and QUANTITIES[c.quantity].source == "constant"
            and QUANTITIES[c.quantity].speed == sk
        ]
        tg = [
            (t, float(ctx.constant[(t, speed)].attrs["growth_rate"]))
            for t in ctx.temps
            if (t, speed) in ctx.constant
        ]
        if not tg:
            continue
        g = [x for _, x in tg]
        rates = ", ".join(f"{x:.3g} at {t:g} degC" for t, x in tg)
        if all(x < 0 for x in g):
            note = (
                f"steady sliding linearly stable at all temperatures (max Re lambda {rates} 1/s): "
                "the RMS is the decaying start transient"
            )
        elif all(x > 0 for x in g):
            note = f"self-excited at all temperatures (max Re lambda {rates} 1/s): limit cycles compared"
        else:
            note = f"stable at some temperatures, unstable at others (max Re lambda {rates} 1/s)"
        notes.update(dict.fromkeys(ids, note))
    return notes


def build_claims(
    constant: dict[tuple[float, float], xr.Dataset],
    stops: dict[float, xr.Dataset],
    sweep: xr.Dataset,
    identified: dict[float, Friction],
    cfg: dict[str, Any],
    onset: list[dict[str, Any]] | None = None,
) -> pd.DataFrame:
    """Claims table of one campaign (``tables/paperA_claims.csv``): :data:`CLAIMS` on its runs.

    Parameters
    ----------
    constant : dict
        ``(temperature [degC], speed [km/h]) -> `` constant-speed run dataset.
    stops : dict
        ``temperature -> `` rig-configuration stop dataset.
    sweep : xarray.Dataset
        Temperature sweep (``stage.temperature_sweep``).
    identified : dict
        ``temperature -> `` identified :class:`Friction`.
    cfg : dict
        The ``simulate`` config section (needs ``constant`` and ``claims``).
    onset : list of dict, optional
        Rows of ``stage.onset_table``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS` + :data:`EXTRA_COLUMNS`.
    """
    ctx = RunContext(constant, stops, sweep, identified, cfg, onset)
    df = evaluate(CLAIMS, ctx)
    df["note"] = df["id"].map(_stability_notes(ctx)).fillna("")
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
