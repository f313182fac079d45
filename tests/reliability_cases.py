"""Case definitions of the bad-input matrix (issue 8, "Reliability"), used by
tests/test_reliability_inputs.py and rendered into docs/reliability.md.

Each case names its input defect, the expected named error class and a message fragment
that names the file, variable, column or key at fault.
"""

from __future__ import annotations

import functools
import os
import re
import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from brakefiv.rig import format as rf

sys.path.insert(0, str(Path(__file__).resolve().parent))

# ---------------------------------------------------------------- a small valid run
FS = 2000.0
"""Sample rate of the hand-made runs [Hz] (low: fast to write, read and preprocess)."""
N = 2000
"""Samples per run (1 s drag)."""
TEMP, MODE, SPEED = 20.0, "drag", 30.0
"""The one condition of every files campaign of the matrix."""
CODE = "__import__('pathlib').Path('PWNED').touch()"
"""Python code put into rig attributes and CSV cells: it must never be executed."""


def valid_run(
    run: int = 1,
    friction_radius: float = 0.13,
    comment: str | None = None,
    fs: float = FS,
    n: int = N,
    force: float = 500.0,
) -> xr.Dataset:
    """A constant-speed drag at 30 km/h (``n`` samples at ``fs`` Hz, 1 s by default) and
    ``force`` N, nominal 500 N, that passes ``validate_rig`` (smooth deterministic
    signals; a format fixture, not a physical run)."""
    t = np.arange(n) / fs
    rng = np.random.default_rng(run)
    mu = 0.45 + 0.01 * np.sin(2 * np.pi * 3 * t)
    data = {
        "speed": np.full(n, SPEED),
        "normal_force": np.full(n, force),
        "torque": 2 * friction_radius * force * mu + rng.normal(0, 0.2, n),
        "acc_tangential": np.sin(2 * np.pi * 180 * t) + rng.normal(0, 0.1, n),
        "acc_normal": 0.5 * np.sin(2 * np.pi * 240 * t) + rng.normal(0, 0.1, n),
        "sound_pressure": 0.1 * np.sin(2 * np.pi * 180 * t) + rng.normal(0, 0.01, n),
    }
    attrs: dict[str, object] = {
        "format": rf.FORMAT,
        "ambient_temperature": TEMP,
        "test_mode": MODE,
        "nominal_speed": SPEED,
        "nominal_normal_force": 500.0,
        "run": np.int32(run),
        "friction_radius": friction_radius,
        "wheel_radius": 0.46,
        "pads": np.int32(2),
    }
    if comment is not None:
        attrs["comment"] = comment
    return xr.Dataset(
        {k: ("time", v, {"units": rf.VARIABLES[k]}) for k, v in data.items()},
        coords={"time": ("time", t, {"units": "s"})},
        attrs=attrs,
    )


def raw_write(ds: xr.Dataset, path: Path) -> None:
    """Write a Dataset without validation (to produce defective files)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="netcdf4")


# ---------------------------------------------------------------- rig-file defects
def _attr(name: str, value: object) -> Callable[[xr.Dataset], xr.Dataset]:
    def f(ds: xr.Dataset) -> xr.Dataset:
        ds.attrs[name] = value
        return ds

    return f


def _drop_attr(name: str) -> Callable[[xr.Dataset], xr.Dataset]:
    def f(ds: xr.Dataset) -> xr.Dataset:
        del ds.attrs[name]
        return ds

    return f


def _value(name: str, index: int | slice, value: float) -> Callable[[xr.Dataset], xr.Dataset]:
    def f(ds: xr.Dataset) -> xr.Dataset:
        v = ds[name].values.copy()
        v[index] = value
        ds[name] = ("time", v, ds[name].attrs)
        return ds

    return f


def _units(name: str, units: str | None) -> Callable[[xr.Dataset], xr.Dataset]:
    def f(ds: xr.Dataset) -> xr.Dataset:
        if units is None:
            ds[name].attrs.pop("units")
        else:
            ds[name].attrs["units"] = units
        return ds

    return f


def _time(edit: Callable[[np.ndarray], None]) -> Callable[[xr.Dataset], xr.Dataset]:
    def f(ds: xr.Dataset) -> xr.Dataset:
        t = ds.time.values.copy()
        edit(t)
        return ds.assign_coords(time=("time", t, {"units": "s"}))

    return f


def _repeat_sample(t: np.ndarray) -> None:
    t[100] = t[99]


def _gap(t: np.ndarray) -> None:
    t[1000:] += 0.5 / FS


def _strings(ds: xr.Dataset) -> xr.Dataset:
    ds["torque"] = ("time", ds["torque"].values.astype(str), {"units": "N m"})
    return ds


def _truncated(path: Path) -> None:
    rf.write_rig(valid_run(3), path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 3])


def _text(path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("time,speed\n0.0,30\n")


def _pickle(path: Path) -> None:
    import pickle

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(pickle.dumps({"run": CODE}))


def _empty(path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"")


@dataclass(frozen=True)
class RigCase:
    """A defective rig file ``run3.nc`` (beside two valid runs in the workflow case)."""

    name: str
    description: str
    fragment: str
    error: str = "RigFormatError"
    mutate: Callable[[xr.Dataset], xr.Dataset] | None = None
    writer: Callable[[Path], None] | None = None
    workflow: bool = True
    """Also built as a broken files campaign (one defect of each kind: variable, units, values,
    time, bytes, code in attributes); the others share their code path in ``read_rig`` and are
    checked in process only."""

    def write(self, path: Path) -> None:
        if self.writer is not None:
            self.writer(path)
        else:
            assert self.mutate is not None
            raw_write(self.mutate(valid_run(3)), path)


RIG_CASES: list[RigCase] = [
    RigCase(
        "missing-variable",
        "variable `torque` dropped",
        "missing variable 'torque'",
        mutate=lambda ds: ds.drop_vars("torque"),
    ),
    RigCase(
        "missing-attribute",
        "global attribute `friction_radius` dropped",
        "missing global attribute 'friction_radius'",
        mutate=_drop_attr("friction_radius"),
        workflow=False,
    ),
    RigCase(
        "wrong-units",
        "`speed` has units `m/s`",
        "variable 'speed' has units 'm/s', expected 'km/h'",
        mutate=_units("speed", "m/s"),
        workflow=False,
    ),
    RigCase(
        "missing-units",
        "`acc_normal` has no `units`",
        "variable 'acc_normal' has no 'units' attribute",
        mutate=_units("acc_normal", None),
        workflow=False,
    ),
    RigCase(
        "nan",
        "one NaN in `acc_tangential`",
        "variable 'acc_tangential' contains 1 NaN and 0 Inf",
        mutate=_value("acc_tangential", 10, np.nan),
    ),
    RigCase(
        "inf",
        "one Inf in `sound_pressure`",
        "variable 'sound_pressure' contains 0 NaN and 1 Inf",
        mutate=_value("sound_pressure", 3, np.inf),
        workflow=False,
    ),
    RigCase(
        "time-not-increasing",
        "`time` repeats a sample",
        "coordinate 'time' is not strictly increasing",
        mutate=_time(_repeat_sample),
        workflow=False,
    ),
    RigCase(
        "time-not-uniform",
        "`time` has a half-sample gap",
        "coordinate 'time' is not uniformly sampled",
        mutate=_time(_gap),
        workflow=False,
    ),
    RigCase(
        "normal-force-zero",
        "`normal_force` is 0 N at one sample",
        "variable 'normal_force' is not positive",
        mutate=_value("normal_force", 7, 0.0),
        workflow=False,
    ),
    RigCase(
        "normal-force-negative",
        "`normal_force` < 0 at the start",
        "variable 'normal_force' is not positive",
        mutate=_value("normal_force", slice(0, 5), -1.0),
        workflow=False,
    ),
    RigCase(
        "truncated",
        "valid file cut to a third of its bytes",
        "not a readable NetCDF4 file (truncated or wrong format)",
        writer=_truncated,
    ),
    RigCase(
        "not-netcdf",
        "a CSV text file named `.nc`",
        "not a readable NetCDF4 file (truncated or wrong format)",
        writer=_text,
        workflow=False,
    ),
    RigCase(
        "empty-file",
        "a 0-byte `.nc` file",
        "not a readable NetCDF4 file (truncated or wrong format)",
        writer=_empty,
        workflow=False,
    ),
    RigCase(
        "pickle",
        "a Python pickle named `.nc` (never unpickled)",
        "not a readable NetCDF4 file (truncated or wrong format)",
        writer=_pickle,
        workflow=False,
    ),
    RigCase(
        "wrong-format",
        "`format = brakefiv-rig/2`",
        "global attribute 'format' is 'brakefiv-rig/2', expected 'brakefiv-rig/1'",
        mutate=_attr("format", "brakefiv-rig/2"),
        workflow=False,
    ),
    RigCase(
        "bad-test-mode",
        "`test_mode = coast`",
        "global attribute 'test_mode' is 'coast'",
        mutate=_attr("test_mode", "coast"),
        workflow=False,
    ),
    RigCase(
        "run-zero",
        "`run = 0`",
        "global attribute 'run' must be an integer >= 1",
        mutate=_attr("run", np.int32(0)),
        workflow=False,
    ),
    RigCase(
        "pads-fractional",
        "`pads = 1.5`",
        "global attribute 'pads' must be an integer >= 1",
        mutate=_attr("pads", 1.5),
        workflow=False,
    ),
    RigCase(
        "radius-negative",
        "`wheel_radius = -0.46`",
        "global attribute 'wheel_radius' must be > 0",
        mutate=_attr("wheel_radius", -0.46),
        workflow=False,
    ),
    RigCase(
        "number-as-string",
        '`nominal_speed = "30"` (a string where a number is expected)',
        "global attribute 'nominal_speed' must be a number, got '30'",
        mutate=_attr("nominal_speed", "30"),
        workflow=False,
    ),
    RigCase(
        "run-path",
        '`run = "../../x"` (a path in an attribute)',
        "global attribute 'run' must be a number, got '../../x'",
        mutate=_attr("run", "../../x"),
        workflow=False,
    ),
    RigCase(
        "run-code",
        "`run` holds Python code (never evaluated)",
        "global attribute 'run' must be a number, got \"__import__(",
        mutate=_attr("run", CODE),
    ),
    RigCase(
        "string-variable",
        "`torque` stored as strings",
        "variable 'torque' has non-numeric dtype",
        mutate=_strings,
        workflow=False,
    ),
]


# ---------------------------------------------------------------- campaign-level defects
def write_valid_runs(directory: Path, runs: tuple[int, ...] = (1, 2)) -> None:
    """Write valid runs ``run<r>.nc`` into ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    for r in runs:
        rf.write_rig(valid_run(r), directory / f"run{r}.nc")


