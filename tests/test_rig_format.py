"""The brakefiv-rig/1 format: every defect gives a named error naming file and variable."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from brakefiv.errors import CampaignError, RigFormatError
from brakefiv.rig import format as rf


def make_run(
    run: int = 1,
    temp: float = 20.0,
    mode: str = "stop",
    speed: float = 70.0,
    n: int = 200,
    fs: float = 1000.0,
    friction_radius: float = 0.13,
    disc_temperature: bool = False,
) -> xr.Dataset:
    """A small valid rig Dataset (not physical; for format tests only)."""
    t = np.arange(n) / fs
    rng = np.random.default_rng(run)
    data = {
        "speed": np.linspace(speed, 0.0, n),
        "normal_force": np.full(n, 500.0),
        "torque": 2 * 0.13 * 500 * 0.4 + rng.normal(0, 1, n),
        "acc_tangential": rng.normal(0, 1, n),
        "acc_normal": rng.normal(0, 1, n),
        "sound_pressure": rng.normal(0, 0.1, n),
    }
    units = dict(rf.VARIABLES)
    if disc_temperature:
        data["disc_temperature"] = temp + np.linspace(0, 5, n)
        units.update(rf.OPTIONAL_VARIABLES)
    ds = xr.Dataset(
        {k: ("time", v.astype(np.float32), {"units": units[k]}) for k, v in data.items()},
        coords={"time": ("time", t, {"units": "s"})},
        attrs={
            "format": rf.FORMAT,
            "ambient_temperature": float(temp),
            "test_mode": mode,
            "nominal_speed": float(speed),
            "nominal_normal_force": 500.0,
            "run": np.int32(run),
            "friction_radius": friction_radius,
            "wheel_radius": 0.46,
            "pads": np.int32(2),
        },
    )
    return ds


def raw_write(ds: xr.Dataset, path: Path) -> Path:
    """Write without validation (to produce defective files)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="netcdf4")
    return path


def test_roundtrip_and_bit_identical(tmp_path: Path) -> None:
    ds = make_run(disc_temperature=True)
    rf.write_rig(ds, tmp_path / "a.nc")
    rf.write_rig(ds, tmp_path / "b.nc")
    assert (tmp_path / "a.nc").read_bytes() == (tmp_path / "b.nc").read_bytes()
    back = rf.read_rig(tmp_path / "a.nc")
    for name in [*rf.VARIABLES, "disc_temperature"]:
        np.testing.assert_array_equal(back[name].values, ds[name].values)
        assert back[name].attrs["units"] == ds[name].attrs["units"]
    assert back.attrs["format"] == rf.FORMAT
    assert rf.parse_attributes(back.attrs)["run"] == 1
    assert "_FillValue" not in back["torque"].encoding or back["torque"].encoding["_FillValue"] is None
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc", "b.nc"]


def _drop_attr(name: str):
    def f(ds: xr.Dataset) -> xr.Dataset:
        del ds.attrs[name]
        return ds

    return f


def _set_attr(name: str, value: object):
    def f(ds: xr.Dataset) -> xr.Dataset:
        ds.attrs[name] = value
        return ds

    return f


def _set_values(name: str, index: int | slice, value: float):
    def f(ds: xr.Dataset) -> xr.Dataset:
        v = ds[name].values.copy()
        v[index] = value
        ds[name] = ("time", v, ds[name].attrs)
        return ds

    return f


def _set_units(name: str, units: str):
    def f(ds: xr.Dataset) -> xr.Dataset:
        ds[name].attrs["units"] = units
        return ds

    return f


def _set_time(values_fn):
    def f(ds: xr.Dataset) -> xr.Dataset:
        t = values_fn(ds.time.values.copy())
        return ds.assign_coords(time=("time", t, {"units": "s"}))

    return f


def _nonincreasing(t: np.ndarray) -> np.ndarray:
    t[50] = t[49]
    return t


def _decreasing(t: np.ndarray) -> np.ndarray:
    t[50], t[51] = t[51], t[50]
    return t


def _gap(t: np.ndarray) -> np.ndarray:
    t[100:] += 0.5 * (t[1] - t[0])
    return t


