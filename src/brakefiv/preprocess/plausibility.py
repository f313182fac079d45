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
from collections.abc import Mapping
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
    "duplicate_content": (
        "two files of a campaign hold the same samples (one run copied under a second name or run number)",
        "a copied run would be counted twice",
    ),
    "torque_sign_mixed": (
        "the sign of the median torque differs between runs of a campaign",
        "one sensor convention per rig; a flipped run would average mu towards 0",
    ),
}
"""The catalogue: check code -> (what fails, why it cannot be right)."""

ALIVE = ("torque", "acc_tangential", "acc_normal", "sound_pressure")
"""Channels that must not be constant in any run (``speed`` also in a stop)."""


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

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None) -> Limits:
        """Build from the schema-validated ``preprocess.plausibility`` section (missing keys
        take the defaults above, which equal config/config.yaml)."""
        cfg = dict(cfg or {})
        flat: dict[str, Any] = {}
        for section, keys in (
            ("ambient_temperature", {"min": "ambient_min", "max": "ambient_max"}),
            ("friction_radius", {"min": "friction_radius_min", "max": "friction_radius_max"}),
            ("wheel_radius", {"min": "wheel_radius_min", "max": "wheel_radius_max"}),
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
            ("mu", {"min": "mu_min", "max": "mu_max", "outlier_fraction": "mu_outlier_fraction"}),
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
    if mode == "stop":
        if not _near(start, nominal, tol):
            return [
                Finding("stop_speed", "variable 'speed' at the brake onset", expected, f"{start:.4g} km/h")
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
                "drag_speed", "variable 'speed' (median from the brake onset)", expected, f"{med:.4g} km/h"
            )
        ]
    return []


def _mu_findings(mu: np.ndarray, mask: np.ndarray, lim: Limits) -> list[Finding]:
    m = mu[mask]
    med = _median(m)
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
    from brakefiv.preprocess.signals import brake_onset_index

    nominal_force = float(attrs["nominal_normal_force"])
    onset = brake_onset_index(ch.force, settings.onset_force_fraction * nominal_force)
    out += _force_findings(ch.force, onset, nominal_force, limits)
    nw = settings.samples(settings.rms_window, ch.fs)
    out += _speed_findings(
        ch.speed, onset, str(attrs["test_mode"]), float(attrs["nominal_speed"]), nw, limits
    )
    if not any(f.check.endswith("_units") or f.check == "channel_dead" for f in out):
        try:
            an = analysis_window(ch, settings, path)
        except RigFormatError:
            pass  # nothing to analyse: preprocess_run names it
        else:
            out += _mu_findings(ch.mu, an.mask, limits)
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

    def inspect(ds: xr.Dataset, attrs: Mapping[str, Any], path: str) -> dict[str, Any]:
        for f in run_findings(ds, attrs, settings, limits, path):
            if f.check not in accepted:
                raise f.error()
            warnings.append(f.record(accepted[f.check]))
        torque = float(np.median(np.asarray(ds["torque"].values, dtype=np.float64)))
        return {"content_sha256": content_digest(ds), "torque_sign": int(np.sign(torque))}

    index = check_campaign(source, temperature_tolerance=temperature_tolerance, inspect=inspect)
    runs = [r for c in index["conditions"] for r in c["runs"]]
    for check, problem in campaign_findings(runs):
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
    index["plausibility"] = {"checks": sorted(CHECKS), "accepted": warnings}
    return index
