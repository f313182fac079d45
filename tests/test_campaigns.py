"""Campaign enumeration, rule grouping and result paths in the package (issue 32 item 2):
``brakefiv.campaigns`` and ``brakefiv.paths``, unit-tested without Snakemake, and the paths tied to
the files the rules of the session build wrote."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml
from conftest import TEST_CONFIG

from brakefiv import paths
from brakefiv.campaigns import Campaigns, Targets, condition_settings, rule_part, stale_outputs

CFG = yaml.safe_load(TEST_CONFIG.read_text())


def _index(*conditions: tuple[float, str, float, int]) -> dict:
    """A hand-written rig index: (temperature, mode, speed, runs) per condition."""
    return {
        "conditions": [
            {
                "ambient_temperature": t,
                "test_mode": m,
                "nominal_speed": v,
                "runs": [
                    {"path": f"/data/T{t}_{m}_{v}_{r}.nc", "file_sha256": f"{t}{m}{v}{r}"} for r in range(n)
                ],
            }
            for t, m, v, n in conditions
        ]
    }


def _campaigns(extra: dict | None = None, indexes: dict | None = None) -> Campaigns:
    camps = copy.deepcopy(CFG["campaigns"])
    camps.update(extra or {})
    return Campaigns(camps, lambda c: (indexes or {})[c])


def test_synthetic_conditions_come_from_the_config() -> None:
    c = _campaigns()
    assert c.conditions("test") == [
        ("20", "stop", "70", ["1", "2", "3"]),
        ("20", "drag", "8", ["1", "2"]),
        ("20", "drag", "30", ["1", "2"]),
        ("-20", "stop", "70", ["1", "2", "3"]),
        ("-20", "drag", "8", ["1", "2"]),
        ("-20", "drag", "30", ["1", "2"]),
    ]
    assert c.temperatures("test") == ["20", "-20"]
    assert c.stop_speed("test", "-20") == "70" and c.stop_temperatures("test") == ["20", "-20"]
    assert c.drag_speeds("test", "20") == ["8", "30"]
    assert c.condition_runs("test", "20", "drag", "99") == []
    assert c.condition_files("test", "stop") == [
        "results/test/preprocessed/T20/stop_v70.nc",
        "results/test/preprocessed/T-20/stop_v70.nc",
    ]


def test_files_conditions_come_from_the_index() -> None:
    index = _index((20.0, "drag", 30.1, 2), (-20.0, "stop", 70.0, 3), (0.5, "drag", 8.0, 1))
    c = _campaigns({"lab": {"source": "files", "path": "/data"}}, {"lab": index})
    assert c.files == ["lab"] and c.synthetic == ["test"]
    assert c.conditions("lab") == [
        ("20", "drag", "30.1", ["1", "2"]),
        ("-20", "stop", "70", ["1", "2", "3"]),
        ("0.5", "drag", "8", ["1"]),
    ]
    assert c.stop_temperatures("lab") == ["-20"]
    assert c.files_condition_paths("lab", "20", "drag", "30.1") == [
        "/data/T20.0_drag_30.1_0.nc",
        "/data/T20.0_drag_30.1_1.nc",
    ]
    assert c.files_run_digests("lab", "-20", "stop", "70") == [
        "-20.0stop70.00",
        "-20.0stop70.01",
        "-20.0stop70.02",
    ]
    assert c.condition_run_outputs(["lab"]) == [
        "results/lab/preprocessed/runs/T20/drag_v30.1",
        "results/lab/preprocessed/runs/T-20/stop_v70",
        "results/lab/preprocessed/runs/T0.5/drag_v8",
    ]


def test_rules_group_conditions_of_equal_runs() -> None:
    camps = {
        "lab-1": {"source": "files", "path": "/data"},
        # a synthetic campaign whose name would give the files campaign's rule name: files go first
        "lab_1": copy.deepcopy(CFG["campaigns"]["test"]),
        "uneven": copy.deepcopy(CFG["campaigns"]["test"]),
    }
    camps["uneven"]["drags"]["speeds"] = [8]
    camps["uneven"]["stops"]["runs"] = 2
    c = Campaigns(camps)
    assert [(name, cons) for name, cons in c.files_condition_groups()] == [
        ("condition_labm1_stop", {"campaign": r"lab\-1", "mode": "stop"}),
        ("condition_labm1_drag", {"campaign": r"lab\-1", "mode": "drag"}),
    ]
    groups = {g.name: g for g in c.condition_groups()}
    assert groups["condition_lab_1_stop"].runs == ["1", "2", "3"]
    assert groups["condition_uneven_drag"].constraints == {"campaign": "uneven", "mode": "drag"}
    stops = {g.name: g.runs for g in c.stop_groups()}
    assert stops == {
        "identify_temperature_labm1": None,
        "identify_temperature_lab_1": ["1", "2", "3"],
        "identify_temperature_uneven": ["1", "2"],
    }
    # runs differing between temperatures: one rule per condition (and per stop temperature)
    camps["uneven"]["temperatures"][1] = {**camps["uneven"]["temperatures"][1], "ambient": -20.5}
    name, campaign, constraints, runs = Campaigns({"uneven": camps["uneven"]}).condition_groups()[0]
    assert (name, campaign, runs) == ("condition_uneven_stop", "uneven", ["1", "2"])
    assert rule_part("a-1.5") == "am1p5"


def test_targets_in_registration_order() -> None:
    t = Targets()
    t.register(lambda campaigns: [f"{c}/a" for c in campaigns])
    t.register(lambda: ["independent"])
    assert t.of(["x", "y"]) == ["x/a", "y/a", "independent"]
    assert t.of(["x"], independent=False) == ["x/a"]


def test_condition_settings_leave_out_what_must_not_rerun_the_preprocessing() -> None:
    s = condition_settings(CFG["preprocess"])
    assert not {"figures", "plausibility", "temperature_tolerance"} & set(s)
    assert s["rms"] == CFG["preprocess"]["rms"]


def test_stale_outputs_are_those_of_conditions_gone_from_the_index(tmp_path: Path) -> None:
    results = tmp_path / "results"
    keep = [
        results / "lab/preprocessed/T20/drag_v30.nc",
        results / "lab/preprocessed/runs/T20/drag_v30/run1.nc",
        results / "lab/identify/T20/params.json",
        results / "other/preprocessed/T20/drag_v50.nc",
    ]
    gone = [results / "lab/preprocessed/T20/drag_v50.nc", results / "lab/logs/condition/T20/drag_v50.log"]
    for p in keep + gone:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("")
    (results / "lab/preprocessed/runs/T20/drag_v50").mkdir(parents=True)
    found = stale_outputs(results, "lab", _index((20.0, "drag", 30.0, 1)))
    assert sorted(found) == sorted([*gone, results / "lab/preprocessed/runs/T20/drag_v50"])


# ---------------------------------------------------------------- paths
def test_paths_format_numbers_as_the_workflow_does() -> None:
    assert paths.fmt(-20.0) == "-20" and paths.fmt(12.5) == "12.5" and paths.fmt(1e-7) == "0.0000001"
    assert paths.at("out", paths.ID_PARAMS, campaign="c", temp=-20.0) == Path(
        "out/c/identify/T-20/params.json"
    )
    assert paths.at(None, paths.PRE_COND, campaign="c", temp=20, mode="drag", speed=30.1) == Path(
        "results/c/preprocessed/T20/drag_v30.1.nc"
    )
    with pytest.raises(KeyError, match=r"needs wildcard\(s\) \['temp'\]"):
        paths.at("r", paths.SIM_STOP, campaign="c")
    assert paths.template_fields(paths.RIG) == ["campaign", "temp", "mode", "speed", "run"]


def test_reserved_names_are_the_pipelines_own_directories() -> None:
    assert {"plausible", "paperB", "logs", "REPRODUCTION.md", "REPRODUCTION.csv"} <= paths.reserved_names()
    assert not any("{" in n for n in paths.reserved_names())


@pytest.mark.workflow
def test_paths_name_the_files_the_rules_wrote(built: Path) -> None:
    """Every template of brakefiv.paths resolves, in the session build of the test config, to a
    file a rule wrote (files-campaign templates: tests/test_reliability_files.py)."""
    sim = CFG["simulate"]["plausible"]
    reading = "-".join(str(next(iter(sim[k]))) for k in ("beta_splits", "velocity_readings", "branches"))
    values = {
        "campaign": "test",
        "temp": 20,
        "mode": "stop",
        "speed": 70,
        "run": 1,
        "n": 3,
        "name": None,
        "kind": "stability",
        "reading": reading,
        "rspeed": "R1",
        "variant": sorted(p.name for p in (built / "results/paperB/pad").iterdir())[0],
    }
    names = {
        "TABLE": "paperA_table1.csv",
        "SIM_FIG": "paperA_fig10",
        "DIAGNOSIS_FIGURE": "gains",
        "PAPERB_TABLE": "paperB_table4.csv",
        "PAPERB_FIGURE": "paperB_fig1.png",
    }
    files_only = {"RIG_INDEX", "RIG_INDEX_LOG", "PRE_RUN_DIR"}
    speed = {"SIM_CONST": CFG["simulate"]["constant"]["high_speed"]}
    checked = 0
    for key, template in paths.TEMPLATES.items():
        if key in files_only:
            continue
        wc = {f: values[f] for f in paths.template_fields(template)}
        if "name" in wc:
            wc["name"] = names[key]
        if key in speed:
            wc["speed"] = speed[key]
        p = paths.at(built / "results", template, **wc)
        assert p.exists(), (key, p)
        checked += 1
    assert checked >= 40


def test_the_manifest_hashes_the_workflows_outputs_only(tmp_path: Path) -> None:
    """A file that no rule writes (an earlier layout's leftover) is listed apart, not hashed,
    so that an incremental and a clean build of one config give the same manifest; a file
    under a directory output is a result."""
    from snakemake.io import regex_from_filepattern

    from brakefiv.report.manifest import write_manifest

    root = tmp_path / "results" / "paper"
    for rel, text in (
        ("calibrate/T20/vibration.json", "{}"),
        ("identify/T20/vibration.json", "{}"),  # the former layout's calibration
        ("preprocessed/runs/T20/stop_v70/run1.nc", "x"),
    ):
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    pats = [
        regex_from_filepattern(p)
        for p in (
            (tmp_path / "results/{campaign}/calibrate/T{temp}/vibration.json").as_posix(),
            (tmp_path / "results/{campaign}/preprocessed/runs/T{temp}/{mode}_v{speed}").as_posix(),
        )
    ]
    n, unlisted = write_manifest(root, root / "MANIFEST.sha256", pats)
    listed = [line.split("  ", 1)[1] for line in (root / "MANIFEST.sha256").read_text().splitlines()]
    assert (n, unlisted) == (2, ["identify/T20/vibration.json"])
    assert listed == ["calibrate/T20/vibration.json", "preprocessed/runs/T20/stop_v70/run1.nc"]
    # without patterns every file is a result
    assert write_manifest(root, root / "MANIFEST.sha256")[0] == 3
