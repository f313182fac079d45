"""The registry of causes: one object per cause of the fixed vocabulary.

Every cause is one :class:`~brakefiv.diagnose.candidates.Cause` object with

* ``signature(...)``: the cause's tests (a direct test that isolates it, indirect tests);
* ``extend(...)``: the baseline model extended by the cause;
* ``gain(...)``: the held-out gain of that extension;
* ``finding(...)``: the ``findings`` entry when the cause is named.

The friction causes (kind ``friction``: one self-contained object per module, :mod:`.viscous`,
:mod:`.fade`, :mod:`.memory`, each with its model term, tests, rivals and probe; listed in
:data:`FRICTION_REGISTRY`) share a joint fit and are named by
:func:`brakefiv.diagnose.analysis.diagnose_friction`; the vibration causes and the artefact
(kinds ``vibration`` and ``artefact``, below) are evaluated one after the other by
:func:`evaluate_vibration` on a shared :class:`VibrationContext` (the hum lines a named
``sensor_hum`` removes are used by the later causes). :data:`REGISTRY` lists them in the order
of the vocabulary; :data:`brakefiv.diagnose.VOCABULARY` is derived from it. The names are those
of the virtual rig's effect catalogue (``brakefiv.rig.effects.CATALOGUE``); a test ties the two
without either package importing the other.

The causes of the calibration chain (kind ``calibration``: what the model as published lacks
against the measured vibration, :data:`CALIBRATION_REGISTRY`) are objects of the same kind,
evaluated per temperature on a :class:`CalibrationContext` by
:func:`brakefiv.diagnose.calibration.calibration_section`. They are not in the vocabulary of
findings: they explain the baseline, and ``findings`` stay the effects beyond it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from brakefiv.diagnose.candidates import Cause, FrictionCause
from brakefiv.diagnose.fade import FADE
from brakefiv.diagnose.memory import MEMORY
from brakefiv.diagnose.series import Condition
from brakefiv.diagnose.spectral import (
    detect_fixed_lines,
    detect_runout,
    hum_gain,
    runout_gain,
    runout_model_gain,
    stiffness_analysis,
)
from brakefiv.diagnose.viscous import VISCOUS
from brakefiv.laws import Friction

__all__ = [
    "CALIBRATION_REGISTRY",
    "FRICTION_REGISTRY",
    "REGISTRY",
    "CalibrationContext",
    "MissingExcitationCause",
    "UncalibratedModesCause",
    "DiscRunoutCause",
    "PadStiffnessTemperatureCause",
    "SensorHumCause",
    "VibrationContext",
    "evaluate_vibration",
    "names",
]


def _none_gain() -> dict:
    """Gain record of a cause whose extension could not be evaluated."""
    return {
        "metric": "n/a",
        "baseline": float("nan"),
        "extended": float("nan"),
        "relative_reduction": 0.0,
        "significant": False,
    }


@dataclass
class VibrationContext:
    """What the vibration causes share: the conditions, settings and earlier results.

    ``sc`` is the spectral settings (``diagnose.spectral`` plus the gain and signature keys),
    ``friction`` the baseline law with its values per temperature and ``model_cfg`` the
    ``simulate`` section (for the disc-runout re-simulation); ``hum_lines`` [Hz] are the lines
    of a named sensor hum (removed by the later analyses), ``alone`` the gains of extensions
    alone where they differ from their named gain. ``calibration`` holds the calibrated
    baseline per temperature (``vibration.json`` documents, from the stop files): the causes
    are then judged against it (the runout re-simulation runs the calibrated pad model, the
    stiffness evidence carries the calibrated modes).
    """

    by_t: Mapping[float, Sequence[Condition]]
    sc: Mapping[str, Any]
    friction: Mapping[float, Friction] | None = None
    model_cfg: Mapping[str, Any] | None = None
    hum_lines: list[float] = field(default_factory=list)
    alone: dict[str, dict] = field(default_factory=dict)
    state: dict[str, Any] = field(default_factory=dict)
    calibration: Mapping[float, Mapping[str, Any]] = field(default_factory=dict)

    @property
    def conds(self) -> list[Condition]:
        """All conditions of all temperatures."""
        return [c for cs in self.by_t.values() for c in cs]


class SensorHumCause(Cause):
    """Narrow lines in both accelerometers in every condition, absent from sound (artefact)."""

    def signature(self, ctx: VibrationContext) -> dict:
        lines = detect_fixed_lines(ctx.conds, ctx.sc)
        ctx.state["lines"] = lines
        found = lines.get("harmonic_frequencies", []) if lines["fundamental"] else []
        ctx.state["candidate_lines"] = found
        if found:
            return {
                "test": "narrow line in both accelerometer PSDs in every condition, not in sound",
                "z": float("inf"),
                "testable": True,
                **{k: v for k, v in lines.items() if k != "lines"},
                "lines": lines["lines"],
            }
        return {"test": "fixed lines in every condition", "z": 0.0, "testable": True, "lines": lines["lines"]}

    def extend(self, ctx: VibrationContext) -> list[float]:
        """The extension: line removal at these harmonic frequencies [Hz] before spectral analysis."""
        return list(ctx.state["candidate_lines"])

    def gain(self, ctx: VibrationContext) -> dict:
        lines = self.extend(ctx)
        return hum_gain(ctx.conds, lines, ctx.sc) if lines else _none_gain()

    def evaluate(self, ctx: VibrationContext) -> tuple[dict, dict | None]:
        sig = self.signature(ctx)
        g = self.gain(ctx)
        ok = bool(ctx.state["candidate_lines"]) and bool(g["significant"])
        entry = {
            "gain": g,
            "signature": sig,
            "eligible": ok,
            "signature_passed": bool(ctx.state["candidate_lines"]),
        }
        ctx.hum_lines = list(ctx.state["candidate_lines"]) if ok else []
        return entry, self.finding(ctx, entry) if ok else None

    def finding(self, ctx: VibrationContext, entry: Mapping) -> dict:
        lines = ctx.state["lines"]
        return {
            "cause": self.name,
            "ambient_temperature": None,
            "estimate": {"frequency": lines["fundamental"], "harmonics": lines["harmonics"]},
            "gain": entry["gain"],
            "evidence": {
                "artefact": True,
                "interpretation": "measurement artefact, not physics: remove it in preprocessing",
                "extension": "line removal (notch) at the estimated harmonics before spectral analysis",
                "signature": entry["signature"],
            },
        }

    def detectability(self, ctx: VibrationContext) -> dict:
        return {
            "parameter": "line level above the spectral background",
            "units": "dB",
            "limit": float(ctx.sc["line_db"]),
            "test": "a line must stand line_db above the running-median background in both "
            "accelerometers in every condition",
        }


class DiscRunoutCause(Cause):
    """Clamp-force ripple at an order of the disc rotation (angle-domain order analysis)."""

    def signature(self, ctx: VibrationContext) -> dict:
        det = detect_runout(ctx.conds, ctx.sc)
        ctx.state["runout"] = det
        n_speeds = len({round(c.nominal_speed, 6) for c in ctx.conds if c.mode == "drag"})
        tracked = det["testable"] and (
            det.get("from_stops", False) or len(det.get("drag_speeds_km_h", [])) >= min(2, max(n_speeds, 1))
        )
        sig = {k: v for k, v in det.items() if k not in ("rows", "orders")}
        sig["test"] = "clamp-force ripple at an order of the disc rotation (angle-domain order analysis)"
        sig["tracks_speed"] = bool(tracked)
        ctx.state["runout_passed"] = bool(
            det["testable"]
            and det["z"] >= ctx.sc["runout_z"]
            and det["amplitude"] >= ctx.sc["runout_min_amplitude"]
            and tracked
        )
        return sig

    def extend(self, ctx: VibrationContext) -> dict:
        """The extension: clamp-force forcing F_b (1 + A cos(n theta)) of order n, amplitude A [1]."""
        det = ctx.state["runout"]
        return {"order": det["order"], "amplitude": det["amplitude"]}

    def gain(self, ctx: VibrationContext) -> dict:
        det = ctx.state["runout"]
        return runout_gain(det, ctx.sc) if det["testable"] else _none_gain()

    def evaluate(self, ctx: VibrationContext) -> tuple[dict, dict | None]:
        sig = self.signature(ctx)
        passed = ctx.state["runout_passed"]
        g = self.gain(ctx)
        entry = {
            "gain": g,
            "signature": sig,
            "signature_passed": passed,
            "eligible": bool(passed and g["significant"]),
        }
        if not entry["eligible"]:
            return entry, None
        model_gain = None
        if ctx.friction is not None and ctx.model_cfg is not None:
            model_gain = runout_model_gain(
                ctx.state["runout"], ctx.by_t, ctx.friction, ctx.model_cfg, ctx.sc, ctx.calibration
            )
        entry["pad_model_gain"] = model_gain
        return entry, self.finding(ctx, entry)

    def finding(self, ctx: VibrationContext, entry: Mapping) -> dict:
        model_gain = entry.get("pad_model_gain")
        evidence = {
            "signature": entry["signature"],
            "extension": "clamp-force forcing F_b (1 + A cos(n theta)): travelling-wave disc "
            "excitation (Hassan et al. 2016 eqs 1-5) with n waves, as normal-force input of "
            "the pad model (Wang et al. 2026), re-simulated at every drag speed",
            "clamp_force_gain": entry["gain"],
        }
        if model_gain is None:
            evidence["pad_model"] = "not simulated: no drag run resolves the order, or no model settings"
        return {
            "cause": self.name,
            "ambient_temperature": None,
            "estimate": self.extend(ctx),
            # the pad model's torque ripple on held-out runs when it could be simulated
            "gain": model_gain if model_gain is not None else entry["gain"],
            "evidence": evidence,
        }

    def detectability(self, ctx: VibrationContext) -> dict:
        det = ctx.state.get("runout", {"testable": False})
        out = {"parameter": "amplitude", "units": "1", "limit": float("nan"), "test": self.description}
        if det.get("testable"):
            # the robust spread of the other orders' amplitudes times the order-line threshold
            spread = (det["amplitude"] - det["noise_floor"]) / det["z"] if det["z"] > 0 else float("nan")
            floor = det["noise_floor"] + ctx.sc["runout_z"] * spread if np.isfinite(spread) else float("nan")
            out["limit"] = (
                float(max(ctx.sc["runout_min_amplitude"], floor))
                if np.isfinite(floor)
                else float(ctx.sc["runout_min_amplitude"])
            )
        return out


def calibrated_mode_shift(calibration: Mapping[float, Mapping[str, Any]]) -> dict:
    """The calibrated baseline's pad modes per temperature and their shift, coldest against
    warmest: the calibration identifies one tangential mode per temperature from the training
    stops, so a pad stiffness that changes with temperature shows as a mode shift of the
    calibrated model (frequency [Hz], bootstrap std [Hz], shift [Hz] and relative, stiffness
    ratio ``(f_cold / f_warm)^2`` [1]). Evidence beside the held-out test: the bootstrap over
    a few stops understates the run-to-run scatter, so the verdict stays the held-out one."""
    modes = {
        f"{t:g}": {
            "frequency_hz": float(c["tangential"]["frequency"]),
            "std_hz": float(c.get("uncertainty", {}).get("frequency", float("nan"))),
        }
        for t, c in sorted(calibration.items())
    }
    cold, warm = min(calibration), max(calibration)
    fc, fw = modes[f"{cold:g}"]["frequency_hz"], modes[f"{warm:g}"]["frequency_hz"]
    return {
        "modes": modes,
        "cold_temperature": float(cold),
        "warm_temperature": float(warm),
        "shift_hz": fc - fw,
        "relative_shift": (fc - fw) / fw,
        "stiffness_ratio": (fc / fw) ** 2,
    }


class PadStiffnessTemperatureCause(Cause):
    """The friction-excited pad mode moves with temperature: one stiffness per temperature."""

    def signature(self, ctx: VibrationContext) -> dict:
        # after the removal of any named hum (the artefact extension); without it as well, for
        # the gain "alone"
        st = stiffness_analysis(ctx.by_t, ctx.sc, ctx.hum_lines)
        st_alone = stiffness_analysis(ctx.by_t, ctx.sc, []) if ctx.hum_lines else st
        ctx.state["stiffness"], ctx.state["stiffness_alone"] = st, st_alone
        sig = {k: v for k, v in st.items() if k != "gain"}
        sig["test"] = (
            "dominant frequency of acc_tangential differs between temperatures (single-stiffness baseline)"
        )
        if len(ctx.calibration) >= 2:
            sig["calibrated_baseline"] = calibrated_mode_shift(ctx.calibration)
        return sig

    def extend(self, ctx: VibrationContext) -> dict:
        """The extension: k_cold / k_warm = (f_cold / f_warm)^2 between the two temperatures [degC]."""
        st = ctx.state["stiffness"]
        return {
            "stiffness_ratio": st["stiffness_ratio"],
            "cold_temperature": st["cold_temperature"],
            "warm_temperature": st["warm_temperature"],
        }

    def gain(self, ctx: VibrationContext) -> dict:
        st = ctx.state["stiffness"]
        return st["gain"] if st["testable"] else _none_gain()

    def evaluate(self, ctx: VibrationContext) -> tuple[dict, dict | None]:
        sig = self.signature(ctx)
        st = ctx.state["stiffness"]
        g = self.gain(ctx)
        passed = bool(st["testable"] and np.isfinite(st["z"]) and st["z"] >= ctx.sc["signature_z"])
        entry = {
            "gain": g,
            "signature": sig,
            "signature_passed": passed,
            "eligible": bool(passed and g["significant"]),
        }
        alone = ctx.state["stiffness_alone"]
        if alone.get("testable"):
            ctx.alone[self.name] = alone.get("gain")
        return entry, self.finding(ctx, entry) if entry["eligible"] else None

    def finding(self, ctx: VibrationContext, entry: Mapping) -> dict:
        return {
            "cause": self.name,
            "ambient_temperature": None,
            "estimate": self.extend(ctx),
            "gain": entry["gain"],
            "evidence": {
                "signature": entry["signature"],
                "extension": "one pad stiffness per temperature, k_cold / k_warm = (f_cold/f_warm)^2",
            },
        }

    def detectability(self, ctx: VibrationContext) -> dict:
        st = ctx.state.get("stiffness", {"testable": False})
        out = {"parameter": "stiffness_ratio", "units": "1", "limit": float("nan"), "test": self.description}
        if st.get("testable") and np.isfinite(st["z"]) and st["z"] > 0:
            se = abs(st["frequency_shift_hz"]) / st["z"]
            f_warm = st["dominant_frequency_hz"][f"{st['warm_temperature']:g}"]
            df = ctx.sc["signature_z"] * se
            # smallest ratio (either way) whose frequency shift reaches signature_z standard errors
            out["limit"] = float(((f_warm + df) / f_warm) ** 2)
            out["frequency_shift_limit_hz"] = float(df)
        else:
            out["reason"] = "needs two or more ambient temperatures"
        return out


VIBRATION_REGISTRY: dict[str, Cause] = {
    c.name: c
    for c in (
        PadStiffnessTemperatureCause(
            "pad_stiffness_temperature",
            "vibration",
            "the pad's tangential mode frequency differs between ambient temperatures",
            "runs at a further ambient temperature; the mode frequency against temperature",
        ),
        DiscRunoutCause(
            "disc_runout",
            "vibration",
            "clamp-force ripple at an order of the disc rotation (travelling-wave disc excitation)",
            "drag runs at two or more speeds: the ripple follows the disc rotation order",
        ),
        SensorHumCause(
            "sensor_hum",
            "artefact",
            "fixed-frequency lines (and harmonics) in both accelerometers, not in sound",
            "a run with the brake released (lines stay), or the microphone (lines absent)",
        ),
    )
}

#: the friction causes, one object per module (adding one: its module and this line)
FRICTION_REGISTRY: dict[str, FrictionCause] = {c.name: c for c in (VISCOUS, FADE, MEMORY)}

#: every cause of the vocabulary, in the vocabulary's order
REGISTRY: dict[str, Cause] = {**FRICTION_REGISTRY, **VIBRATION_REGISTRY}

#: evaluation order of the vibration causes: a named hum is removed before the others
VIBRATION_ORDER = ("sensor_hum", "disc_runout", "pad_stiffness_temperature")


def names(kind: str | None = None) -> tuple[str, ...]:
    """Names of the registered causes (of one ``kind``: friction, vibration, artefact)."""
    return tuple(n for n, c in REGISTRY.items() if kind is None or c.kind == kind)


def evaluate_vibration(ctx: VibrationContext) -> dict:
    """Evaluate every vibration cause and the artefact, in :data:`VIBRATION_ORDER`.

    Parameters
    ----------
    ctx : VibrationContext
        Conditions per temperature, spectral settings and the baseline's friction parameters.

    Returns
    -------
    dict
        ``findings`` (list), ``candidates`` (name -> gain, signature, eligibility),
        ``alone`` (gains of extensions alone where they differ) and ``detectability``
        (name -> smallest detectable effect of its test).
    """
    findings, table, detect = [], {}, {}
    for name in VIBRATION_ORDER:
        cause = VIBRATION_REGISTRY[name]
        entry, finding = cause.evaluate(ctx)
        table[name] = entry
        detect[name] = cause.detectability(ctx)
        if finding is not None:
            findings.append(finding)
    return {"findings": findings, "candidates": table, "alone": dict(ctx.alone), "detectability": detect}


# ---------------------------------------------------------------- calibration chain
@dataclass
class CalibrationContext:
    """One temperature's calibration chain: the stop file's attributes (``stop.nc`` of the
    simulate stage: scores and frequencies), the calibration document (``vibration.json``)
    and the measured (all runs, held-out runs) and published levels [m s-2] and frequencies [Hz]."""

    attrs: Mapping[str, Any]
    calibration: Mapping[str, Any]
    measured_rms: float
    published_rms: float
    measured_hz: float
    published_hz: float
    heldout_rms: float

    @property
    def tangential(self) -> Mapping[str, Any]:
        """The identified pad tangential mode and forcing."""
        return self.calibration["tangential"]

    @property
    def uncertainty(self) -> Mapping[str, Any]:
        """Bootstrap standard deviations of the identified parameters."""
        return self.calibration.get("uncertainty", {})


def _db_ratio(a: float, b: float) -> float:
    return float(20.0 * np.log10(a / b)) if a > 0 and b > 0 else float("inf")


class MissingExcitationCause(Cause):
    """The published model has no excitation: linearly stable, it falls silent."""

    def signature(self, ctx: CalibrationContext) -> dict:
        """What it gets wrong: the level of the measured vibration above the model's [dB]."""
        return {
            "measured_rms": ctx.measured_rms,
            "baseline_rms": ctx.published_rms,
            "level_difference_db": _db_ratio(ctx.measured_rms, ctx.published_rms),
            "units": "m s-2 (RMS over the speed bins)",
        }

    def extend(self, ctx: CalibrationContext) -> dict:
        """The identified stochastic pad forcing (level, speed and frequency laws)."""
        t, unc = ctx.tangential, ctx.uncertainty
        return {
            "baseline_forcing": 0.0,
            "identified_forcing_level": t["forcing_level"],
            "identified_forcing_level_std": unc.get("forcing_level"),
            "speed_exponent": t["speed_exponent"],
            "level_model": t.get("level_model", "power law"),
            "components": t.get("components"),
            "gamma": t["gamma"],
            "units": "m2 s-4 Hz-1 at f_n and the stop's start speed",
        }

    def gain(self, ctx: CalibrationContext) -> dict:
        """The calibrated model's held-out gain (shared by the chain's causes)."""
        return calibration_gain(ctx)

    def finding(self, ctx: CalibrationContext) -> dict:
        """The chain's ``causes`` entry."""
        return self.extend(ctx)


