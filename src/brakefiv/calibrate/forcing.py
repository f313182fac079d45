"""Stochastic pad forcing of the calibrated baseline: families of speed laws and spectral shapes.

The pad is driven by an acceleration-equivalent force ``u = F_ex / m`` [m s-2] with the
one-sided PSD (docs/calibration.md, "Forcing families")::

    S_u(f, v) = L(v) Phi(f) [(1 - w) + w G_n(f)]    on the band [f_lo, f_hi]   [m2 s-4 Hz-1]

``v`` the vehicle speed [km/h], ``Phi(f_n) = 1``, levels at ``f_n`` and ``v_ref`` (the stop's
start speed), ``G_n`` the normal mode's dynamic amplification of the contact force
(:func:`brakefiv.calibrate.spectra.normal_imprint`) and ``w`` in [0, 1] the share of the forcing
that passes through the normal contact force (its imprint), plus optionally white measurement noise
``N_0`` added to the acceleration itself (``+floor``). No exponent is fixed in advance; a
family is a speed law with a spectral shape:

===========================  ================================================  =====================
family                       speed law ``L(v)``, ``x = v / v_ref``             shape ``Phi(f)``
===========================  ================================================  =====================
``spatial``                  ``A x^(w - 1)``: a surface process with a         ``(f / f_n)^-w``
                             wavenumber spectrum ``k^-w`` seen at speed ``v``
``temporal``                 ``A x^b``                                         ``(f / f_n)^-gamma``
``roughness+fluctuation``    ``A_r x^b_r + A_f x^b_f`` (roughness, and a       ``(f / f_n)^-gamma``
                             friction fluctuation of its own spectral
                             exponent ``b_f + 1``)
``broadband``                ``A x^b``                                         band-limited
``broadband+fluctuation``    ``A_r x^b_r + A_f x^b_f``                         band-limited
===========================  ================================================  =====================

band-limited: ``1 / ((1 + (f_a / f)^p) (1 + (f / f_b)^p))`` normalised at ``f_n``, corners and
roll-off free. The calibration chooses the family by held-out likelihood over its training
runs (:mod:`brakefiv.calibrate.condition`). The shape is common to the laws of a family: in
the mode band, where the response is, the processes' shapes differ little, and the data (a
stop's mean PSD and its RMS per speed bin) cannot tell them apart (docs/calibration.md).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from brakefiv.calibrate.spectra import normal_imprint
from brakefiv.errors import ConfigError, InputDataError

__all__ = [
    "LOG_LEVEL_BOUNDS",
    "SPEED_EXPONENT_BOUNDS",
    "FAMILIES",
    "SHAPES",
    "parse_family",
    "Forcing",
    "forcing_series",
]

#: natural-log level bounds [ln(m2 s-4 Hz-1)]: a fitted level at either is a failed calibration
LOG_LEVEL_BOUNDS = (math.log(1e-16), math.log(1e8))
#: bounds of a speed exponent [1] (a surface process with a wavenumber spectrum k^-w has b = w - 1)
SPEED_EXPONENT_BOUNDS = (-6.0, 6.0)

#: family -> (shape, law): shape ``power`` | ``band``; law ``tied`` (one law, exponent w - 1 of
#: the shape's w), ``one`` (one law, free exponent) or ``two`` (two laws, free exponents)
FAMILIES: dict[str, tuple[str, str]] = {
    "spatial": ("power", "tied"),
    "temporal": ("power", "one"),
    "roughness+fluctuation": ("power", "two"),
    "broadband": ("band", "one"),
    "broadband+fluctuation": ("band", "two"),
}

#: shape -> (parameter names, lower, upper, start) (``None`` start: from the band)
SHAPES: dict[str, tuple[tuple[str, ...], tuple[float, ...], tuple[float, ...]]] = {
    "power": (("exponent",), (-4.0,), (6.0,)),
    "band": (
        ("log_corner_low", "log_corner_high", "rolloff"),
        (math.log(1.0), math.log(10.0), 0.5),
        (math.log(1e5), math.log(1e6), 12.0),
    ),
}


def parse_family(name: str) -> tuple[str, bool]:
    """``"roughness+fluctuation+floor"`` -> ``("roughness+fluctuation", True)``; ConfigError if unknown."""
    s = str(name).strip()
    floor = s.endswith("+floor")
    base = s[: -len("+floor")] if floor else s
    if base not in FAMILIES:
        raise ConfigError(
            f"calibrate.families: unknown forcing family {name!r}; choose one of {sorted(FAMILIES)}, "
            "each optionally with '+floor' (white measurement noise)"
        )
    return base, floor


@dataclass(frozen=True)
class Forcing:
    """A forcing family with its values.

    ``shape_params`` of the family's shape (``power``: the exponent; ``band``: ln corners [Hz]
    and roll-off), ``laws`` ``((level [m2 s-4 Hz-1], speed exponent), ...)``, ``floor``
    [m2 s-4 Hz-1] (0: none), ``fn`` [Hz] and ``v_ref`` [km/h] the references, ``band`` [Hz]
    the band the forcing has content in, ``normal = (f_nn, zeta_n, w)`` (``w`` the share through
    the normal mode) or None.
    """

    family: str
    shape_params: tuple[float, ...]
    laws: tuple[tuple[float, float], ...]
    floor: float
    fn: float
    v_ref: float
    band: tuple[float, float]
    normal: tuple[float, float, float] | None = None
    speed_range: tuple[float, float] | None = None

    @property
    def shape_kind(self) -> str:
        return FAMILIES[parse_family(self.family)[0]][0]

    def shape(self, f: np.ndarray) -> np.ndarray:
        """``Phi(f) [(1 - w) + w G_n(f)]`` [1], 0 outside the band (``Phi(f_n) = 1``)."""
        f = np.asarray(f, dtype=float)
        lf = np.log(np.maximum(f, 1e-12))
        lfn = math.log(self.fn)
        if self.shape_kind == "power":
            out = np.exp(-self.shape_params[0] * (lf - lfn))
        else:
            la, lb, q = self.shape_params

            def band(y: np.ndarray | float) -> np.ndarray:
                return -np.logaddexp(0.0, q * (la - y)) - np.logaddexp(0.0, q * (y - lb))

            out = np.exp(band(lf) - band(lfn))
        if self.normal is not None:
            w = self.normal[2]
            out = out * ((1.0 - w) + w * normal_imprint(f, self.normal[0], self.normal[1]))
        return np.where((f >= self.band[0]) & (f <= self.band[1]), out, 0.0)

    def law(self, v: np.ndarray | float) -> np.ndarray:
        """``L(v)`` [m2 s-4 Hz-1] at vehicle speeds ``v`` [km/h], held at its values at the ends
        of ``speed_range`` beyond them (the laws are not extrapolated)."""
        vv = np.asarray(v, dtype=float)
        if self.speed_range is not None:
            vv = np.clip(vv, self.speed_range[0], self.speed_range[1])
        x = np.maximum(vv, 1e-6) / self.v_ref
        return np.sum([a * x**b for a, b in self.laws], axis=0)

    def psd(self, f: np.ndarray, v: np.ndarray | float) -> np.ndarray:
        """``S_u(f, v)`` [m2 s-4 Hz-1] (``v`` broadcast against ``f``)."""
        return np.asarray(self.law(v)) * self.shape(f)

    def with_(self, **kw: Any) -> Forcing:
        return replace(self, **kw)

    def to_document(self) -> dict[str, Any]:
        kind = self.shape_kind
        return {
            "family": self.family,
            "shape": {
                "kind": kind,
                **dict(zip(SHAPES[kind][0], (float(v) for v in self.shape_params), strict=True)),
            },
            "laws": [{"level": float(a), "speed_exponent": float(b)} for a, b in self.laws],
            "floor": float(self.floor),
            "reference_frequency": float(self.fn),
            "reference_speed": float(self.v_ref),
            "band": [float(self.band[0]), float(self.band[1])],
            "speed_range": None
            if self.speed_range is None
            else [float(self.speed_range[0]), float(self.speed_range[1])],
            "normal_imprint": None
            if self.normal is None
            else dict(
                zip(("frequency", "damping_ratio", "share"), (float(v) for v in self.normal), strict=True)
            ),
            "units": {
                "level": "m2 s-4 Hz-1 (acceleration-equivalent force PSD at f_n and v_ref)",
                "speed_exponent": "1 (S ~ v^b)",
                "floor": "m2 s-4 Hz-1 (white noise on the acceleration)",
                "reference_frequency": "Hz",
                "reference_speed": "km/h",
                "band": "Hz",
                "speed_range": "km/h (the laws hold their end values beyond it)",
            },
        }

    @classmethod
    def from_document(cls, doc: Mapping[str, Any], where: str = "forcing") -> Forcing:
        try:
            fam = str(doc["family"])
            kind = FAMILIES[parse_family(fam)[0]][0]
            sp = tuple(float(doc["shape"][k]) for k in SHAPES[kind][0])
            laws = tuple((float(x["level"]), float(x["speed_exponent"])) for x in doc["laws"])
            ni = doc.get("normal_imprint")
            normal = (
                None
                if ni is None
                else (float(ni["frequency"]), float(ni["damping_ratio"]), float(ni["share"]))
            )
            sr = doc.get("speed_range")
            return cls(
                fam,
                sp,
                laws,
                float(doc.get("floor", 0.0)),
                float(doc["reference_frequency"]),
                float(doc["reference_speed"]),
                (float(doc["band"][0]), float(doc["band"][1])),
                normal,
                None if sr is None else (float(sr[0]), float(sr[1])),
            )
        except (KeyError, TypeError, ValueError, IndexError, ConfigError) as exc:
            raise InputDataError(f"{where}: malformed forcing block ({exc})") from None


def forcing_series(
    forcing: Forcing,
    speed_kmh: Sequence[float] | np.ndarray,
    dt: float,
    rng: np.random.Generator,
    band: tuple[float, float] | None = None,
) -> np.ndarray:
    """Acceleration-equivalent pad forcing [m s-2] every ``dt`` [s] along a speed history
    ``speed_kmh`` (one value per sample), restricted to ``band`` [Hz] (default: the forcing's).

    Per law: Gaussian white noise shaped in the frequency domain to ``level x shape`` and
    modulated by ``sqrt((v / v_ref)^b)`` (the speed changes little over a period of the mode).
    One-sided PSD of unit white noise at step ``dt`` is ``2 dt``.

    Parameters
    ----------
    forcing : Forcing
        The calibrated forcing family and its parameters.
    speed_kmh : sequence of float
        Speed [km/h] at every sample.
    dt : float
        Sample interval [s].
    rng : numpy.random.Generator
        Random generator of the noise.
    band : tuple of float or None
        Frequency band [Hz] (default: the forcing's).

    Returns
    -------
    numpy.ndarray
        Acceleration-equivalent pad forcing [m s-2], one value per sample.
    """
    v = np.clip(np.asarray(speed_kmh, dtype=float), 1e-6, None)
    n = v.size
    nfft = 1 << int(math.ceil(math.log2(max(n, 2))))
    fr = np.fft.rfftfreq(nfft, dt)
    lo, hi = band if band is not None else forcing.band
    sel = (fr >= lo) & (fr <= hi) & (fr > 0)
    shape = np.where(sel, forcing.shape(np.where(sel, fr, forcing.fn)), 0.0)
    vc = v if forcing.speed_range is None else np.clip(v, forcing.speed_range[0], forcing.speed_range[1])
    x = vc / forcing.v_ref
    out = np.zeros(n)
    for level, expo in forcing.laws:
        spec = np.fft.rfft(rng.standard_normal(nfft)) * np.sqrt(shape * float(level) / (2.0 * dt))
        out += np.fft.irfft(spec, nfft)[:n] * x ** (0.5 * float(expo))
    return out
