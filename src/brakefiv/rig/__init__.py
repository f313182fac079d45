"""Rig stage: the ``brakefiv-rig/1`` data format and the virtual rig.

* :mod:`brakefiv.rig.format` -- reading, validating and writing rig files, listing a
  campaign directory (all the workflow's parse time does with it) and validating and
  grouping its files into test conditions (the contract every later stage relies on).
* :mod:`brakefiv.rig.virtual` -- the virtual rig, a physical simulator of the bench of
  Wang et al. (2026), sec. 2.1-2.2, that writes exactly the rig format.
* :mod:`brakefiv.rig.effects` -- the catalogue of switchable physical effects and
  measurement artefacts that the virtual rig can inject.
* :mod:`brakefiv.rig.kernel` -- the time-stepping kernel (compiled and reference versions).
* :mod:`brakefiv.rig.settings` -- the settings of one run picked from a campaign (light,
  used at workflow parse time).
* :mod:`brakefiv.rig.stability` -- linear stability of the pad tangential mode over speed
  (truth side).

The public API of the stage (other stages, the workflow and tests use these names); the
submodules are imported lazily, so that ``import brakefiv.rig`` stays light for the
workflow's parse time.
"""

from __future__ import annotations

import importlib
from typing import Any

#: public name -> submodule that defines it
_API = {
    "FORMAT": "format",
    "VARIABLES": "format",
    "OPTIONAL_VARIABLES": "format",
    "check_campaign": "format",
    "list_rig_files": "format",
    "read_rig": "format",
    "scan_directory": "format",
    "validate_rig": "format",
    "write_rig": "format",
    "CATALOGUE": "effects",
    "build_effects": "effects",
    "run_normal_force": "settings",
    "run_settings": "settings",
    "TRUTH_FORMAT": "virtual",
    "simulate_run": "virtual",
    "campaign_stability": "stability",
    "pad_mode_stability": "stability",
    "stability_summary": "stability",
}

__all__ = sorted(_API)


def __getattr__(name: str) -> Any:
    if name in _API:
        return getattr(importlib.import_module(f"brakefiv.rig.{_API[name]}"), name)
    raise AttributeError(f"module 'brakefiv.rig' has no attribute {name!r}")
