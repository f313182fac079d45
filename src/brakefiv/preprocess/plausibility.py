"""Physical plausibility of rig runs: the data-acceptance step of a files campaign.

A file that passes the ``brakefiv-rig/1`` format (:mod:`brakefiv.rig.format`) can still
hold values no brake test can produce: speed in m/s under a ``km/h`` label, force in kN,
radii in mm, time in ms, a dead channel, a reversed torque, a drag labelled as a stop.
Such a file would give a plausible-looking but wrong number downstream. The checks of
:data:`CHECKS` run in the ``rig_index`` job, before any preprocessing, and each failure is
a named error (:class:`~brakefiv.errors.ImplausibleDataError` for one file,
:class:`~brakefiv.errors.ImplausibleCampaignError` for the set of files) carrying the check
code, the file, the variable or attribute, the expected value and the value found.

The tolerances are the ``preprocess.plausibility`` config section (:class:`Limits`,
schema ``workflow/schemas/preprocess.schema.yaml``). A campaign that knowingly holds odd
data lists the codes to let through, each with a reason, in ``campaigns.<name>.accept``;
the failures are then kept as warnings in the campaign index (``plausibility.accepted``
of ``results/<campaign>/rig/index.json``) for the report. The catalogue with its reasons is
rendered in ``docs/rig-data-format.md``.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from brakefiv.errors import ConfigError, ImplausibleCampaignError, ImplausibleDataError, RigFormatError
from brakefiv.preprocess.run import analysis_window, channels
from brakefiv.preprocess.settings import Settings

__all__ = [
    "CHECKS",
    "Finding",
    "Limits",
    "accept_campaign",
    "campaign_findings",
    "content_digest",
    "mixed_acceleration_units",
    "near_duplicates",
    "run_findings",
]

CHECKS: dict[str, tuple[str, str]] = {
    "temperature_units": (
        "`ambient_temperature` outside the plausible range but inside it after subtracting 273.15 "
        "(kelvin written as degC)",
        "the format stores degC; 293.15 would become a condition at 293 degC",
    ),
    "ambient_temperature": (
        "`ambient_temperature` outside [`ambient_temperature.min`, `.max`] degC",
        "climate chambers of brake rigs run between about -60 and +80 degC",
    ),
    "radius_units": (
        "`friction_radius` or `wheel_radius` outside its range but inside it after dividing by 1000 "
        "(mm written as m)",
        "mu = T/(pads R F) and v_r scale with the radii: mm give mu / 1000",
    ),
    "radius_range": (
        "`friction_radius` or `wheel_radius` outside [`min`, `max`] m",
        "disc friction radii of road and rail vehicles are 0.02-1 m, wheels 0.1-1.5 m",
    ),
    "time_units": (
        "the sampling rate from `time` is outside [`sample_rate.min`, `.max`] Hz but inside it "
        "x 1000 or / 1000 (time in ms written as s, or the reverse)",
        "with time in ms read as s every window holds 1000 x too few samples (RMS 0)",
    ),
    "sample_rate": (
        "the sampling rate from `time` is outside [`sample_rate.min`, `.max`] Hz, or an RMS window "
        "(`preprocess.rms.window`) holds fewer than `sample_rate.min_window_samples` samples",
        "vibration RMS and spectra need many samples per window",
    ),
    "channel_dead": (
        "`torque`, `acc_tangential`, `acc_normal`, `sound_pressure` (and `speed` of a stop) constant "
        "or all zero (peak-to-peak <= `constant_rtol` x max |value|)",
        "a live sensor always carries noise; a dead one gives RMS 0 and divisions by zero",
    ),
    "normal_force_units": (
        "median clamp force within `unit_tolerance` of 1/1000 or 1000 x `nominal_normal_force` "
        "(kN written as N, or the reverse)",
        "mu = T/(pads R F): kN give mu x 1000",
    ),
    "normal_force_nominal": (
        "median clamp force from the brake onset on not within `normal_force.tolerance` "
        "(relative) of `nominal_normal_force`",
        "the rig controls the clamp force; far from nominal the attribute or the channel is wrong",
    ),
    "speed_units": (
        "speed at the brake onset within `unit_tolerance` of 1/3.6 x `nominal_speed` (m/s written as km/h)",
        "v_r and the Stribeck parameters would be 3.6 x off while every fit looks good",
    ),
    "test_mode": (
        "a `stop` whose speed at the end of the record is still within `speed.tolerance` of "
        "`nominal_speed` (a drag), or a `drag` that ends at rest (a stop)",
        "a drag counted as a stop (or the reverse) corrupts the stop statistics",
    ),
    "stop_speed": (
        "a stop not starting within `speed.tolerance` of `nominal_speed` at the brake onset, or "
        "not ending below `speed.rest_fraction` x `nominal_speed`",
        "a stop decelerates from its nominal speed to rest",
    ),
    "drag_speed": (
        "a drag whose median speed after the brake onset is not within `speed.tolerance` of `nominal_speed`",
        "a drag holds its nominal speed",
    ),
    "torque_sign": (
        "median mu over the analysed samples < 0 (torque sign reversed)",
        "the braking torque opposes the rotation: with the format's sign convention it is positive",
    ),
    "mu_range": (
        "more than `mu.outlier_fraction` of the analysed samples with mu outside (`mu.min`, `mu.max`)",
        "dry friction coefficients of brake pairs lie in (0, 2)",
    ),
    "radius_diameter": (
        "`wheel_radius` above `wheel_radius.largest` (the largest wheel radius in service) while half "
        "of it is a plausible radius (the diameter written as the radius)",
        "v_r = speed / 3.6 x friction_radius / wheel_radius: a diameter halves every sliding speed",
    ),
    "pads_count": (
        "an odd `pads` with a median mu above `mu.typical_max` (the kinetic friction of brake "
        "materials) that an even count of pad faces would bring into the typical range",
        "a disc is clamped from both sides, so its pad faces come in pairs: pads = 1 doubles mu",
    ),
    "channel_saturated": (
        "`acc_tangential`, `acc_normal` or `sound_pressure` holds at least `saturation.min_fraction` of "
        "its samples at its extreme value, in flat tops, `saturation.pileup` x more than the next level "
        "inside (a sensor or converter at the end of its range)",
        "clipping cuts the peaks: the RMS and the spectrum of the clipped channel are too small",
    ),
    "channel_dropout": (
        "a vibration channel holds one value for stretches of at least `dropout.min_samples` consecutive "
        "samples covering more than `dropout.max_fraction` of the analysed samples",
        "a live sensor's noise changes the value at almost every sample; a held value is a drop-out "
        "that lowers the RMS of its windows",
    ),
    "channel_stuck": (
        "a vibration channel takes fewer than `resolution.min_levels` distinct values over the "
        "analysed samples, or one bit of its converter word never changes (half of the codes unused)",
        "a channel toggling between a few codes, or with a stuck bit, records the converter, not the "
        "vibration",
    ),
    "acc_units": (
        "the mean of the accelerations (the gravity a DC-coupled accelerometer reads) is within "
        "`unit_tolerance` of 1 in every eighth of the record (g written as m s-2)",
        "an accelerometer at rest reads g = 9.81 m s-2 along the vertical; 1 is gravity in g: every "
        "acceleration would be 9.81 x too small",
    ),
    "sound_units": (
        "`sound_pressure` never crosses zero and its median lies in the range of sound pressure levels "
        "in dB (20-194), or of the absolute air pressure (50-120 kPa)",
        "sound pressure is the fluctuation about the static pressure: a waveform about zero in Pa",
    ),
    "duplicate_content": (
        "two files of a campaign hold the same samples (one run copied under a second name or run number)",
        "a copied run would be counted twice",
    ),
    "near_duplicate": (
        "two runs of one condition share their sensor noise: at the lag where the innovations of "
        "`acc_tangential` (what a linear predictor cannot predict) correlate above "
        "`duplicate.correlation`, most samples of every vibration channel of one run equal those of "
        "the other up to scale and offset, within the stored resolution (a copy shifted, cut, "
        "rescaled or edited)",
        "genuine runs may share their squeal or their stick-slip, never their noise; a near-copy "
        "would be counted twice",
    ),
    "acc_units_mixed": (
        "the spectral floor of a run's accelerations is 1/9.81 (or 9.81) x the median of the other runs "
        "of its condition (within `unit_tolerance`) while its microphone's floor is within a factor "
        "`mixed_units.microphone` of theirs",
        "a unit error scales the whole spectrum by g; a squealing or a quiet run leaves the broadband "
        "floor where it was",
    ),
    "torque_sign_mixed": (
        "the sign of the median torque differs between runs of a campaign",
        "one sensor convention per rig; a flipped run would average mu towards 0",
    ),
}
"""The catalogue: check code -> (what fails, why it cannot be right)."""

ALIVE = ("torque", "acc_tangential", "acc_normal", "sound_pressure")
"""Channels that must not be constant in any run (``speed`` also in a stop)."""

VIBRATION = ("acc_tangential", "acc_normal", "sound_pressure")
"""Channels checked for saturation, drop-outs and resolution (:mod:`brakefiv.preprocess.sensors`)."""

ACCELERATIONS = ("acc_tangential", "acc_normal")

STANDARD_GRAVITY = 9.80665
"""g [m s-2]."""

SPL_MIN_DB = 20.0
"""Sound pressure level [dB re 20 uPa] of a very quiet room: a level trace of a brake rig never lies
below it, while a pressure channel's DC offset (harmless: preprocessing removes window means) is a
small fraction of a pascal."""

SPL_MAX_DB = 194.0
"""Sound pressure level [dB re 20 uPa] of a wave whose amplitude equals the static air pressure:
no undistorted sound in air is louder."""


@dataclass(frozen=True)
class Limits:
    """Tolerances of the plausibility checks (``preprocess.plausibility``; reasons in
    :data:`CHECKS` and the schema). Relative tolerances are fractions of the nominal value."""

    ambient_min: float = -60.0
    ambient_max: float = 80.0
    friction_radius_min: float = 0.02
    friction_radius_max: float = 1.0
    wheel_radius_min: float = 0.1
    wheel_radius_max: float = 1.5
    sample_rate_min: float = 500.0
    sample_rate_max: float = 1.0e6
    min_window_samples: int = 32
    constant_rtol: float = 1.0e-6
    force_tolerance: float = 0.25
    speed_tolerance: float = 0.1
    rest_fraction: float = 0.1
    mu_min: float = 0.0
    mu_max: float = 2.0
    mu_outlier_fraction: float = 0.01
    unit_tolerance: float = 0.15
    wheel_radius_largest: float = 0.65
    mu_typical_max: float = 0.65
    saturation_min_fraction: float = 0.001
    saturation_pileup: float = 5.0
    saturation_min_samples: int = 10
    dropout_min_samples: int = 32
    dropout_max_fraction: float = 0.01
    min_levels: int = 8
    duplicate_correlation: float = 0.5
    mixed_units_microphone: float = 2.0

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None) -> Limits:
        """Build from the schema-validated ``preprocess.plausibility`` section (missing keys
        take the defaults above, which equal config/config.yaml)."""
        cfg = dict(cfg or {})
        flat: dict[str, Any] = {}
        for section, keys in (
            ("ambient_temperature", {"min": "ambient_min", "max": "ambient_max"}),
            ("friction_radius", {"min": "friction_radius_min", "max": "friction_radius_max"}),
            (
                "wheel_radius",
                {"min": "wheel_radius_min", "max": "wheel_radius_max", "largest": "wheel_radius_largest"},
            ),
            (
                "sample_rate",
                {
                    "min": "sample_rate_min",
                    "max": "sample_rate_max",
                    "min_window_samples": "min_window_samples",
                },
            ),
            ("normal_force", {"tolerance": "force_tolerance"}),
            ("speed", {"tolerance": "speed_tolerance", "rest_fraction": "rest_fraction"}),
            (
                "mu",
                {
                    "min": "mu_min",
                    "max": "mu_max",
                    "outlier_fraction": "mu_outlier_fraction",
                    "typical_max": "mu_typical_max",
                },
            ),
            (
                "saturation",
                {
                    "min_fraction": "saturation_min_fraction",
                    "pileup": "saturation_pileup",
                    "min_samples": "saturation_min_samples",
                },
            ),
            ("dropout", {"min_samples": "dropout_min_samples", "max_fraction": "dropout_max_fraction"}),
            ("resolution", {"min_levels": "min_levels"}),
            ("duplicate", {"correlation": "duplicate_correlation"}),
            ("mixed_units", {"microphone": "mixed_units_microphone"}),
        ):
            for k, name in keys.items():
                if k in cfg.get(section, {}):
                    flat[name] = cfg[section][k]
        for k in ("constant_rtol", "unit_tolerance"):
            if k in cfg:
                flat[k] = cfg[k]
        lim = cls(**flat)
        for lo, hi, key in (
            (lim.ambient_min, lim.ambient_max, "ambient_temperature"),
            (lim.friction_radius_min, lim.friction_radius_max, "friction_radius"),
            (lim.wheel_radius_min, lim.wheel_radius_max, "wheel_radius"),
            (lim.sample_rate_min, lim.sample_rate_max, "sample_rate"),
            (lim.mu_min, lim.mu_max, "mu"),
        ):
            if hi <= lo:
                raise ConfigError(
                    f"preprocess.plausibility.{key}.max ({hi}) must exceed "
                    f"preprocess.plausibility.{key}.min ({lo})"
                )
        return lim


@dataclass(frozen=True)
class Finding:
    """One failed check: catalogue ``check`` code, the ``variable`` or attribute, the
    ``expected`` value and the value ``found`` (as text), and an optional ``hint``."""

    check: str
    variable: str
    expected: str
    found: str
    hint: str = ""
    path: str = field(default="")

    def message(self) -> str:
        """The problem in words: variable, expected, found and the hint."""
        text = f"{self.variable}: expected {self.expected}, found {self.found}"
        return f"{text}; {self.hint}" if self.hint else text

    def error(self) -> ImplausibleDataError:
        """The named error of this finding (for a file)."""
        return ImplausibleDataError(self.path, self.check, self.message())

    def record(self, reason: str) -> dict[str, str]:
        """JSON record of an accepted finding (a warning in the campaign index)."""
        return {
            "check": self.check,
            "file": self.path,
            "variable": self.variable,
            "expected": self.expected,
            "found": self.found,
            "hint": self.hint,
            "accepted_because": reason,
        }


def _near(value: float, target: float, tolerance: float) -> bool:
    return target != 0 and abs(value / target - 1.0) <= tolerance


# ---------------------------------------------------------------- attribute checks
def _attribute_findings(attrs: Mapping[str, Any], lim: Limits) -> list[Finding]:
    out = []
    t = float(attrs["ambient_temperature"])
    if not lim.ambient_min <= t <= lim.ambient_max:
        rng = f"{lim.ambient_min:g} to {lim.ambient_max:g} degC"
        if lim.ambient_min <= t - 273.15 <= lim.ambient_max:
            out.append(
                Finding(
                    "temperature_units",
                    "global attribute 'ambient_temperature'",
                    rng,
                    f"{t:g}",
                    f"kelvin written as degC? ({t:g} K = {t - 273.15:g} degC)",
                )
            )
        else:
            out.append(
                Finding("ambient_temperature", "global attribute 'ambient_temperature'", rng, f"{t:g}")
            )
    for name, lo, hi in (
        ("friction_radius", lim.friction_radius_min, lim.friction_radius_max),
        ("wheel_radius", lim.wheel_radius_min, lim.wheel_radius_max),
    ):
        r = float(attrs[name])
        if (
            name == "wheel_radius"
            and lim.wheel_radius_largest < r <= hi
            and lo <= r / 2 <= lim.wheel_radius_largest
        ):
            out.append(
                Finding(
                    "radius_diameter",
                    "global attribute 'wheel_radius'",
                    f"a wheel radius up to {lim.wheel_radius_largest:g} m (the largest wheels in service)",
                    f"{r:g} m",
                    f"the diameter written as the radius? ({r / 2:g} m)",
                )
            )
            continue
        if lo <= r <= hi:
            continue
        rng = f"{lo:g} to {hi:g} m"
        if lo <= r / 1000 <= hi:
            out.append(
                Finding(
                    "radius_units",
                    f"global attribute {name!r}",
                    rng,
                    f"{r:g}",
                    f"mm written as m? ({r / 1000:g} m)",
                )
            )
        else:
            out.append(Finding("radius_range", f"global attribute {name!r}", rng, f"{r:g}"))
    return out


# ---------------------------------------------------------------- channel checks
def _sample_rate_findings(fs: float, settings: Settings, lim: Limits) -> list[Finding]:
    rng = f"{lim.sample_rate_min:g} to {lim.sample_rate_max:g} Hz"
    if not lim.sample_rate_min <= fs <= lim.sample_rate_max:
        for factor, hint in ((1000.0, "time in ms written as s?"), (1e-3, "time in s written as ms?")):
            if lim.sample_rate_min <= fs * factor <= lim.sample_rate_max:
                return [
                    Finding(
                        "time_units",
                        "coordinate 'time' (sampling rate)",
                        rng,
                        f"{fs:g} Hz",
                        f"{hint} ({fs * factor:g} Hz)",
                    )
                ]
        return [Finding("sample_rate", "coordinate 'time' (sampling rate)", rng, f"{fs:g} Hz")]
    per_window = fs * settings.rms_window
    if per_window < lim.min_window_samples:
        return [
            Finding(
                "sample_rate",
                "coordinate 'time' (samples per RMS window)",
                f">= {lim.min_window_samples} samples in preprocess.rms.window = {settings.rms_window:g} s",
                f"{per_window:.3g} at {fs:g} Hz",
            )
        ]
    return []


def _dead_findings(ds: xr.Dataset, mode: str, lim: Limits) -> list[Finding]:
    out = []
    for name in (*ALIVE, "speed") if mode == "stop" else ALIVE:
        x = np.asarray(ds[name].values, dtype=np.float64)
        peak = float(np.max(np.abs(x)))
        ptp = float(np.ptp(x))
        if peak == 0.0:
            out.append(Finding("channel_dead", f"variable {name!r}", "a live signal", "all samples 0"))
        elif ptp <= lim.constant_rtol * peak:
            out.append(
                Finding(
                    "channel_dead",
                    f"variable {name!r}",
                    "a live signal",
                    f"constant {x[0]:g} (peak-to-peak {ptp:g})",
                )
            )
    return out


def _vibration_findings(name: str, x: np.ndarray, segment: slice, lim: Limits) -> list[Finding]:
    """Saturation (whole record), then a drop-out or else the resolution (analysed samples) of
    one live vibration channel ``x``."""
    from brakefiv.preprocess import sensors

    out = []
    q = sensors.quantisation_step(x)
    for sat in sensors.saturation(x, q):
        if (
            sat.fraction >= lim.saturation_min_fraction
            and sat.count >= lim.saturation_min_samples
            and sat.stretches >= 1
            and sat.pileup >= lim.saturation_pileup
        ):
            pile = "no sample" if sat.pileup == float("inf") else f"{sat.pileup:.3g} x fewer"
            out.append(
                Finding(
                    "channel_saturated",
                    f"variable {name!r}",
                    "a signal that reaches its extremes in single peaks",
                    f"{sat.count} samples ({100 * sat.fraction:.3g} %) at its {sat.side} extreme "
                    f"{sat.value:g}, in {sat.stretches} flat tops ({pile} at the next level inside)",
                    "clipped: the sensor or its amplifier at the end of its range?",
                )
            )
            break
    window = x[segment]
    held, count, longest, value = sensors.held_stretches(window, lim.dropout_min_samples, q)
    if window.size and held / window.size > lim.dropout_max_fraction:
        out.append(
            Finding(
                "channel_dropout",
                f"variable {name!r} (analysed samples)",
                f"a value held for {lim.dropout_min_samples} samples or more in at most "
                f"{100 * lim.dropout_max_fraction:g} % of the samples",
                f"{held} samples ({100 * held / window.size:.3g} %) held in {count} stretches, the "
                f"longest {longest} samples at {value:g}",
                "a drop-out (loose connector, channel off for part of the run)?",
            )
        )
        return out
    res = sensors.resolution(window)
    if res.levels < lim.min_levels:
        out.append(
            Finding(
                "channel_stuck",
                f"variable {name!r} (analysed samples)",
                f">= {lim.min_levels} distinct values",
                f"{res.levels} distinct values",
                "a stuck sensor toggling between a few converter codes?",
            )
        )
    elif res.stuck_bit is not None:
        out.append(
            Finding(
                "channel_stuck",
                f"variable {name!r} (analysed samples)",
                "every code of the converter in use",
                f"bit {res.stuck_bit} of the code (step {res.q:g}) never changes: half the codes unused",
                "a stuck converter bit?",
            )
        )
    return out


def _acc_unit_findings(values: Mapping[str, np.ndarray], acc: list[str], lim: Limits) -> list[Finding]:
    """Accelerations in g: the live accelerometers ``acc`` read a gravity of 1 in every eighth of
    the record."""
    # the gravity a DC-coupled sensor reads is the same in every part of the record; the
    # mean of a large random vibration is not (8 blocks must agree)
    blocks = [np.array_split(values[n], 8) for n in acc]
    dc = [float(np.sqrt(sum(float(np.mean(b[i])) ** 2 for b in blocks))) for i in range(8)]
    if all(_near(d, 1.0, lim.unit_tolerance) for d in dc):
        return [
            Finding(
                "acc_units",
                "variables " + ", ".join(repr(n) for n in acc) + " (mean: the gravity read)",
                f"a mean near 0 (AC-coupled) or up to g = {STANDARD_GRAVITY} m s-2 (DC-coupled)",
                f"{float(np.median(dc)):.4g} in each eighth of the record",
                "gravity read as 1: accelerations in g, not m s-2?",
            )
        ]
    return []


def _sound_unit_findings(p: np.ndarray) -> list[Finding]:
    """A sound pressure ``p`` (analysed samples) that is a level in dB, the absolute air pressure
    or beyond any sound in air."""
    if not p.size:
        return []
    one_side = max(float(np.mean(p > 0)), float(np.mean(p < 0)))
    med = float(np.median(p))
    hint = ""
    if one_side >= 0.99 and SPL_MIN_DB <= med <= SPL_MAX_DB:
        hint = "a sound pressure level in dB, not the pressure in Pa?"
    elif one_side >= 0.99 and 5e4 <= med <= 1.2e5:
        hint = "the absolute air pressure, not the sound pressure?"
    elif float(np.max(np.abs(p))) > 1e5:
        hint = "beyond any sound in air (194 dB): units?"
    if not hint:
        return []
    return [
        Finding(
            "sound_units",
            "variable 'sound_pressure' (analysed samples)",
            "a pressure fluctuation about 0 Pa, below 1e5 Pa",
            f"median {med:.4g}, {100 * one_side:.3g} % of the samples on one side of 0, "
            f"max |p| {float(np.max(np.abs(p))):.4g}",
            hint,
        )
    ]


def _channel_findings(ds: xr.Dataset, segment: slice, dead: set[str], lim: Limits) -> list[Finding]:
    """Saturation, drop-outs and resolution of the vibration channels, and their units."""
    out = []
    values = {n: np.asarray(ds[n].values, dtype=np.float64) for n in VIBRATION}
    for name in VIBRATION:
        if name in dead:
            continue
        out += _vibration_findings(name, values[name], segment, lim)
    acc = [n for n in ACCELERATIONS if n not in dead]
    if acc:
        out += _acc_unit_findings(values, acc, lim)
    if "sound_pressure" not in dead:
        out += _sound_unit_findings(values["sound_pressure"][segment])
    return out


def _median(x: np.ndarray) -> float:
    return float(np.median(x)) if x.size else float("nan")


def _force_findings(force: np.ndarray, onset: int | None, nominal: float, lim: Limits) -> list[Finding]:
    med = _median(force[onset:] if onset is not None else force)
    expected = f"{nominal:g} N +- {100 * lim.force_tolerance:g} % (nominal_normal_force)"
    if _near(med, nominal, lim.force_tolerance):
        return []
    for factor, hint in (
        (1e-3, "kN written as N?"),
        (1e3, "mN written as N, or nominal_normal_force in kN?"),
    ):
        if _near(med, nominal * factor, lim.unit_tolerance):
            return [
                Finding(
                    "normal_force_units", "variable 'normal_force' (median)", expected, f"{med:g} N", hint
                )
            ]
    return [
        Finding(
            "normal_force_nominal",
            "variable 'normal_force' (median from the brake onset)",
            expected,
            f"{med:g} N",
        )
    ]


def _speed_findings(
    speed: np.ndarray, onset: int | None, mode: str, nominal: float, nw: int, lim: Limits
) -> list[Finding]:
    i0 = onset or 0
    start = _median(speed[i0 : i0 + nw])
    end = _median(speed[-nw:])
    tol = lim.speed_tolerance
    rest = lim.rest_fraction * nominal
    expected = f"{nominal:g} km/h +- {100 * tol:g} % (nominal_speed)"
    if _near(start, nominal / 3.6, lim.unit_tolerance):
        return [
            Finding(
                "speed_units",
                "variable 'speed' at the brake onset",
                expected,
                f"{start:.4g} km/h",
                f"m/s written as km/h? ({start * 3.6:.4g} km/h)",
            )
        ]
    if mode == "stop" and _near(end, nominal, tol) and _near(start, nominal, tol):
        return [
            Finding(
                "test_mode",
                "global attribute 'test_mode' = 'stop'",
                f"speed decelerating to < {rest:g} km/h",
                f"{end:.4g} km/h at the end of the record (a drag)",
            )
        ]
    if mode == "drag" and end <= rest:
        return [
            Finding(
                "test_mode",
                "global attribute 'test_mode' = 'drag'",
                f"speed held at {expected}",
                f"{start:.4g} km/h at the brake onset, {end:.4g} km/h at the end (a stop)",
            )
        ]
    diameter = (
        "the speed computed with the wheel diameter for its radius?" if _near(start, 2 * nominal, tol) else ""
    )
    if mode == "stop":
        if not _near(start, nominal, tol):
            return [
                Finding(
                    "stop_speed",
                    "variable 'speed' at the brake onset",
                    expected,
                    f"{start:.4g} km/h",
                    diameter,
                )
            ]
        if end > rest:
            return [
                Finding(
                    "stop_speed",
                    "variable 'speed' at the end of the record",
                    f"< {rest:g} km/h (rest: {lim.rest_fraction:g} x nominal_speed)",
                    f"{end:.4g} km/h",
                )
            ]
        return []
    med = _median(speed[i0:])
    if not _near(med, nominal, tol):
        return [
            Finding(
                "drag_speed",
                "variable 'speed' (median from the brake onset)",
                expected,
                f"{med:.4g} km/h",
                "the speed computed with the wheel diameter for its radius?"
                if _near(med, 2 * nominal, tol)
                else "",
            )
        ]
    return []


def _mu_findings(mu: np.ndarray, mask: np.ndarray, lim: Limits, pads: int = 2) -> list[Finding]:
    m = mu[mask]
    med = _median(m)
    if pads % 2 == 1 and med > lim.mu_typical_max and med * pads / (pads + 1) <= lim.mu_typical_max:
        return [
            Finding(
                "pads_count",
                "global attribute 'pads' (median mu over the analysed samples)",
                f"mu <= {lim.mu_typical_max:g} (the kinetic friction of brake materials) with pad faces "
                "in pairs (a disc is clamped from both sides)",
                f"pads = {pads}, median mu {med:.4g}",
                f"pads = {pads + 1}? (median mu {med * pads / (pads + 1):.4g})",
            )
        ]
    if med < 0:
        return [
            Finding(
                "torque_sign",
                "variable 'torque' (median mu over the analysed samples)",
                "mu > 0",
                f"{med:.4g}",
                "torque sign reversed?",
            )
        ]
    outside = float(np.mean((m <= lim.mu_min) | (m >= lim.mu_max)))
    if outside > lim.mu_outlier_fraction:
        return [
            Finding(
                "mu_range",
                "mu = torque / (pads friction_radius normal_force) over the analysed samples",
                f"{lim.mu_min:g} < mu < {lim.mu_max:g} (at most {100 * lim.mu_outlier_fraction:g} % outside)",
                f"median {med:.4g}, {100 * outside:.3g} % outside",
                "check the units of torque, normal_force and the radii",
            )
        ]
    return []


def content_digest(ds: xr.Dataset) -> str:
    """SHA-256 over the samples of ``time`` and the required channels (as float64):
    equal for two files holding the same run whatever their names and attributes."""
    from brakefiv.rig.format import VARIABLES

    h = hashlib.sha256()
    for name in ("time", *VARIABLES):
        h.update(np.ascontiguousarray(ds[name].values, dtype=np.float64).tobytes())
    return h.hexdigest()


def run_findings(
    ds: xr.Dataset, attrs: Mapping[str, Any], settings: Settings, limits: Limits, path: object = "<dataset>"
) -> list[Finding]:
    """Every failed plausibility check of one format-valid rig run.

    Parameters
    ----------
    ds
        The run (:func:`brakefiv.rig.format.read_rig`).
    attrs
        Its parsed global attributes (:func:`brakefiv.rig.format.parse_attributes`).
    settings
        Preprocessing parameters (brake onset, analysed samples, RMS window).
    limits
        Tolerances.
    path
        Name of the file, carried by the findings.

    Returns
    -------
    list of Finding
        In catalogue order; empty for a plausible run. A check whose inputs another
        failed check already made meaningless is skipped (no mu check after a units or
        sample-rate finding).
    """
    out = _attribute_findings(attrs, limits)
    ch = channels(ds)
    out += _sample_rate_findings(ch.fs, settings, limits)
    if any(f.check in ("time_units", "sample_rate") for f in out):
        return [Finding(**{**f.__dict__, "path": str(path)}) for f in out]
    out += _dead_findings(ds, str(attrs["test_mode"]), limits)
    dead = {f.variable.split("'")[1] for f in out if f.check == "channel_dead"}
    from brakefiv.preprocess.signals import brake_onset_index

    nominal_force = float(attrs["nominal_normal_force"])
    onset = brake_onset_index(ch.force, settings.onset_force_fraction * nominal_force)
    out += _force_findings(ch.force, onset, nominal_force, limits)
    nw = settings.samples(settings.rms_window, ch.fs)
    out += _speed_findings(
        ch.speed, onset, str(attrs["test_mode"]), float(attrs["nominal_speed"]), nw, limits
    )
    try:
        an = analysis_window(ch, settings, path)
    except RigFormatError:
        an = None  # nothing to analyse: preprocess_run names it
    out += _channel_findings(ds, an.segment if an is not None else slice(None), dead, limits)
    skip_mu = {"temperature_units", "radius_units", "normal_force_units", "speed_units", "channel_dead"}
    if an is not None and not any(f.check in skip_mu for f in out):
        out += _mu_findings(ch.mu, an.mask, limits, int(attrs["pads"]))
    return [Finding(**{**f.__dict__, "path": str(path)}) for f in out]


def campaign_findings(runs: list[Mapping[str, Any]]) -> list[tuple[str, str]]:
    """Failed campaign-level checks over the run records of an index (each with
    ``path``, ``content_sha256`` and ``torque_sign``): ``[(check, problem)]``."""
    out: list[tuple[str, str]] = []
    seen: dict[str, str] = {}
    for r in runs:
        d = r["content_sha256"]
        if d in seen:
            out.append(
                (
                    "duplicate_content",
                    f"{seen[d]} and {r['path']} hold the same samples (expected one file per run, "
                    "found a copy; remove one)",
                )
            )
        else:
            seen[d] = r["path"]
    signs = {r["path"]: r["torque_sign"] for r in runs if r["torque_sign"] != 0}
    if len(set(signs.values())) > 1:
        pos = [p for p, s in signs.items() if s > 0]
        neg = [p for p, s in signs.items() if s < 0]
        few = neg if len(neg) <= len(pos) else pos
        out.append(
            (
                "torque_sign_mixed",
                f"median torque: expected one sign in every run, found {len(pos)} positive and "
                f"{len(neg)} negative runs (the minority: {few})",
            )
        )
    return out


def near_duplicates(
    runs: list[Mapping[str, Any]],
    fingerprints: Mapping[str, tuple[np.ndarray, np.ndarray]],
    limits: Limits,
    skip: set[str] | frozenset[str] = frozenset(),
) -> list[tuple[str, str]]:
    """``near_duplicate`` findings among the runs of one condition (:mod:`~brakefiv.preprocess.duplicates`).

    ``fingerprints``: path -> (``acc_tangential`` as stored, its innovations). A pair whose
    innovations correlate above ``duplicate.correlation`` at some lag, and whose
    ``acc_tangential`` shares more than half of its samples there (up to scale and offset, within
    the stored resolution), is read again and confirmed on ``acc_normal`` and ``sound_pressure``.
    Runs in ``skip`` (exact copies, named by ``duplicate_content``) are not compared.
    """
    from brakefiv.preprocess import duplicates
    from brakefiv.rig.format import read_rig, sample_rate

    out = []
    paths = [r["path"] for r in runs if r["path"] in fingerprints and r["path"] not in skip]
    for i, a in enumerate(paths):
        for b in paths[i + 1 :]:
            (xa, ea), (xb, eb) = fingerprints[a], fingerprints[b]
            found = None
            for rho, lag in duplicates.matches(ea, eb):
                if abs(rho) < limits.duplicate_correlation:
                    break
                shared, overlap = duplicates.shared_noise(xa, xb, lag)
                if shared >= 0.5:
                    found = (rho, lag, shared, overlap)
                    break
            if found is None:
                continue
            rho, lag, shared, overlap = found
            da, db = read_rig(a), read_rig(b)
            others = {n: duplicates.shared_noise(da[n].values, db[n].values, lag)[0] for n in VIBRATION[1:]}
            if min(others.values()) < 0.5:
                continue
            fs = sample_rate(da["time"].values)
            shown = ", ".join(f"{n} {100 * v:.3g} %" for n, v in others.items())
            out.append(
                (
                    "near_duplicate",
                    f"{a} and {b} share their sensor noise: at a lag of {lag} samples ({lag / fs:+.4g} s; "
                    f"noise correlation {rho:.3f}, expected below {limits.duplicate_correlation:g} for "
                    f"independent runs) {100 * shared:.3g} % of the acc_tangential samples ({shown}) of "
                    f"their overlap ({100 * overlap:.3g} % of a run) agree within the stored resolution: "
                    "one is a copy of the other, shifted, cut, rescaled or edited; remove one",
                )
            )
    return out


def mixed_acceleration_units(runs: list[Mapping[str, Any]], limits: Limits) -> list[tuple[str, str]]:
    """``acc_units_mixed`` findings among the runs of one condition (3 runs or more): a run
    whose acceleration floor (:func:`~brakefiv.preprocess.sensors.spectral_floor`) is 1/g or g
    times the median of the others' while its microphone's is like theirs."""
    out = []
    if len(runs) < 3:
        return out
    floors = [r.get("spectral_floor", {}) for r in runs]
    for i, r in enumerate(runs):
        rest = floors[:i] + floors[i + 1 :]

        def ratio(name: str, i: int = i, rest: list = rest) -> float:
            other = float(np.median([f.get(name, np.nan) for f in rest]))
            own = float(floors[i].get(name, np.nan))
            return float(np.sqrt(own / other)) if other > 0 and own >= 0 else float("nan")

        mic = ratio("sound_pressure")
        if not (1 / limits.mixed_units_microphone <= mic <= limits.mixed_units_microphone):
            continue
        for name in ACCELERATIONS:
            k = ratio(name)
            for factor, hint in ((1 / STANDARD_GRAVITY, "in g?"), (STANDARD_GRAVITY, "the others in g?")):
                if _near(k, factor, limits.unit_tolerance):
                    out.append(
                        (
                            "acc_units_mixed",
                            f"{r['path']}: variable {name!r}: its spectral floor is {k:.4g} x the median "
                            f"of the other {len(rest)} runs of its condition (1/g = "
                            f"{1 / STANDARD_GRAVITY:.4g}, g = {STANDARD_GRAVITY}), its microphone's "
                            f"{mic:.3g} x theirs: {hint}",
                        )
                    )
    return out


def _run_inspector(
    settings: Settings,
    limits: Limits,
    accepted: Mapping[str, str],
    warnings: list[dict[str, str]],
    fingerprints: dict[str, tuple[np.ndarray, np.ndarray]],
) -> Callable[[xr.Dataset, Mapping[str, Any], str], dict[str, Any]]:
    """The ``inspect`` hook of :func:`brakefiv.rig.format.check_campaign`: the file checks of one
    run (a failure the campaign does not accept raises, an accepted one goes to ``warnings``), its
    duplicate fingerprint (into ``fingerprints``) and the run's index fields (content digest,
    torque sign, spectral floors)."""
    from brakefiv.preprocess import duplicates, sensors

    predictors: dict[tuple[str, float], np.ndarray] = {}

    def inspect(ds: xr.Dataset, attrs: Mapping[str, Any], path: str) -> dict[str, Any]:
        for f in run_findings(ds, attrs, settings, limits, path):
            if f.check not in accepted:
                raise f.error()
            warnings.append(f.record(accepted[f.check]))
        torque = float(np.median(np.asarray(ds["torque"].values, dtype=np.float64)))
        # the runs of one test mode and speed share one predictor (duplicates module)
        acc = np.asarray(ds["acc_tangential"].values, dtype=np.float64)
        key = (str(attrs["test_mode"]), float(attrs["nominal_speed"]))
        if key not in predictors:
            predictors[key] = duplicates.predictor(acc)
        fingerprints[path] = (
            np.asarray(ds["acc_tangential"].values),
            duplicates.fingerprint(acc, predictors[key]),
        )
        fs = channels(ds).fs
        floors = {
            n: sensors.spectral_floor(np.asarray(ds[n].values, dtype=np.float64), fs) for n in VIBRATION
        }
        return {
            "content_sha256": content_digest(ds),
            "torque_sign": int(np.sign(torque)),
            "spectral_floor": floors,
        }

    return inspect


def _campaign_level(
    index: dict[str, Any],
    source: str | os.PathLike[str],
    fingerprints: dict[str, tuple[np.ndarray, np.ndarray]],
    limits: Limits,
    accepted: Mapping[str, str],
    warnings: list[dict[str, str]],
) -> None:
    """The campaign-level checks over the indexed runs (:func:`campaign_findings`, per condition
    :func:`near_duplicates` and :func:`mixed_acceleration_units`): a failure the campaign does not
    accept raises ImplausibleCampaignError, an accepted one goes to ``warnings``. Empties
    ``fingerprints``."""
    runs = [r for c in index["conditions"] for r in c["runs"]]
    found = campaign_findings(runs)
    exact = {r["path"] for r in runs if sum(q["content_sha256"] == r["content_sha256"] for q in runs) > 1}
    for cond in index["conditions"]:
        found += near_duplicates(cond["runs"], fingerprints, limits, exact)
        found += mixed_acceleration_units(cond["runs"], limits)
    fingerprints.clear()
    for check, problem in found:
        if check not in accepted:
            raise ImplausibleCampaignError(check, f"campaign directory {os.fspath(source)!r}: {problem}")
        warnings.append(
            {
                "check": check,
                "file": "",
                "variable": "",
                "expected": "",
                "found": problem,
                "hint": "",
                "accepted_because": accepted[check],
            }
        )


def accept_campaign(
    source: str | os.PathLike[str],
    settings: Settings,
    limits: Limits,
    accepted: Mapping[str, str] | None = None,
    temperature_tolerance: float = 1.0,
) -> dict[str, Any]:
    """Validate a files campaign: the format (:func:`brakefiv.rig.format.check_campaign`)
    and every plausibility check of :data:`CHECKS`.

    Parameters
    ----------
    source
        The campaign directory.
    settings
        Preprocessing parameters.
    limits
        Tolerances of the checks.
    accepted
        ``{check code: reason}`` of the campaign (``campaigns.<name>.accept``): failures of
        these checks are let through and recorded as warnings.
    temperature_tolerance
        Half-width [K] of a condition's temperature (``preprocess.temperature_tolerance``).

    Returns
    -------
    dict
        The campaign index of ``check_campaign`` with, per run, ``content_sha256`` and
        ``torque_sign``, and ``plausibility``: the checks run and the accepted findings.

    Raises
    ------
    ImplausibleDataError
        The first failed check of a file that the campaign does not accept.
    ImplausibleCampaignError
        A failed campaign-level check that the campaign does not accept.
    RigFormatError, CampaignError
        From the format validation.
    """
    from brakefiv.rig.format import check_campaign

    accepted = dict(accepted or {})
    unknown = sorted(set(accepted) - set(CHECKS))
    if unknown:
        raise ConfigError(
            f"campaign 'accept': unknown plausibility check(s) {unknown}; known: {sorted(CHECKS)}"
        )
    warnings: list[dict[str, str]] = []
    fingerprints: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    inspect = _run_inspector(settings, limits, accepted, warnings, fingerprints)
    index = check_campaign(source, temperature_tolerance=temperature_tolerance, inspect=inspect)
    _campaign_level(index, source, fingerprints, limits, accepted, warnings)
    index["plausibility"] = {"checks": sorted(CHECKS), "accepted": warnings}
    return index