class UncalibratedModesCause(Cause):
    """The published model's pad mode comes from config, not from the measured spectra."""

    def signature(self, ctx: CalibrationContext) -> dict:
        """What it gets wrong: measured dominant frequency minus the config's pad mode."""
        return {
            "measured_hz": ctx.measured_hz,
            "baseline_hz": ctx.published_hz,
            "difference_hz": ctx.measured_hz - ctx.published_hz,
            "relative_difference": (ctx.measured_hz - ctx.published_hz) / ctx.published_hz,
        }

    def extend(self, ctx: CalibrationContext) -> dict:
        """The identified pad modes (frequency, effective and structural damping)."""
        t, unc = ctx.tangential, ctx.uncertainty
        return {
            "config_pad_frequency_hz": ctx.published_hz,
            "identified_pad_frequency_hz": t["frequency"],
            "identified_pad_frequency_std_hz": unc.get("frequency"),
            "identified_damping_ratio": t["damping_ratio"],
            "identified_structural_damping_ratio": t["structural_damping_ratio"],
            "normal_frequency_hz": t.get("normal_frequency"),
        }

    def gain(self, ctx: CalibrationContext) -> dict:
        """The calibrated model's held-out gain (shared by the chain's causes)."""
        return calibration_gain(ctx)

    def finding(self, ctx: CalibrationContext) -> dict:
        """The chain's ``causes`` entry."""
        return self.extend(ctx)


