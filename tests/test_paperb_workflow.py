"""Paper B rules end to end on the cheap test config (paperB section of tests/config/test.yaml)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from conftest import TEST_CONFIG, run_snakemake

PB = Path("results/paperB")


@pytest.fixture(scope="module")
def pbuild(built: Path) -> Path:
    """The session build of the test config (its paperB section is cheap)."""
    return built


def test_all_targets_exist(pbuild: Path):
    figs = [f"fig{i}" for i in range(1, 12)] + ["null_baseline"]
    for f in figs:
        p = pbuild / PB / "figures" / f"paperB_{f}.png"
        assert p.stat().st_size > 5000, p
    for t in [
        "table3",
        "table4",
        "table7",
        "table7_summary",
        "null_baseline",
        "audit",
        "greens_verification",
    ]:
        assert (pbuild / PB / "tables" / f"paperB_{t}.csv").exists()
        assert (pbuild / PB / "tables" / f"paperB_{t}.md").read_text().startswith("# ")
    for s in ["R1", "R2", "R3", "R4"]:
        assert (pbuild / PB / "logs" / "paperb_disc" / f"{s}.log").exists()


def test_disc_results_per_speed(pbuild: Path):
    t4 = pd.read_csv(pbuild / PB / "tables" / "paperB_table4.csv")
    assert len(t4) == 32
    # our nearest peak is a sideband: error = (w1/2pi) / f_EMA up to the FFT resolution (1 Hz)
    res = 1.0
    assert np.all(np.abs(t4["ours_nearest_hz"] - t4["ema_hz"]) - t4["rotation_hz"] < 0.1 * res)
    with xr.open_dataset(pbuild / PB / "disc" / "R1.nc") as ds:
        assert ds["w_d"].attrs["units"] == "m"
        assert ds.attrs["omega1_rad_s"] == pytest.approx(83.77)


def test_table7_analogue_and_summary(pbuild: Path):
    t7 = pd.read_csv(pbuild / PB / "tables" / "paperB_table7.csv")
    assert set(t7["variant"]) == {"printed", "consistent"}
    assert len(t7) == 2 * 37
    s = pd.read_csv(pbuild / PB / "tables" / "paperB_table7_summary.csv").set_index("speed")
    np.testing.assert_allclose(
        s["paper_average_printed_percent"].to_numpy(), [43.09, 5.886, 5.310, 4.796]
    )  # reference values carried beside ours
    assert np.all(np.isfinite(s["consistent_average_percent"]))
    base = pd.read_csv(pbuild / PB / "tables" / "paperB_null_baseline.csv")
    assert np.all(base["random_paper_p05_percent"] <= base["random_paper_mean_percent"])
    assert np.all(base["random_paper_fraction_le_paper"].between(0, 1))
    with xr.open_dataset(pbuild / PB / "matching" / "random_baseline.nc") as ds:
        assert ds["mean_error"].shape[1:] == (4, 200)


def test_pad_results_carry_stability(pbuild: Path):
    with xr.open_dataset(pbuild / PB / "pad" / "printed" / "R2.nc") as ds:
        assert ds.attrs["stable"] == 0  # printed Table 6: friction flutter
    with xr.open_dataset(pbuild / PB / "pad" / "consistent" / "R2.nc") as ds:
        assert ds.attrs["stable"] == 1
        assert ds["w_b"].attrs["units"] == "m"
        assert ds.sizes["peak"] >= 8


def test_rerun_is_bit_identical(pbuild: Path):
    p = pbuild / PB / "tables" / "paperB_null_baseline.csv"
    before = p.read_bytes()
    fig = (pbuild / PB / "figures" / "paperB_fig11.png").read_bytes()
    # rerun with the default target, so that the shared build is left complete and up to date
    run_snakemake(pbuild, "--forcerun", "paperb_match")
    assert p.read_bytes() == before
    assert (pbuild / PB / "figures" / "paperB_fig11.png").read_bytes() == fig


def test_bad_config_is_rejected(tmp_path: Path):
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["paperB"]["pad"]["bogus"] = 1
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    proc = run_snakemake(tmp_path / "wd", "paperb_all", "-n", config=bad, check=False)
    assert proc.returncode != 0
    assert "bogus" in proc.stdout + proc.stderr


def test_paper_procedure_outputs(pbuild: Path):
    """Rule paperb_forensics: per-value tables for Tables 4 and 7 and a summary row for each."""
    t = pbuild / PB / "tables"
    v4 = pd.read_csv(t / "paperB_table4_paper_procedure.csv")
    v7 = pd.read_csv(t / "paperB_table7_paper_procedure.csv")
    s = pd.read_csv(t / "paperB_paper_procedure_summary.csv").set_index("table")
    assert len(v4) == 32 and len(v7) == 37
    assert s.loc["Table 4", "reproduced"] == v4["reproduced"].sum()
    assert s.loc["Table 7", "reproduced"] == v7["comb_reproduced"].sum()
    for tab in ("Table 4", "Table 7"):
        r = s.loc[tab]
        assert r["reproduced"] <= r["bin_matched"] <= r["within_one_bin"] <= r["n_values"]
        assert r["null_draws"] >= 1 and 0.0 <= r["null_fraction_ge"] <= 1.0
    assert (t / "paperB_paper_procedure_summary.md").read_text().startswith("# ")