def _radius(root: Path) -> None:
    write_valid_runs(root)
    rf.write_rig(valid_run(3, friction_radius=0.2), root / "run3.nc")


def _duplicate(root: Path) -> None:
    write_valid_runs(root)
    rf.write_rig(valid_run(2), root / "sub" / "again2.nc")


def _escape(root: Path) -> None:
    write_valid_runs(root)
    outside = root.parent / "_outside" / "escape"
    rf.write_rig(valid_run(3), outside / "run3.nc")
    os.symlink(outside / "run3.nc", root / "run3.nc")


def _missing(root: Path) -> None:
    shutil.rmtree(root, ignore_errors=True)


def _empty_dir(root: Path) -> None:
    root.mkdir(parents=True, exist_ok=True)
    (root / "notes.txt").write_text("no rig runs here\n")


@dataclass(frozen=True)
class CampaignCase:
    name: str
    description: str
    fragment: str
    error: str
    make: Callable[[Path], None]
    has_condition: bool = True
    workflow: bool = True
    """Also built through the workflow matrix (else ``check_campaign`` in process only)."""


CAMPAIGN_CASES: list[CampaignCase] = [
    CampaignCase(
        "missing-path",
        "campaign `path` does not exist",
        "does not exist",
        "CampaignError",
        _missing,
        has_condition=False,
    ),
    CampaignCase(
        "empty",
        "directory holds no `*.nc`",
        "holds no rig runs (*.nc)",
        "CampaignError",
        _empty_dir,
        has_condition=False,
        workflow=False,
    ),
    CampaignCase(
        "friction-radius",
        "`run3.nc` has `friction_radius = 0.2`, the others 0.13",
        "runs disagree in 'friction_radius'",
        "CampaignError",
        _radius,
    ),
    CampaignCase(
        "duplicate-run",
        "two files carry `run = 2`",
        "has duplicate run numbers [2]",
        "CampaignError",
        _duplicate,
        workflow=False,
    ),
    CampaignCase(
        "symlink-escape",
        "`run3.nc` is a symlink to a file outside the directory",
        "resolves outside the campaign directory",
        "RigFormatError",
        _escape,
    ),
]


# ---------------------------------------------------------------- valid format, unusable content
@dataclass(frozen=True)
class AnalysisCase:
    """A files campaign whose files pass the format but whose ``run3.nc`` (or the set of
    runs) cannot be analysed: the preprocessing step named by ``rule`` fails, and with it
    the condition's job."""

    name: str
    description: str
    fragment: str
    error: str
    rule: str
    """The step of the condition job: ``preprocess_run`` (fails on run3) or
    ``preprocess_condition`` (the aggregation of the runs)."""
    run3: Callable[[], xr.Dataset]
    accept: dict[str, str] | None = None
    """Plausibility checks the campaign accepts (else ``rig_index`` stops it first)."""


