"""Data acceptance of files campaigns (issue 20): the plausibility catalogue, tolerant
condition grouping, robust directory listing, float32 / epoch time axes, and a diagnosis
of a campaign too small to hold runs out. In process only (fast); the workflow cases are
in tests/test_reliability_inputs.py."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import REPO, TEST_CONFIG
from reliability_cases import FS, PLAUSIBILITY_CASES, N, raw_write, valid_run

from brakefiv.errors import CampaignError, ConfigError, RigFormatError
from brakefiv.preprocess.condition import aggregate_runs
from brakefiv.preprocess.plausibility import CHECKS, Limits, accept_campaign
from brakefiv.preprocess.run import preprocess_run
from brakefiv.preprocess.settings import Settings
from brakefiv.rig import format as rf

PRE = yaml.safe_load(TEST_CONFIG.read_text())["preprocess"]
SETTINGS = Settings.from_config(PRE)


# ---------------------------------------------------------------- catalogue and config
def test_every_check_of_the_catalogue_has_a_case_schema_entry_and_doc_row() -> None:
    exercised = {c.check for c in PLAUSIBILITY_CASES if c.check}
    assert exercised == set(CHECKS)
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "campaign.schema.yaml").read_text())
    enum = schema["then"]["properties"]["accept"]["propertyNames"]["enum"]
    assert enum == list(CHECKS)
    doc = (REPO / "docs" / "rig-data-format.md").read_text()
    for code in CHECKS:
        assert f"| `{code}` |" in doc, code


@pytest.mark.parametrize("path", ["config/config.yaml", "tests/config/test.yaml"])
def test_limits_defaults_equal_the_configs(path: str) -> None:
    cfg = yaml.safe_load((REPO / path).read_text())["preprocess"]
    assert Limits.from_config(cfg["plausibility"]) == Limits()
    assert cfg["temperature_tolerance"] == rf.TEMPERATURE_TOLERANCE


def test_limits_reject_an_empty_range() -> None:
    with pytest.raises(ConfigError, match=r"preprocess.plausibility.mu.max \(0.1\) must exceed"):
        Limits.from_config({"mu": {"min": 0.5, "max": 0.1}})


def test_unknown_accept_code_is_a_config_error(tmp_path: Path) -> None:
    rf.write_rig(valid_run(1), tmp_path / "run1.nc")
    with pytest.raises(ConfigError, match=r"unknown plausibility check\(s\) \['speed'\]"):
        accept_campaign(tmp_path, SETTINGS, Limits(), {"speed": "x"})


def test_tolerances_come_from_the_limits(tmp_path: Path) -> None:
    """A looser tolerance lets the same file through: the number is config, not code."""
    rf.write_rig(valid_run(1, force=300.0), tmp_path / "run1.nc")
    with pytest.raises(RigFormatError, match=r"normal_force_nominal"):
        accept_campaign(tmp_path, SETTINGS, Limits())
    index = accept_campaign(tmp_path, SETTINGS, Limits(force_tolerance=0.5))
    assert index["plausibility"]["accepted"] == []


def test_virtual_rig_runs_pass_every_check(tmp_path: Path) -> None:
    from snakemake.utils import validate

    from brakefiv.rig.settings import run_settings
    from brakefiv.rig.virtual import simulate_run

    campaign = yaml.safe_load(TEST_CONFIG.read_text())["campaigns"]["test"]
    validate(campaign, str(REPO / "workflow" / "schemas" / "campaign.schema.yaml"))
    campaign["sample_rate"] = 2000  # small and fast; the checks do not depend on it
    campaign["rig"]["integration_rate"] = 8000
    for mode, speed in (("stop", 70.0), ("drag", 8.0)):
        ds, _ = simulate_run(run_settings(campaign, 20.0, mode, speed, 1), mode, speed, 1, "t")
        rf.write_rig(ds, tmp_path / f"{mode}.nc")
    index = accept_campaign(tmp_path, SETTINGS, Limits())
    assert [c["test_mode"] for c in index["conditions"]] == ["drag", "stop"]
    assert index["plausibility"]["accepted"] == []


# ---------------------------------------------------------------- conditions
def test_temperature_groups_label_by_nominal_value() -> None:
    labels, wide = rf.temperature_groups([19.96, 20.02, 20.04, -20.3, -19.8, 50.0], 1.0)
    assert labels == {19.96: 20.0, 20.02: 20.0, 20.04: 20.0, -20.3: -20.0, -19.8: -20.0, 50.0: 50.0}
    assert wide == []
    labels, _ = rf.temperature_groups([23.14, 23.18], 0.1)
    assert set(labels.values()) == {23.2}
    labels, _ = rf.temperature_groups([20.0, 20.5], 0.0)
    assert labels == {20.0: 20.0, 20.5: 20.5}
    _, wide = rf.temperature_groups([18.5, 19.4, 20.3, 21.2], 1.0)
    assert wide == [[18.5, 19.4, 20.3, 21.2]]


def test_measured_temperatures_give_one_condition_through_preprocessing(tmp_path: Path) -> None:
    runs = []
    for r, t in ((1, 19.96), (2, 20.02), (3, 20.04)):
        ds = valid_run(r)
        ds.attrs["ambient_temperature"] = t
        rf.write_rig(ds, tmp_path / f"run{r}.nc")
    assert list(rf.scan_directory(tmp_path)) == [(20.0, "drag", 30.0)]
    index = accept_campaign(tmp_path, SETTINGS, Limits())
    cond = index["conditions"][0]
    assert cond["ambient_temperature"] == 20.0
    assert [r["measured_ambient_temperature"] for r in cond["runs"]] == [19.96, 20.02, 20.04]
    for r in cond["runs"]:
        runs.append(preprocess_run(rf.read_rig(r["path"]), SETTINGS, r["path"], cond["ambient_temperature"]))
    assert (
        runs[0].attrs["ambient_temperature"] == 20.0
        and runs[0].attrs["measured_ambient_temperature"] == 19.96
    )
    out = aggregate_runs(runs, [r["path"] for r in cond["runs"]], "lab")
    assert out.attrs["ambient_temperature"] == 20.0
    assert out["measured_ambient_temperature_run"].values.tolist() == [19.96, 20.02, 20.04]
    assert out["measured_ambient_temperature_run"].attrs["units"] == "degC"
    # a run measured at its nominal temperature gets no extra attribute (outputs unchanged)
    same = preprocess_run(valid_run(1), SETTINGS, "x", 20.0)
    assert "measured_ambient_temperature" not in same.attrs


def test_second_stop_speed_is_named_never_dropped(tmp_path: Path) -> None:
    case = next(c for c in PLAUSIBILITY_CASES if c.name == "second-stop-speed")
    case.make(tmp_path)
    # parse time keeps both conditions (nothing dropped, nothing raised) ...
    assert sorted(rf.scan_directory(tmp_path)) == [(20.0, "stop", 50.0), (20.0, "stop", 70.0)]
    # ... and the campaign's rig_index names the problem
    with pytest.raises(CampaignError, match=r"holds stops at 2 nominal speeds"):
        rf.check_campaign(tmp_path)


# ---------------------------------------------------------------- entries
def test_parse_time_scan_never_raises_and_lists_only(tmp_path: Path) -> None:
    rf.write_rig(valid_run(1), tmp_path / "run1.nc")
    os.symlink("loop.nc", tmp_path / "loop.nc")
    os.symlink(tmp_path / "gone" / "x.nc", tmp_path / "gone.nc")
    rf.write_rig(valid_run(2), tmp_path / "run{x}.nc")
    (tmp_path / "dirloop").mkdir()
    os.symlink("..", tmp_path / "dirloop" / "up")
    assert sorted(os.path.basename(p) for p in rf.list_rig_files(tmp_path)) == [
        "gone.nc",
        "loop.nc",
        "run1.nc",
        "run{x}.nc",
    ]
    assert rf.usable_rig_files(tmp_path) == [str(tmp_path / "run1.nc")]
    assert rf.scan_directory(tmp_path) == {(20.0, "drag", 30.0): [str(tmp_path / "run1.nc")]}
    with pytest.raises(RigFormatError, match=r"gone.nc: is a dangling symlink"):
        rf.check_campaign(tmp_path)
    assert rf.scan_directory(tmp_path / "missing") == {}


# ---------------------------------------------------------------- time axes
@pytest.mark.parametrize("offset", [0.0, 7.0, 1.7e9])
def test_imprecise_uniform_time_axes_are_accepted_with_an_exact_rate(tmp_path: Path, offset: float) -> None:
    fs = 20000.0
    dtype = np.float32 if offset < 1e6 else np.float64
    runs = []
    for r, n in ((1, 8000), (2, 9000)):
        ds = valid_run(r, fs=fs, n=n)
        ds = ds.assign_coords(time=("time", (offset + np.arange(n) / fs).astype(dtype), {"units": "s"}))
        raw_write(ds, tmp_path / f"run{r}.nc")
        read = rf.read_rig(tmp_path / f"run{r}.nc")
        assert read["time"].dtype == dtype
        assert rf.sample_rate(read["time"].values) == fs
        runs.append(preprocess_run(read, SETTINGS, f"run{r}"))
    out = aggregate_runs(runs, ["run1", "run2"], "lab")  # same rate, same time grid
    assert float(out["sampling_rate"][0]) == fs and out.sizes["t"] == runs[1].sizes["t"]


def test_a_real_gap_on_a_float32_axis_is_still_rejected(tmp_path: Path) -> None:
    t = (7.0 + np.arange(N) / FS).astype(np.float32)
    t[N // 2 :] += np.float32(0.2 / FS)  # 20 % of an interval, far above float32 resolution
    raw_write(valid_run(1).assign_coords(time=("time", t, {"units": "s"})), tmp_path / "run1.nc")
    with pytest.raises(RigFormatError, match=r"coordinate 'time' is not uniformly sampled"):
        rf.read_rig(tmp_path / "run1.nc")


def test_float64_axis_keeps_its_full_precision_rate() -> None:
    t = np.arange(40001) / 19999.7
    assert rf.sample_rate(t) == pytest.approx(19999.7, rel=1e-14)


# ---------------------------------------------------------------- diagnosis of a tiny campaign
def test_heldout_gain_without_heldout_runs_says_so() -> None:
    from brakefiv.diagnose.heldout import paired_gain

    gain = paired_gain([], [], "m", n_boot=10, seed=1, key="k", min_relative_reduction=0.05)
    assert gain["heldout_runs"] == 0 and gain["significant"] is False
    assert np.isnan(gain["relative_reduction"]) and re.search(r"no held-out runs", gain["bootstrap"])
    with pytest.raises(ValueError, match="same set of held-out runs"):
        paired_gain([1.0], [1.0, 2.0], "m", n_boot=10, seed=1, key="k", min_relative_reduction=0.05)


# ---------------------------------------------------------------- docs/rig-data-format.md
DOC = REPO / "docs" / "rig-data-format.md"
BEGIN = "<!-- BEGIN GENERATED: plausibility catalogue (tests/test_reliability_plausibility.py) -->"
END = "<!-- END GENERATED: plausibility catalogue -->"


def catalogue_block() -> str:
    """The catalogue table: code, what fails, why it cannot be right, the error class and
    the test case(s)."""
    cases: dict[str, list[str]] = {}
    errors: dict[str, str] = {}
    for c in PLAUSIBILITY_CASES:
        if c.check and c.error:
            cases.setdefault(c.check, []).append(f"`{c.name}`")
            errors[c.check] = c.error
    lines = [
        BEGIN,
        "",
        "| code | fails when | why it cannot be right | error | cases |",
        "|---|---|---|---|---|",
    ]
    for code, (what, why) in CHECKS.items():
        lines.append(f"| `{code}` | {what} | {why} | {errors[code]} | {', '.join(cases[code])} |")
    return "\n".join([*lines, "", END])


def test_catalogue_table_is_current() -> None:
    text = DOC.read_text()
    block = catalogue_block()
    if os.environ.get("BRAKEFIV_REGEN_DOCS") == "1":
        head, rest = text.split(BEGIN, 1)
        text = head + block + rest.split(END, 1)[1]
        DOC.write_text(text)
    current = BEGIN + text.split(BEGIN, 1)[1].split(END, 1)[0] + END
    assert current == block, (
        "docs/rig-data-format.md is out of date; regenerate with "
        "BRAKEFIV_REGEN_DOCS=1 .venv/bin/pytest tests/test_reliability_plausibility.py -k table"
    )
