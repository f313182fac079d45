"""Settings of one virtual-rig run, picked from a campaign's config (light: no heavy imports,
used by the workflow at parse time)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from brakefiv.errors import ConfigError

__all__ = ["run_normal_force", "run_settings"]


def run_normal_force(test: Mapping[str, Any], run: int) -> float:
    """Clamp force per pad of one run of a ``stops``/``drags`` block.

    Parameters
    ----------
    test
        The block; its ``normal_force`` [N] is one number, or a list of forces that the
        runs cycle through (run r uses entry (r - 1) mod n), e.g. stops at two
        deceleration rates.
    run
        Run number (1-based).

    Returns
    -------
    Clamp force per pad [N].

    Raises
    ------
    ConfigError
        If the list of forces is empty.
    """
    f = test["normal_force"]
    if isinstance(f, (list, tuple)):
        if not f:
            raise ConfigError("normal_force: the list of clamp forces is empty")
        return float(f[(int(run) - 1) % len(f)])
    return float(f)


def run_settings(
    campaign: Mapping[str, Any],
    ambient: float,
    mode: str,
    speed: float | None = None,
    run: int | None = None,
) -> dict[str, Any]:
    """The settings of one campaign that one run depends on (and nothing else).

    Picks the temperature entry with ``ambient`` and the ``stops`` or ``drags`` block, so that
    a rule's params change only when that run's inputs change.

    Parameters
    ----------
    campaign
        A synthetic campaign (schema defaults filled).
    ambient
        Ambient temperature [degC] of the run.
    mode
        ``"stop"`` or ``"drag"``.
    speed
        Nominal speed [km/h]; with ``run``, checked against the schedule.
    run
        Run number (1-based); the block's ``normal_force`` becomes this run's force.

    Returns
    -------
    ``{"seed", "sample_rate", "record_disc_temperature", "effects", "rig", "sensors",
    "scatter", "temperature", "test"}`` (those present in the campaign).

    Raises
    ------
    ConfigError
        No or several temperature entries with ``ambient``, a bad ``mode``, or a speed or
        run the campaign does not schedule.
    """
    temps = [t for t in campaign["temperatures"] if float(t["ambient"]) == float(ambient)]
    if len(temps) != 1:
        raise ConfigError(f"campaign has {len(temps)} temperature entries with ambient = {ambient}")
    if mode not in ("stop", "drag"):
        raise ConfigError(f"test mode {mode!r} is not 'stop' or 'drag'")
    keep = ("seed", "sample_rate", "record_disc_temperature", "effects", "rig", "sensors", "scatter")
    out = {k: campaign[k] for k in keep if k in campaign}
    out["temperature"] = dict(temps[0])
    test = dict(campaign["stops" if mode == "stop" else "drags"])
    out["test"] = test
    if speed is not None:
        speeds = [test["speed"]] if mode == "stop" else list(test["speeds"])
        if not any(float(v) == float(speed) for v in speeds):
            raise ConfigError(f"campaign schedules no {mode} at {speed} km/h (configured: {speeds})")
    if run is not None and not 1 <= int(run) <= int(test["runs"]):
        raise ConfigError(f"campaign schedules {test['runs']} {mode} runs, not run {run}")
    if run is not None:
        # this run's own clamp force only: editing another entry of a force list does not rerun it
        test["normal_force"] = run_normal_force(test, int(run))
    return out
