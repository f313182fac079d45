"""Per-run friction time series from preprocessed condition files, and the fit / held-out split.

A *condition* file (``PRE_COND``) holds all runs of one ambient temperature, test mode and
nominal speed. The diagnosis works on the window means ``mu_t``, ``sliding_speed_t`` [m s-1],
``friction_power_t`` [W] and, when the rig recorded it, ``disc_temperature_t`` [degC], all on
the common time grid ``t`` [s] (NaN after a run ends).

Held-out runs are chosen by run number only (:func:`brakefiv.split.heldout_split`, shared with
the calibration): within each group of runs of the same nominal clamp force
(``nominal_normal_force_run``), sorted by run number, every ``heldout_every``-th run is held out.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import xarray as xr

from brakefiv.errors import InputDataError
from brakefiv.split import heldout_split

__all__ = ["Condition", "condition_from_dataset", "group_by_temperature", "nan_as_zero"]

REQUIRED_TIME_VARS = ("mu_t", "sliding_speed_t", "friction_power_t", "normal_force_t")


def nan_as_zero(x: np.ndarray) -> np.ndarray:
    """``np.nan_to_num(x)`` (NaN as 0, infinities as the largest finite floats), without its cost
    when every value is already finite: ``x`` itself is then returned, so the caller must not
    write into the result. The fits of the diagnosis call this some 10^6 times per campaign."""
    x = np.asarray(x, dtype=float)
    return x if np.isfinite(x).all() else np.nan_to_num(x)


@dataclass
class Condition:
    """All runs of one (ambient temperature, mode, nominal speed), as arrays (run, t).

    Attributes are in SI units except ``nominal_speed`` [km/h] and temperatures [degC].
    ``mask`` marks windows used in fits (finite, sliding, braked); ``heldout`` flags runs
    that no fit may use; ``nominal_force`` [N] is every run's nominal clamp force;
    ``self_excited`` flags drag runs in a friction-excited limit cycle (set by
    :func:`brakefiv.diagnose.runs.mark_self_excited`, None before).
    """

    name: str
    ambient_temperature: float
    mode: str
    nominal_speed: float
    runs: np.ndarray
    t: np.ndarray
    mu: np.ndarray
    v: np.ndarray
    power: np.ndarray
    normal_force: np.ndarray
    disc_temperature: np.ndarray | None
    mask: np.ndarray
    heldout: np.ndarray
    ds: xr.Dataset = field(repr=False)
    nominal_force: np.ndarray
    #: per run: a friction-excited limit cycle (:func:`brakefiv.diagnose.runs.mark_self_excited`)
    self_excited: np.ndarray | None = None
    excitation: dict = field(default_factory=dict, repr=False)

    # The series with NaN read as 0 (after a run ends), computed once per condition: the models
    # of the diagnosis read them at every evaluation of a fit. The arrays are never written to.
    @cached_property
    def v_filled(self) -> np.ndarray:
        """``v`` with NaN as 0 [m s-1]."""
        return np.nan_to_num(self.v)

    @cached_property
    def mu_filled(self) -> np.ndarray:
        """``mu`` with NaN as 0 [1]."""
        return np.nan_to_num(self.mu)

    @cached_property
    def power_filled(self) -> np.ndarray:
        """``power`` with NaN as 0 [W]."""
        return np.nan_to_num(np.asarray(self.power, dtype=float))

    @cached_property
    def disc_temperature_filled(self) -> np.ndarray | None:
        """``disc_temperature`` with NaN as 0 [degC] (None when not recorded)."""
        return None if self.disc_temperature is None else np.nan_to_num(self.disc_temperature)

    @property
    def dt(self) -> float:
        """Time step of the window grid [s]."""
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 1.0

    def select(self, heldout: bool) -> Condition:
        """The runs of this condition that are (not) held out."""
        keep = self.heldout == heldout
        return Condition(
            name=self.name,
            ambient_temperature=self.ambient_temperature,
            mode=self.mode,
            nominal_speed=self.nominal_speed,
            runs=self.runs[keep],
            t=self.t,
            mu=self.mu[keep],
            v=self.v[keep],
            power=self.power[keep],
            normal_force=self.normal_force[keep],
            disc_temperature=None if self.disc_temperature is None else self.disc_temperature[keep],
            mask=self.mask[keep],
            heldout=self.heldout[keep],
            ds=self.ds,
            nominal_force=self.nominal_force[keep],
            self_excited=None if self.self_excited is None else self.self_excited[keep],
            excitation=self.excitation,
        )


def _require(ds: xr.Dataset, names: Iterable[str], source: str) -> None:
    for name in names:
        if name not in ds.variables:
            raise InputDataError(f"{source}: preprocessed condition file lacks variable {name!r}")


def condition_from_dataset(
    ds: xr.Dataset,
    heldout_every: int,
    min_sliding_speed: float,
    min_force_fraction: float,
    source: str = "<dataset>",
) -> Condition:
    """Build a :class:`Condition` from one preprocessed condition Dataset.

    Windows are used when mu, sliding speed and power are finite, the sliding speed exceeds
    ``min_sliding_speed`` [m s-1] and the normal force exceeds ``min_force_fraction`` times
    the nominal normal force (brake applied).
    """
    _require(ds, REQUIRED_TIME_VARS, source)
    for attr in ("ambient_temperature", "test_mode", "nominal_speed", "nominal_normal_force"):
        if attr not in ds.attrs:
            raise InputDataError(f"{source}: preprocessed condition file lacks attribute {attr!r}")
    runs = (
        np.asarray(ds["run"].values, dtype=int) if "run" in ds.coords else np.arange(1, ds.sizes["run"] + 1)
    )
    mu = np.asarray(ds["mu_t"].transpose("run", "t").values, dtype=float)
    v = np.asarray(ds["sliding_speed_t"].transpose("run", "t").values, dtype=float)
    p = np.asarray(ds["friction_power_t"].transpose("run", "t").values, dtype=float)
    fn = np.asarray(ds["normal_force_t"].transpose("run", "t").values, dtype=float)
    temp = None
    if "disc_temperature_t" in ds.variables:
        temp = np.asarray(ds["disc_temperature_t"].transpose("run", "t").values, dtype=float)
    if "nominal_normal_force_run" in ds.variables:
        f_nom = np.asarray(ds["nominal_normal_force_run"].values, dtype=float)
        if f_nom.shape != runs.shape or not np.all(np.isfinite(f_nom) & (f_nom > 0)):
            raise InputDataError(
                f"{source}: variable 'nominal_normal_force_run' must hold one positive force per run"
            )
    else:
        f_nom = np.full(runs.shape, float(ds.attrs["nominal_normal_force"]))
    with np.errstate(invalid="ignore"):
        mask = (
            np.isfinite(mu)
            & np.isfinite(v)
            & np.isfinite(p)
            & (v > min_sliding_speed)
            & (np.nan_to_num(fn) > min_force_fraction * f_nom[:, None])
        )
    if temp is not None:
        mask &= np.isfinite(temp)
    mode = str(ds.attrs["test_mode"])
    speed = float(ds.attrs["nominal_speed"])
    return Condition(
        name=f"{mode}_v{speed:g}",
        ambient_temperature=float(ds.attrs["ambient_temperature"]),
        mode=mode,
        nominal_speed=speed,
        runs=runs,
        t=np.asarray(ds["t"].values, dtype=float),
        mu=mu,
        v=v,
        power=p,
        normal_force=fn,
        disc_temperature=temp,
        mask=mask,
        heldout=heldout_split(runs, f_nom, int(heldout_every)),
        ds=ds,
        nominal_force=f_nom,
    )


def group_by_temperature(conditions: Sequence[Condition]) -> dict[float, list[Condition]]:
    """Conditions grouped by ambient temperature (sorted, warm first as in the config)."""
    out: dict[float, list[Condition]] = {}
    for c in conditions:
        out.setdefault(c.ambient_temperature, []).append(c)
    for temp, conds in out.items():
        conds.sort(key=lambda c: (c.mode != "stop", c.nominal_speed))
        if not any((~c.heldout).any() for c in conds):
            raise InputDataError(f"T={temp:g} degC: no run is left for fitting after the held-out split")
    return dict(sorted(out.items(), key=lambda kv: -kv[0]))