ANALYSIS_CASES: list[AnalysisCase] = [
    AnalysisCase(
        "no-brake-onset",
        "`normal_force` stays at 100 N, below 0.5 x `nominal_normal_force` (the campaign accepts "
        "`normal_force_nominal`; else `rig_index` stops it first)",
        "variable 'normal_force' never reaches the brake-onset threshold",
        "RigFormatError",
        "preprocess_run",
        lambda: valid_run(3, force=100.0),
        accept={"normal_force_nominal": "the test of a clamp-force drop-out"},
    ),
    AnalysisCase(
        "too-short",
        "a 0.15 s record, shorter than the 0.2 s onset transient",
        "no sample left to analyse after the brake onset",
        "RigFormatError",
        "preprocess_run",
        lambda: valid_run(3, n=int(0.15 * FS)),
    ),
    AnalysisCase(
        "sample-rate",
        "`run3.nc` sampled at 1 kHz, the others at 2 kHz",
        "runs of one condition differ in sampling rate",
        "CampaignError",
        "preprocess_condition",
        lambda: valid_run(3, fs=FS / 2, n=N // 2),
    ),
]


def campaign_name(kind: str, name: str) -> str:
    """Campaign name (a valid wildcard) of a matrix case."""
    return f"{kind}_{name}".replace("-", "_")


# ---------------------------------------------------------------- CSV defects
@dataclass(frozen=True)
class CsvCase:
    name: str
    description: str
    text: str | bytes
    fragment: str
    error: str = "InputDataError"

    def write(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(self.text, bytes):
            path.write_bytes(self.text)
        else:
            path.write_text(self.text)


def _rows(rows: list[tuple[object, ...]]) -> str:
    return "".join(",".join(str(x) for x in r) + "\n" for r in rows)


_GOOD = [(0.1 * i, 0.4 + 0.01 * i) for i in range(1, 7)]

CSV_CASES: list[CsvCase] = [
    CsvCase(
        "missing-velocity", "no `velocity` column", "speed,mu\n" + _rows(_GOOD), "missing column 'velocity'"
    ),
    CsvCase(
        "missing-mu",
        "neither `mu` nor `friction_force`",
        "velocity,torque\n" + _rows(_GOOD),
        "missing column 'mu' or 'friction_force'",
    ),
    CsvCase(
        "nan",
        "`nan` in column `mu`, line 3",
        "velocity,mu\n" + _rows([_GOOD[0], (0.2, "nan"), *_GOOD[2:]]),
        "line 3, column 'mu': NaN",
    ),
    CsvCase(
        "inf",
        "`inf` in column `velocity`, line 4",
        "velocity,mu\n" + _rows([*_GOOD[:2], ("inf", 0.4), *_GOOD[3:]]),
        "line 4, column 'velocity': infinite",
    ),
    CsvCase(
        "non-numeric",
        "`fast` in column `velocity`, line 2",
        "velocity,mu\n" + _rows([("fast", 0.4), *_GOOD[1:]]),
        "line 2, column 'velocity': non-numeric value 'fast'",
    ),
    CsvCase(
        "empty-cell",
        "empty `mu` cell, line 5",
        "velocity,mu\n" + _rows([*_GOOD[:3], (0.4, ""), *_GOOD[4:]]),
        "line 5, column 'mu': missing value",
    ),
    CsvCase(
        "too-few-points",
        "3 rows for the 4 Stribeck parameters",
        "velocity,mu\n" + _rows(_GOOD[:3]),
        "3 data rows are fewer than the 4 parameters of stribeck",
    ),
    CsvCase(
        "ragged-row",
        "line 2 has 3 fields",
        "velocity,mu\n" + _rows([(0.1, 0.4, 7), *_GOOD[1:]]),
        "line 2 has 3 fields, the header has 2",
    ),
    CsvCase(
        "code-cell",
        "a Python expression in column `mu` (never evaluated)",
        "velocity,mu\n" + _rows([(0.1, CODE.replace(",", ";")), *_GOOD[1:]]),
        "line 2, column 'mu': non-numeric value \"__import__(",
    ),
    CsvCase(
        "formula-cell",
        "a spreadsheet formula `=1+1` in column `mu`",
        "velocity,mu\n" + _rows([(0.1, "=1+1"), *_GOOD[1:]]),
        "line 2, column 'mu': non-numeric value '=1+1'",
    ),
    CsvCase("empty", "0-byte file", "", "empty file, expected a header line"),
    CsvCase(
        "not-utf8",
        "binary (non-UTF-8) bytes, e.g. a spreadsheet file renamed `.csv`",
        b"velocity,mu\n0.1,0.4\xff\xfe\n",
        "not a UTF-8 text file (byte 19",
    ),
]


# ---------------------------------------------------------------- message normalisation
def normalise(message: str, roots: dict[str, str]) -> str:
    """Replace temporary directories by placeholders and drop the netCDF library's
    detail (which varies between library versions) from a message, for the docs."""
    for path, label in sorted(roots.items(), key=lambda kv: -len(kv[0])):
        message = message.replace(path, label)
    message = re.sub(r"\(truncated or wrong format\): .*", "(truncated or wrong format): ...", message)
    return message.replace("|", "\\|").replace("\n", " ")


# ---------------------------------------------------------------- physical plausibility (issue 20)
STOP_SPEED = 70.0
"""Nominal speed of the hand-made stops [km/h]."""


def stop_run(
    run: int = 1,
    fs: float = FS,
    n: int = 2 * N,
    start: float = STOP_SPEED,
    end: float = 0.5,
    nominal: float = STOP_SPEED,
) -> xr.Dataset:
    """A 2 s stop from ``start`` to ``end`` km/h (nominal ``nominal``) that passes every
    plausibility check with the settings of ``tests/config/test.yaml``."""
    ds = valid_run(run, fs=fs, n=n)
    ds["speed"] = ("time", np.linspace(start, end, n), {"units": "km/h"})
    ds.attrs.update(test_mode="stop", nominal_speed=nominal)
    return ds


def _campaign(*runs: xr.Dataset) -> Callable[[Path], None]:
    def make(root: Path) -> None:
        for i, ds in enumerate(runs, 1):
            rf.write_rig(ds, root / f"run{i}.nc")

    return make


def _runs3(
    third: Callable[[], xr.Dataset], base: Callable[[int], xr.Dataset] = valid_run
) -> Callable[[Path], None]:
    """Two valid runs and a third made by ``third`` (``run3.nc``)."""

    def make(root: Path) -> None:
        _campaign(base(1), base(2), third())(root)

    return make


def _scaled(ds: xr.Dataset, name: str, factor: float) -> xr.Dataset:
    ds[name] = ("time", ds[name].values * factor, ds[name].attrs)
    return ds


def _with_attrs(ds: xr.Dataset, **attrs: object) -> xr.Dataset:
    ds.attrs.update(attrs)
    return ds


def _with_time(ds: xr.Dataset, t: np.ndarray) -> xr.Dataset:
    return ds.assign_coords(time=("time", t, {"units": "s"}))


def _copy_of_run1(root: Path) -> None:
    _campaign(valid_run(1), valid_run(2))(root)
    ds = valid_run(1)
    ds.attrs["run"] = np.int32(3)
    rf.write_rig(ds, root / "copy" / "run3.nc")


def _all_reversed(root: Path) -> None:
    _campaign(*(_scaled(valid_run(r), "torque", -1.0) for r in (1, 2, 3)))(root)


def _measured_temperatures(root: Path) -> None:
    _campaign(
        *(_with_attrs(valid_run(r), ambient_temperature=t) for r, t in ((1, 19.96), (2, 20.02), (3, 20.04)))
    )(root)


def _second_stop_speed(root: Path) -> None:
    _campaign(stop_run(1), stop_run(2), stop_run(3, start=50.0, nominal=50.0))(root)


def _temperature_chain(root: Path) -> None:
    temps = (18.5, 19.4, 20.3, 21.2)
    _campaign(*(_with_attrs(valid_run(r), ambient_temperature=t) for r, t in enumerate(temps, 1)))(root)


def _symlink_loop(root: Path) -> None:
    write_valid_runs(root)
    os.symlink("loop.nc", root / "loop.nc")


def _dangling(root: Path) -> None:
    write_valid_runs(root)
    os.symlink(root / "nowhere" / "gone.nc", root / "gone.nc")


def _braces(root: Path) -> None:
    write_valid_runs(root)
    rf.write_rig(valid_run(3), root / "run{x}.nc")


def _float32_time(root: Path) -> None:
    for r in (1, 2):  # written raw: the old code's write_rig refused these valid axes
        t = (np.arange(4 * N) / FS + 7.0).astype(np.float32)
        raw_write(_with_time(valid_run(r, n=4 * N), t), root / f"run{r}.nc")


def _epoch_time(root: Path) -> None:
    for r in (1, 2):
        ds = valid_run(r, fs=10 * FS, n=4 * N)  # 20 kHz: intervals of 50 us on a 1.7e9 s axis
        raw_write(_with_time(ds, 1.7e9 + np.arange(4 * N) / (10 * FS)), root / f"run{r}.nc")


@dataclass(frozen=True)
class PlausibilityCase:
    """A files campaign (``make`` writes its directory) checked by the ``rig_index`` job
    (:func:`brakefiv.preprocess.plausibility.accept_campaign`).

    ``error`` is the named error class (``""``: accepted) and ``check`` the catalogue code;
    ``before`` is what the code of the base commit bf680a1 did with the same input
    (``silent``, ``named``, ``named (wrong cause)`` or ``crash``), with ``before_detail``
    saying where (measured with ``tests/reliability_before.py``; the downstream symptom of a
    silently accepted input is the one measured in issue 20).
    """

    name: str
    description: str
    make: Callable[[Path], None]
    error: str
    check: str
    fragment: str
    before: str
    before_detail: str
    accept: dict[str, str] | None = None
    workflow: bool = False
    """Also built through snakemake in the workflow matrix (rig_index of its campaign)."""
    condition: str = f"T{TEMP:g}/{MODE}_v{SPEED:g}"
    """The one condition an accepted campaign (``error`` empty) is grouped into."""
    issue: int = 20
    """The issue that added the case (20: base commit bf680a1; 30: base commit 738376d)."""


PLAUSIBILITY_CASES: list[PlausibilityCase] = [
    PlausibilityCase(
        "speed-m-s-as-km-h",
        "a stop's `speed` in m/s under the label `km/h` (19.4 against `nominal_speed` 70)",
        _runs3(lambda: _scaled(stop_run(3), "speed", 1 / 3.6), stop_run),
        "ImplausibleDataError",
        "speed_units",
        "variable 'speed' at the brake onset: expected 70 km/h +- 10 % (nominal_speed), found 18.96 km/h; "
        "m/s written as km/h?",
        "silent",
        "accepted; alpha 4.5 x too large, identifiability green, R2 98 %",
        workflow=True,
    ),
    PlausibilityCase(
        "torque-reversed-one",
        "`torque` sign reversed in one of three runs",
        _runs3(lambda: _scaled(valid_run(3), "torque", -1.0)),
        "ImplausibleDataError",
        "torque_sign",
        "variable 'torque' (median mu over the analysed samples): expected mu > 0, found -0.4476",
        "silent",
        "accepted; mu of the condition averaged towards 0",
    ),
    PlausibilityCase(
        "torque-reversed-all",
        "`torque` sign reversed in every run",
        _all_reversed,
        "ImplausibleDataError",
        "torque_sign",
        "expected mu > 0, found -0.4476",
        "silent",
        "accepted; negative mu identified",
    ),
    PlausibilityCase(
        "torque-sign-mixed-accepted",
        "one reversed run, `torque_sign` accepted (a reversed sensor convention)",
        _runs3(lambda: _scaled(valid_run(3), "torque", -1.0)),
        "ImplausibleCampaignError",
        "torque_sign_mixed",
        "median torque: expected one sign in every run, found 2 positive and 1 negative runs",
        "silent",
        "accepted (no override existed)",
        accept={"torque_sign": "the rig's torque cell counts braking torque negative"},
    ),
    PlausibilityCase(
        "force-kN-as-N",
        "`normal_force` in kN under the label `N` (0.5 against `nominal_normal_force` 500)",
        _runs3(lambda: _scaled(valid_run(3), "normal_force", 1e-3)),
        "ImplausibleDataError",
        "normal_force_units",
        "variable 'normal_force' (median): expected 500 N +- 25 % (nominal_normal_force), found 0.5 N; "
        "kN written as N?",
        "named (wrong cause)",
        "preprocess_run: 'never reaches the brake-onset threshold'",
    ),
    PlausibilityCase(
        "force-and-nominal-kN",
        "`normal_force` and `nominal_normal_force` both in kN (mu x 1000)",
        _runs3(lambda: _with_attrs(_scaled(valid_run(3), "normal_force", 1e-3), nominal_normal_force=0.5)),
        "ImplausibleDataError",
        "mu_range",
        "expected 0 < mu < 2 (at most 1 % outside), found median 447.6",
        "silent",
        "accepted; mu x 1000",
    ),
    PlausibilityCase(
        "force-off-nominal",
        "clamp force 300 N against `nominal_normal_force` 500 N",
        _runs3(lambda: valid_run(3, force=300.0)),
        "ImplausibleDataError",
        "normal_force_nominal",
        "expected 500 N +- 25 % (nominal_normal_force), found 300 N",
        "silent",
        "accepted",
    ),
    PlausibilityCase(
        "no-brake-onset",
        "`normal_force` stays at 100 N, below 0.5 x `nominal_normal_force` 500 N",
        _runs3(lambda: valid_run(3, force=100.0)),
        "ImplausibleDataError",
        "normal_force_nominal",
        "expected 500 N +- 25 % (nominal_normal_force), found 100 N",
        "named",
        "preprocess_run: 'never reaches the brake-onset threshold' (still raised there if accepted)",
    ),
    PlausibilityCase(
        "radii-in-mm",
        "`friction_radius` 130 and `wheel_radius` 460 (mm under the label m)",
        _campaign(*(_with_attrs(valid_run(r), friction_radius=130.0, wheel_radius=460.0) for r in (1, 2))),
        "ImplausibleDataError",
        "radius_units",
        "global attribute 'friction_radius': expected 0.02 to 1 m, found 130; mm written as m? (0.13 m)",
        "silent",
        "accepted; mu / 1000, vibration level nan, no 'unexplained' finding",
    ),
    PlausibilityCase(
        "wheel-radius-range",
        "`wheel_radius` 5 m",
        _campaign(*(_with_attrs(valid_run(r), wheel_radius=5.0) for r in (1, 2))),
        "ImplausibleDataError",
        "radius_range",
        "global attribute 'wheel_radius': expected 0.1 to 1.5 m, found 5",
        "silent",
        "accepted",
    ),
    PlausibilityCase(
        "time-ms-as-s",
        "`time` in ms under the label `s` (2 kHz record read as 2 Hz)",
        _runs3(lambda: _with_time(valid_run(3), np.arange(N) / FS * 1000.0)),
        "ImplausibleDataError",
        "time_units",
        "coordinate 'time' (sampling rate): expected 500 to 1e+06 Hz, found 2 Hz; time in ms written as s?",
        "named (wrong cause)",
        "preprocess_condition: 'runs of one condition differ in sampling rate' (alone: RMS 0, "
        "ZeroDivisionError in simulate/stage.py)",
    ),
    PlausibilityCase(
        "time-s-as-ms",
        "`time` in s scaled as if ms (2 kHz record read as 2 MHz)",
        _runs3(lambda: _with_time(valid_run(3), np.arange(N) / FS / 1000.0)),
        "ImplausibleDataError",
        "time_units",
        "found 2e+06 Hz; time in s written as ms?",
        "named (wrong cause)",
        "preprocess_run: 'no sample left to analyse after the brake onset'",
    ),
    PlausibilityCase(
        "sample-rate-range",
        "a record at 0.1 Hz",
        _campaign(*(_with_time(valid_run(r), np.arange(N) * 10.0) for r in (1, 2))),
        "ImplausibleDataError",
        "sample_rate",
        "coordinate 'time' (sampling rate): expected 500 to 1e+06 Hz, found 0.1 Hz",
        "named (wrong cause)",
        "preprocess_run: 'analysed part of the run holds no complete RMS window'",
    ),
    PlausibilityCase(
        "dead-accelerometer",
        "`acc_tangential` all zero (dead sensor)",
        _runs3(lambda: _scaled(valid_run(3), "acc_tangential", 0.0)),
        "ImplausibleDataError",
        "channel_dead",
        "variable 'acc_tangential': expected a live signal, found all samples 0",
        "crash",
        "accepted by rig_index and preprocessing; ZeroDivisionError downstream",
    ),
    PlausibilityCase(
        "constant-microphone",
        "`sound_pressure` constant 0.2 Pa",
        _runs3(
            lambda: _scaled(valid_run(3), "sound_pressure", 0.0).assign(
                sound_pressure=("time", np.full(N, 0.2), {"units": "Pa"})
            )
        ),
        "ImplausibleDataError",
        "channel_dead",
        "variable 'sound_pressure': expected a live signal, found constant 0.2",
        "silent",
        "accepted; RMS 0",
    ),
    PlausibilityCase(
        "kelvin",
        "`ambient_temperature` 293.15 (kelvin)",
        _campaign(*(_with_attrs(valid_run(r), ambient_temperature=293.15) for r in (1, 2))),
        "ImplausibleDataError",
        "temperature_units",
        "global attribute 'ambient_temperature': expected -60 to 80 degC, found 293.15; kelvin written as",
        "silent",
        "accepted as a condition at 293.15 degC",
    ),
    PlausibilityCase(
        "kelvin-accepted",
        "`ambient_temperature` 293.15",
        _campaign(*(_with_attrs(valid_run(r), ambient_temperature=293.15) for r in (1, 2))),
        "",
        "temperature_units",
        "accepted with a warning in index.json: temperature_units",
        "silent",
        "accepted, no warning",
        accept={"temperature_units": "the chamber of this test really ran at 293 degC"},
        condition=f"T293/{MODE}_v{SPEED:g}",
        workflow=True,
    ),
    PlausibilityCase(
        "ambient-range",
        "`ambient_temperature` 150 degC",
        _campaign(*(_with_attrs(valid_run(r), ambient_temperature=150.0) for r in (1, 2))),
        "ImplausibleDataError",
        "ambient_temperature",
        "global attribute 'ambient_temperature': expected -60 to 80 degC, found 150",
        "silent",
        "accepted",
    ),
    PlausibilityCase(
        "duplicate-content",
        "`run1.nc` copied as `copy/run3.nc` with `run = 3`",
        _copy_of_run1,
        "ImplausibleCampaignError",
        "duplicate_content",
        "hold the same samples (expected one file per run, found a copy; remove one)",
        "silent",
        "accepted; the run counted twice",
    ),
    PlausibilityCase(
        "drag-labelled-stop",
        "a drag at 70 km/h with `test_mode = stop`, beside two stops",
        _runs3(
            lambda: _with_attrs(
                valid_run(3).assign(speed=("time", 70.0 + 0.02 * np.sin(np.arange(N)), {"units": "km/h"})),
                test_mode="stop",
                nominal_speed=70.0,
            ),
            stop_run,
        ),
        "ImplausibleDataError",
        "test_mode",
        "global attribute 'test_mode' = 'stop': expected speed decelerating to < 7 km/h, found 70 km/h "
        "at the end of the record (a drag)",
        "silent",
        "accepted; used as a fourth stop",
    ),
    PlausibilityCase(
        "stop-labelled-drag",
        "a stop from 30 km/h with `test_mode = drag`",
        _runs3(lambda: _with_attrs(stop_run(3, start=30.0, nominal=30.0), test_mode="drag")),
        "ImplausibleDataError",
        "test_mode",
        "global attribute 'test_mode' = 'drag': expected speed held at 30 km/h +- 10 % (nominal_speed)",
        "silent",
        "accepted as a drag",
    ),
    PlausibilityCase(
        "stop-start-off-nominal",
        "a stop starting at 50 km/h with `nominal_speed` 70",
        _runs3(lambda: stop_run(3, start=50.0), stop_run),
        "ImplausibleDataError",
        "stop_speed",
        "variable 'speed' at the brake onset: expected 70 km/h +- 10 % (nominal_speed), found 48.77",
        "silent",
        "accepted",
    ),
    PlausibilityCase(
        "stop-not-at-rest",
        "a stop from 70 ending at 40 km/h",
        _runs3(lambda: stop_run(3, end=40.0), stop_run),
        "ImplausibleDataError",
        "stop_speed",
        "variable 'speed' at the end of the record: expected < 7 km/h",
        "silent",
        "accepted",
    ),
    PlausibilityCase(
        "drag-off-nominal",
        "a drag at 20 km/h with `nominal_speed` 30",
        _runs3(lambda: _scaled(valid_run(3), "speed", 2 / 3)),
        "ImplausibleDataError",
        "drag_speed",
        "variable 'speed' (median from the brake onset): expected 30 km/h +- 10 % (nominal_speed), found 20",
        "silent",
        "accepted",
    ),
    PlausibilityCase(
        "mu-out-of-range",
        "`torque` 5 x too large (mu 2.25)",
        _runs3(lambda: _scaled(valid_run(3), "torque", 5.0)),
        "ImplausibleDataError",
        "mu_range",
        "found median 2.238",
        "silent",
        "accepted",
    ),
    # ------------------------------------------------ conditions from tolerant grouping
    PlausibilityCase(
        "measured-temperatures",
        "chamber temperatures 19.96 / 20.02 / 20.04 degC",
        _measured_temperatures,
        "",
        "",
        "one condition T20 with 3 runs",
        "named (wrong cause)",
        "three conditions of one run each, then an InputDataError downstream",
        workflow=True,
    ),
    PlausibilityCase(
        "temperature-chain",
        "temperatures 18.5 / 19.4 / 20.3 / 21.2 degC (steps of 0.9 K chain over 2.7 K)",
        _temperature_chain,
        "CampaignError",
        "",
        "measured ambient temperatures 18.5 ... 21.2 degC chain into one group wider than 2 x "
        "preprocess.temperature_tolerance (1 K)",
        "silent",
        "four conditions of one run each",
    ),
    PlausibilityCase(
        "second-stop-speed",
        "stops at 70 and at 50 km/h at one temperature",
        _second_stop_speed,
        "CampaignError",
        "",
        "T=20 degC holds stops at 2 nominal speeds (50 km/h (e.g. ",
        "silent",
        "the stops at one speed dropped from identification without a word",
    ),
    # ------------------------------------------------ one bad entry stops only its campaign
    PlausibilityCase(
        "symlink-loop",
        "`loop.nc -> loop.nc` beside two valid runs",
        _symlink_loop,
        "RigFormatError",
        "",
        "loop.nc: is a symlink loop",
        "crash",
        "RuntimeError at parse time (common.smk): every target of every campaign failed",
        workflow=True,
    ),
    PlausibilityCase(
        "dangling-symlink",
        "`gone.nc` a symlink to a missing file",
        _dangling,
        "RigFormatError",
        "",
        "gone.nc: is a dangling symlink (its target does not exist)",
        "crash",
        "MissingInputException of rig_index while building the DAG: every campaign's default target failed",
        workflow=True,
    ),
    PlausibilityCase(
        "braces-in-name",
        "a valid run named `run{x}.nc`",
        _braces,
        "RigFormatError",
        "",
        "file name contains '{' or '}'",
        "crash",
        "WildcardError of rig_index while building the DAG: the default target of every campaign failed",
        workflow=True,
    ),
    # ------------------------------------------------ valid data accepted
    PlausibilityCase(
        "float32-time",
        "`time` stored as float32 from t = 7 s (interval resolved to ~0.5 %)",
        _float32_time,
        "",
        "",
        "accepted, sample rate 2000 Hz",
        "named (wrong cause)",
        "RigFormatError 'not uniformly sampled'",
    ),
    PlausibilityCase(
        "epoch-time",
        "`time` in s since 1970 (1.7e9 + t) at 20 kHz (interval resolved to ~1 %)",
        _epoch_time,
        "",
        "",
        "accepted, sample rate 20000 Hz",
        "named (wrong cause)",
        "RigFormatError 'not uniformly sampled'",
    ),
]
"""Cases of issue 20 at the ``rig_index`` stage, with their behaviour before and after."""


# ---------------------------------------------------------------- CLI safety and units (issue 30)
def _stop_rows(scale_v: float = 1.0, scale_mu: float = 1.0, units_row: str | None = "m/s,1") -> str:
    """A noisy eq. (1) stop from 6 m/s (60 rows), optionally scaled and without a units row."""
    rng = np.random.default_rng(30)
    v = np.linspace(6.0, 0.06, 60)
    mu = (0.4 + 0.5 * np.exp(-1.1 * v)) * np.tanh(15.6 * v) + rng.normal(0.0, 0.004, v.size)
    head = "velocity,mu\n" + (units_row + "\n" if units_row else "")
    return head + "".join(f"{a * scale_v:.9g},{b * scale_mu:.9g}\n" for a, b in zip(v, mu, strict=True))


@dataclass(frozen=True)
class CliCase:
    """A CLI run of ``python -m brakefiv identify`` with a defect of its arguments or input.

    ``args(csv, out)`` gives the arguments after ``identify`` (``csv``: the written input,
    ``out``: a result path in a fresh directory); ``error`` the named error class (``None``: the
    run succeeds) and ``fragment`` a message fragment, or for a success a fragment of stderr;
    ``before`` what the same run did with the CLI of commit 738376d (measured, GA N = 10, T = 5).
    """

    name: str
    description: str
    text: str
    args: Callable[[Path, Path], list[str]]
    error: str | None
    fragment: str
    before: str

    def write(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.text)


CLI_CASES: list[CliCase] = [
    CliCase(
        "output-is-input",
        "`--output` names the input file",
        _stop_rows(),
        lambda c, o: ["--input", str(c), "--output", str(c)],
        "ConfigError",
        "is the input file",
        "exit 0: the input CSV is overwritten by the JSON",
    ),
    CliCase(
        "output-is-directory",
        "`--output` names a directory",
        _stop_rows(),
        lambda c, o: ["--input", str(c), "--output", str(o.parent)],
        "ConfigError",
        "is a directory; give the name of a file to write",
        "traceback (IsADirectoryError) after the whole fit",
    ),
    CliCase(
        "plot-unwritable",
        "`--plot` under a path that is a file",
        _stop_rows(),
        lambda c, o: ["--input", str(c), "--output", str(o), "--plot", str(c) + "/fit.png"],
        "ConfigError",
        "is not a directory",
        "traceback (FileExistsError) after the whole fit, no JSON written",
    ),
    CliCase(
        "velocity-1e300",
        "every velocity x 1e300",
        _stop_rows(scale_v=1e300),
        lambda c, o: ["--input", str(c), "--output", str(o)],
        "InputDataError",
        "line 3, column 'velocity': value 6e+300 is beyond any physical magnitude",
        "traceback (ValueError)",
    ),
    CliCase(
        "mu-1e300",
        "every mu x 1e300",
        _stop_rows(scale_mu=1e300),
        lambda c, o: ["--input", str(c), "--output", str(o)],
        "InputDataError",
        "column 'mu': value",
        "traceback (ValueError)",
    ),
    CliCase(
        "negative-mu",
        "mu of the opposite sign (force on the moving body)",
        _stop_rows(scale_mu=-1.0),
        lambda c, o: ["--input", str(c), "--output", str(o)],
        "InputDataError",
        "the friction opposes the velocity's sign in 100 % of the rows",
        "exit 3: 'mu_k = 5.7e-12 on its lower bound 0', 'mu_s ... on its lower bound 0', R2 -2095 %; "
        "no hint about the sign",
    ),
    CliCase(
        "kmh-without-unit",
        "velocity in km/h (up to 21.6), no units row",
        _stop_rows(scale_v=3.6, units_row=None),
        lambda c, o: ["--input", str(c), "--output", str(o)],
        "InputDataError",
        "states no unit and reaches 21.6",
        "exit 0, passed: alpha 0.307 for 1.1 (km/h read as m/s; --max-speed 40 fires only above 40)",
    ),
    CliCase(
        "quoted-header",
        'a quoted header `"velocity","mu"`',
        _stop_rows().replace("velocity,mu\n", '"velocity","mu"\n', 1),
        lambda c, o: ["--input", str(c), "--output", str(o)],
        None,
        "verdict: stribeck",
        "InputDataError: missing column 'velocity'",
    ),
    CliCase(
        "rows-repeated-5x",
        "every data row written 5 times",
        "".join(
            line + "\n" if i < 2 else (line + "\n") * 5 for i, line in enumerate(_stop_rows().splitlines())
        ),
        lambda c, o: ["--input", str(c), "--output", str(o)],
        None,
        "every row appears 5 times: the file holds 60 distinct measurements, each is used once",
        "exit 0, passed: standard errors 2.30 x smaller than those of the 60 distinct rows",
    ),
]


# ---------------------------------------------------------------- channels and geometry (issue 30)
# Runs of tests/reliability_generators.py (a stick-slip drag of a one-degree-of-freedom pad and a
# squealing stop, both through a 16-bit converter model): physics of their own, not the virtual rig.
def _gen():
    import reliability_generators as gen

    return gen


@functools.cache
def _cached(kind: str, frozen: tuple[tuple[str, object], ...]) -> xr.Dataset:
    g = _gen()
    kw = {k: dict(v) if k == "full_scale" else v for k, v in frozen}
    return {"stick": g.stick_slip_drag, "squeal": g.squeal_stop}[kind](**kw)


def _frozen(kw: dict[str, object]) -> tuple[tuple[str, object], ...]:
    return tuple(sorted((k, tuple(sorted(v.items())) if isinstance(v, dict) else v) for k, v in kw.items()))


def stick(run: int = 1, **kw: object) -> xr.Dataset:
    """A stick-slip drag at 2 km/h, 0.8 s (a copy: callers may edit it)."""
    kw.setdefault("duration", 0.8)
    return _cached("stick", _frozen({"run": run, **kw})).copy(deep=True)


def squeal(run: int = 1, **kw: object) -> xr.Dataset:
    """A squealing stop from 70 km/h at 35 km/h per s (a copy)."""
    kw.setdefault("deceleration", 35.0)
    return _cached("squeal", _frozen({"run": run, **kw})).copy(deep=True)


def _edit(ds: xr.Dataset, name: str, fn: Callable[[np.ndarray], np.ndarray]) -> xr.Dataset:
    v = fn(np.asarray(ds[name].values, dtype=np.float64).copy())
    ds[name] = ("time", v.astype(ds[name].dtype), ds[name].attrs)
    return ds


def _three(make_run: Callable[[int], xr.Dataset], third: Callable[[], xr.Dataset] | None = None):
    def make(root: Path) -> None:
        runs = [make_run(1), make_run(2), third() if third is not None else make_run(3)]
        for i, ds in enumerate(runs, 1):
            rf.write_rig(ds, root / f"run{i}.nc")

    return make


def _lsb_toggle(v: np.ndarray) -> np.ndarray:
    step = 2 * 2000.0 / 2**16
    return np.random.default_rng(7).integers(-1, 2, v.size) * step


def _bit3_stuck(v: np.ndarray) -> np.ndarray:
    step = 2 * 2000.0 / 2**16
    return (np.round(v / step).astype(np.int64) & ~np.int64(8)) * step


def _middle_third_zero(v: np.ndarray) -> np.ndarray:
    v[v.size // 3 : 2 * v.size // 3] = 0.0
    return v


def _in_g(ds: xr.Dataset) -> xr.Dataset:
    for n in ("acc_tangential", "acc_normal"):
        _edit(ds, n, lambda v: v / 9.80665)
    return ds


def _level_db(v: np.ndarray) -> np.ndarray:
    """A sound pressure level trace [dB re 20 uPa] over 20 ms windows instead of the pressure."""
    ms = np.convolve(v * v, np.ones(400) / 400, mode="same")
    return 10 * np.log10(np.maximum(ms, 1e-12) / (20e-6) ** 2)


def _shifted_copy(root: Path) -> None:
    """run3 = run1 delayed by 0.1 s, its first 0.1 s taken from run2."""
    a, b = stick(1), stick(2)
    c = stick(1)
    k = 2000
    for n in (*rf.VARIABLES,):
        c[n] = ("time", np.concatenate([b[n].values[:k], a[n].values[:-k]]), a[n].attrs)
    c.attrs["run"] = np.int32(3)
    for i, ds in enumerate((a, b, c), 1):
        rf.write_rig(ds, root / f"run{i}.nc")


def _one_sample_copy(root: Path) -> None:
    """run3 = run1 with one sample of acc_tangential changed (a different sample digest)."""
    a, b = squeal(1), squeal(2)
    c = squeal(1)
    _edit(c, "acc_tangential", lambda v: np.where(np.arange(v.size) == 5000, v + 3.0, v))
    c.attrs["run"] = np.int32(3)
    for i, ds in enumerate((a, b, c), 1):
        rf.write_rig(ds, root / f"run{i}.nc")


def _float32_speed(root: Path) -> None:
    """Drags at 30.1 km/h; one file stores nominal_speed as float32 (30.100000381469727)."""
    for r in (1, 2, 3):
        ds = valid_run(r)
        ds["speed"] = ("time", np.full(N, 30.1), {"units": "km/h"})
        ds.attrs["nominal_speed"] = np.float32(30.1) if r == 2 else 30.1
        rf.write_rig(ds, root / f"run{r}.nc")


def _float32_stop_speed(root: Path) -> None:
    """Stops from 70.1 km/h; one file stores nominal_speed as float32 (70.0999984741211)."""
    for r in (1, 2, 3):
        ds = stop_run(r, start=70.1, nominal=70.1)
        ds.attrs["nominal_speed"] = np.float32(70.1) if r == 3 else 70.1
        rf.write_rig(ds, root / f"run{r}.nc")


def _two_loud_one_quiet(root: Path) -> None:
    _three(lambda r: squeal(r), lambda: squeal(3, amplitude=3.0))(root)


ISSUE30_CASES: list[PlausibilityCase] = [
    # ------------------------------------------------ valid data that must pass
    PlausibilityCase(
        "strong-stick-slip",
        "three drags at 2 km/h whose pad sticks and slips (torque 30-78 N m, acc +-500 m s-2, 16 bit)",
        _three(stick),
        "",
        "",
        "accepted",
        "accepted",
        "accepted",
        condition="T20/drag_v2",
        issue=30,
    ),
    PlausibilityCase(
        "loud-squeal",
        "three stops with an 800 m s-2 squeal (82 g) and 80 Pa at the microphone (132 dB), 16 bit",
        _three(lambda r: squeal(r, amplitude=800.0)),
        "",
        "",
        "accepted",
        "accepted",
        "accepted",
        condition="T20/stop_v70",
        issue=30,
    ),
    PlausibilityCase(
        "cold-high-mu",
        "three stops at -20 degC with mu from 0.62 (kinetic) to 0.84 (static)",
        _three(lambda r: squeal(r, ambient=-20.0, mu_k=0.62, mu_s=0.84, amplitude=20.0)),
        "",
        "",
        "accepted",
        "accepted",
        "accepted",
        condition="T-20/stop_v70",
        issue=30,
    ),
    PlausibilityCase(
        "one-contact-tribometer",
        "`pads = 1` with mu 0.42-0.84 (a pin on a disc: one contact)",
        _three(lambda r: squeal(r, pads=1, amplitude=20.0)),
        "",
        "",
        "accepted",
        "accepted",
        "accepted",
        condition="T20/stop_v70",
        issue=30,
    ),
    PlausibilityCase(
        "dc-accelerometer",
        "a DC-coupled tangential accelerometer that reads gravity, 9.81 m s-2",
        _three(lambda r: squeal(r, gravity=9.80665)),
        "",
        "",
        "accepted",
        "accepted",
        "accepted",
        condition="T20/stop_v70",
        issue=30,
    ),
    PlausibilityCase(
        "two-squealing-one-quiet",
        "two stops squeal at 300 m s-2, the third does not (3 m s-2): levels 40 dB apart",
        _two_loud_one_quiet,
        "",
        "",
        "accepted",
        "accepted",
        "accepted",
        condition="T20/stop_v70",
        issue=30,
    ),
    PlausibilityCase(
        "nominal-speed-float32",
        "drags at 30.1 km/h, one file storing `nominal_speed` as float32 (30.100000381469727)",
        _float32_speed,
        "",
        "",
        "one condition T20 drag 30.1 km/h",
        "silent",
        "two conditions, drag_v30.1 (2 runs) and drag_v30.100000381469727 (1 run)",
        condition="T20/drag_v30.1",
        issue=30,
    ),
    PlausibilityCase(
        "nominal-stop-speed-float32",
        "stops from 70.1 km/h, one file storing `nominal_speed` as float32 (70.0999984741211)",
        _float32_stop_speed,
        "",
        "",
        "one condition T20 stop 70.1 km/h",
        "named (wrong cause)",
        "CampaignError 'T=20 degC holds stops at 2 nominal speeds (70.1 km/h ..., 70.1 km/h ...)'",
        condition="T20/stop_v70.1",
        issue=30,
    ),
    # ------------------------------------------------ defects that must be named
    PlausibilityCase(
        "acc-clipped",
        "a squeal of 300 m s-2 recorded with a +-150 m s-2 converter on `acc_tangential`",
        _three(lambda r: squeal(r), lambda: squeal(3, full_scale={"acc_tangential": 150.0})),
        "ImplausibleDataError",
        "channel_saturated",
        "at its upper extreme 149.99",
        "silent",
        "accepted; the run's `acc_tangential` RMS 0.68 x",
        issue=30,
    ),
    PlausibilityCase(
        "acc-clipped-stick-slip",
        "stick-slip accelerations clipped at 60 % of their peaks",
        _three(stick, lambda: _edit(stick(3), "acc_tangential", lambda v: np.clip(v, -250.0, 250.0))),
        "ImplausibleDataError",
        "channel_saturated",
        "extreme 250, in",
        "silent",
        "accepted; the run's `acc_tangential` RMS 0.64 x",
        issue=30,
    ),
    PlausibilityCase(
        "acc-dropout",
        "`acc_normal` reads 0 for the middle third of a stop",
        _three(squeal, lambda: _edit(squeal(3), "acc_normal", _middle_third_zero)),
        "ImplausibleDataError",
        "channel_dropout",
        "held in 1 stretches, the longest",
        "silent",
        "accepted; the run's `acc_normal` RMS 0.62 x",
        issue=30,
    ),
    PlausibilityCase(
        "acc-stuck-lsb",
        "`acc_tangential` toggles between -1, 0 and +1 converter step",
        _three(squeal, lambda: _edit(squeal(3), "acc_tangential", _lsb_toggle)),
        "ImplausibleDataError",
        "channel_stuck",
        "found 3 distinct values",
        "silent",
        "accepted; the run's `acc_tangential` RMS 0.0005 x (converter steps)",
        issue=30,
    ),
    PlausibilityCase(
        "acc-stuck-bit",
        "bit 3 of the `acc_tangential` converter word stuck at 0",
        _three(squeal, lambda: _edit(squeal(3), "acc_tangential", _bit3_stuck)),
        "ImplausibleDataError",
        "channel_stuck",
        "bit 3 of the code",
        "silent",
        "accepted; RMS 1.00 x with half of the codes missing",
        issue=30,
    ),
    PlausibilityCase(
        "acc-in-g-dc",
        "DC-coupled accelerations stored in g (gravity reads 1)",
        _three(lambda r: _in_g(squeal(r, gravity=9.80665))),
        "ImplausibleDataError",
        "acc_units",
        "gravity read as 1: accelerations in g",
        "silent",
        "accepted; every acceleration RMS 0.102 x",
        issue=30,
    ),
    PlausibilityCase(
        "acc-in-g-one-run",
        "AC-coupled accelerations of one of three stops stored in g",
        _three(squeal, lambda: _in_g(squeal(3))),
        "ImplausibleCampaignError",
        "acc_units_mixed",
        "the median of the other 2 runs of its condition (1/g = 0.102",
        "silent",
        "accepted; the run's acceleration RMS 0.102 x",
        issue=30,
    ),
    PlausibilityCase(
        "sound-in-db",
        "`sound_pressure` of one stop holds its level in dB (20 ms windows), not the pressure",
        _three(squeal, lambda: _edit(squeal(3), "sound_pressure", _level_db)),
        "ImplausibleDataError",
        "sound_units",
        "a sound pressure level in dB, not the pressure in Pa?",
        "silent",
        "accepted; the run's sound RMS 0.095 x (dB fluctuations read as Pa)",
        issue=30,
    ),
    PlausibilityCase(
        "wheel-diameter",
        "`wheel_radius` 0.92 m: the 920 mm wheel's diameter",
        _three(lambda r: _with_attrs(squeal(r, amplitude=20.0), wheel_radius=0.92)),
        "ImplausibleDataError",
        "radius_diameter",
        "the diameter written as the radius? (0.46 m)",
        "silent",
        "accepted; sliding speed 0.5 x",
        issue=30,
    ),
    PlausibilityCase(
        "pads-one",
        "`pads = 1` for a disc clamped from both sides (mu 2 x)",
        _three(lambda r: _with_attrs(squeal(r, amplitude=20.0), pads=np.int32(1))),
        "ImplausibleDataError",
        "pads_count",
        "pads = 2? (median mu 0.4",
        "silent",
        "accepted; mu 2.0 x (median 0.83)",
        issue=30,
    ),
    PlausibilityCase(
        "near-duplicate-shifted",
        "`run3.nc` is `run1.nc` delayed by 0.1 s (other bytes, other samples digest)",
        _shifted_copy,
        "ImplausibleCampaignError",
        "near_duplicate",
        "share their sensor noise: at a lag of 2000 samples (+0.1 s",
        "silent",
        "accepted; one run counted twice",
        issue=30,
    ),
    PlausibilityCase(
        "near-duplicate-one-sample",
        "`run3.nc` is `run1.nc` with one sample changed",
        _one_sample_copy,
        "ImplausibleCampaignError",
        "near_duplicate",
        "share their sensor noise: at a lag of 0 samples",
        "silent",
        "accepted; one run counted twice",
        issue=30,
    ),
]
"""Cases of issue 30 (vibration and geometry channels) at the ``rig_index`` stage."""

PLAUSIBILITY_CASES += ISSUE30_CASES


# ---------------------------------------------------------------- files, builds, cluster (issue 30)
@dataclass(frozen=True)
class OtherCase:
    """A case of issue 30 outside the plausibility catalogue: its input, what the base commit
    738376d did (``before``) and what happens now (``after``: a text, or a function of a
    scratch directory that runs the case in process and returns the message), and the tests
    that check it (``tests``: test function names)."""

    name: str
    description: str
    before: str
    after: str | Callable[[Path], str]
    tests: tuple[str, ...]


def _listed(root: Path, entry: str, make: Callable[[Path], None]) -> str:
    rf.write_rig(valid_run(1), root / "run1.nc")
    make(root)
    index = rf.check_campaign(root)
    read = [Path(r["path"]).name for c in index["conditions"] for r in c["runs"]]
    skipped = {Path(s["path"]).name: s["reason"] for s in index["files"]["skipped"]}
    if entry in read:
        return f"read as a run ({len(read)} files read)"
    return f"skipped, listed in index.json `files.skipped` and the rig_index log: {skipped[entry]}"


def _error(fn: Callable[[], object], root: Path) -> str:
    from brakefiv.errors import BrakefivError

    try:
        fn()
    except BrakefivError as exc:
        return f"{type(exc).__name__}: {normalise(str(exc), {str(root): '<campaign>'})}"
    raise AssertionError("no error")


def _braces_dir(root: Path) -> str:
    rf.write_rig(valid_run(1), root / "run1.nc")
    rf.write_rig(valid_run(2), root / "day{2}" / "run2.nc")
    return _error(lambda: rf.check_campaign(root), root)


def _fill_value(root: Path) -> str:
    ds = valid_run(1)
    v = ds["acc_normal"].values.copy()
    v[17] = -999.0
    ds["acc_normal"] = ("time", v, ds["acc_normal"].attrs)
    root.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(root / "run1.nc", engine="netcdf4", encoding={"acc_normal": {"_FillValue": -999.0}})
    return _error(lambda: rf.read_rig(root / "run1.nc"), root)


OTHER_CASES: list[OtherCase] = [
    OtherCase(
        "upper-case-suffix",
        "a run named `RUN3.NC`",
        "silent: not listed, the run dropped",
        lambda root: _listed(root, "RUN3.NC", lambda r: rf.write_rig(valid_run(3), r / "RUN3.NC")),
        ("test_every_entry_is_read_or_skipped_with_its_reason",),
    ),
    OtherCase(
        "hidden-file",
        "a run named `.run3.nc`",
        "silent: not listed, the run dropped",
        lambda root: _listed(root, ".run3.nc", lambda r: rf.write_rig(valid_run(3), r / ".run3.nc")),
        ("test_every_entry_is_read_or_skipped_with_its_reason",),
    ),
    OtherCase(
        "other-file",
        "`notes.txt` in the campaign directory",
        "silent: not listed",
        lambda root: _listed(root, "notes.txt", lambda r: (r / "notes.txt").write_text("x")),
        ("test_every_entry_is_read_or_skipped_with_its_reason",),
    ),
    OtherCase(
        "braces-in-directory",
        "a run in the directory `day{2}`",
        "named (wrong cause): RigFormatError 'file name contains '{' or '}''",
        _braces_dir,
        ("test_braces_in_a_directory_name_are_named_as_the_directory",),
    ),
    OtherCase(
        "fill-value-sample",
        "`acc_normal` with `_FillValue = -999` and one sample of -999",
        "named (wrong cause): RigFormatError 'variable 'acc_normal' contains 1 NaN and 0 Inf values'",
        _fill_value,
        ("test_a_fill_value_equal_to_a_sample_is_named",),
    ),
    OtherCase(
        "permission-denied",
        "a run the build's user may not read (mode `--w-------`)",
        "named (wrong cause): RigFormatError 'not a readable NetCDF4 file (truncated or wrong format): "
        "[Errno 13] Permission denied'",
        "RigFormatError '<file>: cannot be read: permission denied (mode --w-------, owner uid <uid>; this "
        "process runs as uid <uid>)' (also for a subdirectory that cannot be listed: CampaignError)",
        ("test_permission_denied_is_named_not_a_wrong_format",),
    ),
    OtherCase(
        "file-size-limit",
        "`ulimit -f 256` (kB) and a NetCDF output of 1.6 MB",
        "crash: RuntimeError 'NetCDF: HDF error'",
        "OutputWriteError '<file>: cannot be written: it reached the file-size limit of this process (262144 "
        "bytes, `ulimit -f` = 256 KiB; ...)'; no output, no temporary",
        ("test_the_file_size_limit_is_a_named_error",),
    ),
    OtherCase(
        "full-disk",
        "a 128 kB file system and a NetCDF output of 1.6 MB",
        "crash: RuntimeError 'NetCDF: HDF error'",
        "OutputWriteError '<file>: cannot be written: no space left on the file system holding <dir> (<n> "
        "bytes free, <n> bytes written); ...'",
        ("test_a_full_file_system_is_a_named_error", "test_write_errors_are_named_only_for_space_and_size"),
    ),
    OtherCase(
        "older-mtime-copy",
        "a run replaced by a file of other content with an older modification time",
        "silent: 'Nothing to be done', the old run's results kept",
        "rig_index reruns (the entry's size and change time are its params), the condition reruns (the "
        "runs' content digests are its params); a build where nothing changed does nothing",
        ("test_a_replaced_or_removed_run_is_seen_by_its_content",),
    ),
    OtherCase(
        "removed-run",
        "the only run of a condition removed from the directory",
        "silent: the condition's file stays beside the new index",
        "rig_index removes the condition's file, runs directory and log, and names each in its log",
        ("test_a_replaced_or_removed_run_is_seen_by_its_content",),
    ),
    OtherCase(
        "second-build-temporaries",
        "a build of campaign B started while a build of campaign A writes (the issue's reproduction)",
        "crash: A failed with FileNotFoundError, its outputs removed (B's start removed every `.*.tmp*`)",
        "both succeed: a temporary names its writer (host, pid, start time); B keeps A's and says so",
        (
            "test_a_second_build_leaves_a_live_builds_temporaries_and_the_same_targets_are_locked",
            "test_only_the_temporaries_of_writers_that_are_gone_are_removed",
        ),
    ),
    OtherCase(
        "same-targets-after-another-build",
        "a build of A's targets while A runs, after a build of other targets ended",
        "silent: ran A's jobs a second time (Snakemake 9.27 removes all of .snakemake/locks when a build "
        "ends)",
        "Snakemake's LockException 'Directory cannot be locked' (a build removes only its own lock files)",
        ("test_a_second_build_leaves_a_live_builds_temporaries_and_the_same_targets_are_locked",),
    ),
    OtherCase(
        "cluster-config",
        "`--configfile tests/config/test.yaml --replace-workflow-config` through a cluster executor",
        "silent: each job parsed config/config.yaml under it (4 extra plausible-space readings); "
        "`make test-slurm` failed",
        "every job's config is its planner's (the --configfile files alone; digest logged by every job and "
        "compared by `make test-slurm`); a job whose config differs stops with ConfigError",
        (
            "test_a_job_in_its_own_snakemake_process_sees_the_planners_config",
            "test_a_job_whose_config_file_changed_after_planning_stops_with_a_named_error",
            "test_the_configfiles_alone_are_the_config",
        ),
    ),
]
"""Issue 30 outside the plausibility catalogue."""
