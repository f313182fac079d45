"""Rig rules in the workflow: rig outputs of the test build's condition jobs, rig_index on files campaigns."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import TEST_CONFIG, files_config, run_snakemake
from test_rig_virtual import campaign, run

from brakefiv.rig import format as rf

pytestmark = pytest.mark.workflow


def _test_campaign() -> dict:
    return yaml.safe_load(TEST_CONFIG.read_text())["campaigns"]["test"]


def test_rig_outputs_of_the_test_build(built: Path) -> None:
    c = _test_campaign()
    rig = built / "results" / "test" / "rig"
    files = sorted(rig.rglob("*.nc"))
    per_temp = c["stops"]["runs"] + c["drags"]["runs"] * len(c["drags"]["speeds"])
    n_expected = len(c["temperatures"]) * per_temp
    assert len(files) == n_expected
    assert len(list((built / "results" / "test" / "truth").rglob("*.json"))) == n_expected
    for path in files:
        ds = rf.read_rig(path)
        a = rf.parse_attributes(ds.attrs, path)
        assert path.parent.name == f"{a['test_mode']}_v{a['nominal_speed']:g}"
        assert path.parent.parent.name == f"T{a['ambient_temperature']:g}"
        assert path.name == f"run{a['run']}.nc"
        assert float(ds.time[1] - ds.time[0]) == pytest.approx(1 / c["sample_rate"])
        truth_path = built / "results" / "test" / "truth" / path.relative_to(rig).with_suffix(".json")
        truth = json.loads(truth_path.read_text())
        assert truth["run"] == a["run"] and truth["test_mode"] == a["test_mode"]
        assert "friction" not in ds.attrs and "effects" not in ds.attrs
        if a["test_mode"] == "stop":
            assert 10 <= truth["duration"] <= 30
        else:
            assert truth["duration"] == pytest.approx(c["drags"]["duration"])


def _files_campaign(root: Path) -> None:
    c = campaign()
    c["drags"]["speeds"] = [30.0]
    for temp in (20.0, -20.0):
        for r in (1, 2):
            ds, _ = run(c, "drag", 30.0, temp=temp, r=r)
            rf.write_rig(ds.isel(time=slice(0, 2000)), root / f"T{temp:g}" / f"drag30_{r}.nc")


def test_rig_index_of_a_files_campaign(tmp_path: Path) -> None:
    root = tmp_path / "lab"
    _files_campaign(root)
    config = files_config(tmp_path, root)
    wd = tmp_path / "wd"
    run_snakemake(wd, "results/lab/rig/index.json", config=config)
    index = json.loads((wd / "results" / "lab" / "rig" / "index.json").read_text())
    assert index["campaign"] == "lab" and index["friction_radius"] == 0.13 and index["pads"] == 2
    conds = {(c["ambient_temperature"], c["test_mode"], c["nominal_speed"]): c for c in index["conditions"]}
    assert sorted(conds) == [(-20.0, "drag", 30.0), (20.0, "drag", 30.0)]
    assert [r["run"] for r in conds[(20.0, "drag", 30.0)]["runs"]] == [1, 2]
    # the DAG adapts to what the index holds: the user's files are preprocessed, in the
    # index's run order, into the condition's runs directory; nothing generated
    proc = run_snakemake(wd, "-n", "results/lab/preprocessed/T-20/drag_v30.nc", config=config)
    assert "results/lab/rig/T" not in proc.stdout and "results/lab/truth" not in proc.stdout
    assert proc.stdout.count("rule condition_lab_drag:") == 1, proc.stdout[-3000:]
    block = proc.stdout[proc.stdout.index("rule condition_lab_drag:") :]
    files = [r["path"] for r in conds[(-20.0, "drag", 30.0)]["runs"]]
    assert f"input: {files[0]}, {files[1]}" in block, block
    out = "output: results/lab/preprocessed/runs/T-20/drag_v30, results/lab/preprocessed/T-20/drag_v30.nc"
    assert out in block, block


@pytest.mark.parametrize(
    ("defect", "fragment"),
    [
        ("nan", "'torque' contains"),
        ("truncated", "truncated"),
        ("radius", "friction_radius"),
    ],
)
def test_rig_index_names_a_bad_file_and_writes_nothing(tmp_path: Path, defect: str, fragment: str) -> None:
    root = tmp_path / "lab"
    _files_campaign(root)
    bad = root / "T20" / "bad.nc"
    ds = rf.read_rig(root / "T20" / "drag30_1.nc")
    if defect == "nan":
        t = ds.torque.values.copy()
        t[5] = np.nan
        ds["torque"] = ("time", t, ds.torque.attrs)
        ds.attrs["run"] = np.int32(3)
        ds.to_netcdf(bad)
    elif defect == "truncated":
        data = (root / "T20" / "drag30_1.nc").read_bytes()
        bad.write_bytes(data[: len(data) // 3])
    else:
        ds = copy.deepcopy(ds)
        ds.attrs["friction_radius"] = 0.2
        ds.attrs["run"] = np.int32(3)
        rf.write_rig(ds, bad)
    wd = tmp_path / "wd"
    proc = run_snakemake(wd, "results/lab/rig/index.json", config=files_config(tmp_path, root), check=False)
    out = proc.stdout + proc.stderr + "".join(p.read_text() for p in (wd / "results").rglob("*.log"))
    assert proc.returncode != 0
    assert fragment in out, out[-3000:]
    if defect != "radius":
        assert "bad.nc" in out
    assert not (wd / "results" / "lab" / "rig" / "index.json").exists()


@pytest.mark.parametrize("case", ["empty", "missing"])
def test_rig_index_rejects_empty_or_missing_campaign(tmp_path: Path, case: str) -> None:
    root = tmp_path / "lab"
    if case == "empty":
        root.mkdir()
    wd = tmp_path / "wd"
    proc = run_snakemake(wd, "results/lab/rig/index.json", config=files_config(tmp_path, root), check=False)
    out = proc.stdout + proc.stderr + "".join(p.read_text() for p in (wd / "results").rglob("*.log"))
    assert proc.returncode != 0
    assert "CampaignError" in out
    assert ("no rig runs" if case == "empty" else "does not exist") in out
    assert not (wd / "results" / "lab" / "rig" / "index.json").exists()


# ---------------------------------------------------------------- partial reruns of the rig branch
@pytest.fixture(scope="module")
def rig_built(built: Path) -> Path:
    """The session build of the test config (its condition jobs made the rig files)."""
    return built


def _rig_jobs(wd: Path, config: Path) -> list[dict[str, str]]:
    from test_workflow import planned_jobs

    targets = sorted(str(p.relative_to(wd)) for p in (wd / "results" / "test" / "rig").rglob("*.nc"))
    proc = run_snakemake(wd, "-n", *targets, config=config)
    return [wc for rule, wc in planned_jobs(proc.stdout) if rule.startswith("condition_")]


def _edited(tmp_path: Path, edit) -> Path:
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    edit(cfg["campaigns"]["test"])
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def test_editing_the_drags_reruns_only_drag_runs(rig_built: Path, tmp_path: Path) -> None:
    def edit(c):
        c["drags"]["duration"] = 1.5

    jobs = _rig_jobs(rig_built, _edited(tmp_path, edit))
    c = _test_campaign()
    assert len(jobs) == 2 * len(c["drags"]["speeds"])
    assert {wc["mode"] for wc in jobs} == {"drag"}


def test_editing_an_effect_reruns_every_run(rig_built: Path, tmp_path: Path) -> None:
    def edit(c):
        c["effects"] = [{"name": "sensor_hum", "frequency": 60.0}]

    jobs = _rig_jobs(rig_built, _edited(tmp_path, edit))
    c = _test_campaign()
    assert len(jobs) == 2 * (1 + len(c["drags"]["speeds"]))


def test_condition_job_declares_its_package_modules(rig_built: Path) -> None:
    """Editing the physics reruns the rig: the condition job lists the rig modules as inputs
    (and one run's rig file is still a target of its own)."""
    target = "results/test/rig/T20/stop_v70/run1.nc"
    proc = run_snakemake(rig_built, "-n", "--forcerun", target, target)
    block = proc.stdout[proc.stdout.index("rule condition_test_stop:") :]
    inputs = block[block.index("input:") : block.index("output:")]
    for module in ("format.py", "virtual.py", "effects.py", "kernel.py"):
        assert str(Path(rf.__file__).with_name(module)) in inputs, inputs


def test_conditions_with_different_run_counts_share_one_rule(tmp_path: Path) -> None:
    """A files campaign whose conditions hold different numbers of runs: the campaign's one
    condition rule per mode takes each condition's runs from the index of its rig_index
    checkpoint, and writes exactly those runs."""
    from test_workflow import planned_jobs

    root = tmp_path / "lab"
    _files_campaign(root)
    spare = tmp_path / "spare.nc"
    (root / "T-20" / "drag30_2.nc").rename(spare)  # -20 degC keeps one run, 20 degC two
    config = files_config(tmp_path, root)
    targets = ["results/lab/preprocessed/T20/drag_v30.nc", "results/lab/preprocessed/T-20/drag_v30.nc"]
    wd = tmp_path / "wd"
    # before the checkpoint has run, the condition jobs wait for it (their input is the index)
    proc = run_snakemake(wd, "-n", *targets, config=config)
    assert [r for r, _ in planned_jobs(proc.stdout)] == ["condition_lab_drag"] * 2, proc.stdout[-3000:]
    assert proc.stdout.count("checkpoint rig_index:") == 1, proc.stdout[-3000:]
    block = proc.stdout[proc.stdout.index("rule condition_lab_drag:") :]
    assert "reason: Input files updated by another job: results/lab/rig/index.json" in block, block
    run_snakemake(wd, *targets, config=config, cores=1)
    pre = wd / "results" / "lab" / "preprocessed"
    assert sorted(p.name for p in (pre / "runs" / "T20" / "drag_v30").glob("*.nc")) == ["run1.nc", "run2.nc"]
    assert sorted(p.name for p in (pre / "runs" / "T-20" / "drag_v30").glob("*.nc")) == ["run1.nc"]
    for temp, n in (("20", 2), ("-20", 1)):
        with xr.open_dataset(pre / f"T{temp}" / "drag_v30.nc") as ds:
            assert ds.sizes["run"] == n
    logs = wd / "results" / "lab" / "logs" / "condition"
    assert sorted(p.parent.name + "/" + p.name for p in logs.rglob("*.log")) == [
        "T-20/drag_v30.log",
        "T20/drag_v30.log",
    ]
    # adding a run to one condition reruns the index and that condition only
    before = {t: (pre / f"T{t}" / "drag_v30.nc").stat().st_mtime_ns for t in ("20", "-20")}
    spare.rename(root / "T-20" / "drag30_2.nc")
    run_snakemake(wd, *targets, config=config, cores=1)
    assert sorted(p.name for p in (pre / "runs" / "T-20" / "drag_v30").glob("*.nc")) == ["run1.nc", "run2.nc"]
    assert (pre / "T20" / "drag_v30.nc").stat().st_mtime_ns == before["20"]
    assert (pre / "T-20" / "drag_v30.nc").stat().st_mtime_ns > before["-20"]
    with xr.open_dataset(pre / "T-20" / "drag_v30.nc") as ds:
        assert ds.sizes["run"] == 2