def calibration_gain(ctx: CalibrationContext) -> dict:
    """Held-out gain of the calibrated over the published model: range-normalised RMSE of the
    RMS-vs-speed curve against the held-out runs' mean [%], level [dB] and dominant-frequency
    [Hz] errors (read from the stop file's attributes)."""
    a = ctx.attrs

    def score(name: str, ref: str) -> float:
        return float(a.get(f"nrmse_range_percent_{name}_{ref}", float("nan")))

    held_meas, pub = ctx.heldout_rms, ctx.published_rms
    f_held = float(a.get("dominant_frequency_measured_heldout", float("nan")))
    gain = {
        "runs": ctx.calibration["heldout_runs"],
        "metric": "range-normalised RMSE of the RMS-vs-speed curve against the held-out runs' mean, %",
        "published": score("published", "heldout"),
        "calibrated": score("calibrated", "heldout"),
        "zero_predictor": score("zero", "heldout"),
        "constant_predictor": score("constant", "heldout"),
        "level_difference_db": {
            "published": _db_ratio(held_meas, pub),
            "calibrated": float(a.get("level_difference_db_heldout", float("nan"))),
        },
        "dominant_frequency_error_hz": {
            "published": f_held - ctx.published_hz,
            "calibrated": f_held - float(a["dominant_frequency_calibrated"]),
        },
    }
    gain["relative_reduction"] = (
        1.0 - gain["calibrated"] / gain["published"] if gain["published"] > 0 else float("nan")
    )
    return gain


#: the causes of the calibration chain, in the order of its ``causes`` section; ``wrong``
#: holds their signatures under these keys
CALIBRATION_REGISTRY: dict[str, Cause] = {
    c.name: c
    for c in (
        UncalibratedModesCause(
            "uncalibrated_modes",
            "calibration",
            "the model's pad mode is the config's, not the one the measured spectra show",
            "the pad mode identified from the training runs' spectra",
        ),
        MissingExcitationCause(
            "missing_excitation",
            "calibration",
            "the model has no excitation: linearly stable, it predicts silence",
            "a stochastic pad forcing identified where sliding is stable",
        ),
    )
}
#: key of each calibration cause's signature in the chain's ``wrong`` section
CALIBRATION_WRONG = {"missing_excitation": "silence", "uncalibrated_modes": "frequency"}
assert set(CALIBRATION_WRONG) == set(CALIBRATION_REGISTRY)
