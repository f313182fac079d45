"""Settings of one identification (GA, uncertainty, identifiability); no heavy imports."""

from __future__ import annotations

from dataclasses import dataclass, field

from brakefiv.identify.ga import GAConfig

__all__ = ["IdentifySettings"]


@dataclass(frozen=True)
class IdentifySettings:
    """Everything but the data: GA, uncertainty and identifiability settings."""

    ga: GAConfig = field(default_factory=GAConfig)
    bootstrap: int = 100
    profile_steps: int = 25
    min_points: int = 3
    max_relative_width: float = 1.0
    max_correlation: float = 0.99
