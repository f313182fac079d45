"""Stage functions of the calibrate rules: one call per rule script, no Snakemake here."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from brakefiv.calibrate.condition import calibrate_condition
from brakefiv.calibrate.data import read_condition
from brakefiv.calibrate.friction import identify_training
from brakefiv.io import read_json

__all__ = ["calibrate_friction", "calibrate_vibration"]


def calibrate_friction(
    pre_cond_path: str, identify_cfg: Mapping[str, Any], cfg: Mapping[str, Any], campaign: str
) -> dict[str, Any]:
    """Rule ``calibrate_friction``: the friction law of the stop condition's training runs
    (``params_train.json``, :func:`brakefiv.calibrate.friction.identify_training`).

    Parameters
    ----------
    pre_cond_path : str
        Per-condition preprocessed stop file (PRE_COND).
    identify_cfg : Mapping
        The ``identify:`` config section (law, GA and refinement settings).
    cfg : Mapping
        The ``calibrate:`` config section (``heldout_every``, seed).
    campaign : str
        Campaign name (seeds, document).

    Returns
    -------
    dict
        ``params_train.json``: the law identified on the training runs only, with ``fitted_on``.
    """
    cond = read_condition(pre_cond_path, cfg)
    train = cond.train_mask(int(cfg["heldout_every"]))
    runs = [int(r) for r in cond.runs[np.flatnonzero(train)]]
    return identify_training(
        pre_cond_path, runs, identify_cfg, int(cfg["seed"]), campaign, cond.ambient_temperature
    )


def calibrate_vibration(
    pre_cond_path: str, friction_path: str, cfg: Mapping[str, Any], campaign: str, workers: int = 1
) -> dict[str, Any]:
    """Rule ``calibrate_vibration``: the calibration document of one stop condition
    (:func:`brakefiv.calibrate.condition.calibrate_condition`).

    Parameters
    ----------
    pre_cond_path : str
        Per-condition preprocessed stop file (PRE_COND).
    friction_path : str
        ``params_train.json`` of :func:`calibrate_friction`.
    cfg : Mapping
        The ``calibrate:`` config section plus ``pad_mass`` [kg].
    campaign : str
        Campaign name (seeds, document).
    workers : int
        Processes for the families' fits and folds (the document does not depend on it).

    Returns
    -------
    dict
        The calibration document ``vibration.json``.
    """
    return calibrate_condition(pre_cond_path, read_json(friction_path), cfg, campaign, workers)
