"""Rule outputs of the simulate stage on the small test config (fixture ``built``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from brakefiv.simulate.stage import simulate_constant

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())
SIM = CFG["simulate"]
TEMPS = ["20", "-20"]
SPEEDS = ["30", "8"]
FIGS = [
    "paperA_fig10",
    "paperA_fig11",
    "paperA_fig12",
    "paperA_fig13",
    "paperA_fig14",
    "paperA_fig15",
    "stability_map",
    "bifurcation",
]


def _open(path: Path) -> xr.Dataset:
    with xr.open_dataset(path) as ds:
        return ds.load()


def test_outputs_exist(built):
    r = built / "results" / "test"
    for t in TEMPS:
        for v in SPEEDS:
            assert (r / "simulate" / f"T{t}" / f"v{v}.nc").is_file()
        assert (r / "simulate" / f"T{t}" / "stop.nc").is_file()
    for kind in ("sweep", "stability", "bifurcation"):
        assert (r / "simulate" / f"{kind}.nc").is_file()
    for f in FIGS:
        p = r / "figures" / f"{f}.png"
        assert p.is_file() and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (r / "tables" / "paperA_claims.csv").is_file()
    assert (r / "tables" / "paperA_claims.md").read_text().startswith("# Paper A claims")


@pytest.mark.parametrize("speed", SPEEDS)
def test_constant_run_dims_units_and_reproducible(built, speed):
    r = built / "results" / "test"
    path = r / "simulate" / "T20" / f"v{speed}.nc"
    ds = _open(path)
    n = round(SIM["constant"]["duration"] / SIM["numerics"]["output_step"]) + 1
    assert ds.sizes["time"] == n
    assert ds["time"].attrs["units"] == "s"
    for v in ds.data_vars:
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    assert ds["pad_acceleration"].attrs["units"] == "m s-2"
    assert ds.attrs["speed"] == float(speed) and ds.attrs["ambient_temperature"] == 20.0
    # same config + same identified parameters => identical numbers
    again = simulate_constant(str(r / "identify" / "T20" / "params.json"), SIM, 20.0, float(speed), "test")
    for v in ds.data_vars:
        assert np.array_equal(ds[v].values, again[v].values), v


def test_stop_uses_rig_geometry_and_measured_curve(built):
    r = built / "results" / "test"
    for t in TEMPS:
        ds = _open(r / "simulate" / f"T{t}" / "stop.nc")
        pre = _open(r / "preprocessed" / f"T{t}" / "stop_v70.nc")
        assert ds.attrs["friction_radius"] == pytest.approx(float(pre.attrs["friction_radius"]))
        assert ds.attrs["pads"] == int(pre.attrs["pads"])
        assert ds.attrs["clamp_force"] == pytest.approx(float(pre.attrs["nominal_normal_force"]))
        np.testing.assert_array_equal(
            ds["rms_acc_tangential_exp"].values, pre["rms_acc_tangential_mean"].values
        )
        v = ds["speed"].values
        assert v[0] == pytest.approx(70.0) and v[-1] < SIM["stop"]["end_speed"] + 0.2
        assert np.isfinite(ds.attrs["nrmse_range_percent"])


def test_sweep_flags_extrapolation(built):
    ds = _open(built / "results" / "test" / "simulate" / "sweep.nc")
    t = ds["temperature"].values
    ext = ds["extrapolated"].values.astype(bool)
    assert np.array_equal(ext, (t < -20) | (t > 20))
    assert ds["identified"].values[np.isin(t, [-20.0, 20.0])].all()
    assert np.all(np.isfinite(ds["rms_pad"].values))


def test_claims_table(built):
    df = pd.read_csv(built / "results" / "test" / "tables" / "paperA_claims.csv")
    assert list(df.columns[:11]) == [
        "id",
        "section",
        "claim",
        "quantity",
        "units",
        "T_warm",
        "value_warm",
        "T_cold",
        "value_cold",
        "criterion",
        "holds",
    ]
    assert {"A4.2-1", "A4.2-4", "A4.2-8", "A4.2-9", "A5-2-alpha"} <= set(df["id"])
    assert set(df["holds"]) <= {"yes", "no"} | {h for h in df["holds"] if str(h).startswith("not testable")}
    rm = df[df["id"].str.startswith("A4.2-3")]
    assert len(rm) == 2 and np.all(np.isfinite(rm["value_warm"]))


def test_plausible_outputs_recompute_exactly(built):
    """results/plausible: the claims table is the engine's output on the per-reading files
    (bit-identical), fractions lie in their intervals, and Figs 12-15 draw the chosen set."""
    from brakefiv.io import read_json
    from brakefiv.simulate import plausible as P

    r = built / "results" / "plausible"
    names = P.readings(SIM["plausible"])
    paths = [str(r / "readings" / f"{n.name}.nc") for n in names]
    dss = P.open_readings(paths)
    df = pd.read_csv(r / "claims.csv")
    again = P.claim_fractions(dss, SIM)
    assert np.array_equal(df["holds"].values, again["holds"].values)
    assert np.array_equal(df["n"].values, again["n"].values)
    ok = df["n"] > 0
    assert np.all(
        (df.loc[ok, "ci_low"] <= df.loc[ok, "fraction"]) & (df.loc[ok, "fraction"] <= df.loc[ok, "ci_high"])
    )
    pooled = df[df["reading"] == "all"]
    assert {"A4.2-4", "A4.2-9", "A5-1@20"} <= set(pooled["id"])
    best = read_json(r / "best.json")
    assert best == P.best_set(dss, SIM)
    b = _open(r / "best.nc")
    assert b.attrs["reading"] == best["reading"] and b.attrs["sample"] == best["sample"]
    assert set(np.unique(b["sustained"].values)) <= {0, 1}
    assert (r / "figures" / "claim_fractions.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_claims_table_says_no_sustained_vibration(built):
    df = pd.read_csv(built / "results" / "test" / "tables" / "paperA_claims.csv")
    df["vibration"] = df["vibration"].fillna("")
    assert list(df.columns[11:]) == ["vibration", "note"]
    floor = SIM["claims"]["rms_floor"]["pad"]
    for _, row in df[df["id"].isin(["A4.2-4", "A4.2-9"])].iterrows():
        quiet = [
            t
            for t, v in ((row["T_warm"], row["value_warm"]), (row["T_cold"], row["value_cold"]))
            if v < floor
        ]
        assert ("no sustained vibration" in row["vibration"]) == bool(quiet)
        if len(quiet) == 2:
            assert row["holds"] == "no"
