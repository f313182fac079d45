"""Settings of the preprocessing stage: the ``preprocess:`` section of the config.

The schema is ``workflow/schemas/preprocess.schema.yaml``; the meaning of every key is
documented in ``docs/preprocessing.md``. Durations are in seconds, speeds in km/h,
sliding speeds in m/s, frequencies in Hz.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError
from brakefiv.preprocess import signals

__all__ = ["Settings"]


@dataclass(frozen=True)
class Settings:
    """Preprocessing parameters (see ``docs/preprocessing.md``)."""

    onset_force_fraction: float = 0.5
    transient: float = 0.5
    min_force_fraction: float = 0.2
    min_sliding_speed: float = 0.01
    time_window: float = 0.05
    min_valid_fraction: float = 0.5
    rms_window: float = 0.1
    speed_bin_min: float = 0.0
    speed_bin_max: float = 75.0
    speed_bin_width: float = 2.5
    mu_v_min: float = 0.04
    mu_v_max: float = 6.0
    mu_v_bins: int = 25
    mu_v_spacing: str = "geometric"
    mu_v_min_samples: int = 100
    psd_segment: float = 0.1024
    psd_overlap: float = 0.5
    psd_window: str = "hann"
    stft_segment: float = 0.0512
    stft_hop: float = 0.05
    stft_window: str = "hann"
    stft_max_frequency: float = 10000.0

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None) -> Settings:
        """Build from the (schema-validated) ``preprocess`` config section.

        Missing keys take the defaults above (which equal config/config.yaml).
        """
        cfg = dict(cfg or {})
        flat: dict[str, Any] = {}
        for key in (
            "onset_force_fraction",
            "transient",
            "min_force_fraction",
            "min_sliding_speed",
            "time_window",
            "min_valid_fraction",
        ):
            if key in cfg:
                flat[key] = cfg[key]
        rms = dict(cfg.get("rms", {}))
        if "window" in rms:
            flat["rms_window"] = rms["window"]
        for k in ("min", "max", "width"):
            if k in rms.get("speed_bins", {}):
                flat[f"speed_bin_{k}"] = rms["speed_bins"][k]
        mu = dict(cfg.get("mu_v", {}))
        for k, name in (
            ("min", "mu_v_min"),
            ("max", "mu_v_max"),
            ("bins", "mu_v_bins"),
            ("spacing", "mu_v_spacing"),
            ("min_samples", "mu_v_min_samples"),
        ):
            if k in mu:
                flat[name] = mu[k]
        for section in ("psd", "stft"):
            for k, v in dict(cfg.get(section, {})).items():
                flat[f"{section}_{k}"] = v
        known = set(cls.__dataclass_fields__)
        unknown = sorted(set(flat) - known)
        if unknown:
            raise ConfigError(f"preprocess: unknown setting(s) {unknown}")
        s = cls(**flat)
        s.check()
        return s

    def check(self) -> None:
        """Cross-key checks the JSON schema cannot express; raise ConfigError naming the key."""
        if self.mu_v_max <= self.mu_v_min:
            raise ConfigError(
                f"preprocess.mu_v.max ({self.mu_v_max}) must exceed preprocess.mu_v.min ({self.mu_v_min})"
            )
        if self.speed_bin_max <= self.speed_bin_min:
            raise ConfigError(
                f"preprocess.rms.speed_bins.max ({self.speed_bin_max}) must exceed "
                f"preprocess.rms.speed_bins.min ({self.speed_bin_min})"
            )
        if self.mu_v_spacing == "geometric" and self.mu_v_min <= 0:
            raise ConfigError("preprocess.mu_v.min must be > 0 with spacing 'geometric'")
        if self.min_force_fraction > self.onset_force_fraction:
            raise ConfigError("preprocess.min_force_fraction must not exceed preprocess.onset_force_fraction")

    # ------------------------------------------------------------ derived
    def sliding_speed_edges(self) -> np.ndarray:
        """Bin edges of the mu-v curve [m s-1]."""
        return signals.bin_edges(self.mu_v_min, self.mu_v_max, self.mu_v_bins, self.mu_v_spacing)  # type: ignore[arg-type]

    def speed_edges(self) -> np.ndarray:
        """Speed bin edges of the RMS curves [km/h]."""
        return signals.width_edges(self.speed_bin_min, self.speed_bin_max, self.speed_bin_width)

    def samples(self, seconds: float, fs: float) -> int:
        """A duration [s] as a whole number of samples at ``fs`` [Hz] (at least 1)."""
        return max(int(round(seconds * fs)), 1)

    def to_json(self) -> str:
        """Canonical JSON of the settings (stored as a provenance attribute)."""
        return json.dumps(asdict(self), sort_keys=True)
