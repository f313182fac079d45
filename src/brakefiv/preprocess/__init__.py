"""Preprocessing of rig runs into xarray/NetCDF (Wang et al. 2026, sec. 3.1-3.2).

* :mod:`~brakefiv.preprocess.signals`: windowing, binning, spectra, mu and v_r;
* :mod:`~brakefiv.preprocess.settings`: the ``preprocess`` config section;
* :mod:`~brakefiv.preprocess.plausibility`: physical plausibility checks of files
  campaigns (the ``rig_index`` job, before any preprocessing);
* :mod:`~brakefiv.preprocess.run`: one rig run -> ``PRE_RUN``;
* :mod:`~brakefiv.preprocess.condition`: all runs of a condition -> ``PRE_COND``.

The public API other stages and the rule scripts call is listed in :data:`__all__`
(imported lazily: ``import brakefiv.preprocess`` stays light).
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "Limits",
    "Settings",
    "accept_campaign",
    "aggregate_condition_files",
    "aggregate_runs",
    "preprocess_run",
    "preprocess_run_file",
]

_WHERE = {
    "Limits": "plausibility",
    "accept_campaign": "plausibility",
    "Settings": "settings",
    "aggregate_condition_files": "condition",
    "aggregate_runs": "condition",
    "preprocess_run": "run",
    "preprocess_run_file": "run",
}


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        import importlib

        return getattr(importlib.import_module(f"brakefiv.preprocess.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'brakefiv.preprocess' has no attribute {name!r}")