DEFECTS = {
    "missing variable": (lambda ds: ds.drop_vars("torque"), "'torque'"),
    "missing optional is fine but missing sound": (
        lambda ds: ds.drop_vars("sound_pressure"),
        "'sound_pressure'",
    ),
    "missing attribute": (_drop_attr("friction_radius"), "'friction_radius'"),
    "missing format": (_drop_attr("format"), "'format'"),
    "wrong units": (_set_units("speed", "m/s"), "'speed'"),
    "wrong units torque": (_set_units("torque", "Nm"), "'torque'"),
    "missing units": (lambda ds: ds.assign(acc_normal=("time", ds.acc_normal.values)), "'acc_normal'"),
    "wrong units optional": (
        lambda ds: ds.assign(disc_temperature=("time", ds.speed.values, {"units": "K"})),
        "'disc_temperature'",
    ),
    "NaN": (_set_values("acc_tangential", 10, np.nan), "'acc_tangential'"),
    "Inf": (_set_values("sound_pressure", 3, np.inf), "'sound_pressure'"),
    "NaN in optional": (
        lambda ds: ds.assign(disc_temperature=("time", np.full(ds.sizes["time"], np.nan), {"units": "degC"})),
        "'disc_temperature'",
    ),
    "time not increasing": (_set_time(_nonincreasing), "'time'"),
    "time decreasing": (_set_time(_decreasing), "'time'"),
    "time non-uniform": (_set_time(_gap), "'time'"),
    "time units": (lambda ds: ds.assign_coords(time=("time", ds.time.values, {"units": "ms"})), "'time'"),
    "zero normal force": (_set_values("normal_force", 7, 0.0), "'normal_force'"),
    "negative normal force": (_set_values("normal_force", slice(0, 5), -1.0), "'normal_force'"),
    "wrong format": (_set_attr("format", "brakefiv-rig/2"), "'format'"),
    "bad test_mode": (_set_attr("test_mode", "coast"), "'test_mode'"),
    "run zero": (_set_attr("run", np.int32(0)), "'run'"),
    "run fractional": (_set_attr("run", 1.5), "'run'"),
    "pads zero": (_set_attr("pads", np.int32(0)), "'pads'"),
    "negative radius": (_set_attr("wheel_radius", -0.46), "'wheel_radius'"),
    "speed as string": (_set_attr("nominal_speed", "70"), "'nominal_speed'"),
    "nan attribute": (_set_attr("ambient_temperature", np.nan), "'ambient_temperature'"),
    "2-D variable": (
        lambda ds: ds.assign(torque=(("time", "x"), np.ones((ds.sizes["time"], 2)), {"units": "N m"})),
        "'torque'",
    ),
}


@pytest.mark.parametrize("case", list(DEFECTS))
def test_defect_named_on_read(tmp_path: Path, case: str) -> None:
    mutate, token = DEFECTS[case]
    path = raw_write(mutate(make_run()), tmp_path / "bad.nc")
    with pytest.raises(RigFormatError) as err:
        rf.read_rig(path)
    msg = str(err.value)
    assert msg.startswith(str(path)), msg
    assert token in msg, msg
    assert err.value.path == str(path)


@pytest.mark.parametrize("case", list(DEFECTS))
def test_defect_write_leaves_nothing(tmp_path: Path, case: str) -> None:
    mutate, token = DEFECTS[case]
    with pytest.raises(RigFormatError, match=token):
        rf.write_rig(mutate(make_run()), tmp_path / "out" / "bad.nc")
    assert not list((tmp_path / "out").glob("*")) if (tmp_path / "out").exists() else True


def test_truncated_file(tmp_path: Path) -> None:
    rf.write_rig(make_run(n=2000), tmp_path / "ok.nc")
    data = (tmp_path / "ok.nc").read_bytes()
    bad = tmp_path / "truncated.nc"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(RigFormatError, match="truncated") as err:
        rf.read_rig(bad)
    assert str(bad) in str(err.value)


def test_not_netcdf_and_missing(tmp_path: Path) -> None:
    bad = tmp_path / "text.nc"
    bad.write_text("time,speed\n0,70\n")
    with pytest.raises(RigFormatError, match="not a readable NetCDF4"):
        rf.read_rig(bad)
    with pytest.raises(RigFormatError, match="does not exist"):
        rf.read_rig(tmp_path / "nope.nc")
    empty = tmp_path / "empty.nc"
    empty.write_bytes(b"")
    with pytest.raises(RigFormatError, match="not a readable"):
        rf.read_rig(empty)


def test_no_pickle_objects(tmp_path: Path) -> None:
    ds = make_run()
    ds["torque"] = ds["torque"].astype(str)
    ds["torque"].attrs["units"] = "N m"
    path = raw_write(ds, tmp_path / "strings.nc")
    with pytest.raises(RigFormatError, match="'torque'"):
        rf.read_rig(path)


def _campaign(root: Path) -> None:
    for temp in (20.0, -20.0):
        for run in (2, 1, 3):
            rf.write_rig(make_run(run=run, temp=temp), root / f"T{temp:g}" / f"stop_{run}.nc")
        for run in (1, 2):
            rf.write_rig(
                make_run(run=run, temp=temp, mode="drag", speed=8.0), root / "drags" / f"d{temp:g}_{run}.nc"
            )


def test_scan_directory_groups_and_sorts(tmp_path: Path) -> None:
    root = tmp_path / "camp"
    _campaign(root)
    (root / "junk.nc").write_text("not netcdf")
    raw_write(_set_attr("test_mode", "coast")(make_run()), root / "badmode.nc")
    outside = tmp_path / "outside.nc"
    rf.write_rig(make_run(run=9), outside)
    os.symlink(outside, root / "escape.nc")
    groups = rf.scan_directory(root)
    assert sorted(groups) == [
        (-20.0, "drag", 8.0),
        (-20.0, "stop", 70.0),
        (20.0, "drag", 8.0),
        (20.0, "stop", 70.0),
    ]
    stops = groups[(20.0, "stop", 70.0)]
    assert [Path(p).name for p in stops] == ["stop_1.nc", "stop_2.nc", "stop_3.nc"]
    assert all(p.startswith(str(root)) for p in stops)
    assert all(isinstance(k[0], float) and isinstance(k[2], float) for k in groups)
    assert rf.scan_directory(tmp_path / "missing") == {}


def test_check_campaign(tmp_path: Path) -> None:
    root = tmp_path / "camp"
    _campaign(root)
    index = rf.check_campaign(root)
    assert index["friction_radius"] == 0.13 and index["pads"] == 2
    assert len(index["conditions"]) == 4
    stop20 = [c for c in index["conditions"] if c["test_mode"] == "stop" and c["ambient_temperature"] == 20][
        0
    ]
    assert [r["run"] for r in stop20["runs"]] == [1, 2, 3]
    # the index order (the run numbering of the workflow) equals that of scan_directory
    assert [r["path"] for r in stop20["runs"]] == rf.scan_directory(root)[(20.0, "stop", 70.0)]


def test_check_campaign_errors(tmp_path: Path) -> None:
    with pytest.raises(CampaignError, match="does not exist"):
        rf.check_campaign(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(CampaignError, match="no rig runs"):
        rf.check_campaign(tmp_path / "empty")
    root = tmp_path / "camp"
    _campaign(root)
    rf.write_rig(make_run(run=4, friction_radius=0.15), root / "odd.nc")
    with pytest.raises(CampaignError, match="friction_radius"):
        rf.check_campaign(root)
    (root / "odd.nc").unlink()
    rf.write_rig(make_run(run=2), root / "dup.nc")
    with pytest.raises(CampaignError, match="duplicate"):
        rf.check_campaign(root)
    (root / "dup.nc").unlink()
    (root / "broken.nc").write_bytes(b"\x89HDF\r\n")
    with pytest.raises(RigFormatError, match="broken.nc"):
        rf.check_campaign(root)
    (root / "broken.nc").unlink()
    outside = tmp_path / "outside.nc"
    rf.write_rig(make_run(run=5), outside)
    os.symlink(outside, root / "escape.nc")
    with pytest.raises(RigFormatError, match="outside the campaign"):
        rf.check_campaign(root)
